//! Matrix exponential by scaling and squaring with the degree-13 Padé approximant
//! (Higham, SIAM J. Matrix Anal. Appl. 26 (2005) 1179–1193), and diagonal balancing.

use crate::error::{LtiError, Result};
use crate::matrix::Matrix;

const B13: [f64; 14] = [
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
];
const THETA13: f64 = 5.371920351148152;

fn norm_1(a: &Matrix) -> f64 {
    (0..a.ncols())
        .map(|j| (0..a.nrows()).map(|i| a[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

fn lincomb(terms: &[(f64, &Matrix)], n: usize) -> Matrix {
    let mut out = Matrix::zeros(n, n);
    for (k, m) in terms {
        for (o, &x) in out.as_mut_slice().iter_mut().zip(m.as_slice()) {
            *o += k * x;
        }
    }
    out
}

/// `e^{A}` of a square real matrix (scaling and squaring, Padé [13/13]; backward error at
/// the level of double-precision rounding).
pub fn expm(a: &Matrix) -> Result<Matrix> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(LtiError::Dimension(format!(
            "expm of a {}×{} matrix",
            n,
            a.ncols()
        )));
    }
    if !a.is_finite() {
        return Err(LtiError::InvalidArgument(
            "expm of a matrix with non-finite entries".into(),
        ));
    }
    if n == 0 {
        return Ok(Matrix::zeros(0, 0));
    }
    let nrm = norm_1(a);
    let s = if nrm > THETA13 {
        (nrm / THETA13).log2().ceil() as i32
    } else {
        0
    };
    let a = a.scale(0.5f64.powi(s));
    let id = Matrix::identity(n);
    let a2 = a.matmul(&a)?;
    let a4 = a2.matmul(&a2)?;
    let a6 = a4.matmul(&a2)?;
    let b = &B13;
    let u_inner = a6.matmul(&lincomb(&[(b[13], &a6), (b[11], &a4), (b[9], &a2)], n))?;
    let u_inner = u_inner.add(&lincomb(
        &[(b[7], &a6), (b[5], &a4), (b[3], &a2), (b[1], &id)],
        n,
    ))?;
    let u = a.matmul(&u_inner)?;
    let v = a6.matmul(&lincomb(&[(b[12], &a6), (b[10], &a4), (b[8], &a2)], n))?;
    let v = v.add(&lincomb(
        &[(b[6], &a6), (b[4], &a4), (b[2], &a2), (b[0], &id)],
        n,
    ))?;
    let mut r = v.sub(&u)?.solve(&v.add(&u)?)?;
    for _ in 0..s {
        r = r.matmul(&r)?;
    }
    Ok(r)
}

/// Diagonal balancing (Parlett–Reinsch, powers of two): returns `(T⁻¹ A T, t)` with
/// `T = diag(t)`, making row and column norms comparable. Eigenvalues and transfer functions
/// (with `B ← T⁻¹B`, `C ← C T`) are unchanged; norms of companion-form matrices drop by many
/// orders of magnitude.
pub fn balance(a: &Matrix) -> (Matrix, Vec<f64>) {
    let n = a.nrows();
    let mut m = a.clone();
    let mut t = vec![1.0; n];
    let mut converged = false;
    let mut sweeps = 0;
    while !converged && sweeps < 100 {
        converged = true;
        sweeps += 1;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&k| k != i).map(|k| m[(k, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&k| k != i).map(|k| m[(i, k)].abs()).sum();
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / 2.0 {
                cc *= 2.0;
                rr /= 2.0;
                f *= 2.0;
            }
            while cc > rr * 2.0 {
                cc /= 2.0;
                rr *= 2.0;
                f /= 2.0;
            }
            if (cc + rr) < 0.95 * (c + r) {
                converged = false;
                t[i] *= f;
                for k in 0..n {
                    m[(k, i)] *= f;
                    m[(i, k)] /= f;
                }
            }
        }
    }
    (m, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expm_of_rotation_generator_is_rotation() {
        // e^{[[0, w], [−w, 0]] t} = [[cos wt, sin wt], [−sin wt, cos wt]], also for a large wt
        for wt in [0.1, 1.0, 7.5, 100.0] {
            let a = Matrix::from_rows(&[[0.0, wt], [-wt, 0.0]]).unwrap();
            let e = expm(&a).unwrap();
            let expect = Matrix::from_rows(&[[wt.cos(), wt.sin()], [-wt.sin(), wt.cos()]]).unwrap();
            assert!(
                e.sub(&expect).unwrap().norm_fro() < 1e-12 * (1.0 + wt),
                "{wt}"
            );
        }
    }

    #[test]
    fn expm_of_jordan_block_has_t_e_t() {
        // e^{[[λ, 1], [0, λ]]} = e^λ [[1, 1], [0, 1]]
        let l = -3.0f64;
        let a = Matrix::from_rows(&[[l, 1.0], [0.0, l]]).unwrap();
        let e = expm(&a).unwrap();
        let el = l.exp();
        let expect = Matrix::from_rows(&[[el, el], [0.0, el]]).unwrap();
        assert!(e.sub(&expect).unwrap().norm_fro() < 1e-15);
    }

    #[test]
    fn balancing_preserves_eigenvalues_and_shrinks_companion_norm() {
        // companion matrix of (s + 10)^4 = s⁴ + 40 s³ + 600 s² + 4000 s + 10⁴
        let a = Matrix::from_rows(&[
            [-40.0, -600.0, -4000.0, -1e4],
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ])
        .unwrap();
        let (b, t) = balance(&a);
        assert!(b.norm_fro() < 0.1 * a.norm_fro(), "{}", b.norm_fro());
        // T⁻¹ A T entrywise
        for i in 0..4 {
            for j in 0..4 {
                assert!((b[(i, j)] - a[(i, j)] * t[j] / t[i]).abs() < 1e-12);
            }
        }
    }
}
