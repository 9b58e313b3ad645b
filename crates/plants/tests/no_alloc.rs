//! `Plant::rhs` allocates nothing per call, for every plant (a counting global allocator watches
//! the calls after a warm-up call) — the plants from equations included, with their
//! `model_torque` and state Jacobian.

mod common;

use lacs_alloc_count::CountingAllocator;
use lacs_alloc_count::allocations as allocated;

use common::specs;
use lacs_plants::Plant;
use lacs_plants::equations::{LagrangianPlant, StateSpacePlant};
use lacs_plants::fixed_arm::FixedArm;
use lacs_plants::rover::Rover;
use lacs_plants::ship_arm::ShipArm;
use lacs_plants::ship_arms::ShipArms;
use lacs_plants::urdf_arm::{Platform, UrdfArm};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Allocations made by 100 rhs calls at varying t after one warm-up call.
fn allocations(plant: &dyn Plant) -> usize {
    let x: Vec<f64> = (0..plant.state_dim())
        .map(|i| 0.1 * i as f64 - 0.3)
        .collect();
    let u: Vec<f64> = (0..plant.input_dim()).map(|i| 1.0 + i as f64).collect();
    let mut dx = vec![0.0; plant.state_dim()];
    plant.rhs(0.0, &x, &u, &mut dx);
    let before = allocated();
    for k in 0..100 {
        plant.rhs(0.01 * k as f64, &x, &u, &mut dx);
    }
    let n = allocated() - before;
    assert!(dx.iter().all(|v| v.is_finite()), "{}", plant.name());
    n
}

#[test]
fn rhs_allocates_nothing_per_call() {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/arm3.urdf");
    let plants: Vec<Box<dyn Plant>> = vec![
        Box::new(ShipArm::paper()),
        Box::new(ShipArms::table_6_1()),
        Box::new(FixedArm::paper()),
        Box::new(Rover::paper()),
        Box::new(UrdfArm::from_file(urdf, &Platform::paper_ship(), 9.81).unwrap()),
        Box::new(UrdfArm::from_file(urdf, &Platform::paper_rover(), 9.81).unwrap()),
    ];
    for p in &plants {
        assert_eq!(allocations(p.as_ref()), 0, "{} allocated in rhs", p.name());
    }

    let ship = LagrangianPlant::new(&specs::lagrangian("ship_arm.toml")).unwrap();
    assert_eq!(allocations(&ship), 0, "{} allocated in rhs", ship.name());
    let x = ShipArm::paper().initial_state([0.5, 0.5, 0.5]);
    let mut u = [0.0; 3];
    ship.model_torque(0.0, &x, &[1.0, 2.0, 3.0], &mut u)
        .unwrap();
    let before = allocated();
    for k in 0..100 {
        ship.model_torque(0.01 * k as f64, &x, &[1.0, 2.0, 3.0], &mut u)
            .unwrap();
    }
    assert_eq!(allocated() - before, 0, "model_torque allocated");

    let ch4 = StateSpacePlant::new(&specs::state_space("ch4_3d.toml")).unwrap();
    assert_eq!(allocations(&ch4), 0, "{} allocated in rhs", ch4.name());
    let mut jac = nalgebra::DMatrix::zeros(3, 3);
    ch4.state_jacobian(0.0, &[0.1, 0.2, 0.3], &[1.0, 2.0, 3.0], &mut jac)
        .unwrap();
    let before = allocated();
    for k in 0..100 {
        ch4.state_jacobian(
            0.01 * k as f64,
            &[0.1, 0.2, 0.3],
            &[1.0, 2.0, 3.0],
            &mut jac,
        )
        .unwrap();
    }
    assert_eq!(allocated() - before, 0, "state_jacobian allocated");
}
