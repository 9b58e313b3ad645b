//! One closed-loop run of a validated scenario, as every front end reports it: build the loop,
//! integrate it, compute the metrics. The CLI's `lacs run`, `reproduce`, sweeps and
//! critical-delay searches all go through [`run`], so a run means the same thing everywhere.
//!
//! ```
//! let sc = lacs_scenario::load("ch4-3d", &["simulation.horizon_s=1".to_string()]).unwrap();
//! let record = lacs_analysis::run(&sc).unwrap();
//! assert_eq!(record.outcome().status(), "completed");
//! assert!(record.metrics.final_time_s > 0.99);
//! ```

use crate::metrics::{RunMetrics, run_metrics};
use lacs_scenario::{BuildError, Scenario};
use lacs_sim::{Outcome, SimResult, simulate};
use serde::Serialize;

/// The record of one run: the sampled signals, how the run ended, what it cost and its metrics.
#[derive(Debug, Clone)]
pub struct RunRecord {
    /// The scenario's name.
    pub scenario: String,
    /// Names of the plant's state components, in order, with units where they have one.
    pub state_names: Vec<String>,
    /// Trajectory, outcome and integrator statistics.
    pub result: SimResult,
    /// Performance metrics (Sec 2.5.2).
    pub metrics: RunMetrics,
    /// The predictor–adaptation loop's ringing frequency √(Γp)·‖r_t‖∞ at the final ‖r_t‖∞
    /// (rad/s, see `AdaptiveController::adaptation_loop_frequency`); `None` for a baseline.
    pub adaptation_loop_rad_s: Option<f64>,
}

/// How a run ended, as it appears in JSON: the status word, the reason in words and the time
/// the run stopped early.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutcomeSummary {
    /// [`Outcome::status`]: `completed`, `diverged`, `step-size-underflow`,
    /// `step-budget-exhausted` or `invalid-input`.
    pub status: &'static str,
    /// The reason in words ([`Outcome`]'s `Display`).
    pub reason: String,
    /// When the run stopped early (s), `null` otherwise.
    pub at_s: Option<f64>,
}

impl OutcomeSummary {
    /// The summary of an outcome.
    pub fn of(outcome: &Outcome) -> Self {
        Self {
            status: outcome.status(),
            reason: outcome.to_string(),
            at_s: outcome.at_s(),
        }
    }
}

/// Integrator work of a run, as it appears in JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IntegratorSummary {
    /// `rk4` for a fixed step, otherwise the adaptive solver's name (`simulation.solver`).
    pub solver: &'static str,
    /// Accepted steps.
    pub accepted_steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: usize,
    /// Jacobians formed.
    pub jacobians: usize,
    /// Hand-overs between Dormand–Prince and the W-method.
    pub switches: usize,
    /// See [`RunRecord::adaptation_loop_rad_s`].
    pub adaptation_loop_rad_s: Option<f64>,
}

/// Builds the scenario's closed loop, integrates it over the horizon and computes its metrics.
///
/// A divergence is a result, not an error: it is in [`RunRecord::outcome`]. The error is only
/// for a scenario whose loop cannot be built (possible after changing a validated scenario in
/// code).
pub fn run(sc: &Scenario) -> Result<RunRecord, BuildError> {
    let mut cl = sc.build_loop()?;
    let result = simulate(&mut cl, &sc.simulation);
    let metrics = run_metrics(&result);
    let adaptation_loop_rad_s = result
        .trajectory
        .r_max
        .last()
        .and_then(|&m| cl.controller().adaptation_loop_frequency(m));
    Ok(RunRecord {
        scenario: sc.name.clone(),
        state_names: cl.plant().state_names(),
        result,
        metrics,
        adaptation_loop_rad_s,
    })
}

impl RunRecord {
    /// How the run ended.
    pub fn outcome(&self) -> &Outcome {
        &self.result.outcome
    }

    /// The outcome for JSON.
    pub fn outcome_summary(&self) -> OutcomeSummary {
        OutcomeSummary::of(&self.result.outcome)
    }

    /// The integrator block for JSON; `sc` is the scenario that was run.
    pub fn integrator_summary(&self, sc: &Scenario) -> IntegratorSummary {
        let s = &self.result.stats;
        IntegratorSummary {
            solver: match sc.simulation.fixed_step {
                Some(_) => "rk4",
                None => sc.simulation.solver.name(),
            },
            accepted_steps: s.accepted,
            rejected_steps: s.rejected,
            rhs_evaluations: s.rhs_evals,
            jacobians: s.jacobians,
            switches: s.switches,
            adaptation_loop_rad_s: self.adaptation_loop_rad_s,
        }
    }

    /// The run's `metrics.json` document (the same for `lacs run --json`): scenario, status,
    /// outcome, delay, metrics and integrator work. Deterministic: no wall-clock times.
    pub fn summary_json(&self, sc: &Scenario) -> serde_json::Value {
        serde_json::json!({
            "scenario": self.scenario,
            "status": self.outcome().status(),
            "outcome": self.outcome_summary(),
            "input_delay_s": sc.input_delay_s,
            "metrics": self.metrics,
            "integrator": self.integrator_summary(sc),
        })
    }
}
