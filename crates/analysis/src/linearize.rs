//! Linearisation of a Lagrangian plant about its steady state at a constant target q_d, in the
//! sliding-variable form of Sec 3.2, (3.4)–(3.6).
//!
//! With r = q̇ + Λ (q − q_d) (2.49) the plant reads ṙ = A_m r + u − f(r, q, u), (3.4), where f
//! lumps everything the controller does not model. The steady state is q = q_d, q̇ = 0 (so
//! r = 0) with the equilibrium torque τ_ss = G_a(q_d) that holds the arm still. About it
//!
//! f(r, q, u) ≈ L3 + L1 δr + L2 δq + L_u δu, L1 = ∂f/∂r, L2 = ∂f/∂q (at fixed r, so q̇ moves by
//! −Λ δq), L3 = f(ζ_d) (3.6),
//!
//! and L_u = ∂f/∂u, which (3.5) does not have: the dissertation decomposes the torque as
//! u_T = M(q)(A_m r + u) (3.3), so its f does not depend on u. Our plants take the controller
//! output as the joint torque (u_T = u, the form of (2.50) and of every simulation in this
//! workspace), so f contains (I − M⁻¹(q)) u and L_u = I − M⁻¹(q_d). [`InputForm`] selects which
//! of the two torque maps is linearised.
//!
//! The Jacobians are central finite differences of the plant's own right-hand side: nothing
//! about M, C or G is assumed beyond what [`Plant::rhs`] computes, so any fully actuated
//! Lagrangian plant (one position channel per coordinate, state [q | q̇]) can be linearised.

use lacs_lti::Matrix;
use lacs_plants::{Channel, Measurement, Plant};
use lacs_scenario::Scenario;

/// How the joint torque u_T is formed from the controller output u.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputForm {
    /// u_T = u: the controller output is the joint torque, as in our closed loop (2.50).
    Torque,
    /// u_T = M(q)(A_m r + u): the decomposition (3.3) under which (3.5) has no u term. It is
    /// evaluated without M: the plant's acceleration under a torque M(q)v is a(x, 0) + v.
    ComputedTorque,
}

/// The linearisation (3.5)–(3.6) of a plant about its steady state.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// Target q_d (rad), in channel order.
    pub q_d: Vec<f64>,
    /// Λ of the sliding variable, one entry per channel.
    pub lambda: Vec<f64>,
    /// The torque map that was linearised.
    pub input_form: InputForm,
    /// The plant state at the steady state (q = q_d, q̇ = 0).
    pub x_ss: Vec<f64>,
    /// The equilibrium joint torque τ_ss = G_a(q_d) (N m).
    pub torque_ss: Vec<f64>,
    /// The controller output at the steady state (τ_ss for [`InputForm::Torque`],
    /// M⁻¹(q_d) G_a(q_d) for [`InputForm::ComputedTorque`]).
    pub u_ss: Vec<f64>,
    /// L1 = ∂f/∂r at ζ_d (3.6).
    pub l1: Matrix,
    /// L2 = ∂f/∂q at ζ_d, r held fixed (3.6).
    pub l2: Matrix,
    /// L3 = f(ζ_d) (3.6).
    pub l3: Vec<f64>,
    /// L_u = ∂f/∂u at ζ_d (zero for [`InputForm::ComputedTorque`]).
    pub l_u: Matrix,
}

impl Linearization {
    /// Number of channels n.
    pub fn n(&self) -> usize {
        self.q_d.len()
    }

    /// The input gain of the linearised plant, B = I − L_u: ṙ = (A_m − L1) r − L2 q + B u.
    pub fn input_gain(&self) -> Matrix {
        let n = self.n();
        Matrix::from_fn(n, n, |i, j| f64::from(u8::from(i == j)) - self.l_u[(i, j)])
    }
}

/// Why a plant could not be linearised.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinearizeError {
    /// The plant is not Lagrangian (a Chapter 4 system is already linear in r).
    #[error("plant `{0}` is not a Lagrangian plant; Sec 3.2 linearises manipulator dynamics")]
    NotLagrangian(String),
    /// A channel is a rate channel (no position target).
    #[error("plant `{0}` has a rate channel; the steady state of Sec 3.2 needs position targets")]
    RateChannel(String),
    /// The state has components besides the actuated q and q̇ (an unactuated platform).
    #[error(
        "plant `{plant}` has {extra} state components besides the actuated q and q̇; the LTI estimate of Sec 3.2 is for fully actuated arms on a static base"
    )]
    Unactuated {
        /// Plant name.
        plant: String,
        /// Number of other state components.
        extra: usize,
    },
    /// The right-hand side depends explicitly on time (Sec 3.2 assumes it does not).
    #[error(
        "plant `{0}` depends explicitly on time (e.g. sea forces); Sec 3.2 assumes f(ζ) is time-invariant"
    )]
    TimeVarying(String),
    /// Vector lengths do not fit the plant.
    #[error("{0}")]
    Dimension(String),
    /// The reference is not constant.
    #[error("the reference is not constant; Sec 3.2 linearises about a static q_d")]
    NotStatic,
    /// No torque holds the arm at q_d, or the input map is singular.
    #[error("no steady state: {0}")]
    NoSteadyState(String),
    /// The plant or the scenario could not be built.
    #[error("{0}")]
    Build(String),
}

/// Relative step of the central differences (error ~ step², about 1e-10 relative).
const REL_STEP: f64 = 1e-5;

/// Indices of q and q̇ for each channel, after checking the plant is fully actuated.
fn channel_indices(plant: &dyn Plant) -> Result<Vec<(usize, usize)>, LinearizeError> {
    let name = plant.name().to_string();
    let Measurement::Lagrangian { channels } = plant.measurement() else {
        return Err(LinearizeError::NotLagrangian(name));
    };
    let mut idx = Vec::with_capacity(channels.len());
    for ch in &channels {
        match *ch {
            Channel::Position { q, qd } => idx.push((q, qd)),
            Channel::Rate { .. } => return Err(LinearizeError::RateChannel(name)),
        }
    }
    let ns = plant.state_dim();
    let extra = ns.saturating_sub(2 * idx.len());
    if extra > 0 {
        return Err(LinearizeError::Unactuated { plant: name, extra });
    }
    if plant.input_dim() != idx.len() {
        return Err(LinearizeError::Dimension(format!(
            "plant `{name}` has {} inputs and {} channels",
            plant.input_dim(),
            idx.len()
        )));
    }
    Ok(idx)
}

/// Evaluates ṙ = F(r, q, u) for one torque map, with buffers owned once per linearisation.
struct RDot<'a> {
    plant: &'a dyn Plant,
    idx: Vec<(usize, usize)>,
    q_d: &'a [f64],
    lambda: &'a [f64],
    a_m: &'a Matrix,
    form: InputForm,
    t: f64,
    x: Vec<f64>,
    dx: Vec<f64>,
    torque: Vec<f64>,
}

impl RDot<'_> {
    /// Fills the state from (r, q): q̇ = r − Λ (q − q_d).
    fn set_state(&mut self, r: &[f64], q: &[f64]) {
        for (i, &(iq, iqd)) in self.idx.iter().enumerate() {
            self.x[iq] = q[i];
            self.x[iqd] = r[i] - self.lambda[i] * (q[i] - self.q_d[i]);
        }
    }

    /// Joint accelerations at the current state under `torque`.
    fn accel(&mut self, out: &mut [f64]) {
        self.plant.rhs(self.t, &self.x, &self.torque, &mut self.dx);
        for (o, &(_, iqd)) in out.iter_mut().zip(&self.idx) {
            *o = self.dx[iqd];
        }
    }

    /// ṙ at (r, q, u).
    fn eval(&mut self, r: &[f64], q: &[f64], u: &[f64], out: &mut [f64]) {
        self.set_state(r, q);
        let n = self.idx.len();
        match self.form {
            InputForm::Torque => {
                self.torque.copy_from_slice(u);
                self.accel(out);
            }
            InputForm::ComputedTorque => {
                self.torque.fill(0.0);
                self.accel(out);
                for (i, o) in out.iter_mut().enumerate() {
                    let am_r: f64 = (0..n).map(|j| self.a_m[(i, j)] * r[j]).sum();
                    *o += am_r + u[i];
                }
            }
        }
        for (i, o) in out.iter_mut().enumerate() {
            let qdot = self.x[self.idx[i].1];
            *o += self.lambda[i] * qdot;
        }
    }
}

fn step(z: f64) -> f64 {
    REL_STEP * z.abs().max(1.0)
}

/// Central-difference Jacobian of `g` at `z0` (columns = components of z).
fn jacobian(
    z0: &[f64],
    m: usize,
    mut g: impl FnMut(&[f64], &mut [f64]),
) -> Result<Matrix, LinearizeError> {
    let n = z0.len();
    let mut jac = Matrix::zeros(m, n);
    let mut z = z0.to_vec();
    let (mut fp, mut fm) = (vec![0.0; m], vec![0.0; m]);
    for j in 0..n {
        let h = step(z0[j]);
        z[j] = z0[j] + h;
        g(&z, &mut fp);
        z[j] = z0[j] - h;
        g(&z, &mut fm);
        z[j] = z0[j];
        for i in 0..m {
            jac[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    if !jac.is_finite() {
        return Err(LinearizeError::NoSteadyState(
            "the plant returned non-finite derivatives".into(),
        ));
    }
    Ok(jac)
}

fn dense_solve(a: &Matrix, b: &[f64]) -> Result<Vec<f64>, LinearizeError> {
    let rhs = Matrix::from_fn(b.len(), 1, |i, _| b[i]);
    let x = a
        .solve(&rhs)
        .map_err(|e| LinearizeError::NoSteadyState(format!("input map: {e}")))?;
    Ok((0..b.len()).map(|i| x[(i, 0)]).collect())
}

/// Linearises `plant` about q = q_d, q̇ = 0 (3.5)–(3.6). `a_m` is the controller's A_m (it enters
/// f = A_m r + u − ṙ), `lambda` the diagonal of Λ.
pub fn linearize(
    plant: &dyn Plant,
    q_d: &[f64],
    lambda: &[f64],
    a_m: &Matrix,
    form: InputForm,
) -> Result<Linearization, LinearizeError> {
    let idx = channel_indices(plant)?;
    let n = idx.len();
    if q_d.len() != n || lambda.len() != n || a_m.nrows() != n || a_m.ncols() != n {
        return Err(LinearizeError::Dimension(format!(
            "plant `{}` has {n} channels; q_d has {}, Λ {}, A_m is {}×{}",
            plant.name(),
            q_d.len(),
            lambda.len(),
            a_m.nrows(),
            a_m.ncols()
        )));
    }
    if q_d.iter().chain(lambda).any(|v| !v.is_finite()) || !a_m.is_finite() {
        return Err(LinearizeError::Dimension(
            "q_d, Λ and A_m must be finite".into(),
        ));
    }
    let ns = plant.state_dim();
    let mut ev = RDot {
        plant,
        idx,
        q_d,
        lambda,
        a_m,
        form,
        t: 0.0,
        x: vec![0.0; ns],
        dx: vec![0.0; ns],
        torque: vec![0.0; n],
    };
    let zero = vec![0.0; n];

    // Equilibrium torque: the joint accelerations at rest are affine in the torque; Newton.
    let mut torque_ss = vec![0.0; n];
    let mut acc = vec![0.0; n];
    let saved = ev.form;
    ev.form = InputForm::Torque;
    for _ in 0..20 {
        ev.set_state(&zero, q_d);
        ev.torque.copy_from_slice(&torque_ss);
        ev.accel(&mut acc);
        let scale = 1.0 + torque_ss.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if acc.iter().all(|a| a.abs() <= 1e-12 * scale) {
            break;
        }
        let jac = jacobian(&torque_ss, n, |tq, out| {
            ev.set_state(&zero, q_d);
            ev.torque.copy_from_slice(tq);
            ev.accel(out);
        })?;
        let dt = dense_solve(&jac, &acc)?;
        for (t, d) in torque_ss.iter_mut().zip(&dt) {
            *t -= d;
        }
    }
    ev.set_state(&zero, q_d);
    ev.torque.copy_from_slice(&torque_ss);
    ev.accel(&mut acc);
    let scale = 1.0 + torque_ss.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if !acc.iter().all(|a| a.abs() <= 1e-8 * scale) {
        return Err(LinearizeError::NoSteadyState(format!(
            "Newton left joint accelerations {acc:?} at q_d"
        )));
    }
    ev.form = saved;
    let x_ss = ev.x.clone();

    // Controller output at the steady state: ṙ(0, q_d, u_ss) = 0.
    let u_ss = match form {
        InputForm::Torque => torque_ss.clone(),
        InputForm::ComputedTorque => {
            ev.torque.fill(0.0);
            ev.accel(&mut acc);
            acc.iter().map(|a| -a).collect()
        }
    };

    // Time invariance: the same perturbed state at three times.
    let probe_r: Vec<f64> = (0..n).map(|i| 0.1 * (i as f64 + 1.0)).collect();
    let probe_u: Vec<f64> = u_ss.iter().map(|u| 1.1 * u + 0.3).collect();
    let mut f_ref = vec![0.0; n];
    let mut f_t = vec![0.0; n];
    ev.eval(&probe_r, q_d, &probe_u, &mut f_ref);
    for t in [1.7, 13.1] {
        ev.t = t;
        ev.eval(&probe_r, q_d, &probe_u, &mut f_t);
        let differs = f_ref
            .iter()
            .zip(&f_t)
            .any(|(a, b)| (a - b).abs() > 1e-9 * (1.0 + a.abs()));
        if differs {
            return Err(LinearizeError::TimeVarying(plant.name().to_string()));
        }
    }
    ev.t = 0.0;

    // F(r, q, u) = ṙ; f = A_m r + u − F.
    let df_dr = jacobian(&zero, n, |r, out| ev.eval(r, q_d, &u_ss, out))?;
    let df_dq = jacobian(q_d, n, |q, out| ev.eval(&zero, q, &u_ss, out))?;
    let df_du = jacobian(&u_ss, n, |u, out| ev.eval(&zero, q_d, u, out))?;
    let mut f_ss = vec![0.0; n];
    ev.eval(&zero, q_d, &u_ss, &mut f_ss);
    let eye = Matrix::identity(n);
    let dim = |e: lacs_lti::LtiError| LinearizeError::Dimension(e.to_string());
    let l1 = a_m.sub(&df_dr).map_err(dim)?;
    let l2 = df_dq.scale(-1.0);
    let l_u = match form {
        InputForm::Torque => eye.sub(&df_du).map_err(dim)?,
        InputForm::ComputedTorque => Matrix::zeros(n, n),
    };
    let l3 = u_ss.iter().zip(&f_ss).map(|(u, f)| u - f).collect();
    Ok(Linearization {
        q_d: q_d.to_vec(),
        lambda: lambda.to_vec(),
        input_form: form,
        x_ss,
        torque_ss,
        u_ss,
        l1,
        l2,
        l3,
        l_u,
    })
}

/// The rows of a matrix (for JSON output).
pub fn matrix_rows(m: &Matrix) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| m.row(i).to_vec()).collect()
}

/// The controller's A_m of a scenario as a dense matrix.
pub fn scenario_a_m(sc: &Scenario) -> Matrix {
    let a = &sc.controller.a_m;
    Matrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}

/// Linearises a scenario's plant about its (constant) reference, with its Λ and A_m.
pub fn linearize_scenario(sc: &Scenario, form: InputForm) -> Result<Linearization, LinearizeError> {
    let plant = sc
        .plant
        .build()
        .map_err(|e| LinearizeError::Build(e.to_string()))?;
    let n = sc.reference.dim();
    let mut q_d = vec![0.0; n];
    let mut later = vec![0.0; n];
    let mut rate = vec![0.0; n];
    sc.reference.value(0.0, &mut q_d);
    for t in [0.37, 2.9, 11.3] {
        sc.reference.value(t, &mut later);
        sc.reference.derivative(t, &mut rate);
        let moved = q_d.iter().zip(&later).any(|(a, b)| (a - b).abs() > 1e-12);
        if moved || rate.iter().any(|v| *v != 0.0) {
            return Err(LinearizeError::NotStatic);
        }
    }
    linearize(
        plant.as_ref(),
        &q_d,
        &sc.controller.lambda,
        &scenario_a_m(sc),
        form,
    )
}
