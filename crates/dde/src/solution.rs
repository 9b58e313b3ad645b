//! What a solve returns: the sampled trajectory, why it stopped and what it cost.

use crate::options::InputError;
use std::fmt;

/// Why a run was declared divergent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DivergenceCause {
    /// [`crate::DdeProblem::monitor_norm`] exceeded [`crate::Options::divergence_bound`].
    NormExceeded {
        /// The norm that exceeded the bound.
        norm: f64,
    },
    /// A state component or a derivative became NaN or infinite.
    NonFinite,
}

/// Why the integration stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The end time was reached.
    Completed,
    /// The run diverged at time `t`: for [`DivergenceCause::NormExceeded`] the accepted step
    /// ending at `t`; for [`DivergenceCause::NonFinite`] the step attempted from `t` (or the
    /// discrete update at `t`).
    Diverged {
        /// Time of divergence (seconds).
        t: f64,
        /// What was detected.
        cause: DivergenceCause,
    },
    /// A rejected step asked for a step below [`crate::Options::h_min`] · max(1, |t|).
    StepSizeUnderflow {
        /// Time reached (seconds).
        t: f64,
        /// The step size that was too small (seconds).
        h: f64,
    },
    /// The delay history held [`crate::Options::max_history_steps`] steps: the steps became too
    /// small for the longest delay to keep its history within its memory limit.
    HistoryLimitReached {
        /// Time reached (seconds).
        t: f64,
        /// Steps the history held.
        steps: usize,
    },
    /// [`crate::Options::max_steps`] steps were attempted.
    MaxStepsReached {
        /// Time reached (seconds).
        t: f64,
    },
    /// The inputs were refused before the first step; nothing was integrated.
    InvalidInput(InputError),
}

impl Outcome {
    /// True for [`Outcome::Completed`].
    pub fn is_completed(&self) -> bool {
        matches!(self, Outcome::Completed)
    }

    /// The outcome's one spelling in every output (JSON `status`, CSV cells, figure titles):
    /// `completed`, `diverged`, `step-size-underflow`, `history-limit-reached`,
    /// `step-budget-exhausted` or `invalid-input`.
    pub fn status(&self) -> &'static str {
        match self {
            Outcome::Completed => "completed",
            Outcome::Diverged { .. } => "diverged",
            Outcome::StepSizeUnderflow { .. } => "step-size-underflow",
            Outcome::HistoryLimitReached { .. } => "history-limit-reached",
            Outcome::MaxStepsReached { .. } => "step-budget-exhausted",
            Outcome::InvalidInput(_) => "invalid-input",
        }
    }

    /// The status with the time it took effect, for figure titles: `completed`, `diverged at
    /// t = 3.214 s`, `step-budget-exhausted at t = 16.200 s`.
    pub fn brief(&self) -> String {
        match self.at_s() {
            Some(t) => format!("{} at t = {t:.3} s", self.status()),
            None => self.status().to_string(),
        }
    }

    /// The time the integration stopped early (s); `None` for a completed run and for refused
    /// inputs.
    pub fn at_s(&self) -> Option<f64> {
        match *self {
            Outcome::Diverged { t, .. }
            | Outcome::StepSizeUnderflow { t, .. }
            | Outcome::HistoryLimitReached { t, .. }
            | Outcome::MaxStepsReached { t } => Some(t),
            Outcome::Completed | Outcome::InvalidInput(_) => None,
        }
    }
}

impl fmt::Display for DivergenceCause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DivergenceCause::NormExceeded { norm } => {
                write!(
                    f,
                    "the monitored norm reached {norm:.4}, above the divergence bound"
                )
            }
            DivergenceCause::NonFinite => f.write_str("the state became NaN or infinite"),
        }
    }
}

/// The reason in words, e.g. "diverged at t = 3.214 s: the monitored norm reached 10.02, above
/// the divergence bound".
impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Outcome::Completed => f.write_str("reached the horizon"),
            Outcome::Diverged { t, cause } => write!(f, "diverged at t = {t:.3} s: {cause}"),
            Outcome::StepSizeUnderflow { t, h } => write!(
                f,
                "stopped at t = {t:.3} s: the step size fell to {h:.3e} s (a stiff or singular loop)"
            ),
            Outcome::HistoryLimitReached { t, steps } => write!(
                f,
                "stopped at t = {t:.3} s: the delay history reached its limit of {steps} steps (the steps became too small for the longest delay)"
            ),
            Outcome::MaxStepsReached { t } => write!(
                f,
                "stopped at t = {t:.3} s: the step budget (simulation.max_steps) was exhausted"
            ),
            Outcome::InvalidInput(e) => write!(f, "nothing integrated: {e}"),
        }
    }
}

/// Work counters of one solve.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations (including the starting-step estimate and, for
    /// [`crate::Method::Rodas4`] and a [`crate::Method::RosenbrockW`] without the problem's
    /// estimate, the finite-difference Jacobians).
    pub rhs_evals: usize,
    /// Jacobians formed ([`crate::Method::Rodas4`] and [`crate::Method::RosenbrockW`]: one per
    /// accepted step, kept across its rejected attempts; under [`crate::Method::Auto`] those of
    /// its W steps; 0 for the explicit methods).
    pub jacobians: usize,
    /// LU factorisations of I/(hγ) − J (one per attempted linearly implicit step).
    pub decompositions: usize,
    /// Hand-overs between DOPRI5 and the W-method under [`crate::Method::Auto`] (0 otherwise).
    pub switches: usize,
    /// Largest number of steps held in the dense history at once (bounded by the largest delay,
    /// not by the horizon).
    pub peak_history_steps: usize,
}

/// The sampled trajectory of one solve.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// State dimension.
    pub dim: usize,
    /// The output grid points actually reached.
    pub t: Vec<f64>,
    /// States at `t`, row-major (`t.len() * dim`).
    pub x: Vec<f64>,
    /// Why the integration stopped.
    pub outcome: Outcome,
    /// Work counters.
    pub stats: Stats,
    /// Time the integration stopped (seconds): `t_end` when completed, else the last accepted
    /// time.
    pub t_final: f64,
}

impl Solution {
    /// x at `t[k]`. Panics if `k >= t.len()`, like slice indexing.
    pub fn state(&self, k: usize) -> &[f64] {
        &self.x[k * self.dim..(k + 1) * self.dim]
    }

    /// Component `i` along the output grid (empty if `i >= dim`).
    pub fn component(&self, i: usize) -> impl Iterator<Item = f64> + '_ {
        self.x
            .chunks_exact(self.dim.max(1))
            .filter_map(move |row| row.get(i).copied())
    }

    /// Time the integration stopped (seconds).
    pub fn final_time(&self) -> f64 {
        self.t_final
    }
}
