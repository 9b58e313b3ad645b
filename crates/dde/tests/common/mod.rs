//! Reference solutions shared by the integration tests.
#![allow(dead_code)]

use lacs_dde::{DdeProblem, History, Method, Options, Outcome, solve};

/// x'(t) = −x(t − τ), x(t) = 1 for t ≤ 0.
pub struct MinusDelayed {
    pub tau: f64,
}

impl DdeProblem for MinusDelayed {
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
}

/// An exact fraction p/q with q > 0, kept reduced.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ratio {
    p: i128,
    q: i128,
}

fn gcd(a: i128, b: i128) -> i128 {
    let (mut a, mut b) = (a.abs(), b.abs());
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a.max(1)
}

impl Ratio {
    pub fn new(p: i128, q: i128) -> Self {
        let g = gcd(p, q) * q.signum();
        Ratio { p: p / g, q: q / g }
    }
    pub fn add(self, o: Ratio) -> Ratio {
        let g = gcd(self.q, o.q);
        Ratio::new(self.p * (o.q / g) + o.p * (self.q / g), self.q / g * o.q)
    }
    pub fn neg(self) -> Ratio {
        Ratio::new(-self.p, self.q)
    }
    pub fn div_int(self, n: i128) -> Ratio {
        let g = gcd(self.p, n);
        Ratio::new(self.p / g, self.q * (n / g))
    }
    pub fn to_f64(self) -> f64 {
        self.p as f64 / self.q as f64
    }
}

/// The method of steps for x'(t) = −x(t − 1), x = 1 for t ≤ 0, in exact rational arithmetic:
/// on [k, k + 1] the solution is P_k(s), s = t − k, with P_{−1} = 1 and
/// P_k(s) = P_{k−1}(1) − ∫₀ˢ P_{k−1}(u) du. Returns the coefficients (ascending powers of s) of
/// P_0, …, P_{n−1}.
pub fn method_of_steps(n: usize) -> Vec<Vec<Ratio>> {
    let mut pieces: Vec<Vec<Ratio>> = Vec::with_capacity(n);
    let mut prev = vec![Ratio::new(1, 1)];
    for _ in 0..n {
        let end = prev.iter().fold(Ratio::new(0, 1), |acc, c| acc.add(*c));
        let mut next = vec![end];
        for (j, c) in prev.iter().enumerate() {
            next.push(c.neg().div_int(j as i128 + 1));
        }
        pieces.push(next.clone());
        prev = next;
    }
    pieces
}

/// Evaluates the method-of-steps solution at t ∈ [0, pieces.len()].
pub fn eval_pieces(pieces: &[Vec<Ratio>], t: f64) -> f64 {
    if t <= 0.0 {
        return 1.0;
    }
    let k = (t.floor() as usize).min(pieces.len() - 1);
    let s = t - k as f64;
    pieces[k]
        .iter()
        .rev()
        .fold(0.0, |acc, c| acc * s + c.to_f64())
}

/// Closed form of the same problem for any τ: x(t) = Σ_{k=0}^{n} (−1)^k (t − (k−1)τ)^k / k!
/// with n = ⌊t/τ⌋ + 1 (the terms with t − (k−1)τ ≤ 0 vanish except at the boundary).
pub fn minus_delayed_series(t: f64, tau: f64) -> f64 {
    if t <= 0.0 {
        return 1.0;
    }
    let n = (t / tau).floor() as usize + 1;
    let mut sum = 0.0;
    for k in 0..=n {
        let u = t - (k as f64 - 1.0) * tau;
        if u <= 0.0 {
            continue;
        }
        let mut term = 1.0;
        for j in 1..=k {
            term *= u / j as f64;
        }
        sum += if k % 2 == 0 { term } else { -term };
    }
    sum
}

/// Which Jacobian estimate [`Smooth`] hands a Rosenbrock–W method.
#[derive(Clone, Copy, Debug)]
pub enum Estimate {
    /// No stiff blocks: forward differences (the exact Jacobian, up to rounding).
    Absent,
    /// One block, all zeros: the W-method becomes an explicit 3rd-order Runge–Kutta method.
    Zero,
    /// One block holding a fixed matrix unrelated to ∂f/∂x.
    Unrelated,
}

/// A non-autonomous harmonic oscillator and a logistic with exact solution [`smooth_exact`]:
/// the forcing x1 − cos t vanishes on the solution but makes f depend on t.
pub struct Smooth(pub Estimate);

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
    fn rhs(&mut self, t: f64, x: &[f64], _h: &dyn History, dx: &mut [f64]) {
        dx[0] = x[1] + (x[0] - t.cos());
        dx[1] = -x[0];
        dx[2] = x[2] * (1.0 - x[2]);
    }
    fn stiff_blocks(&self) -> Vec<std::ops::Range<usize>> {
        match self.0 {
            Estimate::Absent => Vec::new(),
            Estimate::Zero | Estimate::Unrelated => std::iter::once(0..3).collect(),
        }
    }
    fn jacobian_estimate(&mut self, _t: f64, _x: &[f64], _h: &dyn History, j: &mut [f64]) {
        if let Estimate::Unrelated = self.0 {
            j.copy_from_slice(&[-3.0, 0.5, 0.0, 2.0, -1.0, 0.25, 0.0, 0.7, -2.0]);
        }
    }
}

/// The solution of [`Smooth`]: (cos t, −sin t, 1/(1 + 9e^{−t})).
pub fn smooth_exact(t: f64) -> [f64; 3] {
    [t.cos(), -t.sin(), 1.0 / (1.0 + 9.0 * (-t).exp())]
}

/// Max error of [`Smooth`] on [0, 4] over the output times, integrated by `method` with fixed
/// steps h (huge tolerances, h_init = h_max = h).
pub fn smooth_fixed_step_error(method: Method, estimate: Estimate, h: f64, times: &[f64]) -> f64 {
    let opts = Options {
        method,
        rtol: 1.0,
        atol: 1.0,
        h_init: Some(h),
        h_max: h,
        ..Options::default()
    };
    let sol = solve(&mut Smooth(estimate), 0.0, 4.0, times, &opts);
    assert_eq!(sol.outcome, Outcome::Completed);
    let mut worst: f64 = 0.0;
    for (k, t) in sol.t.iter().enumerate() {
        for (a, b) in sol.state(k).iter().zip(smooth_exact(*t)) {
            worst = worst.max((a - b).abs());
        }
    }
    worst
}
