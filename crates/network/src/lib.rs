//! `lacs-network`: teams of robot arms on one moving platform that talk over delayed links
//! (Chapters 6–7 of the dissertation): directed communication graphs and their Laplacians,
//! per-edge constant and bounded time-varying link delays, the networked adaptive controllers
//! (synchronisation (6.2), (6.13), (6.19)–(6.24); the alternate design (6.123); consensus
//! (7.1); leader–follower (7.35)), their stability conditions (Razumikhin (6.55),
//! Lyapunov–Krasovskii (6.67)–(6.70); the conditions on k (6.80), (7.11) and their conflict
//! with (6.70) (Remark 6.3), [`k_conditions`]; the filter-bandwidth condition of the consensus reference
//! loop (7.3)–(7.5), [`bandwidth`]), metrics, and the validated scenario they run
//! ([`NetworkScenario`], plain data; the files and presets are read by `lacs_scenario`).
//!
//! Each robot runs its own `lacs_control::AdaptiveController` (predictor, projection laws,
//! filter); the whole team and its platform form one DDE integrated by `lacs_dde`, whose dense
//! history serves every delayed neighbour value. No public tool simulates delayed
//! Euler–Lagrange networks as true DDEs, so the network loop, the graph checks and the
//! conditions are written here; eigenvalues go to `faer` through `lacs_lti`, the Lyapunov
//! equation to `lacs_control`.
//!
//! Entry points for the command line: [`Digraph::info`], [`network_conditions`],
//! [`run_network`].
#![warn(missing_docs)]

pub mod api;
pub mod bandwidth;
pub mod conditions;
pub mod error;
pub mod graph;
pub mod k_conditions;
pub mod linear;
pub mod links;
pub mod metrics;
pub mod network_loop;
pub mod reference;
pub mod run;
pub mod scenario;
pub mod testbed;

pub use api::{
    CONFLICT_K_RANGE, ConditionsReport, NetworkResult, build_network_loop, build_network_loop_on,
    condition_inputs, conditions_report, initial_r, k_inputs, network_conditions,
    network_k_condition, network_k_conflict, run_network, run_network_loop,
};
pub use conditions::Conditions;
pub use error::NetworkError;
pub use graph::{Digraph, Edge, GraphInfo};
pub use metrics::NetworkMetrics;
pub use scenario::{NetworkScenario, PlantModel, Tuning};
