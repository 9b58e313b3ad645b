//! The filter-bandwidth condition of the consensus network (7.1)–(7.5): how large k must be for
//! the nonadaptive reference system to be stable on arms of a given inertia.
//!
//! In the fast-adaptation limit (r̃ → 0) the predictor (6.24) makes η̂ = ṙ − A_m r − u, so the
//! filter (6.20) becomes u̇ = −k(ṙ − A_m r): the reference system (7.3)–(7.4). Freezing the
//! configuration (W = the actuated block of M⁻¹, the ω of (6.4)), dropping gravity, Coriolis and
//! platform terms and the link delay (T = 0), and writing r = q̇ + (L⊗I) q (7.1), the
//! collective loop is linear:
//!
//! ```text
//! q̇ = v,   v̇ = W u,   u̇ = −k (W u + (L̃ − Ã) v − Ã L̃ q),   L̃ = L⊗I_n, Ã = I_N⊗A_m
//! ```
//!
//! For identical scalar channels (W = ω I, A_m = −a I) each Laplacian eigenvalue μ contributes
//! s³ + κ s² + κ(a + μ) s + κ a μ with κ = kω; for real μ > 0 Routh–Hurwitz gives stability iff
//! κ > a μ / (a + μ). The term L̃ v in ṙ is what the low-pass filter must cancel: with heavy arms
//! (small ω) and a slow filter it is not cancelled in time and the consensus modes grow. μ = 0
//! gives the n consensus modes (one zero eigenvalue per joint), which are excluded from the
//! abscissa. The leader–follower law (7.35) is the same loop with L + c e_N e_Nᵀ in place of L
//! (q_d enters as an input), which has no zero eigenvalue and so no excluded modes.
//!
//! No library offers this reduction; the eigenvalues go to `faer` through `lacs_lti`.

use nalgebra::DMatrix;

use crate::error::NetworkError;
use crate::graph::eigenvalues;

/// The frozen-configuration consensus reference loop of the module docs, ready for spectra.
#[derive(Debug, Clone)]
pub struct ConsensusReference {
    /// The system matrix on `[q, v, u]` (each N·n long), row-major, 3Nn × 3Nn.
    matrix: DMatrix<f64>,
    /// Number of consensus (zero) modes to exclude: n when every row of L sums to zero, else 0.
    consensus_modes: usize,
}

impl ConsensusReference {
    /// The loop for Laplacian `laplacian` (N × N, L = D − A_d, or L + c e_N e_Nᵀ for (7.35)), the actuated inverse-inertia
    /// block `w` (Nn × Nn: robot i's joints at rows i·n .. (i+1)·n; off-diagonal blocks are the
    /// coupling through the platform), the design matrix `a_m` (n × n, every robot) and the filter
    /// bandwidth `k` (rad/s).
    ///
    /// # Errors
    /// [`NetworkError::Dimension`] when the sizes disagree; [`NetworkError::Numerics`] for a
    /// non-finite entry or a non-positive k.
    pub fn new(
        laplacian: &DMatrix<f64>,
        w: &DMatrix<f64>,
        a_m: &DMatrix<f64>,
        k: f64,
    ) -> Result<Self, NetworkError> {
        let big_n = laplacian.nrows();
        let n = a_m.nrows();
        let nn = big_n * n;
        if laplacian.ncols() != big_n || a_m.ncols() != n || w.nrows() != nn || w.ncols() != nn {
            return Err(NetworkError::Dimension(format!(
                "need L N×N, A_m n×n and W Nn×Nn; got L {}×{}, A_m {}×{}, W {}×{}",
                laplacian.nrows(),
                laplacian.ncols(),
                a_m.nrows(),
                a_m.ncols(),
                w.nrows(),
                w.ncols()
            )));
        }
        if nn == 0 {
            return Err(NetworkError::Dimension("empty network".into()));
        }
        let finite = |m: &DMatrix<f64>| m.iter().all(|v| v.is_finite());
        if !(finite(laplacian) && finite(w) && finite(a_m)) {
            return Err(NetworkError::Numerics("non-finite L, W or A_m".into()));
        }
        if !(k > 0.0 && k.is_finite()) {
            return Err(NetworkError::Numerics(format!(
                "bandwidth k = {k} must be positive"
            )));
        }
        let lt = laplacian.kronecker(&DMatrix::identity(n, n));
        let at = DMatrix::identity(big_n, big_n).kronecker(a_m);
        let mut m = DMatrix::zeros(3 * nn, 3 * nn);
        m.view_mut((0, nn), (nn, nn))
            .copy_from(&DMatrix::identity(nn, nn));
        m.view_mut((nn, 2 * nn), (nn, nn)).copy_from(w);
        m.view_mut((2 * nn, 0), (nn, nn))
            .copy_from(&(&at * &lt * k));
        m.view_mut((2 * nn, nn), (nn, nn))
            .copy_from(&((&lt - &at) * (-k)));
        m.view_mut((2 * nn, 2 * nn), (nn, nn))
            .copy_from(&(w * (-k)));
        let zero_row_sums = laplacian
            .row_iter()
            .all(|row| row.sum().abs() <= 1e-12 * (1.0 + row.abs().sum()));
        Ok(Self {
            matrix: m,
            consensus_modes: if zero_row_sums { n } else { 0 },
        })
    }

    /// Identical robots with scalar channels: W = ω I (ω = 1/inertia), A_m = −diag(a).
    ///
    /// # Errors
    /// As [`ConsensusReference::new`]; [`NetworkError::Numerics`] for ω ≤ 0.
    pub fn identical(
        laplacian: &DMatrix<f64>,
        omega: f64,
        a: &[f64],
        k: f64,
    ) -> Result<Self, NetworkError> {
        if !(omega > 0.0 && omega.is_finite()) {
            return Err(NetworkError::Numerics(format!(
                "ω = {omega} must be positive"
            )));
        }
        let nn = laplacian.nrows() * a.len();
        let a_m = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            a.len(),
            a.iter().map(|v| -v),
        ));
        Self::new(laplacian, &(DMatrix::identity(nn, nn) * omega), &a_m, k)
    }

    /// The eigenvalues (re, im) other than the n consensus modes (the n of smallest modulus),
    /// sorted by decreasing real part.
    ///
    /// # Errors
    /// [`NetworkError::Numerics`] if the eigenvalue iteration fails.
    pub fn spectrum(&self) -> Result<Vec<[f64; 2]>, NetworkError> {
        let mut ev = eigenvalues(&self.matrix)?;
        ev.sort_by(|a, b| a[0].hypot(a[1]).total_cmp(&b[0].hypot(b[1])));
        let mut rest = ev.split_off(self.consensus_modes.min(ev.len()));
        rest.sort_by(|a, b| b[0].total_cmp(&a[0]));
        Ok(rest)
    }

    /// The spectral abscissa without the consensus modes: negative when the reference loop is
    /// stable.
    ///
    /// # Errors
    /// As [`ConsensusReference::spectrum`].
    pub fn abscissa(&self) -> Result<f64, NetworkError> {
        Ok(self.spectrum()?.first().map_or(f64::NEG_INFINITY, |z| z[0]))
    }
}

/// The smallest filter bandwidth k (rad/s) in `[k_lo, k_hi]` for which the reference loop built
/// by `build(k)` is stable (abscissa < 0), by bisection to a relative width of 1e-6; `None` when
/// it is unstable at `k_hi` or already stable at `k_lo`. Assumes a single crossing in the
/// interval (true for identical channels, where stability is κ = kω above a threshold).
///
/// # Errors
/// Whatever `build` or the eigenvalue iteration returns.
pub fn critical_bandwidth(
    k_lo: f64,
    k_hi: f64,
    build: impl Fn(f64) -> Result<ConsensusReference, NetworkError>,
) -> Result<Option<f64>, NetworkError> {
    let stable = |k: f64| -> Result<bool, NetworkError> { Ok(build(k)?.abscissa()? < 0.0) };
    if !(k_lo > 0.0 && k_hi > k_lo) || stable(k_lo)? || !stable(k_hi)? {
        return Ok(None);
    }
    let (mut lo, mut hi) = (k_lo, k_hi);
    while hi - lo > 1e-6 * hi {
        let mid = 0.5 * (lo + hi);
        if stable(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(Some(hi))
}

/// The Routh–Hurwitz threshold κ* = a μ / (a + μ) on κ = kω for one scalar channel and a real
/// Laplacian eigenvalue μ > 0 (module docs): the channel is stable iff kω > κ*.
pub fn scalar_threshold(a: f64, mu: f64) -> f64 {
    a * mu / (a + mu)
}

/// W = the actuated block of M⁻¹ (12 × 12) of the four Table 6.1 arms on the Sec 6.9 ship with
/// the arms at `q` (one row [q1, q2, q3] per arm) and the ship at its floating equilibrium: the
/// ω of (6.4) that [`ConsensusReference::new`] takes.
///
/// # Errors
/// [`NetworkError::Dimension`] unless `q` has four rows of three angles;
/// [`NetworkError::Numerics`] if the plant refuses the state or M is singular.
pub fn table_6_1_inverse_inertia(q: &[Vec<f64>]) -> Result<DMatrix<f64>, NetworkError> {
    use lacs_plants::ship_arms::{ShipArms, ShipArmsParams};
    if q.len() != 4 || q.iter().any(|r| r.len() != 3) {
        return Err(NetworkError::Dimension(
            "need four arms of three joint angles".into(),
        ));
    }
    let mut params = ShipArmsParams::table_6_1();
    params.q0 = q.iter().map(|r| [r[0], r[1], r[2]]).collect();
    let plant = ShipArms::new(params).map_err(|e| NetworkError::Numerics(e.to_string()))?;
    let x = plant.initial_state();
    let nq = x.len() / 2;
    let ins = plant
        .inspect(&x[..nq], &vec![0.0; nq])
        .map_err(|e| NetworkError::Numerics(e.to_string()))?;
    let m = DMatrix::from_fn(nq, nq, |i, j| ins.m[i][j]);
    let inv = m
        .try_inverse()
        .ok_or_else(|| NetworkError::Numerics("singular mass matrix".into()))?;
    Ok(inv.view((0, 0), (12, 12)).clone_owned())
}

/// The reference loop of a ship-arm consensus or leader–follower scenario at bandwidth `k`:
/// its graph's L (plus c e_N e_Nᵀ for the leader, (7.35)), its A_m and W of the Table 6.1 arms
/// at the scenario's initial angles ([`table_6_1_inverse_inertia`]).
///
/// # Errors
/// [`NetworkError::Dimension`] for a scenario that is not a four-arm consensus or leader run;
/// as [`ConsensusReference::new`] otherwise.
pub fn scenario_reference(
    scenario: &crate::NetworkScenario,
    k: f64,
) -> Result<ConsensusReference, NetworkError> {
    use crate::network_loop::Mode;
    let mut l = scenario.graph.laplacian();
    match scenario.mode {
        Mode::Consensus => {}
        Mode::Leader { leader, gain } => l[(leader, leader)] += gain,
        _ => {
            return Err(NetworkError::Dimension(
                "the bandwidth condition is for the consensus modes (7.1), (7.35)".into(),
            ));
        }
    }
    let w = table_6_1_inverse_inertia(&scenario.q0)?;
    let n = scenario.tuning.a_m.len();
    let a_m = DMatrix::from_fn(n, n, |i, j| scenario.tuning.a_m[i][j]);
    ConsensusReference::new(&l, &w, &a_m, k)
}
