//! Checks of the linearisation (3.5)–(3.6) and of the LTI time-delay-margin estimate
//! (3.11)–(3.18) of Sec 3.2.

use lacs_analysis::linearize::{InputForm, LinearizeError, linearize, linearize_scenario};
use lacs_analysis::lti_margin::{
    DelayMarginOptions, LtiLoop, LtiMarginError, MarginOptions, lti_delay_margin, lti_margin,
};
use lacs_lti::{DdeLinear, Matrix, Tf, c64};
use lacs_plants::fixed_arm::FixedArm;
use lacs_plants::{Channel, Measurement, Plant};

fn fixed_arm(sets: &[&str]) -> lacs_scenario::Scenario {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    lacs_scenario::load("fixed-arm", &sets).expect("fixed-arm preset loads")
}

fn assert_close(a: &Matrix, b: &Matrix, tol: f64, what: &str) {
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            let (x, y) = (a[(i, j)], b[(i, j)]);
            assert!(
                (x - y).abs() <= tol * (1.0 + y.abs()),
                "{what}[{i},{j}]: {x} vs {y}"
            );
        }
    }
}

/// A pendulum m l² q̈ = u − m g l sin q, whose Jacobians are known in closed form.
struct Pendulum {
    m: f64,
    l: f64,
    g: f64,
}

impl Plant for Pendulum {
    fn name(&self) -> &str {
        "pendulum"
    }
    fn state_dim(&self) -> usize {
        2
    }
    fn input_dim(&self) -> usize {
        1
    }
    fn state_names(&self) -> Vec<String> {
        vec!["q".into(), "q_dot".into()]
    }
    fn measurement(&self) -> Measurement {
        Measurement::Lagrangian {
            channels: vec![Channel::Position { q: 0, qd: 1 }],
        }
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = (u[0] - self.m * self.g * self.l * x[0].sin()) / (self.m * self.l * self.l);
    }
}

#[test]
fn eq_3_6_pendulum_jacobians_match_closed_form() {
    let p = Pendulum {
        m: 2.0,
        l: 0.5,
        g: 9.81,
    };
    let (q_d, lambda, a_m) = (0.7, 3.0, -4.0);
    let lin = linearize(
        &p,
        &[q_d],
        &[lambda],
        &Matrix::diag(&[a_m]),
        InputForm::Torque,
    )
    .unwrap();
    let ml2 = p.m * p.l * p.l;
    // steady torque G(q_d), L1 = a_m − λ, L2 = (g/l) cos q_d + λ², L_u = 1 − 1/(m l²)
    assert!((lin.torque_ss[0] - p.m * p.g * p.l * q_d.sin()).abs() < 1e-9);
    assert!(
        (lin.l1[(0, 0)] - (a_m - lambda)).abs() < 1e-7,
        "{}",
        lin.l1[(0, 0)]
    );
    let l2 = p.g / p.l * q_d.cos() + lambda * lambda;
    assert!(
        (lin.l2[(0, 0)] - l2).abs() < 1e-7,
        "{} vs {l2}",
        lin.l2[(0, 0)]
    );
    assert!((lin.l_u[(0, 0)] - (1.0 - 1.0 / ml2)).abs() < 1e-7);
    assert!((lin.l3[0] - lin.u_ss[0]).abs() < 1e-9);
    // the (3.3) decomposition: no u term, L1 = −λ, u_ss = M⁻¹ G
    let ct = linearize(
        &p,
        &[q_d],
        &[lambda],
        &Matrix::diag(&[a_m]),
        InputForm::ComputedTorque,
    )
    .unwrap();
    assert_eq!(ct.l_u[(0, 0)], 0.0);
    assert!((ct.l1[(0, 0)] + lambda).abs() < 1e-7);
    assert!((ct.l2[(0, 0)] - l2).abs() < 1e-7);
    assert!((ct.u_ss[0] - p.g / p.l * q_d.sin()).abs() < 1e-9);
}

#[test]
fn eq_3_6_fixed_arm_jacobians_match_mass_matrix_and_gravity() {
    let sc = fixed_arm(&[]);
    let lin = linearize_scenario(&sc, InputForm::Torque).unwrap();
    let arm = FixedArm::paper();
    let q_d = [1.0, 1.0, 1.0];
    let ins = arm.inspect(&q_d, &[0.0; 3]).unwrap();
    let m = Matrix::from_fn(3, 3, |i, j| ins.m[i][j]);
    let m_inv = m.inverse().unwrap();
    // u_ss = G(q_d) (h at rest), L_u = I − M⁻¹(q_d), L1 = A_m − Λ (no damping, Coriolis
    // quadratic in q̇)
    for i in 0..3 {
        assert!(
            (lin.u_ss[i] - ins.h[i]).abs() < 1e-8,
            "{:?} vs {:?}",
            lin.u_ss,
            ins.h
        );
    }
    assert_close(
        &lin.l_u,
        &Matrix::identity(3).sub(&m_inv).unwrap(),
        1e-7,
        "L_u",
    );
    assert_close(&lin.l1, &Matrix::diag(&[-6.0, -7.0, -4.0]), 1e-7, "L1");
    // L2 = M⁻¹ ∂G/∂q + Λ², ∂G/∂q from differences of the inspected G
    let mut g_q = Matrix::zeros(3, 3);
    for j in 0..3 {
        let (mut qp, mut qm) = (q_d, q_d);
        qp[j] += 1e-6;
        qm[j] -= 1e-6;
        let hp = arm.inspect(&qp, &[0.0; 3]).unwrap().h;
        let hm = arm.inspect(&qm, &[0.0; 3]).unwrap().h;
        for i in 0..3 {
            g_q[(i, j)] = (hp[i] - hm[i]) / 2e-6;
        }
    }
    let l2 = m_inv
        .matmul(&g_q)
        .unwrap()
        .add(&Matrix::diag(&[9.0, 9.0, 1.0]))
        .unwrap();
    assert_close(&lin.l2, &l2, 1e-6, "L2");
}

#[test]
fn eq_3_16_loop_equals_the_state_space_dde() {
    // det Δ(s) = det(sI − A₀) · det(I + e^{−sτ} L_o(s)): the frequency-domain loop (3.16) with
    // the input gain B is the same system as the DDE in (δq, r, filter states)
    for (form, filter) in [
        (
            InputForm::Torque,
            Tf::new(vec![20.0], vec![1.0, 20.0]).unwrap(),
        ),
        (
            InputForm::ComputedTorque,
            Tf::new(vec![13.0, 2.0], vec![1.0, 13.0, 2.0]).unwrap(),
        ),
    ] {
        let sc = fixed_arm(&[]);
        let lin = linearize_scenario(&sc, form).unwrap();
        let lp = LtiLoop::new(&lin, &Matrix::diag(&[-3.0, -4.0, -3.0]), filter).unwrap();
        let tau = 0.05;
        let dde = lp.closed_loop_dde(tau).unwrap();
        let open = DdeLinear::new(dde.a0.clone(), vec![]).unwrap();
        for s in [
            c64::new(0.3, 2.0),
            c64::new(-0.5, 17.0),
            c64::new(1.0, -40.0),
        ] {
            let lhs = dde.characteristic_det(s);
            let lo = lp.loop_tf(s).unwrap();
            let e = (-s * tau).exp();
            let rd = lacs_lti::CMatrix::from_fn(3, 3, |i, j| {
                lo[(i, j)] * e
                    + if i == j {
                        c64::new(1.0, 0.0)
                    } else {
                        c64::new(0.0, 0.0)
                    }
            });
            let rhs = open.characteristic_det(s) * rd.determinant().unwrap();
            assert!(
                (lhs - rhs).norm() <= 1e-8 * lhs.norm(),
                "{form:?} s = {s}: {lhs} vs {rhs}"
            );
        }
    }
}

#[test]
fn eq_3_18_integrator_loop_has_the_textbook_margins() {
    // L1 = L2 = 0, B = I: L_o = (k/s) I, so ω_gc = k, β_σ → |1 + jω/k| → 1 as ω → 0,
    // φ_m = π/3 and τ_m = π/(3k); the exact delay margin of k e^{−sτ}/s is π/(2k).
    let k = 5.0;
    let p = Pendulum {
        m: 1.0,
        l: 1.0,
        g: 0.0,
    };
    let mut lin = linearize(
        &p,
        &[0.0],
        &[1.0],
        &Matrix::diag(&[-2.0]),
        InputForm::ComputedTorque,
    )
    .unwrap();
    lin.l1 = Matrix::zeros(1, 1);
    lin.l2 = Matrix::zeros(1, 1);
    let lp = LtiLoop::new(
        &lin,
        &Matrix::diag(&[-2.0]),
        Tf::new(vec![k], vec![1.0, k]).unwrap(),
    )
    .unwrap();
    let opts = MarginOptions {
        omega_min_rad_s: 1e-4,
        omega_max_rad_s: 1e3,
        n_grid: 400,
    };
    let m = lti_margin(&lp, &opts).unwrap();
    assert!((m.omega_gc_rad_s.unwrap() - k).abs() < 1e-9);
    assert!((m.beta_sigma - 1.0).abs() < 1e-6, "{}", m.beta_sigma);
    assert!((m.tau_m_s.unwrap() - std::f64::consts::PI / (3.0 * k)).abs() < 1e-6);
    let d = lti_delay_margin(
        &lp,
        &DelayMarginOptions {
            tau_max_s: 1.0,
            scan_intervals: 10,
            tol_s: 1e-6,
            n_collocation: 24,
        },
    )
    .unwrap()
    .unwrap();
    assert!((d - std::f64::consts::PI / (2.0 * k)).abs() < 1e-5, "{d}");
}

#[test]
fn sec_3_2_tau_m_is_below_the_exact_delay_margin_of_the_linear_loop() {
    // The paper: τ_m is a conservative bound. Checked against the rightmost characteristic
    // roots of the same loop (torque decomposition (3.3), under which the loop is stable).
    for bw in [10.0, 20.0, 40.0] {
        let sc = fixed_arm(&[&format!("controller.bandwidth_rad_s={bw}")]);
        let lp = LtiLoop::from_scenario(&sc, InputForm::ComputedTorque).unwrap();
        let m = lti_margin(&lp, &MarginOptions::default()).unwrap();
        assert!(m.nominally_stable, "bandwidth {bw}: {m:?}");
        let exact = lti_delay_margin(
            &lp,
            &DelayMarginOptions {
                tau_max_s: 0.3,
                scan_intervals: 6,
                tol_s: 1e-4,
                n_collocation: 16,
            },
        )
        .unwrap()
        .unwrap();
        let tau_m = m.tau_m_s.unwrap();
        assert!(
            tau_m < exact,
            "bandwidth {bw}: τ_m {tau_m} vs exact {exact}"
        );
    }
}

#[test]
fn torque_input_fixed_arm_loop_is_unstable_without_delay() {
    // Fed to the joints as plain torque (not the (3.3) decomposition of the preset), the
    // fixed-arm loop's large-Γ linearisation has a right-half-plane pair, and the simulation
    // diverges at zero delay.
    let sc = fixed_arm(&["delay.input_s=0.0", "plant.input_form=\"torque\""]);
    let lp = LtiLoop::from_scenario(&sc, InputForm::Torque).unwrap();
    let m = lti_margin(&lp, &MarginOptions::default()).unwrap();
    assert!(!m.nominally_stable, "{m:?}");
    assert!(m.nominal_rightmost_im > 0.5, "{m:?}");
    let mut cl = sc.build_loop().unwrap();
    let res = lacs_sim::simulate(&mut cl, &sc.simulation);
    assert!(res.diverged_at_s().is_some());
}

#[test]
fn unsupported_scenarios_are_errors() {
    let mr = fixed_arm(&["controller.variant=\"model-reference\""]);
    assert_eq!(
        LtiLoop::from_scenario(&mr, InputForm::Torque).unwrap_err(),
        LtiMarginError::Unfiltered
    );
    let ship = lacs_scenario::load("ship-step", &[]).unwrap();
    assert!(matches!(
        linearize_scenario(&ship, InputForm::Torque),
        Err(LinearizeError::Unactuated { .. })
    ));
    let ch4 = lacs_scenario::load("ch4-3d", &[]).unwrap();
    assert!(matches!(
        linearize_scenario(&ch4, InputForm::Torque),
        Err(LinearizeError::NotLagrangian(_))
    ));
    let pred = fixed_arm(&["delay.predictor_s=0.06"]);
    assert!(matches!(
        LtiLoop::from_scenario(&pred, InputForm::Torque),
        Err(LtiMarginError::PredictorDelay(_))
    ));
}

#[test]
fn inertia_weighted_fixed_arm_tracks_at_zero_delay() {
    // The preset's (3.3) decomposition: the same arm is stable without delay, and its linear
    // loop is nominally stable with a positive exact delay margin.
    let sc = fixed_arm(&["delay.input_s=0.0"]);
    let lp = LtiLoop::from_scenario(&sc, InputForm::ComputedTorque).unwrap();
    let m = lti_margin(&lp, &MarginOptions::default()).unwrap();
    assert!(m.nominally_stable, "{m:?}");
    let mut cl = sc.build_loop().unwrap();
    let res = lacs_sim::simulate(&mut cl, &sc.simulation);
    assert!(matches!(res.outcome, lacs_sim::Outcome::Completed));
    let err = res
        .trajectory
        .y
        .iter()
        .map(|y| (y.last().unwrap() - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(err < 1e-3, "final error {err}");
}
