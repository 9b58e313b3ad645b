//! The critical-delay search (Sec 2.5.5) records every simulation it runs, in order, with its
//! verdict and cost, and sampling the outputs for those records does not change the integration.

use lacs_analysis::critical_delay::{
    CriticalDelayOptions, MAX_STEPS, OUTPUT_SAMPLES, SEARCH_MAX_STEPS, critical_delay,
};
use lacs_sim::simulate;

fn options() -> CriticalDelayOptions {
    CriticalDelayOptions {
        d_max: 0.1,
        scan_intervals: 4,
        tol: 5e-3,
        bound: 100.0,
        horizon: 2.0,
        max_steps: SEARCH_MAX_STEPS,
    }
}

#[test]
fn runs_are_the_scan_then_the_bisection_with_their_verdicts_and_costs() {
    let sc = lacs_scenario::load("ch4-3d", &[]).unwrap();
    let opts = options();
    let cd = critical_delay(&sc, &opts).unwrap();
    assert_eq!(cd.runs.len(), cd.simulations);
    let n_scan = cd.scan.len();
    assert_eq!(n_scan, opts.scan_intervals + 1);
    for (run, &(d, stable)) in cd.runs.iter().zip(&cd.scan) {
        assert_eq!((run.delay_s, run.stable), (d, stable));
    }
    // the bisection runs inside the scan's bracket and ends on two of its own runs
    let first_unstable = cd
        .first_unstable_s
        .expect("ch4-3d loses stability below 0.1 s");
    let k = cd.scan.iter().position(|s| !s.1).unwrap();
    let (lo, hi) = (cd.scan[k - 1].0, cd.scan[k].0);
    assert!(cd.runs.len() > n_scan, "a bisection ran");
    for run in &cd.runs[n_scan..] {
        assert!(
            lo < run.delay_s && run.delay_s < hi,
            "{run:?} outside ({lo}, {hi})"
        );
    }
    let verdict = |d: f64| cd.runs.iter().find(|r| r.delay_s == d).map(|r| r.stable);
    assert_eq!(verdict(cd.critical_delay_s), Some(true));
    assert_eq!(verdict(first_unstable), Some(false));
    assert!(first_unstable - cd.critical_delay_s <= opts.tol);
    for run in &cd.runs {
        assert_eq!(run.stable, run.outcome == "completed", "{run:?}");
        if run.stable {
            assert_eq!(run.ended_at_s, opts.horizon);
        } else {
            assert!(run.ended_at_s < opts.horizon, "{run:?}");
        }
        assert!(
            run.accepted_steps > 0 && run.rhs_evaluations > run.accepted_steps,
            "{run:?}"
        );
        // the adaptive loop's ringing frequency at the recorded ‖r_t‖∞
        let cl = sc.build_loop().unwrap();
        let frequency = cl.controller().adaptation_loop_frequency(run.peak_r);
        assert!(frequency.is_some(), "ch4-3d is adaptive");
        assert_eq!(run.adaptation_loop_rad_s, frequency);
        assert!(run.peak_r > 0.0);
    }
    assert_eq!(
        cd.rhs_evaluations(),
        cd.runs.iter().map(|r| r.rhs_evaluations).sum::<usize>()
    );
}

#[test]
fn the_records_output_grid_leaves_the_integration_unchanged() {
    let opts = options();
    let mut sc = lacs_scenario::load("ch4-3d", &[]).unwrap();
    let cd = critical_delay(&sc, &opts).unwrap();
    let run = &cd.runs[1];
    sc.input_delay_s = run.delay_s;
    sc.simulation.t_end = opts.horizon;
    sc.simulation.divergence_bound = opts.bound;
    sc.simulation.max_steps = opts.max_steps;
    for dt_out in [opts.horizon, opts.horizon / (3 * OUTPUT_SAMPLES) as f64] {
        sc.simulation.dt_out = dt_out;
        let res = simulate(&mut sc.build_loop().unwrap(), &sc.simulation);
        assert_eq!(res.stats.accepted, run.accepted_steps, "dt_out = {dt_out}");
        assert_eq!(
            res.stats.rhs_evals, run.rhs_evaluations,
            "dt_out = {dt_out}"
        );
    }
}

#[test]
fn runs_out_of_step_budget_count_as_unstable_and_are_counted() {
    let opts = options();
    assert_eq!(opts.max_steps, SEARCH_MAX_STEPS);
    // the search's budget replaces the scenario's: a tiny `simulation.max_steps` changes nothing
    let sc = lacs_scenario::load("ch4-3d", &["simulation.max_steps=50".into()]).unwrap();
    let full = critical_delay(&sc, &opts).unwrap();
    assert_eq!(full.budget_exhausted(), 0);
    assert_eq!(
        full,
        critical_delay(&lacs_scenario::load("ch4-3d", &[]).unwrap(), &opts).unwrap()
    );
    // a budget far below what the bounded runs need (they take hundreds of steps over 2 s)
    let tight = CriticalDelayOptions {
        max_steps: 50,
        ..opts.clone()
    };
    let cd = critical_delay(&sc, &tight).unwrap();
    let exhausted: Vec<_> = cd.runs.iter().filter(|r| r.outcome == MAX_STEPS).collect();
    assert!(!exhausted.is_empty());
    assert_eq!(cd.budget_exhausted(), exhausted.len());
    for r in exhausted {
        assert!(!r.stable && r.ended_at_s < opts.horizon, "{r:?}");
        assert_eq!(r.accepted_steps + r.rejected_steps, 50);
    }
    assert!(cd.critical_delay_s <= full.critical_delay_s);
}

#[test]
fn bounded_pockets_are_the_bounded_runs_above_the_first_loss() {
    use lacs_analysis::bounded_pockets;
    let scan = |v: &[bool]| -> Vec<(f64, bool)> {
        v.iter()
            .enumerate()
            .map(|(i, &s)| (i as f64 / 10.0, s))
            .collect()
    };
    // monotone: bounded, then unbounded for good
    assert!(bounded_pockets(&scan(&[true, true, false, false])).is_empty());
    // every delay bounded, or none
    assert!(bounded_pockets(&scan(&[true, true, true])).is_empty());
    assert!(bounded_pockets(&scan(&[false, false])).is_empty());
    // two pockets, one of a single point, one reaching the end of the scan
    let p = bounded_pockets(&scan(&[true, false, true, false, false, true, true]));
    assert_eq!(p, vec![(0.2, 0.2), (0.5, 0.6)]);
    // unbounded from zero, bounded again above
    let p = bounded_pockets(&scan(&[false, true, true, false]));
    assert_eq!(p, vec![(0.1, 0.2)]);
}

#[test]
fn both_readings_agree_on_a_monotone_scan_and_bound_each_other() {
    let sc = lacs_scenario::load("ch4-3d", &[]).unwrap();
    let cd = critical_delay(&sc, &options()).unwrap();
    assert!(!cd.non_monotone && cd.bounded_pockets.is_empty());
    assert_eq!(cd.largest_bounded_delay_s, cd.critical_delay_s);
    let doc = lacs_analysis::critical_delay_report(&sc.name, &options(), &cd);
    assert_eq!(doc["largest_bounded_delay_s"], doc["critical_delay_s"]);
    assert_eq!(doc["bounded_pockets"], serde_json::json!([]));
}
