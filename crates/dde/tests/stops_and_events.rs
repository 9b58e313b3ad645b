//! Breakpoint landing, stop conditions as typed outcomes, discrete updates after steps, bounded
//! history memory, determinism and input validation.

mod common;

use common::MinusDelayed;
use lacs_dde::{
    DdeProblem, DivergenceCause, History, InputError, Method, Options, Outcome, solve, uniform_grid,
};

/// Wraps a problem and records the end time of every accepted step.
struct StepLog<P> {
    inner: P,
    ends: Vec<f64>,
}

impl<P: DdeProblem> DdeProblem for StepLog<P> {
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
        self.ends.push(t);
        self.inner.after_step(t, x)
    }
}

fn logged<P>(inner: P) -> StepLog<P> {
    StepLog {
        inner,
        ends: Vec::new(),
    }
}

/// x' = x (growth), x(0) = 1.
struct Growth;

impl DdeProblem for Growth {
    fn dim(&self) -> usize {
        1
    }
    fn delays(&self) -> Vec<f64> {
        Vec::new()
    }
    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out[0] = 1.0;
    }
    fn rhs(&mut self, _t: f64, x: &[f64], _h: &dyn History, dx: &mut [f64]) {
        dx[0] = x[0];
    }
}

/// A user breakpoint (1.234) and the propagated delay discontinuities 0.7, 1.4, 2.1, 2.8 of
/// x' = −x(t − 0.7) are all step ends, and no step crosses one, even at a loose tolerance that
/// would otherwise take long steps.
#[test]
fn steps_land_on_user_and_delay_breakpoints() {
    let d = 0.7;
    let expected = [1.234, d, d + d, d + d + d, d + d + d + d];
    for method in [
        Method::DormandPrince45,
        Method::Rk4 { h: 0.3 },
        Method::Rodas4,
    ] {
        let opts = Options {
            method,
            rtol: 1e-3,
            atol: 1e-3,
            breakpoints: vec![1.234, 7.0, -1.0, 1.234],
            ..Options::default()
        };
        let mut p = logged(MinusDelayed { tau: d });
        let sol = solve(&mut p, 0.0, 3.0, &[], &opts);
        assert_eq!(sol.outcome, Outcome::Completed);
        assert_eq!(*p.ends.last().unwrap(), 3.0);
        let mut starts = vec![0.0];
        starts.extend_from_slice(&p.ends);
        for b in expected {
            assert!(
                p.ends.contains(&b),
                "{method:?}: {b} not a step end in {:?}",
                p.ends
            );
            for w in starts.windows(2) {
                assert!(
                    !(w[0] < b && b < w[1]),
                    "{method:?}: step {w:?} crosses {b}"
                );
            }
        }
    }
}

/// x' = x with divergence bound 10 diverges at t ≈ ln 10 (within one step of h_max = 1e-3), with
/// the norm just above 10, and no output after the divergence time, for DOPRI5 and RODAS.
#[test]
fn growth_diverges_at_ln_10() {
    for method in [Method::DormandPrince45, Method::Rodas4] {
        let opts = Options {
            divergence_bound: 10.0,
            h_max: 1e-3,
            method,
            ..Options::default()
        };
        let grid = uniform_grid(0.0, 5.0, 0.01);
        let sol = solve(&mut Growth, 0.0, 5.0, &grid, &opts);
        let Outcome::Diverged {
            t,
            cause: DivergenceCause::NormExceeded { norm },
        } = sol.outcome
        else {
            panic!("expected divergence, got {:?}", sol.outcome);
        };
        let ln10 = 10f64.ln();
        assert!(t >= ln10 && t <= ln10 + 1e-3, "t = {t}");
        assert!(
            norm > 10.0 && norm < 10.0 * (1e-3f64).exp() + 1e-6,
            "norm = {norm}"
        );
        assert_eq!(sol.final_time(), t);
        assert!(*sol.t.last().unwrap() <= t);
        assert_eq!(sol.t.len(), (t / 0.01).floor() as usize + 1);
    }
}

/// A right-hand side that returns NaN past t = 0.5 stops the run as a non-finite divergence
/// near 0.5, for every method; so does a NaN injected by a discrete update, and a NaN initial
/// state.
#[test]
fn non_finite_values_are_detected() {
    struct NanAfter;
    impl DdeProblem for NanAfter {
        fn dim(&self) -> usize {
            2
        }
        fn delays(&self) -> Vec<f64> {
            vec![0.1]
        }
        fn initial_history(&self, _t: f64, out: &mut [f64]) {
            out.fill(1.0);
        }
        fn rhs(&mut self, t: f64, x: &[f64], h: &dyn History, dx: &mut [f64]) {
            dx[0] = -h.component(t - 0.1, 0);
            dx[1] = if t > 0.5 { f64::NAN } else { -x[1] };
        }
    }
    for method in [
        Method::DormandPrince45,
        Method::Rk4 { h: 0.01 },
        Method::Rodas4,
    ] {
        let opts = Options {
            method,
            ..Options::default()
        };
        let sol = solve(&mut NanAfter, 0.0, 2.0, &[2.0], &opts);
        let Outcome::Diverged {
            t,
            cause: DivergenceCause::NonFinite,
        } = sol.outcome
        else {
            panic!("{method:?}: {:?}", sol.outcome);
        };
        assert!((0.3..=0.5).contains(&t), "{method:?}: t = {t}");
        assert!(sol.t.is_empty());
    }

    struct NanUpdate;
    impl DdeProblem for NanUpdate {
        fn dim(&self) -> usize {
            1
        }
        fn delays(&self) -> Vec<f64> {
            Vec::new()
        }
        fn initial_history(&self, _t: f64, out: &mut [f64]) {
            out[0] = 1.0;
        }
        fn rhs(&mut self, _t: f64, _x: &[f64], _h: &dyn History, dx: &mut [f64]) {
            dx[0] = 1.0;
        }
        fn after_step(&mut self, t: f64, x: &mut [f64]) -> bool {
            if t > 1.0 {
                x[0] = f64::INFINITY;
                return true;
            }
            false
        }
    }
    for method in [Method::DormandPrince45, Method::Rodas4] {
        let opts = Options {
            method,
            ..Options::default()
        };
        let sol = solve(&mut NanUpdate, 0.0, 3.0, &[], &opts);
        assert!(
            matches!(sol.outcome, Outcome::Diverged { t, cause: DivergenceCause::NonFinite } if t > 1.0),
            "{method:?}: {:?}",
            sol.outcome
        );
    }

    struct NanStart;
    impl DdeProblem for NanStart {
        fn dim(&self) -> usize {
            1
        }
        fn delays(&self) -> Vec<f64> {
            Vec::new()
        }
        fn initial_history(&self, _t: f64, out: &mut [f64]) {
            out[0] = f64::NAN;
        }
        fn rhs(&mut self, _t: f64, _x: &[f64], _h: &dyn History, dx: &mut [f64]) {
            dx[0] = 0.0;
        }
    }
    let sol = solve(&mut NanStart, 0.0, 1.0, &[0.0, 1.0], &Options::default());
    assert_eq!(
        sol.outcome,
        Outcome::Diverged {
            t: 0.0,
            cause: DivergenceCause::NonFinite
        }
    );
}

/// A running maximum of y = sin t kept as state component m by `after_step`: it is honoured
/// (m ends at the largest sin over the step ends, which is within h_max²/2 of 1), never
/// decreases in the output, the output at a step end holds the updated state, and every update
/// before t_end costs one fresh first-stage evaluation instead of the FSAL reuse.
#[test]
fn after_step_running_max_is_honoured() {
    struct RunningMax {
        ends: Vec<f64>,
        updates: Vec<f64>,
    }
    impl DdeProblem for RunningMax {
        fn dim(&self) -> usize {
            2
        }
        fn delays(&self) -> Vec<f64> {
            Vec::new()
        }
        fn initial_history(&self, _t: f64, out: &mut [f64]) {
            out.copy_from_slice(&[0.0, 0.0]);
        }
        fn rhs(&mut self, t: f64, _x: &[f64], _h: &dyn History, dx: &mut [f64]) {
            dx[0] = t.cos();
            dx[1] = 0.0;
        }
        fn after_step(&mut self, t: f64, x: &mut [f64]) -> bool {
            self.ends.push(t);
            if x[0] > x[1] {
                x[1] = x[0];
                self.updates.push(t);
                return true;
            }
            false
        }
    }
    let opts = Options {
        h_max: 0.01,
        rtol: 1e-10,
        atol: 1e-12,
        ..Options::default()
    };
    let mut p = RunningMax {
        ends: Vec::new(),
        updates: Vec::new(),
    };
    let grid = uniform_grid(0.0, 4.0, 0.05);
    let sol = solve(&mut p, 0.0, 4.0, &grid, &opts);
    assert_eq!(sol.outcome, Outcome::Completed);
    let m: Vec<f64> = sol.component(1).collect();
    assert!(m.windows(2).all(|w| w[1] >= w[0]));
    let best = p.ends.iter().map(|t| t.sin()).fold(0.0, f64::max);
    assert!(
        (m[m.len() - 1] - best).abs() < 1e-9,
        "{} vs {best}",
        m[m.len() - 1]
    );
    assert!(1.0 - best <= 0.5 * 0.01f64.powi(2));
    // At an output time that is a step end, the output holds the updated state: m = max(m, y).
    for (k, t) in sol.t.iter().enumerate() {
        if p.ends.contains(t) {
            assert!(sol.state(k)[1] >= sol.state(k)[0]);
        }
    }
    // Evaluations: first stage + starting step + 6 per step + one per update before t_end.
    let s = sol.stats;
    let fresh = p.updates.iter().filter(|t| **t < 4.0).count();
    assert_eq!(s.rejected, 0);
    assert_eq!(s.rhs_evals, 2 + 6 * s.accepted + fresh, "{s:?}");
    assert!(fresh > 100);
}

/// A discrete update is recorded in the dense history: m jumps from 0 to 1 at the breakpoint
/// t = 1, and z' = m(t − 0.5) integrates to t_end − 0.5 − 1 = 1.5. The step landing on 1.5 reads
/// m(1) as its left limit 0, the steps after it read 1.
#[test]
fn history_records_discrete_jumps() {
    struct Jump {
        t_jump: Option<f64>,
    }
    impl DdeProblem for Jump {
        fn dim(&self) -> usize {
            2
        }
        fn delays(&self) -> Vec<f64> {
            vec![0.5]
        }
        fn initial_history(&self, _t: f64, out: &mut [f64]) {
            out.fill(0.0);
        }
        fn rhs(&mut self, t: f64, _x: &[f64], h: &dyn History, dx: &mut [f64]) {
            dx[0] = 0.0;
            dx[1] = h.component(t - 0.5, 0);
        }
        fn after_step(&mut self, t: f64, x: &mut [f64]) -> bool {
            if t >= 1.0 && self.t_jump.is_none() {
                self.t_jump = Some(t);
                x[0] = 1.0;
                return true;
            }
            false
        }
    }
    let mut p = Jump { t_jump: None };
    let opts = Options {
        breakpoints: vec![1.0, 1.5],
        ..Options::default()
    };
    let sol = solve(&mut p, 0.0, 3.0, &[3.0], &opts);
    assert_eq!(sol.outcome, Outcome::Completed);
    assert_eq!(p.t_jump, Some(1.0));
    assert!((sol.x[1] - 1.5).abs() < 1e-9, "z(3) = {}", sol.x[1]);
}

/// On a long horizon with a short delay, the stored history stays bounded by the steps that fit
/// in one delay window, far below the number of steps taken.
#[test]
fn history_memory_is_bounded_by_the_delay() {
    let d = 0.05;
    let mut p = logged(MinusDelayed { tau: d });
    let opts = Options {
        rtol: 1e-9,
        atol: 1e-12,
        ..Options::default()
    };
    let sol = solve(&mut p, 0.0, 200.0, &[200.0], &opts);
    assert_eq!(sol.outcome, Outcome::Completed);
    let ends = &p.ends;
    // Steps alive right after pushing the step ending at ends[k]: those ending at or after
    // ends[k − 1] − d, plus the new one.
    let mut window_max = 0;
    let mut lo = 0;
    for k in 1..ends.len() {
        while ends[lo] < ends[k - 1] - d {
            lo += 1;
        }
        window_max = window_max.max(k - lo + 1);
    }
    let peak = sol.stats.peak_history_steps;
    assert!(peak <= window_max + 1, "peak {peak}, window {window_max}");
    assert!(sol.stats.accepted > 50 * peak, "{:?}", sol.stats);
}

/// The same problem solved twice gives bit-identical results.
#[test]
fn deterministic() {
    let grid = uniform_grid(0.0, 20.0, 0.1);
    let a = solve(
        &mut MinusDelayed { tau: 1.0 },
        0.0,
        20.0,
        &grid,
        &Options::default(),
    );
    let b = solve(
        &mut MinusDelayed { tau: 1.0 },
        0.0,
        20.0,
        &grid,
        &Options::default(),
    );
    assert_eq!(a, b);
}

/// Stop conditions other than divergence: the step limit and step-size underflow.
#[test]
fn max_steps_and_underflow() {
    let opts = Options {
        max_steps: 10,
        h_max: 0.01,
        ..Options::default()
    };
    let sol = solve(&mut Growth, 0.0, 1.0, &[], &opts);
    assert!(matches!(sol.outcome, Outcome::MaxStepsReached { t } if (t - 0.1).abs() < 1e-12));
    assert_eq!(sol.stats.accepted + sol.stats.rejected, 10);

    /// x' = −1000 (x − cos t): stiff, so a first step of 0.5 is rejected and the proposed
    /// 0.1 is below h_min = 0.2.
    struct Stiff;
    impl DdeProblem for Stiff {
        fn dim(&self) -> usize {
            1
        }
        fn delays(&self) -> Vec<f64> {
            Vec::new()
        }
        fn initial_history(&self, _t: f64, out: &mut [f64]) {
            out[0] = 0.0;
        }
        fn rhs(&mut self, t: f64, x: &[f64], _h: &dyn History, dx: &mut [f64]) {
            dx[0] = -1000.0 * (x[0] - t.cos());
        }
    }
    let opts = Options {
        h_init: Some(0.5),
        h_min: 0.2,
        ..Options::default()
    };
    let sol = solve(&mut Stiff, 0.0, 1.0, &[], &opts);
    assert_eq!(sol.outcome, Outcome::StepSizeUnderflow { t: 0.0, h: 0.1 });
    assert_eq!(sol.stats.rejected, 1);
}

/// Bad inputs are refused with a typed error before anything is integrated.
#[test]
fn invalid_inputs_are_refused() {
    let refuse = |p: &mut dyn DdeProblem, t0: f64, t1: f64, grid: &[f64], o: &Options| {
        let sol = solve(p, t0, t1, grid, o);
        assert!(sol.t.is_empty() && sol.stats.rhs_evals == 0);
        match sol.outcome {
            Outcome::InvalidInput(e) => e,
            other => panic!("accepted: {other:?}"),
        }
    };
    let ok = Options::default();
    let e = refuse(&mut Growth, 1.0, 0.0, &[], &ok);
    assert!(matches!(e, InputError::Interval { .. }));
    let e = refuse(&mut Growth, 0.0, 1.0, &[0.5, 0.2], &ok);
    assert!(matches!(e, InputError::OutputTime { index: 1, .. }));
    let e = refuse(&mut Growth, 0.0, 1.0, &[1.5], &ok);
    assert!(matches!(e, InputError::OutputTime { index: 0, .. }));
    let e = refuse(&mut MinusDelayed { tau: -1.0 }, 0.0, 1.0, &[], &ok);
    assert!(matches!(e, InputError::Delay { index: 0, .. }));
    let bad = Options {
        rtol: -1.0,
        ..Options::default()
    };
    assert!(matches!(
        refuse(&mut Growth, 0.0, 1.0, &[], &bad),
        InputError::Tolerance { .. }
    ));
    let bad = Options {
        method: Method::Rk4 { h: 0.0 },
        ..Options::default()
    };
    assert!(matches!(
        refuse(&mut Growth, 0.0, 1.0, &[], &bad),
        InputError::Setting { .. }
    ));
    let bad = Options {
        breakpoints: vec![f64::NAN],
        ..Options::default()
    };
    assert!(bad.validate().is_err());
    assert!(!e.to_string().is_empty());
}
