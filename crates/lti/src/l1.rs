//! Impulse responses and L1 norms of stable rational transfer matrices with lower and upper
//! bounds.
//!
//! For `G(s) = C (sI − A)⁻¹ B + D` the L1 (peak-to-peak induced ∞) norm is
//! `‖G‖_L1 = max_i Σ_j ( |d_ij| + ∫₀^∞ |g_ij(t)| dt )`, `g(t) = C e^{At} B` (the direct term
//! is an impulse of weight `d_ij`, counted by its absolute value). It is computed as follows.
//!
//! 1. The realisation is balanced (diagonal similarity, powers of two), which leaves `G`
//!    unchanged and keeps companion-form realisations well scaled.
//! 2. On `[0, T]` the state `x(t) = e^{At} B` is propagated exactly, step by step, with
//!    `Φ_l = e^{A h_l}` for step lengths `h_l = h_0 2^l` chosen adaptively. On each step `g` is
//!    replaced by its linear interpolant `ℓ`, whose `∫|ℓ|` is exact (sign changes included),
//!    and `|g − ℓ| ≤ M₂ (t − t_k)(t_{k+1} − t)/2` with `M₂ ≥ max |g_ij''|` on the step gives
//!    `∫|g_ij| ∈ [∫|ℓ| − M₂h³/12, ∫|ℓ| + M₂h³/12]`. `M₂` uses the exact end values
//!    `g''(t_k) = CA²x(t_k)`, `g''(t_{k+1})` and a third-derivative bound
//!    `|g_ij'''| ≤ ‖c_i‖_{P⁻¹} ‖A³x_j(t_k)‖_P =: M₃` (e^{As} commutes with A³ and does not
//!    grow the P-norm, see 3): `M₂ = min((|g''(t_k)| + |g''(t_{k+1})| + M₃h)/2,
//!    ‖c_i‖_{P⁻¹} ‖A²x_j(t_k)‖_P)`, so it follows the actual curvature of the response.
//! 3. The tail `∫_T^∞ |g_ij|` lies in `[0, ‖c_i‖_{P⁻¹} ‖x_j(T)‖_P / α]`, where `P` solves
//!    `AᵀP + PA = −I` and `α > 0` is the decay rate `‖e^{At}x‖_P ≤ e^{−αt}‖x‖_P`, verified a
//!    posteriori as `α = λ_min(L⁻¹(−AᵀP − PA)L⁻ᵀ)/2` with `P = LLᵀ` from the computed `P`.
//! 4. A first pass at a loose tolerance (error per unit time tied to the running mean of the
//!    integrand) measures the norm S and the horizon T; the final pass allows the error
//!    density `0.6 · rel_tol · S / T` per unit time and stops when the tail bound is below a
//!    quarter of the tolerance. Steps double after easy steps and halve on rejection.
//!
//! What is certified: steps 2–3 are rigorous inequalities for the exact `Φ`, `P`, `α`; the
//! computed `Φ`, the products and the sums carry floating-point rounding (relative 1e-16 per
//! operation, accumulated over up to `max_steps` steps) which is not enclosed, so the bounds
//! are certified up to rounding, not in interval arithmetic. The point estimate `∫|ℓ|`
//! is the usual trapezoid-like value; it always lies inside the bounds.

use crate::error::{LtiError, Result};
use crate::expm::{balance, expm};
use crate::lyap::lyapunov;
use crate::matrix::Matrix;
use crate::ss::Ss;

/// Accuracy controls of [`l1_norm`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct L1Options {
    /// Target relative gap `(upper − lower) / lower`.
    pub rel_tol: f64,
    /// Largest number of propagation steps in one pass (bounds stay valid, only wider, when
    /// it is reached).
    pub max_steps: usize,
}

impl Default for L1Options {
    fn default() -> Self {
        Self {
            rel_tol: 1e-6,
            max_steps: 1_000_000,
        }
    }
}

/// Bounds on the L1 contribution of one output row, `Σ_j (|d_ij| + ∫|g_ij|)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RowBounds {
    /// Certified lower bound.
    pub lower: f64,
    /// Certified upper bound (quadrature error and tail included).
    pub upper: f64,
    /// Point estimate (inside the bounds).
    pub estimate: f64,
}

/// Result of [`l1_norm`]: bounds on `‖G‖_L1` and on each row sum.
#[derive(Clone, Debug, PartialEq)]
pub struct L1Bounds {
    /// Lower bound of the norm (max over rows of the row lower bounds).
    pub lower: f64,
    /// Upper bound of the norm (max over rows of the row upper bounds).
    pub upper: f64,
    /// Point estimate of the norm.
    pub estimate: f64,
    /// Per-row bounds.
    pub rows: Vec<RowBounds>,
    /// Horizon T (s) integrated numerically; the rest is the tail bound.
    pub horizon_s: f64,
    /// Number of accepted steps of the final pass.
    pub steps: usize,
    /// Verified exponential decay rate α (1/s) of the P-norm used in the tail bound.
    pub decay_rate: f64,
    /// True when `upper − lower ≤ rel_tol · lower` was reached within `max_steps`.
    pub converged: bool,
}

/// Sampled impulse response `C e^{A t_k} B`, `t_k = k dt`, k = 0..n_samples (the direct term
/// `D δ(t)` is not sampled).
pub fn impulse(sys: &Ss, dt: f64, n_samples: usize) -> Result<Vec<Matrix>> {
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(LtiError::InvalidArgument(format!("time step {dt}")));
    }
    let phi = expm(&sys.a.scale(dt))?;
    let mut x = sys.b.clone();
    let mut out = Vec::with_capacity(n_samples);
    for _ in 0..n_samples {
        out.push(sys.c.matmul(&x)?);
        x = phi.matmul(&x)?;
    }
    Ok(out)
}

/// Number of step levels `h_l = h_0 2^l`.
const LEVELS: usize = 40;

/// Data fixed for all passes of the quadrature.
struct Prepared {
    n: usize,
    m: usize,
    p: usize,
    /// Smallest step h_0.
    h0: f64,
    /// `Φ_l = e^{A h_0 2^l}`, row-major.
    phis: Vec<Vec<f64>>,
    b: Matrix,
    c: Vec<f64>,
    /// Cholesky factor of P (lower), row-major.
    l: Vec<f64>,
    alpha: f64,
    /// ‖c_i‖_{P⁻¹} per row.
    w: Vec<f64>,
    /// C A² (p×n, row-major), for the exact second derivative at the grid points.
    ca2: Vec<f64>,
    /// A² and A³ (n×n, row-major), for the derivative bounds.
    a2: Vec<f64>,
    a3: Vec<f64>,
    d_row: Vec<f64>,
}

/// How the error allowance of a pass is set.
#[derive(Clone, Copy)]
enum Allowance {
    /// Error per unit time ≤ tol × running mean of the largest row integral.
    Running { tol: f64 },
    /// Error per unit time ≤ a fixed density; stop when the tail ≤ `tail_stop`.
    Fixed { density: f64, tail_stop: f64 },
}

struct Pass {
    lower: Vec<f64>,
    upper: Vec<f64>,
    estimate: Vec<f64>,
    horizon: f64,
    steps: usize,
    hit_cap: bool,
}

fn cholesky(p: &Matrix) -> Result<Matrix> {
    let n = p.nrows();
    let mut l = Matrix::zeros(n, n);
    for j in 0..n {
        let mut d = p[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if d <= 0.0 || !d.is_finite() {
            return Err(LtiError::Uncertified(
                "Lyapunov solution is not positive definite".into(),
            ));
        }
        let d = d.sqrt();
        l[(j, j)] = d;
        for i in j + 1..n {
            let mut s = p[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / d;
        }
    }
    Ok(l)
}

/// Solves `L y = v` (L lower triangular) in place.
fn forward_subst(l: &Matrix, v: &mut [f64]) {
    let n = l.nrows();
    for i in 0..n {
        let mut s = v[i];
        for k in 0..i {
            s -= l[(i, k)] * v[k];
        }
        v[i] = s / l[(i, i)];
    }
}

/// `L⁻¹ M L⁻ᵀ` for a lower-triangular `L`.
fn congruence_inv(l: &Matrix, m: &Matrix) -> Matrix {
    let n = l.nrows();
    let mut s = m.clone();
    for _ in 0..2 {
        let mut out = Matrix::zeros(n, n);
        for j in 0..n {
            let mut col: Vec<f64> = (0..n).map(|i| s[(i, j)]).collect();
            forward_subst(l, &mut col);
            for i in 0..n {
                out[(j, i)] = col[i];
            }
        }
        s = out;
    }
    s
}

fn p_inv_norm(l: &Matrix, row: &[f64]) -> f64 {
    let mut v = row.to_vec();
    forward_subst(l, &mut v);
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn prepare(sys: &Ss) -> Result<Prepared> {
    let (n, m, p) = (sys.nstates(), sys.ninputs(), sys.noutputs());
    let (a, t) = balance(&sys.a);
    let b = Matrix::from_fn(n, m, |i, j| sys.b[(i, j)] / t[i]);
    let c = Matrix::from_fn(p, n, |i, j| sys.c[(i, j)] * t[j]);
    let d_row = (0..p)
        .map(|i| sys.d.row(i).iter().map(|x| x.abs()).sum())
        .collect();
    let pm = lyapunov(&a, &Matrix::identity(n))?;
    let l = cholesky(&pm)?;
    let mneg = a.transpose().matmul(&pm)?.add(&pm.matmul(&a)?)?.scale(-1.0);
    let s = congruence_inv(&l, &mneg);
    let s = Matrix::from_fn(n, n, |i, j| 0.5 * (s[(i, j)] + s[(j, i)]));
    let lam_min = s.symmetric_eigenvalues()?.first().copied().unwrap_or(0.0);
    let alpha = 0.5 * lam_min;
    if alpha.is_nan() || alpha <= 0.0 {
        return Err(LtiError::Uncertified(format!(
            "no positive decay rate could be verified (λ_min = {lam_min})"
        )));
    }
    let w = (0..p).map(|i| p_inv_norm(&l, c.row(i))).collect();
    let ca2 = c.matmul(&a)?.matmul(&a)?;
    let a2 = a.matmul(&a)?;
    let a3 = a2.matmul(&a)?;
    let h0 = 1e-3 / a.norm_fro();
    let mut phis = Vec::with_capacity(LEVELS);
    for lev in 0..LEVELS {
        phis.push(
            expm(&a.scale(h0 * 2f64.powi(lev as i32)))?
                .as_slice()
                .to_vec(),
        );
    }
    Ok(Prepared {
        n,
        m,
        p,
        h0,
        phis,
        b,
        c: c.as_slice().to_vec(),
        l: l.as_slice().to_vec(),
        alpha,
        w,
        ca2: ca2.as_slice().to_vec(),
        a2: a2.as_slice().to_vec(),
        a3: a3.as_slice().to_vec(),
        d_row,
    })
}

/// `g = rows · x` for a row-major p×n `rows` and n×m `x`.
fn apply(rows: &[f64], x: &[f64], g: &mut [f64], n: usize, m: usize) {
    for (i, gi) in g.chunks_exact_mut(m).enumerate() {
        let r = &rows[i * n..(i + 1) * n];
        for (j, gij) in gi.iter_mut().enumerate() {
            let mut s = 0.0;
            for k in 0..n {
                s += r[k] * x[k * m + j];
            }
            *gij = s;
        }
    }
}

impl Prepared {
    /// ‖x_j‖_P = ‖Lᵀ x_j‖ for every column j of the row-major n×m state.
    fn p_norms(&self, x: &[f64], out: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        for (j, o) in out.iter_mut().enumerate() {
            let mut s = 0.0;
            for k in 0..n {
                let mut y = 0.0;
                for i in k..n {
                    y += self.l[i * n + k] * x[i * m + j];
                }
                s += y * y;
            }
            *o = s.sqrt();
        }
    }

    fn pass(&self, allow: Allowance, max_steps: usize) -> Pass {
        let (n, m, p) = (self.n, self.m, self.p);
        let mut x = self.b.as_slice().to_vec();
        let mut xn = vec![0.0; n * m];
        let mut g0 = vec![0.0; p * m];
        let mut g1 = vec![0.0; p * m];
        let mut d0 = vec![0.0; p * m];
        let mut d1 = vec![0.0; p * m];
        let mut lin = vec![0.0; p * m];
        let mut err = vec![0.0; p * m];
        let mut lower = vec![0.0; p];
        let mut upper = vec![0.0; p];
        let mut est = vec![0.0; p];
        let mut xp = vec![0.0; m];
        let mut y = vec![0.0; n * m];
        let mut a2p = vec![0.0; m];
        let mut a3p = vec![0.0; m];
        apply(&self.c, &x, &mut g0, n, m);
        apply(&self.ca2, &x, &mut d0, n, m);
        let (mut t, mut level, mut steps, mut tried) = (0.0, 0usize, 0usize, 0usize);
        let mut hit_cap = false;
        loop {
            self.p_norms(&x, &mut xp);
            let xp_sum: f64 = xp.iter().sum();
            let tail = self.w.iter().fold(0.0, |a: f64, w| a.max(w * xp_sum)) / self.alpha;
            let scale = est.iter().copied().fold(0.0, f64::max);
            let tail_stop = match allow {
                Allowance::Running { tol } => 0.25 * tol * scale,
                Allowance::Fixed { tail_stop, .. } => tail_stop,
            };
            if tail <= tail_stop || tail == 0.0 {
                break;
            }
            if tried >= max_steps {
                hit_cap = true;
                break;
            }
            apply(&self.a2, &x, &mut y, n, m);
            self.p_norms(&y, &mut a2p);
            apply(&self.a3, &x, &mut y, n, m);
            self.p_norms(&y, &mut a3p);
            // try steps from the current level down until one meets the allowance
            loop {
                tried += 1;
                let h = self.h0 * 2f64.powi(level as i32);
                let phi = &self.phis[level];
                for r in 0..n {
                    for j in 0..m {
                        let mut s = 0.0;
                        for k in 0..n {
                            s += phi[r * n + k] * x[k * m + j];
                        }
                        xn[r * m + j] = s;
                    }
                }
                apply(&self.c, &xn, &mut g1, n, m);
                apply(&self.ca2, &xn, &mut d1, n, m);
                let h3 = h * h * h / 12.0;
                let mut worst = 0.0f64;
                let mut lin_max = 0.0f64;
                for i in 0..p {
                    let mut row_err = 0.0;
                    let mut row_lin = 0.0;
                    for j in 0..m {
                        let q = i * m + j;
                        let (a, b) = (g0[q], g1[q]);
                        lin[q] = if a * b >= 0.0 {
                            0.5 * h * (a.abs() + b.abs())
                        } else {
                            0.5 * h * (a * a + b * b) / (a.abs() + b.abs())
                        };
                        let m2 = (0.5 * (d0[q].abs() + d1[q].abs() + self.w[i] * a3p[j] * h))
                            .min(self.w[i] * a2p[j]);
                        err[q] = h3 * m2;
                        row_err += err[q];
                        row_lin += lin[q];
                    }
                    worst = worst.max(row_err);
                    lin_max = lin_max.max(row_lin);
                }
                let allowed = match allow {
                    Allowance::Running { tol } => tol * h * (scale + lin_max) / (t + h),
                    Allowance::Fixed { density, .. } => density * h,
                };
                if worst <= allowed || level == 0 {
                    if worst <= 0.1 * allowed && level + 1 < LEVELS {
                        level += 1;
                    }
                    for i in 0..p {
                        for j in 0..m {
                            let q = i * m + j;
                            est[i] += lin[q];
                            upper[i] += lin[q] + err[q];
                            lower[i] += (lin[q] - err[q]).max(0.0);
                        }
                    }
                    t += h;
                    break;
                }
                level -= 1;
            }
            std::mem::swap(&mut x, &mut xn);
            std::mem::swap(&mut g0, &mut g1);
            std::mem::swap(&mut d0, &mut d1);
            steps += 1;
        }
        // tail bound from the final state
        self.p_norms(&x, &mut xp);
        let xp_sum: f64 = xp.iter().sum();
        for (u, w) in upper.iter_mut().zip(&self.w) {
            *u += w * xp_sum / self.alpha;
        }
        Pass {
            lower,
            upper,
            estimate: est,
            horizon: t,
            steps,
            hit_cap,
        }
    }
}

/// L1 norm of a stable system with certified-up-to-rounding lower and upper bounds (see the
/// module documentation for the method and what is certified). A static gain gives its
/// exact max absolute row sum; an unstable `A` is [`LtiError::Unstable`].
pub fn l1_norm(sys: &Ss, opts: &L1Options) -> Result<L1Bounds> {
    if !(opts.rel_tol > 0.0 && opts.rel_tol < 1.0) || opts.max_steps == 0 {
        return Err(LtiError::InvalidArgument(format!(
            "rel_tol {} must be in (0, 1) and max_steps positive",
            opts.rel_tol
        )));
    }
    let p = sys.noutputs();
    let rows_of = |pass: Option<&Pass>, d_row: &[f64]| -> Vec<RowBounds> {
        (0..p)
            .map(|i| {
                let (lo, up, es) =
                    pass.map_or((0.0, 0.0, 0.0), |q| (q.lower[i], q.upper[i], q.estimate[i]));
                RowBounds {
                    lower: lo + d_row[i],
                    upper: up + d_row[i],
                    estimate: es + d_row[i],
                }
            })
            .collect()
    };
    let fold =
        |rows: &[RowBounds], f: fn(&RowBounds) -> f64| rows.iter().map(f).fold(0.0, f64::max);
    if sys.nstates() == 0 {
        let d_row: Vec<f64> = (0..p)
            .map(|i| sys.d.row(i).iter().map(|x| x.abs()).sum())
            .collect();
        let rows = rows_of(None, &d_row);
        return Ok(L1Bounds {
            lower: fold(&rows, |r| r.lower),
            upper: fold(&rows, |r| r.upper),
            estimate: fold(&rows, |r| r.estimate),
            rows,
            horizon_s: 0.0,
            steps: 0,
            decay_rate: f64::INFINITY,
            converged: true,
        });
    }
    let abscissa = sys.a.spectral_abscissa()?;
    if abscissa >= 0.0 {
        return Err(LtiError::Unstable {
            spectral_abscissa: abscissa,
        });
    }
    let prep = prepare(sys)?;
    let rough = prep.pass(
        Allowance::Running {
            tol: (10.0 * opts.rel_tol).min(0.1),
        },
        opts.max_steps,
    );
    let scale = rough.estimate.iter().copied().fold(0.0, f64::max);
    let mut pass = rough;
    if scale > 0.0 && !pass.hit_cap {
        let horizon = pass.horizon.max(prep.h0);
        let mut density = 0.6 * opts.rel_tol * scale / horizon;
        for _ in 0..3 {
            pass = prep.pass(
                Allowance::Fixed {
                    density,
                    tail_stop: 0.25 * opts.rel_tol * scale,
                },
                opts.max_steps,
            );
            let rows = rows_of(Some(&pass), &prep.d_row);
            let (lo, up) = (fold(&rows, |r| r.lower), fold(&rows, |r| r.upper));
            if up - lo <= opts.rel_tol * lo || pass.hit_cap {
                break;
            }
            density *= 0.5 * opts.rel_tol * lo / (up - lo);
        }
    }
    let rows = rows_of(Some(&pass), &prep.d_row);
    let (lower, upper) = (fold(&rows, |r| r.lower), fold(&rows, |r| r.upper));
    Ok(L1Bounds {
        lower,
        upper,
        estimate: fold(&rows, |r| r.estimate),
        horizon_s: pass.horizon,
        steps: pass.steps,
        decay_rate: prep.alpha,
        converged: !pass.hit_cap && upper - lower <= opts.rel_tol * lower.max(f64::MIN_POSITIVE),
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tf::{Tf, TfMatrix};

    fn tf_ss(num: &[f64], den: &[f64]) -> Ss {
        Tf::new(num.to_vec(), den.to_vec())
            .unwrap()
            .to_ss()
            .unwrap()
    }

    fn check_brackets(b: &L1Bounds, exact: f64, rel: f64) {
        assert!(
            b.lower <= exact * (1.0 + 1e-12) && exact <= b.upper * (1.0 + 1e-12),
            "exact {exact} outside [{}, {}]",
            b.lower,
            b.upper
        );
        assert!(
            (b.upper - b.lower) <= rel * exact,
            "gap {}",
            b.upper - b.lower
        );
        assert!(b.lower <= b.estimate && b.estimate <= b.upper);
    }

    #[test]
    fn first_order_lag_has_l1_norm_one_over_a() {
        // ‖1/(s + a)‖_L1 = ∫ e^{−at} = 1/a
        for a in [0.5, 2.0, 30.0] {
            let b = l1_norm(&tf_ss(&[1.0], &[1.0, a]), &L1Options::default()).unwrap();
            assert!(b.converged);
            check_brackets(&b, 1.0 / a, 2e-6);
        }
    }

    #[test]
    fn unit_dc_gain_lag_has_l1_norm_one() {
        // ‖k/(s + k)‖_L1 = 1 for every k > 0 (the low-pass filter C(s) of bandwidth k)
        for k in [1.0, 10.0, 400.0] {
            let b = l1_norm(&tf_ss(&[k], &[1.0, k]), &L1Options::default()).unwrap();
            check_brackets(&b, 1.0, 2e-6);
        }
    }

    /// ∫₀^∞ |K e^{−σt} sin(ω_d t)| dt in closed form: each half period contributes a geometric
    /// factor e^{−σπ/ω_d}.
    fn underdamped_exact(wn: f64, zeta: f64) -> f64 {
        let sigma = zeta * wn;
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let k = wn * wn / wd;
        let q = (-sigma * std::f64::consts::PI / wd).exp();
        let i0 = wd * (1.0 + q) / (sigma * sigma + wd * wd);
        k * i0 / (1.0 - q)
    }

    /// Composite Simpson on 4·10⁶ panels of |g| up to t = 60/σ (tail e^{−60} negligible).
    fn underdamped_reference_quadrature(wn: f64, zeta: f64) -> f64 {
        let sigma = zeta * wn;
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let k = wn * wn / wd;
        let g = |t: f64| (k * (-sigma * t).exp() * (wd * t).sin()).abs();
        let tf = 60.0 / sigma;
        let n = 4_000_000usize;
        let h = tf / n as f64;
        let mut s = g(0.0) + g(tf);
        for i in 1..n {
            s += g(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    }

    #[test]
    fn underdamped_second_order_matches_fine_reference_quadrature() {
        // ω_n² / (s² + 2ζω_n s + ω_n²), ζ = 0.1, ω_n = 3: oscillatory impulse response whose
        // L1 norm (≈ 6.4) far exceeds its H∞-free DC gain 1.
        let (wn, zeta) = (3.0, 0.1);
        let exact = underdamped_exact(wn, zeta);
        let reference = underdamped_reference_quadrature(wn, zeta);
        assert!(
            (exact - reference).abs() < 1e-7 * exact,
            "{exact} vs {reference}"
        );
        let b = l1_norm(
            &tf_ss(&[wn * wn], &[1.0, 2.0 * zeta * wn, wn * wn]),
            &L1Options::default(),
        )
        .unwrap();
        check_brackets(&b, reference, 2e-6);
        assert!(b.estimate > 6.0);
    }

    #[test]
    fn mimo_norm_is_the_largest_row_sum_with_direct_terms() {
        // row 1: 1/(s+1) → 1, (s+2)/(s+1) = 1 + 1/(s+1) → 2;  sum 3
        // row 2: −3/(s+3) → 1, 4/(s+1)² → ∫4te^{−t} = 4;     sum 5
        let g = TfMatrix::from_rows(vec![
            vec![
                Tf::new(vec![1.0], vec![1.0, 1.0]).unwrap(),
                Tf::new(vec![1.0, 2.0], vec![1.0, 1.0]).unwrap(),
            ],
            vec![
                Tf::new(vec![-3.0], vec![1.0, 3.0]).unwrap(),
                Tf::new(vec![4.0], vec![1.0, 2.0, 1.0]).unwrap(),
            ],
        ])
        .unwrap()
        .to_ss()
        .unwrap();
        let b = l1_norm(&g, &L1Options::default()).unwrap();
        check_brackets(&b, 5.0, 2e-6);
        let r0 = b.rows[0];
        assert!(r0.lower <= 3.0 && 3.0 <= r0.upper && r0.upper - r0.lower < 1e-5);
    }

    #[test]
    fn high_order_pade_filter_product_is_bracketed() {
        // (s+2)/(s+1) · e^{−0.05 s} (Padé n = 8) · 10/(s+10): companion realisation with large
        // coefficients; balancing keeps the step count moderate. The L1 norm of an all-pass
        // factor times a positive system exceeds the H∞ bound |G(0)| = 2.
        let p = crate::pade::pade_tf(0.05, 8).unwrap();
        let g = Tf::new(vec![1.0, 2.0], vec![1.0, 1.0])
            .unwrap()
            .series(&p)
            .unwrap()
            .series(&Tf::new(vec![10.0], vec![1.0, 10.0]).unwrap())
            .unwrap();
        let b = l1_norm(&g.to_ss().unwrap(), &L1Options::default()).unwrap();
        assert!(b.converged, "{b:?}");
        assert!(
            b.lower >= 2.0 - 1e-9 && b.upper - b.lower < 1e-5 * b.upper,
            "{b:?}"
        );
    }

    #[test]
    fn sign_changing_response_is_integrated_through_its_zero() {
        // (s − 1)/(s + 1)² has g(t) = (1 − 2t) e^{−t}, zero at t = 1/2:
        // ∫|g| = (2e^{−1/2} − 1) + 2e^{−1/2} = 4e^{−1/2} − 1
        let exact = 4.0 * (-0.5f64).exp() - 1.0;
        let b = l1_norm(
            &tf_ss(&[1.0, -1.0], &[1.0, 2.0, 1.0]),
            &L1Options::default(),
        )
        .unwrap();
        check_brackets(&b, exact, 2e-6);
    }

    #[test]
    fn repeated_pole_nonnormal_realisation_is_bracketed() {
        // 1/(s + 1)⁴: g(t) = t³e^{−t}/6 ≥ 0, so ‖G‖_L1 = G(0) = 1 (a Jordan-like companion
        // realisation, where the Lyapunov decay rate is far below the pole's)
        let b = l1_norm(
            &tf_ss(&[1.0], &[1.0, 4.0, 6.0, 4.0, 1.0]),
            &L1Options::default(),
        )
        .unwrap();
        assert!(b.decay_rate < 1.0);
        check_brackets(&b, 1.0, 2e-6);
    }

    #[test]
    fn unstable_system_has_no_l1_norm() {
        assert!(matches!(
            l1_norm(&tf_ss(&[1.0], &[1.0, -1.0]), &L1Options::default()),
            Err(LtiError::Unstable { .. })
        ));
    }

    #[test]
    fn impulse_samples_match_exponential() {
        let y = impulse(&tf_ss(&[2.0], &[1.0, 0.5]), 0.1, 11).unwrap();
        assert!((y[10][(0, 0)] - 2.0 * (-0.5f64).exp()).abs() < 1e-14);
    }
}
