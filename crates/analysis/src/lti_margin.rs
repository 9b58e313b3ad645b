//! The LTI estimate of the time-delay margin (Sec 3.2, (3.7)–(3.18)) and the exact delay margin
//! of the same linear loop.
//!
//! In the limit of large adaptive gains the predictor tracks the plant, so the adaptive
//! estimate equals ṙ − A_m r − u and the filtered control is u = C(s)(u − ṙ + A_m r). With the
//! linearised plant ṙ = (A_m − L1) r − L2 q + B u(t − τ) (B = I − L_u, see
//! [`crate::linearize`]) and q = (sI + Λ)⁻¹ r this is the loop u = −L_o(s) e^{−sτ} u with
//!
//! L_o(s) = (I − C(s))⁻¹ C(s) (I − L̄(s) H̄(s)) B,
//! H̄(s) = (sI − A_m + L̄(s))⁻¹ (3.11), L̄(s) = L1 + L2 (sI + Λ)⁻¹ (3.12),
//!
//! which is (3.16) for B = I (the torque decomposition (3.3)). From it: the gain crossover
//! ω_gc where σ_max(L_o(jω)) crosses 1, β_σ = min_ω σ_min(I + L_o⁻¹(jω)), φ_m = 2 asin(β_σ/2)
//! (3.17) and τ_m = φ_m/ω_gc (3.18).
//!
//! The same loop is also written as the linear DDE z' = A₀ z + A₁ z(t − τ) on z = (δq, r, filter
//! states) ([`LtiLoop::closed_loop_dde`]); its rightmost characteristic roots give the loop's
//! stability without delay and its exact delay margin ([`lti_delay_margin`]), an independent
//! check on the conservative τ_m.

use crate::linearize::{
    InputForm, Linearization, LinearizeError, linearize_scenario, matrix_rows, scenario_a_m,
};
use lacs_control::adaptive::Variant;
use lacs_lti::{
    CMatrix, DdeLinear, LtiError, Matrix, Tf, c64, crossing_of, logspace, rightmost_roots,
};
use lacs_scenario::{FilterSpec, Scenario};
use serde::Serialize;

/// Why the LTI estimate could not be formed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LtiMarginError {
    /// The linearisation failed.
    #[error(transparent)]
    Linearize(#[from] LinearizeError),
    /// The numerics failed (singular matrix at some frequency, SVD, eigenvalues).
    #[error(transparent)]
    Lti(#[from] LtiError),
    /// The controller has no filter (model-reference form): (I − C)⁻¹ does not exist.
    #[error(
        "the LTI estimate (3.16) needs a filtered controller; the model-reference form has C = 1"
    )]
    Unfiltered,
    /// The filter is not strictly proper.
    #[error("the filter C(s) must be strictly proper")]
    NotStrictlyProper,
    /// A delay in the predictor changes the loop; (3.16) assumes none.
    #[error("the LTI estimate (3.16) assumes no predictor delay (scenario has {0} s)")]
    PredictorDelay(f64),
    /// Bad options.
    #[error("{0}")]
    Options(String),
}

/// The linear loop of Sec 3.2 for one linearisation, A_m and filter C(s).
#[derive(Debug, Clone, PartialEq)]
pub struct LtiLoop {
    l1: Matrix,
    l2: Matrix,
    b: Matrix,
    lambda: Vec<f64>,
    a_m: Matrix,
    filter: Tf,
}

impl LtiLoop {
    /// The loop of a linearisation with the controller's A_m and the (scalar, per-channel)
    /// filter C(s).
    pub fn new(lin: &Linearization, a_m: &Matrix, filter: Tf) -> Result<Self, LtiMarginError> {
        let n = lin.n();
        if a_m.nrows() != n || a_m.ncols() != n {
            return Err(LtiMarginError::Options(format!(
                "A_m is {}×{}, the linearisation has {n} channels",
                a_m.nrows(),
                a_m.ncols()
            )));
        }
        let ss = filter.to_ss()?;
        if ss.d[(0, 0)] != 0.0 || ss.nstates() == 0 {
            return Err(LtiMarginError::NotStrictlyProper);
        }
        Ok(Self {
            l1: lin.l1.clone(),
            l2: lin.l2.clone(),
            b: lin.input_gain(),
            lambda: lin.lambda.clone(),
            a_m: a_m.clone(),
            filter,
        })
    }

    /// The loop of a scenario (its plant, constant reference, Λ, A_m and filter).
    pub fn from_scenario(sc: &Scenario, form: InputForm) -> Result<Self, LtiMarginError> {
        if sc.controller.variant == Variant::ModelReference {
            return Err(LtiMarginError::Unfiltered);
        }
        if sc.predictor_delay_s != 0.0 {
            return Err(LtiMarginError::PredictorDelay(sc.predictor_delay_s));
        }
        let lin = linearize_scenario(sc, form)?;
        Self::new(&lin, &scenario_a_m(sc), filter_tf(&sc.controller.filter)?)
    }

    /// Number of channels.
    pub fn n(&self) -> usize {
        self.lambda.len()
    }

    /// The input gain B = I − L_u of the linearised plant.
    pub fn input_gain(&self) -> &Matrix {
        &self.b
    }

    /// L̄(s) = L1 + L2 (sI + Λ)⁻¹ (3.12).
    pub fn lbar(&self, s: c64) -> CMatrix {
        let n = self.n();
        CMatrix::from_fn(n, n, |i, j| {
            c64::new(self.l1[(i, j)], 0.0) + self.l2[(i, j)] / (s + self.lambda[j])
        })
    }

    /// H̄(s) = (sI − A_m + L̄(s))⁻¹ (3.11).
    pub fn hbar(&self, s: c64) -> Result<CMatrix, LtiMarginError> {
        let n = self.n();
        let lb = self.lbar(s);
        let m = CMatrix::from_fn(n, n, |i, j| {
            let diag = if i == j { s } else { c64::new(0.0, 0.0) };
            diag - self.a_m[(i, j)] + lb[(i, j)]
        });
        Ok(m.inverse()?)
    }

    /// L_o(s) = (I − C(s))⁻¹ C(s) (I − L̄(s) H̄(s)) B, (3.16) with the input gain B.
    pub fn loop_tf(&self, s: c64) -> Result<CMatrix, LtiMarginError> {
        let n = self.n();
        let c = self.filter.eval(s);
        let one = c64::new(1.0, 0.0);
        if (one - c).norm() == 0.0 {
            return Err(LtiError::Singular(format!("I − C(s) at s = {s}")).into());
        }
        let g = c / (one - c);
        let lh = self.lbar(s).matmul(&self.hbar(s)?)?;
        let i_lh = CMatrix::identity(n).sub(&lh)?;
        Ok(i_lh.matmul(&self.b.to_complex())?.scale(g))
    }

    /// I + L_o⁻¹(jω), whose smallest singular value bounds the phase margin (3.17).
    pub fn return_difference_inverse(&self, omega_rad_s: f64) -> Result<CMatrix, LtiMarginError> {
        let lo = self.loop_tf(c64::new(0.0, omega_rad_s))?;
        Ok(CMatrix::identity(self.n()).add(&lo.inverse()?)?)
    }

    /// The loop as a linear DDE z' = A₀ z + A₁ z(t − τ), z = (δq, r, w): q' = r − Λ q,
    /// r' = (A_m − L1) r − L2 q + B u(t − τ), and per channel the filter w_i' = a_c w_i + b_c v_i,
    /// u_i = c_c w_i, driven by v = u − B u(t − τ) + L1 r + L2 q (= −(ṙ − A_m r − u)).
    pub fn closed_loop_dde(&self, tau_s: f64) -> Result<DdeLinear, LtiMarginError> {
        let n = self.n();
        let ss = self.filter.to_ss()?;
        let m = ss.nstates();
        let dim = 2 * n + n * m;
        let (iq, ir, iw) = (0, n, 2 * n);
        let mut a0 = Matrix::zeros(dim, dim);
        let mut a1 = Matrix::zeros(dim, dim);
        for i in 0..n {
            a0[(iq + i, iq + i)] = -self.lambda[i];
            a0[(iq + i, ir + i)] = 1.0;
            for j in 0..n {
                a0[(ir + i, iq + j)] = -self.l2[(i, j)];
                a0[(ir + i, ir + j)] = self.a_m[(i, j)] - self.l1[(i, j)];
                for k in 0..m {
                    a1[(ir + i, iw + j * m + k)] = self.b[(i, j)] * ss.c[(0, k)];
                }
            }
            // filter of channel i
            for p in 0..m {
                let row = iw + i * m + p;
                let bp = ss.b[(p, 0)];
                for k in 0..m {
                    a0[(row, iw + i * m + k)] = ss.a[(p, k)] + bp * ss.c[(0, k)];
                }
                for j in 0..n {
                    a0[(row, iq + j)] = bp * self.l2[(i, j)];
                    a0[(row, ir + j)] = bp * self.l1[(i, j)];
                    for k in 0..m {
                        a1[(row, iw + j * m + k)] -= bp * self.b[(i, j)] * ss.c[(0, k)];
                    }
                }
            }
        }
        Ok(DdeLinear::new(a0, vec![(tau_s, a1)])?)
    }

    /// Rightmost pole of the loop without delay (eigenvalues of A₀ + A₁).
    pub fn nominal_rightmost_pole(&self) -> Result<c64, LtiMarginError> {
        let dde = self.closed_loop_dde(0.0)?;
        let a = dde.a0.add(&dde.delayed[0].1)?;
        Ok(a.eigenvalues()?
            .into_iter()
            .max_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)))
            .unwrap_or(c64::new(f64::NEG_INFINITY, 0.0)))
    }
}

/// The filter C(s) of a scenario's controller as a transfer function.
pub fn filter_tf(spec: &FilterSpec) -> Result<Tf, LtiMarginError> {
    Ok(match spec {
        FilterSpec::FirstOrder { bandwidth } => Tf::new(vec![*bandwidth], vec![1.0, *bandwidth])?,
        FilterSpec::TransferFunction { num, den } => Tf::new(num.clone(), den.clone())?,
    })
}

/// The frequency window of the margin computation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MarginOptions {
    /// Lowest frequency (rad/s).
    pub omega_min_rad_s: f64,
    /// Highest frequency (rad/s).
    pub omega_max_rad_s: f64,
    /// Log-spaced grid points scanned before refinement.
    pub n_grid: usize,
}

impl Default for MarginOptions {
    fn default() -> Self {
        Self {
            omega_min_rad_s: 1e-2,
            omega_max_rad_s: 1e4,
            n_grid: 1200,
        }
    }
}

/// The LTI time-delay-margin estimate (3.17)–(3.18).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LtiMargin {
    /// Gain crossover ω_gc (rad/s): the highest frequency where σ_max(L_o(jω)) crosses 1 (the
    /// conservative choice when there are several); `None` if it never does in the window.
    pub omega_gc_rad_s: Option<f64>,
    /// Every crossing of σ_max(L_o(jω)) = 1 in the window (rad/s), increasing.
    pub crossings_rad_s: Vec<f64>,
    /// β_σ = min_ω σ_min(I + L_o⁻¹(jω)) (absolute).
    pub beta_sigma: f64,
    /// β_σ in dB (20 log10).
    pub beta_sigma_db: f64,
    /// Where the minimum β_σ is attained (rad/s).
    pub omega_beta_rad_s: f64,
    /// φ_m = 2 asin(β_σ / 2) (3.17), rad.
    pub phi_m_rad: f64,
    /// τ_m = φ_m / ω_gc (3.18), s.
    pub tau_m_s: Option<f64>,
    /// Real part of the rightmost pole of the loop without delay (1/s).
    pub nominal_spectral_abscissa: f64,
    /// Imaginary part of that pole (rad/s).
    pub nominal_rightmost_im: f64,
    /// Whether the loop is asymptotically stable without delay (otherwise the margin numbers
    /// do not describe a stability margin).
    pub nominally_stable: bool,
}

fn sigma_max_lo(lp: &LtiLoop, w: f64) -> Result<f64, LtiError> {
    let lo = lp.loop_tf(c64::new(0.0, w)).map_err(to_lti)?;
    Ok(lo.singular_values()?.first().copied().unwrap_or(0.0))
}

fn sigma_min_rd(lp: &LtiLoop, w: f64) -> Result<f64, LtiMarginError> {
    let m = lp.return_difference_inverse(w)?;
    Ok(m.singular_values()?.last().copied().unwrap_or(0.0))
}

fn to_lti(e: LtiMarginError) -> LtiError {
    match e {
        LtiMarginError::Lti(e) => e,
        other => LtiError::InvalidArgument(other.to_string()),
    }
}

/// Computes ω_gc, β_σ, φ_m and τ_m of a loop (3.17)–(3.18), and its stability without delay.
pub fn lti_margin(lp: &LtiLoop, opts: &MarginOptions) -> Result<LtiMargin, LtiMarginError> {
    let (lo, hi) = (opts.omega_min_rad_s, opts.omega_max_rad_s);
    if !(lo > 0.0 && hi > lo && hi.is_finite() && opts.n_grid >= 3) {
        return Err(LtiMarginError::Options(format!(
            "frequency window [{lo}, {hi}] with {} points",
            opts.n_grid
        )));
    }
    let grid = logspace(lo.log10(), hi.log10(), opts.n_grid);
    let gains: Vec<f64> = grid
        .iter()
        .map(|&w| sigma_max_lo(lp, w))
        .collect::<Result<_, _>>()?;
    let mut crossings = Vec::new();
    for k in 1..grid.len() {
        if (gains[k - 1] - 1.0).signum() != (gains[k] - 1.0).signum()
            && let Some(w) = crossing_of(|w| sigma_max_lo(lp, w), 1.0, grid[k - 1], grid[k], 2)?
        {
            crossings.push(w);
        }
    }
    let rd: Vec<f64> = grid
        .iter()
        .map(|&w| sigma_min_rd(lp, w))
        .collect::<Result<_, _>>()?;
    let k = (0..rd.len())
        .min_by(|&a, &b| rd[a].total_cmp(&rd[b]))
        .unwrap_or(0);
    // golden-section refinement in ln ω on the neighbouring grid interval
    let (mut a, mut b) = (
        grid[k.saturating_sub(1)].ln(),
        grid[(k + 1).min(grid.len() - 1)].ln(),
    );
    let gr = 0.5 * (5f64.sqrt() - 1.0);
    let mut best = (rd[k], grid[k]);
    for _ in 0..60 {
        if b - a < 1e-10 {
            break;
        }
        let x1 = b - gr * (b - a);
        let x2 = a + gr * (b - a);
        let (f1, f2) = (sigma_min_rd(lp, x1.exp())?, sigma_min_rd(lp, x2.exp())?);
        for (f, x) in [(f1, x1), (f2, x2)] {
            if f < best.0 {
                best = (f, x.exp());
            }
        }
        if f1 < f2 {
            b = x2;
        } else {
            a = x1;
        }
    }
    let (beta, w_beta) = best;
    let phi_m = 2.0 * (beta.min(2.0) / 2.0).asin();
    let omega_gc = crossings.last().copied();
    let pole = lp.nominal_rightmost_pole()?;
    Ok(LtiMargin {
        omega_gc_rad_s: omega_gc,
        crossings_rad_s: crossings,
        beta_sigma: beta,
        beta_sigma_db: 20.0 * beta.log10(),
        omega_beta_rad_s: w_beta,
        phi_m_rad: phi_m,
        tau_m_s: omega_gc.map(|w| phi_m / w),
        nominal_spectral_abscissa: pole.re,
        nominal_rightmost_im: pole.im.abs(),
        nominally_stable: pole.re < 0.0,
    })
}

/// Singular values of L_o(jω) and of I + L_o⁻¹(jω) on a frequency grid (the two upper panels
/// of Fig 3.5), each in nonincreasing order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SigmaCurves {
    /// Frequencies (rad/s).
    pub omega_rad_s: Vec<f64>,
    /// σ_i(L_o(jω)), outer index the frequency.
    pub loop_gain: Vec<Vec<f64>>,
    /// σ_i(I + L_o⁻¹(jω)), outer index the frequency.
    pub return_difference: Vec<Vec<f64>>,
}

/// The singular-value curves of Fig 3.5 on `omegas_rad_s`.
pub fn sigma_curves(lp: &LtiLoop, omegas_rad_s: &[f64]) -> Result<SigmaCurves, LtiMarginError> {
    let mut loop_gain = Vec::with_capacity(omegas_rad_s.len());
    let mut return_difference = Vec::with_capacity(omegas_rad_s.len());
    for &w in omegas_rad_s {
        loop_gain.push(lp.loop_tf(c64::new(0.0, w))?.singular_values()?);
        return_difference.push(lp.return_difference_inverse(w)?.singular_values()?);
    }
    Ok(SigmaCurves {
        omega_rad_s: omegas_rad_s.to_vec(),
        loop_gain,
        return_difference,
    })
}

/// Settings of the exact delay margin of the linear loop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DelayMarginOptions {
    /// Largest delay scanned (s).
    pub tau_max_s: f64,
    /// Scan intervals on (0, tau_max].
    pub scan_intervals: usize,
    /// Bisection resolution (s).
    pub tol_s: f64,
    /// Chebyshev collocation intervals of the spectrum.
    pub n_collocation: usize,
}

impl Default for DelayMarginOptions {
    fn default() -> Self {
        Self {
            tau_max_s: 0.5,
            scan_intervals: 50,
            tol_s: 1e-5,
            n_collocation: 24,
        }
    }
}

/// Spectral abscissa of the loop with delay τ (rightmost characteristic root's real part).
pub fn spectral_abscissa(
    lp: &LtiLoop,
    tau_s: f64,
    n_collocation: usize,
) -> Result<f64, LtiMarginError> {
    if tau_s == 0.0 {
        return Ok(lp.nominal_rightmost_pole()?.re);
    }
    let roots = rightmost_roots(&lp.closed_loop_dde(tau_s)?, 2, n_collocation)?;
    Ok(roots.first().map_or(f64::NEG_INFINITY, |r| r.re))
}

/// The exact delay margin of the linear loop: the smallest τ at which a characteristic root
/// reaches the right half-plane (0 when unstable without delay; `None` when stable on the
/// whole scan). By Sec 3.2, τ_m ≤ this value.
pub fn lti_delay_margin(
    lp: &LtiLoop,
    opts: &DelayMarginOptions,
) -> Result<Option<f64>, LtiMarginError> {
    if !(opts.tau_max_s > 0.0 && opts.tol_s > 0.0 && opts.scan_intervals > 0) {
        return Err(LtiMarginError::Options(
            "tau_max, tol and the scan size must be positive".into(),
        ));
    }
    if spectral_abscissa(lp, 0.0, opts.n_collocation)? >= 0.0 {
        return Ok(Some(0.0));
    }
    let mut lo = 0.0;
    for k in 1..=opts.scan_intervals {
        let tau = opts.tau_max_s * k as f64 / opts.scan_intervals as f64;
        if spectral_abscissa(lp, tau, opts.n_collocation)? >= 0.0 {
            let mut hi = tau;
            while hi - lo > opts.tol_s {
                let mid = 0.5 * (lo + hi);
                if spectral_abscissa(lp, mid, opts.n_collocation)? >= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return Ok(Some(0.5 * (lo + hi)));
        }
        lo = tau;
    }
    Ok(None)
}

/// The document `lacs analyze lti-margin --json` prints (and the Python package returns): the
/// margin of (3.13)–(3.14), the exact delay margin of the linear loop and the linearisation it
/// was computed on, for the scenario `scenario`.
pub fn margin_report(
    scenario: &str,
    form: InputForm,
    lin: &Linearization,
    m: &LtiMargin,
    lti_delay_margin_s: Option<f64>,
) -> serde_json::Value {
    serde_json::json!({
        "scenario": scenario,
        "input_form": match form {
            InputForm::Torque => "torque",
            InputForm::ComputedTorque => "computed-torque",
        },
        "omega_gc_rad_s": m.omega_gc_rad_s,
        "crossings_rad_s": m.crossings_rad_s,
        "beta_sigma": m.beta_sigma,
        "beta_sigma_db": m.beta_sigma_db,
        "omega_beta_rad_s": m.omega_beta_rad_s,
        "phi_m_rad": m.phi_m_rad,
        "phi_m_deg": m.phi_m_rad.to_degrees(),
        "tau_m_s": m.tau_m_s,
        "nominally_stable": m.nominally_stable,
        "nominal_rightmost_pole": {"re": m.nominal_spectral_abscissa, "im": m.nominal_rightmost_im},
        "lti_delay_margin_s": lti_delay_margin_s,
        "linearization": {
            "q_d": lin.q_d,
            "torque_ss": lin.torque_ss,
            "u_ss": lin.u_ss,
            "l1": matrix_rows(&lin.l1),
            "l2": matrix_rows(&lin.l2),
            "l3": lin.l3,
            "l_u": matrix_rows(&lin.l_u),
        },
    })
}
