//! The scenario files of `examples/` run (short horizons), and their analyses answer.

mod common;

use common::{assert_exit, json, lacs};

const EXAMPLES: &[&str] = &[
    "cart-pole.toml",
    "ship-arm-lagrangian.toml",
    "ship-heavy-payload.toml",
    "ch4-3d-state-space.toml",
];

fn path(file: &str) -> String {
    format!("{}/../../examples/{file}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn every_example_scenario_runs() {
    let dir = tempfile::tempdir().unwrap();
    for file in EXAMPLES {
        let out = dir.path().join(file);
        let o = lacs(&[
            "run",
            &path(file),
            "--horizon",
            "1",
            "--json",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_exit(&o, 0, file);
        assert_eq!(json(&o)["status"], "completed", "{file}");
        assert!(out.join("trajectory.csv").is_file());
    }
}

#[test]
fn the_cart_pole_has_a_critical_delay_and_a_model_to_inspect() {
    let o = lacs(&[
        "delay",
        "critical",
        &path("cart-pole.toml"),
        "--max-delay",
        "0.3",
        "--scan",
        "6",
        "--horizon",
        "5",
        "--json",
    ]);
    assert_exit(&o, 0, "delay critical");
    let d = json(&o)["result"]["critical_delay_s"].as_f64().unwrap();
    assert!(d > 0.02 && d < 0.3, "critical delay {d}");
    let o = lacs(&[
        "model",
        "inspect",
        &path("cart-pole.toml"),
        "--q",
        "0,0.3",
        "--json",
    ]);
    assert_exit(&o, 0, "model inspect");
    let v = json(&o);
    assert_eq!(v["coordinates"], serde_json::json!(["x", "th"]));
    assert!((v["M"][0][0].as_f64().unwrap() - 1.3).abs() < 1e-12);
    for key in ["h", "kinetic_energy", "potential_energy"] {
        assert!(!v[key].is_null(), "{key}");
    }
}

#[test]
fn scenario_show_prints_the_sea_forcing_and_masses_of_the_ship() {
    let o = lacs(&["scenario", "show", "ship-sine"]);
    assert_exit(&o, 0, "scenario show");
    let text = String::from_utf8_lossy(&o.stdout);
    for key in [
        "[plant.ship]",
        "[plant.arm]",
        "sea_roll = ",
        "mass = 1e5",
        "m_e = 5.0",
    ] {
        assert!(text.contains(key), "{key} missing from:\n{text}");
    }
}
