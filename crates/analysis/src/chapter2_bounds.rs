//! The computable bounds of Chapter 2 for a robot scenario: the prediction-error bound of
//! Lemma 2.3, the filter bounds (2.11), (2.16) and (2.64), and the stability condition (2.65) on
//! the filter bandwidth k.
//!
//! The dissertation proves these bounds but evaluates none of them. Here each is evaluated for a
//! plant through its model ([`lacs_plants::Plant::rhs`] with u = 0 and
//! [`lacs_plants::Plant::inspect`]) and, where the bound is about a run, along a simulated run:
//!
//! - **Lemma 2.3** (2.40)–(2.41): ‖r̃‖ ≤ √(ν_m / (λ_min(P) Γ)). The lemma holds for any
//!   decomposition η = θ ‖r_t‖ + σ (2.25) whose parts stay inside the projection bounds. We take
//!   θ ≡ 0 and σ(t) = ṙ − A_m r − B u_p (u_p the control the state predictor uses), which makes
//!   the plant's ṙ exactly (2.36), with d_θ = 0 and d_σ = sup ‖σ̇‖₂. σ is obtained from the run's
//!   samples of r and u by central differences, so the evaluation needs a noise-free run; P
//!   solves A_spᵀ P + P A_sp = −Q with the controller's Q = I.
//! - **(2.11), (2.16), (2.64)**: m_l, m_h bound the spectrum of M_a⁻¹(q) (the actuated block of
//!   M(q)⁻¹, (2.7)); b_F ≤ n√n / m_l and b_1 ≤ (2/k)((m_h + 1) b_F + 1). The extrema are taken
//!   over the run's configurations and over seeded random configurations (actuated angles in
//!   [−π, π], unactuated coordinates within the run's range), so they bound the supremum from
//!   inside: the true m_l can only be smaller and m_h larger.
//! - **(2.65)**: b_1 < (ρ − ‖𝓗[r(0)δ]‖∞) / (L_ρ ρ + Z) for some ρ. Z bounds ‖η(t, 0)‖∞ (2.52)
//!   on the horizon; L_ρ = (ρ̄/ρ) d_ηζ(ρ̄) (2.22) with ρ̄ = max(ρ + 1, Q_1(ρ + 1) + Q_2) (2.21),
//!   Q_1 = 1/λ_min and Q_2 from (2.28) along the run, and d_ηζ(ξ) the largest ‖∂η/∂ζ‖∞ found at
//!   seeded random ζ with ‖ζ‖∞ ≤ ξ (central differences). A sampled d_ηζ is a lower estimate of
//!   the supremum, so a condition that fails here fails for certain, and one that holds holds up
//!   to the sampling.
//!
//! The filter bounds and (2.65) are the theory of u as joint torque ((2.50), Chapter 2's form).
//! For a scenario in the (3.3) form they are evaluated for the same plant under (2.50); Lemma 2.3
//! is evaluated for the run as it is.

use crate::run::RunRecord;
use lacs_control::solve_lyapunov;
use lacs_plants::{Channel, Measurement, Plant};
use lacs_scenario::{FilterSpec, Scenario};
use lacs_sim::HeldNoise;
use lacs_sim::controllers::adaptive::R_TILDE;
use nalgebra::{DMatrix, SymmetricEigen};
use serde::Serialize;

/// What the evaluation of the bounds needs besides the scenario and its run.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundsOptions {
    /// Random configurations for m_l, m_h (besides the run's own).
    pub configuration_samples: usize,
    /// Random points ζ per ρ for d_ηζ.
    pub jacobian_samples: usize,
    /// Number of ρ values tried in (2.65), log-spaced from just above ‖𝓗[r(0)δ]‖∞ to
    /// `rho_max`.
    pub rho_points: usize,
    /// Largest ρ tried.
    pub rho_max: f64,
    /// Seed of the random samples.
    pub seed: u64,
}

impl Default for BoundsOptions {
    fn default() -> Self {
        Self {
            configuration_samples: 2000,
            jacobian_samples: 200,
            rho_points: 24,
            rho_max: 1e3,
            seed: 1,
        }
    }
}

/// Lemma 2.3 evaluated along a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PredictionErrorBound {
    /// Adaptive gain Γ.
    pub gamma: f64,
    /// λ_min(P), λ_max(P) of A_spᵀ P + P A_sp = −I.
    pub lambda_min_p: f64,
    /// λ_max(P).
    pub lambda_max_p: f64,
    /// The projection bounds θ_b, σ_b and tolerance ε of the controller.
    pub theta_b: f64,
    /// σ_b.
    pub sigma_b: f64,
    /// ε.
    pub eps: f64,
    /// sup ‖σ(t)‖₂ of the decomposition θ ≡ 0, σ = η (must stay below σ_b − ε).
    pub sigma_peak: f64,
    /// Whether sup ‖σ‖₂ < σ_b − ε, the lemma's premise on σ.
    pub premise_holds: bool,
    /// d_σ = sup ‖σ̇(t)‖₂ (d_θ = 0).
    pub d_sigma: f64,
    /// ν_m (2.41).
    pub nu_m: f64,
    /// The bound √(ν_m / (λ_min(P) Γ)) on ‖r̃‖∞ (2.40).
    pub bound: f64,
    /// The run's sup ‖r̃(t)‖∞ over its output samples.
    pub measured: f64,
}

/// The filter bounds (2.11), (2.16), (2.64).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FilterBounds {
    /// m_l: the smallest eigenvalue of M_a⁻¹(q) found (2.11).
    pub m_l: f64,
    /// m_h: the largest eigenvalue of M_a⁻¹(q) found (2.11).
    pub m_h: f64,
    /// Configurations evaluated.
    pub configurations: usize,
    /// b_F ≤ n√n / m_l (2.16).
    pub b_f: f64,
    /// Filter bandwidth k (rad/s).
    pub bandwidth_rad_s: f64,
    /// b_1 ≤ (2/k)((m_h + 1) b_F + 1) (2.64).
    pub b_1: f64,
}

/// The stability condition (2.65) on k.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StabilityCondition {
    /// Z ≥ sup_t ‖η(t, 0)‖∞ (2.18), (2.52), on the run's output grid.
    pub z: f64,
    /// Q_1 = 1/λ_min (2.27).
    pub q1: f64,
    /// Q_2 (2.28) along the run.
    pub q2: f64,
    /// ‖𝓗[r(0)δ]‖∞ = sup_t ‖e^{A_m t} r(0)‖∞.
    pub h_r0: f64,
    /// The ρ that maximises the right-hand side of (2.65).
    pub best_rho: f64,
    /// L_ρ (2.22) at that ρ.
    pub l_rho: f64,
    /// The right-hand side of (2.65) at that ρ.
    pub best_rhs: f64,
    /// Whether b_1 (the bound (2.64)) is below it: (2.65) holds with that bound.
    pub holds: bool,
    /// The bandwidth above which (2.64) makes (2.65) hold: 2((m_h + 1) b_F + 1) / best_rhs.
    pub min_bandwidth_rad_s: f64,
}

/// Every computable Chapter 2 bound of one scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Chapter2Bounds {
    /// The scenario's name.
    pub scenario: String,
    /// Lemma 2.3 along the run.
    pub prediction: PredictionErrorBound,
    /// (2.11), (2.16), (2.64); `None` without a first-order filter (the model-reference
    /// variant or a general transfer function).
    pub filter: Option<FilterBounds>,
    /// (2.65); `None` when `filter` is.
    pub stability: Option<StabilityCondition>,
}

/// Why the bounds cannot be evaluated for a scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct BoundsError(pub String);

/// The scenario's plant with its coordinate layout: x = [q, q̇], the actuated positions and
/// velocities at the channels' indices.
struct Layout {
    plant: Box<dyn Plant>,
    nq: usize,
    actuated: Vec<usize>,
    unactuated: Vec<usize>,
}

impl Layout {
    fn of(sc: &Scenario) -> Result<Self, BoundsError> {
        let plant = sc.plant.build().map_err(|e| BoundsError(e.to_string()))?;
        let Measurement::Lagrangian { channels } = plant.measurement() else {
            return Err(BoundsError(format!(
                "{}: the Chapter 2 bounds are for robot plants (a Chapter 4 system has no M(q))",
                sc.name
            )));
        };
        let nq = plant.state_dim() / 2;
        let mut actuated = Vec::new();
        for ch in &channels {
            match *ch {
                Channel::Position { q, qd } if qd == q + nq && plant.state_dim() == 2 * nq => {
                    actuated.push(q)
                }
                _ => {
                    return Err(BoundsError(format!(
                        "{}: the Chapter 2 bounds need a state [q, q̇] with position channels (a rate channel or reduced velocities, as on the rover, are not covered by (2.49))",
                        sc.name
                    )));
                }
            }
        }
        let unactuated = (0..nq).filter(|i| !actuated.contains(i)).collect();
        Ok(Self {
            plant,
            nq,
            actuated,
            unactuated,
        })
    }

    /// M_a⁻¹(q): the actuated block of M(q)⁻¹, (2.7).
    fn inverse_actuated_inertia(&self, q: &[f64]) -> Result<DMatrix<f64>, BoundsError> {
        let ins = self
            .plant
            .inspect(q, &vec![0.0; self.nq])
            .map_err(|e| BoundsError(e.to_string()))?;
        let m = DMatrix::from_fn(self.nq, self.nq, |i, j| ins.m[i][j]);
        let inv = m
            .try_inverse()
            .ok_or_else(|| BoundsError(format!("M(q) is singular at q = {q:?}")))?;
        let n = self.actuated.len();
        Ok(DMatrix::from_fn(n, n, |i, j| {
            inv[(self.actuated[i], self.actuated[j])]
        }))
    }
}

/// Seeded uniform samples in [−1, 1]: the counter-based generator of the measurement noise,
/// sample `k` of stream `stream`.
fn uniform(seed: u64, k: usize, stream: usize) -> f64 {
    HeldNoise {
        amplitude: 1.0,
        hold_s: 1.0,
        seed,
    }
    .sample(k as f64, stream)
}

fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn norm_2(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Evaluates every bound of Chapter 2 for `sc` along its run `record` (a noise-free run of the
/// adaptive controller with a first-order or no filter).
pub fn chapter2_bounds(
    sc: &Scenario,
    record: &RunRecord,
    options: &BoundsOptions,
) -> Result<Chapter2Bounds, BoundsError> {
    let layout = Layout::of(sc)?;
    let prediction = prediction_error_bound(sc, record)?;
    let (filter, stability) = match sc.controller.filter {
        FilterSpec::FirstOrder { bandwidth } => {
            let filter = filter_bounds(&layout, record, bandwidth, options)?;
            let stability = stability_condition(sc, &layout, record, &filter, options)?;
            (Some(filter), Some(stability))
        }
        FilterSpec::TransferFunction { .. } => (None, None),
    };
    Ok(Chapter2Bounds {
        scenario: sc.name.clone(),
        prediction,
        filter,
        stability,
    })
}

/// Lemma 2.3 (2.40)–(2.41) along a run, with the decomposition θ ≡ 0, σ = ṙ − A_m r − B u_p.
pub fn prediction_error_bound(
    sc: &Scenario,
    record: &RunRecord,
) -> Result<PredictionErrorBound, BoundsError> {
    if sc.noise.is_some() {
        return Err(BoundsError(format!(
            "{}: Lemma 2.3 is evaluated from the run's r and u, which needs a noise-free run (remove [noise])",
            sc.name
        )));
    }
    let c = &sc.controller;
    let traj = &record.result.trajectory;
    let r_tilde = traj.controller_signal(R_TILDE).ok_or_else(|| {
        BoundsError(format!(
            "{}: the run has no prediction error r̃ (Lemma 2.3 is about the adaptive controller)",
            sc.name
        ))
    })?;
    let t = &traj.t;
    if t.len() < 5 {
        return Err(BoundsError(format!(
            "{}: the run has {} output samples; Lemma 2.3 needs at least 5",
            sc.name,
            t.len()
        )));
    }
    let n = traj.r.len();
    let p = solve_lyapunov(&c.a_sp(), &DMatrix::identity(n, n))
        .map_err(|e| BoundsError(e.to_string()))?;
    let eig = SymmetricEigen::new(p).eigenvalues;
    let lambda_min_p = eig.min();
    let lambda_max_p = eig.max();
    // the control the predictor uses: u(t − d_p), zero before t = 0
    let u_pred = |i: usize, k: usize| -> f64 {
        let tp = t[k] - sc.predictor_delay_s;
        if tp < 0.0 {
            return 0.0;
        }
        let j = t.partition_point(|&s| s <= tp).clamp(1, t.len() - 1);
        let w = (tp - t[j - 1]) / (t[j] - t[j - 1]);
        traj.u[i][j - 1] + w * (traj.u[i][j] - traj.u[i][j - 1])
    };
    // σ(t_k) at the interior samples by central differences of r
    let sigma: Vec<Vec<f64>> = (1..t.len() - 1)
        .map(|k| {
            (0..n)
                .map(|i| {
                    let rdot = (traj.r[i][k + 1] - traj.r[i][k - 1]) / (t[k + 1] - t[k - 1]);
                    let amr: f64 = (0..n).map(|j| c.a_m[(i, j)] * traj.r[j][k]).sum();
                    rdot - amr - u_pred(i, k)
                })
                .collect()
        })
        .collect();
    let sigma_peak = sigma.iter().map(|s| norm_2(s)).fold(0.0, f64::max);
    let d_sigma = sigma
        .windows(3)
        .enumerate()
        .map(|(k, w)| {
            let dt = t[k + 3] - t[k + 1];
            let d: Vec<f64> = (0..n).map(|i| (w[2][i] - w[0][i]) / dt).collect();
            norm_2(&d)
        })
        .fold(0.0, f64::max);
    let (theta_b, sigma_b) = (c.theta_b, c.sigma_b);
    // (2.41) with λ_min(Q) = 1, d_θ = 0
    let nu_m =
        4.0 * (theta_b * theta_b + sigma_b * sigma_b) + 4.0 * lambda_max_p * sigma_b * d_sigma;
    let measured = (0..t.len())
        .map(|k| {
            r_tilde
                .columns
                .iter()
                .fold(0.0_f64, |m, col| m.max(col[k].abs()))
        })
        .fold(0.0, f64::max);
    Ok(PredictionErrorBound {
        gamma: c.gamma,
        lambda_min_p,
        lambda_max_p,
        theta_b,
        sigma_b,
        eps: c.eps,
        sigma_peak,
        premise_holds: sigma_peak < sigma_b - c.eps,
        d_sigma,
        nu_m,
        bound: (nu_m / (lambda_min_p * c.gamma)).sqrt(),
        measured,
    })
}

/// (2.11), (2.16), (2.64) over the run's configurations and seeded random ones.
fn filter_bounds(
    layout: &Layout,
    record: &RunRecord,
    bandwidth: f64,
    options: &BoundsOptions,
) -> Result<FilterBounds, BoundsError> {
    let plant_traj = &record.result.trajectory.plant;
    let samples = record.result.trajectory.t.len();
    // the unactuated coordinates' range along the run
    let range: Vec<(f64, f64)> = layout
        .unactuated
        .iter()
        .map(|&j| {
            plant_traj[j]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                })
        })
        .collect();
    let mut configurations: Vec<Vec<f64>> = (0..samples)
        .map(|k| (0..layout.nq).map(|j| plant_traj[j][k]).collect())
        .collect();
    for s in 0..options.configuration_samples {
        let mut q = vec![0.0; layout.nq];
        for (c, &a) in layout.actuated.iter().enumerate() {
            q[a] = std::f64::consts::PI * uniform(options.seed, s, c);
        }
        for (c, (&u, &(lo, hi))) in layout.unactuated.iter().zip(&range).enumerate() {
            let w = 0.5 * (uniform(options.seed, s, layout.actuated.len() + c) + 1.0);
            q[u] = lo + w * (hi - lo);
        }
        configurations.push(q);
    }
    let (mut m_l, mut m_h) = (f64::INFINITY, 0.0_f64);
    for q in &configurations {
        let eig = SymmetricEigen::new(layout.inverse_actuated_inertia(q)?).eigenvalues;
        m_l = m_l.min(eig.min());
        m_h = m_h.max(eig.max());
    }
    let n = layout.actuated.len() as f64;
    let b_f = n * n.sqrt() / m_l;
    Ok(FilterBounds {
        m_l,
        m_h,
        configurations: configurations.len(),
        b_f,
        bandwidth_rad_s: bandwidth,
        b_1: 2.0 / bandwidth * ((m_h + 1.0) * b_f + 1.0),
    })
}

/// η(t, ζ) of (2.51) for ζ = (r, q_a, q_u, q̇_u), through the plant's forward dynamics with u = 0:
/// M_a⁻¹(D_a − N_a) is the actuated acceleration of the unforced plant.
struct Nonlinearity<'a> {
    sc: &'a Scenario,
    layout: &'a Layout,
    x: Vec<f64>,
    dx: Vec<f64>,
    zero_u: Vec<f64>,
}

impl<'a> Nonlinearity<'a> {
    fn new(sc: &'a Scenario, layout: &'a Layout) -> Self {
        let nx = layout.plant.state_dim();
        Self {
            sc,
            layout,
            x: vec![0.0; nx],
            dx: vec![0.0; nx],
            zero_u: vec![0.0; layout.plant.input_dim()],
        }
    }

    /// ζ has n (r) + n (q_a) + 2 n_u (q_u, q̇_u) components.
    fn eval(&mut self, t: f64, zeta: &[f64], out: &mut [f64]) {
        let l = self.layout;
        let n = l.actuated.len();
        let lambda = &self.sc.controller.lambda;
        let reference = &self.sc.reference;
        let (mut qd, mut qd_dot, mut qd_ddot) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        reference.value(t, &mut qd);
        reference.derivative(t, &mut qd_dot);
        reference.second_derivative(t, &mut qd_ddot);
        self.x.fill(0.0);
        let (r, rest) = zeta.split_at(n);
        let (qa, rest) = rest.split_at(n);
        let (qu, qu_dot) = rest.split_at(l.unactuated.len());
        let mut qa_dot = vec![0.0; n];
        for i in 0..n {
            qa_dot[i] = r[i] + qd_dot[i] - lambda[i] * (qa[i] - qd[i]);
            self.x[l.actuated[i]] = qa[i];
            self.x[l.nq + l.actuated[i]] = qa_dot[i];
        }
        for (j, &u) in l.unactuated.iter().enumerate() {
            self.x[u] = qu[j];
            self.x[l.nq + u] = qu_dot[j];
        }
        l.plant.rhs(t, &self.x, &self.zero_u, &mut self.dx);
        let a_m = &self.sc.controller.a_m;
        for i in 0..n {
            let amr: f64 = (0..n).map(|j| a_m[(i, j)] * r[j]).sum();
            out[i] = self.dx[l.nq + l.actuated[i]] - qd_ddot[i]
                + lambda[i] * (qa_dot[i] - qd_dot[i])
                - amr;
        }
    }

    /// ‖∂η/∂ζ‖∞ at (t, ζ) by central differences.
    fn jacobian_norm(&mut self, t: f64, zeta: &[f64]) -> f64 {
        let n = self.layout.actuated.len();
        let mut rows = vec![0.0; n];
        let (mut plus, mut minus) = (vec![0.0; n], vec![0.0; n]);
        let mut z = zeta.to_vec();
        for j in 0..z.len() {
            let h = 1e-6 * zeta[j].abs().max(1.0);
            z[j] = zeta[j] + h;
            self.eval(t, &z, &mut plus);
            z[j] = zeta[j] - h;
            self.eval(t, &z, &mut minus);
            z[j] = zeta[j];
            for i in 0..n {
                rows[i] += ((plus[i] - minus[i]) / (2.0 * h)).abs();
            }
        }
        norm_inf(&rows)
    }
}

/// (2.65) with Z, L_ρ sampled as the module describes.
fn stability_condition(
    sc: &Scenario,
    layout: &Layout,
    record: &RunRecord,
    filter: &FilterBounds,
    options: &BoundsOptions,
) -> Result<StabilityCondition, BoundsError> {
    let traj = &record.result.trajectory;
    let n = layout.actuated.len();
    let nu = layout.unactuated.len();
    let zeta_dim = 2 * n + 2 * nu;
    let mut eta = Nonlinearity::new(sc, layout);
    let mut out = vec![0.0; n];
    let zero = vec![0.0; zeta_dim];
    let mut z = 0.0_f64;
    for &t in &traj.t {
        eta.eval(t, &zero, &mut out);
        z = z.max(norm_inf(&out));
    }
    let lambda_min = sc
        .controller
        .lambda
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let q1 = 1.0 / lambda_min;
    // (2.28): ‖e(0)‖∞ + ‖q_ad‖∞ + max(‖q_u‖∞, ‖q̇_u‖∞) along the run
    let e0 = (0..n)
        .map(|i| (traj.y[i][0] - traj.y_d[i][0]).abs())
        .fold(0.0, f64::max);
    let qad = traj
        .y_d
        .iter()
        .flatten()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let qu = layout
        .unactuated
        .iter()
        .flat_map(|&j| traj.plant[j].iter().chain(&traj.plant[layout.nq + j]))
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let q2 = e0 + qad + qu;
    let r0: Vec<f64> = traj.r.iter().map(|col| col[0]).collect();
    let h_r0 = initial_response_peak(
        &sc.controller.a_m,
        &r0,
        traj.t.last().copied().unwrap_or(0.0),
    );
    let t_end = traj.t.last().copied().unwrap_or(0.0);
    let rho_min = h_r0 * 1.01 + 1e-3;
    let mut best = (f64::NAN, f64::NAN, f64::NEG_INFINITY);
    for k in 0..options.rho_points {
        let s = k as f64 / (options.rho_points.max(2) - 1) as f64;
        let rho = rho_min * (options.rho_max / rho_min).powf(s);
        let rho_bar = (rho + 1.0).max(q1 * (rho + 1.0) + q2);
        let mut d = 0.0_f64;
        let mut zeta = vec![0.0; zeta_dim];
        for s in 0..options.jacobian_samples {
            for (j, v) in zeta.iter_mut().enumerate() {
                *v = rho_bar * uniform(options.seed ^ 0x5eed, s, j);
            }
            let t = t_end * 0.5 * (uniform(options.seed ^ 0x5eed, s, zeta_dim) + 1.0);
            d = d.max(eta.jacobian_norm(t, &zeta));
        }
        let l_rho = rho_bar / rho * d;
        let rhs = (rho - h_r0) / (l_rho * rho + z);
        if rhs > best.2 {
            best = (rho, l_rho, rhs);
        }
    }
    let (best_rho, l_rho, best_rhs) = best;
    Ok(StabilityCondition {
        z,
        q1,
        q2,
        h_r0,
        best_rho,
        l_rho,
        best_rhs,
        holds: filter.b_1 < best_rhs,
        min_bandwidth_rad_s: 2.0 * ((filter.m_h + 1.0) * filter.b_f + 1.0) / best_rhs,
    })
}

/// sup_{0 ≤ t ≤ t_end} ‖e^{A_m t} r0‖∞ on 2000 points (exact at t = 0).
fn initial_response_peak(a_m: &DMatrix<f64>, r0: &[f64], t_end: f64) -> f64 {
    let r0 = nalgebra::DVector::from_column_slice(r0);
    let mut peak = norm_inf(r0.as_slice());
    let steps = 2000;
    let dt = t_end / steps as f64;
    let step = (a_m * dt).exp();
    let mut r = r0;
    for _ in 0..steps {
        r = &step * r;
        peak = peak.max(norm_inf(r.as_slice()));
    }
    peak
}

/// One run of the Γ study of Lemma 2.3.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GammaPoint {
    /// Adaptive gain Γ.
    pub gamma: f64,
    /// The run's sup ‖r̃‖∞.
    pub measured: f64,
    /// The bound (2.40).
    pub bound: f64,
    /// Whether the lemma's premise on σ holds.
    pub premise_holds: bool,
    /// [`lacs_sim::Outcome::status`] of the run.
    pub status: &'static str,
}

/// Runs `sc` at each Γ (with A_sp = −0.1 √Γ I when `scaled_a_sp`, else the scenario's A_sp) and
/// evaluates Lemma 2.3 for each run.
pub fn gamma_study(
    sc: &Scenario,
    gammas: &[f64],
    scaled_a_sp: bool,
) -> Result<Vec<GammaPoint>, BoundsError> {
    gammas
        .iter()
        .map(|&gamma| {
            if !(gamma.is_finite() && gamma > 0.0) {
                return Err(BoundsError(format!(
                    "Γ = {gamma} must be positive and finite"
                )));
            }
            let mut s = sc.clone();
            s.controller.gamma = gamma;
            if scaled_a_sp {
                s.controller.a_sp = None;
            }
            let record = crate::run(&s).map_err(|e| BoundsError(e.to_string()))?;
            let b = prediction_error_bound(&s, &record)?;
            Ok(GammaPoint {
                gamma,
                measured: b.measured,
                bound: b.bound,
                premise_holds: b.premise_holds,
                status: record.outcome().status(),
            })
        })
        .collect()
}

/// The fitted log–log slopes of a Γ study, measured ‖r̃‖∞ (completed runs only) and bound;
/// `None` with fewer than two completed runs.
pub fn study_slopes(points: &[GammaPoint]) -> Option<(f64, f64)> {
    let measured: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.status == "completed" && p.measured > 0.0)
        .map(|p| (p.gamma, p.measured))
        .collect();
    let bound: Vec<(f64, f64)> = points.iter().map(|p| (p.gamma, p.bound)).collect();
    (measured.len() >= 2).then(|| (log_log_slope(&measured), log_log_slope(&bound)))
}

/// The least-squares slope of log ‖r̃‖∞ against log Γ, for the 1/√Γ study of Lemma 2.3.
pub fn log_log_slope(points: &[(f64, f64)]) -> f64 {
    let xy: Vec<(f64, f64)> = points.iter().map(|&(g, e)| (g.ln(), e.ln())).collect();
    let m = xy.len() as f64;
    let (sx, sy) = xy.iter().fold((0.0, 0.0), |(a, b), &(x, y)| (a + x, b + y));
    let (mx, my) = (sx / m, sy / m);
    let (num, den) = xy.iter().fold((0.0, 0.0), |(a, b), &(x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    num / den
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario(name: &str, sets: &[&str]) -> Scenario {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        lacs_scenario::load(name, &sets).unwrap()
    }

    #[test]
    fn slope_of_a_power_law() {
        let pts: Vec<(f64, f64)> = [1e2, 1e3, 1e4]
            .iter()
            .map(|&g: &f64| (g, 3.0 / g.sqrt()))
            .collect();
        assert!((log_log_slope(&pts) + 0.5).abs() < 1e-12);
    }

    #[test]
    fn lemma_2_3_bounds_the_fixed_arm_prediction_error() {
        let sc = scenario(
            "fixed-arm",
            &[
                "delay.input_s=0",
                "simulation.horizon_s=2",
                "simulation.dt_out_s=0.001",
            ],
        );
        let record = crate::run(&sc).unwrap();
        let b = prediction_error_bound(&sc, &record).unwrap();
        assert!(b.premise_holds, "{b:?}");
        assert!(b.measured > 0.0 && b.measured <= b.bound, "{b:?}");
    }

    #[test]
    fn more_configurations_widen_the_inertia_bounds() {
        let sc = scenario("fixed-arm", &["simulation.horizon_s=0.5"]);
        let record = crate::run(&sc).unwrap();
        let layout = Layout::of(&sc).unwrap();
        let bounds = |configuration_samples| {
            let opts = BoundsOptions {
                configuration_samples,
                ..BoundsOptions::default()
            };
            filter_bounds(&layout, &record, 20.0, &opts).unwrap()
        };
        let (run_only, sampled) = (bounds(0), bounds(300));
        assert_eq!(run_only.configurations, record.result.trajectory.t.len());
        assert_eq!(sampled.configurations, run_only.configurations + 300);
        assert!(0.0 < sampled.m_l && sampled.m_l <= run_only.m_l);
        assert!(run_only.m_l <= run_only.m_h && run_only.m_h <= sampled.m_h);
        // the spectrum at the initial pose lies inside both
        let eig =
            SymmetricEigen::new(layout.inverse_actuated_inertia(&[0.0; 3]).unwrap()).eigenvalues;
        assert!(run_only.m_l <= eig.min() && eig.max() <= run_only.m_h);
        assert_eq!(
            sampled.b_1,
            2.0 / 20.0 * ((sampled.m_h + 1.0) * sampled.b_f + 1.0)
        );
    }

    #[test]
    fn prediction_error_falls_faster_than_the_bound_with_a_fixed_predictor_gain() {
        let sc = scenario(
            "fixed-arm",
            &[
                "delay.input_s=0",
                "simulation.horizon_s=3",
                "simulation.dt_out_s=0.001",
            ],
        );
        let study = gamma_study(&sc, &[1e5, 1e6, 1e7], false).unwrap();
        for p in &study {
            assert!(p.status == "completed" && p.premise_holds, "{p:?}");
            assert!(p.measured <= p.bound, "{p:?}");
        }
        let (measured, bound) = study_slopes(&study).unwrap();
        // A_sp fixed: the bound (2.40) falls like Γ^(−1/2); the error itself faster
        assert!((bound + 0.5).abs() < 0.01, "bound slope {bound}");
        assert!(measured < -0.75, "measured slope {measured}");
    }

    #[test]
    fn eta_at_rest_is_the_free_acceleration_of_the_model() {
        // (2.52) at a constant reference: η(t, 0) = q̈_a(0, λ q_ad) + λ² q_ad
        let sc = scenario("fixed-arm", &["plant.input_form=\"torque\""]);
        let layout = Layout::of(&sc).unwrap();
        let mut eta = Nonlinearity::new(&sc, &layout);
        let mut out = vec![0.0; 3];
        eta.eval(0.0, &[0.0; 6], &mut out);
        let mut x = vec![0.0; 6];
        for i in 0..3 {
            x[3 + layout.actuated[i]] = sc.controller.lambda[i] * 1.0;
        }
        let mut dx = vec![0.0; 6];
        layout.plant.rhs(0.0, &x, &[0.0; 3], &mut dx);
        for i in 0..3 {
            let l = sc.controller.lambda[i];
            let expect = dx[3 + layout.actuated[i]] + l * l * 1.0;
            assert!(
                (out[i] - expect).abs() < 1e-9 * expect.abs().max(1.0),
                "{i}: {out:?}"
            );
        }
    }
}
