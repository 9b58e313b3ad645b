//! Parameter sweeps: grid order, byte-identical results whatever the thread count, interruption and
//! resume, sharding and merge, refusal of mismatched specs, and clear errors for bad specs. The
//! sweeps are tiny (2–6 points of the `ch4-3d` preset (4.102) over a 2 s horizon).

use lacs_analysis::critical_delay::{CriticalDelayOptions, SEARCH_MAX_STEPS, critical_delay};
use lacs_analysis::sweep::{
    Cell, HEADER_FILE, Metric, MetricSpec, POINTS_FILE, Param, Progress, RESULTS_CSV, RESULTS_JSON,
    RunOptions, Shard, Sweep, SweepError, merge,
};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

const RUN_METRICS: &[Metric] = &[
    Metric::Rmsd,
    Metric::MaxOvershoot,
    Metric::MaxSettling,
    Metric::FinalError,
    Metric::MaxU,
    Metric::DivergedAt,
];

/// Critical-delay options small enough for tests: [0, 0.1] in 2 intervals, 2 s horizon.
fn cd_options() -> CriticalDelayOptions {
    CriticalDelayOptions {
        d_max: 0.1,
        scan_intervals: 2,
        tol: 1e-2,
        bound: 100.0,
        horizon: 2.0,
        max_steps: SEARCH_MAX_STEPS,
    }
}

fn sweep(params: &[&str], metrics: &[Metric]) -> Sweep {
    let params = params.iter().map(|p| Param::parse(p).unwrap()).collect();
    let metric = MetricSpec::new(metrics, cd_options(), Some(2.0)).unwrap();
    Sweep::new("ch4-3d", &[], params, metric).unwrap()
}

/// The 6-point run-metric sweep used by several tests: 3 gains × 2 bandwidths.
fn six_points() -> Sweep {
    sweep(&["gamma=1e3..1e5:log:3", "bandwidth=10,20"], RUN_METRICS)
}

fn run(sw: &Sweep, dir: &Path, options: &RunOptions<'_>) -> lacs_analysis::SweepReport {
    sw.run(dir, options, &|_| {}).unwrap()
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
fn grid_is_the_cartesian_product_with_the_first_parameter_slowest() {
    let sw = six_points();
    let spec = sw.spec();
    assert_eq!(spec.point_count(), 6);
    let expect = [
        ["controller.gamma=1000.0", "controller.bandwidth_rad_s=10"],
        ["controller.gamma=1000.0", "controller.bandwidth_rad_s=20"],
        ["controller.gamma=10000.0", "controller.bandwidth_rad_s=10"],
        ["controller.gamma=10000.0", "controller.bandwidth_rad_s=20"],
        ["controller.gamma=100000.0", "controller.bandwidth_rad_s=10"],
        ["controller.gamma=100000.0", "controller.bandwidth_rad_s=20"],
    ];
    for (i, e) in expect.iter().enumerate() {
        assert_eq!(spec.point_overrides(i), e, "point {i}");
    }
    // each point is the scenario with its overrides applied
    let sc = sw.point_scenario(3).unwrap();
    assert_eq!(sc.controller.gamma, 1e4);
    assert_eq!(
        sc.controller.filter,
        lacs_scenario::FilterSpec::FirstOrder { bandwidth: 20.0 }
    );
    assert_eq!(
        spec.columns(),
        [
            "index",
            "controller.gamma",
            "controller.bandwidth_rad_s",
            "status",
            "rmsd_pct",
            "max_overshoot_pct",
            "max_settling_time_s",
            "max_abs_final_error",
            "max_abs_u",
            "diverged_at_s"
        ]
    );
}

#[test]
fn one_and_two_threads_give_byte_identical_results_and_match_critical_delay() {
    // 2 points, critical delay (Sec 2.5.5) and run metrics together
    let sw = sweep(
        &["bandwidth=10,20"],
        &[
            Metric::CriticalDelay,
            Metric::FinalError,
            Metric::DivergedAt,
        ],
    );
    let tmp = tempfile::tempdir().unwrap();
    let (d1, d2) = (tmp.path().join("t1"), tmp.path().join("t2"));
    let r1 = in_pool(1, || run(&sw, &d1, &RunOptions::default()));
    let r2 = in_pool(2, || run(&sw, &d2, &RunOptions::default()));
    assert_eq!((r1.threads, r2.threads), (1, 2));
    assert!(r1.complete && r2.complete);
    assert_eq!(r1.computed, 2);
    assert_eq!(r1.simulations, r2.simulations);
    assert_eq!(results(&d1), results(&d2));
    // each row's critical delay is that of `critical_delay` on the point's scenario
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d1.join(RESULTS_JSON)).unwrap()).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    let mut sims = 0;
    let mut delays = Vec::new();
    for (i, k) in ["10", "20"].iter().enumerate() {
        let sc =
            lacs_scenario::load("ch4-3d", &[format!("controller.bandwidth_rad_s={k}")]).unwrap();
        let cd = critical_delay(&sc, &cd_options()).unwrap();
        sims += cd.simulations + 1;
        assert_eq!(rows[i]["index"], i);
        assert_eq!(
            rows[i]["controller.bandwidth_rad_s"].as_f64(),
            k.parse().ok()
        );
        assert_eq!(
            rows[i]["critical_delay_s"].as_f64(),
            Some(cd.critical_delay_s)
        );
        assert_eq!(rows[i]["first_unstable_s"].as_f64(), cd.first_unstable_s);
        assert_eq!(rows[i]["simulations"], cd.simulations);
        assert_eq!(rows[i]["rhs_evaluations"], cd.rhs_evaluations());
        assert_eq!(rows[i]["budget_exhausted"], cd.budget_exhausted());
        assert_eq!(cd.runs.len(), cd.simulations);
        assert!(cd.rhs_evaluations() > 0);
        // the run at the scenario's own delay ε = 0.04 s (same bound and horizon) stays bounded
        // exactly when ε is below the critical delay
        let eps = sc.input_delay_s;
        assert!(eps < cd.critical_delay_s || cd.first_unstable_s.is_some_and(|d| eps > d));
        let bounded = eps < cd.critical_delay_s;
        assert_eq!(
            rows[i]["status"],
            if bounded { "completed" } else { "diverged" }
        );
        assert_eq!(rows[i]["diverged_at_s"].is_null(), bounded);
        delays.push(cd.critical_delay_s);
    }
    // a wider filter bandwidth lowers the delay margin (the trend of Sec 3.1: k = 10 → 0.119 s,
    // k = 20 → ≈0.07 s for the fixed arm)
    assert!(delays[1] < delays[0], "{delays:?}");
    assert_eq!(r1.simulations, sims);
    let csv = String::from_utf8(std::fs::read(d1.join(RESULTS_CSV)).unwrap()).unwrap();
    assert_eq!(csv.lines().count(), 3);
    assert!(csv.starts_with(
        "index,controller.bandwidth_rad_s,critical_delay_s,first_unstable_s,largest_bounded_delay_s,non_monotone,simulations,\
         rhs_evaluations,budget_exhausted,status,max_abs_final_error,diverged_at_s\n0,10,"
    ));
}

#[test]
fn interrupted_then_resumed_equals_an_uninterrupted_run() {
    let sw = six_points();
    let tmp = tempfile::tempdir().unwrap();
    let (whole, parts) = (tmp.path().join("whole"), tmp.path().join("parts"));
    in_pool(2, || run(&sw, &whole, &RunOptions::default()));

    let first = in_pool(2, || {
        run(
            &sw,
            &parts,
            &RunOptions {
                max_points: Some(2),
                ..RunOptions::default()
            },
        )
    });
    assert_eq!((first.computed, first.complete), (2, false));
    assert!(
        !parts.join(RESULTS_CSV).exists(),
        "no results before the end"
    );
    // resuming without --resume is refused rather than overwriting
    let again = sw.run(&parts, &RunOptions::default(), &|_| {});
    assert!(matches!(again, Err(SweepError::Exists(_))), "{again:?}");

    // a cancellation after the next finished point (one worker): one more point, still partial
    let cancel = AtomicBool::new(false);
    let cancelled = in_pool(1, || {
        sw.run(
            &parts,
            &RunOptions {
                resume: true,
                cancel: Some(&cancel),
                ..RunOptions::default()
            },
            &|e| {
                if matches!(e, Progress::Point { .. }) {
                    cancel.store(true, Ordering::Relaxed);
                }
            },
        )
        .unwrap()
    });
    assert_eq!(
        (cancelled.reused, cancelled.computed, cancelled.complete),
        (2, 1, false)
    );

    let calls = AtomicUsize::new(0);
    let resumed = in_pool(1, || {
        sw.run(
            &parts,
            &RunOptions {
                resume: true,
                ..RunOptions::default()
            },
            &|e| match e {
                Progress::Start { reused, to_compute } => assert_eq!((reused, to_compute), (3, 3)),
                Progress::Point { .. } => {
                    calls.fetch_add(1, Ordering::Relaxed);
                }
            },
        )
        .unwrap()
    });
    assert_eq!(
        (resumed.reused, resumed.computed, resumed.complete),
        (3, 3, true),
        "finished points are not recomputed"
    );
    assert_eq!(calls.into_inner(), 3);
    assert_eq!(results(&whole), results(&parts));
}

#[test]
fn a_torn_last_line_is_dropped_and_its_point_recomputed() {
    let sw = six_points();
    let tmp = tempfile::tempdir().unwrap();
    let (whole, torn) = (tmp.path().join("whole"), tmp.path().join("torn"));
    run(&sw, &whole, &RunOptions::default());
    std::fs::create_dir_all(&torn).unwrap();
    std::fs::copy(whole.join(HEADER_FILE), torn.join(HEADER_FILE)).unwrap();
    // a crash while writing the 4th line: 3 whole lines and half of the 4th
    let log = std::fs::read_to_string(whole.join(POINTS_FILE)).unwrap();
    let lines: Vec<&str> = log.lines().collect();
    assert_eq!(lines.len(), 6);
    let mut cut = lines[..3].join("\n");
    cut.push('\n');
    cut.push_str(&lines[3][..lines[3].len() / 2]);
    std::fs::write(torn.join(POINTS_FILE), &cut).unwrap();

    let r = run(
        &sw,
        &torn,
        &RunOptions {
            resume: true,
            ..RunOptions::default()
        },
    );
    assert!(r.dropped_torn_line);
    assert_eq!((r.reused, r.computed), (3, 3));
    assert_eq!(results(&whole), results(&torn));
    // the log is whole again: six parseable lines
    let log = std::fs::read_to_string(torn.join(POINTS_FILE)).unwrap();
    assert_eq!(log.lines().count(), 6);
    assert!(log.ends_with('\n'));
    for l in log.lines() {
        serde_json::from_str::<serde_json::Value>(l).unwrap();
    }

    // a bad line in the middle is corruption, not a crash: refused
    let bad = tmp.path().join("bad");
    std::fs::create_dir_all(&bad).unwrap();
    std::fs::copy(whole.join(HEADER_FILE), bad.join(HEADER_FILE)).unwrap();
    std::fs::write(
        bad.join(POINTS_FILE),
        format!("{}\n{{\"index\":\n{}\n", lines[0], lines[1]),
    )
    .unwrap();
    let e = sw
        .run(
            &bad,
            &RunOptions {
                resume: true,
                ..RunOptions::default()
            },
            &|_| {},
        )
        .unwrap_err();
    assert!(e.to_string().contains("line 2: not a point record"), "{e}");
}

#[test]
fn three_shards_merged_equal_the_single_run_byte_for_byte() {
    let sw = six_points();
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    run(&sw, &whole, &RunOptions::default());
    let shards: Vec<PathBuf> = (0..3)
        .map(|i| {
            let d = tmp.path().join(format!("shard{i}"));
            let shard: Shard = format!("{i}/3").parse().unwrap();
            let r = run(
                &sw,
                &d,
                &RunOptions {
                    shard,
                    ..RunOptions::default()
                },
            );
            assert_eq!((r.shard_points, r.computed, r.complete), (2, 2, true));
            // a shard holds only its own points: index % 3 == i
            let v: serde_json::Value =
                serde_json::from_slice(&std::fs::read(d.join(RESULTS_JSON)).unwrap()).unwrap();
            let idx: Vec<u64> = v["rows"]
                .as_array()
                .unwrap()
                .iter()
                .map(|r| r["index"].as_u64().unwrap())
                .collect();
            assert_eq!(idx, [i as u64, i as u64 + 3]);
            d
        })
        .collect();
    let out = tmp.path().join("merged");
    // argument order does not matter
    let rep = merge(
        &out,
        &[shards[2].clone(), shards[0].clone(), shards[1].clone()],
    )
    .unwrap();
    assert_eq!(rep.points, 6);
    assert_eq!(rep.per_dir, [2, 2, 2]);
    assert_eq!(results(&whole), results(&out));

    // a missing shard, a shard given twice, and an existing output are refused
    let e = merge(&tmp.path().join("m2"), &shards[..2]).unwrap_err();
    assert!(
        e.to_string()
            .contains("2 of 6 points missing (first: 2, 5)"),
        "{e}"
    );
    let e = merge(
        &tmp.path().join("m3"),
        &[
            shards[0].clone(),
            shards[1].clone(),
            shards[2].clone(),
            shards[0].clone(),
        ],
    )
    .unwrap_err();
    assert!(e.to_string().contains("appears in more than one"), "{e}");
    let e = merge(&out, &shards).unwrap_err();
    assert!(matches!(e, SweepError::Exists(_)), "{e}");
    // the merged directory is itself a complete sweep: resuming it computes nothing
    let r = run(
        &sw,
        &out,
        &RunOptions {
            resume: true,
            ..RunOptions::default()
        },
    );
    assert_eq!((r.reused, r.computed, r.complete), (6, 0, true));
    assert_eq!(results(&whole), results(&out));
}

#[test]
fn a_different_spec_is_refused_on_resume_and_merge() {
    let sw = sweep(&["gamma=1e3,1e4"], &[Metric::FinalError]);
    let tmp = tempfile::tempdir().unwrap();
    let a = tmp.path().join("a");
    run(&sw, &a, &RunOptions::default());
    let resume = RunOptions {
        resume: true,
        ..RunOptions::default()
    };
    // other values
    let other = sweep(&["gamma=1e3,1e5"], &[Metric::FinalError]);
    let e = other.run(&a, &resume, &|_| {}).unwrap_err();
    assert!(matches!(e, SweepError::SpecMismatch { .. }), "{e}");
    assert!(e.to_string().contains("parameters"), "{e}");
    // another metric
    let e = sweep(&["gamma=1e3,1e4"], &[Metric::MaxU])
        .run(&a, &resume, &|_| {})
        .unwrap_err();
    assert!(e.to_string().contains("metrics"), "{e}");
    // other base overrides
    let based = Sweep::new(
        "ch4-3d",
        &["controller.variant=model-reference".to_string()],
        vec![Param::parse("gamma=1e3,1e4").unwrap()],
        MetricSpec::new(&[Metric::FinalError], cd_options(), Some(2.0)).unwrap(),
    )
    .unwrap();
    let e = based.run(&a, &resume, &|_| {}).unwrap_err();
    assert!(e.to_string().contains("base overrides"), "{e}");
    // another shard of the same spec
    let e = sw
        .run(
            &a,
            &RunOptions {
                resume: true,
                shard: Shard { index: 0, count: 2 },
                ..RunOptions::default()
            },
            &|_| {},
        )
        .unwrap_err();
    assert!(
        e.to_string().contains("shard 0/1 stored, 0/2 asked for"),
        "{e}"
    );
    // the same spec written differently (alias, metric order and repeats) is the same sweep
    let same = Sweep::new(
        "ch4-3d",
        &[],
        vec![Param::parse("controller.gamma=1e3,1e4").unwrap()],
        MetricSpec::new(
            &[Metric::FinalError, Metric::FinalError],
            CriticalDelayOptions {
                tol: 0.123,
                ..cd_options()
            },
            Some(2.0),
        )
        .unwrap(),
    )
    .unwrap();
    assert_eq!(same.spec(), sw.spec());
    assert_eq!(same.run(&a, &resume, &|_| {}).unwrap().computed, 0);
    // merge of two different sweeps
    let b = tmp.path().join("b");
    run(&other, &b, &RunOptions::default());
    let e = merge(&tmp.path().join("m"), &[a, b]).unwrap_err();
    assert!(matches!(e, SweepError::SpecMismatch { .. }), "{e}");
}

#[test]
fn a_scenario_file_is_hashed_by_its_text() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("s.toml");
    let (_, text) = lacs_scenario::source_text("ch4-3d").unwrap();
    std::fs::write(&path, &text).unwrap();
    let p = path.to_str().unwrap();
    let metric = || MetricSpec::new(&[Metric::FinalError], cd_options(), Some(2.0)).unwrap();
    let params = || vec![Param::parse("gamma=1e3,1e4").unwrap()];
    let from_file = Sweep::new(p, &[], params(), metric()).unwrap();
    let from_preset = Sweep::new("ch4-3d", &[], params(), metric()).unwrap();
    assert_eq!(from_file.spec(), from_preset.spec());
    std::fs::write(&path, text.replace("gamma = 1e5", "gamma = 2e5")).unwrap();
    let edited = Sweep::new(p, &[], params(), metric()).unwrap();
    assert_ne!(
        edited.spec().scenario_text_hash,
        from_file.spec().scenario_text_hash
    );
}

#[test]
fn bad_parameter_and_shard_specs_give_clear_errors() {
    let cases = [
        ("gamma", "expected name=a..b:log:n"),
        ("=1,2", "malformed parameter name"),
        (
            "gamma=1e2..1e8:cubic:13",
            "spacing must be `lin` or `log`, got `cubic`",
        ),
        ("gamma=1e2..1e8:log", "a range is a..b:log:n or a..b:lin:n"),
        ("gamma=0..1e8:log:13", "a log range needs a > 0 and b > 0"),
        ("gamma=1e2..x:log:13", "`x` is not a finite number"),
        ("gamma=1..2:lin:1", "at least 2 points"),
        ("gamma=1..2:lin:many", "`many` is not a point count"),
        ("gamma=3..3:lin:4", "the range is empty"),
        ("bandwidth=10,,30", "value 2 is empty"),
    ];
    for (spec, want) in cases {
        let e = Param::parse(spec).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.starts_with(&format!("parameter `{spec}`: ")) && msg.contains(want),
            "{spec}: {msg}"
        );
    }
    for (spec, want) in [
        ("3/3", "i must be below n"),
        ("1", "expected i/n"),
        ("0/0", "n must be at least 1"),
    ] {
        let e = spec.parse::<Shard>().unwrap_err().to_string();
        assert!(e.contains(want), "{spec}: {e}");
    }
    let e = "rms".parse::<Metric>().unwrap_err().to_string();
    assert!(
        e.contains("unknown metric `rms`") && e.contains("critical-delay"),
        "{e}"
    );
    // aliases resolve to scenario keys
    for (alias, key) in [
        ("gamma", "controller.gamma"),
        ("bandwidth", "controller.bandwidth_rad_s"),
        ("input-delay", "delay.input_s"),
        ("predictor-delay", "delay.predictor_s"),
    ] {
        assert_eq!(Param::parse(&format!("{alias}=1,2")).unwrap().key, key);
    }
}

#[test]
fn an_invalid_point_is_reported_with_its_key_before_anything_runs() {
    let sw = sweep(&["bandwidth=10,-5"], &[Metric::FinalError]);
    let tmp = tempfile::tempdir().unwrap();
    let e = sw
        .run(tmp.path(), &RunOptions::default(), &|_| {})
        .unwrap_err();
    match &e {
        SweepError::Point {
            index,
            overrides,
            source,
        } => {
            assert_eq!(*index, 1);
            assert_eq!(overrides, "controller.bandwidth_rad_s=-5");
            assert_eq!(source.key, "controller.bandwidth_rad_s");
        }
        other => panic!("{other}"),
    }
    // validation comes first: nothing was computed or written
    assert!(!tmp.path().join(POINTS_FILE).exists());
    assert!(!tmp.path().join(HEADER_FILE).exists());
    // an unknown key is named too
    let e = sweep(&["controller.gama=1,2"], &[Metric::FinalError])
        .run(&tmp.path().join("u"), &RunOptions::default(), &|_| {})
        .unwrap_err();
    assert!(e.to_string().contains("gama"), "{e}");
    // definitions that cannot work
    let metric = MetricSpec::new(&[Metric::FinalError], cd_options(), None).unwrap();
    let e = Sweep::new("ch4-3d", &[], vec![], metric.clone()).unwrap_err();
    assert!(e.to_string().contains("at least one parameter"), "{e}");
    let p = || Param::parse("gamma=1,2").unwrap();
    let e = Sweep::new("ch4-3d", &[], vec![p(), p()], metric.clone()).unwrap_err();
    assert!(e.to_string().contains("swept twice"), "{e}");
    let e = Sweep::new(
        "ch4-3d",
        &["controller.gamma=5".to_string()],
        vec![p()],
        metric,
    )
    .unwrap_err();
    assert!(e.to_string().contains("both set and swept"), "{e}");
    assert!(MetricSpec::new(&[], cd_options(), None).is_err());
}

#[test]
fn model_reference_variant_as_a_swept_word() {
    // any key can be swept, including words: Sec 4.4 compares the filtered and the
    // model-reference controllers
    let sw = sweep(
        &["controller.variant=filtered,model-reference"],
        &[Metric::FinalError, Metric::DivergedAt],
    );
    assert_eq!(
        format!("{:?}", sw.point_scenario(1).unwrap().controller.variant),
        "ModelReference"
    );
    let tmp = tempfile::tempdir().unwrap();
    run(&sw, tmp.path(), &RunOptions::default());
    let csv = String::from_utf8(std::fs::read(tmp.path().join(RESULTS_CSV)).unwrap()).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows[0][..3], ["0", "filtered", "completed"]);
    assert_eq!(rows[1][1], "model-reference");
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(tmp.path().join(RESULTS_JSON)).unwrap()).unwrap();
    assert_eq!(v["rows"][1]["controller.variant"], "model-reference");
    assert!(matches!(Cell::num(f64::NAN), Cell::Null));
}
