//! Velocity-constraint reduction (2.98)–(2.100) against the Lagrange-multiplier form (2.97), and
//! prescribed coordinates against full-model dynamics.

mod common;

use common::{NoSideSlip, Rng, SHIP_ARM, rel_diff, rover_model, ship_arm_model};
use lacs_multibody::{
    ConstraintData, Data, Error, PrescribedMotion, TimeFunction, VelocityMap,
    constrained_forward_dynamics, forward_dynamics, forward_dynamics_prescribed, rnea,
};
use nalgebra::{DMatrix, DVector};

#[test]
fn reduced_dynamics_match_lagrange_multiplier_form_2_97() {
    // (2.97): M q̈ + h = τ + Aᵀ ℓ with A q̇ = 0, A = [−sin φ_h, cos φ_h, 0, …]; differentiating
    // the constraint gives A q̈ = −Ȧ q̇. The reduced solution must satisfy q̈ = S v̇ + Ṡ v.
    let model = rover_model();
    let n = model.nv();
    let map = NoSideSlip;
    let mut data = Data::new(&model);
    let mut cdata = ConstraintData::new(&model, &map);
    let mut rng = Rng::new(51);
    for _ in 0..20 {
        let q = rng.vec(n, -2.0, 2.0);
        let v = rng.vec(5, -1.5, 1.5);
        let tau = rng.vec(n, -5.0, 5.0);
        let r = constrained_forward_dynamics(&model, &mut data, &mut cdata, &map, &q, &v, &tau)
            .unwrap();
        let (qd, vd) = (r.qd.to_vec(), r.vd.to_vec());
        let phi = q[2];
        // The reduced velocity satisfies the constraint.
        assert!((-phi.sin() * qd[0] + phi.cos() * qd[1]).abs() < 1e-15);
        let m = data.mass_matrix().clone();
        let h = data.bias().to_vec();
        let mut kkt = DMatrix::zeros(n + 1, n + 1);
        kkt.view_mut((0, 0), (n, n)).copy_from(&m);
        let a = [-phi.sin(), phi.cos()];
        for (j, aj) in a.iter().enumerate() {
            kkt[(n, j)] = *aj;
            kkt[(j, n)] = *aj;
        }
        let mut rhs = DVector::zeros(n + 1);
        for i in 0..n {
            rhs[i] = tau[i] - h[i];
        }
        let phid = qd[2];
        rhs[n] = phid * (phi.cos() * qd[0] + phi.sin() * qd[1]);
        let sol = kkt.lu().solve(&rhs).unwrap();
        let mut s = DMatrix::zeros(n, 5);
        map.s_matrix(&q, &mut s);
        let mut sdv = vec![0.0; n];
        map.s_dot_v(&q, &v, &mut sdv);
        let qdd: Vec<f64> = (0..n)
            .map(|i| (0..5).map(|j| s[(i, j)] * vd[j]).sum::<f64>() + sdv[i])
            .collect();
        let e = rel_diff(&qdd, &sol.as_slice()[..n]);
        assert!(e <= 1e-12, "q̈ from (2.100) vs (2.97): relative error {e}");
    }
}

#[test]
fn s_dot_v_of_the_rover_map_matches_finite_difference() {
    // Ṡ v = (d/dε) S(q + ε S v) v at ε = 0: checks the exact derivative used above.
    let map = NoSideSlip;
    let mut rng = Rng::new(52);
    let q = rng.vec(6, -2.0, 2.0);
    let v = rng.vec(5, -1.0, 1.0);
    let mut s = DMatrix::zeros(6, 5);
    map.s_matrix(&q, &mut s);
    let qd = &s * DVector::from_column_slice(&v);
    let eps = 1e-6;
    let mut sp = DMatrix::zeros(6, 5);
    let mut sm = DMatrix::zeros(6, 5);
    let qp: Vec<f64> = (0..6).map(|i| q[i] + eps * qd[i]).collect();
    let qm: Vec<f64> = (0..6).map(|i| q[i] - eps * qd[i]).collect();
    map.s_matrix(&qp, &mut sp);
    map.s_matrix(&qm, &mut sm);
    let fd = (sp - sm) / (2.0 * eps) * DVector::from_column_slice(&v);
    let mut exact = vec![0.0; 6];
    map.s_dot_v(&q, &v, &mut exact);
    assert!(rel_diff(&exact, fd.as_slice()) < 1e-9);
}

#[test]
fn prescribed_ship_motion_reproduces_full_model_dynamics() {
    // Full model: q̈ = M⁻¹(τ − h). Prescribe the ship coordinates with functions whose value,
    // rate and acceleration at t equal the full solution's; the free accelerations must agree,
    // and the reported prescribed forces must be the τ_p that produced that motion.
    let model = ship_arm_model(&SHIP_ARM);
    let n = model.nv();
    let mut data = Data::new(&model);
    let mut rng = Rng::new(53);
    for _ in 0..20 {
        let q = rng.vec(n, -2.0, 2.0);
        let qd = rng.vec(n, -1.0, 1.0);
        let tau = rng.vec(n, -1e3, 1e3);
        let qdd_full = forward_dynamics(&model, &mut data, &q, &qd, &tau)
            .unwrap()
            .to_vec();
        let t = rng.uniform(0.0, 10.0);
        let presc: Vec<(usize, TimeFunction)> = (0..3)
            .map(|i| {
                let (x, xd, xdd) = (q[i], qd[i], qdd_full[i]);
                (i, TimeFunction::custom(move |_| [x, xd, xdd]))
            })
            .collect();
        let pm = PrescribedMotion::new(&model, presc).unwrap();
        assert_eq!(pm.free_coordinates(), [3, 4, 5]);
        // Garbage in the prescribed entries of the inputs must be ignored.
        let mut q_in = q.clone();
        let mut qd_in = qd.clone();
        let mut tau_in = tau.clone();
        for i in 0..3 {
            q_in[i] = 99.0;
            qd_in[i] = -99.0;
            tau_in[i] = 1e9;
        }
        let qdd = forward_dynamics_prescribed(&model, &mut data, &pm, t, &q_in, &qd_in, &tau_in)
            .unwrap()
            .to_vec();
        let e = rel_diff(&qdd, &qdd_full);
        assert!(e <= 1e-10, "prescribed vs full q̈: relative error {e}");
        let e = rel_diff(&data.prescribed_forces()[..3], &tau[..3]);
        assert!(e <= 1e-10, "prescribed forces vs τ_p: relative error {e}");
        assert!(data.prescribed_forces()[3..].iter().all(|&x| x == 0.0));
    }
}

#[test]
fn prescribed_sinusoidal_base_satisfies_inverse_dynamics() {
    // With q_p(t) = A sin(ω t + φ) the free equations M q̈ + h = τ must hold with the
    // prescribed entries of q, q̇, q̈ taken from the sinusoid and its derivatives.
    let model = ship_arm_model(&SHIP_ARM);
    let pm = PrescribedMotion::new(
        &model,
        vec![
            (0, TimeFunction::sine(1.0, 0.5, 0.0)),
            (1, TimeFunction::cosine(-1.0, 0.5)),
            (2, TimeFunction::sine(0.55, 0.5, 0.3)),
        ],
    )
    .unwrap();
    let mut data = Data::new(&model);
    let t = 1.7;
    let mut q = vec![0.0, 0.0, 0.0, 0.5, 0.5, 0.5];
    let mut qd = vec![0.0, 0.0, 0.0, 0.2, -0.1, 0.3];
    let tau = [0.0, 0.0, 0.0, 1.0, 2.0, -3.0];
    let qdd = forward_dynamics_prescribed(&model, &mut data, &pm, t, &q, &qd, &tau)
        .unwrap()
        .to_vec();
    assert!((qdd[0] + 0.25 * (0.5 * t).sin()).abs() < 1e-15);
    assert!((qdd[1] - 0.25 * (0.5 * t).cos()).abs() < 1e-15);
    pm.apply(t, &mut q, &mut qd).unwrap();
    assert!((qd[2] - 0.55 * 0.5 * (0.5 * t + 0.3).cos()).abs() < 1e-15);
    let tau_full = rnea(&model, &mut data, &q, &qd, &qdd).unwrap();
    let e = rel_diff(&tau_full[3..], &tau[3..]);
    assert!(e <= 1e-12, "free inverse dynamics residual {e}");
}

#[test]
fn prescribed_motion_rejects_bad_indices() {
    let model = ship_arm_model(&SHIP_ARM);
    let dup = PrescribedMotion::new(
        &model,
        vec![
            (1, TimeFunction::Constant(0.0)),
            (1, TimeFunction::Constant(0.0)),
        ],
    );
    assert!(matches!(dup, Err(Error::BadCoordinate { index: 1, nv: 6 })));
    let out = PrescribedMotion::new(&model, vec![(6, TimeFunction::Constant(0.0))]);
    assert!(matches!(out, Err(Error::BadCoordinate { index: 6, .. })));
}
