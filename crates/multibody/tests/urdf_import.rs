//! URDF import: the sample arm (tests/data/arm3.urdf) equals the same arm built in code, alone
//! and mounted on the 3-DOF ship; rpy conventions; errors name the file.

mod common;

use common::{Rng, SHIP_ARM, add_ship, arm_model, rel_diff, ship_arm_model};
use lacs_multibody::{
    Data, Error, Model, ModelBuilder, Se3, bias_forces, crba, model_from_urdf_file,
    model_from_urdf_str, point_position,
};
use nalgebra::Vector3;

fn urdf_path() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/arm3.urdf")
}

fn assert_same_dynamics(a: &Model, b: &Model, seed: u64) {
    assert_eq!(a.coordinate_names(), b.coordinate_names());
    let n = a.nv();
    let (mut da, mut db) = (Data::new(a), Data::new(b));
    let mut rng = Rng::new(seed);
    for _ in 0..20 {
        let q = rng.vec(n, -3.0, 3.0);
        let qd = rng.vec(n, -2.0, 2.0);
        let ma = crba(a, &mut da, &q).unwrap().clone();
        let mb = crba(b, &mut db, &q).unwrap().clone();
        let e = rel_diff(ma.as_slice(), mb.as_slice());
        assert!(e <= 1e-12, "M differs by {e}");
        let ha = bias_forces(a, &mut da, &q, &qd).unwrap().to_vec();
        let hb = bias_forces(b, &mut db, &q, &qd).unwrap().to_vec();
        let e = rel_diff(&ha, &hb);
        assert!(e <= 1e-12, "h differs by {e}");
    }
}

#[test]
fn urdf_arm_equals_arm_built_in_code() {
    let urdf = model_from_urdf_file(urdf_path()).unwrap();
    assert_eq!(urdf.coordinate_names(), ["q3", "q1", "q2"]);
    assert!((urdf.total_mass() - 15.0).abs() < 1e-15);
    assert_same_dynamics(&urdf, &arm_model(&SHIP_ARM), 31);
}

#[test]
fn urdf_arm_mounted_on_ship_equals_ship_arm_built_in_code() {
    let arm = model_from_urdf_file(urdf_path()).unwrap();
    let mut b = ModelBuilder::new();
    let ship = add_ship(&mut b, &SHIP_ARM);
    let map = b
        .attach(
            ship,
            Se3::translation(Vector3::new(SHIP_ARM.d_a, 0.0, 0.0)),
            &arm,
            "",
        )
        .unwrap();
    assert_eq!(map.len(), arm.num_bodies());
    let mounted = b.build();
    assert_eq!(
        mounted.coordinate_names(),
        ["x_b", "z_b", "phi_b", "q3", "q1", "q2"]
    );
    assert_same_dynamics(&mounted, &ship_arm_model(&SHIP_ARM), 32);
}

#[test]
fn two_arms_on_one_body_need_and_get_prefixes() {
    let arm = model_from_urdf_file(urdf_path()).unwrap();
    let mut b = ModelBuilder::new();
    let ship = add_ship(&mut b, &SHIP_ARM);
    b.attach(
        ship,
        Se3::translation(Vector3::new(-3.0, 0.0, 0.0)),
        &arm,
        "arm1/",
    )
    .unwrap();
    let dup = b.attach(
        ship,
        Se3::translation(Vector3::new(5.0, 0.0, 0.0)),
        &arm,
        "arm1/",
    );
    assert!(matches!(dup, Err(Error::DuplicateName(_))));
    let mut b = ModelBuilder::new();
    let ship = add_ship(&mut b, &SHIP_ARM);
    for (k, d) in [(1, -3.0), (2, 5.0)] {
        b.attach(
            ship,
            Se3::translation(Vector3::new(d, 0.0, 0.0)),
            &arm,
            &format!("arm{k}/"),
        )
        .unwrap();
    }
    let m = b.build();
    assert_eq!(m.nv(), 9);
    assert_eq!(m.coordinate_index("arm2/q1").unwrap(), 7);
}

#[test]
fn joint_origin_rpy_follows_urdf_convention() {
    // Yaw π/2 at the joint origin maps the child's x axis onto the parent's y axis; roll π/2
    // after it (R = Rz Ry Rx) maps the child's y axis onto the parent's z axis.
    let text = r#"<robot name="r">
        <link name="a"/>
        <link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
        <joint name="j" type="prismatic">
          <parent link="a"/><child link="b"/>
          <origin xyz="1 2 3" rpy="1.5707963267948966 0 1.5707963267948966"/>
          <axis xyz="1 0 0"/>
          <limit lower="-1" upper="1" effort="1" velocity="1"/>
        </joint></robot>"#;
    let m = model_from_urdf_str(text, "inline.urdf").unwrap();
    let mut d = Data::new(&m);
    let b = m.body_id("b").unwrap();
    let px = point_position(&m, &mut d, &[0.5], b, &Vector3::zeros()).unwrap();
    // q = 0.5 along the child's x axis = parent y.
    assert!((px - Vector3::new(1.0, 2.5, 3.0)).norm() < 1e-15, "{px}");
    let py = point_position(&m, &mut d, &[0.0], b, &Vector3::y()).unwrap();
    assert!((py - Vector3::new(1.0, 2.0, 4.0)).norm() < 1e-15, "{py}");
}

#[test]
fn urdf_errors_name_the_file() {
    let missing = model_from_urdf_file("/nonexistent/robot.urdf").unwrap_err();
    assert!(
        missing.to_string().contains("/nonexistent/robot.urdf"),
        "{missing}"
    );
    let bad = model_from_urdf_str("<robot name='r'><link", "broken.urdf").unwrap_err();
    assert!(matches!(bad, Error::Urdf { .. }));
    assert!(bad.to_string().starts_with("broken.urdf: "), "{bad}");
    let floating = r#"<robot name="r"><link name="a"/><link name="b"/>
        <joint name="f" type="floating"><parent link="a"/><child link="b"/></joint></robot>"#;
    let e = model_from_urdf_str(floating, "floating.urdf").unwrap_err();
    let s = e.to_string();
    assert!(
        s.starts_with("floating.urdf: ") && s.contains("unsupported"),
        "{s}"
    );
    let two_roots = r#"<robot name="r"><link name="a"/><link name="b"/></robot>"#;
    let e = model_from_urdf_str(two_roots, "roots.urdf").unwrap_err();
    assert!(e.to_string().contains("exactly one root"), "{e}");
}
