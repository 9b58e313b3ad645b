//! In-place Cholesky factorisation of the leading k×k block of a preallocated matrix.
//!
//! nalgebra's `Cholesky::new` takes its matrix by value (and drops it on failure); to keep the
//! forward-dynamics path free of allocation we factor a workspace matrix in place instead.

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
