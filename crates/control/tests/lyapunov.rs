//! The Lyapunov solver AᵀP + PA = −Q (defines P in (2.74)–(2.75), (4.70)–(4.71)) and the Hurwitz
//! test built on it.

use lacs_control::ControlError;
use lacs_control::lyapunov::{is_hurwitz, solve_lyapunov};
use nalgebra::DMatrix;
use proptest::prelude::*;

/// A random Hurwitz matrix −(MᵀM + I) + (S − Sᵀ): its symmetric part is ≤ −I, so every
/// eigenvalue has real part ≤ −1.
fn hurwitz(n: usize, m: &[f64], s: &[f64]) -> DMatrix<f64> {
    let m = DMatrix::from_column_slice(n, n, &m[..n * n]);
    let s = DMatrix::from_column_slice(n, n, &s[..n * n]);
    -(m.transpose() * &m + DMatrix::identity(n, n)) + (&s - s.transpose())
}

fn entries() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-2.0f64..2.0, 36)
}

proptest! {
    #[test]
    fn residual_below_1e_10_for_random_hurwitz_a(n in 1usize..7, m in entries(), s in entries(),
                                                 qm in entries()) {
        let a = hurwitz(n, &m, &s);
        let qm = DMatrix::from_column_slice(n, n, &qm[..n * n]);
        let q = &qm + qm.transpose(); // symmetric, indefinite in general
        let p = solve_lyapunov(&a, &q).unwrap();
        let residual = (a.transpose() * &p + &p * &a + &q).amax();
        prop_assert!(residual < 1e-10, "residual {residual}");
        prop_assert!((&p - p.transpose()).amax() == 0.0);
        prop_assert!(is_hurwitz(&a));
    }

    /// Lyapunov's theorem: A Hurwitz and Q ≻ 0 give P ≻ 0.
    #[test]
    fn positive_definite_q_gives_positive_definite_p(n in 1usize..7, m in entries(), s in entries(),
                                                     qm in entries()) {
        let a = hurwitz(n, &m, &s);
        let qm = DMatrix::from_column_slice(n, n, &qm[..n * n]);
        let q = qm.transpose() * &qm + DMatrix::identity(n, n);
        let p = solve_lyapunov(&a, &q).unwrap();
        prop_assert!(p.cholesky().is_some());
    }

    /// For 2×2 matrices, Hurwitz ⇔ trace < 0 and det > 0 (Routh on s² − tr s + det).
    #[test]
    fn is_hurwitz_matches_trace_determinant_test_for_2x2(e in prop::collection::vec(-3.0f64..3.0, 4)) {
        let a = DMatrix::from_row_slice(2, 2, &e);
        let (tr, det) = (a.trace(), a.determinant());
        prop_assume!(tr.abs() > 1e-3 && det.abs() > 1e-3);
        prop_assert_eq!(is_hurwitz(&a), tr < 0.0 && det > 0.0);
    }

    /// Similarity preserves eigenvalues: T diag(λ) T⁻¹ with λ of both signs.
    #[test]
    fn is_hurwitz_sees_a_hidden_unstable_eigenvalue(n in 2usize..6, t in entries(),
                                                    lam in prop::collection::vec(0.1f64..5.0, 6),
                                                    unstable in 0usize..6) {
        let t = DMatrix::from_column_slice(n, n, &t[..n * n]) + DMatrix::identity(n, n) * 5.0;
        let t_inv = t.clone().try_inverse().unwrap();
        let mut d = DMatrix::zeros(n, n);
        for i in 0..n {
            d[(i, i)] = -lam[i];
        }
        prop_assert!(is_hurwitz(&(&t * &d * &t_inv)));
        d[(unstable % n, unstable % n)] = lam[unstable % n];
        prop_assert!(!is_hurwitz(&(&t * &d * &t_inv)));
    }
}

#[test]
fn diagonal_a_has_closed_form_p_ij_equal_q_ij_over_a_i_plus_a_j() {
    let a = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-30.0, -20.0, -15.0]));
    let q = DMatrix::from_row_slice(3, 3, &[1.0, 0.5, -2.0, 0.5, 3.0, 0.25, -2.0, 0.25, 4.0]);
    let p = solve_lyapunov(&a, &q).unwrap();
    let d = [30.0, 20.0, 15.0];
    for i in 0..3 {
        for j in 0..3 {
            let expected = q[(i, j)] / (d[i] + d[j]);
            assert!((p[(i, j)] - expected).abs() < 1e-15, "P[{i},{j}]");
        }
    }
}

#[test]
fn chapter_2_predictor_gives_p_equal_0_005_identity() {
    // A_sp = −0.1√Γ I with Γ = 1e6: P = I / (2 · 100).
    let a_sp = DMatrix::identity(3, 3) * -100.0;
    let p = solve_lyapunov(&a_sp, &DMatrix::identity(3, 3)).unwrap();
    assert!((p - DMatrix::identity(3, 3) * 0.005).amax() < 1e-16);
}

#[test]
fn non_normal_hurwitz_matrix_is_solved() {
    // Eigenvalues −1, −1 but a large off-diagonal coupling.
    let a = DMatrix::from_row_slice(2, 2, &[-1.0, 1000.0, 0.0, -1.0]);
    assert!(is_hurwitz(&a));
    let q = DMatrix::identity(2, 2);
    let p = solve_lyapunov(&a, &q).unwrap();
    let residual = (a.transpose() * &p + &p * &a + &q).amax();
    assert!(residual < 1e-10 * p.amax(), "residual {residual}");
}

#[test]
fn non_hurwitz_matrices_are_rejected() {
    let q = DMatrix::identity(2, 2);
    // Eigenvalues 2 and −1 (not 1 and −1: λ₁ + λ₂ = 0 would make the system singular instead).
    let unstable = DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, -1.0]);
    let saddle = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    let focus = DMatrix::from_row_slice(2, 2, &[0.01, 1.0, -1.0, 0.01]);
    let centre = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
    let zero = DMatrix::zeros(2, 2);
    for a in [&unstable, &focus] {
        assert!(!is_hurwitz(a));
        assert_eq!(
            solve_lyapunov(a, &q),
            Err(ControlError::NotHurwitz { name: "A" })
        );
    }
    // Eigenvalues on the imaginary axis make the Kronecker system singular.
    for a in [&centre, &zero, &saddle] {
        assert!(!is_hurwitz(a));
        assert_eq!(
            solve_lyapunov(a, &q),
            Err(ControlError::SingularLyapunov { name: "A" })
        );
    }
    // The Chapter 2 typo A_sp = +0.1√Γ I.
    assert!(!is_hurwitz(&(DMatrix::identity(3, 3) * 100.0)));
}

#[test]
fn bad_shapes_and_values_are_errors() {
    let a = DMatrix::identity(2, 2) * -1.0;
    assert!(matches!(
        solve_lyapunov(&DMatrix::zeros(2, 3), &a),
        Err(ControlError::NotSquare { .. })
    ));
    assert!(matches!(
        solve_lyapunov(&a, &DMatrix::identity(3, 3)),
        Err(ControlError::DimensionMismatch { name: "Q", .. })
    ));
    let q = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 0.0, 1.0]);
    let err = solve_lyapunov(&a, &q).unwrap_err();
    assert_eq!(err, ControlError::NotSymmetric { name: "Q" });
    assert!(err.to_string().contains("`Q`"));
    let mut nan = a.clone();
    nan[(0, 1)] = f64::NAN;
    assert_eq!(
        solve_lyapunov(&nan, &DMatrix::identity(2, 2)),
        Err(ControlError::NonFinite { name: "A" })
    );
    assert!(!is_hurwitz(&nan));
    assert!(!is_hurwitz(&DMatrix::zeros(2, 3)));
    assert!(!is_hurwitz(&DMatrix::zeros(0, 0)));
    assert!(matches!(
        solve_lyapunov(
            &(DMatrix::identity(41, 41) * -1.0),
            &DMatrix::identity(41, 41)
        ),
        Err(ControlError::TooLarge { n: 41, .. })
    ));
}
