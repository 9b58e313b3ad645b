//! The baseline controllers on the robot plants: computed torque with the full model cancels the
//! dynamics exactly (the "perfect cancellation" ideal), PD without a model leaves the gravity
//! offset, and the wiring refuses what a baseline cannot drive.

use lacs_plants::Plant;
use lacs_plants::chapter4::{Chapter4Plant, Example, LinearPart};
use lacs_plants::fixed_arm::FixedArm;
use lacs_plants::ship_arm::ShipArm;
use lacs_sim::{
    Baseline, BaselineKind, ClosedLoop, InputForm, LoopConfig, Reference, SimOptions, simulate,
};

fn config(reference: Reference) -> LoopConfig {
    LoopConfig {
        input_delay_s: 0.0,
        predictor_delay_s: 0.0,
        lambda: vec![2.0; 3],
        output_matrix: None,
        reference,
        noise: None,
        input_form: InputForm::Torque,
    }
}

fn opts(t_end: f64) -> SimOptions {
    SimOptions {
        t_end,
        dt_out: 0.01,
        rtol: 1e-9,
        atol: 1e-11,
        h_max: 0.01,
        divergence_bound: 10.0,
        fixed_step: None,
        ..SimOptions::default()
    }
}

/// Computed torque on the ship arm in high sea (Sec 2.5.1): with the plant's own M, h and
/// platform forces, a step error obeys ë + K_d ė + K_p e = 0 whatever the ship does. With
/// K_p = 60, K_d = 32 (the poles −2 and −30 of the adaptive design's reference system,
/// λ = 2 and A_m = −30) and e(0) = −1, ė(0) = 0: e(t) = (−30 e^{−2t} + 2 e^{−30t}) / 28.
#[test]
fn computed_torque_cancels_the_ship_arm_dynamics_exactly() {
    let plant = ShipArm::paper();
    let x0 = plant.initial_state([0.0; 3]);
    let baseline = Baseline {
        kind: BaselineKind::ComputedTorque,
        kp: vec![60.0; 3],
        kd: vec![32.0; 3],
    };
    let mut cl = ClosedLoop::new(
        Box::new(plant),
        x0,
        baseline.controller(),
        config(Reference::constant(&[1.0; 3])),
    )
    .unwrap();
    let res = simulate(&mut cl, &opts(5.0));
    let tr = &res.trajectory;
    assert_eq!(tr.t.len(), 501);
    let mut worst: f64 = 0.0;
    for (k, &t) in tr.t.iter().enumerate() {
        let exact = (-30.0 * (-2.0 * t).exp() + 2.0 * (-30.0 * t).exp()) / 28.0;
        for i in 0..3 {
            worst = worst.max((tr.y[i][k] - tr.y_d[i][k] - exact).abs());
        }
    }
    assert!(
        worst < 1e-6,
        "largest deviation from the exact error {worst}"
    );
    // The ship does move: the cancellation is not trivial.
    let roll = &tr.plant[3];
    let ptp = roll.iter().cloned().fold(f64::MIN, f64::max)
        - roll.iter().cloned().fold(f64::MAX, f64::min);
    assert!(ptp > 0.3, "roll peak-to-peak {ptp} rad");
    assert!(tr.controller.is_empty());
}

/// PD on the fixed-base arm (Sec 3.1) has no gravity model: it settles where K_p e balances the
/// gravity torque, e = −G_a(q)/K_p, which the plant's own G at the final pose confirms.
#[test]
fn pd_settles_at_the_gravity_offset() {
    let plant = FixedArm::paper();
    let x0 = plant.initial_state([0.0; 3]);
    let kp = 400.0;
    let baseline = Baseline {
        kind: BaselineKind::Pd,
        kp: vec![kp; 3],
        kd: vec![80.0; 3],
    };
    let mut cl = ClosedLoop::new(
        Box::new(plant.clone()),
        x0,
        baseline.controller(),
        config(Reference::constant(&[1.0; 3])),
    )
    .unwrap();
    let res = simulate(&mut cl, &opts(20.0));
    let tr = &res.trajectory;
    let last = tr.t.len() - 1;
    let q: Vec<f64> = (0..3).map(|i| tr.y[i][last]).collect();
    let g = plant.inspect(&q, &[0.0; 3]).unwrap().h;
    let mut offset_seen = false;
    for (i, gi) in g.iter().enumerate() {
        let e = tr.y[i][last] - 1.0;
        assert!(
            (kp * e + gi).abs() < 1e-4 * (1.0 + gi.abs()),
            "joint {i}: K_p e = {} against G = {gi}",
            kp * e
        );
        offset_seen |= e.abs() > 1e-3;
    }
    assert!(offset_seen, "gravity should leave a visible offset");
}

#[test]
fn baselines_refuse_abstract_plants_and_bad_gains() {
    let ch4 = Chapter4Plant::new(Example::ThreeD, LinearPart::Design);
    let n = ch4.state_dim();
    let pd = Baseline {
        kind: BaselineKind::Pd,
        kp: vec![1.0; 3],
        kd: vec![1.0; 3],
    };
    let err = ClosedLoop::new(
        Box::new(ch4),
        vec![0.0; n],
        pd.controller(),
        config(Reference::constant(&[1.0; 3])),
    )
    .err()
    .unwrap();
    assert!(err.0.contains("robot"), "{err}");
    let ship = ShipArm::paper();
    let x0 = ship.initial_state([0.0; 3]);
    let bad = Baseline {
        kp: vec![1.0, f64::NAN, 1.0],
        ..pd
    };
    let err = ClosedLoop::new(
        Box::new(ship),
        x0,
        bad.controller(),
        config(Reference::constant(&[1.0; 3])),
    )
    .err()
    .unwrap();
    assert!(err.0.contains("kp"), "{err}");
}
