//! A streamed run (`lacs run --out DIR`, [`lacs_reproduce::streamed::write_run`]) writes the very
//! bytes of the in-memory run's files: trajectory.csv, trajectory.mat, metrics.json and every
//! figure, on runs that complete, that diverge, that stop early, whose figures are thinned and
//! whose reference is constant (overshoot and settling time).

use std::collections::BTreeMap;
use std::path::Path;

use lacs_report::output::OutputDir;
use lacs_report::render_svg;
use lacs_reproduce::artifacts::{run_figures, trajectory_csv, trajectory_mat};
use lacs_reproduce::streamed::write_run;

/// The files of `dir` by name (the marker aside).
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.file_name() != ".lacs-output")
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

/// The files an in-memory run of `sc` writes (what `lacs run` wrote before streaming).
fn in_memory(sc: &lacs_scenario::Scenario, mat: bool) -> BTreeMap<String, Vec<u8>> {
    let record = lacs_analysis::run(sc).unwrap();
    let mut out = BTreeMap::new();
    out.insert(
        "trajectory.csv".to_string(),
        trajectory_csv(&record, sc).unwrap().into_bytes(),
    );
    if mat {
        out.insert(
            "trajectory.mat".to_string(),
            trajectory_mat(&record, sc).unwrap(),
        );
    }
    out.insert(
        "metrics.json".to_string(),
        serde_json::to_string_pretty(&record.summary_json(sc))
            .unwrap()
            .into_bytes(),
    );
    for (name, fig) in run_figures(sc, &record.result) {
        out.insert(name, render_svg(&fig).unwrap().into_bytes());
    }
    out
}

/// Streams `preset` with `set` into a fresh directory and compares every file with the
/// in-memory run's; returns the status and the number of rows.
fn same_files(preset: &str, set: &[&str], mat: bool) -> (&'static str, usize) {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let sc = lacs_scenario::load(preset, &set).unwrap();
    let root = tempfile::tempdir().unwrap();
    let target = root.path().join("run");
    let dir = OutputDir::create(&target).unwrap();
    let streamed = write_run(&sc, &dir, mat).unwrap();
    dir.commit().unwrap();
    let written = files(&target);
    let expected = in_memory(&sc, mat);
    assert_eq!(
        written.keys().collect::<Vec<_>>(),
        expected.keys().collect::<Vec<_>>(),
        "{preset}: the same files"
    );
    for (name, bytes) in &expected {
        assert!(
            written[name] == *bytes,
            "{preset} {set:?}: {name} differs ({} bytes streamed, {} in memory)",
            written[name].len(),
            bytes.len()
        );
    }
    (streamed.record.outcome.status(), streamed.record.rows)
}

/// 5001 rows: above the 4000 points where figures are thinned.
#[test]
fn ch4_3d_with_thinned_figures_and_mat() {
    let (status, rows) = same_files("ch4-3d", &["simulation.horizon_s=25"], true);
    assert_eq!((status, rows), ("completed", 5001));
}

#[test]
fn ship_sine() {
    let (status, rows) = same_files("ship-sine", &["simulation.horizon_s=2"], false);
    assert_eq!((status, rows), ("completed", 401));
}

/// The preset diverges at t = 0.26 s: rows up to the divergence, its time in the metrics.
#[test]
fn ship_sine_delay_noise_diverges() {
    let (status, _) = same_files("ship-sine-delay-noise", &[], true);
    assert_eq!(status, "diverged");
}

/// A constant reference: overshoot and settling time come from the running accumulators.
#[test]
fn ship_step_constant_reference() {
    let (status, _) = same_files("ship-step", &["simulation.horizon_s=3"], false);
    assert_eq!(status, "completed");
}

/// A run stopped by its step budget ends between output times.
#[test]
fn fixed_arm_step_budget() {
    let (status, _) = same_files(
        "fixed-arm",
        &["simulation.horizon_s=5", "simulation.max_steps=300"],
        false,
    );
    assert_eq!(status, "step-budget-exhausted");
}

/// A baseline controller (computed torque, PD): no predictor, no estimates, fewer figures.
#[test]
fn pd_baseline() {
    let (status, _) = same_files(
        "ship-sine",
        &[
            "simulation.horizon_s=2",
            "controller.kind=pd",
            "controller.pd.kp=[60,40,30]",
            "controller.pd.kd=[30,20,15]",
        ],
        false,
    );
    assert_eq!(status, "completed");
    let (status, _) = same_files(
        "ship-step",
        &["simulation.horizon_s=1", "controller.kind=computed-torque"],
        false,
    );
    assert_eq!(status, "completed");
}

/// The streamed run leaves no spill file behind, and its marker lists what it wrote.
#[test]
fn no_spill_files_remain() {
    let sc = lacs_scenario::load("ch4-3d", &["simulation.horizon_s=1".to_string()]).unwrap();
    let root = tempfile::tempdir().unwrap();
    let target = root.path().join("run");
    let dir = OutputDir::create(&target).unwrap();
    write_run(&sc, &dir, true).unwrap();
    dir.commit().unwrap();
    let mut names: Vec<String> = std::fs::read_dir(&target)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert!(!names.iter().any(|n| n.contains("column")), "{names:?}");
    let marker = std::fs::read_to_string(target.join(".lacs-output")).unwrap();
    assert!(
        marker.contains("trajectory.mat") && !marker.contains("mat-columns"),
        "{marker}"
    );
}
