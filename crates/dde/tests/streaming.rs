//! The streamed solve hands the samples of `solve` to the problem's output hook, and the
//! history's step limit stops a run whose steps are too small for its delay.

use lacs_dde::{
    DdeProblem, History, Options, Outcome, UniformGrid, solve, solve_streaming, uniform_grid,
};

/// x'(t) = −x(t − τ), x = 1 for t ≤ 0, recording what the output hook receives.
struct Recorded {
    tau: f64,
    seen: Vec<(f64, f64)>,
}

impl DdeProblem for Recorded {
    fn dim(&self) -> usize {
        1
    }
    fn delays(&self) -> Vec<f64> {
        vec![self.tau]
    }
    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out[0] = 1.0;
    }
    fn rhs(&mut self, t: f64, _x: &[f64], history: &dyn History, dx: &mut [f64]) {
        dx[0] = -history.component(t - self.tau, 0);
    }
    fn output(&mut self, t: f64, x: &[f64]) {
        self.seen.push((t, x[0]));
    }
}

#[test]
fn streamed_samples_are_those_of_solve() {
    let opts = Options::default();
    let grid = uniform_grid(0.0, 7.0, 0.013);
    let mut stored = Recorded {
        tau: 1.0,
        seen: Vec::new(),
    };
    let sol = solve(&mut stored, 0.0, 7.0, &grid, &opts);
    let mut streamed = Recorded {
        tau: 1.0,
        seen: Vec::new(),
    };
    let end = solve_streaming(
        &mut streamed,
        0.0,
        7.0,
        UniformGrid::new(0.0, 7.0, 0.013),
        &opts,
    );
    assert_eq!(end.outcome, Outcome::Completed);
    assert_eq!(end.samples, grid.len());
    assert_eq!(end.stats, sol.stats);
    // The hook of the stored solve saw what it stored, and the streamed one the same.
    let stored_pairs: Vec<(f64, f64)> = sol.t.iter().copied().zip(sol.component(0)).collect();
    assert_eq!(stored.seen, stored_pairs);
    assert_eq!(streamed.seen, stored_pairs);
}

/// Steps forced to 10⁻⁴ over a delay of 1 put 10⁴ steps in the history; a limit of 1024 stops
/// the run (`history-limit-reached`) with at most that many held.
#[test]
fn the_history_limit_stops_a_run_whose_steps_are_too_small() {
    let opts = Options {
        h_max: 1e-4,
        max_history_steps: 1024,
        ..Options::default()
    };
    let mut p = Recorded {
        tau: 1.0,
        seen: Vec::new(),
    };
    let sol = solve(&mut p, 0.0, 3.0, &[], &opts);
    match sol.outcome {
        Outcome::HistoryLimitReached { t, steps } => {
            assert!(t < 0.2, "stopped at {t}");
            assert_eq!(steps, 1024);
        }
        other => panic!("{other:?}"),
    }
    assert!(
        sol.stats.peak_history_steps <= 1024,
        "{}",
        sol.stats.peak_history_steps
    );
    let unlimited = solve(
        &mut p,
        0.0,
        3.0,
        &[],
        &Options {
            max_history_steps: usize::MAX,
            ..opts
        },
    );
    assert_eq!(unlimited.outcome, Outcome::Completed);
    assert!(unlimited.stats.peak_history_steps > 9_000);
}
