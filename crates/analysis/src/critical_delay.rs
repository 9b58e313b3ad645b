//! Critical input delay by simulation (Sec 2.5.5): the largest delay d for which the monitored
//! norm of the response stays below a bound over the horizon. A coarse scan over [0, d_max] runs
//! first (in parallel), so that a non-monotone stability region — delays that destabilise, then
//! stabilise again — is seen and reported; bisection then refines the first loss of stability
//! and, when bounded pockets lie above it, the upper edge of the top pocket: the text's reading
//! ("the largest value of d for which ‖q_a‖∞ < 10") and the first loss are both reported.
//!
//! In a sweep, [`critical_delay_near`] continues a search from a neighbouring point's result
//! instead: it brackets the boundedness edge nearest that guess and bisects it, without the scan.

use crate::run::run;
use lacs_scenario::Scenario;
use lacs_sim::Outcome;
use rayon::prelude::*;
use serde::Serialize;

/// Settings of the critical-delay search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalDelayOptions {
    /// Largest delay scanned (s).
    pub d_max: f64,
    /// Number of coarse scan intervals on [0, d_max].
    pub scan_intervals: usize,
    /// Bisection resolution (s).
    pub tol: f64,
    /// Bound on the monitored norm (‖q_a‖∞ or ‖r‖∞).
    pub bound: f64,
    /// Horizon (s).
    pub horizon: f64,
    /// Step budget of each run (accepted and rejected steps), in place of the scenario's
    /// `simulation.max_steps`. A run that exhausts it counts as unstable and is reported (see
    /// [`CriticalDelay::budget_exhausted`]), so it must be large enough to decide the runs near
    /// the critical delay: on the ship arm those need up to 4·10⁶ steps for 20 s.
    pub max_steps: usize,
}

/// Default [`CriticalDelayOptions::max_steps`]: ten times the default budget of a single run.
/// On the Fig 2.7 sweep a budget of 2·10⁶ left 52 of 1 300 runs undecided inside the bound,
/// and those decided 26 of the 52 critical delays (each one too low); with this one, none is.
pub const SEARCH_MAX_STEPS: usize = 20_000_000;

impl Default for CriticalDelayOptions {
    fn default() -> Self {
        Self {
            d_max: 0.5,
            scan_intervals: 50,
            tol: 5e-4,
            bound: 10.0,
            horizon: 20.0,
            max_steps: SEARCH_MAX_STEPS,
        }
    }
}

impl CriticalDelayOptions {
    /// Checks every option, naming the first out of range by its `lacs delay critical` flag:
    /// the max delay, tolerance, horizon and bound must be positive and finite, the scan size
    /// and the step budget positive.
    ///
    /// # Errors
    /// The message naming the option and its value.
    pub fn check(&self) -> Result<(), String> {
        let positive = |what: &str, x: f64| {
            if x > 0.0 && x.is_finite() {
                Ok(())
            } else {
                Err(format!("{what} must be positive and finite, got {x:?}"))
            }
        };
        positive("the largest delay scanned (--max-delay)", self.d_max)?;
        positive("the bisection tolerance (--tol)", self.tol)?;
        positive("the horizon (--horizon)", self.horizon)?;
        positive("the bound (--bound)", self.bound)?;
        if self.scan_intervals == 0 {
            return Err("the number of scan intervals (--scan) must be at least 1".into());
        }
        if self.max_steps == 0 {
            return Err("the step budget (--max-steps) must be at least 1".into());
        }
        Ok(())
    }
}

/// The result of a critical-delay search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalDelay {
    /// The first loss of boundedness: the largest delay found stable before the first unstable
    /// one (s), to within `tol`.
    pub critical_delay_s: f64,
    /// The smallest delay found unstable (s); `None` when every scanned delay was stable.
    pub first_unstable_s: Option<f64>,
    /// The largest delay found bounded (s), to within `tol`: the paper's definition (Sec 2.5.5,
    /// "the largest value of d for which ‖q_a‖∞ < 10 on [0, 20]"). Equal to `critical_delay_s`
    /// unless a bounded pocket lies above the first loss; then the top pocket's upper edge,
    /// bisected.
    pub largest_bounded_delay_s: f64,
    /// True when some delay above the first unstable one was stable again in the scan.
    pub non_monotone: bool,
    /// The bounded pockets above the first loss ([`bounded_pockets`]): (first, last) bounded
    /// scan delay of each (s), on the scan grid.
    pub bounded_pockets: Vec<(f64, f64)>,
    /// The coarse scan: (delay, stable).
    pub scan: Vec<(f64, bool)>,
    /// Number of simulations run (the length of `runs`, kept for the JSON output).
    pub simulations: usize,
    /// Every simulation in the order run: the scan (by delay), then the bisection.
    pub runs: Vec<DelayRun>,
    /// The guess (s) a continued search ([`critical_delay_near`]) started from; `None` for a
    /// search that scanned. A continued search has no scan: it finds the edge nearest the guess,
    /// and neither the pockets above it nor whether every smaller delay is bounded is known.
    pub continued_from_s: Option<f64>,
}

impl CriticalDelay {
    /// Right-hand-side evaluations of all the search's simulations (its cost, deterministic).
    pub fn rhs_evaluations(&self) -> usize {
        self.runs.iter().map(|r| r.rhs_evaluations).sum()
    }

    /// Runs that exhausted the step budget ([`CriticalDelayOptions::max_steps`]) before the
    /// horizon. They count as unstable although none left the bound: near the critical delay the
    /// predictor–adaptation loop can ring so fast that a bounded run needs more steps than the
    /// budget. When one of them decided the bisection, the critical delay is a lower bound for
    /// the given budget; a larger budget decides them (at a higher cost).
    pub fn budget_exhausted(&self) -> usize {
        self.runs.iter().filter(|r| r.outcome == MAX_STEPS).count()
    }
}

/// Error of a critical-delay search.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CriticalDelayError {
    /// The scenario could not be built.
    #[error("{0}")]
    Build(String),
    /// Bad options.
    #[error("{0}")]
    Options(String),
}

/// One simulation of a critical-delay search: its verdict and what it cost.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DelayRun {
    /// Input delay simulated (s).
    pub delay_s: f64,
    /// True when the run completed the horizon within the bound.
    pub stable: bool,
    /// How it ended ([`lacs_sim::Outcome::status`]): `completed`, `diverged` (the bound was
    /// exceeded or the state became non-finite), `step-budget-exhausted`, `step-size-underflow`,
    /// `history-limit-reached` or `invalid-input`.
    pub outcome: &'static str,
    /// Time the integration stopped (s): the horizon, or the divergence time.
    pub ended_at_s: f64,
    /// Accepted integrator steps.
    pub accepted_steps: usize,
    /// Rejected integrator steps.
    pub rejected_steps: usize,
    /// Right-hand-side evaluations: the run's cost.
    pub rhs_evaluations: usize,
    /// ‖r_t‖∞ at the last output sample (the horizon split in [`OUTPUT_SAMPLES`] intervals).
    pub peak_r: f64,
    /// The predictor–adaptation loop's frequency at that ‖r_t‖∞ (rad/s, see
    /// [`lacs_control::AdaptiveController::adaptation_loop_frequency`]); `None` for a baseline
    /// controller. Near-critical runs with large tracking transients ring at this frequency, which
    /// is what their step size resolves.
    pub adaptation_loop_rad_s: Option<f64>,
}

/// [`DelayRun::outcome`] of a run that exhausted the step budget.
pub const MAX_STEPS: &str = "step-budget-exhausted";

/// Output samples per horizon of a search run: only ‖r_t‖∞ is read from them.
pub const OUTPUT_SAMPLES: usize = 20;

/// Simulates the scenario with input delay `d` over the search horizon and bound.
pub fn delay_run(
    base: &Scenario,
    d: f64,
    options: &CriticalDelayOptions,
) -> Result<DelayRun, CriticalDelayError> {
    let mut sc = base.clone();
    sc.input_delay_s = d;
    sc.simulation.t_end = options.horizon;
    sc.simulation.divergence_bound = options.bound;
    sc.simulation.dt_out = options.horizon / OUTPUT_SAMPLES as f64;
    sc.simulation.max_steps = options.max_steps;
    let record = run(&sc).map_err(|e| CriticalDelayError::Build(e.to_string()))?;
    let res = &record.result;
    let ended_at_s = match res.outcome {
        Outcome::Completed => options.horizon,
        Outcome::InvalidInput(_) => 0.0,
        _ => res.outcome.at_s().unwrap_or(0.0),
    };
    let peak_r = res.trajectory.r_max.last().copied().unwrap_or(0.0);
    Ok(DelayRun {
        delay_s: d,
        stable: res.outcome.is_completed(),
        outcome: res.outcome.status(),
        ended_at_s,
        accepted_steps: res.stats.accepted,
        rejected_steps: res.stats.rejected,
        rhs_evaluations: res.stats.rhs_evals,
        peak_r,
        adaptation_loop_rad_s: record.adaptation_loop_rad_s,
    })
}

/// Searches the critical input delay of a scenario.
pub fn critical_delay(
    base: &Scenario,
    options: &CriticalDelayOptions,
) -> Result<CriticalDelay, CriticalDelayError> {
    options.check().map_err(CriticalDelayError::Options)?;
    let n = options.scan_intervals;
    let delays: Vec<f64> = (0..=n)
        .map(|k| options.d_max * k as f64 / n as f64)
        .collect();
    let mut runs: Vec<DelayRun> = delays
        .par_iter()
        .map(|&d| delay_run(base, d, options))
        .collect::<Result<_, _>>()?;
    let stable: Vec<bool> = runs.iter().map(|r| r.stable).collect();
    let scan: Vec<(f64, bool)> = delays.iter().copied().zip(stable.iter().copied()).collect();
    let pockets = bounded_pockets(&scan);
    // The first loss of boundedness: bisection between the last bounded scan point before the
    // first unbounded one and that one.
    let (critical_delay_s, first_unstable_s) = match stable.iter().position(|s| !s) {
        None => (options.d_max, None),
        Some(0) => (0.0, Some(0.0)),
        Some(k) => {
            let (lo, hi) = bisect(base, options, delays[k - 1], delays[k], &mut runs)?;
            (lo, Some(hi))
        }
    };
    // The paper's words (Sec 2.5.5): the largest bounded delay. It differs from the first loss
    // only when a pocket of bounded delays lies above it; its upper edge is bisected the same way.
    let largest_bounded_delay_s = match pockets.last() {
        None => critical_delay_s,
        Some(&(_, top)) if top >= options.d_max => options.d_max,
        Some(&(_, top)) => {
            let next = delays[delays.partition_point(|&d| d <= top)];
            bisect(base, options, top, next, &mut runs)?.0
        }
    };
    Ok(CriticalDelay {
        critical_delay_s,
        first_unstable_s,
        largest_bounded_delay_s,
        non_monotone: !pockets.is_empty(),
        bounded_pockets: pockets,
        scan,
        simulations: runs.len(),
        runs,
        continued_from_s: None,
    })
}

/// Continues a critical-delay search from `guess` (s), the critical delay of a neighbouring
/// point of a sweep, instead of scanning [0, d_max]: the delay `guess` is simulated, then
/// `guess ± 2ᵏ·2·tol` (k = 0, 1, …, upwards from a bounded guess, downwards from an unbounded
/// one, clamped to [0, d_max]) until the verdict changes, and that bracket is bisected to `tol`.
///
/// When the neighbour's edge is within a few `tol` of this one, the search costs 3–4 simulations
/// instead of the scan's `scan_intervals + 1` plus the bisection. It finds the boundedness edge
/// nearest the guess: on a point whose scan would be non-monotone it may return a pocket's edge
/// rather than the first loss, so [`CriticalDelay::largest_bounded_delay_s`] is set to the edge
/// found, `bounded_pockets` and `scan` are empty, and `continued_from_s` records the guess.
///
/// # Errors
/// As [`critical_delay`]; a non-finite guess is an option error.
pub fn critical_delay_near(
    base: &Scenario,
    options: &CriticalDelayOptions,
    guess: f64,
) -> Result<CriticalDelay, CriticalDelayError> {
    options.check().map_err(CriticalDelayError::Options)?;
    if !guess.is_finite() {
        return Err(CriticalDelayError::Options(format!(
            "the guess of a continued search must be finite, got {guess:?}"
        )));
    }
    let g = guess.clamp(0.0, options.d_max);
    let mut runs = vec![delay_run(base, g, options)?];
    let bounded_at_guess = runs[0].stable;
    let mut step = 2.0 * options.tol;
    // the last delay with the guess's verdict, and the first past it with the other one
    let (mut same, mut other) = (g, None);
    loop {
        let next = if bounded_at_guess {
            (g + step).min(options.d_max)
        } else {
            (g - step).max(0.0)
        };
        if next == same {
            break;
        }
        let run = delay_run(base, next, options)?;
        let stable = run.stable;
        runs.push(run);
        if stable == bounded_at_guess {
            same = next;
            step *= 2.0;
        } else {
            other = Some(next);
            break;
        }
    }
    let (critical_delay_s, first_unstable_s) = match (bounded_at_guess, other) {
        // bounded up to d_max
        (true, None) => (options.d_max, None),
        // unbounded down to zero
        (false, None) => (0.0, Some(0.0)),
        (true, Some(hi)) => {
            let (lo, hi) = bisect(base, options, same, hi, &mut runs)?;
            (lo, Some(hi))
        }
        (false, Some(lo)) => {
            let (lo, hi) = bisect(base, options, lo, same, &mut runs)?;
            (lo, Some(hi))
        }
    };
    Ok(CriticalDelay {
        critical_delay_s,
        first_unstable_s,
        largest_bounded_delay_s: critical_delay_s,
        non_monotone: false,
        bounded_pockets: Vec::new(),
        scan: Vec::new(),
        simulations: runs.len(),
        runs,
        continued_from_s: Some(guess),
    })
}

/// The bounded pockets of a scan: maximal intervals of consecutive bounded scan points above the
/// first unbounded one, as (first, last) scan delays (s), unrefined.
pub fn bounded_pockets(scan: &[(f64, bool)]) -> Vec<(f64, f64)> {
    let Some(first_loss) = scan.iter().position(|&(_, stable)| !stable) else {
        return Vec::new();
    };
    let mut pockets: Vec<(f64, f64)> = Vec::new();
    let mut open = false;
    for &(d, stable) in &scan[first_loss..] {
        match (stable, open) {
            (true, true) => pockets.last_mut().expect("an open pocket").1 = d,
            (true, false) => pockets.push((d, d)),
            _ => {}
        }
        open = stable;
    }
    pockets
}

/// Bisects a boundedness edge between a bounded delay `lo` and an unbounded one `hi` down to
/// `options.tol`, appending the runs; returns the final (bounded, unbounded) pair.
fn bisect(
    base: &Scenario,
    options: &CriticalDelayOptions,
    mut lo: f64,
    mut hi: f64,
    runs: &mut Vec<DelayRun>,
) -> Result<(f64, f64), CriticalDelayError> {
    while hi - lo > options.tol {
        let mid = 0.5 * (lo + hi);
        let run = delay_run(base, mid, options)?;
        let stable = run.stable;
        runs.push(run);
        if stable {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((lo, hi))
}

/// The document of `lacs delay critical --json` (and of the Python `critical_delay`): the
/// scenario's name, the options, the whole result, and at the top level both readings of the
/// critical delay (Sec 2.5.5), `critical_delay_s` (first loss of boundedness) and
/// `largest_bounded_delay_s` (the text's words), with the bounded pockets between them.
pub fn critical_delay_report(
    scenario: &str,
    options: &CriticalDelayOptions,
    cd: &CriticalDelay,
) -> serde_json::Value {
    serde_json::json!({
        "scenario": scenario,
        "options": options,
        "result": cd,
        "critical_delay_s": cd.critical_delay_s,
        "largest_bounded_delay_s": cd.largest_bounded_delay_s,
        "bounded_pockets": cd.bounded_pockets,
    })
}
