//! Low-pass filters C(s) of (2.73) and Sec 3.1 in controllable canonical form.

use lacs_control::ControlError;
use lacs_control::filter::LowPassFilter;
use lacs_control::lyapunov::is_hurwitz;
use nalgebra::{Complex, DMatrix};
use proptest::prelude::*;

/// C(jω) from the realisation: c (jωI − A)⁻¹ b.
fn freq_response_ss(f: &LowPassFilter, w: f64) -> Complex<f64> {
    let (a, b, c) = f.state_space();
    let n = f.order();
    let m: DMatrix<Complex<f64>> = DMatrix::from_fn(n, n, |i, j| {
        let d = if i == j {
            Complex::new(0.0, w)
        } else {
            Complex::new(0.0, 0.0)
        };
        d - Complex::new(a[(i, j)], 0.0)
    });
    let bc = b.map(|v| Complex::new(v, 0.0));
    let x = m.lu().solve(&bc).unwrap();
    (0..n).map(|i| x[i] * c[i]).sum()
}

/// p(jω) for coefficients highest power first (Horner).
fn poly_at(p: &[f64], w: f64) -> Complex<f64> {
    let s = Complex::new(0.0, w);
    p.iter().fold(Complex::new(0.0, 0.0), |acc, &c| acc * s + c)
}

#[test]
fn first_order_filter_is_k_over_s_plus_k_2_73() {
    for k in [0.5, 10.0, 20.0, 40.0] {
        let f = LowPassFilter::first_order(k).unwrap();
        assert_eq!(f.order(), 1);
        assert_eq!(f.dc_gain(), 1.0);
        // Read A and b back from the derivative: x' = A x + b e.
        let mut dx = [0.0];
        f.derivative(&[1.0], 0.0, &mut dx);
        let a = dx[0];
        f.derivative(&[0.0], 1.0, &mut dx);
        let b = dx[0];
        assert_eq!((a, b), (-k, 1.0));
        // Unit step response by the exact exponential x(t) = e^{at}x0 + (e^{at} − 1)/a · b:
        // y(t) = 1 − e^{−kt}.
        for t in [0.0, 0.01, 0.1, 0.5, 2.0] {
            let x = ((a * t).exp() - 1.0) / a * b;
            let y = f.output(&[x]);
            assert!((y - (1.0 - (-k * t).exp())).abs() < 1e-14, "k={k} t={t}");
        }
        for w in [0.0, 1.0, k, 100.0] {
            let h = freq_response_ss(&f, w);
            let expected = Complex::new(k, 0.0) / Complex::new(k, w);
            assert!((h - expected).norm() < 1e-14);
        }
    }
}

#[test]
fn second_order_filter_of_section_3_1_has_unit_dc_gain_and_is_stable() {
    let f = LowPassFilter::from_transfer_function(&[13.0, 2.0], &[1.0, 13.0, 2.0]).unwrap();
    assert_eq!(f.order(), 2);
    assert!((f.dc_gain() - 1.0).abs() < 1e-15);
    assert_eq!(f.numerator(), vec![13.0, 2.0]);
    assert_eq!(f.denominator(), vec![1.0, 13.0, 2.0]);
    // Stability cross-checked by the Lyapunov test on the companion matrix.
    assert!(is_hurwitz(&f.state_space().0));
    for w in [0.0, 0.1, 1.0, 13.0, 1e3] {
        let h = freq_response_ss(&f, w);
        let expected = poly_at(&[13.0, 2.0], w) / poly_at(&[1.0, 13.0, 2.0], w);
        assert!((h - expected).norm() < 1e-13, "ω={w}: {h} vs {expected}");
    }
    // Its derivative in canonical form: x1' = x2, x2' = −2x1 − 13x2 + e; y = 2x1 + 13x2.
    let mut dx = [0.0; 2];
    f.derivative(&[0.5, -1.0], 3.0, &mut dx);
    assert_eq!(dx, [-1.0, -1.0 + 13.0 + 3.0]);
    assert_eq!(f.output(&[0.5, -1.0]), 1.0 - 13.0);
}

#[test]
fn non_monic_denominator_is_normalised() {
    // −2 / (−s − 3) = 2 / (s + 3).
    let f = LowPassFilter::from_transfer_function(&[-2.0], &[-1.0, -3.0]).unwrap();
    assert!((f.dc_gain() - 2.0 / 3.0).abs() < 1e-15);
    assert_eq!(f.denominator(), vec![1.0, 3.0]);
    // Leading zeros of the numerator are dropped: (0·s + 1)/(s + 1).
    let g = LowPassFilter::from_transfer_function(&[0.0, 1.0], &[1.0, 1.0]).unwrap();
    assert_eq!(g.order(), 1);
}

#[test]
fn improper_unstable_and_degenerate_filters_are_errors() {
    use LowPassFilter as F;
    assert_eq!(
        F::from_transfer_function(&[1.0, 0.0, 0.0], &[1.0, 1.0, 1.0]),
        Err(ControlError::NotStrictlyProper {
            num_degree: 2,
            den_degree: 2
        })
    );
    assert_eq!(
        F::from_transfer_function(&[1.0, 1.0], &[1.0, 2.0]),
        Err(ControlError::NotStrictlyProper {
            num_degree: 1,
            den_degree: 1
        })
    );
    assert!(matches!(
        F::from_transfer_function(&[1.0], &[5.0]),
        Err(ControlError::NotStrictlyProper { .. })
    ));
    // Unstable: a right-half-plane pole, a pair on the imaginary axis, a pole at 0, and a cubic
    // with positive coefficients that fails the Routh test (a1 a2 − a3 = 1 − 10 < 0).
    for den in [
        &[1.0, -1.0][..],
        &[1.0, 0.0, 1.0],
        &[1.0, 1.0, 0.0],
        &[1.0, 1.0, 1.0, 10.0],
    ] {
        let err = F::from_transfer_function(&[1.0], den).unwrap_err();
        assert_eq!(err, ControlError::UnstableFilter { den: den.to_vec() });
        assert!(err.to_string().contains("Routh"));
    }
    let err = F::from_transfer_function(&[1.0], &[0.0, 1.0, 1.0]).unwrap_err();
    assert_eq!(err, ControlError::ZeroLeadingCoefficient { name: "den" });
    assert!(err.to_string().contains("`den`"));
    assert_eq!(
        F::from_transfer_function(&[0.0, 0.0], &[1.0, 1.0, 1.0]),
        Err(ControlError::ZeroNumerator)
    );
    assert_eq!(
        F::from_transfer_function(&[], &[1.0, 1.0]),
        Err(ControlError::Empty { name: "num" })
    );
    assert_eq!(
        F::from_transfer_function(&[1.0], &[]),
        Err(ControlError::Empty { name: "den" })
    );
    assert_eq!(
        F::from_transfer_function(&[f64::NAN], &[1.0, 1.0]),
        Err(ControlError::NonFinite { name: "num" })
    );
    for k in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            F::first_order(k),
            Err(ControlError::NotPositive { .. })
        ));
    }
}

/// Monic polynomial (highest power first) with the given real roots and complex pairs re ± i·im.
fn poly_from_roots(real: &[f64], pairs: &[(f64, f64)]) -> Vec<f64> {
    let mut p = vec![1.0];
    let mul = |p: &Vec<f64>, q: &[f64]| {
        let mut out = vec![0.0; p.len() + q.len() - 1];
        for (i, a) in p.iter().enumerate() {
            for (j, b) in q.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        out
    };
    for &r in real {
        p = mul(&p, &[1.0, -r]);
    }
    for &(re, im) in pairs {
        p = mul(&p, &[1.0, -2.0 * re, re * re + im * im]);
    }
    p
}

proptest! {
    /// The Routh–Hurwitz test accepts a denominator exactly when every root has negative real part.
    #[test]
    fn routh_hurwitz_agrees_with_known_roots(
        real in prop::collection::vec(prop_oneof![-5.0f64..-0.05, 0.05f64..5.0], 0..4),
        pairs in prop::collection::vec((prop_oneof![-5.0f64..-0.05, 0.05f64..5.0], 0.1f64..5.0), 0..3),
    ) {
        prop_assume!(!real.is_empty() || !pairs.is_empty());
        let den = poly_from_roots(&real, &pairs);
        let stable = real.iter().all(|&r| r < 0.0) && pairs.iter().all(|&(re, _)| re < 0.0);
        let result = LowPassFilter::from_transfer_function(&[1.0], &den);
        prop_assert_eq!(result.is_ok(), stable, "den {:?}", den);
        if let Ok(f) = result {
            // dc gain 1/den(0), and the companion matrix passes the independent Lyapunov test.
            prop_assert!((f.dc_gain() - 1.0 / den[den.len() - 1]).abs() < 1e-12 * f.dc_gain().abs());
            prop_assert!(is_hurwitz(&f.state_space().0));
        }
    }
}
