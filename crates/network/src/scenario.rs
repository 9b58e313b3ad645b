//! A validated network scenario as plain data: the graph, the link delays, the plant, the
//! controller tuning, the reference and the integration settings of one networked run. The
//! scenario files that produce it (`mode`, `[graph]`, `[delay]`, …) are read by
//! `lacs_scenario::network`.

use crate::conditions::Design;
use crate::graph::Digraph;
use crate::links::{LinkDelay, PreHistory};
use crate::network_loop::Mode;
use crate::reference::Trajectory;
use crate::run::SimOptions;

/// Which plant carries the robots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlantModel {
    /// The multibody Table 6.1 arms on the Sec 6.9 ship (`lacs_plants::ship_arms`; `ship-4arms`
    /// in scenario files).
    Ship4Arms,
    /// The decoupled Table 6.1 surrogate on a prescribed ship-like motion
    /// ([`crate::testbed::ArmsOnPlatform`]; `test-arms` in scenario files).
    TestArms,
}

impl PlantModel {
    /// The model's name in scenario files (`[plant] model = …`).
    pub fn name(self) -> &'static str {
        match self {
            PlantModel::Ship4Arms => "ship-4arms",
            PlantModel::TestArms => "test-arms",
        }
    }
}

/// Controller tuning shared by every robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Tuning {
    /// Γ.
    pub gamma: f64,
    /// A_m,i, row-major n×n.
    pub a_m: Vec<Vec<f64>>,
    /// Filter bandwidth k (rad/s).
    pub bandwidth_rad_s: f64,
    /// λ.
    pub lambda: f64,
    /// θ_b.
    pub theta_b: f64,
    /// σ_b.
    pub sigma_b: f64,
    /// ε.
    pub eps: f64,
}

/// A validated network scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkScenario {
    /// Name.
    pub name: String,
    /// Description.
    pub description: String,
    /// Where it came from (file or `preset:<name>`).
    pub source_name: String,
    /// The controller.
    pub mode: Mode,
    /// The graph (per-edge delays included).
    pub graph: Digraph,
    /// The delay of every edge without its own.
    pub delay: LinkDelay,
    /// What the delayed links deliver before t = 0 (`delay.pre_history`).
    pub pre_history: PreHistory,
    /// The plant.
    pub plant: PlantModel,
    /// Initial joint angles per robot.
    pub q0: Vec<Vec<f64>>,
    /// Controller tuning.
    pub tuning: Tuning,
    /// q_d(t).
    pub reference: Trajectory,
    /// Integration settings.
    pub simulation: SimOptions,
    /// ω_l, ω_h and p of the conditions.
    pub omega_l: f64,
    /// ω_h.
    pub omega_h: f64,
    /// Razumikhin p.
    pub p: f64,
    /// The plant-dependent constants of (6.80)/(7.11) (`[conditions]` `eta_d0`, …).
    pub eta: crate::k_conditions::EtaBounds,
}

impl NetworkScenario {
    /// The design the conditions refer to.
    pub fn design(&self) -> Design {
        if self.mode == Mode::SyncAlternate {
            Design::Alternate
        } else {
            Design::Standard
        }
    }
}

/// Table 6.1 initial joint angles.
pub const TABLE_6_1_Q0: [[f64; 3]; 4] = [
    [2.0, -0.2, -2.0],
    [-2.0, -0.7, 2.0],
    [0.4, 2.0, -0.6],
    [-1.0, -2.0, 0.9],
];
