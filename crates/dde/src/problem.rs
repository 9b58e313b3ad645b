//! The problem definition: a right-hand side with constant delays and the past-state access it is
//! handed.

/// Past-state access handed to the right-hand side.
///
/// The solver's implementation serves three ranges of `t`:
///
/// * `t < t0`: the initial history, tabulated once before the first step (see the crate docs).
/// * `t0 ≤ t < t_n` (the last accepted time): the continuous extension of the accepted step that
///   contains `t`, found by binary search over the stored steps with a cached last-hit index.
///   At a step boundary the later step answers, so the history is right-continuous and a
///   discrete update made by [`DdeProblem::after_step`] at `t_n` is seen from `t_n` on — except
///   for the stages evaluated at the end of a step, which read left limits at t0 and at discrete
///   updates.
/// * `t ≥ t_n` (inside the step being attempted): `t = t_n` gives the accepted state. Later
///   times are first served by extrapolating the last accepted step's continuous extension
///   (shifted by the discrete update made at `t_n`, if any; `x(t0)` before the first step); the
///   solver notices such a lookup and re-runs the step with the current step's own continuous
///   extension serving those times, until the step settles (see the crate docs).
///
/// Times older than `t_n − max_delay` are no longer stored; they are answered by extrapolating the
/// oldest stored step backwards, which is only accurate if every delay the right-hand side uses is
/// declared in [`DdeProblem::delays`].
pub trait History {
    /// Writes x(t) into `out` for any t up to the current integration time
    /// (the initial history for t < t0). Inside a step, times later than the last accepted point
    /// are served by extrapolating the last step's interpolant, then by the current step's own
    /// continuous extension while the step is iterated. If `out` is shorter than the state, only
    /// its leading components are written.
    fn state(&self, t: f64, out: &mut [f64]);
    /// One component x_i(t) (same rules), without touching the others; NaN for `i ≥ dim`.
    fn component(&self, t: f64, i: usize) -> f64;
}

/// A DDE x'(t) = f(t, x(t), x(t - d_1), ..., history) with constant delays.
pub trait DdeProblem {
    /// State dimension.
    fn dim(&self) -> usize;
    /// The constant delays (seconds, ≥ 0) whose derivative discontinuities propagate from t0.
    /// Zero delays are ignored. Also bounds the history memory (largest delay).
    fn delays(&self) -> Vec<f64>;
    /// Initial history x(t) for t < t0 (and at t0 unless [`DdeProblem::initial_state`] says
    /// otherwise).
    fn initial_history(&self, t: f64, out: &mut [f64]);
    /// Initial state x(t0); defaults to the initial history at t0.
    fn initial_state(&self, t0: f64, out: &mut [f64]) {
        self.initial_history(t0, out)
    }
    /// Right-hand side. Called for trial stages of rejected steps too, so it must not change
    /// persistent state (scratch buffers are fine).
    fn rhs(&mut self, t: f64, x: &[f64], history: &dyn History, dx: &mut [f64]);
    /// The diagonal blocks of the state (disjoint ranges of components, in increasing order) on
    /// which [`DdeProblem::jacobian_estimate`] writes an estimate of ∂f/∂x; the estimate is 0
    /// outside them. Empty (the default) when the problem offers no estimate.
    ///
    /// Any estimate is admissible: [`crate::Method::RosenbrockW`] keeps its order whatever the
    /// estimate, which only decides which modes are treated implicitly (and so the stability).
    /// The solver factorises each block on its own, so the cost grows with the blocks' sizes, not
    /// with the state dimension: a closed loop declares the few components that make it stiff.
    /// [`crate::Method::Auto`] also reads the estimate's size to detect stiffness.
    fn stiff_blocks(&self) -> Vec<std::ops::Range<usize>> {
        Vec::new()
    }
    /// Writes the estimate of ∂f/∂x(t, x) on the [`DdeProblem::stiff_blocks`] into `blocks`:
    /// block after block, each row-major (length Σ len², zeroed on entry), block b's entry
    /// (i, j) ≈ ∂f_{s+i}/∂x_{s+j} with s its first component. Delayed arguments are held fixed.
    /// Only called when the problem declares blocks.
    fn jacobian_estimate(
        &mut self,
        _t: f64,
        _x: &[f64],
        _history: &dyn History,
        _blocks: &mut [f64],
    ) {
    }
    /// Called after each accepted step at time t with the new state; may apply a discrete update
    /// to x (e.g. a running maximum stored as a state component). Return true if x was changed
    /// (the solver then re-evaluates the first stage instead of reusing FSAL, and the dense
    /// history records the jump at t).
    fn after_step(&mut self, _t: f64, _x: &mut [f64]) -> bool {
        false
    }
    /// Called with every output time, in increasing order, and the state there, as the
    /// integration reaches it (output times inside a step are read from the step's continuous
    /// extension, see [`crate::solve`]). Lets a problem stream its outputs instead of the solver
    /// storing them ([`crate::solve_streaming`]); nothing by default. Must not change persistent
    /// state, like [`DdeProblem::rhs`].
    fn output(&mut self, _t: f64, _x: &[f64]) {}
    /// Norm compared with [`crate::Options::divergence_bound`] after every accepted step
    /// (default: the max-abs norm of the whole state).
    fn monitor_norm(&self, _t: f64, x: &[f64]) -> f64 {
        x.iter().fold(0.0, |m, v| m.max(v.abs()))
    }
}
