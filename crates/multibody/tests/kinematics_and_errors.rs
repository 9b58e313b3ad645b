//! Body placements against the SPEC 2.1 kinematic description, point velocities against finite
//! differences, generalised forces, and error values on bad input.

mod common;

use common::{Rng, SHIP_ARM, TWO_LINK, ship_arm_model, two_link_model};
use lacs_multibody::{
    BodyInertia, Data, Error, ForceModel, ModelBuilder, Se3, TimeFunction, WORLD, crba,
    forward_dynamics, forward_dynamics_forced, point_position, point_velocity,
};
use nalgebra::{Matrix3, Rotation3, Vector3};

#[test]
fn ship_arm_tip_follows_spec_2_1_kinematics() {
    // r_E = (x_b, 0, z_b) + R_w2(φ_b) [d_A b1 + R_b3(q3) R_a1(q1) (L1 l3 + R_l1(q2) L2 l3)].
    let p = SHIP_ARM;
    let model = ship_arm_model(&p);
    let mut data = Data::new(&model);
    let tip = model.body_id("tip").unwrap();
    let mut rng = Rng::new(61);
    for _ in 0..20 {
        let q = rng.vec(6, -3.0, 3.0);
        let (x, z, phi, q3, q1, q2) = (q[0], q[1], q[2], q[3], q[4], q[5]);
        let rot = |axis: Vector3<f64>, a: f64| {
            Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), a).into_inner()
        };
        let e3 = Vector3::z();
        let arm = rot(Vector3::z(), q3)
            * rot(Vector3::x(), q1)
            * (p.l1 * e3 + rot(Vector3::x(), q2) * (p.l2 * e3));
        let want = Vector3::new(x, 0.0, z) + rot(Vector3::y(), phi) * (p.d_a * Vector3::x() + arm);
        let got = point_position(&model, &mut data, &q, tip, &Vector3::zeros()).unwrap();
        assert!((got - want).norm() < 1e-14, "{got} vs {want}");
    }
}

#[test]
fn point_velocity_is_time_derivative_of_point_position() {
    let model = ship_arm_model(&SHIP_ARM);
    let mut data = Data::new(&model);
    let tip = model.body_id("tip").unwrap();
    let mut rng = Rng::new(62);
    let q = rng.vec(6, -2.0, 2.0);
    let qd = rng.vec(6, -1.0, 1.0);
    let p = Vector3::new(0.1, -0.2, 0.3);
    let v = point_velocity(&model, &mut data, &q, &qd, tip, &p).unwrap();
    let h = 1e-6;
    let at = |s: f64, data: &mut Data| {
        let x: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + s * b).collect();
        point_position(&model, data, &x, tip, &p).unwrap()
    };
    let fd = (at(h, &mut data) - at(-h, &mut data)) / (2.0 * h);
    assert!((v - fd).norm() < 1e-8 * v.norm().max(1.0), "{v} vs {fd}");
}

#[test]
fn forced_dynamics_add_springs_dampers_and_sines_as_extra_tau() {
    // (2.93)-style sea forces: Q = −K q − C q̇ + D(t) on each coordinate.
    let model = ship_arm_model(&SHIP_ARM);
    let forces = ForceModel::new(&model)
        .spring(2, 1e7, 0.1)
        .unwrap()
        .damper(2, 1e8)
        .unwrap()
        .time_force(2, TimeFunction::sine(3e7, 0.5, 0.0))
        .unwrap()
        .time_force(1, TimeFunction::cosine(-3e5, 0.5))
        .unwrap();
    let mut data = Data::new(&model);
    let q = [0.3, -0.2, 0.4, 0.5, 0.6, -0.7];
    let qd = [0.1, 0.2, -0.3, 0.4, -0.5, 0.6];
    let tau = [1.0, -2.0, 3.0, 0.5, -0.5, 0.25];
    let t = 2.3;
    let a = forward_dynamics_forced(&model, &mut data, &forces, t, &q, &qd, &tau)
        .unwrap()
        .to_vec();
    let mut tau2 = tau;
    tau2[2] += -1e7 * (0.4 - 0.1) - 1e8 * -0.3 + 3e7 * (0.5 * t).sin();
    tau2[1] += -3e5 * (0.5 * t).cos();
    let b = forward_dynamics(&model, &mut data, &q, &qd, &tau2).unwrap();
    for i in 0..6 {
        assert!(
            (a[i] - b[i]).abs() <= 1e-12 * b[i].abs().max(1.0),
            "{i}: {} vs {}",
            a[i],
            b[i]
        );
    }
    assert!(matches!(
        ForceModel::new(&model).spring(6, 1.0, 0.0),
        Err(Error::BadCoordinate { index: 6, nv: 6 })
    ));
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    let model = two_link_model(&TWO_LINK);
    let mut data = Data::new(&model);
    let e = forward_dynamics(&model, &mut data, &[0.0], &[0.0, 0.0], &[0.0, 0.0]).unwrap_err();
    assert!(matches!(
        e,
        Error::Dimension {
            what: "q",
            expected: 2,
            got: 1
        }
    ));
    let other = ship_arm_model(&SHIP_ARM);
    let mut wrong = Data::new(&other);
    assert!(matches!(
        crba(&model, &mut wrong, &[0.0, 0.0]),
        Err(Error::Dimension { .. })
    ));

    // A massless chain has a singular mass matrix.
    let mut b = ModelBuilder::new();
    b.add_revolute(
        "q",
        WORLD,
        Se3::identity(),
        Vector3::z(),
        BodyInertia::zero(),
    )
    .unwrap();
    let massless = b.build();
    let mut d = Data::new(&massless);
    let e = forward_dynamics(&massless, &mut d, &[0.0], &[0.0], &[1.0]).unwrap_err();
    assert!(
        matches!(e, Error::NotPositiveDefinite { pivot: 0, .. }),
        "{e}"
    );

    let mut b = ModelBuilder::new();
    let i = BodyInertia::point_mass(1.0, Vector3::zeros());
    assert!(matches!(
        b.add_revolute("a", WORLD, Se3::identity(), Vector3::zeros(), i),
        Err(Error::BadAxis { .. })
    ));
    assert!(matches!(
        b.add_revolute(
            "a",
            lacs_multibody::BodyId::from_index(7),
            Se3::identity(),
            Vector3::x(),
            i
        ),
        Err(Error::UnknownBody(7))
    ));
    let skewed = Se3::new(
        Matrix3::new(1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        Vector3::zeros(),
    );
    assert!(matches!(
        b.add_revolute("a", WORLD, skewed, Vector3::x(), i),
        Err(Error::BadPlacement { .. })
    ));
    let negative = BodyInertia::new(-1.0, Vector3::zeros(), Matrix3::identity());
    assert!(matches!(
        b.add_revolute("a", WORLD, Se3::identity(), Vector3::x(), negative),
        Err(Error::BadInertia { .. })
    ));
    let indefinite = BodyInertia::new(
        1.0,
        Vector3::zeros(),
        Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0)),
    );
    assert!(matches!(
        b.add_revolute("a", WORLD, Se3::identity(), Vector3::x(), indefinite),
        Err(Error::BadInertia { .. })
    ));
    b.add_revolute("a", WORLD, Se3::identity(), Vector3::x(), i)
        .unwrap();
    assert!(matches!(
        b.add_prismatic("a", WORLD, Se3::identity(), Vector3::x(), i),
        Err(Error::DuplicateName(_))
    ));
    let m = b.build();
    assert!(matches!(
        m.coordinate_index("nope"),
        Err(Error::UnknownName(_))
    ));
}
