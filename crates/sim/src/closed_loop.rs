//! The closed loop as one DDE: plant, adaptive controller, reference, input and predictor delays,
//! measurement noise and the running maximum ‖r_t‖∞, wired into a [`DdeProblem`].
//!
//! State layout: `[plant state | controller state | running maximum m]`. The running maximum
//! `m(t) = max_{τ ≤ t} ‖r(τ)‖∞` is a state component with zero derivative that is raised only
//! after accepted steps ([`DdeProblem::after_step`]); inside a step every stage uses
//! `max(m, ‖r(stage)‖∞)`, so rejected trial stages never raise it (SPEC 1).

use crate::noise::HeldNoise;
use crate::signal::Reference;
use lacs_control::adaptive::AdaptiveController;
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
}

/// The closed-loop DDE.
pub struct ClosedLoop {
    plant: Box<dyn Plant>,
    controller: AdaptiveController,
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
    /// Wires a plant (with its initial state) to a controller.
    pub fn new(
        plant: Box<dyn Plant>,
        x0_plant: Vec<f64>,
        controller: AdaptiveController,
        config: LoopConfig,
    ) -> Result<Self, WiringError> {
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
        if controller.n() != n {
            return Err(WiringError(format!(
                "controller works on r of length {}, the plant measures {n}",
                controller.n()
            )));
        }
        if controller.m() != plant.input_dim() {
            return Err(WiringError(format!(
                "controller has {} inputs, the plant {} takes {}",
                controller.m(),
                plant.name(),
                plant.input_dim()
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
        let nc = controller.state_dim();
        let m = controller.m();
        Ok(Self {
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

    /// The plant.
    pub fn plant(&self) -> &dyn Plant {
        self.plant.as_ref()
    }

    /// The controller.
    pub fn controller(&self) -> &AdaptiveController {
        &self.controller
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
        config.reference.value(t, yd);
        match measurement {
            Measurement::Direct { dim } => {
                r.copy_from_slice(&x[..*dim]);
                if let Some(n) = &config.noise {
                    for (i, ri) in r.iter_mut().enumerate() {
                        *ri += n.sample(t, i);
                    }
                }
            }
            Measurement::Lagrangian { channels } => {
                config.reference.derivative(t, yd_dot);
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

    /// Signals at time t from a loop state: r, y, y_d and the commanded control u(t) (the
    /// controller output before any input delay), for outputs and metrics.
    pub fn signals(&mut self, t: f64, x: &[f64]) -> Signals {
        Self::tracking(
            &self.measurement,
            &self.config,
            t,
            x,
            &mut self.r,
            &mut self.yd,
            &mut self.yd_dot,
        );
        self.output(x);
        let xc = &x[self.controller_range()];
        let r_max = x[self.running_max_index()].max(inf_norm(&self.r));
        self.controller
            .control(xc, r_max, &self.yd, &mut self.u_now);
        let mut r_tilde = vec![0.0; self.r.len()];
        self.controller.prediction_error(xc, &self.r, &mut r_tilde);
        Signals {
            r: self.r.clone(),
            y: self.y.clone(),
            y_d: self.yd.clone(),
            u: self.u_now.clone(),
            r_tilde,
            theta_hat: self.controller.theta_hat(xc).to_vec(),
            sigma_hat: self.controller.sigma_hat(xc).to_vec(),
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
        let r_max = self.past[self.np + self.nc].max(inf_norm(&r));
        self.controller
            .control(&self.past[self.np..self.np + self.nc], r_max, &yd, out);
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
    /// Prediction error r̃ = r̂ − r.
    pub r_tilde: Vec<f64>,
    /// Adaptive estimate θ̂.
    pub theta_hat: Vec<f64>,
    /// Adaptive estimate σ̂.
    pub sigma_hat: Vec<f64>,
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
        Self::tracking(
            &self.measurement,
            &self.config,
            t,
            x,
            &mut self.r,
            &mut self.yd,
            &mut self.yd_dot,
        );
        let r_max = x[np + nc].max(inf_norm(&self.r));
        let xc = &x[np..np + nc];
        self.controller
            .control(xc, r_max, &self.yd, &mut self.u_now);
        let (eps, d_p) = (self.config.input_delay_s, self.config.predictor_delay_s);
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
        self.plant.rhs(t, &x[..np], &self.u_plant, &mut dx[..np]);
        self.controller.derivative(
            xc,
            &self.r,
            r_max,
            &self.u_pred,
            &self.yd,
            &mut dx[np..np + nc],
        );
        dx[np + nc] = 0.0;
    }

    fn after_step(&mut self, t: f64, x: &mut [f64]) -> bool {
        Self::tracking(
            &self.measurement,
            &self.config,
            t,
            x,
            &mut self.r,
            &mut self.yd,
            &mut self.yd_dot,
        );
        let idx = self.np + self.nc;
        let norm = inf_norm(&self.r);
        if norm > x[idx] {
            x[idx] = norm;
            true
        } else {
            false
        }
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
