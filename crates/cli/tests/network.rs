//! End-to-end checks of the network commands: `lacs graph info`, `lacs network conditions`,
//! `lacs run net-…` (JSON shape, artefacts, exit codes) and bad network scenarios.

use std::path::Path;
mod common;
use common::{assert_exit, json, lacs};

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Fig 7.1(a) is strongly connected and its Laplacian's left null vector is ∝ [1, 2, 3, 3]
/// (printed as [0.209 0.417 0.626 0.626]), normalised to unit 2-norm and positive.
#[test]
fn graph_info_fig7_1a_json_has_strong_connectivity_and_the_left_null_vector() {
    let o = lacs(&["graph", "info", "fig7-1a", "--json"]);
    assert_exit(&o, 0, "");
    let v = json(&o);
    assert_eq!(v["strongly_connected"], true);
    assert_eq!(v["balanced"], false);
    let l = floats(&v["left_null_vector"]);
    let norm = 23f64.sqrt();
    for (got, want) in l.iter().zip([1.0, 2.0, 3.0, 3.0]) {
        assert!((got - want / norm).abs() < 1e-9, "{l:?}");
    }
    let printed = [0.209, 0.417, 0.626, 0.626];
    for (got, want) in l.iter().zip(printed) {
        assert!((got - want).abs() < 5e-4, "{l:?}");
    }
}

/// A user graph file: a chain is not strongly connected (reported, not refused: `graph info`
/// only describes), has a spanning tree from node 1, and its text report says so.
#[test]
fn graph_info_reads_a_user_graph_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("chain.toml");
    std::fs::write(&p, "edges = [[1, 2], [2, 3]]\n").unwrap();
    let o = lacs(&["graph", "info", p.to_str().unwrap(), "--json"]);
    assert_exit(&o, 0, "");
    let v = json(&o);
    assert_eq!(v["strongly_connected"], false);
    assert_eq!(v["has_spanning_tree"], true);
    assert_eq!(v["roots"], serde_json::json!([1]));
    let t = lacs(&["graph", "info", p.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&t.stdout);
    assert!(text.contains("strongly connected  no"), "{text}");
}

/// `network conditions`: both Razumikhin thresholds and the LMI, each with holds and a margin
/// whose sign agrees with it; with perfect cancellation (6.18) the ring at a = 10 holds.
#[test]
fn network_conditions_report_holds_and_margins() {
    let o = lacs(&["network", "conditions", "net-sync", "--json"]);
    assert_exit(&o, 0, "");
    let v = json(&o);
    let c = &v["conditions"];
    for key in ["razumikhin_ideal", "razumikhin", "krasovskii"] {
        let holds = c[key]["holds"].as_bool().unwrap();
        let margin = c[key]["margin"].as_f64().unwrap();
        assert_eq!(holds, margin > 0.0, "{key}: {}", c[key]);
    }
    assert_eq!(c["razumikhin_ideal"]["holds"], true);
    assert_eq!(c["krasovskii"]["delay_s"], 1.0);
    // (6.80) at k = 20 rad/s on the Table 6.1 ring: b_1 just above the bound 1/‖A_m‖∞ = 0.05,
    // holding from k ≈ 20.8 rad/s, where the LMI does not: Remark 6.3's conflict.
    let k = &v["k_condition"];
    assert_eq!(k["equation"], "(6.80)");
    let (b1, bound) = (k["b1"].as_f64().unwrap(), k["bound"].as_f64().unwrap());
    assert_eq!(k["holds"].as_bool().unwrap(), b1 < bound, "{k}");
    assert!((bound - 0.05).abs() < 1e-6 && b1 > bound, "{k}");
    let r = &v["remark_6_3"];
    let k_min = r["k_min"].as_f64().unwrap();
    assert!(k_min > 20.0 && k_min < 22.0, "{r}");
    assert_eq!(r["conflict"], true);
    let verdict = v["verdict"].to_string();
    assert!(
        verdict.contains("(6.80) conflicts with (6.70)"),
        "{verdict}"
    );
    let t = lacs(&["network", "conditions", "net-consensus"]);
    let text = String::from_utf8_lossy(&t.stdout);
    assert!(text.contains("(6.55)") && text.contains("(6.67)"), "{text}");
    assert!(text.contains("condition on k (7.11): holds"), "{text}");
    assert!(!text.contains("Remark 6.3"), "{text}");
    let bad = lacs(&[
        "network",
        "conditions",
        "net-consensus",
        "--set",
        "conditions.r1=0.5",
    ]);
    assert_exit(&bad, 2, "conditions.r1");
}

/// `lacs run net-consensus --json` (short horizon): the single-robot JSON shape, one
/// predicted and one reached consensus value per joint in joint order 1…3, the prediction
/// α = lᵀq0 / lᵀ1 = [−0.4222, −0.1778, 0.3222] (Sec 7.4, printed in the order 3, 1, 2), and
/// the artefacts of a single-robot run.
#[test]
fn run_net_consensus_json_has_one_consensus_value_per_joint_and_writes_artefacts() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("nc");
    let o = lacs(&[
        "run",
        "net-consensus",
        "--horizon",
        "0.3",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_exit(&o, 0, "");
    let v = json(&o);
    assert_eq!(v["status"], "completed");
    assert!(v["outcome"]["at_s"].is_null());
    assert_eq!(v["network"]["mode"], "consensus");
    assert_eq!(v["network"]["graph"], "fig7-1a");
    assert_eq!(v["kind"], "network");
    assert_eq!(v["plant"], "ship-4arms");
    assert_eq!(v["delay"]["communication_s"], 1.0);
    assert_eq!(v["delay"]["max_link_s"], 1.0);
    assert_eq!(v["metrics"]["max_abs_u"].as_array().map(Vec::len), Some(12));
    assert_eq!(v["integrator"]["solver"], "auto");
    assert!(v.get("wall_time_s").is_none());
    let predicted = floats(&v["metrics"]["consensus_predicted"]);
    let reached = floats(&v["metrics"]["consensus_reached"]);
    assert_eq!((predicted.len(), reached.len()), (3, 3));
    for (p, want) in predicted.iter().zip([-0.4222, -0.1778, 0.3222]) {
        assert!((p - want).abs() < 1e-4, "{predicted:?}");
    }
    for f in [
        "trajectory.csv",
        "metrics.json",
        "joints.svg",
        "controls.svg",
        "tracking.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("t_s,q_d1_rad,q_d2_rad,q_d3_rad,arm1_q1_rad"),
        "{header}"
    );
    assert!(header.ends_with("arm4_u3_N_m"), "{header}");
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(written["metrics"], v["metrics"]);
}

/// A run that stops before its horizon (here a step cap of 20) exits 1 and still writes its
/// results; the status says it did not complete.
#[test]
fn a_network_run_stopped_early_exits_1_with_results() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("capped");
    let o = lacs(&[
        "run",
        "net-sync",
        "--set",
        "simulation.max_steps=20",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_exit(&o, 1, "");
    let v = json(&o);
    assert_eq!(v["status"], "step-budget-exhausted");
    assert_eq!(v["outcome"]["status"], "step-budget-exhausted");
    assert!(out.join("metrics.json").is_file());
}

const BAD_BASE: &str = r#"name = "bad"
mode = "leader"
[graph]
preset = "fig7-1b"
[delay]
communication_s = 1.0
[plant]
model = "test-arms"
[leader]
index = 4
[reference]
values = [1.0, 1.2, 1.5]
[simulation]
horizon_s = 0.2
"#;

fn assert_bad_input(text: &str, line: usize, key: &str) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bad.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("out");
    let o = lacs(&[
        "run",
        file.to_str().unwrap(),
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains(&format!("bad.toml:{line}:")),
        "line {line}: {err}"
    );
    assert!(err.contains(key), "key {key}: {err}");
    assert!(!Path::new(&out).exists(), "output directory left behind");
    assert!(o.stdout.is_empty());
}

/// The base file itself is valid (so the failures below come from the one changed line).
#[test]
fn the_bad_scenario_base_runs() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("ok.toml");
    std::fs::write(&file, BAD_BASE).unwrap();
    let out = dir.path().join("out");
    let o = lacs(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_exit(&o, 0, "");
}

/// Leader 5 of a 4-node graph: exit 2 naming line 10 and `leader.index`, nothing written.
#[test]
fn leader_out_of_range_exits_2_with_line_and_key() {
    assert_bad_input(
        &BAD_BASE.replace("index = 4", "index = 5"),
        10,
        "leader.index",
    );
}

/// A negative communication delay: exit 2 naming line 6 and `delay.communication_s`.
#[test]
fn negative_delay_exits_2_with_line_and_key() {
    assert_bad_input(
        &BAD_BASE.replace("communication_s = 1.0", "communication_s = -0.5"),
        6,
        "delay.communication_s",
    );
}

/// A negative per-edge delay: exit 2 naming the edge's line and key.
#[test]
fn negative_edge_delay_exits_2_with_line_and_key() {
    let text = BAD_BASE
        .replace("mode = \"leader\"", "mode = \"consensus\"")
        .replace(
            "preset = \"fig7-1b\"",
            "edges = [[1, 2], [2, 3], [3, 4],\n  { from = 4, to = 1, delay_s = -1.0 }]",
        );
    assert_bad_input(&text, 5, "graph.edges[3].delay_s");
}

/// Synchronisation on a chain (not strongly connected): exit 2 naming line 4 and
/// `graph.edges`.
#[test]
fn graph_not_strongly_connected_exits_2_with_line_and_key() {
    let text = BAD_BASE
        .replace("mode = \"leader\"", "mode = \"sync\"")
        .replace("preset = \"fig7-1b\"", "edges = [[1, 2], [2, 3], [3, 4]]");
    assert_bad_input(&text, 4, "graph.edges");
}

/// Flags a network run has no use for are bad input, not silently ignored.
#[test]
fn input_delay_flag_on_a_network_run_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = lacs(&[
        "run",
        "net-sync",
        "--input-delay",
        "0.1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--input-delay"));
    assert!(!out.exists());
}

/// Single-robot and network runs report in one schema: the same top-level keys (networks add
/// `network`), the same integrator block, `delay` keyed as each file's `[delay]` section, and
/// `max_abs_u` one entry per control input.
#[test]
fn single_robot_and_network_runs_share_one_json_schema() {
    let dir = tempfile::tempdir().unwrap();
    let run = |preset: &str| {
        let out = dir.path().join(preset);
        let o = lacs(&[
            "run",
            preset,
            "--horizon",
            "0.2",
            "--json",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_exit(&o, 0, preset);
        json(&o)
    };
    let keys = |v: &serde_json::Value| -> Vec<String> {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.retain(|k| k != "network");
        k
    };
    let (robot, net) = (run("ch4-3d"), run("net-sync"));
    assert_eq!(keys(&robot), keys(&net));
    assert_eq!(keys(&robot["integrator"]), keys(&net["integrator"]));
    assert_eq!(robot["kind"], "robot");
    assert_eq!(robot["delay"]["input_s"], 0.04);
    assert_eq!(robot["delay"]["predictor_s"], 0.0);
    assert_eq!(
        robot["metrics"]["max_abs_u"].as_array().map(Vec::len),
        Some(3)
    );
    assert_eq!(net["delay"]["communication_s"], 1.0);
    assert!(robot.get("network").is_none());
}
