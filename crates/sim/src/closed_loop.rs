//! The closed loop as one DDE: plant, [`Controller`], reference, input and predictor
//! delays, measurement noise and the running maximum ‖r_t‖∞, wired into a [`DdeProblem`].
//!
//! State layout: `[plant state | controller state | running maximum m]` (a static controller such
//! as PD has no state). The running maximum
//! `m(t) = max_{τ ≤ t} ‖r(τ)‖∞` is a state component with zero derivative that is raised only
//! after accepted steps ([`DdeProblem::after_step`]); inside a step every stage uses
//! `max(m, ‖r(stage)‖∞)`, so rejected trial stages never raise it (SPEC 1).

use crate::controller::{Controller, ControllerInput};
use crate::noise::HeldNoise;
use crate::signal::Reference;
use lacs_dde::{DdeProblem, History};
use lacs_plants::{Channel, Measurement, Plant};
use nalgebra::DMatrix;

/// The loop's configuration besides the plant and the controller.
#[derive(Debug, Clone)]
pub struct LoopConfig {
    /// Input delay ε (s): the plant receives u(t − ε); u = 0 before t = 0 (Sec 2.5.5, (4.1)).
    pub input_delay_s: f64,
    /// Delay of the control term inside the state predictor (s), Sec 3.1; 0 = none.
    pub predictor_delay_s: f64,
    /// Λ of the sliding variable r = q̇_a − q̇_ad + Λ (q_a − q_ad) (2.49), one entry per channel
    /// (the dissertation's scalar λ is the case of equal entries; Sec 3.1 uses Λ = diag(3, 3, 1));
    /// unused for direct plants.
    pub lambda: Vec<f64>,
    /// Output matrix D (y = D r) for direct plants; `None` means y = r.
    pub output_matrix: Option<DMatrix<f64>>,
    /// The desired trajectory y_d(t) (direct plants) or q_ad(t) (Lagrangian plants).
    pub reference: Reference,
    /// Velocity (Lagrangian) or r (direct) measurement noise.
    pub noise: Option<HeldNoise>,
    /// How the (delayed) control reaches a Lagrangian plant.
    pub input_form: InputForm,
}

/// How the control u reaches a Lagrangian plant's joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InputForm {
    /// u is the joint torque, (2.1)/(2.50) (Chapter 2).
    #[default]
    Torque,
    /// The torque decomposition u_T = M(q)(A_m r + u) of (3.3) (Sec 3.1), so that
    /// ṙ = A_m r + u − f (3.4). M(q) is applied through the plant's model (for an arm on a moving
    /// platform: the collocated inertia seen by the actuated joints); A_m is the controller's.
    InertiaWeighted,
}

/// The closed-loop DDE of a plant and any [`Controller`].
// The controller is a trait object. On the Chapter 4 benchmark a type parameter saved 0.25 % of
// the instructions against the same generic loop over `dyn Controller`, and this non-generic loop
// (compiled once, here) runs 1.4–1.7 % fewer than either; a type parameter would also make every
// caller generic.
pub struct ClosedLoop {
    plant: Box<dyn Plant>,
    controller: Box<dyn Controller>,
    /// Total length of the controller's signals ([`Controller::signals`]).
    signals_len: usize,
    /// A_m row-major, for the (3.3) input form (empty for the torque form).
    a_m_rows: Vec<f64>,
    /// Scratch of the (3.3) input form: v = A_m r + u, τ(v), τ(0).
    weighted: Vec<f64>,
    config: LoopConfig,
    measurement: Measurement,
    x0_plant: Vec<f64>,
    np: usize,
    nc: usize,
    // scratch
    past: Vec<f64>,
    r: Vec<f64>,
    y: Vec<f64>,
    yd: Vec<f64>,
    yd_dot: Vec<f64>,
    u_now: Vec<f64>,
    u_plant: Vec<f64>,
    u_pred: Vec<f64>,
    d_rows: Vec<f64>,
}

/// A wiring error: dimensions of plant, controller and reference disagree.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("closed loop: {0}")]
pub struct WiringError(pub String);

impl ClosedLoop {
    /// Wires a plant (with its initial state) to a controller: the controller's own checks
    /// ([`Controller::wire`]) first, then the initial state, the output matrix D, Λ, the
    /// reference and the input form.
    ///
    /// # Errors
    /// A [`WiringError`] when dimensions of plant, controller and reference disagree, or the
    /// controller cannot drive the plant.
    pub fn new(
        plant: Box<dyn Plant>,
        x0_plant: Vec<f64>,
        mut controller: Box<dyn Controller>,
        config: LoopConfig,
    ) -> Result<Self, WiringError> {
        controller.wire(plant.as_ref(), &x0_plant, &config)?;
        let measurement = plant.measurement();
        let n = measurement.r_dim();
        let np = plant.state_dim();
        if x0_plant.len() != np {
            return Err(WiringError(format!(
                "initial state has {} entries, the plant {} has {np}",
                x0_plant.len(),
                plant.name()
            )));
        }
        let p = match (&measurement, &config.output_matrix) {
            (Measurement::Direct { .. }, Some(d)) => {
                if d.ncols() != n {
                    return Err(WiringError(format!(
                        "output matrix D has {} columns, r has {n}",
                        d.ncols()
                    )));
                }
                d.nrows()
            }
            _ => n,
        };
        if matches!(measurement, Measurement::Lagrangian { .. }) && config.lambda.len() != n {
            return Err(WiringError(format!(
                "Λ has {} entries, the plant has {n} channels",
                config.lambda.len()
            )));
        }
        if config.reference.dim() != p {
            return Err(WiringError(format!(
                "reference has {} channels, the output has {p}",
                config.reference.dim()
            )));
        }
        let d_rows = match &config.output_matrix {
            Some(d) => d.transpose().as_slice().to_vec(),
            None => DMatrix::<f64>::identity(n, n).as_slice().to_vec(),
        };
        let (nc, m) = (controller.state_dim(), controller.input_dim());
        let a_m_rows = match (controller.desired_dynamics(), config.input_form) {
            (_, InputForm::Torque) => Vec::new(),
            (Some(a_m), InputForm::InertiaWeighted) => {
                if !matches!(measurement, Measurement::Lagrangian { .. }) {
                    return Err(WiringError(
                        "the (3.3) input form u_T = M(q)(A_m r + u) needs a Lagrangian plant"
                            .into(),
                    ));
                }
                let accel = vec![0.0; m];
                let mut tau = vec![0.0; m];
                plant
                    .model_torque(0.0, &x0_plant, &accel, &mut tau)
                    .map_err(|e| {
                        WiringError(format!("the (3.3) input form needs the plant's model: {e}"))
                    })?;
                a_m.transpose().as_slice().to_vec()
            }
            (None, InputForm::InertiaWeighted) => {
                return Err(WiringError(format!(
                    "the (3.3) input form needs a controller designed for ṙ = A_m r + u − f \
                     (the adaptive controller), not {}",
                    controller.name()
                )));
            }
        };
        let signals_len = controller.signals().iter().map(|s| s.len).sum();
        Ok(Self {
            signals_len,
            a_m_rows,
            weighted: vec![0.0; 3 * m],
            past: vec![0.0; np + nc + 1],
            r: vec![0.0; n],
            y: vec![0.0; p],
            yd: vec![0.0; p],
            yd_dot: vec![0.0; p],
            u_now: vec![0.0; m],
            u_plant: vec![0.0; m],
            u_pred: vec![0.0; m],
            d_rows,
            plant,
            controller,
            config,
            measurement,
            x0_plant,
            np,
            nc,
        })
    }

    /// Replaces `u_plant` by u_T = M(q)(A_m r + u) (3.3), with M(q) v = τ(v) − τ(0) from the
    /// plant's model torque (collocated accelerations v). A model failure gives NaN torques, which
    /// the integrator reports as divergence.
    fn inertia_weighted_torque(&mut self, t: f64, xp: &[f64]) {
        let m = self.u_plant.len();
        let (v, rest) = self.weighted.split_at_mut(m);
        let (tau_v, tau_0) = rest.split_at_mut(m);
        for (i, (vi, ui)) in v.iter_mut().zip(&self.u_plant).enumerate() {
            let row = &self.a_m_rows[i * m..(i + 1) * m];
            *vi = ui + row.iter().zip(&self.r).map(|(a, r)| a * r).sum::<f64>();
        }
        let ok = self.plant.model_torque(t, xp, v, tau_v).is_ok() && {
            v.fill(0.0);
            self.plant.model_torque(t, xp, v, tau_0).is_ok()
        };
        for ((u, tv), t0) in self.u_plant.iter_mut().zip(tau_v.iter()).zip(tau_0.iter()) {
            *u = if ok { tv - t0 } else { f64::NAN };
        }
    }

    /// [`ClosedLoop::tracking`] at (t, x) into the loop's own scratch `r`, `yd`, `yd_dot`.
    fn track(&mut self, t: f64, x: &[f64]) {
        Self::tracking(
            &self.measurement,
            &self.config,
            t,
            x,
            &mut self.r,
            &mut self.yd,
            &mut self.yd_dot,
        );
    }

    /// The plant.
    pub fn plant(&self) -> &dyn Plant {
        self.plant.as_ref()
    }

    /// The controller.
    pub fn controller(&self) -> &dyn Controller {
        self.controller.as_ref()
    }

    /// The configuration.
    pub fn config(&self) -> &LoopConfig {
        &self.config
    }

    /// Length of r.
    pub fn r_dim(&self) -> usize {
        self.r.len()
    }

    /// Number of outputs y.
    pub fn output_dim(&self) -> usize {
        self.y.len()
    }

    /// Number of control inputs.
    pub fn input_dim(&self) -> usize {
        self.u_now.len()
    }

    /// Range of the plant state inside the loop state.
    pub fn plant_range(&self) -> std::ops::Range<usize> {
        0..self.np
    }

    /// Range of the controller state inside the loop state.
    pub fn controller_range(&self) -> std::ops::Range<usize> {
        self.np..self.np + self.nc
    }

    /// Index of the running maximum ‖r_t‖∞ in the loop state.
    pub fn running_max_index(&self) -> usize {
        self.np + self.nc
    }

    /// The integrator breakpoints the loop needs on [t0, t_end): the noise hold boundaries.
    pub fn breakpoints(&self, t0: f64, t_end: f64) -> Vec<f64> {
        self.config
            .noise
            .as_ref()
            .map(|n| n.breakpoints(t0, t_end))
            .unwrap_or_default()
    }

    /// The tracking vector r at time t from a loop state (with the measurement noise at t),
    /// written into `r`; also writes y_d(t) into `yd`.
    fn tracking(
        measurement: &Measurement,
        config: &LoopConfig,
        t: f64,
        x: &[f64],
        r: &mut [f64],
        yd: &mut [f64],
        yd_dot: &mut [f64],
    ) {
        match measurement {
            Measurement::Direct { dim } => {
                config.reference.value(t, yd);
                r.copy_from_slice(&x[..*dim]);
                if let Some(n) = &config.noise {
                    for (i, ri) in r.iter_mut().enumerate() {
                        *ri += n.sample(t, i);
                    }
                }
            }
            Measurement::Lagrangian { channels } => {
                config.reference.value_and_derivative(t, yd, yd_dot);
                for (i, ch) in channels.iter().enumerate() {
                    let noise = config.noise.as_ref().map_or(0.0, |n| n.sample(t, i));
                    r[i] = match *ch {
                        Channel::Position { q, qd } => {
                            x[qd] + noise - yd_dot[i] + config.lambda[i] * (x[q] - yd[i])
                        }
                        Channel::Rate { v } => x[v] + noise - yd[i],
                    };
                }
            }
        }
    }

    /// Signals at time t from a loop state: r, y, y_d, the commanded control u(t) (the
    /// controller output before any input delay) and the controller's own signals
    /// ([`Controller::signals`]), for outputs and metrics.
    pub fn signals(&mut self, t: f64, x: &[f64]) -> Signals {
        self.track(t, x);
        self.output(x);
        let (np, nc) = (self.np, self.nc);
        let r_max = x[np + nc].max(inf_norm(&self.r));
        let input = ControllerInput {
            t,
            x_plant: &x[..np],
            xc: &x[np..np + nc],
            r: &self.r,
            r_max,
            y_d: &self.yd,
            plant: self.plant.as_ref(),
            config: &self.config,
        };
        self.controller.control(&input, &mut self.u_now);
        let mut controller = vec![0.0; self.signals_len];
        self.controller.write_signals(&input, &mut controller);
        Signals {
            r: self.r.clone(),
            y: self.y.clone(),
            y_d: self.yd.clone(),
            u: self.u_now.clone(),
            controller,
            r_max,
        }
    }

    /// y from the loop state: D r (direct plants, noise-free) or the channel outputs q_a / v
    /// (Lagrangian plants).
    fn output(&mut self, x: &[f64]) {
        match &self.measurement {
            Measurement::Direct { dim } => {
                for (i, yi) in self.y.iter_mut().enumerate() {
                    *yi = (0..*dim).map(|j| self.d_rows[i * dim + j] * x[j]).sum();
                }
            }
            Measurement::Lagrangian { channels } => {
                for (yi, ch) in self.y.iter_mut().zip(channels) {
                    *yi = x[ch.output_index()];
                }
            }
        }
    }

    /// The control commanded at a past time `tp` (0 before t = 0), from the dense history.
    fn past_control(&mut self, tp: f64, history: &dyn History, out_is_plant: bool) {
        let out = if out_is_plant {
            &mut self.u_plant
        } else {
            &mut self.u_pred
        };
        if tp < 0.0 {
            out.fill(0.0);
            return;
        }
        history.state(tp, &mut self.past);
        let mut r = std::mem::take(&mut self.r);
        let mut yd = std::mem::take(&mut self.yd);
        let mut yd_dot = std::mem::take(&mut self.yd_dot);
        Self::tracking(
            &self.measurement,
            &self.config,
            tp,
            &self.past,
            &mut r,
            &mut yd,
            &mut yd_dot,
        );
        let (np, nc) = (self.np, self.nc);
        let input = ControllerInput {
            t: tp,
            x_plant: &self.past[..np],
            xc: &self.past[np..np + nc],
            r: &r,
            r_max: self.past[np + nc].max(inf_norm(&r)),
            y_d: &yd,
            plant: self.plant.as_ref(),
            config: &self.config,
        };
        self.controller.control(&input, out);
        self.r = r;
        self.yd = yd;
        self.yd_dot = yd_dot;
    }
}

/// Signals of the loop at one time (see [`ClosedLoop::signals`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Signals {
    /// Tracking vector r (with measurement noise).
    pub r: Vec<f64>,
    /// Output y.
    pub y: Vec<f64>,
    /// Desired output y_d.
    pub y_d: Vec<f64>,
    /// Commanded control u(t).
    pub u: Vec<f64>,
    /// The controller's signals ([`Controller::signals`]), concatenated in their order.
    pub controller: Vec<f64>,
    /// Running maximum ‖r_t‖∞.
    pub r_max: f64,
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

impl DdeProblem for ClosedLoop {
    fn dim(&self) -> usize {
        self.np + self.nc + 1
    }

    fn delays(&self) -> Vec<f64> {
        [self.config.input_delay_s, self.config.predictor_delay_s]
            .into_iter()
            .filter(|&d| d > 0.0)
            .collect()
    }

    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out[..self.np].copy_from_slice(&self.x0_plant);
        let mut r = vec![0.0; self.r.len()];
        let mut yd = vec![0.0; self.yd.len()];
        let mut yd_dot = vec![0.0; self.yd.len()];
        Self::tracking(
            &self.measurement,
            &self.config,
            0.0,
            out,
            &mut r,
            &mut yd,
            &mut yd_dot,
        );
        self.controller
            .initial_state(&r, &mut out[self.np..self.np + self.nc]);
        out[self.np + self.nc] = inf_norm(&r);
    }

    fn rhs(&mut self, t: f64, x: &[f64], history: &dyn History, dx: &mut [f64]) {
        let (np, nc) = (self.np, self.nc);
        self.track(t, x);
        let r_max = x[np + nc].max(inf_norm(&self.r));
        let input = ControllerInput {
            t,
            x_plant: &x[..np],
            xc: &x[np..np + nc],
            r: &self.r,
            r_max,
            y_d: &self.yd,
            plant: self.plant.as_ref(),
            config: &self.config,
        };
        self.controller.control(&input, &mut self.u_now);
        let (eps, d_p) = (self.config.input_delay_s, self.config.predictor_delay_s);
        // Without a predictor the predictor delay does not apply.
        let d_p = if self.controller.has_predictor() {
            d_p
        } else {
            0.0
        };
        if eps > 0.0 {
            self.past_control(t - eps, history, true);
        } else {
            self.u_plant.copy_from_slice(&self.u_now);
        }
        if d_p > 0.0 {
            self.past_control(t - d_p, history, false);
        } else {
            self.u_pred.copy_from_slice(&self.u_now);
        }
        // `past_control` reuses the scratch for r and y_d: recompute them at t.
        if eps > 0.0 || d_p > 0.0 {
            self.track(t, x);
        }
        if self.config.input_form == InputForm::InertiaWeighted {
            self.inertia_weighted_torque(t, &x[..np]);
        }
        self.plant.rhs(t, &x[..np], &self.u_plant, &mut dx[..np]);
        let input = ControllerInput {
            t,
            x_plant: &x[..np],
            xc: &x[np..np + nc],
            r: &self.r,
            r_max,
            y_d: &self.yd,
            plant: self.plant.as_ref(),
            config: &self.config,
        };
        self.controller
            .derivative(&input, &self.u_pred, &mut dx[np..np + nc]);
        dx[np + nc] = 0.0;
    }

    fn after_step(&mut self, t: f64, x: &mut [f64]) -> bool {
        self.track(t, x);
        let idx = self.np + self.nc;
        let norm = inf_norm(&self.r);
        if norm > x[idx] {
            x[idx] = norm;
            true
        } else {
            false
        }
    }

    /// The controller's stiff blocks ([`Controller::stiff_blocks`], e.g. θ̂ and σ̂ of the
    /// adaptive controller), placed after the plant state.
    fn stiff_blocks(&self) -> Vec<std::ops::Range<usize>> {
        self.controller
            .stiff_blocks()
            .into_iter()
            .map(|b| self.np + b.start..self.np + b.end)
            .collect()
    }

    /// The controller's estimate on its stiff blocks ([`Controller::stiff_jacobian`]) at r(t)
    /// and ‖r_t‖∞.
    fn jacobian_estimate(&mut self, t: f64, x: &[f64], _history: &dyn History, blocks: &mut [f64]) {
        self.track(t, x);
        let (np, nc) = (self.np, self.nc);
        let input = ControllerInput {
            t,
            x_plant: &x[..np],
            xc: &x[np..np + nc],
            r: &self.r,
            r_max: x[np + nc].max(inf_norm(&self.r)),
            y_d: &self.yd,
            plant: self.plant.as_ref(),
            config: &self.config,
        };
        self.controller.stiff_jacobian(&input, blocks);
    }

    fn monitor_norm(&self, _t: f64, x: &[f64]) -> f64 {
        match &self.measurement {
            Measurement::Direct { dim } => inf_norm(&x[..*dim]),
            Measurement::Lagrangian { channels } => channels
                .iter()
                .fold(0.0, |m, ch| m.max(x[ch.output_index()].abs())),
        }
    }
}
