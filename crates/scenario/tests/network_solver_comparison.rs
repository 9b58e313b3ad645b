//! Every network preset at both readings of the filter bandwidth (k = 20 rad/s and the text's
//! "20 (Hz)" = 2π·20 rad/s) under Dormand–Prince and under `auto` (Dormand–Prince handing over
//! to the Rosenbrock–W method on the loop's projection Jacobians): integrator work, wall time,
//! and how far the metrics and joint angles of the two runs are apart. Several minutes in
//! release (the Dormand–Prince runs at 2π·20 rad/s take ~10⁶ steps):
//! `cargo test -p lacs-network --release --test solver_comparison -- --ignored --nocapture`.

use lacs_dde::{DdeProblem, History, Method, Options, solve};

mod common;
use common::Constant;
use lacs_network::network_loop::NetworkLoop;
use lacs_network::{NetworkResult, build_network_loop, run_network};
use lacs_scenario::load_network;

/// Scalar metrics of a run, named, for the comparison (empty entries skipped).
fn scalars(res: &NetworkResult) -> Vec<(String, f64)> {
    let m = &res.metrics;
    let mut out = Vec::new();
    if let Some(v) = m.sync_error {
        out.push(("sync_error".into(), v));
    }
    for (k, v) in m.tracking_rmsd_pct.iter().enumerate() {
        if let Some(v) = v {
            out.push((format!("rmsd_pct[{k}]"), *v));
        }
    }
    for (name, vals) in [
        ("consensus_reached", &m.consensus_reached),
        ("consensus_spread", &m.consensus_spread),
        ("leader_final_error", &m.leader_final_error),
    ] {
        for (k, v) in vals.iter().flatten().enumerate() {
            out.push((format!("{name}[{k}]"), *v));
        }
    }
    for (k, v) in m.follower_lag_s.iter().flatten().enumerate() {
        if let Some(v) = v {
            out.push((format!("follower_lag_s[{k}]"), *v));
        }
    }
    out.push((
        "max_abs_u".into(),
        m.max_abs_u.iter().copied().fold(0.0, f64::max),
    ));
    out
}

/// Largest |q_a(DOPRI5) − q_a(auto)| over the samples both runs reached (rad).
fn max_angle_difference(a: &NetworkResult, b: &NetworkResult) -> f64 {
    let samples = a.run.t.len().min(b.run.t.len());
    let mut worst = 0.0_f64;
    for (qa, qb) in a.run.q.iter().zip(&b.run.q) {
        for (ja, jb) in qa.iter().zip(qb) {
            for s in 0..samples {
                worst = worst.max((ja[s] - jb[s]).abs());
            }
        }
    }
    worst
}

fn line(solver: &str, res: &NetworkResult) -> String {
    format!(
        "  {solver:>14}: {} t_end {:.2} s, accepted {}, rejected {}, rhs {}, switches {}, wall {:.1} s",
        res.outcome,
        res.run.t.last().copied().unwrap_or(0.0),
        res.accepted_steps,
        res.rejected_steps,
        res.rhs_evals,
        res.run.stats.switches,
        res.wall_time_s
    )
}

#[test]
#[ignore = "several minutes in release"]
fn dormand_prince_and_auto_on_every_preset() {
    let bandwidth_20_hz = 2.0 * std::f64::consts::PI * 20.0;
    for preset in [
        "net-sync",
        "net-consensus",
        "net-leader-const",
        "net-leader-sine",
    ] {
        for (label, sets) in [
            ("k = 20 rad/s", Vec::new()),
            (
                "k = 2π·20 rad/s",
                vec![
                    format!("controller.bandwidth_rad_s={bandwidth_20_hz}"),
                    "simulation.max_steps=6000000".to_string(),
                ],
            ),
        ] {
            let run = |solver: &str| {
                let mut s = sets.clone();
                s.push(format!("simulation.solver=\"{solver}\""));
                run_network(&load_network(preset, &s).unwrap()).unwrap()
            };
            let dp = run("dormand-prince");
            let auto = run("auto");
            println!("{preset}, {label}");
            println!("{}", line("dormand-prince", &dp));
            println!("{}", line("auto", &auto));
            println!(
                "  max |Δq| over the common samples {:.2e} rad",
                max_angle_difference(&dp, &auto)
            );
            for ((name, a), (_, b)) in scalars(&dp).iter().zip(scalars(&auto)) {
                println!(
                    "  {name:>22}: {a:>12.6} {b:>12.6}  rel {:.1e}",
                    (a - b).abs() / a.abs().max(1e-300)
                );
            }
        }
    }
}

/// Whether the spread between the two solvers on `net-sync` at k = 2π·20 rad/s is integration
/// error: 10 s and 20 s runs at rtol 1e-6 and 1e-8 (atol 1e-2 · rtol) against Dormand–Prince at
/// rtol 1e-9, whose steps are held by stability far below what its tolerance needs.
#[test]
#[ignore = "several minutes in release"]
fn auto_converges_with_the_tolerance_on_net_sync_at_20_hz() {
    for horizon in [10.0, 20.0] {
        converges_over(horizon);
    }
}

fn converges_over(horizon: f64) {
    let bandwidth_20_hz = 2.0 * std::f64::consts::PI * 20.0;
    println!("net-sync, k = 2π·20 rad/s, {horizon} s");
    let run = |solver: &str, rtol: f64| {
        let sets = vec![
            format!("controller.bandwidth_rad_s={bandwidth_20_hz}"),
            "simulation.max_steps=6000000".to_string(),
            format!("simulation.horizon_s={horizon}"),
            format!("simulation.rtol={rtol}"),
            format!("simulation.atol={}", 1e-2 * rtol),
            format!("simulation.solver=\"{solver}\""),
        ];
        run_network(&load_network("net-sync", &sets).unwrap()).unwrap()
    };
    let reference = run("dormand-prince", 1e-9);
    println!("{}", line("dormand-prince 1e-9", &reference));
    let sync_ref = reference.metrics.sync_error.unwrap_or(f64::NAN);
    for (solver, rtol) in [("dormand-prince", 1e-6), ("auto", 1e-6), ("auto", 1e-8)] {
        let res = run(solver, rtol);
        println!("{}", line(&format!("{solver} {rtol:e}"), &res));
        println!(
            "    max |Δq| {:.2e} rad, sync error {:.6} (reference {sync_ref:.6})",
            max_angle_difference(&reference, &res),
            res.metrics.sync_error.unwrap_or(f64::NAN)
        );
    }
}

/// The network loop with a count, after every accepted step, of the steps at which some arm's
/// θ̂_i or σ̂_i is inside its projection band with a nonzero Jacobian block (an outward
/// update), and of those where h‖W‖∞ > 2 (h the step just taken).
struct BandCount {
    inner: NetworkLoop,
    jac: Vec<f64>,
    t_prev: f64,
    steps: usize,
    in_band: usize,
    stiff: usize,
}

impl DdeProblem for BandCount {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn delays(&self) -> Vec<f64> {
        self.inner.delays()
    }
    fn initial_history(&self, t: f64, out: &mut [f64]) {
        self.inner.initial_history(t, out)
    }
    fn rhs(&mut self, t: f64, x: &[f64], history: &dyn History, dx: &mut [f64]) {
        self.inner.rhs(t, x, history, dx)
    }
    fn after_step(&mut self, t: f64, x: &mut [f64]) -> bool {
        let changed = self.inner.after_step(t, x);
        // Sync modes only: r_i needs no delayed values, so a frozen history is exact.
        let history = Constant(x.to_vec());
        let blocks = self.inner.stiff_blocks();
        self.jac.fill(0.0);
        self.inner.jacobian_estimate(t, x, &history, &mut self.jac);
        let mut rho: f64 = 0.0;
        let mut at = 0;
        for b in &blocks {
            for _ in b.clone() {
                rho = rho.max(self.jac[at..at + b.len()].iter().map(|v| v.abs()).sum());
                at += b.len();
            }
        }
        self.steps += 1;
        if rho > 0.0 {
            self.in_band += 1;
        }
        if (t - self.t_prev) * rho > 2.0 {
            self.stiff += 1;
        }
        self.t_prev = t;
        changed
    }
    fn monitor_norm(&self, t: f64, x: &[f64]) -> f64 {
        self.inner.monitor_norm(t, x)
    }
}

/// How often the Dormand–Prince steps of `net-sync` have an estimate in its band, at both
/// bandwidth readings.
#[test]
#[ignore = "about a minute in release"]
fn band_occupancy_of_the_dormand_prince_steps() {
    let bandwidth_20_hz = 2.0 * std::f64::consts::PI * 20.0;
    for sets in [
        vec![],
        vec![
            format!("controller.bandwidth_rad_s={bandwidth_20_hz}"),
            "simulation.max_steps=6000000".to_string(),
        ],
    ] {
        let mut s = sets.clone();
        s.push("simulation.solver=\"dormand-prince\"".into());
        let sc = load_network("net-sync", &s).unwrap();
        let inner = build_network_loop(&sc).unwrap();
        let entries = inner.stiff_blocks().iter().map(|b| b.len() * b.len()).sum();
        let mut p = BandCount {
            inner,
            jac: vec![0.0; entries],
            t_prev: 0.0,
            steps: 0,
            in_band: 0,
            stiff: 0,
        };
        let o = &sc.simulation;
        let options = Options {
            rtol: o.rtol,
            atol: o.atol,
            max_steps: o.max_steps,
            method: Method::DormandPrince45,
            ..Options::default()
        };
        let sol = solve(&mut p, 0.0, o.horizon_s, &[o.horizon_s], &options);
        println!(
            "net-sync {sets:?}: {:?}, {} accepted steps, {:.2} % with an estimate in its band, {:.2} % with h‖W‖∞ > 2",
            sol.outcome,
            p.steps,
            100.0 * p.in_band as f64 / p.steps as f64,
            100.0 * p.stiff as f64 / p.steps as f64
        );
    }
}
