//! x'(t) = −x(t − 1), x = 1 for t ≤ 0, against its exact method-of-steps solution, and a tiny
//! delay (shorter than the steps) against the exact series.

mod common;

use common::{MinusDelayed, eval_pieces, method_of_steps, minus_delayed_series};
use lacs_dde::{Method, Options, Outcome, solve, uniform_grid};

fn tight() -> Options {
    Options {
        rtol: 1e-10,
        atol: 1e-10,
        ..Options::default()
    }
}

/// The exact reference itself: the rational method of steps and the closed-form series agree.
#[test]
fn reference_solutions_agree() {
    let pieces = method_of_steps(10);
    for k in 0..=200 {
        let t = k as f64 * 0.05;
        let a = eval_pieces(&pieces, t);
        let b = minus_delayed_series(t, 1.0);
        assert!((a - b).abs() < 1e-12, "t = {t}: {a} vs {b}");
    }
    // The known value x(10) ≈ 0.0202.
    assert!((eval_pieces(&pieces, 10.0) - 0.0202).abs() < 5e-5);
}

/// DP5 at rtol = atol = 1e-10 matches the exact solution to 1e-8 everywhere on [0, 5], at
/// step ends and in between (dense output on a grid unrelated to the steps).
#[test]
fn dp5_matches_method_of_steps_on_0_5() {
    let pieces = method_of_steps(10);
    for dt in [0.01, 0.37] {
        let grid = uniform_grid(0.0, 5.0, dt);
        let sol = solve(&mut MinusDelayed { tau: 1.0 }, 0.0, 5.0, &grid, &tight());
        assert_eq!(sol.outcome, Outcome::Completed);
        assert_eq!(sol.t, grid);
        let worst = sol
            .t
            .iter()
            .zip(sol.component(0))
            .map(|(t, x)| (x - eval_pieces(&pieces, *t)).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-8, "dt = {dt}: max error {worst:e}");
    }
}

/// The output grid does not change the steps taken.
#[test]
fn output_grid_independent_of_steps() {
    let a = solve(
        &mut MinusDelayed { tau: 1.0 },
        0.0,
        5.0,
        &uniform_grid(0.0, 5.0, 0.01),
        &tight(),
    );
    let b = solve(&mut MinusDelayed { tau: 1.0 }, 0.0, 5.0, &[2.5], &tight());
    assert_eq!(a.stats, b.stats);
    assert_eq!(b.t, vec![2.5]);
    assert_eq!(a.state(250), b.state(0));
}

/// x(10) ≈ 0.0202 (the value the only other Rust DDE crate gets wrong) to 1e-8.
#[test]
fn dp5_x_at_10() {
    let pieces = method_of_steps(10);
    let sol = solve(&mut MinusDelayed { tau: 1.0 }, 0.0, 10.0, &[10.0], &tight());
    assert_eq!(sol.outcome, Outcome::Completed);
    let exact = eval_pieces(&pieces, 10.0);
    assert!((sol.x[0] - exact).abs() < 1e-8, "{} vs {exact}", sol.x[0]);
    assert!((sol.x[0] - 0.0202).abs() < 5e-5);
}

/// Fixed-step RK4 with cubic Hermite history converges with order 4 on the DDE (h = 1/8, 1/16,
/// 1/32, so steps land on the breakpoints).
#[test]
fn rk4_order_four_on_dde() {
    let pieces = method_of_steps(10);
    let grid = uniform_grid(0.0, 5.0, 0.125);
    let errors: Vec<f64> = [0.125, 0.0625, 0.03125]
        .iter()
        .map(|&h| {
            let opts = Options {
                method: Method::Rk4 { h },
                ..Options::default()
            };
            let sol = solve(&mut MinusDelayed { tau: 1.0 }, 0.0, 5.0, &grid, &opts);
            assert_eq!(sol.outcome, Outcome::Completed);
            sol.t
                .iter()
                .zip(sol.component(0))
                .map(|(t, x)| (x - eval_pieces(&pieces, *t)).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(
            (3.7..4.3).contains(&order),
            "errors {errors:?}, order {order}"
        );
    }
}

/// A delay of 1e-3, far shorter than the steps DP5 takes at rtol 1e-8: the stages read the
/// current step, which is then iterated with its own continuous extension. The result stays
/// within 10·rtol of the exact series solution on [0, 3] while the steps are much longer than the
/// delay. (Extrapolating the previous step without iterating was measured at 8.7e-7 here, and
/// 2.7e-4 at rtol 1e-6: the error estimate cannot see the extrapolation error.)
#[test]
fn tiny_delay_inside_step_matches_exact() {
    let tau = 1e-3;
    let grid = uniform_grid(0.0, 3.0, 0.05);
    for rtol in [1e-6, 1e-8] {
        let opts = Options {
            rtol,
            atol: rtol,
            ..Options::default()
        };
        let sol = solve(&mut MinusDelayed { tau }, 0.0, 3.0, &grid, &opts);
        assert_eq!(sol.outcome, Outcome::Completed);
        let worst = sol
            .t
            .iter()
            .zip(sol.component(0))
            .map(|(t, x)| (x - minus_delayed_series(*t, tau)).abs())
            .fold(0.0, f64::max);
        assert!(worst < 10.0 * rtol, "rtol {rtol}: max error {worst:e}");
        let mean_step = 3.0 / sol.stats.accepted as f64;
        assert!(mean_step > 10.0 * tau, "mean step {mean_step}");
        // The overlapping steps were iterated: more than the 6 evaluations per attempted step
        // (plus the first stage, the starting-step estimate and re-evaluations at breakpoints).
        let attempts = sol.stats.accepted + sol.stats.rejected;
        assert!(
            sol.stats.rhs_evals > 6 * attempts + 2 + 5,
            "{:?}",
            sol.stats
        );
    }
}
