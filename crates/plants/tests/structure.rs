//! Structure of every plant: M(q) symmetric positive definite at random states, G = ∂U/∂q,
//! the right-hand side consistent with M q̈ + h = τ + Q ((2.92) for the ship, (2.97) with the
//! constraint force for the rover), layouts, names, channels and inspection errors.
#![allow(clippy::needless_range_loop)] // index loops mirror the matrix notation

mod common;

use common::Rng;
use lacs_plants::error::PlantError;
use lacs_plants::fixed_arm::FixedArm;
use lacs_plants::inspect::Inspection;
use lacs_plants::rover::Rover;
use lacs_plants::ship_arm::ShipArm;
use lacs_plants::ship_arms::ShipArms;
use lacs_plants::{Channel, Measurement, Plant};
use nalgebra::{DMatrix, DVector};

/// The built-in robots with the paper's parameters.
const MODELS: [&str; 4] = ["ship-arm", "rover", "fixed-arm", "ship-4arms"];

/// M(q), h, T and U of a built-in robot with the paper's parameters.
fn inspect(name: &str, q: &[f64], qd: &[f64]) -> Result<Inspection, PlantError> {
    match name {
        "ship-arm" => ShipArm::paper().inspect(q, qd),
        "rover" => Rover::paper().inspect(q, qd),
        "fixed-arm" => FixedArm::paper().inspect(q, qd),
        "ship-4arms" => ShipArms::table_6_1().inspect(q, qd),
        _ => unreachable!("{name}"),
    }
}

fn nq(name: &str) -> usize {
    match name {
        "ship-arm" | "rover" => 6,
        "fixed-arm" => 3,
        "ship-4arms" => 15,
        _ => unreachable!(),
    }
}

fn mat(i: &Inspection) -> DMatrix<f64> {
    let n = i.m.len();
    DMatrix::from_fn(n, n, |r, c| i.m[r][c])
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_at_random_states() {
    let mut rng = Rng::new(7);
    for name in MODELS {
        let n = nq(name);
        for _ in 0..25 {
            let q = rng.vec(n, -3.0, 3.0);
            let qd = rng.vec(n, -2.0, 2.0);
            let ins = inspect(name, &q, &qd).unwrap();
            let m = mat(&ins);
            let asym = (&m - m.transpose()).amax() / m.amax();
            assert!(asym < 1e-14, "{name}: asymmetry {asym}");
            let eig = m.clone().symmetric_eigen().eigenvalues;
            let min = eig.min();
            assert!(min > 0.0, "{name}: smallest eigenvalue {min}");
            // T = ½ q̇ᵀ M q̇.
            let v = DVector::from_column_slice(&qd);
            let t = 0.5 * v.dot(&(&m * &v));
            assert!(
                (t - ins.kinetic_energy).abs() <= 1e-12 * t.abs().max(1.0),
                "{name}"
            );
        }
    }
}

#[test]
fn gravity_part_of_h_is_the_gradient_of_the_potential() {
    // h(q, 0) = G(q) = ∂U/∂q (central differences, h = 1e-6).
    let mut rng = Rng::new(8);
    for name in MODELS {
        let n = nq(name);
        let q = rng.vec(n, -2.0, 2.0);
        let zero = vec![0.0; n];
        let g = inspect(name, &q, &zero).unwrap().h;
        let eps = 1e-6;
        for i in 0..n {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[i] += eps;
            qm[i] -= eps;
            let up = inspect(name, &qp, &zero).unwrap().potential_energy;
            let um = inspect(name, &qm, &zero).unwrap().potential_energy;
            let fd = (up - um) / (2.0 * eps);
            let scale = g.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
            assert!(
                (fd - g[i]).abs() < 1e-6 * scale,
                "{name} G[{i}]: {} vs {fd}",
                g[i]
            );
        }
    }
}

#[test]
fn ship_arm_rhs_solves_2_92_with_sea_forces_2_93() {
    // M q̈ + h = [u; −K q_u − C q̇_u + D_uu(t) + buoyancy e_z], buoyancy = (m_ship + m_arm) g.
    let plant = ShipArm::paper();
    let mut rng = Rng::new(9);
    for _ in 0..10 {
        let t = rng.uniform(0.0, 20.0);
        let x = rng.vec(12, -1.0, 1.0);
        let u = rng.vec(3, -50.0, 50.0);
        let mut dx = vec![0.0; 12];
        plant.rhs(t, &x, &u, &mut dx);
        assert_eq!(&dx[..6], &x[6..]);
        let ins = plant.inspect(&x[..6], &x[6..]).unwrap();
        let m = mat(&ins);
        let lhs = &m * DVector::from_column_slice(&dx[6..]) + DVector::from_vec(ins.h.clone());
        let (s, c) = (0.5 * t).sin_cos();
        let buoy = (1e5 + 15.0) * 9.81;
        let q_ship = [
            -1e7 * x[3] - 1e8 * x[9] + 3e7 * s,
            -3e5 * x[4] - 2e5 * x[10] + 3e5 * s,
            -3e5 * x[5] - 2e5 * x[11] - 3e5 * c + buoy,
        ];
        let rhs: Vec<f64> = u.iter().chain(q_ship.iter()).copied().collect();
        for i in 0..6 {
            let tol = 1e-9 * rhs[i].abs().max(lhs[i].abs()).max(1.0);
            assert!(
                (lhs[i] - rhs[i]).abs() < tol,
                "row {i}: {} vs {}",
                lhs[i],
                rhs[i]
            );
        }
    }
}

#[test]
fn rover_rhs_satisfies_the_constraint_and_2_97() {
    // q̇ = S(q) w keeps −sin φ_h ẋ_v + cos φ_h ẏ_v = 0, and the residual
    // M q̈ + h − τ is a pure constraint force Aᵀ ℓ, ℓ along (−sin φ_h, cos φ_h) in (x_v, y_v).
    let plant = Rover::paper();
    let mut rng = Rng::new(10);
    for _ in 0..10 {
        let t = rng.uniform(0.0, 20.0);
        let x = rng.vec(11, -1.5, 1.5);
        let u = rng.vec(4, -20.0, 20.0);
        let mut dx = vec![0.0; 11];
        plant.rhs(t, &x, &u, &mut dx);
        let qd = plant.coordinate_rates(&x).unwrap();
        assert_eq!(&dx[..6], &qd[..]);
        let phi = x[3];
        let (sn, cs) = phi.sin_cos();
        assert!((-sn * qd[4] + cs * qd[5]).abs() < 1e-15);
        let (s, phid) = (x[9], x[10]);
        let (sd, phidd) = (dx[9], dx[10]);
        let qdd = [
            dx[6],
            dx[7],
            dx[8],
            phidd,
            sd * cs - s * sn * phid,
            sd * sn + s * cs * phid,
        ];
        let ins = plant.inspect(&x[..6], &qd).unwrap();
        let res = mat(&ins) * DVector::from_column_slice(&qdd) + DVector::from_vec(ins.h.clone());
        let d = 3.0 * (5.0 * t).sin() + 3.0 * (3.0 * t).sin();
        let tau = [
            u[0],
            u[1],
            -50.0 * x[2] - x[8] + d,
            u[2],
            cs * u[3],
            sn * u[3],
        ];
        let r: Vec<f64> = (0..6).map(|i| res[i] - tau[i]).collect();
        let scale = tau.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
        for (i, ri) in r.iter().enumerate().take(4) {
            assert!(ri.abs() < 1e-10 * scale, "row {i}: {ri}");
        }
        assert!((cs * r[4] + sn * r[5]).abs() < 1e-10 * scale, "along b1");
    }
}

#[test]
fn layouts_names_and_channels() {
    let ship = ShipArm::paper();
    assert_eq!(ship.name(), "ship-arm");
    assert_eq!((ship.state_dim(), ship.input_dim()), (12, 3));
    assert_eq!(
        ship.state_names(),
        [
            "q1_rad",
            "q2_rad",
            "q3_rad",
            "phi_b_rad",
            "x_b_m",
            "z_b_m",
            "q1_dot_rad_s",
            "q2_dot_rad_s",
            "q3_dot_rad_s",
            "phi_b_dot_rad_s",
            "x_b_dot_m_s",
            "z_b_dot_m_s",
        ]
    );
    let pos = |k: usize, n: usize| {
        (0..k)
            .map(|i| Channel::Position { q: i, qd: n + i })
            .collect()
    };
    assert_eq!(
        ship.measurement(),
        Measurement::Lagrangian {
            channels: pos(3, 6)
        }
    );

    let rover = Rover::paper();
    assert_eq!((rover.state_dim(), rover.input_dim()), (11, 4));
    assert_eq!(
        rover.state_names(),
        [
            "q1_rad",
            "q2_rad",
            "phi_p_rad",
            "phi_h_rad",
            "x_v_m",
            "y_v_m",
            "q1_dot_rad_s",
            "q2_dot_rad_s",
            "phi_p_dot_rad_s",
            "s_m_s",
            "phi_h_dot_rad_s",
        ]
    );
    assert_eq!(
        rover.measurement(),
        Measurement::Lagrangian {
            channels: vec![
                Channel::Position { q: 0, qd: 6 },
                Channel::Position { q: 1, qd: 7 },
                Channel::Position { q: 3, qd: 10 },
                Channel::Rate { v: 9 },
            ]
        }
    );
    assert_eq!(
        rover.params().platform.wheel_inputs(2.0, 1.0),
        [0.5 * 1.0 / 0.2, 3.0 / 0.1]
    );

    let fixed = FixedArm::paper();
    assert_eq!((fixed.state_dim(), fixed.input_dim()), (6, 3));
    assert_eq!(
        fixed.measurement(),
        Measurement::Lagrangian {
            channels: pos(3, 3)
        }
    );

    let arms = ShipArms::table_6_1();
    assert_eq!(arms.name(), "ship-4arms");
    assert_eq!((arms.state_dim(), arms.input_dim()), (30, 12));
    assert_eq!(
        arms.measurement(),
        Measurement::Lagrangian {
            channels: pos(12, 15)
        }
    );
    assert_eq!(
        &arms.state_names()[..4],
        ["arm1_q1_rad", "arm1_q2_rad", "arm1_q3_rad", "arm2_q1_rad"]
    );
    let x0 = arms.initial_state();
    assert_eq!(&x0[3..6], [-2.0, -0.7, 2.0]);
    assert!(x0[12..].iter().all(|&v| v == 0.0));
}

#[test]
fn inspect_reports_coordinates_in_spec_order() {
    let expect: [(&str, Vec<&str>); 3] = [
        ("ship-arm", vec!["q1", "q2", "q3", "phi_b", "x_b", "z_b"]),
        ("rover", vec!["q1", "q2", "phi_p", "phi_h", "x_v", "y_v"]),
        ("fixed-arm", vec!["q1", "q2", "q3"]),
    ];
    for (name, coords) in expect {
        let n = coords.len();
        let ins = inspect(name, &vec![0.3; n], &vec![0.1; n]).unwrap();
        assert_eq!(ins.coordinates, coords);
        assert_eq!(ins.m.len(), n);
        assert!(ins.m.iter().all(|r| r.len() == n));
        assert_eq!(ins.h.len(), n);
    }
    let ins = inspect("ship-4arms", &[0.0; 15], &[0.0; 15]).unwrap();
    assert_eq!(ins.coordinates[11], "arm4_q3");
    assert_eq!(&ins.coordinates[12..], ["phi_b", "x_b", "z_b"]);
    // Ship arm at rest, arm straight up: h = G; the heave row carries the whole weight
    // (the buoyancy is not part of h), and T = 0.
    let ins = inspect("ship-arm", &[0.0; 6], &[0.0; 6]).unwrap();
    assert!((ins.h[5] - (1e5 + 15.0) * 9.81).abs() < 1e-6);
    assert_eq!(ins.kinetic_energy, 0.0);
    // U = g (L1 m̂1 + L2 m̂2) at this configuration (arm up, ship at z = 0).
    let u = 9.81 * (0.25 * (3.0 + 4.0 + 5.0) + 0.2 * (2.0 + 5.0));
    assert!((ins.potential_energy - u).abs() < 1e-12);
    let json = serde_json::to_value(&ins).unwrap();
    for key in [
        "coordinates",
        "m",
        "h",
        "kinetic_energy",
        "potential_energy",
    ] {
        assert!(json.get(key).is_some(), "{key}");
    }
}

#[test]
fn inspect_errors_are_values_with_clear_messages() {
    let e = inspect("ship-arm", &[0.0; 5], &[0.0; 6]).unwrap_err();
    assert_eq!(e.to_string(), "q: expected 6 values, got 5");
    let e = inspect("rover", &[0.0; 6], &[0.0; 5]).unwrap_err();
    assert_eq!(e.to_string(), "qd: expected 6 values, got 5");
}

#[test]
fn bad_parameters_and_bad_lengths_do_not_panic() {
    let mut p = lacs_plants::ship_arm::ShipArmParams::sec_2_5();
    p.arm.l1 = -0.25;
    let e = ShipArm::new(p).unwrap_err();
    assert_eq!(
        e.to_string(),
        "parameter `l1` = -0.25: must be finite and positive"
    );
    let mut p = lacs_plants::ship_arms::ShipArmsParams::table_6_1();
    p.q0.pop();
    assert!(matches!(
        ShipArms::new(p),
        Err(PlantError::Dimension { .. })
    ));
    // rhs with a wrong input length answers NaN instead of panicking.
    let plant = ShipArm::paper();
    let mut dx = vec![0.0; 12];
    plant.rhs(0.0, &[0.0; 12], &[0.0; 2], &mut dx);
    assert!(dx.iter().all(|v| v.is_nan()));
}
