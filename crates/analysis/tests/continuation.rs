//! Continued critical-delay searches (Sec 2.5.5): [`critical_delay_near`] brackets the edge from a
//! neighbour's value instead of scanning, and a sweep with continuation runs each chain of points
//! along the last parameter that way. Both are checked against the scanning search on the
//! `ch4-3d` preset (4.102), whose scans are monotone at these gains, over a 5 s horizon.

use lacs_analysis::critical_delay::{
    CriticalDelayOptions, SEARCH_MAX_STEPS, critical_delay, critical_delay_near,
};
use lacs_analysis::sweep::{
    Metric, MetricSpec, Param, RESULTS_CSV, RESULTS_JSON, RunOptions, Shard, Sweep, merge,
};
use std::path::Path;

fn opts() -> CriticalDelayOptions {
    CriticalDelayOptions {
        d_max: 0.2,
        scan_intervals: 10,
        tol: 1e-3,
        bound: 10.0,
        horizon: 5.0,
        max_steps: SEARCH_MAX_STEPS,
    }
}

fn point(gamma: f64, k: f64) -> lacs_scenario::Scenario {
    lacs_scenario::load(
        "ch4-3d",
        &[
            format!("controller.gamma={gamma:?}"),
            format!("controller.bandwidth_rad_s={k:?}"),
        ],
    )
    .unwrap()
}

#[test]
fn a_continued_search_finds_the_scanned_edge_from_guesses_on_either_side() {
    let o = opts();
    for (gamma, k) in [(1e3, 10.0), (1e4, 20.0)] {
        let sc = point(gamma, k);
        let cold = critical_delay(&sc, &o).unwrap();
        assert!(!cold.non_monotone, "the premise: a monotone scan");
        assert!(cold.critical_delay_s > 0.005 && cold.critical_delay_s < 0.15);
        assert_eq!(cold.continued_from_s, None);
        let d = cold.critical_delay_s;
        for guess in [0.0, d - 0.02, d - 0.002, d, d + 0.004, d + 0.05, 0.2, 1.0] {
            let warm = critical_delay_near(&sc, &o, guess).unwrap();
            let hi = warm
                .first_unstable_s
                .expect("an unbounded delay below d_max");
            assert!(
                (warm.critical_delay_s - d).abs() <= o.tol,
                "Γ = {gamma}, k = {k}, guess {guess}: {} against the scan's {d}",
                warm.critical_delay_s
            );
            assert!(hi > warm.critical_delay_s && hi - warm.critical_delay_s <= o.tol);
            // the bracket's ends were simulated with those verdicts
            let verdict = |x: f64| warm.runs.iter().find(|r| r.delay_s == x).map(|r| r.stable);
            assert_eq!(verdict(warm.critical_delay_s), Some(true));
            assert_eq!(verdict(hi), Some(false));
            assert_eq!(warm.continued_from_s, Some(guess));
            assert!(warm.scan.is_empty() && warm.bounded_pockets.is_empty());
            assert_eq!(warm.largest_bounded_delay_s, warm.critical_delay_s);
            assert_eq!(warm.simulations, warm.runs.len());
        }
        // from the edge itself: the guess, one step up, one bisection
        let near = critical_delay_near(&sc, &o, d).unwrap();
        assert!(
            near.simulations <= 4 && near.simulations * 3 < cold.simulations,
            "{} simulations continued, {} scanned",
            near.simulations,
            cold.simulations
        );
    }
}

#[test]
fn a_continued_search_reports_the_ends_of_the_range() {
    let o = CriticalDelayOptions {
        d_max: 0.004,
        ..opts()
    };
    // bounded on all of [0, 0.004]: the top of the range, as the scan reports it
    let sc = point(1e3, 10.0);
    let warm = critical_delay_near(&sc, &o, 0.001).unwrap();
    assert_eq!(
        (warm.critical_delay_s, warm.first_unstable_s),
        (0.004, None)
    );
    assert_eq!(critical_delay(&sc, &o).unwrap().critical_delay_s, 0.004);
    assert!(critical_delay_near(&sc, &o, f64::NAN).is_err());
}

fn sweep(continuation: bool) -> Sweep {
    let params = ["bandwidth=10,20", "gamma=1e3..1e5:log:4"]
        .iter()
        .map(|p| Param::parse(p).unwrap())
        .collect();
    let metric = MetricSpec::new(&[Metric::CriticalDelay], opts(), None)
        .unwrap()
        .with_continuation(continuation)
        .unwrap();
    Sweep::new("ch4-3d", &[], params, metric).unwrap()
}

fn rows(dir: &Path) -> Vec<serde_json::Value> {
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join(RESULTS_JSON)).unwrap()).unwrap();
    v["rows"].as_array().unwrap().clone()
}

fn results(dir: &Path) -> (Vec<u8>, Vec<u8>) {
    (
        std::fs::read(dir.join(RESULTS_CSV)).unwrap(),
        std::fs::read(dir.join(RESULTS_JSON)).unwrap(),
    )
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn a_continuation_sweep_agrees_with_the_scanning_sweep_at_a_fraction_of_the_simulations() {
    let tmp = tempfile::tempdir().unwrap();
    let (cold_dir, warm_dir) = (tmp.path().join("cold"), tmp.path().join("warm"));
    let cold = sweep(false).run(&cold_dir, &RunOptions::default(), &|_| {});
    let warm = sweep(true).run(&warm_dir, &RunOptions::default(), &|_| {});
    let (cold, warm) = (cold.unwrap(), warm.unwrap());
    assert!(cold.complete && warm.complete);
    assert!(
        warm.simulations < cold.simulations,
        "{} simulations with continuation, {} without",
        warm.simulations,
        cold.simulations
    );
    let (cold_rows, warm_rows) = (rows(&cold_dir), rows(&warm_dir));
    assert_eq!(cold_rows.len(), 8);
    for (i, (c, w)) in cold_rows.iter().zip(&warm_rows).enumerate() {
        let (dc, dw) = (
            c["critical_delay_s"].as_f64().unwrap(),
            w["critical_delay_s"].as_f64().unwrap(),
        );
        assert!(
            (dc - dw).abs() <= opts().tol,
            "point {i}: {dw} against {dc}"
        );
        if i % 4 == 0 {
            // a chain's first point scans: the same row as without continuation
            assert_eq!(c, w, "point {i}");
        } else {
            assert!(w["largest_bounded_delay_s"].is_null() && w["non_monotone"].is_null());
            assert!(w["simulations"].as_u64() < c["simulations"].as_u64());
        }
    }
}

#[test]
fn continuation_results_do_not_depend_on_threads_shards_or_interruption() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = |n: &str| tmp.path().join(n);
    let sw = sweep(true);
    in_pool(1, || sw.run(&dir("t1"), &RunOptions::default(), &|_| {})).unwrap();
    in_pool(2, || sw.run(&dir("t2"), &RunOptions::default(), &|_| {})).unwrap();
    assert_eq!(results(&dir("t1")), results(&dir("t2")));
    // a shard holds whole chains: shard 0/2 is the k = 10 chain, points 0–3
    let spec = sw.spec();
    let s0 = Shard { index: 0, count: 2 };
    assert_eq!(
        (0..8).filter(|&i| spec.in_shard(s0, i)).collect::<Vec<_>>(),
        [0, 1, 2, 3]
    );
    for i in 0..2 {
        let shard = Shard { index: i, count: 2 };
        let r = sw
            .run(
                &dir(&format!("s{i}")),
                &RunOptions {
                    shard,
                    ..Default::default()
                },
                &|_| {},
            )
            .unwrap();
        assert_eq!(r.computed, 4);
    }
    merge(&dir("merged"), &[dir("s0"), dir("s1")]).unwrap();
    assert_eq!(results(&dir("merged")), results(&dir("t1")));
    // stopped after 3 points, then resumed: the chains continue from the stored points
    let first = sw
        .run(
            &dir("r"),
            &RunOptions {
                max_points: Some(3),
                ..Default::default()
            },
            &|_| {},
        )
        .unwrap();
    assert!(!first.complete && first.computed == 3);
    let rest = sw
        .run(
            &dir("r"),
            &RunOptions {
                resume: true,
                ..Default::default()
            },
            &|_| {},
        )
        .unwrap();
    assert!(rest.complete && rest.computed == 5);
    assert_eq!(results(&dir("r")), results(&dir("t1")));
}

#[test]
fn continuation_needs_the_critical_delay_metric_and_stays_out_of_old_specs() {
    let e = MetricSpec::new(&[Metric::Rmsd], opts(), None)
        .unwrap()
        .with_continuation(true)
        .unwrap_err();
    assert!(e.to_string().contains("critical-delay"), "{e}");
    let off = serde_json::to_string(sweep(false).spec()).unwrap();
    assert!(!off.contains("continuation"), "{off}");
    let on = serde_json::to_string(sweep(true).spec()).unwrap();
    assert!(on.contains("\"continuation\":true"), "{on}");
}

/// A delay shorter than the integrator's step: a step whose delayed-argument iteration blows up
/// is rejected and halved. It used to end the run as "the state became NaN or infinite" at
/// t ≈ 1.58 s for delays of 0.5–2 ms here, an unbounded pocket inside the bounded range that the
/// continued search from 0 found and the scan's 20 ms grid stepped over.
#[test]
fn delays_shorter_than_the_step_do_not_end_the_run_as_non_finite() {
    for d in [5e-4, 1e-3, 2e-3] {
        let run = lacs_analysis::critical_delay::delay_run(&point(1e3, 10.0), d, &opts()).unwrap();
        assert!(
            run.stable,
            "d = {d}: {} at {} s",
            run.outcome, run.ended_at_s
        );
        assert!(run.rejected_steps > 0);
    }
}
