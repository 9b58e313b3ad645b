//! After `Data::new`, forward dynamics, CRBA, RNEA (and the forced, prescribed and constrained
//! variants) allocate 0 bytes per call: a counting global allocator watches them.

mod common;

use lacs_alloc_count::{CountingAllocator, count};

use common::{NoSideSlip, SHIP_ARM, rover_model, ship_arm_model};
use lacs_multibody::{
    ConstraintData, Data, ForceModel, PrescribedMotion, TimeFunction, bias_forces,
    constrained_forward_dynamics, crba, forward_dynamics, forward_dynamics_forced,
    forward_dynamics_prescribed, gravity_forces, kinetic_energy, potential_energy, rnea,
};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn dynamics_calls_allocate_nothing_after_setup() {
    let model = ship_arm_model(&SHIP_ARM);
    let mut data = Data::new(&model);
    let forces = ForceModel::new(&model)
        .spring(0, 3e5, 0.0)
        .unwrap()
        .damper(0, 2e5)
        .unwrap()
        .time_force(2, TimeFunction::sine(3e7, 0.5, 0.0))
        .unwrap();
    let pm = PrescribedMotion::new(
        &model,
        vec![
            (0, TimeFunction::sine(1.0, 0.5, 0.0)),
            (1, TimeFunction::cosine(-1.0, 0.5)),
            (2, TimeFunction::custom(|t| [t.sin(), t.cos(), -t.sin()])),
        ],
    )
    .unwrap();
    let q = [0.3, -0.2, 0.4, 0.5, 0.6, -0.7];
    let qd = [0.1, 0.2, -0.3, 0.4, -0.5, 0.6];
    let tau = [1.0, -2.0, 3.0, 0.5, -0.5, 0.25];

    let rover = rover_model();
    let mut rdata = Data::new(&rover);
    let map = NoSideSlip;
    let mut cdata = ConstraintData::new(&rover, &map);
    let rq = [0.0, 0.0, 0.3, 0.1, 0.4, -0.6];
    let rv = [0.8, 0.9, 0.0, 1.0, -0.5];
    let rtau = [0.0; 6];

    let mut sink = 0.0;
    // Runs the call 100 times and asserts that it allocated nothing.
    macro_rules! no_alloc {
        ($name:literal, $call:expr) => {{
            let (n, bytes) = count(|| {
                for _ in 0..100 {
                    sink += $call;
                }
            });
            assert_eq!(
                (n, bytes),
                (0, 0),
                "{} allocated {n} times ({bytes} bytes)",
                $name
            );
        }};
    }
    no_alloc!(
        "forward_dynamics",
        forward_dynamics(&model, &mut data, &q, &qd, &tau).unwrap()[0]
    );
    no_alloc!("crba", crba(&model, &mut data, &q).unwrap()[(0, 0)]);
    no_alloc!("rnea", rnea(&model, &mut data, &q, &qd, &tau).unwrap()[0]);
    no_alloc!(
        "bias_forces",
        bias_forces(&model, &mut data, &q, &qd).unwrap()[0]
    );
    no_alloc!(
        "gravity_forces",
        gravity_forces(&model, &mut data, &q).unwrap()[0]
    );
    no_alloc!(
        "energies",
        kinetic_energy(&model, &mut data, &q, &qd).unwrap()
            + potential_energy(&model, &mut data, &q).unwrap()
    );
    no_alloc!(
        "forward_dynamics_forced",
        forward_dynamics_forced(&model, &mut data, &forces, 1.0, &q, &qd, &tau).unwrap()[0]
    );
    no_alloc!(
        "forward_dynamics_prescribed",
        forward_dynamics_prescribed(&model, &mut data, &pm, 1.0, &q, &qd, &tau).unwrap()[3]
    );
    no_alloc!(
        "constrained_forward_dynamics",
        constrained_forward_dynamics(&rover, &mut rdata, &mut cdata, &map, &rq, &rv, &rtau)
            .unwrap()
            .vd[0]
    );
    assert!(sink.is_finite());
    // The counter works: a Vec allocates.
    let (n, _) = count(|| drop(std::hint::black_box(vec![1.0_f64; 8])));
    assert!(n >= 1);
}
