//! The default solver `auto` on the Fig 6.4 loop (`net-sync`, ship arms, k = 20 rad/s, first
//! 5 s): it hands the projection-band steps to the Rosenbrock–W method, needs fewer
//! right-hand-side evaluations than Dormand–Prince, and gives the same joint angles and metrics.

use lacs_network::{NetworkResult, run_network};
use lacs_scenario::load_network;

fn run(solver: &str) -> NetworkResult {
    let sets = vec![
        "simulation.horizon_s=5.0".to_string(),
        format!("simulation.solver=\"{solver}\""),
    ];
    run_network(&load_network("net-sync", &sets).unwrap()).unwrap()
}

#[test]
fn auto_matches_dormand_prince_with_fewer_evaluations() {
    let dp = run("dormand-prince");
    let auto = run("auto");
    assert!(dp.completed && auto.completed);
    assert_eq!(dp.run.stats.switches, 0);
    assert!(auto.run.stats.switches > 0, "auto never switched");
    assert!(
        (auto.rhs_evals as f64) < 0.8 * dp.rhs_evals as f64,
        "auto {} against Dormand–Prince {} evaluations",
        auto.rhs_evals,
        dp.rhs_evals
    );
    let mut worst = 0.0_f64;
    for (qa, qb) in dp.run.q.iter().zip(&auto.run.q) {
        for (ja, jb) in qa.iter().zip(qb) {
            for (a, b) in ja.iter().zip(jb) {
                worst = worst.max((a - b).abs());
            }
        }
    }
    assert!(worst < 1e-3, "max |Δq| = {worst:e} rad");
    let (a, b) = (
        dp.metrics.sync_error.unwrap(),
        auto.metrics.sync_error.unwrap(),
    );
    assert!((a - b).abs() < 1e-3 * a, "sync error {a} against {b}");
    for (a, b) in dp
        .metrics
        .tracking_rmsd_pct
        .iter()
        .zip(&auto.metrics.tracking_rmsd_pct)
    {
        let (a, b) = (a.unwrap(), b.unwrap());
        assert!((a - b).abs() < 1e-3 * a, "RMSD% {a} against {b}");
    }
    println!(
        "max |Δq| {worst:.2e} rad; rhs {} / {}; steps {} / {}",
        dp.rhs_evals, auto.rhs_evals, dp.accepted_steps, auto.accepted_steps
    );
}
