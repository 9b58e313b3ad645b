//! Helpers shared by the integration tests: a seeded generator, a plant-as-ODE adapter for
//! `lacs-dde`, peak-to-peak measurement, and the equation-plant specs of `tests/data`.
#![allow(dead_code)] // each test binary uses a different subset of these helpers

pub mod specs;

use lacs_dde::{DdeProblem, History, Options, Solution, solve};
use lacs_plants::Plant;

/// SplitMix64: a tiny seeded generator, enough for reproducible random states.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }
}

/// A state-feedback law u = control(t, x), written into u.
pub type Control<'a> = Box<dyn Fn(f64, &[f64], &mut [f64]) + 'a>;

/// A plant driven by a state-feedback law u = control(t, x) (zero for passive runs), as an ODE
/// for `lacs_dde::solve` (no delays).
pub struct PlantOde<'a, P: Plant> {
    pub plant: &'a P,
    pub x0: Vec<f64>,
    pub control: Control<'a>,
    u: Vec<f64>,
}

impl<'a, P: Plant> PlantOde<'a, P> {
    /// u ≡ 0.
    pub fn passive(plant: &'a P, x0: Vec<f64>) -> Self {
        Self::with_control(plant, x0, |_, _, u| u.fill(0.0))
    }

    pub fn with_control(
        plant: &'a P,
        x0: Vec<f64>,
        control: impl Fn(f64, &[f64], &mut [f64]) + 'a,
    ) -> Self {
        let u = vec![0.0; plant.input_dim()];
        Self {
            plant,
            x0,
            control: Box::new(control),
            u,
        }
    }
}

impl<P: Plant> DdeProblem for PlantOde<'_, P> {
    fn dim(&self) -> usize {
        self.plant.state_dim()
    }
    fn delays(&self) -> Vec<f64> {
        Vec::new()
    }
    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.x0);
    }
    fn rhs(&mut self, t: f64, x: &[f64], _h: &dyn History, dx: &mut [f64]) {
        (self.control)(t, x, &mut self.u);
        self.plant.rhs(t, x, &self.u, dx);
    }
}

/// Integrates on [0, t_end] with output every `dt`; panics unless the run completed.
pub fn integrate<P: Plant>(
    ode: &mut PlantOde<'_, P>,
    t_end: f64,
    dt: f64,
    rtol: f64,
    atol: f64,
) -> Solution {
    let grid = lacs_dde::uniform_grid(0.0, t_end, dt);
    let sol = solve(
        ode,
        0.0,
        t_end,
        &grid,
        &Options {
            rtol,
            atol,
            ..Default::default()
        },
    );
    assert!(sol.outcome.is_completed(), "{:?}", sol.outcome);
    sol
}

/// max − min of component i over the output points with t_from ≤ t ≤ t_to.
pub fn peak_to_peak(sol: &Solution, i: usize, t_from: f64, t_to: f64) -> f64 {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (k, &t) in sol.t.iter().enumerate() {
        if (t_from..=t_to).contains(&t) {
            let v = sol.state(k)[i];
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    hi - lo
}
