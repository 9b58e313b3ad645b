//! # lacs-dde: an integrator for delay differential equations with constant delays
//!
//! Solves x'(t) = f(t, x(t), x(t − d_1), …, x(t − d_m)) on [t0, t_end] from an initial history
//! x(t), t ≤ t0. The right-hand side reads past states through a [`History`] handle, so it may
//! use any number of delays (per-edge communication delays read from a file, an input delay, a
//! predictor delay) and even distributed lookups, as long as every delay it uses is declared in
//! [`DdeProblem::delays`]. This crate knows nothing about control.
//!
//! ## Why it is hand-written
//!
//! The only Rust DDE crate (`differential-equations` 0.7) gives wrong answers on its adaptive
//! path (on x'(t) = −x(t − 1) its `dopri5` is off by 2 at t = 10) and fixes lags at compile
//! time. The method here is the textbook one (Bellen & Zennaro, *Numerical Methods for Delay
//! Differential Equations*, Ch. 3–4; Hairer–Nørsett–Wanner I, Sec. II.4–II.6 and II.17).
//!
//! ## Method
//!
//! * [`Method::DormandPrince45`]: Dormand–Prince 5(4), local extrapolation, FSAL, Hairer's PI
//!   step-size control (safety 0.9, β = 0.04, step ratio in [0.2, 10]) with an RMS error norm
//!   weighted by `atol + rtol · max(|x_n|, |x_{n+1}|)`, and Hairer's starting step. Each accepted
//!   step stores the 4th-order continuous extension of DOPRI5, which serves both delayed values
//!   and output sampling, so delayed values are as accurate as the steps.
//! * [`Method::Rk4`]: classic RK4 with a fixed step and a cubic Hermite continuous extension
//!   (one extra right-hand-side evaluation per step at the step end, reused as the next first
//!   stage), for comparisons.
//! * [`Method::Rodas4`]: RODAS 4(3) of Hairer & Wanner (HNW II, Sec. IV.7), an L-stable,
//!   stiffly accurate Rosenbrock method with 6 stages and 5 right-hand-side evaluations per step.
//!   ∂f/∂x and ∂f/∂t are formed by forward differences at the start of each step (dim + 1
//!   evaluations, kept across the step's rejected attempts) and E = I/(hγ) − J is factorised by a
//!   small hand-written dense LU (the systems have a few dozen unknowns, below the size where a
//!   linear-algebra crate pays off, and the factors live in preallocated storage). Step control
//!   is the code's: h / clamp(err^¼ / 0.9, 1/6, 5) with Gustafsson's predictive controller. Its
//!   3rd-order continuous extension is written into the same dense history, so delayed lookups,
//!   the iteration of steps longer than a delay, breakpoints, discrete updates and every
//!   [`Outcome`] work as for DOPRI5. Delayed terms are not in the Jacobian: they are explicit, read
//!   from the history. It pays when the steps of the explicit method are limited by stability
//!   (Van der Pol at μ = 1000, Robertson, x' = −10⁵ x + …); when fast but undamped dynamics
//!   limit the steps by accuracy, its Jacobian costs more than the steps it saves.
//! * [`Method::RosenbrockW`]: ROS34PW2 of Rang & Angermann (2005), a stiffly accurate,
//!   L-stable Rosenbrock–W method of order 3(2), 4 stages and 4 right-hand-side evaluations per
//!   step, with its 3rd-order continuous extension in the same dense history. A W-method keeps
//!   its order with *any* Jacobian approximation W (tested with the exact Jacobian, W = 0 and an
//!   unrelated matrix), so it takes the problem's [`DdeProblem::jacobian_estimate`] on the
//!   diagonal blocks it declares in [`DdeProblem::stiff_blocks`]: a closed loop hands over only
//!   its stiff blocks (the projection Jacobians of the adaptive laws, 3 × 3 each) and
//!   everything else is integrated explicitly. Each block is factorised on its own, so a step
//!   costs little more than its four evaluations and the cost grows with the number of blocks,
//!   not with the square of the state. Without blocks, W is formed by forward differences.
//! * [`Method::Auto`]: DOPRI5 with a stiffness test in the spirit of LSODA and of Hairer's
//!   DOPRI5 stiffness detection, here on the problem's own estimate: after every accepted DOPRI5
//!   step it evaluates ‖W‖∞; once h‖W‖∞ > 2 on two consecutive steps (DOPRI5's stability interval
//!   on the negative real axis ends near −3.3, so its steps are held by stability) ROS34PW2 takes
//!   over, and it hands back once h‖W‖∞ < 1 on five consecutive steps. Both methods share the
//!   dense history, so delays, breakpoints and discrete updates are unaffected by a switch.
//!   `Stats::switches` counts the hand-overs. On the ship sinusoid of Fig 2.5 (Γ = 10⁶, whose
//!   estimate rides its projection bound half the time) it needs 750 k evaluations where DOPRI5
//!   needs 2.86 M and RODAS, with its finite-difference Jacobians, 4.06 M, with the same metrics
//!   to 4 digits.//!
//! ## Delays shorter than the step
//!
//! When a stage asks for x(s) with s beyond the last accepted time t_n (a delay shorter than the
//! step), the first pass extrapolates the continuous extension of the last accepted step. The
//! history records that this happened, and the step is then iterated: its stages are recomputed
//! with the step's own continuous extension until the new state moves by less than 10⁻³ of the
//! tolerance (at most 8 passes; an adaptive step that does not settle is rejected and halved).
//! Extrapolation alone is not enough: the error estimate cannot see the extrapolation error,
//! and on x'(t) = −x(t − 10⁻³) it left errors 100–270 times the tolerance. Iterated, the errors
//! are at the tolerance (see the crate's tests). The very first step is never longer than the
//! smallest delay, so with delays alone it only reads the initial history.
//!
//! ## Breakpoints
//!
//! Steps land exactly (never step over) on the user breakpoints and on t0 + every sum of up to
//! [`Options::discontinuity_order`] delays inside the horizon, where the derivatives of x jump.
//! A step that would come within 1 % of a breakpoint is stretched onto it. After landing on a
//! breakpoint the first stage is re-evaluated instead of reused.
//!
//! ## History and memory
//!
//! Accepted steps live in a ring buffer; steps that ended more than the largest delay before the
//! present are dropped, so memory is bounded by the largest delay, not by the horizon, and the
//! ring's slots are reused once it reached its steady size (no allocation per step). How many
//! steps that is depends on the step size: a collapsing run can take steps far below `h_max`, so
//! [`Options::max_history_steps`] bounds them (a run that would hold more stops:
//! [`Outcome::HistoryLimitReached`]) and [`history_bytes`] gives the memory that bound allows. Lookups are
//! a binary search over the stored steps with a cached last-hit index. Because
//! [`DdeProblem::rhs`] takes the problem mutably, the history cannot call back into
//! [`DdeProblem::initial_history`] during a step: the initial history is tabulated once, before
//! the first step, on [t0 − max delay, t0] by quartic pieces refined until they match it to
//! min(10⁻¹² (1 + |x|), 10⁻³ (atol + rtol |x|)), which is exact for polynomial histories up to
//! degree 4. x(t0) is [`DdeProblem::initial_state`] and the history is right-continuous there
//! and at every discrete update made by [`DdeProblem::after_step`], except for the stages at the
//! end of a step: they integrate over the step, so a lookup exactly at t0 or at a discrete update
//! returns the value just before it (and the next step then starts from a fresh first stage).
//!
//! ## Streaming the output
//!
//! [`solve`] stores the samples of its output grid; [`solve_streaming`] hands them, in order, to
//! [`DdeProblem::output`] as the integration reaches them and stores nothing, so a long horizon
//! costs no memory (the closed loop of `lacs run` writes its rows to disk that way). Both take
//! the same steps and produce the same samples.
//!
//! ## Stop conditions
//!
//! Every stop is an [`Outcome`]: completed; diverged (monitor norm above
//! [`Options::divergence_bound`] after an accepted step, or any non-finite state or derivative);
//! step-size underflow; the delay history's limit reached; maximum number of steps; or invalid
//! input, refused before the first step.

mod breakpoints;
mod history;
mod lu;
mod options;
mod problem;
mod solution;
mod solver;
mod tableau;

pub use options::{InputError, Method, Options, history_bytes, history_step_bytes};
pub use problem::{DdeProblem, History};
pub use solution::{DivergenceCause, Outcome, Solution, Stats};
pub use solver::{Streamed, solve, solve_streaming};

/// Most points [`uniform_grid`] returns.
pub const MAX_GRID_POINTS: usize = 1 << 28;

/// Helper: uniform grid t0, t0+dt, ..., t_end (inclusive, robust to rounding).
///
/// Points are t0 + k·dt. t_end is the last point when (t_end − t0)/dt is an integer to within
/// 10⁻⁹ (it is then stored exactly as t_end); otherwise the last point is the largest grid point
/// below t_end. Empty for non-finite input, dt ≤ 0, t_end < t0, or more than
/// [`MAX_GRID_POINTS`] points. The same points as [`UniformGrid`] computes one at a time.
pub fn uniform_grid(t0: f64, t_end: f64, dt: f64) -> Vec<f64> {
    let grid = UniformGrid::new(t0, t_end, dt);
    (0..grid.len()).map(|k| grid.get(k)).collect()
}

/// The points of [`uniform_grid`] without storing them: the output grid of a streamed solve
/// ([`solve_streaming`]), whose memory does not grow with the number of points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformGrid {
    t0: f64,
    t_end: f64,
    dt: f64,
    /// Number of points (0 for an empty grid).
    points: usize,
    /// Whether the last point is t_end exactly.
    ends_on_grid: bool,
}

impl UniformGrid {
    /// The grid t0, t0 + dt, …, as [`uniform_grid`] defines it (empty in the same cases).
    pub fn new(t0: f64, t_end: f64, dt: f64) -> Self {
        let empty = Self {
            t0,
            t_end,
            dt,
            points: 0,
            ends_on_grid: false,
        };
        if !(t0.is_finite() && t_end.is_finite() && dt.is_finite() && dt > 0.0 && t_end >= t0) {
            return empty;
        }
        let ratio = (t_end - t0) / dt;
        let nearest = ratio.round();
        let (intervals, ends_on_grid) = if (ratio - nearest).abs() <= 1e-9 * nearest.max(1.0) {
            (nearest, true)
        } else {
            (ratio.floor(), false)
        };
        if intervals.is_nan() || intervals >= MAX_GRID_POINTS as f64 {
            return empty;
        }
        Self {
            points: intervals as usize + 1,
            ends_on_grid,
            ..empty
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points
    }

    /// Whether the grid has no point.
    pub fn is_empty(&self) -> bool {
        self.points == 0
    }

    /// Point `k` (`k < len()`): t0 + k·dt, at most t_end, and t_end exactly for the last point
    /// of a grid that ends on t_end.
    pub fn get(&self, k: usize) -> f64 {
        if self.ends_on_grid && k + 1 == self.points {
            self.t_end
        } else {
            (self.t0 + k as f64 * self.dt).min(self.t_end)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 0, 0.1, …, 1 has 11 points ending exactly at 1 despite 0.1 not being representable.
    #[test]
    fn uniform_grid_inclusive_and_exact_end() {
        let g = uniform_grid(0.0, 1.0, 0.1);
        assert_eq!(g.len(), 11);
        assert_eq!(g[10], 1.0);
        assert!((g[3] - 0.3).abs() < 1e-15);
        let g = uniform_grid(0.0, 1.05, 0.1);
        assert_eq!(g.len(), 11);
        assert!(g[10] < 1.05);
        assert!(uniform_grid(0.0, 1.0, 0.0).is_empty());
        assert!(uniform_grid(1.0, 0.0, 0.1).is_empty());
        assert_eq!(uniform_grid(2.0, 2.0, 0.1), vec![2.0]);
    }

    /// The lazy grid has the points of the stored one, bit for bit, on grids that end on t_end
    /// and on grids that do not.
    #[test]
    fn lazy_grid_matches_the_stored_one() {
        for (t0, t_end, dt) in [(0.0, 20.0, 0.005), (0.0, 1.05, 0.1), (0.3, 7.7, 0.013)] {
            let stored = uniform_grid(t0, t_end, dt);
            let lazy = UniformGrid::new(t0, t_end, dt);
            assert_eq!(lazy.len(), stored.len());
            assert!(
                stored
                    .iter()
                    .enumerate()
                    .all(|(k, t)| lazy.get(k).to_bits() == t.to_bits())
            );
        }
        assert!(UniformGrid::new(0.0, 1.0, 0.0).is_empty());
    }
}
