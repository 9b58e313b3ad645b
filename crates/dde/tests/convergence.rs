//! Observed order of convergence on a smooth ODE (no delay): RK4 ≈ 4, DOPRI5 ≈ 5 at fixed steps,
//! and DOPRI5's global error following the tolerance.

use lacs_dde::{DdeProblem, History, Method, Options, Outcome, solve};

/// A harmonic oscillator (x1, x2) = (cos t, −sin t) and a logistic x3 = 1/(1 + 9 e^{−t}).
struct Smooth;

impl DdeProblem for Smooth {
    fn dim(&self) -> usize {
        3
    }
    fn delays(&self) -> Vec<f64> {
        Vec::new()
    }
    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out.copy_from_slice(&[1.0, 0.0, 0.1]);
    }
    fn rhs(&mut self, _t: f64, x: &[f64], _h: &dyn History, dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -x[0];
        dx[2] = x[2] * (1.0 - x[2]);
    }
}

fn exact(t: f64) -> [f64; 3] {
    [t.cos(), -t.sin(), 1.0 / (1.0 + 9.0 * (-t).exp())]
}

/// Max error over the output times.
fn max_error(opts: &Options, times: &[f64]) -> f64 {
    let sol = solve(&mut Smooth, 0.0, 4.0, times, opts);
    assert_eq!(sol.outcome, Outcome::Completed);
    let mut worst: f64 = 0.0;
    for (k, t) in sol.t.iter().enumerate() {
        for (a, b) in sol.state(k).iter().zip(exact(*t)) {
            worst = worst.max((a - b).abs());
        }
    }
    worst
}

fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

/// DOPRI5 with huge tolerances and h_init = h_max = h takes fixed steps h.
fn dp5_fixed(h: f64) -> Options {
    Options {
        rtol: 1.0,
        atol: 1.0,
        h_init: Some(h),
        h_max: h,
        ..Options::default()
    }
}

/// Classic RK4 is 4th order at the step ends.
#[test]
fn rk4_observed_order_four() {
    let errors: Vec<f64> = [0.2, 0.1, 0.05]
        .iter()
        .map(|&h| {
            let opts = Options {
                method: Method::Rk4 { h },
                ..Options::default()
            };
            max_error(&opts, &[1.0, 2.0, 3.0, 4.0])
        })
        .collect();
    for p in orders(&errors) {
        assert!((3.8..4.2).contains(&p), "errors {errors:?}");
    }
}

/// The cubic Hermite output of RK4 between step ends is also 4th order.
#[test]
fn rk4_dense_output_order_four() {
    let errors: Vec<f64> = [0.2, 0.1, 0.05]
        .iter()
        .map(|&h| {
            let opts = Options {
                method: Method::Rk4 { h },
                ..Options::default()
            };
            max_error(&opts, &[0.97, 1.93, 3.01, 3.99])
        })
        .collect();
    for p in orders(&errors) {
        assert!((3.7..4.3).contains(&p), "errors {errors:?}");
    }
}

/// DOPRI5 (local extrapolation: the 5th-order solution is propagated) is 5th order at fixed
/// steps, at the step ends and through its continuous extension (local error O(h⁵) on top of an
/// O(h⁵) global error).
#[test]
fn dp5_observed_order_five() {
    let nodes: Vec<f64> = [0.4, 0.2, 0.1]
        .iter()
        .map(|&h| max_error(&dp5_fixed(h), &[1.2, 2.4, 3.2, 4.0]))
        .collect();
    for p in orders(&nodes) {
        assert!((4.7..5.4).contains(&p), "step-end errors {nodes:?}");
    }
    let dense: Vec<f64> = [0.4, 0.2, 0.1]
        .iter()
        .map(|&h| max_error(&dp5_fixed(h), &[0.97, 1.93, 3.01, 3.99]))
        .collect();
    for p in orders(&dense) {
        assert!((4.5..5.5).contains(&p), "dense errors {dense:?}");
    }
}

/// With step control, the global error follows the tolerance: it falls by at least 10× per 100×
/// tighter tolerance and stays within 100× the tolerance.
#[test]
fn dp5_error_follows_tolerance() {
    let times: Vec<f64> = (1..=40).map(|k| k as f64 * 0.1).collect();
    let mut previous = f64::INFINITY;
    for tol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let opts = Options {
            rtol: tol,
            atol: tol,
            ..Options::default()
        };
        let e = max_error(&opts, &times);
        assert!(e < 100.0 * tol, "tol {tol}: error {e:e}");
        assert!(
            e < previous / 10.0,
            "tol {tol}: error {e:e} after {previous:e}"
        );
        previous = e;
    }
}
