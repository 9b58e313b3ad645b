//! The (n, n) Padé approximant of the delay e^{−τs}.

use crate::error::{LtiError, Result};
use crate::tf::Tf;

/// Numerator and denominator (highest power first, denominator monic) of the (n, n) Padé
/// approximant of `e^{−τ s}`, as python-control's `pade(tau, n)`:
/// `den = Σ_k c_k (τ s)^k`, `num = Σ_k c_k (−τ s)^k`, `c_k = (2n−k)! n! / ((2n)! k! (n−k)!)`.
/// For `τ = 0` or `n = 0` the approximant is 1.
pub fn pade(tau: f64, n: usize) -> Result<(Vec<f64>, Vec<f64>)> {
    if !(tau.is_finite() && tau >= 0.0) {
        return Err(LtiError::InvalidArgument(format!(
            "delay {tau} must be finite and nonnegative"
        )));
    }
    if tau == 0.0 || n == 0 {
        return Ok((vec![1.0], vec![1.0]));
    }
    // c_k by the recurrence c_{k+1} = c_k (n − k) / ((2n − k)(k + 1)), c_0 = 1
    let mut c = vec![1.0f64; n + 1];
    for k in 0..n {
        c[k + 1] = c[k] * (n - k) as f64 / (((2 * n - k) * (k + 1)) as f64);
    }
    let lead = c[n] * tau.powi(n as i32);
    let mut num = Vec::with_capacity(n + 1);
    let mut den = Vec::with_capacity(n + 1);
    for k in (0..=n).rev() {
        let v = c[k] * tau.powi(k as i32) / lead;
        den.push(v);
        num.push(if k % 2 == 1 { -v } else { v });
    }
    Ok((num, den))
}

/// The (n, n) Padé approximant of `e^{−τ s}` as a transfer function.
pub fn pade_tf(tau: f64, n: usize) -> Result<Tf> {
    let (num, den) = pade(tau, n)?;
    Tf::new(num, den)
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::c64;

    #[test]
    fn pade_3_of_unit_delay_matches_python_control() {
        let (num, den) = pade(1.0, 3).unwrap();
        assert_eq!(num, vec![-1.0, 12.0, -60.0, 120.0]);
        assert_eq!(den, vec![1.0, 12.0, 60.0, 120.0]);
    }

    #[test]
    fn pade_is_all_pass_and_approximates_the_delay_at_low_frequency() {
        // |P(jω)| = 1 exactly; phase error of the (n,n) approximant is O((ωτ)^{2n+1}).
        let tau = 0.3;
        for n in 1..=8 {
            let p = pade_tf(tau, n).unwrap();
            for w in [0.1, 1.0, 5.0, 30.0] {
                assert!((p.freqresp(w).norm() - 1.0).abs() < 1e-12, "n={n} w={w}");
            }
            let w = 1.0;
            let exact = c64::new(0.0, -w * tau).exp();
            let err = (p.freqresp(w) - exact).norm();
            assert!(err < (w * tau).powi(2 * n as i32 + 1), "n={n}: {err}");
        }
    }

    #[test]
    fn negative_delay_is_rejected() {
        assert!(pade(-1.0, 3).is_err());
    }
}
