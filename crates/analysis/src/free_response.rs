//! The peak of the free response, `sup_{t ≥ 0} ‖e^{A_m t} r0‖∞`: the term `‖H[r(0)δ(t)]‖_L∞`
//! of the stability condition (2.65) (and of (7.10)). It is the second reading of the
//! initial-condition term of the Chapter 4 bound: (4.50) prints `ρ_ic b_ic` with
//! `ρ_ic = ‖(sI − A_m)⁻¹‖_L1`, a bound over every `‖r0‖∞ ≤ b_ic`, while (2.65) uses the peak of
//! the one response that the simulation starts from.
//!
//! Sampled on a uniform grid `t_n = n h` with the exact one-step map `e^{A_m h}`
//! ([`lacs_lti::expm()`]). Between samples `‖ẋ‖∞ ≤ ‖A_m‖∞ P`, with `P` the peak, so the sampled
//! maximum `m` brackets it: `m ≤ P ≤ m / (1 − h ‖A_m‖∞)`. Hand-written: a few lines on top of
//! the matrix exponential.

use crate::pade_bound::{Bracket, PadeBoundError, Result};
use lacs_lti::{Matrix, expm};

/// Relative width of the bracket: `h ‖A_m‖∞` (the step follows from it).
const REL_GAP: f64 = 1e-4;
/// The response counts as decayed once it stays below this fraction of the peak for ten time
/// constants of the slowest mode.
const DECAYED: f64 = 1e-9;
/// Most samples taken before giving up.
const MAX_SAMPLES: usize = 50_000_000;

/// `sup_{t ≥ 0} ‖e^{A_m t} r0‖∞` bracketed as above, for a Hurwitz `A_m`.
///
/// # Errors
/// [`PadeBoundError::InvalidParameter`] when `r0` does not fit `A_m`, is not finite, or the
/// response has not decayed within the sample budget (a marginal or unstable `A_m`).
pub fn free_response_peak(a_m: &Matrix, r0: &[f64]) -> Result<Bracket> {
    let n = a_m.nrows();
    if r0.len() != n || r0.iter().any(|x| !x.is_finite()) {
        return Err(PadeBoundError::InvalidParameter(format!(
            "r0 must be {n} finite numbers, got {r0:?}"
        )));
    }
    let norm = |x: &[f64]| x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let a_norm = a_m.norm_inf();
    let mut peak = norm(r0);
    if a_norm == 0.0 || peak == 0.0 {
        return Ok(Bracket {
            lower: peak,
            estimate: peak,
            upper: peak,
        });
    }
    let h = REL_GAP / a_norm;
    let step = expm(&a_m.scale(h))?;
    let slowest = -a_m.spectral_abscissa()?;
    if slowest.is_nan() || slowest <= 0.0 {
        return Err(PadeBoundError::InvalidParameter(
            "A_m must be Hurwitz for the free-response peak".into(),
        ));
    }
    let settle = 10.0 / slowest;
    let mut x = r0.to_vec();
    let mut below_since: Option<f64> = None;
    for i in 1..=MAX_SAMPLES {
        x = (0..n)
            .map(|r| step.row(r).iter().zip(&x).map(|(a, b)| a * b).sum())
            .collect();
        let size = norm(&x);
        peak = peak.max(size);
        let t = i as f64 * h;
        if size <= DECAYED * peak {
            let since = *below_since.get_or_insert(t);
            if t - since >= settle {
                return Ok(Bracket {
                    lower: peak,
                    estimate: peak,
                    upper: peak / (1.0 - REL_GAP),
                });
            }
        } else {
            below_since = None;
        }
    }
    Err(PadeBoundError::InvalidParameter(format!(
        "the free response has not decayed after {MAX_SAMPLES} samples"
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scalar_decay_peaks_at_its_start() {
        let a = Matrix::from_rows(&[[-3.0]]).unwrap();
        let p = free_response_peak(&a, &[2.0]).unwrap();
        assert_eq!(p.lower, 2.0);
        assert!(p.upper >= 2.0 && p.upper < 2.0 * (1.0 + 2e-4));
    }

    #[test]
    fn a_non_normal_transient_peaks_at_the_closed_form() {
        // ẋ1 = −x1 + 10 x2, ẋ2 = −2 x2 from (0, 1): x1 = 10 (e^{−t} − e^{−2t}), largest at
        // t = ln 2, where it is 10 (1/2 − 1/4) = 2.5, above ‖r0‖∞ = 1.
        let a = Matrix::from_rows(&[[-1.0, 10.0], [0.0, -2.0]]).unwrap();
        let p = free_response_peak(&a, &[0.0, 1.0]).unwrap();
        assert!(p.lower <= 2.5 && 2.5 <= p.upper, "{p:?}");
        assert!(p.upper - p.lower <= 2.5 * 2e-4, "{p:?}");
        assert!(2.5 - p.lower < 1e-6, "{p:?}");
    }

    #[test]
    fn refuses_a_non_hurwitz_matrix_and_a_misfit_r0() {
        let a = Matrix::from_rows(&[[0.0, 1.0], [-1.0, 0.0]]).unwrap();
        assert!(free_response_peak(&a, &[1.0, 0.0]).is_err());
        let b = Matrix::from_rows(&[[-1.0]]).unwrap();
        assert!(free_response_peak(&b, &[1.0, 0.0]).is_err());
        assert!(free_response_peak(&b, &[f64::NAN]).is_err());
    }
}
