//! Continuous Lyapunov equation `Aᵀ P + P A + Q = 0` for a stable `A`.

use crate::error::{LtiError, Result};
use crate::expm::expm;
use crate::matrix::Matrix;

/// Solution `P = ∫₀^∞ e^{Aᵀt} Q e^{At} dt` of `Aᵀ P + P A + Q = 0` (A Hurwitz, Q symmetric).
///
/// Computed by doubling: `P(h)` and `Φ = e^{Ah}` come exactly (to rounding) from one block
/// exponential (Van Loan 1978), then `P(2t) = P(t) + Φ(t)ᵀ P(t) Φ(t)`, `Φ(2t) = Φ(t)²` until
/// `Φ` has decayed below rounding. The cost is a few dozen n × n products; an unstable `A`
/// is reported as [`LtiError::Unstable`].
pub fn lyapunov(a: &Matrix, q: &Matrix) -> Result<Matrix> {
    let n = a.nrows();
    if a.ncols() != n || q.nrows() != n || q.ncols() != n {
        return Err(LtiError::Dimension(format!(
            "Lyapunov equation with A {}×{} and Q {}×{}",
            n,
            a.ncols(),
            q.nrows(),
            q.ncols()
        )));
    }
    let abscissa = a.spectral_abscissa()?;
    if abscissa >= 0.0 {
        return Err(LtiError::Unstable {
            spectral_abscissa: abscissa,
        });
    }
    if n == 0 {
        return Ok(Matrix::zeros(0, 0));
    }
    let nrm = a.norm_fro();
    let h = 1.0 / nrm;
    // expm([[−Aᵀ, Q], [0, A]] h) = [[·, F12], [0, F22]], F22 = e^{Ah}, P(h) = F22ᵀ F12
    let mut big = Matrix::zeros(2 * n, 2 * n);
    big.set_block(0, 0, &a.transpose().scale(-h));
    big.set_block(0, n, &q.scale(h));
    big.set_block(n, n, &a.scale(h));
    let e = expm(&big)?;
    let f12 = Matrix::from_fn(n, n, |i, j| e[(i, n + j)]);
    let mut phi = Matrix::from_fn(n, n, |i, j| e[(n + i, n + j)]);
    let mut p = phi.transpose().matmul(&f12)?;
    for _ in 0..200 {
        let inc = phi.transpose().matmul(&p)?.matmul(&phi)?;
        p = p.add(&inc)?;
        phi = phi.matmul(&phi)?;
        if !phi.is_finite() {
            break;
        }
        if inc.norm_fro() <= 1e-17 * p.norm_fro() && phi.norm_fro() < 1e-8 {
            // symmetrise the rounding
            return Ok(Matrix::from_fn(n, n, |i, j| 0.5 * (p[(i, j)] + p[(j, i)])));
        }
    }
    Err(LtiError::NoConvergence(
        "Lyapunov doubling did not converge (A too close to instability)".into(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_lyapunov_is_q_over_two_a() {
        let p = lyapunov(&Matrix::from_rows(&[[-2.0]]).unwrap(), &Matrix::identity(1)).unwrap();
        assert!((p[(0, 0)] - 0.25).abs() < 1e-15);
    }

    #[test]
    fn residual_of_nonnormal_lightly_damped_system_is_small() {
        // x'' + 0.1 x' + 25 x = 0 in companion form, plus a non-normal coupling
        let a =
            Matrix::from_rows(&[[0.0, 1.0, 0.0], [-25.0, -0.1, 30.0], [0.0, 0.0, -3.0]]).unwrap();
        let q = Matrix::identity(3);
        let p = lyapunov(&a, &q).unwrap();
        let r = a
            .transpose()
            .matmul(&p)
            .unwrap()
            .add(&p.matmul(&a).unwrap())
            .unwrap()
            .add(&q)
            .unwrap();
        assert!(r.norm_fro() < 1e-10 * p.norm_fro(), "{}", r.norm_fro());
    }

    #[test]
    fn unstable_matrix_is_reported() {
        let a = Matrix::from_rows(&[[0.5, 0.0], [0.0, -1.0]]).unwrap();
        assert!(matches!(
            lyapunov(&a, &Matrix::identity(2)),
            Err(LtiError::Unstable { .. })
        ));
    }
}
