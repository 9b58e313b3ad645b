//! The entry points the command line and the reproduction studies call: stability conditions,
//! building and running the loop of a validated scenario.

use std::time::Instant;

use lacs_control::{AdaptiveController, AdaptiveParams};
use lacs_plants::Plant;
use lacs_plants::ship_arms::{ShipArms, ShipArmsParams};
use nalgebra::DMatrix;
use serde::Serialize;

use crate::conditions::{ConditionInputs, Conditions, conditions};
use crate::error::NetworkError;
use crate::k_conditions::{KCondition, KConflict, KEquation, KInputs, k_condition, k_conflict};
use crate::links::Links;
use crate::links::PreHistory;
use crate::metrics::{NetworkMetrics, network_metrics};
use crate::network_loop::Mode;
use crate::network_loop::{NetworkConfig, NetworkLoop, RobotMap};
use crate::run::{NetworkRun, simulate};
use crate::scenario::{NetworkScenario, PlantModel};
use crate::testbed::ArmsOnPlatform;

/// The Razumikhin and Lyapunov–Krasovskii conditions for a scenario's graph, A_m, k and T
/// (`lacs network conditions`). A time-varying delay is checked at its upper bound; per-edge
/// delays at the largest one.
///
/// # Errors
/// [`NetworkError::Numerics`] when A_m is not Hurwitz or an eigenvalue iteration fails.
pub fn network_conditions(scenario: &NetworkScenario) -> Result<Conditions, NetworkError> {
    conditions(&scenario.graph, &condition_inputs(scenario))
}

/// The largest delay of a scenario: a time-varying delay at its upper bound, per-edge delays
/// at the largest one.
fn largest_delay(scenario: &NetworkScenario) -> f64 {
    scenario
        .graph
        .max_edge_delay()
        .map_or(scenario.delay.upper_bound(), |d| {
            d.max(scenario.delay.upper_bound())
        })
}

fn a_m_of(scenario: &NetworkScenario) -> DMatrix<f64> {
    let n = scenario.tuning.a_m.len();
    DMatrix::from_fn(n, n, |i, j| scenario.tuning.a_m[i][j])
}

/// The inputs of the Razumikhin and Lyapunov–Krasovskii conditions for a scenario.
pub fn condition_inputs(scenario: &NetworkScenario) -> ConditionInputs {
    ConditionInputs {
        a_m: a_m_of(scenario),
        k: scenario.tuning.bandwidth_rad_s,
        delay_s: largest_delay(scenario),
        omega_l: scenario.omega_l,
        omega_h: scenario.omega_h,
        p: scenario.p,
        design: scenario.design(),
    }
}

/// r(0) of every robot, stacked, with the arms at rest at q0: (6.2) for synchronisation,
/// (7.1) (and (7.35) for the leader) for consensus, the links delivering the scenario's
/// pre-history before t = 0.
pub fn initial_r(scenario: &NetworkScenario) -> Vec<f64> {
    let n = scenario.tuning.a_m.len();
    let lambda = scenario.tuning.lambda;
    let mut r0 = Vec::with_capacity(scenario.q0.len() * n);
    let reference = &scenario.reference;
    let qd = |k: usize| {
        if k < reference.dim() {
            reference.joint_value(0.0, k)
        } else {
            0.0
        }
    };
    let qd_dot = |k: usize| {
        if k < reference.dim() {
            reference.joint_derivative(0.0, k)
        } else {
            0.0
        }
    };
    for (i, q) in scenario.q0.iter().enumerate() {
        for (k, &qk) in q.iter().enumerate().take(n) {
            let r = match scenario.mode {
                Mode::Sync | Mode::SyncAlternate => -qd_dot(k) + lambda * (qk - qd(k)),
                Mode::Consensus | Mode::Leader { .. } => {
                    let mut r: f64 = scenario
                        .graph
                        .in_neighbours(i)
                        .iter()
                        .map(|&j| {
                            let sent = match scenario.pre_history {
                                PreHistory::Initial => scenario.q0[j][k],
                                PreHistory::Zero => 0.0,
                            };
                            qk - sent
                        })
                        .sum();
                    if let Mode::Leader { leader, gain } = scenario.mode
                        && leader == i
                    {
                        r -= gain * (qd(k) - qk);
                    }
                    r
                }
            };
            r0.push(r);
        }
    }
    r0
}

/// The inputs of (6.80) (synchronisation modes) or (7.11) (consensus and leader) for a
/// scenario.
pub fn k_inputs(scenario: &NetworkScenario) -> KInputs {
    KInputs {
        equation: if scenario.mode.is_sync() {
            KEquation::Sync680
        } else {
            KEquation::Consensus711
        },
        a_m: a_m_of(scenario),
        k: scenario.tuning.bandwidth_rad_s,
        delay_s: largest_delay(scenario),
        omega_l: scenario.omega_l,
        omega_h: scenario.omega_h,
        design: scenario.design(),
        r0: initial_r(scenario),
        eta: scenario.eta,
    }
}

/// The condition on k of a scenario: (6.80) or (7.11) ([`crate::k_conditions`]).
///
/// # Errors
/// As [`k_condition`].
pub fn network_k_condition(scenario: &NetworkScenario) -> Result<KCondition, NetworkError> {
    k_condition(&scenario.graph, &k_inputs(scenario))
}

/// The k range of the Remark 6.3 scan (rad/s) and its number of points.
///
/// Above 1000 rad/s the filter modes are stiff for the explicit integrator of the impulse
/// responses (seconds per point).
pub const CONFLICT_K_RANGE: (f64, f64, usize) = (0.1, 1e3, 11);

/// Remark 6.3 for a synchronisation scenario: (6.80) and the LMI (6.67) over
/// [`CONFLICT_K_RANGE`]; `None` for consensus and leader scenarios, whose (7.11) does not
/// meet the LMI.
///
/// # Errors
/// As [`k_conflict`].
pub fn network_k_conflict(scenario: &NetworkScenario) -> Result<Option<KConflict>, NetworkError> {
    if !scenario.mode.is_sync() {
        return Ok(None);
    }
    let (lo, hi, points) = CONFLICT_K_RANGE;
    k_conflict(
        &scenario.graph,
        &k_inputs(scenario),
        &condition_inputs(scenario),
        lo,
        hi,
        points,
    )
    .map(Some)
}

/// The document of `lacs network conditions --json`: the scenario's name and its
/// [`Conditions`].
#[derive(Debug, Clone, Serialize)]
pub struct ConditionsReport {
    /// Scenario name.
    pub scenario: String,
    /// The Razumikhin and Lyapunov–Krasovskii conditions.
    pub conditions: Conditions,
    /// The condition on k: (6.80) or (7.11).
    pub k_condition: KCondition,
    /// Remark 6.3 (synchronisation only): where (6.80) and the LMI hold over a k scan.
    pub remark_6_3: Option<KConflict>,
    /// Which conditions fail or conflict, in words (empty when every one holds and none
    /// conflicts).
    pub verdict: Vec<String>,
}

/// [`network_conditions`] of a scenario with its name: one document for every front end.
///
/// # Errors
/// As [`network_conditions`].
pub fn conditions_report(scenario: &NetworkScenario) -> Result<ConditionsReport, NetworkError> {
    let conditions = network_conditions(scenario)?;
    let k_condition = network_k_condition(scenario)?;
    let remark_6_3 = network_k_conflict(scenario)?;
    let mut verdict = Vec::new();
    for (ok, what) in [
        (
            conditions.razumikhin_ideal.holds,
            "Razumikhin with perfect cancellation (6.18) fails",
        ),
        (
            conditions.razumikhin.holds,
            "Razumikhin of the adaptive network (6.55) fails",
        ),
        (
            conditions.krasovskii.holds,
            "the Lyapunov–Krasovskii LMI (6.67)–(6.70) fails",
        ),
    ] {
        if !ok {
            verdict.push(what.to_string());
        }
    }
    if !k_condition.holds {
        verdict.push(format!("the condition on k {} fails", k_condition.equation));
    }
    if let Some(c) = &remark_6_3
        && c.conflict
    {
        let (lo, hi, _) = CONFLICT_K_RANGE;
        verdict.push(match c.k_min {
            Some(k) => format!(
                "(6.80) conflicts with (6.70) (Remark 6.3): (6.80) holds from k = {k:.4} rad/s, the LMI at no k in [{lo}, {hi}] where (6.80) holds"
            ),
            None => format!(
                "(6.80) conflicts with (6.70) (Remark 6.3): no k in [{lo}, {hi}] rad/s satisfies both"
            ),
        });
    }
    Ok(ConditionsReport {
        scenario: scenario.name.clone(),
        conditions,
        k_condition,
        remark_6_3,
        verdict,
    })
}

/// The outcome of [`run_network`]: what stopped the run, its cost and its metrics.
#[derive(Debug, Clone, Serialize)]
pub struct NetworkResult {
    /// Scenario name.
    pub name: String,
    /// Plant name.
    pub plant: String,
    /// True when the horizon was reached.
    pub completed: bool,
    /// Why the run stopped, in words.
    pub outcome: String,
    /// Accepted integrator steps.
    pub accepted_steps: usize,
    /// Rejected integrator steps.
    pub rejected_steps: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Wall-clock time of the integration and sampling (s).
    pub wall_time_s: f64,
    /// The metrics.
    pub metrics: NetworkMetrics,
    /// The sampled trajectories (t, q_a per robot and joint, u, r).
    #[serde(skip)]
    pub run: NetworkRun,
}

/// Builds the networked loop of a scenario: the plant with the scenario's initial angles, one
/// controller per robot (Chapter 2 pattern with the scenario's tuning) and the links.
///
/// # Errors
/// [`NetworkError::Control`] for a tuning the controller refuses, [`NetworkError::Dimension`]
/// for sizes that disagree.
pub fn build_network_loop(scenario: &NetworkScenario) -> Result<NetworkLoop, NetworkError> {
    let (plant, x0): (Box<dyn Plant>, Vec<f64>) = match scenario.plant {
        PlantModel::Ship4Arms => {
            let mut params = ShipArmsParams::table_6_1();
            params.q0 = scenario.q0.iter().map(|q| [q[0], q[1], q[2]]).collect();
            let p = ShipArms::new(params)
                .map_err(|e| NetworkError::Dimension(format!("ship plant: {e}")))?;
            let x0 = p.initial_state();
            (Box::new(p), x0)
        }
        PlantModel::TestArms => {
            let p = ArmsOnPlatform::table_6_1();
            let x0 = vec![0.0; p.state_dim()];
            (Box::new(p), x0)
        }
    };
    build_network_loop_on(scenario, plant, x0)
}

/// Builds the networked loop of a scenario around any plant whose position channels split
/// evenly into the scenario's robots (for example a ship with other sea forcing or gravity, or
/// a [`crate::testbed::ArmsOnPlatform`] bank): the scenario's initial angles are written into
/// `x0`, then controllers and links as in [`build_network_loop`].
///
/// # Errors
/// As [`build_network_loop`]; [`NetworkError::Dimension`] when `x0` does not fit the plant or
/// the scenario's initial angles do not fit the robots.
pub fn build_network_loop_on(
    scenario: &NetworkScenario,
    plant: Box<dyn Plant>,
    mut x0: Vec<f64>,
) -> Result<NetworkLoop, NetworkError> {
    let robots = scenario.graph.nodes();
    if x0.len() != plant.state_dim() {
        return Err(NetworkError::Dimension(format!(
            "initial state has {} entries, the plant {}",
            x0.len(),
            plant.state_dim()
        )));
    }
    let maps = RobotMap::split(plant.as_ref(), robots)?;
    if scenario.q0.len() != robots
        || maps
            .iter()
            .zip(&scenario.q0)
            .any(|(m, q)| q.len() != m.q.len())
    {
        return Err(NetworkError::Dimension(format!(
            "the scenario's initial angles do not give every one of the {robots} robots its joints"
        )));
    }
    for (map, q) in maps.iter().zip(&scenario.q0) {
        for (&k, &v) in map.q.iter().zip(q) {
            x0[k] = v;
        }
    }
    let t = &scenario.tuning;
    let n = t.a_m.len();
    let a_m = DMatrix::from_fn(n, n, |i, j| t.a_m[i][j]);
    let controllers = (0..robots)
        .map(|i| {
            AdaptiveParams::chapter2(
                a_m.clone(),
                t.gamma,
                t.bandwidth_rad_s,
                t.theta_b,
                t.sigma_b,
                t.eps,
            )
            .and_then(AdaptiveController::new)
            .map_err(|source| NetworkError::Control {
                robot: i + 1,
                source,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let config = NetworkConfig {
        mode: scenario.mode,
        lambda: t.lambda,
        reference: scenario.reference.clone(),
        links: Links::from_graph(&scenario.graph, scenario.delay)?,
        pre_history: scenario.pre_history,
    };
    NetworkLoop::new(plant, x0, maps, controllers, config)
}

/// Runs a scenario (`lacs run net-…`).
///
/// # Errors
/// As [`build_network_loop`]. A run that diverges is not an error: see
/// [`NetworkResult::completed`].
pub fn run_network(scenario: &NetworkScenario) -> Result<NetworkResult, NetworkError> {
    Ok(run_network_loop(scenario, build_network_loop(scenario)?))
}

/// Runs a loop built for a scenario (by [`build_network_loop`] or [`build_network_loop_on`])
/// with the scenario's integration settings, and computes its metrics.
pub fn run_network_loop(scenario: &NetworkScenario, mut lp: NetworkLoop) -> NetworkResult {
    let plant = lp.plant().name().to_string();
    let start = Instant::now();
    let run = simulate(&mut lp, &scenario.simulation);
    let wall_time_s = start.elapsed().as_secs_f64();
    let p2p: Vec<f64> = (0..scenario.reference.dim())
        .map(|k| scenario.reference.peak_to_peak(k))
        .collect();
    let metrics = network_metrics(
        &run,
        scenario.mode,
        &scenario.graph,
        &lp.config().links,
        &p2p,
    );
    NetworkResult {
        name: scenario.name.clone(),
        plant,
        completed: run.outcome.is_completed(),
        outcome: run.outcome.to_string(),
        accepted_steps: run.stats.accepted,
        rejected_steps: run.stats.rejected,
        rhs_evals: run.stats.rhs_evals,
        wall_time_s,
        metrics,
        run,
    }
}
