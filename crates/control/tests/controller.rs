//! The adaptive controller (2.72)–(2.75) / (4.69)–(4.72): one derivative evaluation checked by
//! hand-computed values, the model-reference control law, and validation errors.

use lacs_control::adaptive::{
    AdaptiveController, AdaptiveParams, Variant, default_a_sp, reference_gain,
};
use lacs_control::{ControlError, LowPassFilter};
use nalgebra::{DMatrix, DVector};

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= tol * (1.0 + y.abs()))
}

/// Chapter 2 ship-arm tuning (Sec 2.5.2): Γ = 1e6, A_m = −diag(30, 20, 15), k = 10,
/// θ_b = σ_b = 100, ε = 0.1, A_sp = −0.1√Γ I = −100 I, B = I.
fn chapter2_params() -> AdaptiveParams {
    let a_m = DMatrix::from_diagonal(&DVector::from_vec(vec![-30.0, -20.0, -15.0]));
    AdaptiveParams::chapter2(a_m, 1e6, 10.0, 100.0, 100.0, 0.1).unwrap()
}

/// Chapter 4 example (4.104): A_m = [[0, 1], [−1, −1.4]], B = [0; 1], D = [1 0], Γ = 1e5,
/// A_sp = −0.1√Γ I, θ_b = σ_b = 100, ν = 0.1, k = 10, K_d = (D A_m⁻¹ B)⁻¹.
fn chapter4_params() -> AdaptiveParams {
    let a_m = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, -1.4]);
    let b = DMatrix::from_column_slice(2, 1, &[0.0, 1.0]);
    let d = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
    let k_d = reference_gain(&a_m, &b, &d).unwrap();
    AdaptiveParams {
        a_sp: default_a_sp(2, 1e5),
        a_m,
        b,
        gamma: 1e5,
        theta_b: 100.0,
        sigma_b: 100.0,
        eps: 0.1,
        filters: vec![LowPassFilter::first_order(10.0).unwrap()],
        k_d: Some(k_d),
        variant: Variant::Filtered,
        theta0: vec![0.0],
        sigma0: vec![0.0],
    }
}

#[test]
fn chapter2_layout_and_lyapunov_p() {
    let c = AdaptiveController::new(chapter2_params()).unwrap();
    assert_eq!((c.n(), c.m(), c.state_dim()), (3, 3, 3 + 3 + 3 + 3));
    // A_sp = −100 I ⇒ P = I/200.
    assert!((c.lyapunov_p() - DMatrix::identity(3, 3) * 0.005).amax() < 1e-16);
    let mut x0 = vec![f64::NAN; c.state_dim()];
    c.initial_state(&[0.1, 0.2, 0.3], &mut x0);
    assert_eq!(
        x0,
        vec![0.1, 0.2, 0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    );
    let mut u = [f64::NAN; 3];
    c.control(&x0, 0.3, &[], &mut u);
    assert_eq!(u, [0.0; 3], "u(0) = 0 (2.73)");
}

/// One evaluation of (2.72)–(2.75) for the Chapter 2 tuning, every number worked out by hand.
#[test]
fn chapter2_derivative_matches_hand_computation_2_72_to_2_75() {
    let c = AdaptiveController::new(chapter2_params()).unwrap();
    // r̂ = (0.1, −0.2, 0.3), θ̂ = (1, 2, −1), σ̂ = (0.5, −0.5, 2), filter states (0.01, −0.02, 0.03).
    let xc = [
        0.1, -0.2, 0.3, 1.0, 2.0, -1.0, 0.5, -0.5, 2.0, 0.01, -0.02, 0.03,
    ];
    let r = [0.2, -0.1, 0.1];
    let r_max = 0.5;
    let mut u = [0.0; 3];
    c.control(&xc, r_max, &[], &mut u);
    // u = k x_f = (0.1, −0.2, 0.3).
    assert!(close(&u, &[0.1, -0.2, 0.3], 1e-15));
    let mut err = [0.0; 3];
    c.prediction_error(&xc, &r, &mut err);
    assert!(close(&err, &[-0.1, -0.1, 0.2], 1e-15));
    let mut dxc = [0.0; 12];
    c.derivative(&xc, &r, r_max, &u, &[], &mut dxc);
    // r̂' = A_m r + A_sp r̃ + u + θ̂ m + σ̂:
    //   −6 + 10 + 0.1 + 0.5 + 0.5 = 5.1;  2 + 10 − 0.2 + 1 − 0.5 = 12.3;
    //   −1.5 − 20 + 0.3 − 0.5 + 2 = −19.7.
    assert!(
        close(&dxc[..3], &[5.1, 12.3, -19.7], 1e-14),
        "{:?}",
        &dxc[..3]
    );
    // P r̃ = (−5e-4, −5e-4, 1e-3), ‖θ̂‖ = √6, ‖σ̂‖ = √4.5, both inside the inner ball (f < 0):
    // θ̂' = −Γ P r̃ m = (250, 250, −500), σ̂' = −Γ P r̃ = (500, 500, −1000).
    assert!(
        close(&dxc[3..6], &[250.0, 250.0, -500.0], 1e-12),
        "{:?}",
        &dxc[3..6]
    );
    assert!(
        close(&dxc[6..9], &[500.0, 500.0, -1000.0], 1e-12),
        "{:?}",
        &dxc[6..9]
    );
    // x_f' = −k x_f − (θ̂ m + σ̂) = (−0.1 − 1, 0.2 − 0.5, −0.3 − 1.5), so that
    // u' = k x_f' = −k(u + θ̂ m + σ̂) = (−11, −3, −18) (2.73).
    assert!(
        close(&dxc[9..], &[-1.1, -0.3, -1.8], 1e-14),
        "{:?}",
        &dxc[9..]
    );
}

/// The same evaluation with θ̂₁ in the projection shell: θ̂ = (99.95, 0, 0) and an outward
/// y_θ, so (2.74) removes the fraction f = (99.95² − 99.9²)/(2·0.1·100 − 0.01) of it.
#[test]
fn chapter2_derivative_applies_projection_in_the_shell_2_74() {
    let c = AdaptiveController::new(chapter2_params()).unwrap();
    let xc = [
        0.1, -0.2, 0.3, 99.95, 0.0, 0.0, 0.5, -0.5, 2.0, 0.01, -0.02, 0.03,
    ];
    let r = [0.2, -0.1, 0.1];
    let mut dxc = [0.0; 12];
    c.derivative(&xc, &r, 0.5, &[0.1, -0.2, 0.3], &[], &mut dxc);
    let f = (99.95f64 * 99.95 - 99.9 * 99.9) / (2.0 * 0.1 * 100.0 - 0.01);
    assert!((f - 0.499_874_937).abs() < 1e-9);
    // y_θ = (2.5e-4, 2.5e-4, −5e-4); yᵀθ̂ > 0 and θ̂ ∥ e₁: only the first entry is scaled.
    assert!(
        close(&dxc[3..6], &[250.0 * (1.0 - f), 250.0, -500.0], 1e-12),
        "{:?}",
        &dxc[3..6]
    );
    // r̂'₁ changes by θ̂ m: −6 + 10 + 0.1 + 99.95·0.5 + 0.5.
    assert!((dxc[0] - (4.6 + 49.975)).abs() < 1e-12);
}

/// The estimate Jacobian blocks equal central differences of the θ̂ and σ̂ laws (2.74)–(2.75) in
/// the projection shell (θ̂ inside its band with an outward update, σ̂ in the interior, where its
/// block is 0), and the radial eigenvalue is −2Γ yᵀθ̂ / (2εθ_b − ε²).
#[test]
fn estimate_jacobian_matches_central_differences_in_the_shell_2_74() {
    let c = AdaptiveController::new(chapter2_params()).unwrap();
    let xc = [
        0.1, -0.2, 0.3, 80.0, 59.9, 0.5, 0.5, -0.5, 2.0, 0.01, -0.02, 0.03,
    ];
    let (r, r_max) = ([0.2, -0.1, 0.1], 0.5);
    let (mut jt, mut js) = ([0.0; 9], [0.0; 9]);
    c.estimate_jacobian(&xc, &r, r_max, &mut jt, &mut js);
    assert!(js.iter().all(|v| *v == 0.0), "σ̂ is inside its ball: {js:?}");
    let h = 1e-6;
    let (mut dp, mut dm) = ([0.0; 12], [0.0; 12]);
    for j in 0..3 {
        let (mut xp, mut xm) = (xc, xc);
        xp[3 + j] += h;
        xm[3 + j] -= h;
        let u = [0.1, -0.2, 0.3];
        c.derivative(&xp, &r, r_max, &u, &[], &mut dp);
        c.derivative(&xm, &r, r_max, &u, &[], &mut dm);
        for i in 0..3 {
            let fd = (dp[3 + i] - dm[3 + i]) / (2.0 * h);
            assert!(
                (fd - jt[i * 3 + j]).abs() <= 1e-6 * (1.0 + jt[i * 3 + j].abs()),
                "({i}, {j}): {} vs {fd}",
                jt[i * 3 + j]
            );
        }
    }
    // y_θ = −BᵀP r̃ m with P = I/(0.2√Γ) = I/200: (2.5e-4, 2.5e-4, −5e-4).
    let y = [2.5e-4, 2.5e-4, -5e-4];
    let p: f64 = y.iter().zip(&xc[3..6]).map(|(a, b)| a * b).sum();
    let expected = -2.0 * 1e6 * p / (2.0 * 0.1 * 100.0 - 0.01);
    let theta = &xc[3..6];
    let mut jx = [0.0; 3];
    for i in 0..3 {
        jx[i] = (0..3).map(|k| jt[i * 3 + k] * theta[k]).sum();
    }
    for i in 0..3 {
        assert!((jx[i] - expected * theta[i]).abs() < 1e-9 * expected.abs() * 100.0);
    }
}

/// One evaluation of (4.69)–(4.72) for the example (4.104), r = r0 = (0.5, −1) of Fig 4.4.
#[test]
fn chapter4_derivative_matches_hand_computation_4_69_to_4_72() {
    let params = chapter4_params();
    // A_m⁻¹ = [[−1.4, −1], [1, 0]], A_m⁻¹ B = (−1, 0)ᵀ, D A_m⁻¹ B = −1 ⇒ K_d = −1.
    assert_eq!(params.k_d.as_ref().unwrap().shape(), (1, 1));
    assert!((params.k_d.as_ref().unwrap()[(0, 0)] + 1.0).abs() < 1e-15);
    let c = AdaptiveController::new(params).unwrap();
    assert_eq!(
        (c.n(), c.m(), c.reference_dim(), c.state_dim()),
        (2, 1, 1, 5)
    );
    // r̂ = (0.6, −0.8), θ̂ = 0.3, σ̂ = −0.2, x_f = 0.05 (u = 0.5); r = (0.5, −1), m = 1, y_d = 1.
    let xc = [0.6, -0.8, 0.3, -0.2, 0.05];
    let r = [0.5, -1.0];
    let y_d = [1.0];
    let mut u = [0.0];
    c.control(&xc, 1.0, &y_d, &mut u);
    assert!((u[0] - 0.5).abs() < 1e-15);
    let mut dxc = [0.0; 5];
    c.derivative(&xc, &r, 1.0, &u, &y_d, &mut dxc);
    let a = 0.1 * 1e5f64.sqrt(); // −A_sp diagonal, 31.6227766…
    // r̃ = (0.1, 0.2); A_m r = (−1, 0.9); A_sp r̃ = −a (0.1, 0.2); B(u + θ̂ m + σ̂) = (0, 0.6).
    assert!((dxc[0] - (-1.0 - 0.1 * a)).abs() < 1e-12);
    assert!((dxc[1] - (0.9 - 0.2 * a + 0.6)).abs() < 1e-12);
    assert!((dxc[0] + 4.162_277_66).abs() < 1e-8 && (dxc[1] + 4.824_555_32).abs() < 1e-8);
    // BᵀP r̃ = r̃₂/(2a) = 0.2/63.2455532 = 0.00316227766: θ̂' = σ̂' = −Γ·0.00316… = −316.227766.
    assert!((dxc[2] + 316.227_766).abs() < 1e-5, "{}", dxc[2]);
    assert!((dxc[3] + 316.227_766).abs() < 1e-5, "{}", dxc[3]);
    // x_f' = −k x_f − (θ̂ m + σ̂ + K_d y_d) = −0.5 − (0.3 − 0.2 − 1) = 0.4, i.e. u' = 4.
    assert!((dxc[4] - 0.4).abs() < 1e-14);
}

#[test]
fn model_reference_control_is_minus_theta_m_minus_sigma_minus_kd_yd() {
    let mut params = chapter4_params();
    params.variant = Variant::ModelReference;
    let c = AdaptiveController::new(params).unwrap();
    // No filter states.
    assert_eq!(c.state_dim(), 2 + 1 + 1);
    let xc = [0.6, -0.8, 0.3, -0.2];
    let mut u = [0.0];
    c.control(&xc, 2.0, &[1.5], &mut u);
    // u = −0.3·2 + 0.2 − (−1)(1.5) = 1.1 (Sec 2.5.5 with the (4.69) reference term).
    assert!((u[0] - 1.1).abs() < 1e-15);
    assert!(c.filter_state(&xc, 0).is_empty());
    // The predictor uses the control passed to it: r̂'₂ = −1.4·(−1) − 0.5 − 0.2a + u_p + θ̂ m + σ̂.
    let mut dxc = [0.0; 4];
    c.derivative(&xc, &[0.5, -1.0], 2.0, &[-3.0], &[1.5], &mut dxc);
    let a = 0.1 * 1e5f64.sqrt();
    assert!((dxc[1] - (0.9 - 0.2 * a - 3.0 + 0.6 - 0.2)).abs() < 1e-12);

    let mut p2 = chapter2_params();
    p2.variant = Variant::ModelReference;
    p2.filters.clear(); // ignored by this variant
    let c2 = AdaptiveController::new(p2).unwrap();
    let xc = [0.0, 0.0, 0.0, 1.0, 2.0, -1.0, 0.5, -0.5, 2.0];
    let mut u = [0.0; 3];
    c2.control(&xc, 0.5, &[], &mut u);
    assert!(close(&u, &[-1.0, -0.5, -1.5], 1e-15));
    assert_eq!(c2.theta_hat(&xc), &[1.0, 2.0, -1.0]);
    assert_eq!(c2.sigma_hat(&xc), &[0.5, -0.5, 2.0]);
}

#[test]
fn second_order_filter_channels_are_laid_out_in_order() {
    let mut p = chapter2_params();
    p.filters[1] = LowPassFilter::from_transfer_function(&[13.0, 2.0], &[1.0, 13.0, 2.0]).unwrap();
    let c = AdaptiveController::new(p).unwrap();
    assert_eq!(c.state_dim(), 9 + 1 + 2 + 1);
    let xc = [
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1, 0.2, 0.3, 0.4,
    ];
    assert_eq!(c.filter_state(&xc, 1), &[0.2, 0.3]);
    let mut u = [0.0; 3];
    c.control(&xc, 1.0, &[], &mut u);
    // 10·0.1; 2·0.2 + 13·0.3; 10·0.4.
    assert!(close(&u, &[1.0, 0.4 + 3.9, 4.0], 1e-15));
}

fn err_of(p: AdaptiveParams) -> ControlError {
    AdaptiveController::new(p).unwrap_err()
}

#[test]
fn invalid_tunings_are_rejected_with_the_parameter_named() {
    let mut p = chapter2_params();
    p.a_m = -p.a_m;
    let e = err_of(p);
    assert_eq!(e, ControlError::NotHurwitz { name: "a_m" });
    assert!(e.to_string().contains("`a_m`"));

    // The Chapter 2 typo A_sp = +0.1√Γ I.
    let mut p = chapter2_params();
    p.a_sp = -p.a_sp;
    assert_eq!(err_of(p), ControlError::NotHurwitz { name: "a_sp" });

    let mut p = chapter2_params();
    p.a_m = DMatrix::zeros(3, 2);
    assert!(matches!(
        err_of(p),
        ControlError::NotSquare { name: "a_m", .. }
    ));

    let mut p = chapter2_params();
    p.a_sp = DMatrix::identity(2, 2) * -1.0;
    assert!(matches!(
        err_of(p),
        ControlError::DimensionMismatch { name: "a_sp", .. }
    ));

    for gamma in [0.0, -1.0, f64::NAN] {
        let mut p = chapter2_params();
        p.gamma = gamma;
        let e = err_of(p);
        assert!(
            matches!(e, ControlError::NotPositive { name: "gamma", .. }),
            "{e}"
        );
        assert!(e.to_string().contains("`gamma`"));
    }

    let mut p = chapter2_params();
    p.b = DMatrix::identity(2, 2);
    let e = err_of(p);
    assert!(matches!(
        e,
        ControlError::DimensionMismatch { name: "b", .. }
    ));
    assert!(e.to_string().contains("`b`"));

    let mut p = chapter2_params();
    p.b = DMatrix::from_row_slice(3, 2, &[1.0, 1.0, 1.0, 1.0, 0.0, 0.0]);
    p.filters.truncate(2);
    p.theta0.truncate(2);
    p.sigma0.truncate(2);
    assert_eq!(err_of(p), ControlError::Singular { name: "b" });

    let mut p = chapter2_params();
    p.theta_b = 0.0;
    assert!(matches!(
        err_of(p),
        ControlError::NotPositive {
            name: "theta_b",
            ..
        }
    ));

    for eps in [0.0, -0.1, 100.0, 150.0] {
        let mut p = chapter2_params();
        p.eps = eps;
        assert!(matches!(
            err_of(p),
            ControlError::ToleranceOutOfRange { .. }
        ));
    }
    let mut p = chapter2_params();
    p.sigma_b = 0.05;
    assert!(matches!(
        err_of(p),
        ControlError::ToleranceOutOfRange {
            bound_name: "sigma_b",
            ..
        }
    ));

    let mut p = chapter2_params();
    p.theta0 = vec![60.0, 60.0, 60.0];
    let e = err_of(p);
    assert!(matches!(
        e,
        ControlError::InitialEstimateOutOfBounds { name: "theta0", .. }
    ));
    assert!(e.to_string().contains("`theta0`"));

    let mut p = chapter2_params();
    p.sigma0 = vec![0.0; 2];
    assert!(matches!(
        err_of(p),
        ControlError::DimensionMismatch { name: "sigma0", .. }
    ));

    let mut p = chapter2_params();
    p.filters.pop();
    assert!(matches!(
        err_of(p),
        ControlError::DimensionMismatch {
            name: "filters",
            ..
        }
    ));

    let mut p = chapter4_params();
    p.k_d = Some(DMatrix::identity(2, 2));
    assert!(matches!(
        err_of(p),
        ControlError::DimensionMismatch { name: "k_d", .. }
    ));

    let mut p = chapter2_params();
    p.a_m[(0, 0)] = f64::INFINITY;
    assert_eq!(err_of(p), ControlError::NonFinite { name: "a_m" });
}

#[test]
fn reference_gain_errors() {
    let a_m = DMatrix::identity(2, 2) * -2.0;
    let b = DMatrix::identity(2, 2);
    // D with one row against m = 2 inputs: D A_m⁻¹ B is not square.
    let d = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
    assert!(matches!(
        reference_gain(&a_m, &b, &d),
        Err(ControlError::DimensionMismatch { name: "d", .. })
    ));
    // D A_m⁻¹ B singular.
    let d = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
    assert!(matches!(
        reference_gain(&a_m, &b, &d),
        Err(ControlError::Singular { .. })
    ));
    // Chapter 4 3-D example (4.102): A_m = −2I, B = D = I ⇒ K_d = −2I.
    let a_m = DMatrix::identity(3, 3) * -2.0;
    let k_d = reference_gain(&a_m, &DMatrix::identity(3, 3), &DMatrix::identity(3, 3)).unwrap();
    assert!((k_d + DMatrix::identity(3, 3) * 2.0).amax() < 1e-15);
}

mod dense_reference {
    //! The derivative checked against a direct dense-matrix evaluation of (4.69)–(4.72) for
    //! random, non-diagonal tunings (the hand-computed cases above use mostly diagonal matrices).

    use super::*;
    use lacs_control::projection::proj;
    use proptest::prelude::*;

    fn mat(n: usize, m: usize, e: &[f64]) -> DMatrix<f64> {
        DMatrix::from_column_slice(n, m, &e[..n * m])
    }

    fn hurwitz(n: usize, m: &[f64], s: &[f64], shift: f64) -> DMatrix<f64> {
        let m = mat(n, n, m);
        let s = mat(n, n, s);
        -(m.transpose() * &m + DMatrix::identity(n, n) * shift) + (&s - s.transpose())
    }

    fn entries() -> impl Strategy<Value = Vec<f64>> {
        prop::collection::vec(-1.0f64..1.0, 25)
    }

    proptest! {
        #[test]
        fn derivative_equals_dense_evaluation_of_4_69_to_4_72(
            n in 1usize..5, m_sel in 0usize..5, e1 in entries(), e2 in entries(), e3 in entries(),
            e4 in entries(), e5 in entries(), state in prop::collection::vec(-1.0f64..1.0, 40),
            r in prop::collection::vec(-2.0f64..2.0, 5), y_d in prop::collection::vec(-2.0f64..2.0, 5),
            shell in 0.0f64..1.0, r_extra in 0.0f64..1.0, model_ref in any::<bool>(),
        ) {
            let m = 1 + m_sel % n;
            let p_dim = m;
            let a_m = hurwitz(n, &e1, &e2, 1.0);
            let a_sp = hurwitz(n, &e2, &e3, 5.0);
            // B = [I; 0] + small perturbation keeps full column rank.
            let mut b = DMatrix::zeros(n, m);
            for j in 0..m { b[(j, j)] = 1.0; }
            b += mat(n, m, &e4) * 0.3;
            let k_d = mat(m, p_dim, &e5);
            let filters: Vec<LowPassFilter> = (0..m)
                .map(|j| if j % 2 == 0 {
                    LowPassFilter::first_order(10.0 + j as f64).unwrap()
                } else {
                    LowPassFilter::from_transfer_function(&[13.0, 2.0], &[1.0, 13.0, 2.0]).unwrap()
                })
                .collect();
            let (gamma, theta_b, sigma_b, eps) = (1e4, 5.0, 3.0, 0.5);
            let params = AdaptiveParams {
                a_m: a_m.clone(), a_sp: a_sp.clone(), b: b.clone(), gamma, theta_b, sigma_b, eps,
                filters: filters.clone(), k_d: Some(k_d.clone()),
                variant: if model_ref { Variant::ModelReference } else { Variant::Filtered },
                theta0: vec![0.0; m], sigma0: vec![0.0; m],
            };
            let c = AdaptiveController::new(params).unwrap();
            let mut xc: Vec<f64> = state[..c.state_dim()].to_vec();
            // Put θ̂ in the projection shell (radius between θ_b − ε and θ_b).
            let th_norm = xc[n..n + m].iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-9);
            let radius = theta_b - eps + shell * eps;
            for v in &mut xc[n..n + m] { *v *= radius / th_norm; }
            let r = &r[..n];
            let y_d = &y_d[..p_dim];
            let r_max = r.iter().fold(0.0f64, |a, v| a.max(v.abs())) + r_extra;

            // Dense reference.
            let rv = DVector::from_column_slice(r);
            let rhat = DVector::from_column_slice(&xc[..n]);
            let th = DVector::from_column_slice(&xc[n..n + m]);
            let sg = DVector::from_column_slice(&xc[n + m..n + 2 * m]);
            let kdy = &k_d * DVector::from_column_slice(y_d);
            let u_pred = DVector::from_fn(m, |j, _| 0.3 * j as f64 - 0.1);
            let rt = &rhat - &rv;
            let p = lacs_control::solve_lyapunov(&a_sp, &DMatrix::identity(n, n)).unwrap();
            let g = b.transpose() * &p * &rt;
            let d_rhat = &a_m * &rv + &a_sp * &rt + &b * (&u_pred + &th * r_max + &sg);
            let y_th: Vec<f64> = g.iter().map(|v| -v * r_max).collect();
            let y_sg: Vec<f64> = g.iter().map(|v| -v).collect();
            let (mut d_th, mut d_sg) = (vec![0.0; m], vec![0.0; m]);
            proj(&xc[n..n + m], &y_th, theta_b, eps, &mut d_th);
            proj(&xc[n + m..n + 2 * m], &y_sg, sigma_b, eps, &mut d_sg);

            let mut dxc = vec![0.0; c.state_dim()];
            c.derivative(&xc, r, r_max, u_pred.as_slice(), y_d, &mut dxc);
            let scale = 1.0 + d_rhat.amax();
            for i in 0..n {
                prop_assert!((dxc[i] - d_rhat[i]).abs() <= 1e-12 * scale, "r̂'[{}]", i);
            }
            for j in 0..m {
                prop_assert!((dxc[n + j] - gamma * d_th[j]).abs() <= 1e-12 * gamma * (1.0 + d_th[j].abs()));
                prop_assert!((dxc[n + m + j] - gamma * d_sg[j]).abs() <= 1e-12 * gamma * (1.0 + d_sg[j].abs()));
            }
            let mut u = vec![0.0; m];
            c.control(&xc, r_max, y_d, &mut u);
            let mut off = n + 2 * m;
            for (j, f) in filters.iter().enumerate() {
                let e = -(th[j] * r_max + sg[j] + kdy[j]);
                if model_ref {
                    prop_assert!((u[j] - e).abs() <= 1e-12 * (1.0 + e.abs()));
                } else {
                    let order = f.order();
                    let mut dxf = vec![0.0; order];
                    f.derivative(&xc[off..off + order], e, &mut dxf);
                    prop_assert_eq!(&dxc[off..off + order], &dxf[..]);
                    prop_assert_eq!(u[j], f.output(&xc[off..off + order]));
                    off += order;
                }
            }
            prop_assert_eq!(off, if model_ref { n + 2 * m } else { c.state_dim() });
        }
    }
}

/// Largest |Im λ| of the central-difference Jacobian of (2.72), (2.74), (2.75) with respect to
/// (r̂, θ̂, σ̂) at fixed r, m and u, at a state with both estimates well inside their balls.
fn fd_loop_frequency(c: &AdaptiveController, r: &[f64], r_max: f64) -> f64 {
    let (n, m) = (c.n(), c.m());
    let dim = n + 2 * m;
    let mut xc = vec![0.0; c.state_dim()];
    for (i, v) in xc.iter_mut().enumerate().take(dim) {
        *v = 0.1 * (i as f64 + 1.0).sin();
    }
    let u = vec![0.3; m];
    let yd = vec![0.0; c.reference_dim()];
    let mut jac = DMatrix::zeros(dim, dim);
    let (mut dp, mut dm) = (vec![0.0; c.state_dim()], vec![0.0; c.state_dim()]);
    for j in 0..dim {
        let h = 1e-6;
        let (mut xp, mut xm) = (xc.clone(), xc.clone());
        xp[j] += h;
        xm[j] -= h;
        c.derivative(&xp, r, r_max, &u, &yd, &mut dp);
        c.derivative(&xm, r, r_max, &u, &yd, &mut dm);
        for i in 0..dim {
            jac[(i, j)] = (dp[i] - dm[i]) / (2.0 * h);
        }
    }
    jac.complex_eigenvalues()
        .iter()
        .fold(0.0, |w: f64, l| w.max(l.im.abs()))
}

#[test]
fn adaptation_loop_frequency_is_m_sqrt_gamma_p_for_the_chapter2_tuning() {
    let c = AdaptiveController::new(chapter2_params()).unwrap();
    // a = −0.1√Γ = −100, p = 1/200: s² + 100 s + 5000 (m² + 1) = 0 per channel.
    for m in [1.0, 10.0, 849.8] {
        let expected = (5000.0 * (m * m + 1.0) - 2500.0_f64).sqrt();
        let w = c.adaptation_loop_frequency(m).unwrap();
        assert!(
            (w - expected).abs() <= 1e-9 * expected,
            "m = {m}: {w} vs {expected}"
        );
        let fd = fd_loop_frequency(&c, &[0.2, -0.1, 0.1], m);
        assert!((w - fd).abs() <= 1e-6 * expected, "m = {m}: {w} vs FD {fd}");
    }
    // ≈ √5 Γ^{1/4} m for large m: 70.7 m at Γ = 1e6.
    let w = c.adaptation_loop_frequency(849.8).unwrap();
    assert!((w / (5f64.sqrt() * 1e6f64.powf(0.25) * 849.8) - 1.0).abs() < 1e-3);
}

#[test]
fn adaptation_loop_frequency_matches_the_jacobian_for_a_non_identity_b_4_70_to_4_72() {
    let c = AdaptiveController::new(chapter4_params()).unwrap();
    for m in [0.5, 3.0, 40.0] {
        let w = c.adaptation_loop_frequency(m).unwrap();
        let fd = fd_loop_frequency(&c, &[0.5, -1.0], m);
        assert!(
            w > 0.0 && (w - fd).abs() <= 1e-6 * w,
            "m = {m}: {w} vs FD {fd}"
        );
    }
}
