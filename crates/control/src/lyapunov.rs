//! The continuous Lyapunov equation AᵀP + PA = −Q and a Hurwitz test built on it.
//!
//! Method: Kronecker (vectorised) formulation. With column-major vec(·),
//! vec(AᵀP + PA) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(P), an n²×n² linear system solved by a fully pivoted LU
//! factorisation. It costs O(n⁶) and is meant for the small matrices of this crate (A_sp, A_m;
//! n ≤ [`MAX_DIM`]); it runs once per controller, never per step. Bartels–Stewart would need a
//! real Schur form, which nalgebra cannot compute reliably (its Schur iteration can fail to
//! terminate), so it is not used.
//!
//! The Kronecker operator has eigenvalues λᵢ + λⱼ (λ the eigenvalues of A): it is nonsingular
//! exactly when no two eigenvalues of A sum to zero, which always holds for Hurwitz A. A real
//! matrix with an eigenvalue on the imaginary axis (0, or a conjugate pair ±iω) makes it singular.

use nalgebra::{DMatrix, DVector};

use crate::ControlError;

/// Largest matrix size handled by [`solve_lyapunov`] (the Kronecker system is n²×n²).
pub const MAX_DIM: usize = 40;

/// Relative pivot threshold below which an LU factorisation is declared singular.
const PIVOT_RTOL: f64 = 1e-13;

/// A fully pivoted LU factorisation, or `None` when the matrix is singular to working precision
/// (smallest |pivot| ≤ 1e-13 × largest |pivot|, or a non-finite pivot).
pub(crate) fn checked_lu(
    m: DMatrix<f64>,
) -> Option<nalgebra::linalg::FullPivLU<f64, nalgebra::Dyn, nalgebra::Dyn>> {
    if m.nrows() != m.ncols() || m.nrows() == 0 {
        return None;
    }
    let lu = m.full_piv_lu();
    let u = lu.u();
    let mut max_p: f64 = 0.0;
    let mut min_p = f64::INFINITY;
    for i in 0..u.nrows() {
        let p = u[(i, i)].abs();
        if !p.is_finite() {
            return None;
        }
        max_p = max_p.max(p);
        min_p = min_p.min(p);
    }
    if max_p == 0.0 || min_p <= PIVOT_RTOL * max_p {
        None
    } else {
        Some(lu)
    }
}

/// The Kronecker operator K = I ⊗ Aᵀ + Aᵀ ⊗ I, so that K vec(P) = vec(AᵀP + PA).
fn kronecker_operator(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let mut k = DMatrix::<f64>::zeros(n * n, n * n);
    for j in 0..n {
        for i in 0..n {
            let row = i + n * j;
            // (AᵀP)[i, j] = Σ_l A[l, i] P[l, j]
            for l in 0..n {
                k[(row, l + n * j)] += a[(l, i)];
            }
            // (PA)[i, j] = Σ_l P[i, l] A[l, j]
            for l in 0..n {
                k[(row, i + n * l)] += a[(l, j)];
            }
        }
    }
    k
}

/// Solves K vec(P) = −vec(Q) with a factorised K; returns the symmetrised P.
fn solve_with(
    lu: &nalgebra::linalg::FullPivLU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    q: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    let n = q.nrows();
    let rhs = DVector::from_iterator(n * n, q.iter().map(|v| -v));
    let x = lu.solve(&rhs)?;
    let p = DMatrix::from_column_slice(n, n, x.as_slice());
    let p = (&p + p.transpose()) * 0.5;
    p.iter().all(|v| v.is_finite()).then_some(p)
}

/// True when every entry is finite.
fn all_finite(m: &DMatrix<f64>) -> bool {
    m.iter().all(|v| v.is_finite())
}

/// Solves AᵀP + PA = −Q for P (A Hurwitz, Q symmetric), by the Kronecker method described in the
/// module documentation. This is the equation A_spᵀP + PA_sp = −I that defines P in (2.74)–(2.75)
/// and (4.70)–(4.71).
///
/// # Errors
/// [`ControlError::NotSquare`] / [`ControlError::DimensionMismatch`] / [`ControlError::Empty`] on
/// bad shapes, [`ControlError::NonFinite`], [`ControlError::NotSymmetric`] for Q,
/// [`ControlError::TooLarge`] above [`MAX_DIM`], [`ControlError::SingularLyapunov`] when the
/// Kronecker system is singular, and [`ControlError::NotHurwitz`] when A is not Hurwitz.
pub fn solve_lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, ControlError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(ControlError::NotSquare {
            name: "A",
            rows: n,
            cols: a.ncols(),
        });
    }
    if n == 0 {
        return Err(ControlError::Empty { name: "A" });
    }
    if q.nrows() != n || q.ncols() != n {
        return Err(ControlError::DimensionMismatch {
            name: "Q",
            expected: format!("{n}×{n}"),
            found: format!("{}×{}", q.nrows(), q.ncols()),
        });
    }
    if n > MAX_DIM {
        return Err(ControlError::TooLarge {
            name: "A",
            n,
            max: MAX_DIM,
        });
    }
    if !all_finite(a) {
        return Err(ControlError::NonFinite { name: "A" });
    }
    if !all_finite(q) {
        return Err(ControlError::NonFinite { name: "Q" });
    }
    let q_scale = q.amax().max(f64::MIN_POSITIVE);
    if (q - q.transpose()).amax() > 1e-12 * q_scale {
        return Err(ControlError::NotSymmetric { name: "Q" });
    }
    let lu =
        checked_lu(kronecker_operator(a)).ok_or(ControlError::SingularLyapunov { name: "A" })?;
    let identity = DMatrix::<f64>::identity(n, n);
    let p_identity =
        solve_with(&lu, &identity).ok_or(ControlError::SingularLyapunov { name: "A" })?;
    if p_identity.cholesky().is_none() {
        return Err(ControlError::NotHurwitz { name: "A" });
    }
    solve_with(&lu, q).ok_or(ControlError::SingularLyapunov { name: "A" })
}

/// True when every eigenvalue of A has negative real part.
///
/// Method (no eigenvalues are computed): by Lyapunov's theorem, A is Hurwitz if and only if
/// AᵀP + PA = −I has a symmetric positive-definite solution P. The test solves that equation by
/// the Kronecker method and checks P by a Cholesky factorisation. A singular Kronecker system
/// (eigenvalues with λᵢ + λⱼ = 0, e.g. on the imaginary axis) gives `false`. A non-square, empty,
/// non-finite or larger-than-[`MAX_DIM`] matrix gives `false`.
pub fn is_hurwitz(a: &DMatrix<f64>) -> bool {
    let n = a.nrows();
    if n == 0 || a.ncols() != n || n > MAX_DIM || !all_finite(a) {
        return false;
    }
    let Some(lu) = checked_lu(kronecker_operator(a)) else {
        return false;
    };
    solve_with(&lu, &DMatrix::identity(n, n)).is_some_and(|p| p.cholesky().is_some())
}
