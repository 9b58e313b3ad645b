//! Small dense matrices (real and complex, row-major) and the dense kernels the crate needs:
//! products, LU solves with singularity detection, and the bridges to `faer` for eigenvalues
//! and singular values.
//!
//! The matrices in this crate are small (state dimensions up to a few dozen), so a plain
//! row-major `Vec` with hand-written loops is faster than a general library call and keeps
//! `faer` types out of the public API. Every eigenvalue problem and every SVD goes to `faer`.

use crate::error::{LtiError, Result};
use faer::c64;
use std::ops::{Add, Div, Index, IndexMut, Mul, Neg, Sub};

/// Scalar field used by the generic dense kernels (`f64` or [`c64`]).
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + PartialEq
    + std::fmt::Debug
{
    /// Additive identity.
    fn zero() -> Self;
    /// Multiplicative identity.
    fn one() -> Self;
    /// Modulus (absolute value).
    fn modulus(self) -> f64;
    /// Embedding of a real number.
    fn from_real(x: f64) -> Self;
}

impl Scalar for f64 {
    fn zero() -> Self {
        0.0
    }
    fn one() -> Self {
        1.0
    }
    fn modulus(self) -> f64 {
        self.abs()
    }
    fn from_real(x: f64) -> Self {
        x
    }
}

impl Scalar for c64 {
    fn zero() -> Self {
        c64::new(0.0, 0.0)
    }
    fn one() -> Self {
        c64::new(1.0, 0.0)
    }
    fn modulus(self) -> f64 {
        self.norm()
    }
    fn from_real(x: f64) -> Self {
        c64::new(x, 0.0)
    }
}

/// Dense row-major matrix over a [`Scalar`] field.
#[derive(Clone, Debug, PartialEq)]
pub struct Dense<T> {
    rows: usize,
    cols: usize,
    data: Vec<T>,
}

/// Real dense matrix (state-space matrices, DDE coefficient matrices).
pub type Matrix = Dense<f64>;
/// Complex dense matrix (frequency responses, characteristic matrices).
pub type CMatrix = Dense<c64>;

impl<T: Scalar> Dense<T> {
    /// The `rows × cols` zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self {
            rows,
            cols,
            data: vec![T::zero(); rows * cols],
        }
    }

    /// The `n × n` identity.
    pub fn identity(n: usize) -> Self {
        let mut m = Self::zeros(n, n);
        for i in 0..n {
            m.data[i * n + i] = T::one();
        }
        m
    }

    /// Matrix with entries `f(i, j)`.
    pub fn from_fn(rows: usize, cols: usize, mut f: impl FnMut(usize, usize) -> T) -> Self {
        let mut data = Vec::with_capacity(rows * cols);
        for i in 0..rows {
            for j in 0..cols {
                data.push(f(i, j));
            }
        }
        Self { rows, cols, data }
    }

    /// Matrix from a list of rows; every row must have the same length.
    pub fn from_rows<R: AsRef<[T]>>(rows: &[R]) -> Result<Self> {
        let r = rows.len();
        let c = rows.first().map_or(0, |x| x.as_ref().len());
        let mut data = Vec::with_capacity(r * c);
        for (i, row) in rows.iter().enumerate() {
            let row = row.as_ref();
            if row.len() != c {
                return Err(LtiError::Dimension(format!(
                    "row {i} has {} entries, row 0 has {c}",
                    row.len()
                )));
            }
            data.extend_from_slice(row);
        }
        Ok(Self {
            rows: r,
            cols: c,
            data,
        })
    }

    /// Matrix from row-major data of length `rows * cols`.
    pub fn from_row_major(rows: usize, cols: usize, data: Vec<T>) -> Result<Self> {
        if data.len() != rows * cols {
            return Err(LtiError::Dimension(format!(
                "{} entries given for a {rows}×{cols} matrix",
                data.len()
            )));
        }
        Ok(Self { rows, cols, data })
    }

    /// Diagonal matrix with the given diagonal.
    pub fn diag(d: &[T]) -> Self {
        let n = d.len();
        let mut m = Self::zeros(n, n);
        for (i, &x) in d.iter().enumerate() {
            m.data[i * n + i] = x;
        }
        m
    }

    /// Number of rows.
    pub fn nrows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn ncols(&self) -> usize {
        self.cols
    }

    /// Row-major entries.
    pub fn as_slice(&self) -> &[T] {
        &self.data
    }

    /// Mutable row-major entries.
    pub fn as_mut_slice(&mut self) -> &mut [T] {
        &mut self.data
    }

    /// Row `i` as a slice.
    pub fn row(&self, i: usize) -> &[T] {
        &self.data[i * self.cols..(i + 1) * self.cols]
    }

    /// The transpose (no conjugation).
    pub fn transpose(&self) -> Self {
        Self::from_fn(self.cols, self.rows, |i, j| self[(j, i)])
    }

    /// Product `self · other`.
    pub fn matmul(&self, other: &Self) -> Result<Self> {
        if self.cols != other.rows {
            return Err(LtiError::Dimension(format!(
                "product of {}×{} and {}×{}",
                self.rows, self.cols, other.rows, other.cols
            )));
        }
        let mut out = Self::zeros(self.rows, other.cols);
        for i in 0..self.rows {
            for k in 0..self.cols {
                let a = self.data[i * self.cols + k];
                if a == T::zero() {
                    continue;
                }
                let orow = &other.data[k * other.cols..(k + 1) * other.cols];
                let dst = &mut out.data[i * other.cols..(i + 1) * other.cols];
                for (d, &b) in dst.iter_mut().zip(orow) {
                    *d = *d + a * b;
                }
            }
        }
        Ok(out)
    }

    fn same_shape(&self, other: &Self, what: &str) -> Result<()> {
        if self.rows != other.rows || self.cols != other.cols {
            return Err(LtiError::Dimension(format!(
                "{what} of {}×{} and {}×{}",
                self.rows, self.cols, other.rows, other.cols
            )));
        }
        Ok(())
    }

    /// Sum `self + other`.
    pub fn add(&self, other: &Self) -> Result<Self> {
        self.same_shape(other, "sum")?;
        let data = self
            .data
            .iter()
            .zip(&other.data)
            .map(|(&a, &b)| a + b)
            .collect();
        Ok(Self { data, ..*self })
    }

    /// Difference `self − other`.
    pub fn sub(&self, other: &Self) -> Result<Self> {
        self.same_shape(other, "difference")?;
        let data = self
            .data
            .iter()
            .zip(&other.data)
            .map(|(&a, &b)| a - b)
            .collect();
        Ok(Self { data, ..*self })
    }

    /// Every entry multiplied by `k`.
    pub fn scale(&self, k: T) -> Self {
        Self {
            data: self.data.iter().map(|&a| a * k).collect(),
            ..*self
        }
    }

    /// Frobenius norm (an upper bound of the spectral norm).
    pub fn norm_fro(&self) -> f64 {
        self.data
            .iter()
            .map(|x| {
                let m = x.modulus();
                m * m
            })
            .sum::<f64>()
            .sqrt()
    }

    /// Largest absolute row sum (the induced ∞-norm).
    pub fn norm_inf(&self) -> f64 {
        (0..self.rows)
            .map(|i| self.row(i).iter().map(|x| x.modulus()).sum::<f64>())
            .fold(0.0, f64::max)
    }

    /// Solution `X` of `self · X = rhs` by LU with partial pivoting.
    pub fn solve(&self, rhs: &Self) -> Result<Self> {
        let mut lu = Lu::new(self.rows);
        lu.factor(self)?;
        let mut x = rhs.clone();
        lu.solve_in_place(&mut x)?;
        Ok(x)
    }

    /// The inverse, by LU with partial pivoting.
    pub fn inverse(&self) -> Result<Self> {
        self.solve(&Self::identity(self.rows))
    }

    /// The determinant, by LU with partial pivoting (zero for a singular matrix).
    pub fn determinant(&self) -> Result<T> {
        if self.rows != self.cols {
            return Err(LtiError::Dimension(format!(
                "determinant of a {}×{} matrix",
                self.rows, self.cols
            )));
        }
        let mut lu = Lu::new(self.rows);
        Ok(lu.determinant(self))
    }

    /// Block-diagonal concatenation `diag(self, other)`.
    pub fn block_diag(&self, other: &Self) -> Self {
        let mut out = Self::zeros(self.rows + other.rows, self.cols + other.cols);
        out.set_block(0, 0, self);
        out.set_block(self.rows, self.cols, other);
        out
    }

    /// Copies `block` into `self` with its top-left corner at `(r0, c0)`.
    ///
    /// # Panics
    /// If the block does not fit; only called with sizes the crate computed itself.
    pub(crate) fn set_block(&mut self, r0: usize, c0: usize, block: &Self) {
        for i in 0..block.rows {
            for j in 0..block.cols {
                self[(r0 + i, c0 + j)] = block[(i, j)];
            }
        }
    }

    /// Horizontal concatenation `[self other]`.
    pub fn hcat(&self, other: &Self) -> Result<Self> {
        if self.rows != other.rows {
            return Err(LtiError::Dimension(format!(
                "hcat of {} and {} rows",
                self.rows, other.rows
            )));
        }
        let mut out = Self::zeros(self.rows, self.cols + other.cols);
        out.set_block(0, 0, self);
        out.set_block(0, self.cols, other);
        Ok(out)
    }

    /// Vertical concatenation `[self; other]`.
    pub fn vcat(&self, other: &Self) -> Result<Self> {
        if self.cols != other.cols {
            return Err(LtiError::Dimension(format!(
                "vcat of {} and {} columns",
                self.cols, other.cols
            )));
        }
        let mut out = Self::zeros(self.rows + other.rows, self.cols);
        out.set_block(0, 0, self);
        out.set_block(self.rows, 0, other);
        Ok(out)
    }

    /// True when every entry is finite.
    pub fn is_finite(&self) -> bool {
        self.data.iter().all(|x| x.modulus().is_finite())
    }
}

impl<T> Index<(usize, usize)> for Dense<T> {
    type Output = T;
    fn index(&self, (i, j): (usize, usize)) -> &T {
        &self.data[i * self.cols + j]
    }
}

impl<T> IndexMut<(usize, usize)> for Dense<T> {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut T {
        &mut self.data[i * self.cols + j]
    }
}

impl Matrix {
    /// The complex matrix with the same entries.
    pub fn to_complex(&self) -> CMatrix {
        CMatrix {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().map(|&x| c64::new(x, 0.0)).collect(),
        }
    }

    /// Eigenvalues of a square real matrix (computed by `faer`).
    pub fn eigenvalues(&self) -> Result<Vec<c64>> {
        if self.rows != self.cols {
            return Err(LtiError::Dimension(format!(
                "eigenvalues of a {}×{} matrix",
                self.rows, self.cols
            )));
        }
        if !self.is_finite() {
            return Err(LtiError::InvalidArgument(
                "matrix has non-finite entries".into(),
            ));
        }
        let n = self.rows;
        if n == 0 {
            return Ok(Vec::new());
        }
        // faer switches to blocked multishift QR above 75 rows, which is several times slower
        // than the unblocked sweep for the sizes used here (collocation matrices of a few
        // hundred rows at most), so the switch is raised.
        let mut params: faer::linalg::evd::EvdParams =
            <faer::linalg::evd::EvdParams as faer::Auto<f64>>::auto();
        params.schur.blocking_threshold = 512;
        let params = faer::Spec::new(params);
        let a = self.to_faer();
        let mut s_re = faer::diag::Diag::<f64>::zeros(n);
        let mut s_im = faer::diag::Diag::<f64>::zeros(n);
        let par = faer::Par::Seq;
        let mut mem = faer::dyn_stack::MemBuffer::new(faer::linalg::evd::evd_scratch::<f64>(
            n,
            faer::linalg::evd::ComputeEigenvectors::No,
            faer::linalg::evd::ComputeEigenvectors::No,
            par,
            params,
        ));
        faer::linalg::evd::evd_real(
            a.as_ref(),
            s_re.as_mut(),
            s_im.as_mut(),
            None,
            None,
            par,
            faer::dyn_stack::MemStack::new(&mut mem),
            params,
        )
        .map_err(|e| LtiError::NoConvergence(format!("eigenvalues: {e:?}")))?;
        Ok((0..n)
            .map(|i| c64::new(s_re.column_vector()[i], s_im.column_vector()[i]))
            .collect())
    }

    /// Largest real part of the eigenvalues (−∞ for an empty matrix).
    pub fn spectral_abscissa(&self) -> Result<f64> {
        Ok(self
            .eigenvalues()?
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max))
    }

    /// Eigenvalues of a symmetric matrix in nondecreasing order (by `faer`); only the lower
    /// triangle is read.
    pub fn symmetric_eigenvalues(&self) -> Result<Vec<f64>> {
        if self.rows != self.cols {
            return Err(LtiError::Dimension(format!(
                "eigenvalues of a {}×{} matrix",
                self.rows, self.cols
            )));
        }
        if self.rows == 0 {
            return Ok(Vec::new());
        }
        self.to_faer()
            .self_adjoint_eigenvalues(faer::Side::Lower)
            .map_err(|e| LtiError::NoConvergence(format!("symmetric eigenvalues: {e:?}")))
    }

    pub(crate) fn to_faer(&self) -> faer::Mat<f64> {
        faer::Mat::from_fn(self.rows, self.cols, |i, j| self[(i, j)])
    }
}

impl CMatrix {
    /// Singular values in nonincreasing order (computed by `faer`'s SVD).
    pub fn singular_values(&self) -> Result<Vec<f64>> {
        if !self.is_finite() {
            return Err(LtiError::InvalidArgument(
                "matrix has non-finite entries".into(),
            ));
        }
        if self.rows == 0 || self.cols == 0 {
            return Ok(Vec::new());
        }
        let m = faer::Mat::from_fn(self.rows, self.cols, |i, j| self[(i, j)]);
        m.singular_values()
            .map_err(|e| LtiError::NoConvergence(format!("SVD: {e:?}")))
    }

    /// Conjugate transpose.
    pub fn adjoint(&self) -> Self {
        Self::from_fn(self.cols, self.rows, |i, j| self[(j, i)].conj())
    }
}

/// Reusable LU factorisation with partial pivoting for square matrices (no allocation after
/// construction when the size does not change).
#[derive(Clone, Debug)]
pub(crate) struct Lu<T> {
    n: usize,
    lu: Vec<T>,
    piv: Vec<usize>,
}

impl<T: Scalar> Lu<T> {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            lu: vec![T::zero(); n * n],
            piv: vec![0; n],
        }
    }

    /// Copies `a` and eliminates; returns the number of row swaps, or `None` when a zero pivot
    /// is met (the factor is then incomplete).
    fn eliminate(&mut self, a: &Dense<T>) -> Option<usize> {
        let n = a.rows;
        if self.n != n {
            *self = Self::new(n);
        }
        self.lu.copy_from_slice(&a.data);
        let lu = &mut self.lu;
        let mut swaps = 0;
        for k in 0..n {
            let mut p = k;
            let mut best = lu[k * n + k].modulus();
            for i in k + 1..n {
                let v = lu[i * n + k].modulus();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            self.piv[k] = p;
            if best == 0.0 || !best.is_finite() {
                return None;
            }
            if p != k {
                swaps += 1;
                for j in 0..n {
                    lu.swap(k * n + j, p * n + j);
                }
            }
            let pivot = lu[k * n + k];
            for i in k + 1..n {
                let l = lu[i * n + k] / pivot;
                lu[i * n + k] = l;
                if l == T::zero() {
                    continue;
                }
                for j in k + 1..n {
                    let u = lu[k * n + j];
                    lu[i * n + j] = lu[i * n + j] - l * u;
                }
            }
        }
        Some(swaps)
    }

    /// Factors `a`; a zero pivot is an error.
    pub(crate) fn factor(&mut self, a: &Dense<T>) -> Result<()> {
        if a.rows != a.cols {
            return Err(LtiError::Dimension(format!(
                "LU of a {}×{} matrix",
                a.rows, a.cols
            )));
        }
        self.eliminate(a)
            .map(|_| ())
            .ok_or_else(|| LtiError::Singular("zero pivot in LU factorisation".into()))
    }

    /// Determinant of `a` (zero when singular).
    pub(crate) fn determinant(&mut self, a: &Dense<T>) -> T {
        match self.eliminate(a) {
            None => T::zero(),
            Some(swaps) => {
                let n = self.n;
                let mut d = T::one();
                for k in 0..n {
                    d = d * self.lu[k * n + k];
                }
                if swaps % 2 == 1 { -d } else { d }
            }
        }
    }

    /// Solves `A X = B` in place for a factored `A`.
    pub(crate) fn solve_in_place(&self, b: &mut Dense<T>) -> Result<()> {
        let n = self.n;
        if b.rows != n {
            return Err(LtiError::Dimension(format!(
                "solve with {} rows for a {n}×{n} system",
                b.rows
            )));
        }
        let m = b.cols;
        let lu = &self.lu;
        for k in 0..n {
            let p = self.piv[k];
            if p != k {
                for j in 0..m {
                    b.data.swap(k * m + j, p * m + j);
                }
            }
        }
        for i in 0..n {
            for k in 0..i {
                let l = lu[i * n + k];
                if l == T::zero() {
                    continue;
                }
                for j in 0..m {
                    let v = b.data[k * m + j];
                    b.data[i * m + j] = b.data[i * m + j] - l * v;
                }
            }
        }
        for i in (0..n).rev() {
            for k in i + 1..n {
                let u = lu[i * n + k];
                for j in 0..m {
                    let v = b.data[k * m + j];
                    b.data[i * m + j] = b.data[i * m + j] - u * v;
                }
            }
            let d = lu[i * n + i];
            for j in 0..m {
                b.data[i * m + j] = b.data[i * m + j] / d;
            }
        }
        Ok(())
    }

    /// Trace of `A⁻¹ M` for a factored `A`, with `work` (n×n) as scratch.
    pub(crate) fn trace_solve(&self, m: &Dense<T>, work: &mut Dense<T>) -> Result<T> {
        work.data.copy_from_slice(&m.data);
        self.solve_in_place(work)?;
        let n = self.n;
        let mut t = T::zero();
        for i in 0..n {
            t = t + work.data[i * n + i];
        }
        Ok(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lu_solve_and_determinant_match_hand_values() {
        let a = Matrix::from_rows(&[[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]]).unwrap();
        // det by cofactor expansion: 0*(1) - 2*(1 - 0) + 1*(0 - 3) = -5
        assert!((a.determinant().unwrap() + 5.0).abs() < 1e-14);
        let b = Matrix::from_rows(&[[3.0], [2.0], [4.0]]).unwrap();
        let x = a.solve(&b).unwrap();
        let r = a.matmul(&x).unwrap().sub(&b).unwrap();
        assert!(r.norm_fro() < 1e-14);
    }

    #[test]
    fn singular_matrix_is_an_error_not_a_panic() {
        let a = Matrix::from_rows(&[[1.0, 2.0], [2.0, 4.0]]).unwrap();
        assert!(matches!(a.inverse(), Err(LtiError::Singular(_))));
        assert_eq!(a.determinant().unwrap(), 0.0);
    }

    #[test]
    fn ragged_rows_are_rejected() {
        let rows: Vec<Vec<f64>> = vec![vec![1.0, 2.0], vec![3.0]];
        assert!(matches!(
            Matrix::from_rows(&rows),
            Err(LtiError::Dimension(_))
        ));
    }

    #[test]
    fn faer_svd_of_all_ones_3x5_has_sum_of_squares_15() {
        // The case that nalgebra's SVD gets wrong (Σσ² = 20.6): Σσ² = ‖A‖_F² = 15.
        let a = CMatrix::from_fn(3, 5, |_, _| c64::new(1.0, 0.0));
        let s = a.singular_values().unwrap();
        let ss: f64 = s.iter().map(|x| x * x).sum();
        assert!((ss - 15.0).abs() < 1e-12, "{s:?}");
        assert!((s[0] - 15f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn eigenvalues_of_a_similar_block_diagonal_matrix_above_the_blocking_size() {
        // 120 × 120: blocks [[a, b], [−b, a]] (eigenvalues a ± bi) conjugated by a Householder
        // reflection H = I − 2vvᵀ/vᵀv (H = H⁻¹), so the spectrum is known exactly.
        let n = 120;
        let mut d = Matrix::zeros(n, n);
        let mut expect = Vec::new();
        for k in 0..n / 2 {
            let (a, b) = (-(k as f64) * 0.37 + 1.0, 0.5 + k as f64 * 0.11);
            d[(2 * k, 2 * k)] = a;
            d[(2 * k + 1, 2 * k + 1)] = a;
            d[(2 * k, 2 * k + 1)] = b;
            d[(2 * k + 1, 2 * k)] = -b;
            expect.push(c64::new(a, b));
            expect.push(c64::new(a, -b));
        }
        let v: Vec<f64> = (0..n).map(|i| ((i * 7 + 3) % 11) as f64 - 5.0).collect();
        let vv: f64 = v.iter().map(|x| x * x).sum();
        let h = Matrix::from_fn(n, n, |i, j| {
            (if i == j { 1.0 } else { 0.0 }) - 2.0 * v[i] * v[j] / vv
        });
        let a = h.matmul(&d).unwrap().matmul(&h).unwrap();
        let mut got = a.eigenvalues().unwrap();
        let key = |z: &c64, w: &c64| z.re.total_cmp(&w.re).then(z.im.total_cmp(&w.im));
        got.sort_by(key);
        expect.sort_by(key);
        for (g, e) in got.iter().zip(&expect) {
            assert!((g - e).norm() < 1e-10, "{g} vs {e}");
        }
    }

    #[test]
    fn complex_singular_values_of_a_unitary_times_diag() {
        // [[2i, 0], [0, -1]] has singular values 2 and 1.
        let a = CMatrix::from_rows(&[
            [c64::new(0.0, 2.0), c64::new(0.0, 0.0)],
            [c64::new(0.0, 0.0), c64::new(-1.0, 0.0)],
        ])
        .unwrap();
        let s = a.singular_values().unwrap();
        assert!((s[0] - 2.0).abs() < 1e-14 && (s[1] - 1.0).abs() < 1e-14);
    }
}
