//! Passive motion (no damping, no forcing, springs allowed) conserves T + U + spring energy:
//! relative drift ≤ 1e-8 over 10 s with fixed-step RK4, for free trees and for the rover with
//! its no-side-slip constraint reduced by q̇ = S(q) v ((2.98)–(2.100)).

mod common;

use common::{NoSideSlip, Rng, SHIP_ARM, branched_tree, rk4_step, rover_model, ship_arm_model};
use lacs_multibody::{
    ConstraintData, Data, ForceModel, Model, constrained_forward_dynamics, forward_dynamics_forced,
    kinetic_energy, potential_energy,
};

fn energy(model: &Model, data: &mut Data, forces: &ForceModel, q: &[f64], qd: &[f64]) -> f64 {
    kinetic_energy(model, data, q, qd).unwrap()
        + potential_energy(model, data, q).unwrap()
        + forces.spring_energy(q).unwrap()
}

fn drift_free(model: &Model, forces: &ForceModel, q0: &[f64], qd0: &[f64], h: f64) -> f64 {
    let n = model.nv();
    let mut data = Data::new(model);
    let mut x: Vec<f64> = q0.iter().chain(qd0).copied().collect();
    let e0 = energy(model, &mut data, forces, q0, qd0);
    let tau = vec![0.0; n];
    let mut rhs = |t: f64, x: &[f64], dx: &mut [f64]| {
        let qdd =
            forward_dynamics_forced(model, &mut data, forces, t, &x[..n], &x[n..], &tau).unwrap();
        dx[..n].copy_from_slice(&x[n..]);
        dx[n..].copy_from_slice(qdd);
    };
    let steps = (10.0 / h).round() as usize;
    for k in 0..steps {
        rk4_step(&mut rhs, k as f64 * h, &mut x, h);
    }
    let mut data = Data::new(model);
    let e1 = energy(model, &mut data, forces, &x[..n], &x[n..]);
    // Guard against a trivially conserved run: the state must have moved.
    assert!(x[..n].iter().zip(q0).any(|(a, b)| (a - b).abs() > 1e-2));
    (e1 - e0).abs() / e0.abs()
}

#[test]
fn branched_tree_conserves_energy() {
    let model = branched_tree(3);
    let mut rng = Rng::new(41);
    let q0 = rng.vec(model.nv(), -1.0, 1.0);
    let qd0 = rng.vec(model.nv(), -1.0, 1.0);
    let forces = ForceModel::new(&model);
    let d = drift_free(&model, &forces, &q0, &qd0, 1e-3);
    eprintln!("branched tree relative energy drift {d:e}");
    assert!(d <= 1e-8, "relative energy drift {d}");
}

#[test]
fn ship_arm_with_sea_springs_conserves_energy() {
    // SPEC 2.1 ship stiffness about the floating equilibrium (K_φ = 1e7, K_x = K_z = 3e5); no
    // damping, no wave forcing, so T + U + ½ K q_u² is constant. U is taken about z_b's rest
    // value, which is where buoyancy and weight balance: a constant force m g on z_b.
    let model = ship_arm_model(&SHIP_ARM);
    let weight = model.total_mass() * 9.81;
    let forces = ForceModel::new(&model)
        .spring(0, 3e5, 0.0)
        .unwrap()
        .spring(1, 3e5, weight / 3e5)
        .unwrap()
        .spring(2, 1e7, 0.0)
        .unwrap();
    let q0 = [0.3, weight / 3e5 - 0.2, 0.2, 0.5, 0.5, 0.5];
    let qd0 = [0.0, 0.1, -0.1, 1.0, -1.0, 0.5];
    let d = drift_free(&model, &forces, &q0, &qd0, 1e-4);
    eprintln!("ship arm relative energy drift {d:e}");
    assert!(d <= 1e-8, "relative energy drift {d}");
}

#[test]
fn rover_with_no_side_slip_constraint_conserves_energy() {
    // The constraint force does no work, so T(q, S v) + U(q) + ½ K_p φ_p² stays constant.
    let model = rover_model();
    let forces = ForceModel::new(&model).spring(3, 50.0, 0.0).unwrap();
    let map = NoSideSlip;
    let mut data = Data::new(&model);
    let mut cdata = ConstraintData::new(&model, &map);
    let n = model.nv();
    let k = 5;
    let q0 = [0.0, 0.0, 0.3, 0.1, 0.4, -0.6];
    let v0 = [0.8, 0.9, 0.0, 1.0, -0.5];
    let mut x: Vec<f64> = q0.iter().chain(&v0).copied().collect();
    let mut qd = vec![0.0; n];
    let mut energy_at = |x: &[f64], data: &mut Data, cdata: &mut ConstraintData| {
        // q̇ = S v from the map itself.
        let r =
            constrained_forward_dynamics(&model, data, cdata, &map, &x[..n], &x[n..], &[0.0; 6])
                .unwrap();
        qd.copy_from_slice(r.qd);
        energy(&model, data, &forces, &x[..n], &qd)
    };
    let e0 = energy_at(&x, &mut data, &mut cdata);
    let mut tau = vec![0.0; n];
    // The arm swings at up to ~10 rad/s: RK4's error (ω h)⁴ ω T needs h = 2.5e-4 here
    // (h = 1e-3 gives 2.7e-6, 5e-4 gives 1.2e-7: fourth-order convergence, no bias).
    let h: f64 = 2.5e-4;
    for step in 0..(10.0 / h).round() as usize {
        let mut rhs = |t: f64, x: &[f64], dx: &mut [f64]| {
            forces.evaluate(t, &x[..n], &[0.0; 6], &mut tau).unwrap();
            let r = constrained_forward_dynamics(
                &model,
                &mut data,
                &mut cdata,
                &map,
                &x[..n],
                &x[n..],
                &tau,
            )
            .unwrap();
            dx[..n].copy_from_slice(r.qd);
            dx[n..n + k].copy_from_slice(r.vd);
        };
        rk4_step(&mut rhs, step as f64 * h, &mut x, h);
    }
    let e1 = energy_at(&x, &mut data, &mut cdata);
    let d = (e1 - e0).abs() / e0.abs();
    assert!(
        x[0].abs() + x[1].abs() > 0.5,
        "the rover must have travelled"
    );
    eprintln!("rover relative energy drift {d:e}");
    assert!(d <= 1e-8, "relative energy drift {d} ({e0} → {e1})");
}
