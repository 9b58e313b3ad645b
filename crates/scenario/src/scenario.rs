//! A validated scenario: everything needed to build and run one closed loop.

use crate::Kind;
pub use crate::catalog::PlantSpec;
use crate::ctx::Ctx;
use crate::error::ScenarioError;
use crate::schema::RawScenario;
use crate::sections::simulation::{self, Simulation};
use crate::sections::{controller, delay, reference};
use lacs_control::adaptive::{
    AdaptiveController, AdaptiveParams, Variant, default_a_sp, reference_gain,
};
use lacs_control::filter::LowPassFilter;
use lacs_plants::Measurement;
use lacs_sim::{
    Baseline, ClosedLoop, Controller, HeldNoise, InputForm, LoopConfig, Reference, SimOptions,
};
use nalgebra::DMatrix;
use std::sync::Arc;

/// The low-pass filter of every control channel.
#[derive(Debug, Clone, PartialEq)]
pub enum FilterSpec {
    /// k/(s + k), k in rad/s.
    FirstOrder {
        /// Bandwidth k (rad/s).
        bandwidth: f64,
    },
    /// num(s)/den(s), highest power first.
    TransferFunction {
        /// Numerator.
        num: Vec<f64>,
        /// Denominator.
        den: Vec<f64>,
    },
}

/// Which controller closes the loop (`[controller] kind`).
#[derive(Debug, Clone, PartialEq)]
pub enum ControllerKind {
    /// The adaptive controller (2.72)–(2.75), tuned by the other fields of [`ControllerSpec`].
    Adaptive,
    /// A PD or computed-torque baseline with these gains (robot plants only).
    Baseline(Baseline),
    /// Any other controller: a named constructor of a fresh [`Controller`] per run (a
    /// controller written in Rust, or one a catalog entry reads from its table).
    Custom(CustomController),
}

/// A named constructor of a [`Controller`], see [`ControllerKind::Custom`].
#[derive(Clone)]
pub struct CustomController {
    name: String,
    build: Arc<dyn Fn() -> Box<dyn Controller> + Send + Sync>,
}

impl CustomController {
    /// A controller called `name`, built by `build` for every run.
    pub fn new(
        name: impl Into<String>,
        build: impl Fn() -> Box<dyn Controller> + Send + Sync + 'static,
    ) -> Self {
        Self {
            name: name.into(),
            build: Arc::new(build),
        }
    }

    /// Its name.
    pub fn name(&self) -> &str {
        &self.name
    }
}

impl std::fmt::Debug for CustomController {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "CustomController({})", self.name)
    }
}

/// Two custom controllers are the same when they have the same name.
impl PartialEq for CustomController {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
    }
}

/// Controller tuning.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerSpec {
    /// The adaptive controller or a baseline.
    pub kind: ControllerKind,
    /// Filtered or model-reference.
    pub variant: Variant,
    /// Adaptive gain Γ.
    pub gamma: f64,
    /// A_m.
    pub a_m: DMatrix<f64>,
    /// A_sp; `None` means the default −0.1 √Γ I, recomputed whenever Γ changes.
    pub a_sp: Option<DMatrix<f64>>,
    /// θ_b.
    pub theta_b: f64,
    /// σ_b.
    pub sigma_b: f64,
    /// Projection tolerance ε.
    pub eps: f64,
    /// Filter of each channel.
    pub filter: FilterSpec,
    /// Λ of the sliding variable (2.49), one entry per channel.
    pub lambda: Vec<f64>,
    /// Whether the K_d y_d term (4.69) is used.
    pub reference_gain: bool,
    /// θ̂(0).
    pub theta0: Vec<f64>,
    /// σ̂(0).
    pub sigma0: Vec<f64>,
}

impl ControllerSpec {
    /// A_sp in effect: the given matrix or −0.1 √Γ I.
    pub fn a_sp(&self) -> DMatrix<f64> {
        self.a_sp
            .clone()
            .unwrap_or_else(|| default_a_sp(self.a_m.nrows(), self.gamma))
    }
}

/// A validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// One-line description.
    pub description: String,
    /// The plant.
    pub plant: PlantSpec,
    /// Initial plant state.
    pub initial_state: Vec<f64>,
    /// Controller tuning.
    pub controller: ControllerSpec,
    /// Input delay ε (s).
    pub input_delay_s: f64,
    /// Predictor delay (s).
    pub predictor_delay_s: f64,
    /// Desired trajectory.
    pub reference: Reference,
    /// Measurement noise.
    pub noise: Option<HeldNoise>,
    /// How the control reaches a Lagrangian plant (torque, or (3.3)).
    pub input_form: InputForm,
    /// Integration and output settings.
    pub simulation: SimOptions,
}

/// An error building a loop from a scenario changed in code (e.g. by a sweep).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct BuildError(pub String);

impl Scenario {
    /// Builds the closed loop (a fresh one per run).
    pub fn build_loop(&self) -> Result<ClosedLoop, BuildError> {
        let c = &self.controller;
        let plant = self.plant.build().map_err(|e| BuildError(e.to_string()))?;
        let config = LoopConfig {
            input_delay_s: self.input_delay_s,
            predictor_delay_s: self.predictor_delay_s,
            lambda: c.lambda.clone(),
            output_matrix: self.plant.output_matrix(),
            reference: self.reference.clone(),
            noise: self.noise.clone(),
            input_form: self.input_form,
        };
        let controller = match &c.kind {
            ControllerKind::Baseline(baseline) => baseline.controller(),
            ControllerKind::Custom(custom) => (custom.build)(),
            ControllerKind::Adaptive => Box::new(self.adaptive_controller(plant.input_dim())?),
        };
        ClosedLoop::new(plant, self.initial_state.clone(), controller, config)
            .map_err(|e| BuildError(e.to_string()))
    }

    /// The adaptive controller (2.72)–(2.75) of this tuning for a plant with `inputs` inputs.
    fn adaptive_controller(&self, inputs: usize) -> Result<AdaptiveController, BuildError> {
        let c = &self.controller;
        let b = self.plant.input_matrix(inputs);
        let m = b.ncols();
        let filters = (0..m)
            .map(|_| match &c.filter {
                FilterSpec::FirstOrder { bandwidth } => LowPassFilter::first_order(*bandwidth),
                FilterSpec::TransferFunction { num, den } => {
                    LowPassFilter::from_transfer_function(num, den)
                }
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| BuildError(e.to_string()))?;
        let k_d = match (c.reference_gain, self.plant.output_matrix()) {
            (true, Some(d)) => {
                Some(reference_gain(&c.a_m, &b, &d).map_err(|e| BuildError(e.to_string()))?)
            }
            _ => None,
        };
        let params = AdaptiveParams {
            a_m: c.a_m.clone(),
            a_sp: c.a_sp(),
            b,
            gamma: c.gamma,
            theta_b: c.theta_b,
            sigma_b: c.sigma_b,
            eps: c.eps,
            filters,
            k_d,
            variant: c.variant,
            theta0: c.theta0.clone(),
            sigma0: c.sigma0.clone(),
        };
        AdaptiveController::new(params).map_err(|e| BuildError(e.to_string()))
    }
}

/// Validates a parsed single-robot file whose plant section the catalog entry `plant` has
/// already read; every other section goes to its validator in `sections`.
pub(crate) fn validate<'t>(
    raw: &RawScenario,
    plant: PlantSpec,
    controller_tables: Vec<(
        String,
        std::ops::Range<usize>,
        toml::Spanned<toml::de::DeValue<'t>>,
    )>,
    cx: &Ctx<'t>,
) -> Result<Scenario, ScenarioError> {
    let p = raw.plant.get_ref();
    let model = p.model.get_ref().as_str();
    let built = plant
        .build()
        .map_err(|e| cx.err(p.model.span(), "plant.model", e.to_string()))?;
    let measurement = built.measurement();
    let n = measurement.r_dim();
    let m = built.input_dim();
    let initial_state = match (
        &p.initial_state,
        &p.initial_q,
        plant.default_initial_state(),
    ) {
        (Some(v), None, _) => cx.vector(v, "plant.initial_state", built.state_dim())?,
        (None, None, Some(x0)) => x0,
        (None, q, _) => {
            let mut x = vec![0.0; built.state_dim()];
            if let Some(q) = q {
                if matches!(measurement, Measurement::Direct { .. }) {
                    return Err(cx.err(
                        q.span(),
                        "plant.initial_q",
                        "Chapter 4 models take `initial_state`",
                    ));
                }
                let q = cx.vector(q, "plant.initial_q", n)?;
                if let Measurement::Lagrangian { channels } = &measurement {
                    for (ch, v) in channels.iter().zip(q) {
                        x[ch.output_index()] = v;
                    }
                }
            }
            x
        }
        (Some(v), Some(_), _) => {
            return Err(cx.err(
                v.span(),
                "plant.initial_state",
                "give `initial_state` or `initial_q`, not both",
            ));
        }
    };
    let lagrangian = matches!(measurement, Measurement::Lagrangian { .. });
    let input_form = match &p.input_form {
        None => InputForm::Torque,
        Some(v) if !lagrangian => {
            return Err(cx.err(
                v.span(),
                "plant.input_form",
                "applies to robot (Lagrangian) plants only",
            ));
        }
        Some(v) => match v.get_ref().as_str() {
            "torque" => InputForm::Torque,
            "inertia-weighted" => InputForm::InertiaWeighted,
            other => {
                return Err(cx.err(
                    v.span(),
                    "plant.input_form",
                    format!("must be `torque` or `inertia-weighted`, got `{other}`"),
                ));
            }
        },
    };
    let p_out = plant.output_matrix().map_or(n, |d| d.nrows());

    let controller = controller::robot(
        cx,
        raw.controller.as_ref(),
        &controller::RobotPlant {
            model,
            default_a_m: plant.default_a_m(),
            measurement: &measurement,
            inputs: m,
        },
        controller_tables,
    )?;

    let (input_delay_s, predictor_delay_s) = delay::robot(cx, raw.delay.as_ref())?;
    let reference = reference::robot(cx, &raw.reference, p_out)?;

    // noise
    let noise = match &raw.noise {
        Some(nz) => {
            let nzr = nz.get_ref();
            let amplitude = cx.opt(&nzr.amplitude, "noise.amplitude", 0.0, Ctx::non_negative)?;
            let hold_s = cx.opt(&nzr.hold_s, "noise.hold_s", 0.01, Ctx::positive)?;
            let seed = match &nzr.seed {
                Some(s) if *s.get_ref() < 0 => {
                    return Err(cx.err(s.span(), "noise.seed", "must be ≥ 0"));
                }
                Some(s) => *s.get_ref() as u64,
                None => 0,
            };
            (amplitude > 0.0).then_some(HeldNoise {
                amplitude,
                hold_s,
                seed,
            })
        }
        None => None,
    };

    let d = SimOptions::default();
    let s = simulation::read(
        cx,
        Kind::Robot,
        raw.simulation.as_ref(),
        &Simulation {
            horizon_s: d.t_end,
            dt_out_s: d.dt_out,
            rtol: d.rtol,
            atol: d.atol,
            h_max_s: d.h_max,
            divergence_bound: d.divergence_bound,
            max_steps: d.max_steps,
            solver: d.solver,
            fixed_step_s: None,
        },
    )?;
    let simulation = SimOptions {
        t_end: s.horizon_s,
        dt_out: s.dt_out_s,
        rtol: s.rtol,
        atol: s.atol,
        h_max: s.h_max_s,
        divergence_bound: s.divergence_bound,
        max_steps: s.max_steps,
        solver: s.solver,
        fixed_step: s.fixed_step_s,
    };

    Ok(Scenario {
        name: cx.name(raw.name.as_ref(), model)?,
        description: raw
            .description
            .as_ref()
            .map_or_else(String::new, |d| d.get_ref().clone()),
        plant,
        initial_state,
        controller,
        input_delay_s,
        predictor_delay_s,
        reference,
        noise,
        input_form,
        simulation,
    })
}
