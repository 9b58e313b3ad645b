//! The stability conditions on the filter bandwidth k: (6.80) of the synchronisation network
//! (Theorem 6.1) and (7.11) of the consensus network (Theorem 7.1), and the conflict between
//! (6.80) and the Lyapunov–Krasovskii LMI (6.67)–(6.70) that Remark 6.3 describes.
//!
//! Both conditions read b_1 < (ρ_ref − ρ_ic) / (ρ_ref L + Z) for some ρ_ref > ρ_ic:
//!
//! - b_1 = sup_q ‖𝓗_q ∘ (𝓓_q + 𝓘)‖_L1 (6.78), with 𝓓_q + 𝓘 = 𝓜_q ∘ 𝓕_q + 𝓘 the map
//!   η ↦ η + ω z, ż = −k(ω z + η) (6.25). For (6.80) 𝓗_q is the delayed network map (6.43) of
//!   (6.42) (with ω A_m in place of A_m for the alternate design (6.126)); for (7.11) it is
//!   (sI − A_m)⁻¹ (7.10), with no network in it. ω(q) is frozen at a uniform ω_0 I, checked at
//!   ω_0 = ω_l and ω_0 = ω_h and the worse taken (as for the LMI in [`crate::conditions`]: a
//!   necessary check, not the supremum over every ω(q)). The L1 norm (6.45) is the largest row
//!   sum of ∫₀^∞ |h_ij(t)| dt of the impulse response, integrated as a delay equation (one
//!   impulse per input channel) until the response has decayed to 1e-9 of its size.
//! - ρ_ic = ‖r̄(t, r_0)‖_L∞: the largest ‖·‖∞ of the free response from the scenario's r(0)
//!   (for (6.80) the response of (6.42) from the constant pre-history r_0 (6.28), (6.38); for
//!   (7.11) e^{A_m t} r_0 (7.10)).
//! - L = (ρ̄/ρ_ref) max_i d_i(ρ̄) with ρ̄ = ρ_ref + 1 + q̄ (6.81)–(6.82), or for (7.11)
//!   L = (ρ̄/ρ_ref) max_i d_i(ρ̄) max{1, R_1} with ρ̄ = max{ρ_ref + 1, R_1(ρ_ref + 1) + R_2}
//!   (7.12). The text's (7.11) writes the denominator L_{ρ_ref} ρ_ref + Z̄; it is the same
//!   L and Z = max_i Z_i.
//! - d_i(δ) bounds ‖∂η_i/∂ζ_i‖∞ on ‖ζ_i‖∞ ≤ δ (6.9). Because η_i = η_i⁽⁰⁾ − A_m,i r_i (6.7),
//!   d_i(δ) ≥ ‖A_m,i‖∞ for the standard design: this is the dependence of L on A_m that
//!   Remark 6.3 speaks of. The alternate design (6.122) removes it. The plant-dependent rest is
//!   the user's: d_i(δ) = [‖A_m‖∞] + d_0 + d_1 δ, Z, q̄, R_1, R_2 ([`EtaBounds`]). Their
//!   defaults (0, 0, 0, 0, R_1 = 1, R_2 = 0) are lower bounds for every plant (R_1 ≥ 1 by
//!   (7.8)), and the right-hand side only shrinks as they grow, so with the defaults a failure
//!   is a failure for every plant and a pass is necessary, not sufficient.
//!
//! The best ρ_ref maximises the right-hand side (reported with its margin); the smallest ρ_ref
//! for which the condition holds is the bound ‖r_ref‖_L∞ < ρ_ref that the theorems then give.

use lacs_dde::{DdeProblem, History, Options, solve, uniform_grid};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::conditions::{ConditionInputs, Design, krasovskii};
use crate::error::NetworkError;
use crate::graph::Digraph;

/// The plant-dependent constants of (6.80)/(7.11) that only the user knows (module docs):
/// d_i(δ) = [‖A_m‖∞ for the standard design] + d_0 + d_1 δ, Z, q̄, R_1, R_2.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EtaBounds {
    /// d_0: the constant part of d_i(δ) beyond ‖A_m‖∞.
    pub d0: f64,
    /// d_1: the slope of d_i(δ) in δ.
    pub d1: f64,
    /// Z = max_i Z_i ≥ sup_t ‖η_i(t, 0)‖∞ (6.8).
    pub z: f64,
    /// q̄ of (6.83) (bounds on q_d, q̇_d, q_a(0) and the platform motion).
    pub q_bar: f64,
    /// R_1 ≥ 1 of (7.8).
    pub r1: f64,
    /// R_2 ≥ 0 of (7.8).
    pub r2: f64,
}

impl Default for EtaBounds {
    fn default() -> Self {
        Self {
            d0: 0.0,
            d1: 0.0,
            z: 0.0,
            q_bar: 0.0,
            r1: 1.0,
            r2: 0.0,
        }
    }
}

/// Which of the two conditions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KEquation {
    /// (6.80): synchronisation, 𝓗_q the delayed network map (6.43).
    Sync680,
    /// (7.11): consensus and leader–follower, 𝓗 = (sI − A_m)⁻¹.
    Consensus711,
}

impl KEquation {
    /// The equation number as printed.
    pub fn label(self) -> &'static str {
        match self {
            KEquation::Sync680 => "(6.80)",
            KEquation::Consensus711 => "(7.11)",
        }
    }
}

/// What (6.80)/(7.11) need.
#[derive(Debug, Clone, PartialEq)]
pub struct KInputs {
    /// Which condition.
    pub equation: KEquation,
    /// A_m of every robot (n×n, Hurwitz).
    pub a_m: DMatrix<f64>,
    /// Filter bandwidth k (rad/s).
    pub k: f64,
    /// Communication delay T (s), the largest link delay.
    pub delay_s: f64,
    /// ω_l of (6.4).
    pub omega_l: f64,
    /// ω_h of (6.4).
    pub omega_h: f64,
    /// Standard or alternate design.
    pub design: Design,
    /// r(0) of every robot, stacked (N·n).
    pub r0: Vec<f64>,
    /// The plant-dependent constants.
    pub eta: EtaBounds,
}

/// (6.80) or (7.11) evaluated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KCondition {
    /// "(6.80)" or "(7.11)".
    pub equation: String,
    /// Filter bandwidth k (rad/s).
    pub k: f64,
    /// The uniform ω_0 checked.
    pub omega: Vec<f64>,
    /// b_1 = ‖𝓗 ∘ (𝓓 + 𝓘)‖_L1, worst over ω_0 (infinite when a response did not decay).
    pub b1: f64,
    /// Whether every impulse response decayed (b_1 finite).
    pub decayed: bool,
    /// ρ_ic = sup_t ‖r̄(t, r_0)‖∞, worst over ω_0.
    pub rho_ic: f64,
    /// The A_m part of d_i: ‖A_m‖∞ (standard design) or 0 (alternate).
    pub d_from_a_m: f64,
    /// The constants used.
    pub eta: EtaBounds,
    /// The ρ_ref that maximises the right-hand side.
    pub rho_ref: f64,
    /// L at that ρ_ref.
    pub l: f64,
    /// The right-hand side (ρ_ref − ρ_ic)/(ρ_ref L + Z) at that ρ_ref (the bound on b_1;
    /// infinite when L = Z = 0).
    pub bound: f64,
    /// bound − b_1 (> 0 when the condition holds).
    pub margin: f64,
    /// Whether b_1 < bound for some ρ_ref > ρ_ic.
    pub holds: bool,
    /// The smallest ρ_ref for which it holds: the theorems' bound ‖r_ref‖_L∞ < ρ_ref.
    pub rho_ref_min: Option<f64>,
}

/// Remark 6.3 on one network: over a grid of k, where (6.80) holds and where the LMI
/// (6.67)–(6.70) holds, for the scenario's A_m and T.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KConflict {
    /// The k grid (rad/s, log-spaced).
    pub k_grid: Vec<f64>,
    /// b_1 at each k.
    pub b1: Vec<f64>,
    /// Whether (6.80)/(7.11) holds at each k.
    pub k_condition_holds: Vec<bool>,
    /// Largest eigenvalue of the (6.67) LMI at each k.
    pub lmi_max_eigenvalue: Vec<f64>,
    /// Whether the LMI holds at each k.
    pub lmi_holds: Vec<bool>,
    /// The smallest k in the grid's range at which (6.80)/(7.11) holds (bisected), if any.
    pub k_min: Option<f64>,
    /// Whether some grid k satisfies both.
    pub both_hold_somewhere: bool,
    /// True when no grid k satisfies both: the conflict of Remark 6.3.
    pub conflict: bool,
}

fn norm_inf(m: &DMatrix<f64>) -> f64 {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// The frozen-ω reference loop of (6.42) with the filter of 𝓓_q + 𝓘, state [z, v, w, s]
/// (each m = N·n long): ż = A_11 z + ω v + B_11 z(t − T) + ω w, v̇ = A_21 z − kω v +
/// B_21 z(t − T), ẇ = −kω w, ṡ = |z|. For (7.11) D = A_d = 0 (no network in 𝓗).
struct Loop {
    m: usize,
    a11: DMatrix<f64>,
    b11: DMatrix<f64>,
    a21: DMatrix<f64>,
    b21: DMatrix<f64>,
    omega: f64,
    k: f64,
    delay: f64,
    history_z: Vec<f64>,
    x0: Vec<f64>,
}

impl Loop {
    fn new(inp: &KInputs, graph: &Digraph, omega: f64) -> Self {
        let n = inp.a_m.nrows();
        let big_n = if inp.equation == KEquation::Sync680 {
            graph.nodes()
        } else {
            1
        };
        let m = big_n * n;
        let eye_n = DMatrix::<f64>::identity(n, n);
        let (d, ad) = if inp.equation == KEquation::Sync680 {
            (
                graph.in_degree_matrix().kronecker(&eye_n),
                graph.adjacency().kronecker(&eye_n),
            )
        } else {
            (DMatrix::zeros(m, m), DMatrix::zeros(m, m))
        };
        let a_m = DMatrix::<f64>::identity(big_n, big_n).kronecker(&inp.a_m);
        let w = omega;
        let a11 = match inp.design {
            Design::Standard => &a_m - &d * w,
            Design::Alternate => &a_m * w - &d * w,
        };
        Self {
            m,
            a11,
            b11: &ad * w,
            a21: &d * (inp.k * (w - 1.0)),
            b21: &ad * (-inp.k * (w - 1.0)),
            omega: w,
            k: inp.k,
            delay: if inp.equation == KEquation::Sync680 {
                inp.delay_s
            } else {
                0.0
            },
            history_z: vec![0.0; m],
            x0: vec![0.0; 4 * m],
        }
    }
}

impl DdeProblem for Loop {
    fn dim(&self) -> usize {
        4 * self.m
    }

    fn delays(&self) -> Vec<f64> {
        if self.delay > 0.0 {
            vec![self.delay]
        } else {
            Vec::new()
        }
    }

    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out.fill(0.0);
        out[..self.m].copy_from_slice(&self.history_z);
    }

    fn initial_state(&self, _t0: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.x0);
    }

    fn rhs(&mut self, t: f64, x: &[f64], history: &dyn History, dx: &mut [f64]) {
        let m = self.m;
        let (z, rest) = x.split_at(m);
        let (v, rest) = rest.split_at(m);
        let w = &rest[..m];
        let zd: Vec<f64> = if self.delay > 0.0 {
            (0..m)
                .map(|i| history.component(t - self.delay, i))
                .collect()
        } else {
            z.to_vec()
        };
        for i in 0..m {
            let mut dz = self.omega * v[i] + self.omega * w[i];
            let mut dv = -self.k * self.omega * v[i];
            for j in 0..m {
                dz += self.a11[(i, j)] * z[j] + self.b11[(i, j)] * zd[j];
                dv += self.a21[(i, j)] * z[j] + self.b21[(i, j)] * zd[j];
            }
            dx[i] = dz;
            dx[m + i] = dv;
            dx[2 * m + i] = -self.k * self.omega * w[i];
            dx[3 * m + i] = z[i].abs();
        }
    }
}

/// Horizon doublings tried before a response is declared not decayed.
const MAX_DOUBLINGS: usize = 4;

/// Integrates `lp` from its set history and state until the [z, v, w] part has decayed to
/// 1e-9 of its largest sampled size; returns (sup ‖z‖∞ sampled, final s, decayed).
fn integrate(lp: &mut Loop, t_first: f64) -> Result<(f64, Vec<f64>, bool), NetworkError> {
    let m = lp.m;
    let opts = Options {
        rtol: 1e-8,
        atol: 1e-12,
        ..Options::default()
    };
    let mut t_end = t_first;
    for _ in 0..=MAX_DOUBLINGS {
        let grid = uniform_grid(0.0, t_end, t_end / 1000.0);
        let sol = solve(lp, 0.0, t_end, &grid, &opts);
        if !sol.outcome.is_completed() {
            return Err(NetworkError::Numerics(format!(
                "the impulse response stopped: {}",
                sol.outcome
            )));
        }
        let mut peak: f64 = 0.0;
        let mut peak_z: f64 = 0.0;
        for k in 0..sol.t.len() {
            let x = sol.state(k);
            peak = x[..3 * m].iter().fold(peak, |a, v| a.max(v.abs()));
            peak_z = x[..m].iter().fold(peak_z, |a, v| a.max(v.abs()));
        }
        let last = sol.state(sol.t.len() - 1);
        let tail = last[..3 * m].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if tail <= 1e-9 * peak {
            return Ok((peak_z, last[3 * m..].to_vec(), true));
        }
        t_end *= 2.0;
    }
    Ok((f64::INFINITY, vec![f64::INFINITY; m], false))
}

/// A first horizon: 40 time constants of the slowest of A_m, kω and the delay.
fn first_horizon(inp: &KInputs, omega: f64) -> f64 {
    let abscissa =
        lacs_lti::Matrix::from_fn(inp.a_m.nrows(), inp.a_m.ncols(), |i, j| inp.a_m[(i, j)])
            .spectral_abscissa()
            .unwrap_or(-1.0)
            .abs()
            .max(1e-3);
    let slow = abscissa.min(inp.k * omega).max(1e-3);
    (40.0 / slow).max(20.0 * inp.delay_s).clamp(1.0, 2000.0)
}

/// b_1 and ρ_ic at one ω_0: (b_1, ρ_ic, decayed).
fn b1_rho_ic(inp: &KInputs, graph: &Digraph, omega: f64) -> Result<(f64, f64, bool), NetworkError> {
    let mut lp = Loop::new(inp, graph, omega);
    let m = lp.m;
    let t0 = first_horizon(inp, omega);
    // Row sums of ∫|h_ij|: one impulse per input channel j (z(0+) = e_j, w(0+) = −k e_j).
    let mut row = vec![0.0; m];
    let mut decayed = true;
    for j in 0..m {
        lp.history_z = vec![0.0; m];
        lp.x0 = vec![0.0; 4 * m];
        lp.x0[j] = 1.0;
        lp.x0[2 * m + j] = -inp.k;
        let (_, s, ok) = integrate(&mut lp, t0)?;
        decayed &= ok;
        for (r, v) in row.iter_mut().zip(&s) {
            *r += v;
        }
    }
    let b1 = if decayed {
        row.into_iter().fold(0.0, f64::max)
    } else {
        f64::INFINITY
    };
    // ρ_ic: the free response from r_0 (pre-history r_0 for (6.80), (6.28)).
    let r0: Vec<f64> = if inp.equation == KEquation::Sync680 {
        inp.r0.clone()
    } else {
        // 𝓗 = (sI − A_m)⁻¹ acts robot by robot: the worst robot's response.
        Vec::new()
    };
    let mut rho_ic: f64 = 0.0;
    if inp.equation == KEquation::Sync680 {
        lp.history_z = r0.clone();
        lp.x0 = vec![0.0; 4 * m];
        lp.x0[..m].copy_from_slice(&r0);
        let (peak, _, _) = integrate(&mut lp, t0)?;
        rho_ic = peak;
    } else {
        let n = inp.a_m.nrows();
        for chunk in inp.r0.chunks(n) {
            lp.history_z = vec![0.0; m];
            lp.x0 = vec![0.0; 4 * m];
            lp.x0[..n].copy_from_slice(chunk);
            let (peak, _, _) = integrate(&mut lp, t0)?;
            rho_ic = rho_ic.max(peak);
        }
    }
    Ok((b1, rho_ic, decayed))
}

fn check(inp: &KInputs, graph: &Digraph) -> Result<(), NetworkError> {
    let n = inp.a_m.nrows();
    if inp.a_m.ncols() != n || n == 0 {
        return Err(NetworkError::Dimension("A_m must be square".into()));
    }
    let robots = if inp.equation == KEquation::Sync680 {
        graph.nodes()
    } else {
        inp.r0.len() / n
    };
    if inp.r0.len() != robots * n || robots == 0 {
        return Err(NetworkError::Dimension(format!(
            "r(0) has {} entries, need {} robots of {n}",
            inp.r0.len(),
            graph.nodes()
        )));
    }
    crate::conditions::check_design(inp.k, inp.omega_l, inp.omega_h, inp.delay_s)?;
    let e = &inp.eta;
    let nonneg = |v: f64| v.is_finite() && v >= 0.0;
    if !(nonneg(e.d0) && nonneg(e.d1) && nonneg(e.z) && nonneg(e.q_bar) && nonneg(e.r2))
        || !(e.r1.is_finite() && e.r1 >= 1.0)
    {
        return Err(NetworkError::Numerics(format!(
            "need d_0, d_1, Z, q̄, R_2 ≥ 0 and R_1 ≥ 1 (got {e:?})"
        )));
    }
    if inp.r0.iter().any(|v| !v.is_finite()) {
        return Err(NetworkError::Numerics("r(0) is not finite".into()));
    }
    Ok(())
}

/// The right-hand side of (6.80)/(7.11) at ρ_ref, and L there.
fn rhs(inp: &KInputs, d_am: f64, rho_ic: f64, rho: f64) -> (f64, f64) {
    let e = &inp.eta;
    let (rho_bar, factor) = match inp.equation {
        KEquation::Sync680 => (rho + 1.0 + e.q_bar, 1.0),
        KEquation::Consensus711 => ((rho + 1.0).max(e.r1 * (rho + 1.0) + e.r2), e.r1.max(1.0)),
    };
    let d = d_am + e.d0 + e.d1 * rho_bar;
    let l = rho_bar / rho * d * factor;
    let den = rho * l + e.z;
    let value = if den > 0.0 {
        (rho - rho_ic) / den
    } else {
        f64::INFINITY
    };
    (value, l)
}

/// (6.80) or (7.11) for one network and tuning.
///
/// # Errors
/// [`NetworkError::Dimension`] or [`NetworkError::Numerics`] for inputs of the wrong size or
/// out of range; [`NetworkError::Numerics`] when an integration stops.
pub fn k_condition(graph: &Digraph, inp: &KInputs) -> Result<KCondition, NetworkError> {
    check(inp, graph)?;
    let mut omegas = vec![inp.omega_l];
    if inp.omega_h != inp.omega_l {
        omegas.push(inp.omega_h);
    }
    let (mut b1, mut rho_ic, mut decayed) = (0.0f64, 0.0f64, true);
    for &w in &omegas {
        let (b, r, ok) = b1_rho_ic(inp, graph, w)?;
        b1 = b1.max(b);
        rho_ic = rho_ic.max(r);
        decayed &= ok;
    }
    let d_am = match inp.design {
        Design::Standard => norm_inf(&inp.a_m),
        Design::Alternate => 0.0,
    };
    // ρ_ref − ρ_ic on a log grid over 14 decades, then golden-section refinement.
    let scale = 1.0 + rho_ic;
    let grid: Vec<f64> = (0..=700)
        .map(|i| rho_ic + scale * 10f64.powf(-6.0 + 14.0 * i as f64 / 700.0))
        .collect();
    let vals: Vec<f64> = grid.iter().map(|&r| rhs(inp, d_am, rho_ic, r).0).collect();
    let (ib, _) = vals
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap_or((0, &f64::NAN));
    let (mut lo, mut hi) = (
        grid[ib.saturating_sub(1)],
        grid[(ib + 1).min(grid.len() - 1)],
    );
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..80 {
        let a = hi - g * (hi - lo);
        let b = lo + g * (hi - lo);
        if rhs(inp, d_am, rho_ic, a).0 >= rhs(inp, d_am, rho_ic, b).0 {
            hi = b;
        } else {
            lo = a;
        }
    }
    let rho_best = if vals[ib].is_infinite() {
        grid[ib]
    } else {
        0.5 * (lo + hi)
    };
    let (bound, l) = rhs(inp, d_am, rho_ic, rho_best);
    let holds = b1.is_finite() && b1 < bound;
    let rho_ref_min = if holds {
        // The first grid point that holds, then bisection against the one before it.
        let first = grid
            .iter()
            .position(|&r| rhs(inp, d_am, rho_ic, r).0 > b1)
            .unwrap_or(ib);
        let (mut a, mut b) = (
            if first == 0 { rho_ic } else { grid[first - 1] },
            grid[first],
        );
        for _ in 0..100 {
            let mid = 0.5 * (a + b);
            if rhs(inp, d_am, rho_ic, mid).0 > b1 {
                b = mid;
            } else {
                a = mid;
            }
        }
        Some(b)
    } else {
        None
    };
    Ok(KCondition {
        equation: inp.equation.label().into(),
        k: inp.k,
        omega: omegas,
        b1,
        decayed,
        rho_ic,
        d_from_a_m: d_am,
        eta: inp.eta,
        rho_ref: rho_best,
        l,
        bound,
        margin: bound - b1,
        holds,
        rho_ref_min,
    })
}

/// Remark 6.3 on one network: (6.80)/(7.11) and the LMI (6.67) over `points` log-spaced k in
/// [k_lo, k_hi], and the smallest k at which (6.80)/(7.11) holds (bisected to 1e-3 relative,
/// assuming it holds from there on, as b_1 = O(1/k) (6.79) suggests).
///
/// # Errors
/// As [`k_condition`] and [`crate::conditions::krasovskii`].
pub fn k_conflict(
    graph: &Digraph,
    inp: &KInputs,
    lmi: &ConditionInputs,
    k_lo: f64,
    k_hi: f64,
    points: usize,
) -> Result<KConflict, NetworkError> {
    if !(k_lo > 0.0 && k_hi > k_lo && points >= 2) {
        return Err(NetworkError::Numerics(format!(
            "need 0 < k_lo < k_hi and at least two points (k_lo = {k_lo}, k_hi = {k_hi})"
        )));
    }
    let at = |k: f64| -> Result<KCondition, NetworkError> {
        let mut i = inp.clone();
        i.k = k;
        k_condition(graph, &i)
    };
    let k_grid: Vec<f64> = (0..points)
        .map(|i| k_lo * (k_hi / k_lo).powf(i as f64 / (points - 1) as f64))
        .collect();
    let (mut b1, mut holds, mut lmi_eig, mut lmi_holds) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for &k in &k_grid {
        let c = at(k)?;
        b1.push(c.b1);
        holds.push(c.holds);
        let mut l = lmi.clone();
        l.k = k;
        let kr = krasovskii(graph, &l)?;
        lmi_eig.push(kr.lmi_max_eigenvalue);
        lmi_holds.push(kr.holds);
    }
    let k_min = match holds.iter().position(|&h| h) {
        None => None,
        Some(0) => Some(k_grid[0]),
        Some(i) => {
            let (mut a, mut b) = (k_grid[i - 1], k_grid[i]);
            while b / a > 1.0 + 1e-3 {
                let mid = (a * b).sqrt();
                if at(mid)?.holds {
                    b = mid;
                } else {
                    a = mid;
                }
            }
            Some(b)
        }
    };
    let both = holds.iter().zip(&lmi_holds).any(|(a, b)| *a && *b);
    Ok(KConflict {
        k_grid,
        b1,
        k_condition_holds: holds,
        lmi_max_eigenvalue: lmi_eig,
        lmi_holds,
        k_min,
        both_hold_somewhere: both,
        conflict: !both,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scalar(v: f64) -> DMatrix<f64> {
        DMatrix::from_element(1, 1, v)
    }

    fn consensus(a: f64, k: f64, omega: f64, r0: Vec<f64>) -> KInputs {
        KInputs {
            equation: KEquation::Consensus711,
            a_m: scalar(-a),
            k,
            delay_s: 1.0,
            omega_l: omega,
            omega_h: omega,
            design: Design::Standard,
            r0,
            eta: EtaBounds::default(),
        }
    }

    /// (7.11) by hand for scalar channels: 𝓗∘(𝓓 + 𝓘) = s / ((s + a)(s + b)), b = kω, whose
    /// impulse response (b e^{−bt} − a e^{−at})/(b − a) changes sign once, at
    /// t* = ln(b/a)/(b − a), so ‖·‖_L1 = 2(e^{−a t*} − e^{−b t*})/(b − a). e^{−at} r_0 peaks at
    /// t = 0: ρ_ic = max|r_0|. With d = a, Z = q̄ = 0, R_1 = 1, R_2 = 0 the right-hand side is
    /// (ρ − ρ_ic)/((ρ + 1) a), increasing to 1/a, and the smallest ρ that holds is
    /// (ρ_ic + b_1 a)/(1 − b_1 a).
    #[test]
    fn consensus_condition_by_hand() {
        let g = Digraph::from_pairs("pair", 2, &[[1, 2], [2, 1]], None).unwrap();
        for &(a, k, w) in &[(2.0, 50.0, 1.0), (10.0, 30.0, 0.5), (15.0, 125.0, 0.3)] {
            let c = k_condition(&g, &consensus(a, k, w, vec![0.4, -1.5])).unwrap();
            let b = k * w;
            let ts = (b / a).ln() / (b - a);
            let l1 = 2.0 * ((-a * ts).exp() - (-b * ts).exp()) / (b - a);
            assert!(
                (c.b1 - l1).abs() < 1e-6 * l1,
                "a {a} k {k}: {} vs {l1}",
                c.b1
            );
            assert!((c.rho_ic - 1.5).abs() < 1e-9, "{}", c.rho_ic);
            assert_eq!(c.d_from_a_m, a);
            let holds = l1 * a < 1.0;
            assert_eq!(c.holds, holds);
            if holds {
                let rho_min = (1.5 + l1 * a) / (1.0 - l1 * a);
                let got = c.rho_ref_min.unwrap();
                assert!((got - rho_min).abs() < 1e-6 * rho_min, "{got} vs {rho_min}");
                assert!(c.bound < 1.0 / a && c.bound > 0.99 / a);
            }
        }
    }

    /// A slow filter fails (b_1 a = 1.34 at kω = a/5), a plant bound d_1 > 0 makes the right-hand
    /// side peak at a finite ρ, and a larger Z lowers it.
    #[test]
    fn consensus_condition_fails_for_slow_filters_and_shrinks_with_the_bounds() {
        let g = Digraph::from_pairs("pair", 2, &[[1, 2], [2, 1]], None).unwrap();
        let slow = k_condition(&g, &consensus(10.0, 2.0, 1.0, vec![1.0, 1.0])).unwrap();
        assert!(!slow.holds && slow.rho_ref_min.is_none());
        let mut inp = consensus(10.0, 200.0, 1.0, vec![1.0, 1.0]);
        let base = k_condition(&g, &inp).unwrap();
        inp.eta.d1 = 0.01;
        let sloped = k_condition(&g, &inp).unwrap();
        assert!(sloped.bound < base.bound && sloped.rho_ref < 1e6);
        inp.eta.z = 50.0;
        let with_z = k_condition(&g, &inp).unwrap();
        assert!(with_z.bound < sloped.bound);
    }
}
