//! One closed-loop run of a validated scenario, as every front end reports it: build the loop,
//! integrate it, compute the metrics. The CLI's `lacs run`, `reproduce`, sweeps and
//! critical-delay searches all go through [`run`], so a run means the same thing everywhere.
//!
//! Single-robot and network runs report in one JSON schema ([`RunSummary`]): `scenario`,
//! `kind`, `plant`, `status`, `outcome`, `delay` (keyed as the file's `[delay]` section),
//! `network` (mode and graph, network runs only), `metrics` (`max_abs_u` one entry per control
//! input) and `integrator`; no wall-clock times, so a run's `metrics.json` has the same bytes
//! every time.
//!
//! ```
//! let sc = lacs_scenario::load("ch4-3d", &["simulation.horizon_s=1".to_string()]).unwrap();
//! let record = lacs_analysis::run(&sc).unwrap();
//! assert_eq!(record.outcome().status(), "completed");
//! assert!(record.metrics.final_time_s > 0.99);
//! ```

use crate::metrics::{RunMetrics, run_metrics};
use lacs_dde::{Method, Stats};
use lacs_network::links::LinkDelay;
use lacs_network::{NetworkMetrics, NetworkResult, NetworkScenario};
use lacs_scenario::{BuildError, Scenario};
use lacs_sim::{Outcome, SimResult, simulate, simulate_streaming};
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

/// The delays of a run, keyed as the file's `[delay]` section names them.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum DelaySummary {
    /// A single-robot run.
    Robot {
        /// Input delay ε (s).
        input_s: f64,
        /// Predictor delay (s).
        predictor_s: f64,
    },
    /// A network run.
    Network {
        /// Common communication delay T of every edge without its own (s).
        communication_s: f64,
        /// Amplitude a of T(t) = T + a sin(ωt) (s), `null` for a constant delay.
        amplitude_s: Option<f64>,
        /// ω of T(t) (rad/s), `null` for a constant delay.
        freq_rad_s: Option<f64>,
        /// The largest delay any link sees (s): T + |a|, or a larger per-edge delay.
        max_link_s: f64,
    },
}

/// The communication structure of a network run, as it appears in JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NetworkSummary {
    /// `mode` of the file: `sync`, `sync-alternate`, `consensus` or `leader`.
    pub mode: &'static str,
    /// The graph's name (a preset name or the file it came from).
    pub graph: String,
}

/// The `metrics.json` document of a run of either kind (the same for `lacs run --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary<M: Serialize> {
    /// The scenario's name.
    pub scenario: String,
    /// `robot` or `network`.
    pub kind: &'static str,
    /// The plant model (`[plant] model`).
    pub plant: String,
    /// [`Outcome::status`].
    pub status: &'static str,
    /// How the run ended.
    pub outcome: OutcomeSummary,
    /// The delays it ran with.
    pub delay: DelaySummary,
    /// Mode and graph (network runs only; absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub network: Option<NetworkSummary>,
    /// The metrics of its kind (single-robot: Sec 2.5.2; network: SPEC 3).
    pub metrics: M,
    /// Integrator work.
    pub integrator: IntegratorSummary,
}

/// The summary of a network run of scenario `sc`.
pub fn network_summary(res: &NetworkResult, sc: &NetworkScenario) -> RunSummary<NetworkMetrics> {
    let (communication_s, amplitude_s, freq_rad_s) = match sc.delay {
        LinkDelay::Constant(t) => (t, None, None),
        LinkDelay::Sinusoidal {
            mean_s,
            amplitude_s,
            freq_rad_s,
        } => (mean_s, Some(amplitude_s), Some(freq_rad_s)),
    };
    let upper = sc.delay.upper_bound();
    let outcome = &res.run.outcome;
    RunSummary {
        scenario: sc.name.clone(),
        kind: "network",
        plant: sc.plant.name().to_string(),
        status: outcome.status(),
        outcome: OutcomeSummary::of(outcome),
        delay: DelaySummary::Network {
            communication_s,
            amplitude_s,
            freq_rad_s,
            max_link_s: sc.graph.max_edge_delay().map_or(upper, |d| d.max(upper)),
        },
        network: Some(NetworkSummary {
            mode: sc.mode.name(),
            graph: sc.graph.name().to_string(),
        }),
        metrics: res.metrics.clone(),
        integrator: IntegratorSummary::of(method_name(sc.simulation.method), &res.run.stats, None),
    }
}

/// A method's name as `simulation.solver` spells it (`rk4` for a fixed step).
fn method_name(m: Method) -> &'static str {
    match m {
        Method::Rk4 { .. } => "rk4",
        Method::DormandPrince45 => "dormand-prince",
        Method::RosenbrockW => "rosenbrock-w",
        Method::Rodas4 => "rodas4",
        Method::Auto => "auto",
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
    /// See [`RunRecord::adaptation_loop_rad_s`] (`null` for baselines and network runs).
    pub adaptation_loop_rad_s: Option<f64>,
}

impl IntegratorSummary {
    /// The block of a run by `solver` that did `stats`.
    pub fn of(solver: &'static str, stats: &Stats, adaptation_loop_rad_s: Option<f64>) -> Self {
        Self {
            solver,
            accepted_steps: stats.accepted,
            rejected_steps: stats.rejected,
            rhs_evaluations: stats.rhs_evals,
            jacobians: stats.jacobians,
            switches: stats.switches,
            adaptation_loop_rad_s,
        }
    }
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

/// A run streamed row by row ([`run_streaming`]): [`RunRecord`] without the trajectory, whose
/// rows went to a sink. The metrics need a second pass over the rows for their tail
/// ([`crate::metrics::MetricsAccumulator`]), so they are left to the caller to finish.
#[derive(Debug, Clone)]
pub struct StreamedRecord {
    /// The scenario's name.
    pub scenario: String,
    /// The shape of the rows handed to the sink.
    pub layout: crate::columns::TableLayout,
    /// How the integration ended.
    pub outcome: Outcome,
    /// Integrator statistics.
    pub stats: lacs_dde::Stats,
    /// Rows handed to the sink.
    pub rows: usize,
    /// The metrics' first pass.
    pub metrics: crate::metrics::MetricsAccumulator,
    /// As [`RunRecord::adaptation_loop_rad_s`].
    pub adaptation_loop_rad_s: Option<f64>,
}

/// [`run`] with each row of the trajectory table ([`RunRecord::trajectory_columns`]'s order,
/// see [`crate::columns::TableLayout`]) handed to `sink` as the integration produces it,
/// instead of kept: memory does not grow with the horizon. The same rows, bit for bit, as
/// [`run`] records. `sink` returns `false` to record that it failed (e.g. a write error); the
/// run goes on but the sink is not called again, and [`StreamedRecord::rows`] counts the rows
/// it took.
///
/// # Errors
/// As [`run`].
pub fn run_streaming(
    sc: &Scenario,
    sink: &mut dyn FnMut(&[f64]) -> bool,
) -> Result<StreamedRecord, BuildError> {
    let mut cl = sc.build_loop()?;
    let layout = crate::columns::TableLayout::of(&cl);
    let mut metrics = crate::metrics::MetricsAccumulator::new(layout.n_y, layout.n_u);
    let r_tilde = layout.signal(lacs_sim::controllers::adaptive::R_TILDE);
    let mut row = Vec::with_capacity(layout.len());
    let mut last_r_max = None;
    let mut taken = 0usize;
    let mut failed = false;
    let end = simulate_streaming(&mut cl, &sc.simulation, &mut |r| {
        layout.fill_row(&r, &mut row);
        let (ny, nu) = (layout.n_y, layout.n_u);
        let rt = r_tilde.map_or(&row[0..0], |(c, n)| &row[c..c + n]);
        metrics.row(
            r.t,
            &row[layout.y(0)..layout.y(0) + ny],
            &row[layout.y_d(0)..layout.y_d(0) + ny],
            &row[layout.u(0)..layout.u(0) + nu],
            rt,
        );
        last_r_max = Some(r.signals.r_max);
        if !failed {
            if sink(&row) {
                taken += 1;
            } else {
                failed = true;
            }
        }
    });
    let adaptation_loop_rad_s =
        last_r_max.and_then(|m| cl.controller().adaptation_loop_frequency(m));
    Ok(StreamedRecord {
        scenario: sc.name.clone(),
        layout,
        outcome: end.outcome,
        stats: end.stats,
        rows: taken,
        metrics,
        adaptation_loop_rad_s,
    })
}

impl StreamedRecord {
    /// The run's summary with its finished `metrics`; `sc` is the scenario that was run.
    pub fn summary(&self, sc: &Scenario, metrics: RunMetrics) -> RunSummary<RunMetrics> {
        robot_summary(
            &self.scenario,
            sc,
            &self.outcome,
            &self.stats,
            metrics,
            self.adaptation_loop_rad_s,
        )
    }
}

/// The summary of a single-robot run of `sc` named `scenario`.
fn robot_summary(
    scenario: &str,
    sc: &Scenario,
    outcome: &Outcome,
    stats: &lacs_dde::Stats,
    metrics: RunMetrics,
    adaptation_loop_rad_s: Option<f64>,
) -> RunSummary<RunMetrics> {
    let solver = match sc.simulation.fixed_step {
        Some(_) => "rk4",
        None => sc.simulation.solver.name(),
    };
    RunSummary {
        scenario: scenario.to_string(),
        kind: "robot",
        plant: sc.plant.model().to_string(),
        status: outcome.status(),
        outcome: OutcomeSummary::of(outcome),
        delay: DelaySummary::Robot {
            input_s: sc.input_delay_s,
            predictor_s: sc.predictor_delay_s,
        },
        network: None,
        metrics,
        integrator: IntegratorSummary::of(solver, stats, adaptation_loop_rad_s),
    }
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
        let solver = match sc.simulation.fixed_step {
            Some(_) => "rk4",
            None => sc.simulation.solver.name(),
        };
        IntegratorSummary::of(solver, &self.result.stats, self.adaptation_loop_rad_s)
    }

    /// The run's summary ([`RunSummary`]); `sc` is the scenario that was run.
    pub fn summary(&self, sc: &Scenario) -> RunSummary<RunMetrics> {
        robot_summary(
            &self.scenario,
            sc,
            self.outcome(),
            &self.result.stats,
            self.metrics.clone(),
            self.adaptation_loop_rad_s,
        )
    }

    /// The run's `metrics.json` document (the same for `lacs run --json`), [`RunRecord::summary`]
    /// as JSON. Deterministic: no wall-clock times.
    pub fn summary_json(&self, sc: &Scenario) -> serde_json::Value {
        serde_json::to_value(self.summary(sc)).unwrap_or_default()
    }
}
