//! The nonlinear scalar L1-adaptive closed loop of Sec 3.3, (3.19)–(3.25), as a
//! [`DdeProblem`] in `z = (x, x̂, θ̂, u_ad)` with the input delay τ:
//!
//! - plant (3.19) with u = −k_m x + u_ad (3.20): `x' = a x + b(−k_m x(t−τ) + u_ad(t−τ) + θ x)`
//!   (3.21);
//! - state predictor (3.22): `x̂' = a_m x̂ + b(θ̂ x + u_ad)`, a_m = a − b k_m;
//! - adaptive law (3.23): `θ̂' = −Γ x b (x̂ − x)`;
//! - first-order filter C(s) = ω/(s + ω) of (3.24): `u_ad' = −ω u_ad + ω(k_g x_d − θ̂ x)`.
//!
//! Its equilibrium is `z_ss = (x*, x*, θ, k_g x_d − θ x*)` with `x* = −b k_g x_d / a_m`, i.e.
//! (1, 1, 0.1, 0.9) for the values of Sec 3.3; linearised there it is (3.26)–(3.27).

use lacs_dde::{DdeProblem, History};

/// Constants of (3.19)–(3.24).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScalarL1Params {
    /// Plant coefficient a.
    pub a: f64,
    /// Input gain b.
    pub b: f64,
    /// Feedback gain k_m (a_m = a − b k_m).
    pub k_m: f64,
    /// The unknown plant parameter θ.
    pub theta: f64,
    /// Feed-forward gain k_g.
    pub k_g: f64,
    /// Constant desired state x_d.
    pub x_d: f64,
    /// Adaptive gain Γ.
    pub gamma: f64,
    /// Filter bandwidth ω (rad/s).
    pub omega: f64,
    /// Input delay τ (s).
    pub tau: f64,
}

impl ScalarL1Params {
    /// The values of Sec 3.3 (a = b = 1, a_m = −1 so k_m = 2, θ = 0.1, k_g = 1, x_d = 1) with
    /// the given Γ, ω (rad/s) and τ (s).
    pub fn sec_3_3(gamma: f64, omega: f64, tau: f64) -> Self {
        Self {
            a: 1.0,
            b: 1.0,
            k_m: 2.0,
            theta: 0.1,
            k_g: 1.0,
            x_d: 1.0,
            gamma,
            omega,
            tau,
        }
    }

    /// The reference-model pole a_m = a − b k_m.
    pub fn a_m(&self) -> f64 {
        self.a - self.b * self.k_m
    }

    /// The equilibrium `z_ss = (x*, x*, θ, k_g x_d − θ x*)`, `x* = −b k_g x_d / a_m`
    /// ((1, 1, 0.1, 0.9) in Sec 3.3).
    pub fn steady_state(&self) -> [f64; 4] {
        let x = -self.b * self.k_g * self.x_d / self.a_m();
        [x, x, self.theta, self.k_g * self.x_d - self.theta * x]
    }

    /// The right-hand side h(z(t), z(t − τ)) of (3.25), reading only x and u_ad of the delayed
    /// state.
    pub fn rhs(&self, z: &[f64; 4], x_delayed: f64, u_ad_delayed: f64) -> [f64; 4] {
        let [x, xh, th, u] = *z;
        [
            self.a * x + self.b * (-self.k_m * x_delayed + u_ad_delayed + self.theta * x),
            self.a_m() * xh + self.b * (th * x + u),
            -self.gamma * x * self.b * (xh - x),
            -self.omega * u + self.omega * (self.k_g * self.x_d - th * x),
        ]
    }
}

/// The closed loop (3.25) from a constant initial history `z0` (for t ≤ 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScalarL1Loop {
    /// The constants.
    pub params: ScalarL1Params,
    /// Initial history and state.
    pub z0: [f64; 4],
}

impl ScalarL1Loop {
    /// The loop started at the steady state with x (and x̂) offset by `dx`, the "initial
    /// condition close to the desired steady-state value of 1" of Fig 3.8.
    pub fn near_steady_state(params: ScalarL1Params, dx: f64) -> Self {
        let mut z0 = params.steady_state();
        z0[0] += dx;
        z0[1] += dx;
        Self { params, z0 }
    }
}

impl DdeProblem for ScalarL1Loop {
    fn dim(&self) -> usize {
        4
    }

    fn delays(&self) -> Vec<f64> {
        vec![self.params.tau]
    }

    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.z0);
    }

    fn rhs(&mut self, t: f64, x: &[f64], history: &dyn History, dx: &mut [f64]) {
        let z = [x[0], x[1], x[2], x[3]];
        // a zero delay reads the current state (the solver ignores zero delays)
        let (xd, ud) = if self.params.tau > 0.0 {
            let s = t - self.params.tau;
            (history.component(s, 0), history.component(s, 3))
        } else {
            (z[0], z[3])
        };
        let f = self.params.rhs(&z, xd, ud);
        dx.copy_from_slice(&f);
    }
}
