//! Reference solutions shared by the integration tests.
#![allow(dead_code)]

use lacs_dde::{DdeProblem, History};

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
