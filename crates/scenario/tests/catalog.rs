//! The plant catalog: every built-in plant's parameters are in the scenario file, `lacs scenario
//! show` writes them all out, and keys are validated per model.

use lacs_scenario::catalog::{self, CATALOG};
use lacs_scenario::presets::PRESETS;
use lacs_scenario::{load, parse, show};

#[test]
fn shown_presets_read_back_to_the_same_scenario() {
    for p in PRESETS {
        let shown = show(p.name).unwrap();
        let back = parse(&format!("shown:{}", p.name), &shown)
            .unwrap_or_else(|e| panic!("{}: {e}\n{shown}", p.name));
        assert_eq!(back, load(p.name, &[]).unwrap(), "{}", p.name);
        // everything the plant has is written out
        for param in back.plant.parameters() {
            let last = param.key.rsplit('.').next().unwrap();
            assert!(
                shown.contains(&format!("{last} = ")),
                "{}: {}",
                p.name,
                param.key
            );
        }
    }
}

#[test]
fn a_parameter_changed_in_the_file_reaches_the_plant() {
    let base = load("ship-sine", &[]).unwrap();
    let heavy = load("ship-sine", &["plant.arm.m_e=9.0".into()]).unwrap();
    assert_ne!(base.plant, heavy.plant);
    let m_e = |sc: &lacs_scenario::Scenario| {
        sc.plant
            .parameters()
            .into_iter()
            .find(|p| p.key == "arm.m_e")
            .map(|p| p.value.to_toml())
    };
    assert_eq!(m_e(&heavy).as_deref(), Some("9.0"));
    // the payload is in the inertia the plant reports
    let q = [0.5, 0.5, 0.5, 0.0, 0.0, 0.0];
    let m = |sc: &lacs_scenario::Scenario| {
        sc.plant.build().unwrap().inspect(&q, &[0.0; 6]).unwrap().m[0][0]
    };
    assert!(m(&heavy) > m(&base) + 0.1, "{} vs {}", m(&heavy), m(&base));
}

#[test]
fn keys_of_another_model_are_refused_with_the_models_that_take_them() {
    let e = load("fixed-arm", &["plant.ship.mass=1e5".into()]).unwrap_err();
    assert_eq!(e.key, "plant.ship");
    assert!(e.message.contains("ship-arm"), "{}", e.message);
    assert!(e.line > 0);
}

#[test]
fn parameter_values_are_checked_where_they_are_written() {
    let e = load("ship-sine", &["plant.ship.mass=-1".into()]).unwrap_err();
    assert_eq!(e.key, "plant.ship.mass");
    assert!(e.message.contains("> 0"), "{}", e.message);
    let e = load("rover", &["plant.rover.inertia=[1.0, 2.0]".into()]).unwrap_err();
    assert_eq!(e.key, "plant.rover.inertia");
    let e = load("ship-sine", &["plant.ship.massive=1".into()]).unwrap_err();
    assert_eq!(e.key, "plant.ship.massive");
    assert!(e.message.contains("roll_inertia"), "{}", e.message);
}

#[test]
fn every_model_with_defaults_builds_and_inspects_or_says_why_not() {
    for e in CATALOG {
        match catalog::plant_of(e.model) {
            Ok(spec) => {
                let plant = spec.build().unwrap();
                assert_eq!(spec.model(), e.model);
                assert!(plant.state_dim() > 0);
            }
            // a URDF arm needs its file, an equation plant its equations
            Err(err) => assert!(
                ["urdf", "lagrangian", "state-space"].contains(&e.model)
                    && (err.message.contains("urdf") || err.message.contains("missing field")),
                "{}: {}",
                e.model,
                err.message
            ),
        }
    }
}

#[test]
fn the_docs_list_the_catalog() {
    let docs = include_str!("../../../docs/scenario.md");
    let generated = catalog::markdown();
    assert!(
        docs.contains(&generated),
        "docs/scenario.md is out of date: paste the output of `lacs model list --markdown` between its catalog markers"
    );
}

#[test]
fn each_controller_reads_its_own_table() {
    let pd = load(
        "ship-sine",
        &[
            "controller.kind=\"pd\"".into(),
            "controller.pd.kp=[60.0, 40.0, 30.0]".into(),
            "controller.pd.kd=20.0".into(),
        ],
    )
    .unwrap();
    match &pd.controller.kind {
        lacs_scenario::ControllerKind::Baseline(b) => {
            assert_eq!(b.kp, [60.0, 40.0, 30.0]);
            assert_eq!(b.kd, [20.0; 3]);
        }
        other => panic!("{other:?}"),
    }
    // computed torque defaults its gains from A_m = −diag(30, 20, 15) and λ = 2
    let ct = load("ship-sine", &["controller.kind=\"computed-torque\"".into()]).unwrap();
    match &ct.controller.kind {
        lacs_scenario::ControllerKind::Baseline(b) => {
            assert_eq!(b.kp, [60.0, 40.0, 30.0]);
            assert_eq!(b.kd, [32.0, 22.0, 17.0]);
        }
        other => panic!("{other:?}"),
    }
    // the PD baseline without its gains, a table of another controller, an unknown kind
    let e = load("ship-sine", &["controller.kind=\"pd\"".into()]).unwrap_err();
    assert_eq!(e.key, "controller.pd.kp");
    let e = load("ship-sine", &["controller.pd.kp=1.0".into()]).unwrap_err();
    assert_eq!(e.key, "controller.pd");
    assert!(e.message.contains("kind = \"pd\""), "{}", e.message);
    let e = load("ship-sine", &["controller.kind=\"lqr\"".into()]).unwrap_err();
    assert!(e.message.contains("computed-torque"), "{}", e.message);
    let e = load(
        "ship-sine",
        &[
            "controller.kind=\"pd\"".into(),
            "controller.pd.kp=1.0".into(),
            "controller.pd.kd=1.0".into(),
            "controller.pd.ki=1.0".into(),
        ],
    )
    .unwrap_err();
    assert_eq!(e.key, "controller.pd.ki");
    // a baseline needs a robot plant
    let e = load("ch4-3d", &["controller.kind=\"computed-torque\"".into()]).unwrap_err();
    assert_eq!(e.key, "controller.kind");
}

#[test]
fn a_controller_built_in_code_closes_the_loop_like_its_catalog_twin() {
    // the PD baseline plugged in as a custom controller gives the run of `kind = "pd"`
    let set = [
        "controller.kind=\"pd\"".to_string(),
        "controller.pd.kp=400.0".into(),
        "controller.pd.kd=40.0".into(),
        "simulation.horizon_s=2.0".into(),
    ];
    let pd = load("ship-sine", &set).unwrap();
    let lacs_scenario::ControllerKind::Baseline(baseline) = pd.controller.kind.clone() else {
        panic!("pd is a baseline");
    };
    let mut custom = pd.clone();
    custom.controller.kind = lacs_scenario::ControllerKind::Custom(
        lacs_scenario::CustomController::new("my-pd", move || baseline.controller()),
    );
    let run = |sc: &lacs_scenario::Scenario| {
        lacs_sim::simulate(&mut sc.build_loop().unwrap(), &sc.simulation)
    };
    let (a, b) = (run(&pd), run(&custom));
    assert!(a.outcome.is_completed(), "{}", a.outcome);
    assert_eq!(a.trajectory, b.trajectory);
    assert_ne!(pd, custom, "a custom controller is not the catalog's");
}

#[test]
fn link_radii_set_the_inertia_and_follow_a_changed_length() {
    let radius = |sc: &lacs_scenario::Scenario, key: &str| {
        sc.plant
            .parameters()
            .into_iter()
            .find(|p| p.key == key)
            .map(|p| p.value.to_toml())
            .unwrap()
    };
    let base = load("ship-sine", &[]).unwrap();
    assert_eq!(radius(&base, "arm.r1"), "0.05");
    // a longer link keeps the paper's proportion unless its radius is given
    let long = load("ship-sine", &["plant.arm.l1=0.5".into()]).unwrap();
    assert_eq!(radius(&long, "arm.r1"), "0.1");
    let thick = load("ship-sine", &["plant.arm.r2=0.1".into()]).unwrap();
    assert_eq!(radius(&thick, "arm.r2"), "0.1");
    // a thicker link 2 has more inertia about its own axis (q3 turns it about its length
    // when q1 = q2 = 0): M[2][2] grows by m2 (r'² − r²)/2
    let q = [0.0; 6];
    let m22 = |sc: &lacs_scenario::Scenario| {
        sc.plant.build().unwrap().inspect(&q, &[0.0; 6]).unwrap().m[2][2]
    };
    let expected = 4.0 * (0.1f64.powi(2) - 0.04f64.powi(2)) / 2.0;
    assert!(((m22(&thick) - m22(&base)) - expected).abs() < 1e-12);
    let e = load("fixed-arm", &["plant.arm.r3=-0.1".into()]).unwrap_err();
    assert_eq!(e.key, "plant.arm.r3");
}
