//! In-place factorisations of preallocated matrices: a dense Cholesky factorisation of a leading
//! k×k block, and the sparse Lᵀ L factorisation of a joint-space mass matrix that follows the
//! tree's branches (Featherstone 2008, §6.5).
//!
//! nalgebra's `Cholesky::new` takes its matrix by value (and drops it on failure) and knows
//! nothing of the tree's sparsity; to keep the forward-dynamics path free of allocation we
//! factor a workspace matrix in place instead.

use nalgebra::DMatrix;

use crate::error::{Error, Result};

/// Overwrites the lower triangle of the leading k×k block of `a` with L, where A = L Lᵀ.
/// Only the lower triangle of A is read.
pub(crate) fn cholesky_in_place(a: &mut DMatrix<f64>, k: usize, what: &'static str) -> Result<()> {
    for j in 0..k {
        let mut d = a[(j, j)];
        for p in 0..j {
            d -= a[(j, p)] * a[(j, p)];
        }
        if d <= 0.0 || !d.is_finite() {
            return Err(Error::NotPositiveDefinite {
                what,
                pivot: j,
                value: d,
            });
        }
        let ljj = d.sqrt();
        a[(j, j)] = ljj;
        for i in (j + 1)..k {
            let mut s = a[(i, j)];
            for p in 0..j {
                s -= a[(i, p)] * a[(j, p)];
            }
            a[(i, j)] = s / ljj;
        }
    }
    Ok(())
}

/// Solves L Lᵀ x = b in place (b ← x) with the factor from [`cholesky_in_place`].
pub(crate) fn cholesky_solve_in_place(l: &DMatrix<f64>, k: usize, b: &mut [f64]) {
    for i in 0..k {
        let mut s = b[i];
        for p in 0..i {
            s -= l[(i, p)] * b[p];
        }
        b[i] = s / l[(i, i)];
    }
    for i in (0..k).rev() {
        let mut s = b[i];
        for p in (i + 1)..k {
            s -= l[(p, i)] * b[p];
        }
        b[i] = s / l[(i, i)];
    }
}

/// The ancestor coordinates of each coordinate of a tree (see [`crate::Model`]'s
/// `coordinate_ancestors`): coordinate i's ancestors, nearest first, are
/// `list[ranges[i].clone()]`.
#[derive(Clone, Copy)]
pub(crate) struct Ancestors<'a> {
    pub list: &'a [usize],
    pub ranges: &'a [std::ops::Range<usize>],
}

impl Ancestors<'_> {
    #[inline]
    fn of(&self, i: usize) -> &[usize] {
        &self.list[self.ranges[i].clone()]
    }
}

/// Factorises the n×n mass matrix H (column-major in `h`) in place as H = Lᵀ L with L lower
/// triangular, by Featherstone's LTL algorithm (2008, Table 6.3): the elimination runs from the
/// last coordinate to the first and touches only the entries (i, j) with j = i or j an ancestor
/// of i, so a branching tree fills in nothing and costs less than a dense factorisation. The
/// entries of H outside that pattern must be zero (as the composite-rigid-body algorithm leaves
/// them) and are neither read nor written. The diagonal receives the reciprocals 1/L_kk, so
/// that the solve multiplies instead of dividing (a 6×6 solve would otherwise be a chain of
/// twelve dependent divisions). The failing pivot of a non-positive-definite H is reported by
/// its coordinate index.
pub(crate) fn ltl_in_place(
    h: &mut [f64],
    n: usize,
    anc: Ancestors<'_>,
    what: &'static str,
) -> Result<()> {
    for k in (0..n).rev() {
        let d = h[k + k * n];
        if d <= 0.0 || !d.is_finite() {
            return Err(Error::NotPositiveDefinite {
                what,
                pivot: k,
                value: d,
            });
        }
        let inv = 1.0 / d.sqrt();
        h[k + k * n] = inv;
        let up = anc.of(k);
        for &i in up {
            h[k + i * n] *= inv;
        }
        for (a, &i) in up.iter().enumerate() {
            let lki = h[k + i * n];
            for &j in &up[a..] {
                h[i + j * n] -= lki * h[k + j * n];
            }
        }
    }
    Ok(())
}

/// Solves Lᵀ L x = b in place (b ← x) with the factor (and reciprocal diagonal) from
/// [`ltl_in_place`] (Featherstone 2008, Table 6.4): first Lᵀ y = b from the last coordinate
/// up, then L x = y from the first down, both along the ancestor lists.
pub(crate) fn ltl_solve_in_place(l: &[f64], n: usize, anc: Ancestors<'_>, b: &mut [f64]) {
    for i in (0..n).rev() {
        let yi = b[i] * l[i + i * n];
        b[i] = yi;
        for &j in anc.of(i) {
            b[j] -= l[i + j * n] * yi;
        }
    }
    for i in 0..n {
        let mut x = b[i];
        for &j in anc.of(i) {
            x -= l[i + j * n] * b[j];
        }
        b[i] = x * l[i + i * n];
    }
}
