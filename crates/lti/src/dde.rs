//! Characteristic roots of linear delay-differential equations
//! `z'(t) = A₀ z(t) + Σ_k A_k z(t − τ_k)`.
//!
//! The rightmost roots of `det Δ(λ) = 0`, `Δ(λ) = λI − A₀ − Σ_k A_k e^{−λτ_k}` (the
//! characteristic matrix, (3.28) of the dissertation), are approximated by the eigenvalues of
//! a Chebyshev collocation of the infinitesimal generator of the solution semigroup (Breda,
//! Maset & Vermiglio, SIAM J. Sci. Comput. 27 (2005) 482–495): the state is the history
//! `φ(θ)`, θ ∈ [−τ_max, 0], represented by its values at N + 1 Chebyshev points; the generator
//! acts as `d/dθ` on the interior and as the DDE right-hand side at θ = 0. Each eigenvalue
//! (computed by `faer`) is then refined by Newton's method on `det Δ(λ)` using Jacobi's
//! formula `(det Δ)'/det Δ = tr(Δ⁻¹ Δ')`, and reported with the residual `σ_min(Δ(λ))`.
//! This is the method DDE-BIFTOOL and TRACE-DDE use; no Rust crate offers it.
//!
//! The collocation is reduced before the eigen-solve: writing every delayed coefficient as
//! `A_k = U_k V` with V of k ≤ n rows (read off the zero pattern), only `V φ(θ_j)` enters the
//! right-hand side at the N nodes θ_j < 0, and the differentiation acts on each component
//! alike, so the unknowns `φ(0)` (n) and `V φ(θ_j)` (kN) carry every root; the full matrix of
//! size n(N + 1) adds only n − k copies of the spectrum of the bare differentiation block. For
//! the 4-state example of Sec 3.3 (one delayed row, k = 1) that is 28 rows instead of 100 at
//! N = 24, and the eigen-solve is about 15 times faster.

use crate::error::{LtiError, Result};
use crate::matrix::{CMatrix, Lu, Matrix};
use faer::c64;

/// A linear DDE `z' = A₀ z + Σ_k A_k z(t − τ_k)` with constant delays.
#[derive(Clone, Debug, PartialEq)]
pub struct DdeLinear {
    /// Coefficient of the undelayed state, n × n.
    pub a0: Matrix,
    /// Pairs `(τ_k, A_k)`: delay in seconds and its n × n coefficient.
    pub delayed: Vec<(f64, Matrix)>,
}

/// One characteristic root `λ = re + j·im` with its residual.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Root {
    /// Real part (growth rate, 1/s).
    pub re: f64,
    /// Imaginary part (angular frequency, rad/s).
    pub im: f64,
    /// Smallest singular value of `Δ(λ)` at the reported λ (zero at an exact root).
    pub residual: f64,
}

impl Root {
    /// The root as a complex number.
    pub fn value(&self) -> c64 {
        c64::new(self.re, self.im)
    }
}

impl DdeLinear {
    /// A DDE after checking that every matrix is n × n and every delay finite and ≥ 0.
    pub fn new(a0: Matrix, delayed: Vec<(f64, Matrix)>) -> Result<Self> {
        let n = a0.nrows();
        if a0.ncols() != n {
            return Err(LtiError::Dimension(format!(
                "A0 is {}×{}, not square",
                n,
                a0.ncols()
            )));
        }
        for (k, (tau, a)) in delayed.iter().enumerate() {
            if !(tau.is_finite() && *tau >= 0.0) {
                return Err(LtiError::InvalidArgument(format!(
                    "delay {k} is {tau}; delays must be finite and nonnegative"
                )));
            }
            if a.nrows() != n || a.ncols() != n {
                return Err(LtiError::Dimension(format!(
                    "A_{} is {}×{}, A0 is {n}×{n}",
                    k + 1,
                    a.nrows(),
                    a.ncols()
                )));
            }
        }
        if !a0.is_finite() || delayed.iter().any(|(_, a)| !a.is_finite()) {
            return Err(LtiError::InvalidArgument(
                "DDE matrices have non-finite entries".into(),
            ));
        }
        Ok(Self { a0, delayed })
    }

    /// State dimension n.
    pub fn dim(&self) -> usize {
        self.a0.nrows()
    }

    /// Largest delay (0 without delays).
    pub fn max_delay(&self) -> f64 {
        self.delayed.iter().map(|(t, _)| *t).fold(0.0, f64::max)
    }

    /// Characteristic matrix `Δ(λ) = λI − A₀ − Σ_k A_k e^{−λτ_k}` ((3.28) of the dissertation,
    /// where it is written L(z_ss, Γ, τ, ω, λ)).
    pub fn characteristic_matrix(&self, lambda: c64) -> CMatrix {
        let mut m = CMatrix::zeros(self.dim(), self.dim());
        self.fill_characteristic(lambda, &mut m, None);
        m
    }

    /// `det Δ(λ)`.
    pub fn characteristic_det(&self, lambda: c64) -> c64 {
        let m = self.characteristic_matrix(lambda);
        Lu::new(self.dim()).determinant(&m)
    }

    /// Writes `Δ(λ)` into `m` and, if given, `Δ'(λ) = I + Σ_k τ_k A_k e^{−λτ_k}` into `dm`.
    pub(crate) fn fill_characteristic(
        &self,
        lambda: c64,
        m: &mut CMatrix,
        dm: Option<&mut CMatrix>,
    ) {
        let n = self.dim();
        for i in 0..n {
            for j in 0..n {
                m[(i, j)] = c64::new(-self.a0[(i, j)], 0.0);
            }
            m[(i, i)] += lambda;
        }
        let mut dm = dm;
        if let Some(d) = dm.as_deref_mut() {
            for i in 0..n {
                for j in 0..n {
                    d[(i, j)] = c64::new(if i == j { 1.0 } else { 0.0 }, 0.0);
                }
            }
        }
        for (tau, a) in &self.delayed {
            let e = (-lambda * *tau).exp();
            for i in 0..n {
                for j in 0..n {
                    let v = e * a[(i, j)];
                    m[(i, j)] -= v;
                    if let Some(d) = dm.as_deref_mut() {
                        d[(i, j)] += v * *tau;
                    }
                }
            }
        }
    }

    /// The collocation matrix of the infinitesimal generator on N + 1 Chebyshev points of
    /// `[−τ_max, 0]`, of size n(N + 1).
    pub fn collocation_matrix(&self, n_collocation: usize) -> Result<Matrix> {
        let n = self.dim();
        let tau_max = self.max_delay();
        let nc = n_collocation;
        if nc < 2 {
            return Err(LtiError::InvalidArgument(format!(
                "{nc} collocation intervals; at least 2 are needed"
            )));
        }
        let x: Vec<f64> = (0..=nc)
            .map(|j| (std::f64::consts::PI * j as f64 / nc as f64).cos())
            .collect();
        let cw = |j: usize| if j == 0 || j == nc { 2.0 } else { 1.0 };
        let sgn = |k: usize| if k.is_multiple_of(2) { 1.0 } else { -1.0 };
        let size = n * (nc + 1);
        let mut m = Matrix::zeros(size, size);
        let scale = 2.0 / tau_max;
        // rows of the interior and left-end points: d/dθ of the interpolant
        for i in 1..=nc {
            let mut diag = 0.0;
            for j in 0..=nc {
                if i == j {
                    continue;
                }
                let d = cw(i) / cw(j) * sgn(i + j) / (x[i] - x[j]);
                diag -= d;
                for r in 0..n {
                    m[(i * n + r, j * n + r)] = scale * d;
                }
            }
            for r in 0..n {
                m[(i * n + r, i * n + r)] = scale * diag;
            }
        }
        // first row block: the DDE right-hand side at θ = 0
        for r in 0..n {
            for c in 0..n {
                m[(r, c)] += self.a0[(r, c)];
            }
        }
        let mut weights = vec![0.0; nc + 1];
        for (tau, a) in &self.delayed {
            lagrange_weights(&x, 1.0 - 2.0 * tau / tau_max, &mut weights);
            for (j, &wj) in weights.iter().enumerate() {
                if wj == 0.0 {
                    continue;
                }
                for r in 0..n {
                    for c in 0..n {
                        m[(r, j * n + c)] += wj * a[(r, c)];
                    }
                }
            }
        }
        Ok(m)
    }

    /// A factorisation `A_k = U_k V` of every delayed coefficient through one k × n matrix V
    /// (k ≤ n), read off the zero pattern without any rounding: either V selects the state
    /// components some `A_k` reads (its nonzero columns, `U_k = A_k[:, S]`), or V stacks the
    /// nonzero rows of all `A_k` (`U_k` places them back), whichever gives the smaller k.
    fn delayed_factors(&self) -> (Matrix, Vec<Matrix>) {
        let n = self.dim();
        let cols: Vec<usize> = (0..n)
            .filter(|&c| {
                self.delayed
                    .iter()
                    .any(|(_, a)| (0..n).any(|r| a[(r, c)] != 0.0))
            })
            .collect();
        let rows: Vec<(usize, usize)> = self
            .delayed
            .iter()
            .enumerate()
            .flat_map(|(k, (_, a))| {
                (0..n)
                    .filter(move |&r| (0..n).any(|c| a[(r, c)] != 0.0))
                    .map(move |r| (k, r))
            })
            .collect();
        if cols.len() <= rows.len() {
            let v = Matrix::from_fn(cols.len(), n, |i, c| if cols[i] == c { 1.0 } else { 0.0 });
            let us = self
                .delayed
                .iter()
                .map(|(_, a)| Matrix::from_fn(n, cols.len(), |r, i| a[(r, cols[i])]))
                .collect();
            (v, us)
        } else {
            let v = Matrix::from_fn(rows.len(), n, |i, c| {
                let (k, r) = rows[i];
                self.delayed[k].1[(r, c)]
            });
            let us = (0..self.delayed.len())
                .map(|k| {
                    Matrix::from_fn(
                        n,
                        rows.len(),
                        |r, i| {
                            if rows[i] == (k, r) { 1.0 } else { 0.0 }
                        },
                    )
                })
                .collect();
            (v, us)
        }
    }

    /// The collocation of the generator reduced to the history components the delayed terms
    /// see, of size n + kN with k ≤ n from `DdeLinear::delayed_factors`: with `A_k = U_k V`,
    /// the unknowns are the state at θ = 0 (n) and `V φ(θ_j)` at the other N nodes (k each).
    /// Its eigenvalues are those of [`DdeLinear::collocation_matrix`] without the n − k copies
    /// of the eigenvalues of the bare differentiation block, which the full matrix carries for
    /// the components no delayed term reads (they are not roots of the DDE).
    pub fn reduced_collocation_matrix(&self, n_collocation: usize) -> Result<Matrix> {
        let n = self.dim();
        let tau_max = self.max_delay();
        let nc = n_collocation;
        if nc < 2 {
            return Err(LtiError::InvalidArgument(format!(
                "{nc} collocation intervals; at least 2 are needed"
            )));
        }
        let (v, us) = self.delayed_factors();
        let k = v.nrows();
        let x: Vec<f64> = (0..=nc)
            .map(|j| (std::f64::consts::PI * j as f64 / nc as f64).cos())
            .collect();
        let cw = |j: usize| if j == 0 || j == nc { 2.0 } else { 1.0 };
        let sgn = |m: usize| if m.is_multiple_of(2) { 1.0 } else { -1.0 };
        let size = n + k * nc;
        let mut m = Matrix::zeros(size, size);
        let scale = 2.0 / tau_max;
        // column offset of node j: 0 for θ = 0 (n columns), n + (j − 1) k for the others
        let col = |j: usize| if j == 0 { 0 } else { n + (j - 1) * k };
        for i in 1..=nc {
            let row = n + (i - 1) * k;
            let mut diag = 0.0;
            for j in 0..=nc {
                if i == j {
                    continue;
                }
                let d = cw(i) / cw(j) * sgn(i + j) / (x[i] - x[j]);
                diag -= d;
                if j == 0 {
                    for r in 0..k {
                        for c in 0..n {
                            m[(row + r, c)] = scale * d * v[(r, c)];
                        }
                    }
                } else {
                    for r in 0..k {
                        m[(row + r, col(j) + r)] = scale * d;
                    }
                }
            }
            for r in 0..k {
                m[(row + r, row + r)] = scale * diag;
            }
        }
        for r in 0..n {
            for c in 0..n {
                m[(r, c)] = self.a0[(r, c)];
            }
        }
        let mut weights = vec![0.0; nc + 1];
        for ((tau, _), u) in self.delayed.iter().zip(&us) {
            lagrange_weights(&x, 1.0 - 2.0 * tau / tau_max, &mut weights);
            for (j, &wj) in weights.iter().enumerate() {
                if wj == 0.0 {
                    continue;
                }
                if j == 0 {
                    // w₀ U_k V acts on φ(0) itself
                    for r in 0..n {
                        for c in 0..n {
                            let uv: f64 = (0..k).map(|i| u[(r, i)] * v[(i, c)]).sum();
                            m[(r, c)] += wj * uv;
                        }
                    }
                } else {
                    for r in 0..n {
                        for i in 0..k {
                            m[(r, col(j) + i)] += wj * u[(r, i)];
                        }
                    }
                }
            }
        }
        Ok(m)
    }
}

/// Values at `t` of the Lagrange basis on the Chebyshev points `x` (barycentric formula with
/// the Chebyshev weights (−1)^j δ_j).
fn lagrange_weights(x: &[f64], t: f64, out: &mut [f64]) {
    let nc = x.len() - 1;
    if let Some(k) = x.iter().position(|&xj| (xj - t).abs() <= 1e-15) {
        out.iter_mut().for_each(|v| *v = 0.0);
        out[k] = 1.0;
        return;
    }
    let mut sum = 0.0;
    for j in 0..=nc {
        let w = if j % 2 == 0 { 1.0 } else { -1.0 } * if j == 0 || j == nc { 0.5 } else { 1.0 };
        out[j] = w / (t - x[j]);
        sum += out[j];
    }
    out.iter_mut().for_each(|v| *v /= sum);
}

/// Scratch space for Newton refinement of characteristic roots.
struct Newton {
    m: CMatrix,
    dm: CMatrix,
    work: CMatrix,
    lu: Lu<c64>,
}

impl Newton {
    fn new(n: usize) -> Self {
        Self {
            m: CMatrix::zeros(n, n),
            dm: CMatrix::zeros(n, n),
            work: CMatrix::zeros(n, n),
            lu: Lu::new(n),
        }
    }

    /// Newton on det Δ: λ ← λ − 1 / tr(Δ⁻¹Δ'). Returns the refined root, or the start when
    /// the iteration wanders off (more than `radius` away) or fails to converge.
    fn refine(&mut self, sys: &DdeLinear, start: c64, radius: f64) -> c64 {
        let mut lam = start;
        for _ in 0..40 {
            sys.fill_characteristic(lam, &mut self.m, Some(&mut self.dm));
            if self.lu.factor(&self.m).is_err() {
                return lam; // Δ(λ) exactly singular: λ is a root
            }
            let Ok(tr) = self.lu.trace_solve(&self.dm, &mut self.work) else {
                return start;
            };
            if tr.norm() == 0.0 || !tr.norm().is_finite() {
                return start;
            }
            let step = c64::new(1.0, 0.0) / tr;
            lam -= step;
            if (lam - start).norm() > radius || !lam.re.is_finite() {
                return start;
            }
            if step.norm() <= 1e-14 * (1.0 + lam.norm()) {
                return lam;
            }
        }
        lam
    }
}

/// The largest row sum of coefficient magnitudes [`rightmost_roots`] takes (about the square
/// root of the largest double, so that products of two coefficients stay finite).
pub const MAX_COEFFICIENT: f64 = 1e100;

/// The `count` rightmost characteristic roots of `sys`, sorted by decreasing real part
/// (for equal real parts, decreasing imaginary part), from the collocation eigenvalues with
/// `n_collocation` Chebyshev intervals (10–40 is typical; larger N resolves roots farther
/// from the origin) refined by Newton's method. The eigenvalues are those of
/// [`DdeLinear::reduced_collocation_matrix`] (of size n + kN, k the number of history components
/// the delayed terms read), which has the spectrum of the full collocation without its spurious
/// copies. Complex roots of a real system appear in
/// conjugate pairs. Without delays (or all delays zero) these are the eigenvalues of
/// `A₀ + Σ A_k`.
///
/// # Errors
/// [`LtiError::InvalidArgument`] when a coefficient matrix has a row sum of magnitudes above
/// [`MAX_COEFFICIENT`] (or not finite): the collocation matrix and Δ(λ) would overflow.
pub fn rightmost_roots(sys: &DdeLinear, count: usize, n_collocation: usize) -> Result<Vec<Root>> {
    let n = sys.dim();
    if n == 0 || count == 0 {
        return Ok(Vec::new());
    }
    let largest = std::iter::once(&sys.a0)
        .chain(sys.delayed.iter().map(|(_, a)| a))
        .map(Matrix::norm_inf)
        .fold(0.0, f64::max);
    if largest.is_nan() || largest > MAX_COEFFICIENT {
        return Err(LtiError::InvalidArgument(format!(
            "the system's coefficients reach {largest:.3e} in magnitude (row sum); the root finder takes at most {MAX_COEFFICIENT:e}, beyond which its matrices overflow: rescale time or the state"
        )));
    }
    let candidates: Vec<c64> = if sys.max_delay() == 0.0 {
        let mut a = sys.a0.clone();
        for (_, ak) in &sys.delayed {
            a = a.add(ak)?;
        }
        a.eigenvalues()?
    } else {
        sys.reduced_collocation_matrix(n_collocation)?
            .eigenvalues()?
    };
    refine_candidates(sys, candidates, count)
}

/// The `count` rightmost distinct roots Newton's method reaches from the rightmost
/// `2 count + 4` of the `candidates`, with their residuals, sorted as [`rightmost_roots`] says.
fn refine_candidates(sys: &DdeLinear, candidates: Vec<c64>, count: usize) -> Result<Vec<Root>> {
    let n = sys.dim();
    let mut candidates: Vec<c64> = candidates
        .into_iter()
        .filter(|z| z.re.is_finite())
        .collect();
    candidates.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    candidates.truncate(2 * count + 4);
    let mut newton = Newton::new(n);
    let mut refined: Vec<c64> = Vec::with_capacity(candidates.len());
    for z in candidates {
        let radius = 0.25 * (1.0 + z.norm());
        let r = newton.refine(sys, z, radius);
        if refined
            .iter()
            .all(|q| (q - r).norm() > 1e-8 * (1.0 + r.norm()))
        {
            refined.push(r);
        }
    }
    refined.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    refined.truncate(count);
    refined
        .into_iter()
        .map(|z| {
            let s = sys.characteristic_matrix(z).singular_values()?;
            Ok(Root {
                re: z.re,
                im: z.im,
                residual: s.last().copied().unwrap_or(0.0),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Branch k of the Lambert W function by Halley's iteration on w e^w = z.
    fn lambert_w(z: c64, k: i32) -> c64 {
        let two_pi_k = c64::new(0.0, 2.0 * std::f64::consts::PI * k as f64);
        let mut w = if k == 0 && z.norm() < 0.3 {
            z
        } else {
            let l1 = z.ln() + two_pi_k;
            l1 - l1.ln()
        };
        for _ in 0..100 {
            let ew = w.exp();
            let f = w * ew - z;
            let wp1 = w + 1.0;
            let dw = f / (ew * wp1 - (w + 2.0) * f / (wp1 * 2.0));
            w -= dw;
            if dw.norm() < 1e-15 * (1.0 + w.norm()) {
                break;
            }
        }
        w
    }

    fn scalar(a: f64, b: f64, tau: f64) -> DdeLinear {
        DdeLinear::new(
            Matrix::from_rows(&[[a]]).unwrap(),
            vec![(tau, Matrix::from_rows(&[[b]]).unwrap())],
        )
        .unwrap()
    }

    /// Roots of λ = a + b e^{−λτ}: λ = a + W_k(bτ e^{−aτ}) / τ.
    fn lambert_root(a: f64, b: f64, tau: f64, k: i32) -> c64 {
        let z = c64::new(b * tau * (-a * tau).exp(), 0.0);
        lambert_w(z, k) / tau + a
    }

    #[test]
    fn x_dot_equals_minus_x_delayed_has_rightmost_roots_from_lambert_w() {
        // x' = −x(t − 1): rightmost −0.3181 ± 1.3372i (W₀(−1))
        let roots = rightmost_roots(&scalar(0.0, -1.0, 1.0), 4, 20).unwrap();
        assert!((roots[0].re + 0.318132).abs() < 1e-6 && (roots[0].im - 1.337236).abs() < 1e-6);
        let w0 = lambert_root(0.0, -1.0, 1.0, 0);
        let w1 = lambert_root(0.0, -1.0, 1.0, 1);
        let expect = [w0, w0.conj(), w1, w1.conj()];
        for (r, e) in roots.iter().zip(&expect) {
            let e = c64::new(e.re, e.im.abs() * r.im.signum());
            assert!((r.value() - e).norm() < 1e-10, "{r:?} vs {e}");
            assert!(r.residual < 1e-12, "{r:?}");
        }
    }

    #[test]
    fn scalar_dde_rightmost_pair_matches_principal_lambert_branch() {
        for (a, b, tau) in [
            (-1.0, -2.0, 0.5),
            (0.5, -1.5, 1.0),
            (1.0, -3.0, 0.3),
            (-2.0, 1.0, 2.0),
        ] {
            let roots = rightmost_roots(&scalar(a, b, tau), 2, 24).unwrap();
            let w0 = lambert_root(a, b, tau, 0);
            assert!(
                (roots[0].re - w0.re).abs() < 1e-10 && (roots[0].im - w0.im.abs()).abs() < 1e-10,
                "(a, b, τ) = ({a}, {b}, {tau}): {:?} vs {w0}",
                roots[0]
            );
        }
    }

    #[test]
    fn coupled_2x2_dde_has_the_union_of_the_decoupled_spectra() {
        // A0 = S diag(−1, 0.5) S⁻¹, A1 = S diag(−2, −1.5) S⁻¹, one delay τ = 1
        let s = Matrix::from_rows(&[[1.0, 2.0], [-1.0, 1.0]]).unwrap();
        let si = s.inverse().unwrap();
        let sim = |d: &[f64]| s.matmul(&Matrix::diag(d)).unwrap().matmul(&si).unwrap();
        let sys = DdeLinear::new(sim(&[-1.0, 0.5]), vec![(1.0, sim(&[-2.0, -1.5]))]).unwrap();
        let roots = rightmost_roots(&sys, 4, 24).unwrap();
        let mut expect = Vec::new();
        for (a, b) in [(-1.0, -2.0), (0.5, -1.5)] {
            let w = lambert_root(a, b, 1.0, 0);
            expect.push(c64::new(w.re, w.im.abs()));
            expect.push(c64::new(w.re, -w.im.abs()));
        }
        expect.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
        for (r, e) in roots.iter().zip(&expect) {
            assert!((r.value() - *e).norm() < 1e-9, "{r:?} vs {e}");
        }
    }

    #[test]
    fn two_delays_roots_satisfy_the_characteristic_equation() {
        // x' = −x(t − 0.5) − 0.5 x(t − 1.3): every reported root has a tiny residual
        let sys = DdeLinear::new(
            Matrix::zeros(1, 1),
            vec![
                (0.5, Matrix::from_rows(&[[-1.0]]).unwrap()),
                (1.3, Matrix::from_rows(&[[-0.5]]).unwrap()),
            ],
        )
        .unwrap();
        let roots = rightmost_roots(&sys, 6, 30).unwrap();
        for r in &roots {
            let l = r.value();
            let f = l + (-l * 0.5).exp() + 0.5 * (-l * 1.3).exp();
            assert!(f.norm() < 1e-11, "{r:?}: {f}");
        }
        for w in roots.windows(2) {
            assert!(w[0].re >= w[1].re);
        }
    }

    /// The roots from the full collocation of size n(N + 1), as computed before the reduction.
    fn roots_from_full_collocation(sys: &DdeLinear, count: usize, nc: usize) -> Vec<Root> {
        let eig = sys.collocation_matrix(nc).unwrap().eigenvalues().unwrap();
        refine_candidates(sys, eig, count).unwrap()
    }

    fn sec_3_3(gamma: f64, tau: f64, omega: f64) -> DdeLinear {
        crate::examples::scalar_l1_example(gamma, tau, omega)
    }

    #[test]
    fn reduced_collocation_has_the_full_spectrum_without_the_spurious_copies() {
        // Sec 3.3 example: A_1 has one nonzero row, so k = 1 and the size is n + N
        let sys = sec_3_3(800.0, 0.4, 10.0);
        for nc in [8usize, 16, 24] {
            let full = sys.collocation_matrix(nc).unwrap().eigenvalues().unwrap();
            let red = sys.reduced_collocation_matrix(nc).unwrap();
            assert_eq!(red.nrows(), 4 + nc);
            let red = red.eigenvalues().unwrap();
            // every eigenvalue of the reduced matrix is one of the full matrix
            for z in &red {
                let d = full
                    .iter()
                    .map(|w| (w - z).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    d < 1e-8 * (1.0 + z.norm()),
                    "N = {nc}: {z} not in the full spectrum"
                );
            }
            // what the reduction drops are n − k = 3 copies of the N eigenvalues of the bare
            // differentiation block: the roots of the zero system's collocation other than 0
            // (ill-conditioned, so the copies in the full matrix scatter: compare loosely)
            let zero =
                DdeLinear::new(Matrix::zeros(1, 1), vec![(0.4, Matrix::zeros(1, 1))]).unwrap();
            let bare = zero.collocation_matrix(nc).unwrap().eigenvalues().unwrap();
            let dropped = full
                .iter()
                .filter(|w| {
                    red.iter()
                        .all(|z| (*w - z).norm() > 1e-6 * (1.0 + w.norm()))
                })
                .filter(|w| {
                    bare.iter()
                        .any(|z| (*w - z).norm() < 0.05 * (1.0 + w.norm()))
                })
                .count();
            assert!(
                dropped >= 3 * nc - 3,
                "N = {nc}: {dropped} of 3N copies found"
            );
        }
    }

    #[test]
    fn reduced_and_full_collocation_give_the_same_rightmost_roots() {
        // the ten rightmost roots agree to 1e-10 with those of the full collocation, on the
        // Sec 3.3 example across (Γ, τ, ω), a system whose delayed term reads two columns,
        // and one with two delays
        let mut systems: Vec<DdeLinear> = Vec::new();
        for (g, tau, w) in [
            (800.0, 0.4, 10.0),
            (800.0, 0.05, 10.0),
            (300.0, 0.2, 5.0),
            (2000.0, 0.01, 15.0),
        ] {
            systems.push(sec_3_3(g, tau, w));
        }
        systems.push(
            DdeLinear::new(
                Matrix::from_rows(&[[0.0, 1.0, 0.0], [-2.0, -0.3, 1.0], [0.0, 0.5, -1.0]]).unwrap(),
                vec![(
                    0.7,
                    Matrix::from_rows(&[[0.0, 0.0, 0.0], [-1.0, 0.0, 0.4], [0.2, 0.0, 0.0]])
                        .unwrap(),
                )],
            )
            .unwrap(),
        );
        systems.push(
            DdeLinear::new(
                Matrix::from_rows(&[[-0.5, 1.0], [-1.0, -0.2]]).unwrap(),
                vec![
                    (0.5, Matrix::from_rows(&[[0.0, 0.0], [-0.8, 0.0]]).unwrap()),
                    (1.3, Matrix::from_rows(&[[-0.3, 0.1], [0.0, 0.0]]).unwrap()),
                ],
            )
            .unwrap(),
        );
        // (roots the collocation does not resolve at this N — a residual far from zero — are
        // collocation eigenvalues, not roots: the comparison stops at the first such pair)
        for nc in [24usize, 40] {
            for (s, sys) in systems.iter().enumerate() {
                let full = roots_from_full_collocation(sys, 10, nc);
                let red = rightmost_roots(sys, 10, nc).unwrap();
                assert_eq!(full.len(), red.len(), "system {s}");
                let mut compared = 0;
                for (a, b) in full.iter().zip(&red) {
                    if a.residual > 1e-9 && b.residual > 1e-9 {
                        break;
                    }
                    assert!(
                        (a.value() - b.value()).norm() < 1e-10,
                        "system {s}, N = {nc}: {a:?} (full) vs {b:?} (reduced)"
                    );
                    compared += 1;
                }
                assert!(
                    compared >= 4,
                    "system {s}, N = {nc}: {compared} roots resolved"
                );
            }
        }
        // Sec 3.3 at (800, 0.4, 10) resolves all ten at N = 24
        let red = rightmost_roots(&systems[0], 10, 24).unwrap();
        assert!(red.iter().all(|r| r.residual < 1e-12), "{red:?}");
    }

    #[test]
    fn ode_case_gives_eigenvalues_and_bad_input_is_an_error() {
        let sys = DdeLinear::new(
            Matrix::diag(&[-1.0, -3.0]),
            vec![(0.0, Matrix::diag(&[0.5, 0.0]))],
        )
        .unwrap();
        let roots = rightmost_roots(&sys, 2, 10).unwrap();
        assert!((roots[0].re + 0.5).abs() < 1e-14 && (roots[1].re + 3.0).abs() < 1e-14);
        assert!(DdeLinear::new(Matrix::zeros(1, 1), vec![(-1.0, Matrix::zeros(1, 1))]).is_err());
        assert!(DdeLinear::new(Matrix::zeros(2, 2), vec![(1.0, Matrix::zeros(1, 1))]).is_err());
    }
}
