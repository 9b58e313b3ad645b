//! A URDF-built arm equals the same arm built in code: `tests/data/arm3.urdf` (the Sec 2.5.1 arm,
//! with link 1's inertia written in a rolled frame) mounted on the ship gives the same M, h and
//! right-hand side as [`ShipArm`], up to the coordinate order; on the rover and the fixed base it
//! is a plant with the platform's layout.
#![allow(clippy::needless_range_loop)] // index loops mirror the matrix notation

mod common;

use common::Rng;
use lacs_multibody::{Data, ModelBuilder, Se3, WORLD, crba};
use lacs_plants::error::PlantError;
use lacs_plants::ship_arm::ShipArm;
use lacs_plants::ship_arms::{ArmParams, arm_model};
use lacs_plants::urdf_arm::{Platform, UrdfArm};
use lacs_plants::{Channel, Measurement, Plant};

const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/arm3.urdf");

/// URDF plant order [q3, q1, q2, phi_b, x_b, z_b] → ShipArm order [q1, q2, q3, phi_b, x_b, z_b].
const URDF_OF_SHIP: [usize; 6] = [1, 2, 0, 3, 4, 5];

#[test]
fn urdf_arm_on_the_ship_equals_the_code_built_ship_arm() {
    let urdf = UrdfArm::from_file(URDF, &Platform::paper_ship(), 9.81).unwrap();
    let code = ShipArm::paper();
    assert_eq!(
        urdf.coordinates(),
        ["q3", "q1", "q2", "phi_b", "x_b", "z_b"]
    );
    assert_eq!(urdf.name(), "urdf-arm3-ship");
    assert_eq!((urdf.state_dim(), urdf.input_dim()), (12, 3));
    let mut rng = Rng::new(31);
    for _ in 0..20 {
        let t = rng.uniform(0.0, 20.0);
        let x = rng.vec(12, -2.0, 2.0);
        let u = rng.vec(3, -40.0, 40.0);
        // The same state and inputs in the URDF plant's order.
        let mut xu = vec![0.0; 12];
        let mut uu = vec![0.0; 3];
        for (i, &k) in URDF_OF_SHIP.iter().enumerate() {
            xu[k] = x[i];
            xu[6 + k] = x[6 + i];
            if i < 3 {
                uu[k] = u[i];
            }
        }
        let a = code.inspect(&x[..6], &x[6..]).unwrap();
        let b = urdf.inspect(&xu[..6], &xu[6..]).unwrap();
        for i in 0..6 {
            let (ki, scale) = (URDF_OF_SHIP[i], a.h[i].abs().max(1.0));
            assert!((a.h[i] - b.h[ki]).abs() < 1e-10 * scale, "h[{i}]");
            for j in 0..6 {
                let d = (a.m[i][j] - b.m[ki][URDF_OF_SHIP[j]]).abs();
                assert!(d < 1e-10 * a.m[i][j].abs().max(1.0), "M[{i}][{j}]");
            }
        }
        assert!((a.kinetic_energy - b.kinetic_energy).abs() < 1e-9 * a.kinetic_energy.max(1.0));
        assert!((a.potential_energy - b.potential_energy).abs() < 1e-9);
        let (mut da, mut db) = (vec![0.0; 12], vec![0.0; 12]);
        code.rhs(t, &x, &u, &mut da);
        urdf.rhs(t, &xu, &uu, &mut db);
        for i in 0..6 {
            let k = URDF_OF_SHIP[i];
            let scale = da[6 + i].abs().max(1.0);
            assert!((da[6 + i] - db[6 + k]).abs() < 1e-9 * scale, "q̈[{i}]");
        }
    }
}

#[test]
fn urdf_arm_on_a_fixed_base_equals_the_code_built_arm() {
    let urdf = UrdfArm::from_file(URDF, &Platform::Fixed, 9.81).unwrap();
    let mut b = ModelBuilder::new();
    b.attach(
        WORLD,
        Se3::identity(),
        &arm_model(&ArmParams::sec_2_5()).unwrap(),
        "",
    )
    .unwrap();
    let code = b.build();
    let mut data = Data::new(&code);
    let mut rng = Rng::new(32);
    for _ in 0..10 {
        let q = rng.vec(3, -3.0, 3.0);
        let m_code = crba(&code, &mut data, &q).unwrap().clone();
        let m_urdf = urdf.inspect(&q, &[0.0; 3]).unwrap().m;
        for i in 0..3 {
            for j in 0..3 {
                assert!((m_code[(i, j)] - m_urdf[i][j]).abs() < 1e-12, "M[{i}][{j}]");
            }
        }
    }
}

#[test]
fn urdf_arm_on_the_rover_has_the_rover_layout() {
    let plant = UrdfArm::from_file(URDF, &Platform::paper_rover(), 9.81).unwrap();
    assert_eq!(
        plant.coordinates(),
        ["q3", "q1", "q2", "phi_p", "phi_h", "x_v", "y_v"]
    );
    // [q (7) | q3', q1', q2', phi_p', s, phi_h'], inputs [u_q3, u_q1, u_q2, u_h, u_s].
    assert_eq!((plant.state_dim(), plant.input_dim()), (13, 5));
    assert_eq!(plant.state_names()[11], "s_m_s");
    let Measurement::Lagrangian { channels } = plant.measurement() else {
        panic!("a URDF arm is a Lagrangian plant");
    };
    assert_eq!(channels[3], Channel::Position { q: 4, qd: 12 });
    assert_eq!(channels[4], Channel::Rate { v: 11 });
    let mut dx = vec![0.0; 13];
    plant.rhs(0.3, &[0.1; 13], &[0.0; 5], &mut dx);
    assert!(dx.iter().all(|v| v.is_finite()));
}

#[test]
fn urdf_errors_name_the_file() {
    let e = UrdfArm::from_file("/nonexistent/arm.urdf", &Platform::Fixed, 9.81).unwrap_err();
    assert!(matches!(e, PlantError::Multibody(_)));
    assert!(e.to_string().starts_with("/nonexistent/arm.urdf"), "{e}");
    let text = r#"<robot name="r"><link name="base"/></robot>"#;
    let e = UrdfArm::from_urdf_str(text, "empty.urdf", &Platform::Fixed, 9.81).unwrap_err();
    assert_eq!(
        e.to_string(),
        "empty.urdf: the arm has no revolute or prismatic joint"
    );
    let ins = UrdfArm::from_file(URDF, &Platform::Fixed, 9.81)
        .unwrap()
        .inspect(&[0.0; 3], &[0.0; 3])
        .unwrap();
    assert_eq!(ins.coordinates, ["q3", "q1", "q2"]);
    let e = UrdfArm::from_file(URDF, &Platform::Fixed, 9.81)
        .unwrap()
        .inspect(&[0.0; 2], &[0.0; 3])
        .unwrap_err();
    assert_eq!(e.to_string(), "q: expected 3 values, got 2");
}
