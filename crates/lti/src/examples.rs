//! Linear delay systems from the dissertation, ready for spectra and continuation.

use crate::dde::DdeLinear;
use crate::matrix::Matrix;

/// The scalar L1-adaptive example of Sec 3.3 linearised about `z_ss = (1, 1, 0.1, 0.9)`:
/// `z' = A z + A_τ z(t − τ)`, (3.26)–(3.27), with `z = (x, x̂, θ̂, u_ad)`, adaptive gain Γ,
/// input delay τ (s; a negative value is taken as 0) and filter bandwidth ω (rad/s).
///
/// The printed matrices were re-derived from (3.19)–(3.24) with a = b = 1, a_m = −1
/// (k_m = 2), θ = 0.1, k_g = 1, x_d = 1 and C(s) = ω/(s + ω), and agree with (3.27):
/// `x' = 1.1 x − 2 x(t−τ) + u_ad(t−τ)`; `x̂' = −x̂ + θ̂ x + u_ad` (row 0.1, −1, 1, 1);
/// `θ̂' = −Γ x (x̂ − x)` (row Γ, −Γ, 0, 0); `u_ad' = −ω u_ad + ω(1 − θ̂ x)`
/// (row −0.1ω, 0, −ω, −ω).
///
/// At (Γ, τ, ω) = (800, 0.4, 10) the rightmost pair of this system is 2.589 ± 4.267i; the
/// 1.7 ± 3.8i quoted with Fig 3.6 is the pair at ω = 5 (1.653 ± 3.839i), while the Hopf
/// crossing near τ ≈ 0.08 quoted for ω = 10 is reproduced at ω = 10 (τ ≈ 0.0797).
pub fn scalar_l1_example(gamma: f64, tau: f64, omega: f64) -> DdeLinear {
    let mut a = Matrix::zeros(4, 4);
    a[(0, 0)] = 1.1;
    a[(1, 0)] = 0.1;
    a[(1, 1)] = -1.0;
    a[(1, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    a[(2, 0)] = gamma;
    a[(2, 1)] = -gamma;
    a[(3, 0)] = -0.1 * omega;
    a[(3, 2)] = -omega;
    a[(3, 3)] = -omega;
    let mut a_tau = Matrix::zeros(4, 4);
    a_tau[(0, 0)] = -2.0;
    a_tau[(0, 3)] = 1.0;
    DdeLinear {
        a0: a,
        delayed: vec![(tau.max(0.0), a_tau)],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dde::rightmost_roots;
    use faer::c64;

    /// Number of zeros of det Δ inside the rectangle [x0, x1] × [−y, y], by the argument
    /// principle on `n` points per side (independent of the collocation).
    fn zeros_in_box(sys: &DdeLinear, x0: f64, x1: f64, y: f64, n: usize) -> i64 {
        let corners = [
            c64::new(x0, -y),
            c64::new(x1, -y),
            c64::new(x1, y),
            c64::new(x0, y),
        ];
        let mut total = 0.0;
        let mut prev = sys.characteristic_det(corners[0]).arg();
        for side in 0..4 {
            let (a, b) = (corners[side], corners[(side + 1) % 4]);
            for k in 1..=n {
                let z = a + (b - a) * (k as f64 / n as f64);
                let arg = sys.characteristic_det(z).arg();
                let mut d = arg - prev;
                while d > std::f64::consts::PI {
                    d -= 2.0 * std::f64::consts::PI;
                }
                while d < -std::f64::consts::PI {
                    d += 2.0 * std::f64::consts::PI;
                }
                total += d;
                prev = arg;
            }
        }
        (total / (2.0 * std::f64::consts::PI)).round() as i64
    }

    #[test]
    fn sec_3_3_gamma_800_tau_0_4_omega_10_has_one_unstable_pair() {
        // Fig 3.6 bottom panel, (Γ, τ, ω) = (800, 0.4, 10). For the matrices (3.27) the
        // rightmost pair is 2.589 ± 4.267i (Newton residual at rounding level), and the
        // argument principle confirms it is the only pair in the right half plane (every root
        // there has |λ| ≤ ‖A‖ + ‖A_τ‖ < 1700). The paper's reading 1.7 ± 3.8i is the pair at
        // ω = 5 (next test).
        let sys = scalar_l1_example(800.0, 0.4, 10.0);
        let roots = rightmost_roots(&sys, 4, 24).unwrap();
        let r = roots[0];
        assert!(
            (r.re - 2.5885).abs() < 1e-3 && (r.im - 4.2666).abs() < 1e-3,
            "{roots:?}"
        );
        assert!((roots[1].im + r.im).abs() < 1e-9 && (roots[1].re - r.re).abs() < 1e-9);
        assert!(r.residual < 1e-8, "{r:?}");
        assert!(roots[2].re < 0.0);
        assert_eq!(zeros_in_box(&sys, 0.0, 1700.0, 1700.0, 200_000), 2);
        let again = rightmost_roots(&sys, 2, 40).unwrap();
        assert!((again[0].value() - r.value()).norm() < 1e-10);
    }

    #[test]
    fn sec_3_3_paper_root_1_7_pm_3_8i_is_the_omega_5_pair() {
        let roots = rightmost_roots(&scalar_l1_example(800.0, 0.4, 5.0), 2, 24).unwrap();
        assert!(
            (roots[0].re - 1.7).abs() < 0.05 && (roots[0].im - 3.8).abs() < 0.05,
            "{roots:?}"
        );
    }

    #[test]
    fn sec_3_3_stable_at_gamma_800_tau_0_05() {
        // Fig 3.6 top panel: all roots in the left half plane
        let sys = scalar_l1_example(800.0, 0.05, 10.0);
        let roots = rightmost_roots(&sys, 4, 24).unwrap();
        assert!(roots[0].re < 0.0, "{roots:?}");
        assert_eq!(zeros_in_box(&sys, 0.0, 1700.0, 1700.0, 200_000), 0);
    }

    #[test]
    fn sec_3_3_hopf_crossing_near_tau_0_08() {
        // "this pair of roots ... cross[es] the imaginary axis for τ ≈ 0.08" (Γ = 800, ω = 10)
        let re = |tau| rightmost_roots(&scalar_l1_example(800.0, tau, 10.0), 2, 24).unwrap()[0].re;
        assert!(re(0.075) < 0.0 && re(0.085) > 0.0);
    }

    #[test]
    fn sixteen_collocation_intervals_resolve_the_rightmost_pairs_over_the_fig_3_7_window() {
        // The bench and the continuation use N = 16: its two rightmost pairs agree with N = 48
        // across Γ ∈ [1, 5000], τ ∈ [0.01, 2], ω ∈ {5, 10, 15}.
        for omega in [5.0, 10.0, 15.0] {
            for tau in [0.01, 0.1, 0.4, 2.0] {
                for gamma in [1.0, 800.0, 5000.0] {
                    let sys = scalar_l1_example(gamma, tau, omega);
                    let a = rightmost_roots(&sys, 4, 16).unwrap();
                    let b = rightmost_roots(&sys, 4, 48).unwrap();
                    for k in [0, 2] {
                        assert!(
                            (a[k].value() - b[k].value()).norm() < 1e-9,
                            "Γ {gamma} τ {tau} ω {omega}: {:?} vs {:?}",
                            a[k],
                            b[k]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn sec_3_3_steady_state_is_an_equilibrium_of_the_nonlinear_equations() {
        // h(z_ss, z_ss) = 0 for (3.19)–(3.24) at z_ss = (1, 1, 0.1, 0.9), k_m = 2
        let (x, xh, th, u) = (1.0f64, 1.0f64, 0.1f64, 0.9f64);
        let omega = 10.0;
        assert!((1.0 * x + (-2.0 * x + u + 0.1 * x)).abs() < 1e-15);
        assert!((-xh + th * x + u).abs() < 1e-15);
        assert!((x * (xh - x)).abs() < 1e-15);
        assert!((-omega * u + omega * (1.0 - th * x)).abs() < 1e-14);
    }
}
