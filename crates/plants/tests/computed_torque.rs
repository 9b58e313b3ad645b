//! `Plant::model_torque` (collocated partial feedback linearisation) is the exact inverse of
//! `Plant::rhs` on the actuated channels: feeding the computed torque for desired accelerations
//! a back into the right-hand side gives q̈_a = a (and v̇ = a on the rover's speed channel), at
//! states away from the origin, with the platform forces acting (t > 0). It allocates nothing
//! per call.

use lacs_alloc_count::{CountingAllocator, allocations};

use lacs_plants::chapter4::{Chapter4Plant, Example, LinearPart};
use lacs_plants::error::PlantError;
use lacs_plants::fixed_arm::FixedArm;
use lacs_plants::rover::Rover;
use lacs_plants::ship_arm::ShipArm;
use lacs_plants::ship_arms::ShipArms;
use lacs_plants::urdf_arm::{Platform, UrdfArm};
use lacs_plants::{Channel, Measurement, Plant};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn plants() -> Vec<Box<dyn Plant>> {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/arm3.urdf");
    vec![
        Box::new(ShipArm::paper()),
        Box::new(ShipArms::table_6_1()),
        Box::new(FixedArm::paper()),
        Box::new(Rover::paper()),
        Box::new(UrdfArm::from_file(urdf, &Platform::paper_ship(), 9.81).unwrap()),
        Box::new(UrdfArm::from_file(urdf, &Platform::paper_rover(), 9.81).unwrap()),
    ]
}

/// The derivative index of each channel's controlled acceleration.
fn accel_indices(p: &dyn Plant) -> Vec<usize> {
    match p.measurement() {
        Measurement::Lagrangian { channels } => channels
            .iter()
            .map(|c| match *c {
                Channel::Position { qd, .. } => qd,
                Channel::Rate { v } => v,
            })
            .collect(),
        Measurement::Direct { .. } => unreachable!("robot plants are Lagrangian"),
    }
}

#[test]
fn computed_torque_inverts_the_dynamics_without_allocating() {
    abstract_plants_offer_no_model_and_lengths_are_checked();
    for p in plants() {
        let nx = p.state_dim();
        let idx = accel_indices(p.as_ref());
        let mut u = vec![0.0; p.input_dim()];
        let mut dx = vec![0.0; nx];
        for trial in 0..5 {
            let x: Vec<f64> = (0..nx)
                .map(|i| 0.3 * ((i as f64 + 1.0) * (trial as f64 + 1.3)).sin())
                .collect();
            let accel: Vec<f64> = (0..idx.len())
                .map(|j| 2.0 * ((j as f64 + 0.5) * (trial as f64 + 0.7)).cos())
                .collect();
            let t = 0.37 * trial as f64 + 0.1;
            p.model_torque(t, &x, &accel, &mut u).unwrap();
            p.rhs(t, &x, &u, &mut dx);
            for (j, &i) in idx.iter().enumerate() {
                let scale = 1.0 + accel[j].abs();
                assert!(
                    (dx[i] - accel[j]).abs() < 1e-9 * scale,
                    "{} trial {trial} channel {j}: rhs gives {} for the demanded {}",
                    p.name(),
                    dx[i],
                    accel[j]
                );
            }
        }
        let x: Vec<f64> = (0..nx).map(|i| 0.05 * i as f64).collect();
        let accel = vec![0.5; idx.len()];
        p.model_torque(0.0, &x, &accel, &mut u).unwrap();
        let before = allocations();
        for k in 0..100 {
            p.model_torque(0.01 * k as f64, &x, &accel, &mut u).unwrap();
        }
        let n = allocations() - before;
        assert_eq!(n, 0, "{} allocated in model_torque", p.name());
    }
}

fn abstract_plants_offer_no_model_and_lengths_are_checked() {
    let ch4 = Chapter4Plant::new(Example::ThreeD, LinearPart::Design);
    let mut u = vec![0.0; ch4.input_dim()];
    let x = vec![0.0; ch4.state_dim()];
    assert!(matches!(
        ch4.model_torque(0.0, &x, &[0.0; 3], &mut u),
        Err(PlantError::NoModel)
    ));
    let ship = ShipArm::paper();
    let mut u = vec![0.0; 3];
    assert!(matches!(
        ship.model_torque(0.0, &[0.0; 5], &[0.0; 3], &mut u),
        Err(PlantError::Dimension { .. })
    ));
}
