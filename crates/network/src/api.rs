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
use crate::links::Links;
use crate::metrics::{NetworkMetrics, network_metrics};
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
    let n = scenario.tuning.a_m.len();
    let a_m = DMatrix::from_fn(n, n, |i, j| scenario.tuning.a_m[i][j]);
    let delay_s = scenario
        .graph
        .max_edge_delay()
        .map_or(scenario.delay.upper_bound(), |d| {
            d.max(scenario.delay.upper_bound())
        });
    conditions(
        &scenario.graph,
        &ConditionInputs {
            a_m,
            k: scenario.tuning.bandwidth_rad_s,
            delay_s,
            omega_l: scenario.omega_l,
            omega_h: scenario.omega_h,
            p: scenario.p,
            design: scenario.design(),
        },
    )
}

/// The document of `lacs network conditions --json`: the scenario's name and its
/// [`Conditions`].
#[derive(Debug, Clone, Serialize)]
pub struct ConditionsReport {
    /// Scenario name.
    pub scenario: String,
    /// The Razumikhin and Lyapunov–Krasovskii conditions.
    pub conditions: Conditions,
}

/// [`network_conditions`] of a scenario with its name: one document for every front end.
///
/// # Errors
/// As [`network_conditions`].
pub fn conditions_report(scenario: &NetworkScenario) -> Result<ConditionsReport, NetworkError> {
    Ok(ConditionsReport {
        scenario: scenario.name.clone(),
        conditions: network_conditions(scenario)?,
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
