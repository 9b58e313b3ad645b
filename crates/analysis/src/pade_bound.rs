//! The Padé lower bound on the time-delay margin of the Chapter 4 reference system (Sec 4.2.2,
//! 4.2.3 and 4.5).
//!
//! For `ṙ = A_m r + B(ω u(t − ε) + η(t, r))` (4.4) with the reference filter
//! `u̇ = −k ω u(t − ε) − k η − k K_d y_d` (4.5), `K_d = (D A_m⁻¹ B)⁻¹`, the Laplace transforms are
//! `u = F (η + K_d y_d)` (4.35) and `r = Φ η + Ψ y_d + (sI − A_m)⁻¹ r0` (4.40) with
//!
//! - `F(s; ε) = −k (sI + k ω e^{−εs})⁻¹` (4.36), `g(ε) = ‖F‖_L1` (4.38);
//! - `H(s) = (sI − A_m)⁻¹ B`, `Φ(s; ε) = H (I + ω e^{−εs} F)` (4.41), `f(ε) = ‖Φ‖_L1` (4.43);
//! - `Ψ(s; ε) = H ω e^{−εs} F K_d` (4.42), `ρ_d(ε) = ‖Ψ‖_L1` (4.49);
//! - `ρ_ic = ‖(sI − A_m)⁻¹‖_L1` (4.50);
//! - `L_ρ = (ρ + 1)/ρ · d_η(ρ + 1)` (4.52), `h(ε, ρ) = f(ε) + ρ_d(ε) b_d / (L_ρ ρ + Z)` and
//!   `h_l(ρ) = (ρ − ρ_ic b_ic) / (L_ρ ρ + Z)` (4.103); `ε_l` is the first ε at which h reaches
//!   h_l (Lemma 4.6); `ε_us = π / (2 k λ_max(ω))` (4.59) bounds it from above.
//!
//! ρ_d is implemented as `‖H ω e^{−εs} F K_d‖_L1`, i.e. (4.49) with Ψ of (4.42), which is also
//! the digest's formula: Ψ is what (4.4)–(4.5) give for the map y_d ↦ r (u = F K_d y_d enters
//! the plant delayed and multiplied by ω), and Remark 4.1 checks it (D s Ψ(s) y_d(s) → y_d at
//! s → 0). The text's aside "Φ(s; 0) = H(s)F(s; 0)" after (4.50) is read as a typo for Ψ.
//!
//! `e^{−εs}` is replaced by its (n, n) Padé approximant `P(s) = N(s)/D(s)` (a realisation
//! `(A_p, b_p, c_p, d_p)`, one copy per input channel), so every transfer matrix above is
//! rational and its L1 norm (4.37) is computed by [`lacs_lti::l1_norm`] with certified lower
//! and upper bounds. The realisations are written out (states `r`, the filter state `u` and the
//! Padé states `x_p`) rather than chained from `series`/`feedback`, so each matrix can be read
//! against (4.4)–(4.5):
//!
//! ```text
//! ṙ   = A_m r + B ω (d_p u + C_p x_p) + B w_η
//! u̇   = −k ω (d_p u + C_p x_p) − k (w_η + K_d w_d)
//! ẋ_p = A_p x_p + B_p u
//! ```
//!
//! (`v = d_p u + C_p x_p` is the delayed control). Φ is `w_η ↦ r`, Ψ is `w_d ↦ r`, F is
//! `w_η ↦ u`.
//!
//! Safe values: ε_l is reported three ways — from the upper bounds of f, ρ_d and ρ_ic (the
//! safe lower bound on the margin of the Padé model: h is over-estimated, h_l under-estimated),
//! from the point estimates, and from the lower bounds. As an independent route the norms with
//! the exact delay are also computed ([`exact_l1`]) by integrating the impulse responses of the
//! delay equations themselves (trapezoidal rule on a grid that divides ε), which is how the
//! dependence on the Padé order n is checked.
//!
//! Hand-written because no crate computes L1 norms of delay systems or this bound; the rational
//! machinery (Padé, L1 norms with bounds) is `lacs-lti`'s.

pub use lacs_lti::L1Options;
use lacs_lti::{LtiError, Matrix, Ss, l1_norm, pade_tf};
use serde::Serialize;
use std::f64::consts::PI;

/// Errors of the Padé-bound analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PadeBoundError {
    /// The system matrices do not fit together or violate an assumption of Sec 4.1.
    #[error("invalid system: {0}")]
    InvalidSystem(String),
    /// A parameter (k, ρ, ε, order, tolerance) is out of range.
    #[error("invalid parameter: {0}")]
    InvalidParameter(String),
    /// The LTI numerics failed.
    #[error(transparent)]
    Lti(#[from] LtiError),
    /// An example name that is not known.
    #[error("unknown example `{0}` (known: ch4-unbounded, ch4-finite)")]
    UnknownExample(String),
}

/// Shorthand for results of this module.
pub type Result<T> = std::result::Result<T, PadeBoundError>;

/// The bound `d_η(δ)` on `∂η/∂r` over `‖r‖∞ ≤ δ` of Assumption 4.4.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Lipschitz {
    /// `d_η(δ) = value` for every δ (Sec 4.5.1: d_η = 2).
    Constant {
        /// The bound.
        value: f64,
    },
    /// `d_η(δ) = offset + slope δ` (Sec 4.5.2: 0.5 + 0.03 δ).
    Affine {
        /// Value at δ = 0.
        offset: f64,
        /// Growth per unit δ.
        slope: f64,
    },
}

impl Lipschitz {
    /// `d_η(δ)`.
    pub fn at(&self, delta: f64) -> f64 {
        match *self {
            Lipschitz::Constant { value } => value,
            Lipschitz::Affine { offset, slope } => offset + slope * delta,
        }
    }
}

/// The constants of the stability condition (4.51)/(4.103) that are not transfer functions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoundSpec {
    /// `d_η(δ)` of Assumption 4.4.
    pub d_eta: Lipschitz,
    /// `Z ≥ sup_t ‖η(t, 0)‖` of Assumption 4.4.
    pub z: f64,
    /// Bound b_d on ‖y_d‖_L∞ (Definition 4.1).
    pub b_d: f64,
    /// Bound b_ic on ‖r0‖∞ (Definition 4.1).
    pub b_ic: f64,
}

impl BoundSpec {
    /// `L_ρ = (ρ + 1)/ρ · d_η(ρ + 1)` (4.52).
    pub fn l_rho(&self, rho: f64) -> f64 {
        (rho + 1.0) / rho * self.d_eta.at(rho + 1.0)
    }

    /// The denominator `L_ρ ρ + Z` of (4.51).
    pub fn denominator(&self, rho: f64) -> f64 {
        self.l_rho(rho) * rho + self.z
    }
}

/// The linear data of (4.4): `ṙ = A_m r + B(ω u(t − ε) + η)`, `y = D r`.
#[derive(Debug, Clone, PartialEq)]
pub struct PadeSystem {
    a_m: Matrix,
    b: Matrix,
    d: Matrix,
    omega: Matrix,
    k_d: Matrix,
    lambda_max: f64,
}

/// Lower bound, point estimate and upper bound of one quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bracket {
    /// Certified lower bound.
    pub lower: f64,
    /// Point estimate.
    pub estimate: f64,
    /// Certified upper bound.
    pub upper: f64,
}

impl Bracket {
    fn infinite() -> Self {
        Self {
            lower: f64::INFINITY,
            estimate: f64::INFINITY,
            upper: f64::INFINITY,
        }
    }
}

/// Which transfer matrix of Sec 4.2.2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Transfer {
    /// `Φ(s; ε) = H (I + ω e^{−εs} F)` (4.41): η ↦ r.
    Phi,
    /// `Ψ(s; ε) = H ω e^{−εs} F K_d` (4.42): y_d ↦ r.
    Psi,
    /// `F(s; ε) = −k (sI + k ω e^{−εs})⁻¹` (4.36): η ↦ u.
    F,
}

fn check_positive(name: &str, x: f64) -> Result<()> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(PadeBoundError::InvalidParameter(format!(
            "{name} = {x} must be positive and finite"
        )))
    }
}

impl PadeSystem {
    /// The Hurwitz state matrix A_m of the linear part (4.1).
    pub fn a_m(&self) -> &Matrix {
        &self.a_m
    }

    /// Checks the data of (4.4): A_m Hurwitz (n×n), B n×m of full column rank (Assumption 4.1),
    /// ω m×m symmetric positive definite (Assumption 4.2 and the orthogonal diagonalisation
    /// (4.57)), D m×n with `D A_m⁻¹ B` invertible (so that K_d of (4.5) exists).
    pub fn new(a_m: Matrix, b: Matrix, d: Matrix, omega: Matrix) -> Result<Self> {
        let n = a_m.nrows();
        let m = b.ncols();
        let bad = |s: String| Err(PadeBoundError::InvalidSystem(s));
        if a_m.ncols() != n || b.nrows() != n || d.ncols() != n || d.nrows() != m {
            return bad(format!(
                "A_m {}×{}, B {}×{}, D {}×{}: need A_m n×n, B n×m, D m×n",
                a_m.nrows(),
                a_m.ncols(),
                b.nrows(),
                b.ncols(),
                d.nrows(),
                d.ncols()
            ));
        }
        if n == 0 || m == 0 {
            return bad("empty system".into());
        }
        if omega.nrows() != m || omega.ncols() != m {
            return bad(format!(
                "ω is {}×{}, B has {m} columns",
                omega.nrows(),
                omega.ncols()
            ));
        }
        if !(a_m.is_finite() && b.is_finite() && d.is_finite() && omega.is_finite()) {
            return bad("non-finite entries".into());
        }
        let abscissa = a_m.spectral_abscissa()?;
        if abscissa >= 0.0 {
            return bad(format!("A_m is not Hurwitz (spectral abscissa {abscissa})"));
        }
        let asym = (0..m)
            .flat_map(|i| (0..m).map(move |j| (i, j)))
            .map(|(i, j)| (omega[(i, j)] - omega[(j, i)]).abs())
            .fold(0.0, f64::max);
        if asym > 1e-12 * omega.norm_fro().max(1.0) {
            return bad("ω must be symmetric (Assumption 4.2, (4.57))".into());
        }
        let eig = omega.symmetric_eigenvalues()?;
        let lambda_min = eig.first().copied().unwrap_or(0.0);
        let lambda_max = eig.last().copied().unwrap_or(0.0);
        if lambda_min <= 0.0 {
            return bad(format!(
                "ω must be positive definite (Assumption 4.2); smallest eigenvalue {lambda_min}"
            ));
        }
        if b.transpose().matmul(&b)?.determinant()?.abs() < 1e-14 {
            return bad("B must have full column rank (Assumption 4.1)".into());
        }
        let dab = d.matmul(&a_m.solve(&b)?)?;
        let k_d = dab.inverse().map_err(|_| {
            PadeBoundError::InvalidSystem(
                "D A_m⁻¹ B is singular: K_d of (4.5) does not exist".into(),
            )
        })?;
        Ok(Self {
            a_m,
            b,
            d,
            omega,
            k_d,
            lambda_max,
        })
    }

    /// State dimension n.
    pub fn n(&self) -> usize {
        self.a_m.nrows()
    }

    /// Input dimension m.
    pub fn m(&self) -> usize {
        self.b.ncols()
    }

    /// `K_d = (D A_m⁻¹ B)⁻¹` (4.5).
    pub fn k_d(&self) -> &Matrix {
        &self.k_d
    }

    /// The output matrix D.
    pub fn d(&self) -> &Matrix {
        &self.d
    }

    /// Largest eigenvalue of ω.
    pub fn lambda_max(&self) -> f64 {
        self.lambda_max
    }

    /// `ε_us = π / (2 k λ_max(ω))` (4.59): the smallest delay at which F(s; ε) has a pole on the
    /// imaginary axis.
    pub fn eps_us(&self, k: f64) -> f64 {
        PI / (2.0 * k * self.lambda_max)
    }

    /// `(sI − A_m)⁻¹` as a state-space system (its L1 norm is ρ_ic, (4.50)).
    pub fn resolvent(&self) -> Result<Ss> {
        let n = self.n();
        Ok(Ss::new(
            self.a_m.clone(),
            Matrix::identity(n),
            Matrix::identity(n),
            Matrix::zeros(n, n),
        )?)
    }

    /// A rational realisation of Φ (4.41), Ψ (4.42) or F (4.36) with `e^{−εs}` replaced by its
    /// (order, order) Padé approximant (exact for ε = 0). See the module documentation for the
    /// state equations.
    pub fn transfer(&self, which: Transfer, k: f64, eps: f64, order: usize) -> Result<Ss> {
        check_positive("k", k)?;
        if !(eps.is_finite() && eps >= 0.0) {
            return Err(PadeBoundError::InvalidParameter(format!(
                "delay ε = {eps} must be finite and nonnegative"
            )));
        }
        let (n, m) = (self.n(), self.m());
        let p = pade_tf(eps, order)?.to_ss()?;
        let np = p.nstates();
        let dp = p.d[(0, 0)];
        let ns = n + m + m * np;
        let (iu, ip) = (n, n + m);
        let mut a = Matrix::zeros(ns, ns);
        // ṙ = A_m r + B ω v, v = d_p u + C_p x_p
        let bw = self.b.matmul(&self.omega)?;
        for i in 0..n {
            for j in 0..n {
                a[(i, j)] = self.a_m[(i, j)];
            }
        }
        // u̇ = −k ω v
        for c in 0..m {
            for q in 0..np {
                let cq = p.c[(0, q)];
                for i in 0..n {
                    a[(i, ip + c * np + q)] += bw[(i, c)] * cq;
                }
                for i in 0..m {
                    a[(iu + i, ip + c * np + q)] += -k * self.omega[(i, c)] * cq;
                }
            }
            for i in 0..n {
                a[(i, iu + c)] += bw[(i, c)] * dp;
            }
            for i in 0..m {
                a[(iu + i, iu + c)] += -k * self.omega[(i, c)] * dp;
            }
            // ẋ_p = A_p x_p + B_p u (one copy per channel)
            for q in 0..np {
                for q2 in 0..np {
                    a[(ip + c * np + q, ip + c * np + q2)] = p.a[(q, q2)];
                }
                a[(ip + c * np + q, iu + c)] = p.b[(q, 0)];
            }
        }
        let mut b = Matrix::zeros(ns, m);
        match which {
            Transfer::Phi | Transfer::F => {
                for j in 0..m {
                    if which == Transfer::Phi {
                        for i in 0..n {
                            b[(i, j)] = self.b[(i, j)];
                        }
                    }
                    b[(iu + j, j)] = -k;
                }
            }
            Transfer::Psi => {
                for i in 0..m {
                    for j in 0..m {
                        b[(iu + i, j)] = -k * self.k_d[(i, j)];
                    }
                }
            }
        }
        let c = match which {
            Transfer::Phi | Transfer::Psi => Matrix::from_fn(n, ns, |i, j| f64::from(i == j)),
            Transfer::F => Matrix::from_fn(m, ns, |i, j| f64::from(j == iu + i)),
        };
        let rows = c.nrows();
        Ok(Ss::new(a, b, c, Matrix::zeros(rows, m))?)
    }
}

/// Which evaluation of the delay: its (n, n) Padé approximant, or the exact delay.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum DelayModel {
    /// `e^{−εs}` replaced by its (n, n) Padé approximant; norms with certified bounds.
    Pade(usize),
    /// The exact delay; norms by integration of the delay equations (an estimate, no bounds).
    Exact,
}

/// The L1 norm of `which` at (k, ε): a bracket for a Padé model, an estimate (lower = estimate
/// = upper) for the exact delay. An unstable realisation, or one too close to instability for
/// its decay to be certified, gives an infinite bracket (which can only lower ε_l).
pub fn norm(
    sys: &PadeSystem,
    which: Transfer,
    k: f64,
    eps: f64,
    model: DelayModel,
    opts: &L1Options,
) -> Result<Bracket> {
    let order = match model {
        DelayModel::Exact if eps > 0.0 => {
            let v = exact_l1(sys, which, k, eps, &ExactOptions::default())?;
            return Ok(Bracket {
                lower: v,
                estimate: v,
                upper: v,
            });
        }
        DelayModel::Exact => 0,
        DelayModel::Pade(n) => n,
    };
    let ss = sys.transfer(which, k, eps, order)?;
    match l1_norm(&ss, opts) {
        Ok(b) => Ok(Bracket {
            lower: b.lower,
            estimate: b.estimate,
            upper: b.upper,
        }),
        Err(LtiError::Unstable { .. } | LtiError::Uncertified(_) | LtiError::NoConvergence(_)) => {
            Ok(Bracket::infinite())
        }
        Err(e) => Err(e.into()),
    }
}

/// Settings of the exact-delay impulse-response integration ([`exact_l1`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactOptions {
    /// Steps per fastest time scale: `h ≤ 1/(steps_per_scale · max(k λ_max, ‖A_m‖))`.
    pub steps_per_scale: f64,
    /// The integration stops once the state over the last delay interval is below this
    /// fraction of its peak.
    pub decay: f64,
    /// Largest number of steps; reaching it gives an infinite norm (not decayed).
    pub max_steps: usize,
}

impl Default for ExactOptions {
    fn default() -> Self {
        Self {
            steps_per_scale: 40.0,
            decay: 1e-12,
            max_steps: 4_000_000,
        }
    }
}

/// `∫|ℓ|` of the linear interpolant between `a` and `b` over a step `h` (sign changes exact).
fn abs_trapezoid(a: f64, b: f64, h: f64) -> f64 {
    if a * b >= 0.0 {
        0.5 * h * (a.abs() + b.abs())
    } else {
        0.5 * h * (a * a + b * b) / (a.abs() + b.abs())
    }
}

/// The L1 norm (4.37) of Φ, Ψ or F with the exact delay `ε > 0`, from the impulse responses of
/// the delay equations (4.6), (4.31), (4.34) integrated by the trapezoidal rule on a grid with
/// `ε = M h` (so the jumps of the delayed impulse response fall on grid points). Second-order
/// accurate; no error bound. Not decayed within `max_steps` (ε at or beyond ε_us) gives ∞.
// The trapezoidal delay-equation kernel indexes several arrays in lockstep (state, delayed
// history ring, ω and propagator entries); index loops read closer to the equations here.
#[allow(clippy::needless_range_loop)]
pub fn exact_l1(
    sys: &PadeSystem,
    which: Transfer,
    k: f64,
    eps: f64,
    opts: &ExactOptions,
) -> Result<f64> {
    check_positive("k", k)?;
    check_positive("ε", eps)?;
    let (n, m) = (sys.n(), sys.m());
    let scale = (k * sys.lambda_max).max(sys.a_m.norm_inf());
    let h_target = 1.0 / (opts.steps_per_scale * scale);
    let mm = ((eps / h_target).ceil() as usize).max(4);
    let h = eps / mm as f64;
    // (I − h/2 A_m)⁻¹ and (I + h/2 A_m)
    let lhs = Matrix::identity(n).sub(&sys.a_m.scale(0.5 * h))?;
    let lhs_inv = lhs.inverse()?;
    let rhs = Matrix::identity(n).add(&sys.a_m.scale(0.5 * h))?;
    let step_r = lhs_inv.matmul(&rhs)?;
    let bw = sys.b.matmul(&sys.omega)?;
    let gain_r = lhs_inv.matmul(&bw)?.scale(0.5 * h);
    let out_rows = match which {
        Transfer::Phi | Transfer::Psi => n,
        Transfer::F => m,
    };
    let mut row_sums = vec![0.0; out_rows];
    // history of u on the grid: hist[j mod (mm+1)] = u_j (right limits), m values each
    let len = mm + 1;
    let mut hist = vec![0.0; len * m];
    let mut r = vec![0.0; n];
    let mut rn = vec![0.0; n];
    let mut u = vec![0.0; m];
    let mut un = vec![0.0; m];
    let mut dsum = vec![0.0; m];
    let mut wv = vec![0.0; n];
    for col in 0..m {
        // impulse in input `col`: u(0+) = −k w, r(0+) = B w_η
        let w: Vec<f64> = match which {
            Transfer::Psi => (0..m).map(|i| sys.k_d[(i, col)]).collect(),
            _ => (0..m).map(|i| f64::from(i == col)).collect(),
        };
        for i in 0..m {
            u[i] = -k * w[i];
        }
        for i in 0..n {
            r[i] = if which == Transfer::Phi {
                sys.b[(i, col)]
            } else {
                0.0
            };
        }
        hist.fill(0.0);
        hist[..m].copy_from_slice(&u);
        let mut peak = 0.0f64;
        let mut window_max = 0.0f64;
        let mut step = 0usize;
        loop {
            // delayed u at the two ends of step [t_i, t_{i+1}], t_i = i h:
            // right limit at t_i − ε (index i − M), left limit at t_{i+1} − ε (index i + 1 − M)
            let (ja, jb) = (step as isize - mm as isize, step as isize + 1 - mm as isize);
            for c in 0..m {
                let a = if ja >= 0 {
                    hist[(ja as usize % len) * m + c]
                } else {
                    0.0
                };
                let b = if jb > 0 {
                    hist[(jb as usize % len) * m + c]
                } else {
                    0.0
                };
                dsum[c] = a + b;
            }
            for i in 0..m {
                let mut s = 0.0;
                for c in 0..m {
                    s += sys.omega[(i, c)] * dsum[c];
                }
                un[i] = u[i] - 0.5 * h * k * s;
            }
            for i in 0..n {
                let mut s = 0.0;
                for j in 0..n {
                    s += step_r[(i, j)] * r[j];
                }
                let mut g = 0.0;
                for c in 0..m {
                    g += gain_r[(i, c)] * dsum[c];
                }
                wv[i] = s + g;
            }
            rn.copy_from_slice(&wv);
            match which {
                Transfer::Phi | Transfer::Psi => {
                    for i in 0..n {
                        row_sums[i] += abs_trapezoid(r[i], rn[i], h);
                    }
                }
                Transfer::F => {
                    for i in 0..m {
                        row_sums[i] += abs_trapezoid(u[i], un[i], h);
                    }
                }
            }
            step += 1;
            std::mem::swap(&mut r, &mut rn);
            std::mem::swap(&mut u, &mut un);
            let slot = step % len;
            hist[slot * m..(slot + 1) * m].copy_from_slice(&u);
            let size = r.iter().chain(u.iter()).fold(0.0f64, |a, x| a.max(x.abs()));
            peak = peak.max(size);
            window_max = window_max.max(size);
            if step.is_multiple_of(mm) {
                if step > 2 * mm && window_max <= opts.decay * peak {
                    break;
                }
                window_max = 0.0;
            }
            if step >= opts.max_steps || !size.is_finite() {
                return Ok(f64::INFINITY);
            }
        }
    }
    Ok(row_sums.iter().copied().fold(0.0, f64::max))
}

/// The stability-condition terms at one (k, ε, ρ): the norms and `h(ε, ρ)` (4.103).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HPoint {
    /// Delay ε (s).
    pub eps: f64,
    /// f(ε) = ‖Φ‖_L1 (4.43).
    pub f: Bracket,
    /// ρ_d(ε) = ‖Ψ‖_L1 (4.49).
    pub rho_d: Bracket,
    /// h(ε, ρ) = f + ρ_d b_d / (L_ρ ρ + Z) (4.103).
    pub h: Bracket,
}

/// ε_l three ways: from upper bounds (safe), from estimates, from lower bounds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EpsL {
    /// First ε where h computed from upper bounds (and h_l from the upper bound of ρ_ic)
    /// reaches h_l: the safe value. `None`: the condition fails already at ε = 0.
    pub safe: Option<f64>,
    /// The same from the point estimates.
    pub estimate: Option<f64>,
    /// The same from the lower bounds (an upper bound on the Padé model's ε_l).
    pub optimistic: Option<f64>,
}

/// The Padé-bound analysis of one system: the linear data, the constants, the delay model and
/// the L1 accuracy.
#[derive(Debug, Clone, PartialEq)]
pub struct PadeBound {
    /// The linear data of (4.4).
    pub system: PadeSystem,
    /// d_η, Z, b_d, b_ic.
    pub spec: BoundSpec,
    /// Padé order or exact delay.
    pub model: DelayModel,
    /// Accuracy of each L1 norm.
    pub l1: L1Options,
    rho_ic: Bracket,
    ic_reading: IcReading,
}

/// The two readings of the initial-condition term `ρ_ic b_ic` of (4.103).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum IcReading {
    /// `ρ_ic = ‖(sI − A_m)⁻¹‖_L1` (4.50) as printed: a bound over every `‖r0‖∞ ≤ b_ic`.
    L1,
    /// The peak of the free response from the initial condition simulated,
    /// `‖e^{A_m t} r0‖_L∞` ([`crate::free_response`]), as (2.65) and (7.10) use it; held as
    /// `ρ_ic = peak / b_ic` so that `ρ_ic b_ic` is the peak.
    Peak,
}

/// Settings of the ε_l search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    /// Number of scan intervals on [0, ε_us] before bisection.
    pub scan: usize,
    /// Bisection resolution relative to ε_us.
    pub rel_tol: f64,
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self {
            scan: 16,
            rel_tol: 1e-3,
        }
    }
}

impl PadeBound {
    /// Sets up the analysis and computes ρ_ic (4.50).
    pub fn new(
        system: PadeSystem,
        spec: BoundSpec,
        model: DelayModel,
        l1: L1Options,
    ) -> Result<Self> {
        check_positive("b_d", spec.b_d)?;
        check_positive("b_ic", spec.b_ic)?;
        if !(spec.z.is_finite() && spec.z >= 0.0) {
            return Err(PadeBoundError::InvalidParameter(format!(
                "Z = {} must be finite and nonnegative",
                spec.z
            )));
        }
        let d0 = spec.d_eta.at(0.0);
        let d1 = spec.d_eta.at(1e6);
        if !(d0.is_finite() && d0 > 0.0 && d1.is_finite() && d1 > 0.0) {
            return Err(PadeBoundError::InvalidParameter(
                "d_η(δ) must be positive and finite".into(),
            ));
        }
        if let DelayModel::Pade(0) = model {
            return Err(PadeBoundError::InvalidParameter(
                "Padé order must be at least 1".into(),
            ));
        }
        let b = l1_norm(&system.resolvent()?, &l1)?;
        Ok(Self {
            system,
            spec,
            model,
            l1,
            rho_ic: Bracket {
                lower: b.lower,
                estimate: b.estimate,
                upper: b.upper,
            },
            ic_reading: IcReading::L1,
        })
    }

    /// The same analysis under the [`IcReading::Peak`] reading: `ρ_ic b_ic` replaced by the
    /// peak of the free response from `r0`.
    ///
    /// # Errors
    /// As [`crate::free_response::free_response_peak`].
    pub fn with_free_response_peak(&self, r0: &[f64]) -> Result<Self> {
        let p = crate::free_response::free_response_peak(&self.system.a_m, r0)?;
        let b_ic = self.spec.b_ic;
        Ok(Self {
            rho_ic: Bracket {
                lower: p.lower / b_ic,
                estimate: p.estimate / b_ic,
                upper: p.upper / b_ic,
            },
            ic_reading: IcReading::Peak,
            ..self.clone()
        })
    }

    /// ρ_ic: `‖(sI − A_m)⁻¹‖_L1` (4.50), or the free-response peak over b_ic
    /// ([`Self::ic_reading`]).
    pub fn rho_ic(&self) -> Bracket {
        self.rho_ic
    }

    /// Which reading of the initial-condition term `ρ_ic` holds.
    pub fn ic_reading(&self) -> IcReading {
        self.ic_reading
    }

    /// h_l(ρ) = (ρ − ρ_ic b_ic)/(L_ρ ρ + Z) (4.103); `lower` uses the upper bound of ρ_ic.
    pub fn h_l(&self, rho: f64) -> Bracket {
        let den = self.spec.denominator(rho);
        let v = |ric: f64| (rho - ric * self.spec.b_ic) / den;
        Bracket {
            lower: v(self.rho_ic.upper),
            estimate: v(self.rho_ic.estimate),
            upper: v(self.rho_ic.lower),
        }
    }

    /// f, ρ_d and h(ε, ρ) (4.103) at bandwidth k.
    pub fn h(&self, k: f64, eps: f64, rho: f64) -> Result<HPoint> {
        check_positive("ρ", rho)?;
        let f = norm(&self.system, Transfer::Phi, k, eps, self.model, &self.l1)?;
        let rho_d = norm(&self.system, Transfer::Psi, k, eps, self.model, &self.l1)?;
        let w = self.spec.b_d / self.spec.denominator(rho);
        Ok(HPoint {
            eps,
            f,
            rho_d,
            h: Bracket {
                lower: f.lower + w * rho_d.lower,
                estimate: f.estimate + w * rho_d.estimate,
                upper: f.upper + w * rho_d.upper,
            },
        })
    }

    /// g(ε) = ‖F‖_L1 (4.38).
    pub fn g(&self, k: f64, eps: f64) -> Result<Bracket> {
        norm(&self.system, Transfer::F, k, eps, self.model, &self.l1)
    }

    /// ε_l (Lemma 4.6, (4.103)): the first ε in [0, ε_us] at which h(ε, ρ) reaches h_l(ρ), found
    /// by a scan and bisection, in the three readings of [`EpsL`].
    pub fn eps_l(&self, k: f64, rho: f64, search: &SearchOptions) -> Result<EpsL> {
        check_positive("k", k)?;
        check_positive("ρ", rho)?;
        if search.scan == 0 || !(search.rel_tol > 0.0 && search.rel_tol < 1.0) {
            return Err(PadeBoundError::InvalidParameter(
                "scan must be positive and rel_tol in (0, 1)".into(),
            ));
        }
        let hl = self.h_l(rho);
        let eps_us = self.system.eps_us(k);
        // margin(ε) > 0 while the condition holds, per reading
        let margins = |p: &HPoint| {
            [
                hl.lower - p.h.upper,
                hl.estimate - p.h.estimate,
                hl.upper - p.h.lower,
            ]
        };
        let mut result = [None; 3];
        let p0 = self.h(k, 0.0, rho)?;
        let m0 = margins(&p0);
        let mut bracket: [Option<(f64, f64)>; 3] = [None; 3];
        let mut prev = 0.0;
        let mut open: Vec<usize> = (0..3).filter(|&i| m0[i] > 0.0).collect();
        for s in 1..=search.scan {
            if open.is_empty() {
                break;
            }
            let eps = eps_us * s as f64 / search.scan as f64;
            let m = margins(&self.h(k, eps, rho)?);
            open.retain(|&i| {
                if m[i] <= 0.0 {
                    bracket[i] = Some((prev, eps));
                    false
                } else {
                    true
                }
            });
            prev = eps;
        }
        for i in open {
            // still satisfied at ε_us (possible only with the Padé model's own crossing)
            result[i] = Some(eps_us);
        }
        // joint bisection: one evaluation serves every reading whose bracket contains it
        let tol = search.rel_tol * eps_us;
        while let Some(i) = (0..3)
            .filter(|&i| bracket[i].is_some_and(|(lo, hi)| hi - lo > tol))
            .max_by(|&a, &b| {
                let w = |i: usize| bracket[i].map_or(0.0, |(lo, hi)| hi - lo);
                w(a).total_cmp(&w(b))
            })
        {
            let Some((lo, hi)) = bracket[i] else { break };
            let mid = 0.5 * (lo + hi);
            let m = margins(&self.h(k, mid, rho)?);
            for (j, b) in bracket.iter_mut().enumerate() {
                if let Some((lo, hi)) = *b
                    && lo < mid
                    && mid < hi
                {
                    *b = Some(if m[j] > 0.0 { (mid, hi) } else { (lo, mid) });
                }
            }
        }
        for i in 0..3 {
            if let Some((lo, _)) = bracket[i] {
                result[i] = Some(lo);
            }
        }
        Ok(EpsL {
            safe: result[0],
            estimate: result[1],
            optimistic: result[2],
        })
    }

    /// Whether the condition (4.103) holds at ε = 0 in each reading (safe, estimate,
    /// optimistic) — (4.53).
    fn holds_at_zero(&self, k: f64, rho: f64) -> Result<[bool; 3]> {
        let hl = self.h_l(rho);
        let p = self.h(k, 0.0, rho)?;
        Ok([
            p.h.upper < hl.lower,
            p.h.estimate < hl.estimate,
            p.h.lower < hl.upper,
        ])
    }

    /// The smallest bandwidth k for which the condition (4.103) holds at ε = 0 (4.53), with ρ_ref
    /// chosen at each k by `choice`, by bisection on [k_lo, k_hi] to relative resolution
    /// `rel_tol`, in the three readings (safe = from upper bounds, the largest). `None` when it
    /// fails at `k_hi` or holds already at `k_lo`.
    pub fn critical_k(
        &self,
        choice: RhoChoice,
        k_lo: f64,
        k_hi: f64,
        rel_tol: f64,
    ) -> Result<[Option<f64>; 3]> {
        check_positive("k_lo", k_lo)?;
        if !(k_hi > k_lo && k_hi.is_finite() && rel_tol > 0.0 && rel_tol < 1.0) {
            return Err(PadeBoundError::InvalidParameter(
                "need 0 < k_lo < k_hi and rel_tol in (0, 1)".into(),
            ));
        }
        let holds = |k: f64| -> Result<[bool; 3]> {
            let rho = self.rho_for(k, choice)?;
            self.holds_at_zero(k, rho)
        };
        let lo0 = holds(k_lo)?;
        let hi0 = holds(k_hi)?;
        let mut out = [None; 3];
        for i in 0..3 {
            if lo0[i] || !hi0[i] {
                continue;
            }
            let (mut lo, mut hi) = (k_lo, k_hi);
            while hi - lo > rel_tol * hi {
                let mid = (lo * hi).sqrt();
                if holds(mid)?[i] {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            out[i] = Some(hi);
        }
        Ok(out)
    }

    /// The ρ in (ρ_lo, ρ_hi) that maximises `h_l(ρ) − h(0, ρ)` (the heuristic of Sec 4.5.2),
    /// from the point estimates, by golden-section search on log ρ (the gap is unimodal here:
    /// a ratio of a linear and a quadratic function of ρ minus a constant), and the gap there.
    pub fn best_rho(&self, k: f64, rho_lo: f64, rho_hi: f64) -> Result<(f64, f64)> {
        check_positive("ρ_lo", rho_lo)?;
        if !(rho_hi > rho_lo && rho_hi.is_finite()) {
            return Err(PadeBoundError::InvalidParameter(
                "need 0 < ρ_lo < ρ_hi".into(),
            ));
        }
        let p = self.h(k, 0.0, 1.0)?;
        let gap = |rho: f64| {
            let den = self.spec.denominator(rho);
            (rho - self.rho_ic.estimate * self.spec.b_ic - p.rho_d.estimate * self.spec.b_d) / den
                - p.f.estimate
        };
        let (mut a, mut b) = (rho_lo.ln(), rho_hi.ln());
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let mut c = b - g * (b - a);
        let mut d = a + g * (b - a);
        let (mut fc, mut fd) = (gap(c.exp()), gap(d.exp()));
        while b - a > 1e-9 {
            if fc > fd {
                b = d;
                d = c;
                fd = fc;
                c = b - g * (b - a);
                fc = gap(c.exp());
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + g * (b - a);
                fd = gap(d.exp());
            }
        }
        let rho = (0.5 * (a + b)).exp();
        Ok((rho, gap(rho)))
    }
}

/// How ρ_ref is chosen for each bandwidth.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RhoChoice {
    /// A fixed ρ_ref (Sec 4.5.1 uses 1000).
    Fixed(f64),
    /// The maximiser of h_l(ρ) − h(0, ρ) at each k (the heuristic of Sec 4.5.2).
    MaximiseGap,
}

/// Largest ρ considered by [`RhoChoice::MaximiseGap`].
pub const RHO_SEARCH_MAX: f64 = 1e6;

/// One row of the ε_l table (Figs 4.4, 4.5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EpsLRow {
    /// Filter bandwidth k (rad/s).
    pub k: f64,
    /// ρ_ref used.
    pub rho: f64,
    /// ε_l (s) in the three readings.
    pub eps_l: EpsL,
    /// ε_us (4.59) (s).
    pub eps_us: f64,
    /// h(0, ρ) and its parts.
    pub at_zero: HPoint,
    /// h_l(ρ).
    pub h_l: Bracket,
}

impl PadeBound {
    /// The ρ_ref for bandwidth k under `choice`.
    pub fn rho_for(&self, k: f64, choice: RhoChoice) -> Result<f64> {
        match choice {
            RhoChoice::Fixed(rho) => {
                check_positive("ρ", rho)?;
                Ok(rho)
            }
            RhoChoice::MaximiseGap => {
                let lo = (self.rho_ic.upper * self.spec.b_ic).max(1e-9);
                Ok(self.best_rho(k, lo, RHO_SEARCH_MAX)?.0)
            }
        }
    }

    /// ε_l, ε_us and the terms at ε = 0 for each bandwidth, evaluated in parallel.
    pub fn table(
        &self,
        ks: &[f64],
        choice: RhoChoice,
        search: &SearchOptions,
    ) -> Result<Vec<EpsLRow>> {
        use rayon::prelude::*;
        ks.par_iter()
            .map(|&k| {
                let rho = self.rho_for(k, choice)?;
                Ok(EpsLRow {
                    k,
                    rho,
                    eps_l: self.eps_l(k, rho, search)?,
                    eps_us: self.system.eps_us(k),
                    at_zero: self.h(k, 0.0, rho)?,
                    h_l: self.h_l(rho),
                })
            })
            .collect()
    }
}

/// A named example of Sec 4.5 with its constants and the paper's choice of ρ.
#[derive(Debug, Clone, PartialEq)]
pub struct Example {
    /// Preset identifier (`ch4-unbounded`, `ch4-finite`).
    pub id: &'static str,
    /// The linear data (4.104).
    pub system: PadeSystem,
    /// d_η, Z, b_d, b_ic.
    pub spec: BoundSpec,
    /// The paper's ρ: a fixed value (1000, Sec 4.5.1) or `None` for the maximiser of
    /// h_l(ρ) − h(0, ρ) (Sec 4.5.2).
    pub rho: Option<f64>,
    /// How Z was determined from Assumption 4.4.
    pub z_reason: &'static str,
    /// The initial condition r0 of the section's simulations (the plant catalogue's), for the
    /// [`IcReading::Peak`] reading.
    pub r0: Vec<f64>,
}

/// The 2-D linear data (4.104): A_m = [[0, 1], [−1, −1.4]], B = (0, 1)ᵀ, ω = 1.2, D = (1 0).
pub fn system_4_104() -> Result<PadeSystem> {
    PadeSystem::new(
        Matrix::from_rows(&[[0.0, 1.0], [-1.0, -1.4]])?,
        Matrix::from_rows(&[[0.0], [1.0]])?,
        Matrix::from_rows(&[[1.0, 0.0]])?,
        Matrix::from_rows(&[[1.2]])?,
    )
}

/// The examples of Sec 4.5 by preset identifier.
pub fn example(id: &str) -> Result<Example> {
    match id {
        "ch4-unbounded" => Ok(Example {
            id: "ch4-unbounded",
            system: system_4_104()?,
            spec: BoundSpec {
                d_eta: Lipschitz::Constant { value: 2.0 },
                z: 0.5,
                b_d: 10.0,
                b_ic: 5.0,
            },
            rho: Some(1000.0),
            r0: lacs_plants::chapter4::Example::Unbounded
                .r0()
                .as_slice()
                .to_vec(),
            z_reason: "η(t, 0) = 0.5 − 0.8 e^{−0.3t} from (4.105) (sin 0 = 0, cos 0 = 1), which runs \
                       from −0.3 at t = 0 up to 0.5 as t → ∞: the least Z with ‖η(t, 0)‖ ≤ Z is 0.5",
        }),
        "ch4-finite" => Ok(Example {
            id: "ch4-finite",
            system: system_4_104()?,
            spec: BoundSpec {
                d_eta: Lipschitz::Affine {
                    offset: 0.5,
                    slope: 0.03,
                },
                z: 0.0,
                b_d: 5.0,
                b_ic: 2.0,
            },
            rho: None,
            r0: lacs_plants::chapter4::Example::Finite
                .r0()
                .as_slice()
                .to_vec(),
            z_reason: "η(t, 0) = 0 for (4.106) (both terms carry a factor r1 or r2), so every Z > 0 \
                       satisfies Assumption 4.4 and the condition is tightest in the limit Z → 0",
        }),
        other => Err(PadeBoundError::UnknownExample(other.to_string())),
    }
}
