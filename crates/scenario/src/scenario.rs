//! A validated scenario: everything needed to build and run one closed loop.

pub use crate::catalog::PlantSpec;
use crate::ctx::Ctx;
use crate::error::ScenarioError;
use crate::schema::{RawScenario, RawSignal, RawVector};
use lacs_control::adaptive::{
    AdaptiveController, AdaptiveParams, Variant, default_a_sp, reference_gain,
};
use lacs_control::filter::LowPassFilter;
use lacs_control::lyapunov::is_hurwitz;
use lacs_plants::{Channel, Measurement};
use lacs_sim::{
    Baseline, BaselineKind, ClosedLoop, HeldNoise, InputForm, LoopConfig, Reference, Signal,
    SimOptions, Solver,
};
use nalgebra::DMatrix;
use std::ops::Range;
use toml::Spanned;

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
        if let ControllerKind::Baseline(baseline) = &c.kind {
            let config = LoopConfig {
                input_delay_s: self.input_delay_s,
                predictor_delay_s: self.predictor_delay_s,
                lambda: c.lambda.clone(),
                output_matrix: self.plant.output_matrix(),
                reference: self.reference.clone(),
                noise: self.noise.clone(),
                input_form: self.input_form,
            };
            return ClosedLoop::new(
                plant,
                self.initial_state.clone(),
                baseline.controller(),
                config,
            )
            .map_err(|e| BuildError(e.to_string()));
        }
        let b = self.plant.input_matrix(plant.input_dim());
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
        let controller = AdaptiveController::new(params).map_err(|e| BuildError(e.to_string()))?;
        let config = LoopConfig {
            input_delay_s: self.input_delay_s,
            predictor_delay_s: self.predictor_delay_s,
            lambda: c.lambda.clone(),
            output_matrix: self.plant.output_matrix(),
            reference: self.reference.clone(),
            noise: self.noise.clone(),
            input_form: self.input_form,
        };
        ClosedLoop::new(
            plant,
            self.initial_state.clone(),
            Box::new(controller),
            config,
        )
        .map_err(|e| BuildError(e.to_string()))
    }
}

/// Validates a parsed file whose plant section the catalog entry `plant` has already read.
pub(crate) fn validate(
    raw: &RawScenario,
    plant: PlantSpec,
    cx: &Ctx,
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

    // controller
    let default_ctrl = Default::default();
    let (c, c_span) = match &raw.controller {
        Some(c) => (c.get_ref(), c.span()),
        None => (&default_ctrl, 0..0),
    };
    let variant = match &c.variant {
        None => Variant::Filtered,
        Some(s) => match s.get_ref().as_str() {
            "filtered" => Variant::Filtered,
            "model-reference" => Variant::ModelReference,
            other => {
                return Err(cx.err(
                    s.span(),
                    "controller.variant",
                    format!("must be `filtered` or `model-reference`, got `{other}`"),
                ));
            }
        },
    };
    let gamma = cx.opt(&c.gamma, "controller.gamma", 1e5, Ctx::positive)?;
    let a_m = match (&c.a_m, plant.default_a_m()) {
        (Some(a), _) => cx.matrix(a, "controller.a_m", n)?,
        (None, Some(a_m)) => a_m,
        (None, None) => {
            return Err(cx.err(
                c_span.clone(),
                "controller.a_m",
                format!("model `{model}` has no default A_m: give `a_m`"),
            ));
        }
    };
    if !is_hurwitz(&a_m) {
        let span = c.a_m.as_ref().map_or(c_span.clone(), |a| a.span());
        return Err(cx.err(
            span,
            "controller.a_m",
            "A_m must be Hurwitz (all eigenvalues in the open left half-plane)",
        ));
    }
    let a_sp = match &c.a_sp {
        Some(a) => {
            let mat = cx.matrix(a, "controller.a_sp", n)?;
            if !is_hurwitz(&mat) {
                return Err(cx.err(
                    a.span(),
                    "controller.a_sp",
                    "A_sp must be Hurwitz (all eigenvalues in the open left half-plane)",
                ));
            }
            Some(mat)
        }
        None => None,
    };
    let theta_b = cx.opt(&c.theta_b, "controller.theta_b", 100.0, Ctx::positive)?;
    let sigma_b = cx.opt(&c.sigma_b, "controller.sigma_b", 100.0, Ctx::positive)?;
    let eps = cx.opt(&c.eps, "controller.eps", 0.1, Ctx::positive)?;
    if eps >= theta_b.min(sigma_b) {
        let span = c.eps.as_ref().map_or(c_span.clone(), |s| s.span());
        return Err(cx.err(
            span,
            "controller.eps",
            format!(
                "must be smaller than θ_b and σ_b ({})",
                theta_b.min(sigma_b)
            ),
        ));
    }
    let filter = match &c.filter {
        Some(f) => {
            let fr = f.get_ref();
            let num = cx.vector(&fr.num, "controller.filter.num", fr.num.get_ref().len())?;
            let den = cx.vector(&fr.den, "controller.filter.den", fr.den.get_ref().len())?;
            if let Err(e) = LowPassFilter::from_transfer_function(&num, &den) {
                return Err(cx.err(f.span(), "controller.filter", e.to_string()));
            }
            FilterSpec::TransferFunction { num, den }
        }
        None => FilterSpec::FirstOrder {
            bandwidth: cx.opt(
                &c.bandwidth_rad_s,
                "controller.bandwidth_rad_s",
                10.0,
                Ctx::positive,
            )?,
        },
    };
    let lambda = match &c.lambda {
        None => vec![2.0; n],
        Some(v) => {
            let vals = match v.get_ref() {
                RawVector::Scalar(x) => vec![*x; n],
                RawVector::Full(x) => x.clone(),
            };
            if vals.len() != n {
                return Err(cx.err(
                    v.span(),
                    "controller.lambda",
                    format!(
                        "must have {n} entries (one per channel) or be one number, got {}",
                        vals.len()
                    ),
                ));
            }
            if let Some(bad) = vals.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
                return Err(cx.err(
                    v.span(),
                    "controller.lambda",
                    format!("entries must be finite and > 0, got {bad}"),
                ));
            }
            vals
        }
    };
    let reference_gain = match &c.reference_gain {
        Some(b) if *b.get_ref() && lagrangian => {
            return Err(cx.err(
                b.span(),
                "controller.reference_gain",
                "the K_d y_d term applies to Chapter 4 plants only",
            ));
        }
        Some(b) => *b.get_ref(),
        None => !lagrangian,
    };
    if let (Some(l), false) = (&c.lambda, lagrangian) {
        return Err(cx.err(
            l.span(),
            "controller.lambda",
            "λ applies to Lagrangian plants only",
        ));
    }
    let theta0 = match &c.theta0 {
        Some(v) => cx.vector(v, "controller.theta0", m)?,
        None => vec![0.0; m],
    };
    let sigma0 = match &c.sigma0 {
        Some(v) => cx.vector(v, "controller.sigma0", m)?,
        None => vec![0.0; m],
    };
    for (v, b, key, raw_v) in [
        (&theta0, theta_b, "controller.theta0", &c.theta0),
        (&sigma0, sigma_b, "controller.sigma0", &c.sigma0),
    ] {
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm > b {
            let span = raw_v.as_ref().map_or(c_span.clone(), |s| s.span());
            return Err(cx.err(
                span,
                key,
                format!("initial estimate has norm {norm}, above its bound {b}"),
            ));
        }
    }
    let kind = controller_kind(cx, c, &c_span, &measurement, &a_m, &lambda)?;
    let controller = ControllerSpec {
        kind,
        variant,
        gamma,
        a_m,
        a_sp,
        theta_b,
        sigma_b,
        eps,
        filter,
        lambda,
        reference_gain,
        theta0,
        sigma0,
    };

    // delays
    let (input_delay_s, predictor_delay_s) = match &raw.delay {
        Some(d) => {
            let d = d.get_ref();
            (
                cx.opt(&d.input_s, "delay.input_s", 0.0, Ctx::non_negative)?,
                cx.opt(&d.predictor_s, "delay.predictor_s", 0.0, Ctx::non_negative)?,
            )
        }
        None => (0.0, 0.0),
    };

    // reference
    let rr = raw.reference.get_ref();
    let reference = match (&rr.values, &rr.channels) {
        (Some(v), None) => Reference::constant(&cx.vector(v, "reference.values", p_out)?),
        (None, Some(ch)) => {
            if ch.get_ref().len() != p_out {
                return Err(cx.err(
                    ch.span(),
                    "reference.channels",
                    format!(
                        "must have {p_out} channels (one per output), got {}",
                        ch.get_ref().len()
                    ),
                ));
            }
            let channels = ch
                .get_ref()
                .iter()
                .enumerate()
                .map(|(i, s)| signal(cx, s, i))
                .collect::<Result<Vec<_>, _>>()?;
            Reference { channels }
        }
        _ => {
            return Err(cx.err(
                raw.reference.span(),
                "reference",
                "give exactly one of `values` (a constant) or `channels` (one signal per output)",
            ));
        }
    };

    let reference = match &rr.alpha {
        Some(a) => reference.scaled(cx.finite(a, "reference.alpha")?),
        None => reference,
    };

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

    // simulation
    let d = SimOptions::default();
    let default_sim = Default::default();
    let s = raw
        .simulation
        .as_ref()
        .map_or(&default_sim, |s| s.get_ref());
    let divergence_bound = match &s.divergence_bound {
        Some(v) if v.get_ref().is_nan() || *v.get_ref() <= 0.0 => {
            return Err(cx.err(
                v.span(),
                "simulation.divergence_bound",
                "must be > 0 (inf allowed)",
            ));
        }
        Some(v) => *v.get_ref(),
        None => d.divergence_bound,
    };
    let simulation = SimOptions {
        t_end: cx.opt(&s.horizon_s, "simulation.horizon_s", d.t_end, Ctx::positive)?,
        dt_out: cx.opt(&s.dt_out_s, "simulation.dt_out_s", d.dt_out, Ctx::positive)?,
        rtol: cx.opt(&s.rtol, "simulation.rtol", d.rtol, Ctx::positive)?,
        atol: cx.opt(&s.atol, "simulation.atol", d.atol, Ctx::positive)?,
        h_max: cx.opt(&s.h_max_s, "simulation.h_max_s", d.h_max, Ctx::positive)?,
        divergence_bound,
        max_steps: match &s.max_steps {
            None => d.max_steps,
            Some(v) if *v.get_ref() > 0 => *v.get_ref() as usize,
            Some(v) => return Err(cx.err(v.span(), "simulation.max_steps", "must be > 0")),
        },
        solver: match &s.solver {
            None => Solver::Auto,
            Some(v) => match v.get_ref().as_str() {
                "dormand-prince" => Solver::DormandPrince45,
                "rodas4" => Solver::Rodas4,
                "rosenbrock-w" => Solver::RosenbrockW,
                "auto" => Solver::Auto,
                other => {
                    return Err(cx.err(
                        v.span(),
                        "simulation.solver",
                        format!(
                            "must be `auto`, `dormand-prince`, `rosenbrock-w` or `rodas4`, got `{other}`"
                        ),
                    ));
                }
            },
        },
        fixed_step: match &s.fixed_step_s {
            Some(h) => Some(cx.positive(h, "simulation.fixed_step_s")?),
            None => None,
        },
    };
    if simulation.dt_out > simulation.t_end {
        let span = s.dt_out_s.as_ref().map_or(0..0, |v| v.span());
        return Err(cx.err(span, "simulation.dt_out_s", "must not exceed the horizon"));
    }

    Ok(Scenario {
        name: raw
            .name
            .as_ref()
            .map_or_else(|| model.to_string(), |n| n.get_ref().clone()),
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

/// `[controller] kind`, `kp`, `kd`: the adaptive controller, or a baseline whose gains default
/// (computed torque only) to the error poles of the adaptive design's reference system: with
/// r = ė + λ e (2.49) and ṙ = a r (a the diagonal of A_m), e obeys (s + λ)(s − a) e = 0, so
/// K_d = λ − a, K_p = −λ a; a rate channel (r = e_v) gets K_d = −a.
fn controller_kind(
    cx: &Ctx,
    c: &crate::schema::RawController,
    c_span: &Range<usize>,
    measurement: &Measurement,
    a_m: &DMatrix<f64>,
    lambda: &[f64],
) -> Result<ControllerKind, ScenarioError> {
    let kind = match &c.kind {
        None => None,
        Some(s) => match s.get_ref().as_str() {
            "adaptive" => None,
            "pd" => Some(BaselineKind::Pd),
            "computed-torque" => Some(BaselineKind::ComputedTorque),
            other => {
                return Err(cx.err(
                    s.span(),
                    "controller.kind",
                    format!("must be `adaptive`, `pd` or `computed-torque`, got `{other}`"),
                ));
            }
        },
    };
    let Some(kind) = kind else {
        for (v, key) in [(&c.kp, "controller.kp"), (&c.kd, "controller.kd")] {
            if let Some(v) = v {
                return Err(cx.err(
                    v.span(),
                    key,
                    "applies to `kind = \"pd\"` or `kind = \"computed-torque\"` only",
                ));
            }
        }
        return Ok(ControllerKind::Adaptive);
    };
    let Measurement::Lagrangian { channels } = measurement else {
        let span = c.kind.as_ref().map_or(c_span.clone(), |s| s.span());
        return Err(cx.err(
            span,
            "controller.kind",
            format!(
                "the `{}` baseline applies to robot plants only",
                kind.name()
            ),
        ));
    };
    let n = channels.len();
    let gains =
        |v: &Option<Spanned<RawVector>>, key: &str| -> Result<Option<Vec<f64>>, ScenarioError> {
            let Some(v) = v else { return Ok(None) };
            let vals = match v.get_ref() {
                RawVector::Scalar(x) => vec![*x; n],
                RawVector::Full(x) => x.clone(),
            };
            if vals.len() != n {
                return Err(cx.err(
                    v.span(),
                    key,
                    format!(
                        "must have {n} entries (one per channel) or be one number, got {}",
                        vals.len()
                    ),
                ));
            }
            if let Some(bad) = vals.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
                return Err(cx.err(
                    v.span(),
                    key,
                    format!("entries must be finite and ≥ 0, got {bad}"),
                ));
            }
            Ok(Some(vals))
        };
    let (kp, kd) = (
        gains(&c.kp, "controller.kp")?,
        gains(&c.kd, "controller.kd")?,
    );
    let (kp, kd) = match (kp, kd, kind) {
        (Some(kp), Some(kd), _) => (kp, kd),
        (kp, kd, BaselineKind::ComputedTorque) => {
            let a: Vec<f64> = (0..n).map(|i| a_m[(i, i)]).collect();
            let rate = |i: usize| matches!(channels[i], Channel::Rate { .. });
            let kp = kp.unwrap_or_else(|| {
                (0..n)
                    .map(|i| if rate(i) { 0.0 } else { -lambda[i] * a[i] })
                    .collect()
            });
            let kd = kd.unwrap_or_else(|| {
                (0..n)
                    .map(|i| if rate(i) { -a[i] } else { lambda[i] - a[i] })
                    .collect()
            });
            (kp, kd)
        }
        (kp, _, BaselineKind::Pd) => {
            let key = if kp.is_none() {
                "controller.kp"
            } else {
                "controller.kd"
            };
            let span = c.kind.as_ref().map_or(c_span.clone(), |s| s.span());
            return Err(cx.err(
                span,
                key,
                "the PD baseline needs `kp` and `kd` (N m/rad and N m s/rad per channel)",
            ));
        }
    };
    Ok(ControllerKind::Baseline(Baseline { kind, kp, kd }))
}

fn signal(cx: &Ctx, s: &Spanned<RawSignal>, i: usize) -> Result<Signal, ScenarioError> {
    let r = s.get_ref();
    let key = |k: &str| format!("reference.channels[{i}].{k}");
    let need = |v: &Option<Spanned<f64>>, k: &str| -> Result<f64, ScenarioError> {
        match v {
            Some(v) => cx.finite(v, &key(k)),
            None => Err(cx.err(
                s.span(),
                &key(k),
                format!("`{}` signals need `{k}`", r.kind.get_ref()),
            )),
        }
    };
    let or0 = |v: &Option<Spanned<f64>>, k: &str| -> Result<f64, ScenarioError> {
        v.as_ref().map_or(Ok(0.0), |v| cx.finite(v, &key(k)))
    };
    let allowed: &[&str] = match r.kind.get_ref().as_str() {
        "constant" => &["value"],
        "sine" | "cosine" => &["amplitude", "freq_rad_s", "phase_rad", "offset"],
        "growing-sine" => &["amplitude", "rate_1_s", "freq_rad_s"],
        "ramp" => &["slope", "offset"],
        "sum" => &["terms"],
        other => {
            return Err(cx.err(
                r.kind.span(),
                &key("kind"),
                format!("unknown signal kind `{other}`; known: constant, sine, cosine, growing-sine, ramp, sum"),
            ));
        }
    };
    for (name, present) in [
        ("value", r.value.is_some()),
        ("amplitude", r.amplitude.is_some()),
        ("freq_rad_s", r.freq_rad_s.is_some()),
        ("phase_rad", r.phase_rad.is_some()),
        ("offset", r.offset.is_some()),
        ("rate_1_s", r.rate_1_s.is_some()),
        ("slope", r.slope.is_some()),
        ("terms", r.terms.is_some()),
    ] {
        if present && !allowed.contains(&name) {
            return Err(cx.err(
                s.span(),
                &key(name),
                format!(
                    "`{}` signals take only {}",
                    r.kind.get_ref(),
                    allowed.join(", ")
                ),
            ));
        }
    }
    Ok(match r.kind.get_ref().as_str() {
        "constant" => Signal::Constant(need(&r.value, "value")?),
        "sine" | "cosine" => {
            let shift = if r.kind.get_ref() == "cosine" {
                std::f64::consts::FRAC_PI_2
            } else {
                0.0
            };
            Signal::Sine {
                amplitude: need(&r.amplitude, "amplitude")?,
                freq: need(&r.freq_rad_s, "freq_rad_s")?,
                phase: or0(&r.phase_rad, "phase_rad")? + shift,
                offset: or0(&r.offset, "offset")?,
            }
        }
        "sum" => match &r.terms {
            Some(terms) if !terms.is_empty() => Signal::Sum(
                terms
                    .iter()
                    .map(|t| signal(cx, t, i))
                    .collect::<Result<Vec<_>, _>>()?,
            ),
            _ => {
                return Err(cx.err(
                    s.span(),
                    &key("terms"),
                    "`sum` signals need a non-empty `terms` array",
                ));
            }
        },
        "growing-sine" => Signal::GrowingSine {
            amplitude: need(&r.amplitude, "amplitude")?,
            rate: need(&r.rate_1_s, "rate_1_s")?,
            freq: need(&r.freq_rad_s, "freq_rad_s")?,
        },
        _ => Signal::Ramp {
            slope: need(&r.slope, "slope")?,
            offset: or0(&r.offset, "offset")?,
        },
    })
}
