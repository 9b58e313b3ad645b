//! Solver settings and the validation of everything a caller passes in.

/// The integration scheme.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Method {
    /// Adaptive Dormand–Prince 5(4) with FSAL, Hairer's step-size control and the 4th-order
    /// continuous extension of Hairer–Nørsett–Wanner as dense history.
    #[default]
    DormandPrince45,
    /// Classic fixed-step Runge–Kutta 4 with step `h` (seconds) and a cubic Hermite continuous
    /// extension; steps are only shortened to land on breakpoints and on the end time.
    Rk4 {
        /// The fixed step (seconds, > 0).
        h: f64,
    },
    /// Adaptive RODAS 4(3) of Hairer & Wanner: an L-stable, stiffly accurate Rosenbrock method
    /// (6 stages, 5 right-hand-side evaluations, one LU factorisation per step) with a
    /// forward-difference Jacobian formed once per step and kept across rejected attempts, the
    /// code's step control (Gustafsson's predictive controller) and its 3rd-order continuous
    /// extension as dense history. For loops whose fast modes are strongly damped (a stiff
    /// right-hand side), where an explicit method's steps are limited by stability.
    Rodas4,
    /// Adaptive ROS34PW2 of Rang & Angermann (2005): a stiffly accurate, L-stable
    /// Rosenbrock–W method of order 3(2) with 4 stages (4 right-hand-side evaluations per step)
    /// and a 3rd-order continuous extension. As a W-method it keeps its order with any Jacobian
    /// approximation, so it uses the problem's [`crate::DdeProblem::jacobian_estimate`] on its
    /// [`crate::DdeProblem::stiff_blocks`] (each factorised on its own; the rest of the state is
    /// integrated explicitly) when there are any, and a forward-difference Jacobian otherwise.
    RosenbrockW,
    /// Dormand–Prince 5(4) while the loop is non-stiff, switching to [`Method::RosenbrockW`]
    /// while the steps of the explicit method are limited by stability, with the stiffness read
    /// from the problem's [`crate::DdeProblem::jacobian_estimate`] (plain DOPRI5 when the problem
    /// declares no stiff blocks). See the crate docs for the switching rule.
    Auto,
}

/// Solver settings. `rtol`, `atol`, `h_max` and `h_init` steer the adaptive methods
/// ([`Method::DormandPrince45`], [`Method::Rodas4`]); [`Method::Rk4`] ignores them.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// The integration scheme.
    pub method: Method,
    /// Relative error tolerance per component (default 1e-6).
    pub rtol: f64,
    /// Absolute error tolerance per component (default 1e-9).
    pub atol: f64,
    /// Largest step (seconds, default ∞).
    pub h_max: f64,
    /// First step (seconds); `None` picks Hairer's automatic starting step. The first step is
    /// never longer than the smallest positive delay.
    pub h_init: Option<f64>,
    /// Step-size underflow threshold relative to the time scale: the run stops with
    /// [`crate::Outcome::StepSizeUnderflow`] when a rejected step asks for a step below
    /// `h_min · max(1, |t|)` (default 1e-12). Breakpoints closer together than that are merged.
    pub h_min: f64,
    /// Largest number of attempted (accepted + rejected) steps (default 10 000 000).
    pub max_steps: usize,
    /// User times steps must land on (any order, duplicates allowed; times outside (t0, t_end)
    /// are ignored).
    pub breakpoints: Vec<f64>,
    /// The run stops with [`crate::Outcome::Diverged`] when
    /// [`crate::DdeProblem::monitor_norm`] exceeds this after an accepted step (default ∞).
    pub divergence_bound: f64,
    /// How many levels of propagated delay discontinuities t0 + d_i, t0 + d_i + d_j, … to land
    /// steps on (default 5; 0 disables them).
    pub discontinuity_order: usize,
    /// Most accepted steps the dense history may hold over the longest delay (default
    /// unlimited). Steps older than the longest delay are dropped, so the history holds
    /// delay / (mean step) of them; when the steps become so small that it would hold this many,
    /// the run stops with [`crate::Outcome::HistoryLimitReached`] at the step reached, and the
    /// history's memory stays below [`history_bytes`] of this many steps.
    pub max_history_steps: usize,
}

/// Bytes the dense history of a state of dimension `dim` takes for one stored step: the five
/// coefficient vectors of its continuous extension, its start and end times and its jump flag.
pub fn history_step_bytes(dim: usize) -> usize {
    crate::history::NCOEF * dim * 8 + 8 + 8 + 1
}

/// Largest memory (bytes) of a dense history of a state of dimension `dim` that holds at most
/// `steps` steps: its ring grows by doubling to the power of two at or above `steps`, and while
/// it grows the old ring (half that) and the new one exist at once.
pub fn history_bytes(dim: usize, steps: usize) -> f64 {
    let ring = steps
        .max(64)
        .checked_next_power_of_two()
        .unwrap_or(usize::MAX);
    1.5 * ring as f64 * history_step_bytes(dim) as f64
}

impl Default for Options {
    fn default() -> Self {
        Self {
            method: Method::DormandPrince45,
            rtol: 1e-6,
            atol: 1e-9,
            h_max: f64::INFINITY,
            h_init: None,
            h_min: 1e-12,
            max_steps: 10_000_000,
            breakpoints: Vec::new(),
            divergence_bound: f64::INFINITY,
            discontinuity_order: 5,
            max_history_steps: usize::MAX,
        }
    }
}

/// Why a solve was refused before the first step.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    /// The interval is not finite or runs backwards.
    #[error("the interval [{t0}, {t_end}] is not a finite interval with t_end >= t0")]
    Interval {
        /// Start time given.
        t0: f64,
        /// End time given.
        t_end: f64,
    },
    /// The tolerances are negative, non-finite or both zero.
    #[error(
        "tolerances must be finite and non-negative, not both zero (rtol = {rtol}, atol = {atol})"
    )]
    Tolerance {
        /// Relative tolerance given.
        rtol: f64,
        /// Absolute tolerance given.
        atol: f64,
    },
    /// A scalar setting is out of range.
    #[error("{name} = {value} is not allowed: it must be {requirement}")]
    Setting {
        /// The setting's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        requirement: &'static str,
    },
    /// The stiff blocks of the problem overlap, are out of order, empty or outside the state.
    #[error(
        "stiff block #{index} = {start}..{end} must be non-empty, after the previous one and within the state of dimension {dim}"
    )]
    StiffBlock {
        /// Position in [`crate::DdeProblem::stiff_blocks`].
        index: usize,
        /// First component.
        start: usize,
        /// One past the last component.
        end: usize,
        /// State dimension.
        dim: usize,
    },
    /// A delay is negative or non-finite.
    #[error("delay #{index} = {value} must be finite and non-negative")]
    Delay {
        /// Position in [`crate::DdeProblem::delays`].
        index: usize,
        /// The value given.
        value: f64,
    },
    /// An output time is unsorted, non-finite or outside [t0, t_end].
    #[error("output time #{index} = {value} is unsorted or outside [{t0}, {t_end}]")]
    OutputTime {
        /// Position in the output grid.
        index: usize,
        /// The value given.
        value: f64,
        /// Start of the interval.
        t0: f64,
        /// End of the interval.
        t_end: f64,
    },
    /// A user breakpoint is not finite.
    #[error("breakpoint #{index} = {value} is not finite")]
    Breakpoint {
        /// Position in [`Options::breakpoints`].
        index: usize,
        /// The value given.
        value: f64,
    },
}

fn check(
    ok: bool,
    name: &'static str,
    value: f64,
    requirement: &'static str,
) -> Result<(), InputError> {
    if ok {
        Ok(())
    } else {
        Err(InputError::Setting {
            name,
            value,
            requirement,
        })
    }
}

impl Options {
    /// Checks every setting on its own (the interval, delays and output grid are checked by
    /// [`crate::solve`]).
    pub fn validate(&self) -> Result<(), InputError> {
        let tol_ok = |v: f64| v.is_finite() && v >= 0.0;
        if !(tol_ok(self.rtol) && tol_ok(self.atol) && (self.rtol > 0.0 || self.atol > 0.0)) {
            return Err(InputError::Tolerance {
                rtol: self.rtol,
                atol: self.atol,
            });
        }
        check(self.h_max > 0.0, "h_max", self.h_max, "positive")?;
        if let Some(h) = self.h_init {
            check(h.is_finite() && h > 0.0, "h_init", h, "finite and positive")?;
        }
        check(
            self.h_min.is_finite() && self.h_min >= 0.0,
            "h_min",
            self.h_min,
            "finite and non-negative",
        )?;
        check(
            self.divergence_bound > 0.0,
            "divergence_bound",
            self.divergence_bound,
            "positive",
        )?;
        if let Method::Rk4 { h } = self.method {
            check(
                h.is_finite() && h > 0.0,
                "Rk4 step h",
                h,
                "finite and positive",
            )?;
        }
        if let Some((index, &value)) = self
            .breakpoints
            .iter()
            .enumerate()
            .find(|(_, b)| !b.is_finite())
        {
            return Err(InputError::Breakpoint { index, value });
        }
        Ok(())
    }
}

/// Checks the interval, the delays and the output grid of one solve.
pub(crate) fn validate_run(
    t0: f64,
    t_end: f64,
    delays: &[f64],
    output_times: impl IntoIterator<Item = f64>,
    stiff_blocks: &[std::ops::Range<usize>],
    dim: usize,
) -> Result<(), InputError> {
    let mut next_free = 0;
    for (index, b) in stiff_blocks.iter().enumerate() {
        if b.start < next_free || b.end <= b.start || b.end > dim {
            return Err(InputError::StiffBlock {
                index,
                start: b.start,
                end: b.end,
                dim,
            });
        }
        next_free = b.end;
    }
    if !(t0.is_finite() && t_end.is_finite() && t_end >= t0) {
        return Err(InputError::Interval { t0, t_end });
    }
    for (index, &value) in delays.iter().enumerate() {
        if !(value.is_finite() && value >= 0.0 && (t0 - value).is_finite()) {
            return Err(InputError::Delay { index, value });
        }
    }
    let mut previous = t0;
    for (index, value) in output_times.into_iter().enumerate() {
        if !(value >= previous && value <= t_end) {
            return Err(InputError::OutputTime {
                index,
                value,
                t0,
                t_end,
            });
        }
        previous = value;
    }
    Ok(())
}
