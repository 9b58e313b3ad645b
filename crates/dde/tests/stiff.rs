//! The Rosenbrock method (`Method::Rodas4`) on stiff problems against reference values: Van der
//! Pol at μ = 1000 and Robertson's chemical kinetics (both from the Test Set for IVP Solvers of
//! Mazzia et al.), a stiff linear DDE against its method-of-steps solution, its observed order of
//! convergence, and the delay machinery it shares with DOPRI5.

mod common;

use common::{
    Estimate, MinusDelayed, eval_pieces, method_of_steps, minus_delayed_series,
    smooth_fixed_step_error,
};
use lacs_dde::{DdeProblem, History, Method, Options, Outcome, solve, uniform_grid};

fn rodas(rtol: f64, atol: f64) -> Options {
    Options {
        method: Method::Rodas4,
        rtol,
        atol,
        ..Options::default()
    }
}

/// Van der Pol, y1' = y2, y2' = μ (1 − y1²) y2 − y1, μ = 1000, y(0) = (2, 0) on [0, 2000].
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

/// Test-set reference y(2000) of [`VanDerPol`].
const VDP_REF: [f64; 2] = [1.706_167_732_170_469, -0.892_809_701_024_812_5e-3];

/// Van der Pol at μ = 1000 over two relaxation periods: y(2000) matches the test-set reference,
/// to 1e-4 relative at rtol 1e-6 and to 1e-6 at rtol 1e-8, in a few thousand steps. (The fast
/// jumps make y2 reach ±1e3 while the slow phases have y2 ≈ 1e-3, so the explicit DOPRI5 needs
/// steps of order 1/μ throughout: it is run with a step cap that it exhausts.)
#[test]
fn van_der_pol_mu_1000_matches_reference() {
    for (rtol, limit) in [(1e-6, 1e-4), (1e-8, 1e-6)] {
        let sol = solve(&mut VanDerPol, 0.0, 2000.0, &[2000.0], &rodas(rtol, rtol));
        assert_eq!(sol.outcome, Outcome::Completed, "rtol {rtol}");
        let y = sol.state(0);
        for (a, b) in y.iter().zip(VDP_REF) {
            let rel = (a - b).abs() / b.abs();
            assert!(rel < limit, "rtol {rtol}: {a} vs {b} (rel {rel:e})");
        }
        assert!(sol.stats.accepted < 20_000, "{:?}", sol.stats);
    }
    let capped = Options {
        rtol: 1e-6,
        atol: 1e-6,
        max_steps: 200_000,
        ..Options::default()
    };
    let sol = solve(&mut VanDerPol, 0.0, 2000.0, &[2000.0], &capped);
    assert!(
        matches!(sol.outcome, Outcome::MaxStepsReached { t } if t < 2000.0),
        "{:?}",
        sol.outcome
    );
}

/// Robertson's reactions, y1' = −0.04 y1 + 10⁴ y2 y3, y3' = 3·10⁷ y2², y2' = −y1' − y3',
/// y(0) = (1, 0, 0).
struct Robertson;

impl DdeProblem for Robertson {
    fn dim(&self) -> usize {
        3
    }
    fn delays(&self) -> Vec<f64> {
        Vec::new()
    }
    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out.copy_from_slice(&[1.0, 0.0, 0.0]);
    }
    fn rhs(&mut self, _t: f64, y: &[f64], _h: &dyn History, dx: &mut [f64]) {
        dx[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
        dx[2] = 3e7 * y[1] * y[1];
        dx[1] = -dx[0] - dx[2];
    }
}

/// Robertson up to t = 10¹¹ (eigenvalues down to −10⁴ while the solution evolves on a
/// logarithmic time scale) at rtol 1e-7, atol 1e-14: y(10¹¹) matches the test-set reference (y1,
/// y3 to 1e-9 absolute, y2 ≈ 8·10⁻¹⁴ to a tenth of atol), the linear invariant y1 + y2 + y3 = 1 holds to 1e-12 (a Rosenbrock step
/// preserves linear invariants up to rounding, even with a finite-difference Jacobian whose
/// columns sum to zero), in fewer than 10⁵ steps (62 095 measured; 10¹¹ s at the explicit
/// stability limit |λ| h ≤ 3.3 with |λ| ≈ 10⁴ would be 3·10¹⁴ steps).
#[test]
fn robertson_matches_reference_to_1e11() {
    let reference = [
        0.208_334_014_970_125_5e-7,
        0.833_336_077_033_471_3e-13,
        0.999_999_979_166_505,
    ];
    let opts = Options {
        h_init: Some(1e-6),
        ..rodas(1e-7, 1e-14)
    };
    let times = [1e-2, 1.0, 1e4, 1e11];
    let sol = solve(&mut Robertson, 0.0, 1e11, &times, &opts);
    assert_eq!(sol.outcome, Outcome::Completed);
    for (k, t) in times.iter().enumerate() {
        let sum: f64 = sol.state(k).iter().sum();
        assert!((sum - 1.0).abs() < 1e-12, "t = {t}: sum {sum}");
    }
    let y = sol.state(3);
    assert!((y[0] - reference[0]).abs() < 1e-9, "y1 {}", y[0]);
    assert!((y[2] - reference[2]).abs() < 1e-9, "y3 {}", y[2]);
    assert!((y[1] - reference[1]).abs() < 1e-15, "y2 {}", y[1]);
    assert!(sol.stats.accepted < 100_000, "{:?}", sol.stats);
}

/// x'(t) = −a x(t) + c x(t − 1), x = 1 for t ≤ 0, with a = 10⁵, c = 5·10⁴: stiff and
/// delay-independently stable.
struct StiffLinearDde;

const A: f64 = 1e5;
const C: f64 = 5e4;

impl DdeProblem for StiffLinearDde {
    fn dim(&self) -> usize {
        1
    }
    fn delays(&self) -> Vec<f64> {
        vec![1.0]
    }
    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out[0] = 1.0;
    }
    fn rhs(&mut self, t: f64, x: &[f64], h: &dyn History, dx: &mut [f64]) {
        dx[0] = -A * x[0] + C * h.component(t - 1.0, 0);
    }
}

/// The method of steps for [`StiffLinearDde`]: on [k, k + 1], with s = t − k,
/// x_k(s) = α_k + β_k(s) e^{−a s} where α_k = (c/a) α_{k−1}, β_k' = c β_{k−1},
/// β_k(0) = x_{k−1}(1) − α_k, starting from the history α_{−1} = 1, β_{−1} = 0. Returns
/// (α_k, coefficients of β_k in ascending powers of s) for k = 0..n.
fn stiff_method_of_steps(n: usize) -> Vec<(f64, Vec<f64>)> {
    let mut pieces = Vec::with_capacity(n);
    let (mut alpha, mut beta) = (1.0, vec![0.0]);
    for _ in 0..n {
        let end = alpha + beta.iter().sum::<f64>() * (-A).exp();
        let next_alpha = C / A * alpha;
        let mut next_beta = vec![end - next_alpha];
        for (j, b) in beta.iter().enumerate() {
            next_beta.push(C * b / (j as f64 + 1.0));
        }
        pieces.push((next_alpha, next_beta.clone()));
        alpha = next_alpha;
        beta = next_beta;
    }
    pieces
}

fn eval_stiff(pieces: &[(f64, Vec<f64>)], t: f64) -> f64 {
    let k = (t.floor() as usize).min(pieces.len() - 1);
    let s = t - k as f64;
    let (alpha, beta) = &pieces[k];
    alpha + beta.iter().rev().fold(0.0, |acc, b| acc * s + b) * (-A * s).exp()
}

/// The stiff linear DDE on [0, 5] matches its method-of-steps solution to 1e-6 at rtol 1e-8 on
/// a grid unrelated to the steps (dense history and output), with at least 20 times fewer steps
/// than DOPRI5 at the same tolerance, whose steps are stability-limited (|λ| h ≤ 3.3).
#[test]
fn stiff_linear_dde_matches_method_of_steps() {
    let pieces = stiff_method_of_steps(5);
    assert!((eval_stiff(&pieces, 1.0 - 1e-12) - eval_stiff(&pieces, 1.0)).abs() < 1e-9);
    let grid = uniform_grid(0.0, 5.0, 0.0137);
    let sol = solve(&mut StiffLinearDde, 0.0, 5.0, &grid, &rodas(1e-8, 1e-8));
    assert_eq!(sol.outcome, Outcome::Completed);
    let worst = sol
        .t
        .iter()
        .zip(sol.component(0))
        .map(|(t, x)| (x - eval_stiff(&pieces, *t)).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "max error {worst:e}");
    let explicit = Options {
        rtol: 1e-8,
        atol: 1e-8,
        ..Options::default()
    };
    let dp5 = solve(&mut StiffLinearDde, 0.0, 5.0, &grid, &explicit);
    assert_eq!(dp5.outcome, Outcome::Completed);
    assert!(
        20 * sol.stats.accepted < dp5.stats.accepted,
        "RODAS {:?}, DOPRI5 {:?}",
        sol.stats,
        dp5.stats
    );
}

/// x'(t) = −x(t − 1) against the exact rational method-of-steps solution at rtol 1e-10: within
/// 1e-8 everywhere on [0, 5], at step ends and in between.
#[test]
fn rodas_matches_method_of_steps_on_minus_delayed() {
    let pieces = method_of_steps(5);
    let grid = uniform_grid(0.0, 5.0, 0.01);
    let sol = solve(
        &mut MinusDelayed { tau: 1.0 },
        0.0,
        5.0,
        &grid,
        &rodas(1e-10, 1e-10),
    );
    assert_eq!(sol.outcome, Outcome::Completed);
    let worst = sol
        .t
        .iter()
        .zip(sol.component(0))
        .map(|(t, x)| (x - eval_pieces(&pieces, *t)).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-8, "max error {worst:e}");
}

/// A delay of 1e-3, far shorter than the steps: the overlapping steps are iterated with RODAS's
/// own continuous extension and stay within 10·rtol of the exact series on [0, 3].
#[test]
fn rodas_tiny_delay_inside_step_matches_exact() {
    let tau = 1e-3;
    let grid = uniform_grid(0.0, 3.0, 0.05);
    for rtol in [1e-6, 1e-8] {
        let sol = solve(
            &mut MinusDelayed { tau },
            0.0,
            3.0,
            &grid,
            &rodas(rtol, rtol),
        );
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
    }
}

/// Fixed-step error of the shared non-autonomous [`common::Smooth`] problem under RODAS (the
/// forcing makes f depend on t, so ∂f/∂t, the d_i terms of the method, is exercised).
fn fixed_step_error(h: f64, times: &[f64]) -> f64 {
    smooth_fixed_step_error(Method::Rodas4, Estimate::Absent, h, times)
}

/// RODAS is 4th order at the step ends (HNW II, Sec. IV.7) on a non-autonomous problem, and its
/// continuous extension (order 3, local error O(h⁴)) keeps the global error between the step ends
/// at order ≥ 3.
#[test]
fn rodas_observed_orders() {
    let hs = [0.1, 0.05, 0.025, 0.0125];
    let ends: Vec<f64> = hs
        .iter()
        .map(|&h| fixed_step_error(h, &uniform_grid(0.0, 4.0, 0.1)))
        .collect();
    for w in ends.windows(2) {
        let p = (w[0] / w[1]).log2();
        assert!((3.7..4.6).contains(&p), "step-end order {p} from {ends:?}");
    }
    let between: Vec<f64> = hs
        .iter()
        .map(|&h| fixed_step_error(h, &uniform_grid(0.0137, 3.9, 0.0311)))
        .collect();
    for w in between.windows(2) {
        let p = (w[0] / w[1]).log2();
        assert!(p > 2.8, "dense order {p} from {between:?}");
    }
}
