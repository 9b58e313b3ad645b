//! Every preset keeps its behaviour: `lacs run <preset>` writes the same trajectory.csv (byte for
//! byte, by FNV-1a hash and length) and the same metrics and integrator step counts as recorded in
//! `data/preset_golden.json`. The single-robot presets run over their own horizons; the network
//! presets over their first 2 s (their full runs take minutes).
//!
//! The golden file was written from the outputs of the scenario reader and run path that preceded
//! the plant catalog; a change that moves a number here changes what a preset does. When network
//! runs took the single-robot metrics shape, their entries' `max_abs_u` (a list, one per control
//! input, `arm1_u1` … `arm4_u3`) and `final_time_s` were derived from the recorded trajectory.csv
//! (whose bytes the fingerprint pins): the largest |u| of each `arm_u` column, whose maximum is the
//! scalar recorded before, and the last sample time. When the column names took their units (`y1` →
//! `y1_rad`), every entry's fingerprint and length were rewritten with the data rows checked
//! byte-identical to the runs before; when the consensus and leader presets moved to k = 2π·20
//! rad/s (the reading under which they reach their horizon), their entries were recorded anew. When
//! the zero-pre-history consensus prediction joined the network metrics, its key was added to their
//! entries, every other value unchanged. When the ship arm's M(q) and h(q, q̇) moved to generated
//! straight-line code (same equations, other rounding), the three ship-arm entries were recorded
//! anew: ship-step's metrics moved by ≤ 4e-5 relative and ship-sine-delay-noise's by ≤ 3e-7 (its
//! divergence time by 6e-8 s); ship-sine's moved by up to 1.3e-3 (its tail error peak-to-peak by 1
//! %), less than a 1e-6 relative change of rtol moves them on the previous build (4 %: its Γ = 10⁶
//! adaptation amplifies rounding; `lacs-sim`'s `tests/generated_dynamics.rs` compares the two
//! dynamics on a loop that does not).

mod common;

use common::{assert_exit, json, lacs};
use serde_json::Value;

/// FNV-1a, 64 bit: a fingerprint of a file's bytes.
fn fnv1a64(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

#[test]
fn every_preset_reproduces_its_recorded_trajectory_and_metrics() {
    let golden: Vec<Value> =
        serde_json::from_str(include_str!("data/preset_golden.json")).expect("golden file");
    let dir = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    for g in &golden {
        let preset = g["preset"].as_str().unwrap();
        let out = dir.path().join(preset);
        let out_s = out.to_str().unwrap();
        let mut args = vec!["run", preset, "--json", "--out", out_s];
        let horizon;
        if let Some(h) = g["horizon_s"].as_f64() {
            horizon = format!("simulation.horizon_s={h}");
            args.extend(["--set", &horizon]);
        }
        let run = lacs(&args);
        let code = run.status.code().unwrap_or(-1);
        assert!(code == 0 || code == 1, "{preset}: exit {code}");
        let csv = std::fs::read(out.join("trajectory.csv")).unwrap();
        let metrics: Value =
            serde_json::from_slice(&std::fs::read(out.join("metrics.json")).unwrap()).unwrap();
        assert_eq!(
            json(&run)["outcome"],
            metrics["outcome"],
            "{preset}: --json and metrics.json disagree"
        );
        if fnv1a64(&csv) != g["trajectory_fnv1a64"] || csv.len() as u64 != g["trajectory_bytes"] {
            failures.push(format!("{preset}: trajectory.csv differs"));
        }
        if metrics["metrics"] != g["metrics"] {
            failures.push(format!("{preset}: metrics differ: {}", metrics["metrics"]));
        }
        for key in ["accepted_steps", "rejected_steps", "rhs_evaluations"] {
            if metrics["integrator"][key] != g[key] {
                failures.push(format!(
                    "{preset}: {key} {} (recorded {})",
                    metrics["integrator"][key], g[key]
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_exit(&lacs(&["scenarios"]), 0, "lacs scenarios");
}
