//! End-to-end checks of the `lacs` binary: exit codes, JSON shapes, atomic output, determinism.

use std::path::Path;
mod common;
use common::{assert_exit, json, lacs};

#[test]
fn fig_4_1_eps_0_04_is_bounded_with_small_final_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = lacs(&[
        "run",
        "ch4-3d",
        "--input-delay",
        "0.04",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_exit(&o, 0, "");
    let v = json(&o);
    assert_eq!(v["status"], "completed");
    assert!(v["outcome"]["at_s"].is_null());
    let fe = v["metrics"]["final_error"].as_array().unwrap();
    assert_eq!(fe.len(), 3);
    for e in fe {
        assert!(e.as_f64().unwrap().abs() < 0.05, "final error {e}");
    }
    for f in [
        "trajectory.csv",
        "metrics.json",
        "outputs.svg",
        "controls.svg",
        "prediction_error.svg",
        "estimates.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let header = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert!(header.starts_with("t_s,"));
}

#[test]
fn fig_4_2_eps_0_08_diverges_with_exit_1_and_time_in_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = lacs(&[
        "run",
        "ch4-3d",
        "--input-delay",
        "0.08",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let v = json(&o);
    assert_eq!(v["status"], "diverged");
    let t = v["outcome"]["at_s"].as_f64().unwrap();
    let reason = v["outcome"]["reason"].as_str().unwrap();
    assert!(reason.starts_with("diverged at t = "), "{reason}");
    assert!(t > 0.0 && t < 20.0);
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(m["status"], "diverged");
    assert_eq!(m["metrics"]["diverged_at_s"].as_f64(), Some(t));
}

#[test]
fn every_chapter_4_preset_runs() {
    for p in ["ch4-3d", "ch4-unbounded", "ch4-finite"] {
        let dir = tempfile::tempdir().unwrap();
        let o = lacs(&[
            "run",
            p,
            "--json",
            "--out",
            dir.path().join("r").to_str().unwrap(),
        ]);
        assert_exit(&o, 0, p);
        assert_eq!(json(&o)["status"], "completed", "{p}");
    }
}

fn assert_bad_input(args: &[&str], needle: &str, out: &Path) {
    let o = lacs(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err}");
    assert!(!out.exists(), "output directory left behind for {args:?}");
}

#[test]
fn bad_scenarios_exit_2_with_line_and_key_and_leave_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never");
    let o = out.to_str().unwrap();
    let good = lacs(&["scenario", "show", "ch4-3d"]).stdout;
    let good = String::from_utf8(good).unwrap();
    let cases = [
        (
            "syntax.toml",
            good.replace("gamma = 1e5", "gamma = = 1e5"),
            "syntax.toml:",
        ),
        (
            "unknown.toml",
            good.replace("gamma = 1e5", "gamma = 1e5\ngamme = 1"),
            "gamme",
        ),
        (
            "dim.toml",
            good.replace("values = [1.0, 1.0, 1.0]", "values = [1.0]"),
            "reference.values",
        ),
        (
            "hurwitz.toml",
            good.replace("a_m = -2.0 ", "a_m = 2.0 "),
            "controller.a_m",
        ),
        (
            "delay.toml",
            good.replace("input_s = 0.04", "input_s = -0.04"),
            "delay.input_s",
        ),
    ];
    for (name, text, needle) in cases {
        assert_ne!(text, good, "{name}: replacement did not apply");
        let path = dir.path().join(name);
        std::fs::write(&path, &text).unwrap();
        assert_bad_input(&["run", path.to_str().unwrap(), "--out", o], needle, &out);
        let line_col = format!("{name}:");
        let e = String::from_utf8_lossy(&lacs(&["run", path.to_str().unwrap(), "--out", o]).stderr)
            .to_string();
        let after = e.split(&line_col).nth(1).expect("error names the file");
        assert!(
            after.chars().next().unwrap().is_ascii_digit(),
            "no line number: {e}"
        );
    }
    assert_bad_input(
        &["run", "ch4-3d", "--gamma", "-1", "--out", o],
        "controller.gamma",
        &out,
    );
    assert_bad_input(
        &["run", "no-such-preset", "--out", o],
        "no such preset",
        &out,
    );
}

#[test]
fn scenario_show_round_trips_through_run() {
    let dir = tempfile::tempdir().unwrap();
    for p in ["ch4-3d", "ch4-unbounded", "ch4-finite"] {
        let text = lacs(&["scenario", "show", p]).stdout;
        let path = dir.path().join(format!("{p}.toml"));
        std::fs::write(&path, &text).unwrap();
        let a = lacs(&[
            "run",
            path.to_str().unwrap(),
            "--json",
            "--out",
            dir.path().join("a").to_str().unwrap(),
        ]);
        let b = lacs(&[
            "run",
            p,
            "--json",
            "--out",
            dir.path().join("b").to_str().unwrap(),
        ]);
        assert_eq!(json(&a)["metrics"], json(&b)["metrics"], "{p}");
    }
    let list = String::from_utf8(lacs(&["scenarios"]).stdout).unwrap();
    for p in ["ch4-3d", "ch4-unbounded", "ch4-finite"] {
        assert!(list.contains(p));
    }
}

#[test]
fn same_scenario_and_seed_give_byte_identical_trajectories() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str| {
        let out = dir.path().join(name);
        let o = lacs(&[
            "run",
            "ch4-3d",
            "--set",
            "noise.amplitude=0.05",
            "--seed",
            "7",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_exit(&o, 0, "");
        std::fs::read(out.join("trajectory.csv")).unwrap()
    };
    let (a, b) = (run("a"), run("b"));
    assert_eq!(a, b);
    let out = dir.path().join("c");
    lacs(&[
        "run",
        "ch4-3d",
        "--set",
        "noise.amplitude=0.05",
        "--seed",
        "8",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ne!(
        a,
        std::fs::read(out.join("trajectory.csv")).unwrap(),
        "the seed has no effect"
    );
}

#[test]
fn reproduce_quick_writes_summary_and_index() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rep");
    let o = lacs(&[
        "reproduce",
        "--quick",
        "--only",
        "fig4",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_exit(&o, 0, "");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let claims = s["claims"].as_array().unwrap();
    assert!(claims.len() >= 4);
    for c in claims {
        for k in ["id", "study", "paper", "measured", "unit", "status", "note"] {
            assert!(c.get(k).is_some(), "claim without {k}: {c}");
        }
        assert!(["reproduced", "differs", "not-run"].contains(&c["status"].as_str().unwrap()));
    }
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    for c in claims {
        assert!(html.contains(c["id"].as_str().unwrap()));
    }
}

#[test]
fn model_inspect_prints_coordinates_mass_matrix_and_energies() {
    let o = lacs(&[
        "model",
        "inspect",
        "ship-arm",
        "--q",
        "0.1,0.2,0.3,0.4,0.5,0.6",
        "--qd",
        "0,0,0,0,0,0",
        "--json",
    ]);
    assert_exit(&o, 0, "");
    let v = json(&o);
    let coords: Vec<&str> = v["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    assert_eq!(coords, ["q1", "q2", "q3", "phi_b", "x_b", "z_b"]);
    let m = v["M"].as_array().unwrap();
    assert_eq!(m.len(), 6);
    for (i, row) in m.iter().enumerate() {
        let row = row.as_array().unwrap();
        assert_eq!(row.len(), 6);
        assert!(row[i].as_f64().unwrap() > 0.0);
        for (j, x) in row.iter().enumerate() {
            assert!(
                (x.as_f64().unwrap() - m[j][i].as_f64().unwrap()).abs() < 1e-9,
                "M not symmetric"
            );
        }
    }
    assert_eq!(v["h"].as_array().unwrap().len(), 6);
    assert_eq!(v["kinetic_energy"].as_f64(), Some(0.0));
    assert!(v["potential_energy"].is_number());
    for model in ["rover", "fixed-arm", "ship-4arms"] {
        let n = match model {
            "rover" => 6,
            "fixed-arm" => 3,
            _ => 15,
        };
        let q = vec!["0.1"; n].join(",");
        let o = lacs(&["model", "inspect", model, "--q", &q, "--json"]);
        assert_exit(&o, 0, model);
        assert_eq!(
            json(&o)["coordinates"].as_array().unwrap().len(),
            n,
            "{model}"
        );
    }
    let o = lacs(&["model", "inspect", "ship-arm", "--q", "0.1,0.2"]);
    assert_eq!(o.status.code(), Some(2));
}

/// `lacs delay critical --json` (Sec 2.5.5): the critical delay, and every simulation with its
/// verdict and cost.
#[test]
fn delay_critical_json_has_the_delay_and_every_run_with_its_cost() {
    let o = lacs(&[
        "delay",
        "critical",
        "ch4-3d",
        "--max-delay",
        "0.1",
        "--scan",
        "4",
        "--tol",
        "0.005",
        "--horizon",
        "2",
        "--bound",
        "100",
        "--json",
    ]);
    assert_exit(&o, 0, "");
    let v = json(&o);
    let d = v["critical_delay_s"].as_f64().unwrap();
    assert!(d > 0.0 && d < 0.1, "{d}");
    // both readings of Sec 2.5.5; ch4-3d's scan is monotone, so they agree and no pocket exists
    assert_eq!(v["largest_bounded_delay_s"], v["critical_delay_s"]);
    assert_eq!(v["bounded_pockets"], serde_json::json!([]));
    let runs = v["result"]["runs"].as_array().unwrap();
    assert_eq!(
        runs.len() as u64,
        v["result"]["simulations"].as_u64().unwrap()
    );
    let at_d = runs
        .iter()
        .find(|r| r["delay_s"].as_f64() == Some(d))
        .unwrap();
    assert_eq!(at_d["stable"], true);
    assert_eq!(at_d["outcome"], "completed");
    for r in runs {
        assert!(r["rhs_evaluations"].as_u64().unwrap() > 0);
        assert!(r["adaptation_loop_rad_s"].as_f64().unwrap() > 0.0);
    }
}

/// `lacs run --json` names the predictor–adaptation loop's frequency next to the step counts.
#[test]
fn run_json_reports_the_adaptation_loop_frequency() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = lacs(&[
        "run",
        "ch4-3d",
        "--horizon",
        "1",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_exit(&o, 0, "");
    let w = json(&o)["integrator"]["adaptation_loop_rad_s"]
        .as_f64()
        .unwrap();
    // Γ = 1e5, A_sp = −0.1√Γ I: ω ≥ √(Γ p) ‖r_t‖∞ with ‖r_t‖∞ ≥ ‖r0‖∞ = 1 (Fig 4.1)
    assert!(w > (1e5f64 / (0.2 * 1e5f64.sqrt())).sqrt() * 0.99, "{w}");
}
