//! The Rosenbrock–W method (`Method::RosenbrockW`, ROS34PW2) and the automatic DOPRI5 ↔ W
//! switching (`Method::Auto`): order 3 whatever the Jacobian estimate (the defining property of a
//! W-method), stiff problems against reference values, delays against the method of steps, and a
//! stiff mode that comes and goes, where `Auto` must switch both ways and beat DOPRI5.

mod common;

use common::{Estimate, MinusDelayed, eval_pieces, method_of_steps, smooth_fixed_step_error};
use lacs_dde::{DdeProblem, History, Method, Options, Outcome, solve, uniform_grid};

fn opts(method: Method, rtol: f64, atol: f64) -> Options {
    Options {
        method,
        rtol,
        atol,
        ..Options::default()
    }
}

/// Fixed-step error of [`Smooth`] under ROS34PW2.
fn fixed_step_error(estimate: Estimate, h: f64, times: &[f64]) -> f64 {
    smooth_fixed_step_error(Method::RosenbrockW, estimate, h, times)
}

/// ROS34PW2 is of order 3 at the step ends with the exact Jacobian, with none (W = 0) and with a
/// matrix unrelated to ∂f/∂x — the W-method property that lets a closed loop hand over only its
/// stiff block — and its continuous extension keeps order ≥ 2.8 between the step ends.
#[test]
fn order_three_with_any_jacobian_estimate() {
    let hs = [0.05, 0.025, 0.0125, 0.00625];
    for estimate in [Estimate::Absent, Estimate::Zero, Estimate::Unrelated] {
        let ends: Vec<f64> = hs
            .iter()
            .map(|&h| fixed_step_error(estimate, h, &uniform_grid(0.0, 4.0, 0.1)))
            .collect();
        for w in ends.windows(2) {
            let p = (w[0] / w[1]).log2();
            assert!(
                (2.8..3.6).contains(&p),
                "{estimate:?}: step-end order {p} from {ends:?}"
            );
        }
        let between: Vec<f64> = hs
            .iter()
            .map(|&h| fixed_step_error(estimate, h, &uniform_grid(0.0137, 3.9, 0.0311)))
            .collect();
        for w in between.windows(2) {
            let p = (w[0] / w[1]).log2();
            assert!(p > 2.8, "{estimate:?}: dense order {p} from {between:?}");
        }
    }
}

/// Van der Pol, y1' = y2, y2' = μ (1 − y1²) y2 − y1, μ = 1000, y(0) = (2, 0).
struct VanDerPol;

impl DdeProblem for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn delays(&self) -> Vec<f64> {
        Vec::new()
    }
    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out.copy_from_slice(&[2.0, 0.0]);
    }
    fn rhs(&mut self, _t: f64, x: &[f64], _h: &dyn History, dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = 1000.0 * (1.0 - x[0] * x[0]) * x[1] - x[0];
    }
}

/// Van der Pol at μ = 1000 on [0, 2000] with forward-difference Jacobians: y(2000) matches the
/// reference of the Test Set for IVP Solvers (Mazzia et al.) to 1e-4 relative at rtol 1e-7, in
/// far fewer steps than the explicit method could take (its steps would be of order 1/μ).
#[test]
fn van_der_pol_mu_1000_matches_reference() {
    let reference = [1.706_167_732_170_469, -0.892_809_701_024_812_5e-3];
    let sol = solve(
        &mut VanDerPol,
        0.0,
        2000.0,
        &[2000.0],
        &opts(Method::RosenbrockW, 1e-7, 1e-7),
    );
    assert_eq!(sol.outcome, Outcome::Completed);
    for (a, b) in sol.state(0).iter().zip(reference) {
        let rel = (a - b).abs() / b.abs();
        assert!(rel < 1e-4, "{a} vs {b} (rel {rel:e})");
    }
    assert!(sol.stats.accepted < 60_000, "{:?}", sol.stats);
    assert_eq!(sol.stats.jacobians, sol.stats.accepted);
}

/// x'(t) = −x(t − 1) against the exact method-of-steps solution at rtol 1e-10: within 1e-8 on
/// [0, 5] for the W-method and for `Auto` (which, without an estimate, is DOPRI5).
#[test]
fn delayed_problem_matches_method_of_steps() {
    let pieces = method_of_steps(5);
    let grid = uniform_grid(0.0, 5.0, 0.01);
    for method in [Method::RosenbrockW, Method::Auto] {
        let sol = solve(
            &mut MinusDelayed { tau: 1.0 },
            0.0,
            5.0,
            &grid,
            &opts(method, 1e-10, 1e-10),
        );
        assert_eq!(sol.outcome, Outcome::Completed);
        let worst = sol
            .t
            .iter()
            .zip(sol.component(0))
            .map(|(t, x)| (x - eval_pieces(&pieces, *t)).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-8, "{method:?}: max error {worst:e}");
        if method == Method::Auto {
            assert_eq!(sol.stats.switches, 0);
            assert_eq!(sol.stats.jacobians, 0);
        }
    }
}

/// A slow oscillator (x1, x2) driving a fast component x3 that is pulled towards x1 only while
/// x1 > 0.5, as an estimate is pulled back inside its projection band:
/// x3' = −a(x1)(x3 − x1) with a = 10⁵ for x1 > 0.5, else 0, x(0) = (1, 0, 0). The estimate is
/// the block of (x1, x2, x3) with the row of x3' (∂x3'/∂x1 = a, ∂x3'/∂x3 = −a), 0 elsewhere.
struct Intermittent {
    estimates: bool,
}

const RATE: f64 = 1e5;

fn rate(x1: f64) -> f64 {
    if x1 > 0.5 { RATE } else { 0.0 }
}

impl DdeProblem for Intermittent {
    fn dim(&self) -> usize {
        3
    }
    fn delays(&self) -> Vec<f64> {
        Vec::new()
    }
    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out.copy_from_slice(&[1.0, 0.0, 0.0]);
    }
    fn rhs(&mut self, _t: f64, x: &[f64], _h: &dyn History, dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -x[0];
        dx[2] = -rate(x[0]) * (x[2] - x[0]);
    }
    fn stiff_blocks(&self) -> Vec<std::ops::Range<usize>> {
        if self.estimates {
            std::iter::once(0..3).collect()
        } else {
            Vec::new()
        }
    }
    fn jacobian_estimate(&mut self, _t: f64, x: &[f64], _h: &dyn History, j: &mut [f64]) {
        j[6] = rate(x[0]);
        j[8] = -rate(x[0]);
    }
}

/// On [0, 20] (four stiff phases, where cos t > 0.5) `Auto` switches to the W-method inside
/// every stiff phase and back outside it, matches a RODAS reference at rtol 1e-10 to 1e-5, and
/// needs fewer than a tenth of the right-hand-side evaluations of DOPRI5, whose steps are held at
/// |λ|h ≤ 3.3 in the stiff phases.
#[test]
fn auto_switches_both_ways_and_beats_the_explicit_method() {
    let grid = uniform_grid(0.0, 20.0, 0.01);
    let run = |method: Method, estimates: bool, rtol: f64| {
        let sol = solve(
            &mut Intermittent { estimates },
            0.0,
            20.0,
            &grid,
            &opts(method, rtol, 1e-3 * rtol),
        );
        assert_eq!(sol.outcome, Outcome::Completed, "{method:?}");
        sol
    };
    let reference = run(Method::Rodas4, false, 1e-10);
    let auto = run(Method::Auto, true, 1e-7);
    let dp5 = run(Method::DormandPrince45, false, 1e-7);
    for sol in [&auto, &dp5] {
        let worst = (0..sol.t.len())
            .flat_map(|k| {
                let (a, b) = (sol.state(k), reference.state(k));
                (0..3).map(move |i| (a[i] - b[i]).abs())
            })
            .fold(0.0, f64::max);
        assert!(worst < 1e-5, "max error {worst:e}, {:?}", sol.stats);
    }
    assert!(
        (7..=9).contains(&auto.stats.switches),
        "switches {:?}",
        auto.stats
    );
    assert!(
        10 * auto.stats.rhs_evals < dp5.stats.rhs_evals,
        "Auto {:?} vs DOPRI5 {:?}",
        auto.stats,
        dp5.stats
    );
}

/// Overlapping stiff blocks are refused before the first step, naming the block.
#[test]
fn overlapping_stiff_blocks_are_invalid_input() {
    struct Overlap;
    impl DdeProblem for Overlap {
        fn dim(&self) -> usize {
            4
        }
        fn delays(&self) -> Vec<f64> {
            Vec::new()
        }
        fn initial_history(&self, _t: f64, out: &mut [f64]) {
            out.fill(1.0);
        }
        fn rhs(&mut self, _t: f64, x: &[f64], _h: &dyn History, dx: &mut [f64]) {
            dx.iter_mut().zip(x).for_each(|(d, v)| *d = -v);
        }
        fn stiff_blocks(&self) -> Vec<std::ops::Range<usize>> {
            vec![0..2, 1..3]
        }
    }
    for method in [Method::Auto, Method::RosenbrockW] {
        let sol = solve(&mut Overlap, 0.0, 1.0, &[1.0], &opts(method, 1e-6, 1e-9));
        let Outcome::InvalidInput(e) = &sol.outcome else {
            panic!("{method:?}: {:?}", sol.outcome);
        };
        assert!(e.to_string().contains("stiff block #1 = 1..3"), "{e}");
        assert!(sol.t.is_empty());
    }
}
