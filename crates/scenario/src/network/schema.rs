//! The network file as written: `mode`, `[graph]`, `[plant]`, `[leader]` and `[conditions]`
//! are its own; `[delay]`, `[controller]`, `[reference]` and `[simulation]` are the sections
//! single-robot files have too ([`crate::schema`]), read by the same validators.

use crate::schema::{RawController, RawDelay, RawReference, RawSimulation};
use serde::Deserialize;
use toml::Spanned;

/// An edge as written: `[from, to]` or `{ from, to, delay_s }` (1-based); read by hand, other
/// keys refused (`crate::shape`).
#[derive(Debug, Clone)]
pub enum RawEdge {
    /// `[from, to]`.
    Pair([i64; 2]),
    /// `{ from, to, delay_s }`.
    Table {
        /// Sending node.
        from: i64,
        /// Receiving node.
        to: i64,
        /// This edge's delay (s).
        delay_s: Option<f64>,
    },
}

/// `[graph]` (or a whole graph file).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGraph {
    /// A graph preset name.
    pub preset: Option<Spanned<String>>,
    /// Number of nodes (default: the largest node named in `edges`).
    pub nodes: Option<Spanned<i64>>,
    /// The edges.
    pub edges: Option<Spanned<Vec<Spanned<RawEdge>>>>,
    /// A leader (graph files only; scenarios use `[leader]`).
    pub leader: Option<Spanned<i64>>,
}

/// `[plant]` of a network file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawNetworkPlant {
    /// `ship-4arms` or `test-arms`.
    pub model: Spanned<String>,
    /// Initial joint angles, one row per robot (default Table 6.1).
    pub initial_q: Option<Spanned<Vec<Vec<f64>>>>,
}

/// `[leader]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLeader {
    /// The leader (1-based).
    pub index: Spanned<i64>,
    /// Its tracking gain c.
    pub gain: Option<Spanned<f64>>,
}

/// `[conditions]`: the bounds the stability conditions use.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawConditions {
    /// ω_l (default 1).
    pub omega_l: Option<Spanned<f64>>,
    /// ω_h (default 1).
    pub omega_h: Option<Spanned<f64>>,
    /// Razumikhin p ≥ 1 (default 1).
    pub p: Option<Spanned<f64>>,
    /// d_0 of d_i(δ) = [‖A_m‖∞] + d_0 + d_1 δ in (6.80)/(7.11) (default 0).
    pub eta_d0: Option<Spanned<f64>>,
    /// d_1 (default 0).
    pub eta_d1: Option<Spanned<f64>>,
    /// Z ≥ sup ‖η_i(t, 0)‖∞ (default 0).
    pub eta_z: Option<Spanned<f64>>,
    /// q̄ of (6.83) (default 0).
    pub q_bar: Option<Spanned<f64>>,
    /// R_1 ≥ 1 of (7.8) (default 1).
    pub r1: Option<Spanned<f64>>,
    /// R_2 ≥ 0 of (7.8) (default 0).
    pub r2: Option<Spanned<f64>>,
}

/// The whole network scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawNetworkScenario {
    /// Name.
    pub name: Option<Spanned<String>>,
    /// One-line description.
    pub description: Option<Spanned<String>>,
    /// `sync`, `sync-alternate`, `consensus` or `leader`.
    pub mode: Spanned<String>,
    /// `[graph]`.
    pub graph: Spanned<RawGraph>,
    /// `[delay]`.
    #[serde(default)]
    pub delay: Option<Spanned<RawDelay>>,
    /// `[plant]`.
    pub plant: Spanned<RawNetworkPlant>,
    /// `[controller]`.
    #[serde(default)]
    pub controller: Option<Spanned<RawController>>,
    /// `[leader]`.
    #[serde(default)]
    pub leader: Option<Spanned<RawLeader>>,
    /// `[reference]`.
    #[serde(default)]
    pub reference: Option<Spanned<RawReference>>,
    /// `[simulation]`.
    #[serde(default)]
    pub simulation: Option<Spanned<RawSimulation>>,
    /// `[conditions]`.
    #[serde(default)]
    pub conditions: Option<Spanned<RawConditions>>,
}
