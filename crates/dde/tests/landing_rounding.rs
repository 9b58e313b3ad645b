//! Regression: steps of exactly h_max accumulate rounding, and the step that ends on a delay
//! breakpoint may have `target − t` one ulp above h_max; it must still land (found on the
//! Chapter 4 example at ε = 0.04, h_max = 5 ms: step-size underflow at t = 2ε).

use lacs_dde::{DdeProblem, History, Options, Outcome, solve};

struct Lag(f64);

impl DdeProblem for Lag {
    fn dim(&self) -> usize {
        1
    }
    fn delays(&self) -> Vec<f64> {
        vec![self.0]
    }
    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out[0] = 1.0;
    }
    fn rhs(&mut self, t: f64, x: &[f64], h: &dyn History, dx: &mut [f64]) {
        dx[0] = -x[0] + h.component(t - self.0, 0);
    }
}

#[test]
fn steps_of_h_max_land_on_delay_breakpoints_despite_rounding() {
    for (delay, h_max) in [
        (0.04, 0.005),
        (0.05, 0.005),
        (0.03, 0.001),
        (0.07, 0.01),
        (0.1, 0.02),
    ] {
        let opts = Options {
            h_max,
            rtol: 1e-6,
            atol: 1e-8,
            ..Default::default()
        };
        let sol = solve(&mut Lag(delay), 0.0, 1.0, &[1.0], &opts);
        assert_eq!(
            sol.outcome,
            Outcome::Completed,
            "delay {delay}, h_max {h_max}"
        );
        // x ≡ 1 is the exact solution for a constant unit history
        assert!((sol.state(0)[0] - 1.0).abs() < 1e-12);
    }
}
