//! Model inspection: the Lagrangian terms of a plant at a configuration ([`crate::Plant::inspect`]),
//! for `lacs model inspect <model or scenario> --q … --qd … --json`.
//!
//! For a plant and (q, q̇) in plant coordinate order it reports the coordinate names, the mass
//! matrix M(q), the bias h(q, q̇) = C(q, q̇) q̇ + G(q) with gravity as the only applied force
//! (sea, suspension and buoyancy forces are excluded), the kinetic energy T = ½ q̇ᵀ M q̇ and the
//! gravitational potential energy U = Σ m_i g z_i (zero at the world origin) — the quantities of
//! M(q) q̈ + h(q, q̇) = τ ((2.92), (2.97)). For the rover these are the unconstrained (2.97): q̇
//! holds all six coordinate rates and the no-side-slip constraint is not applied.

use serde::Serialize;

/// The Lagrangian terms of a model at one (q, q̇), in plant coordinate order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Inspection {
    /// Coordinate names, in order (e.g. `q1, q2, q3, phi_b, x_b, z_b`).
    pub coordinates: Vec<String>,
    /// Mass matrix M(q), row by row.
    pub m: Vec<Vec<f64>>,
    /// h(q, q̇) = C(q, q̇) q̇ + G(q), gravity only.
    pub h: Vec<f64>,
    /// Kinetic energy T (J).
    pub kinetic_energy: f64,
    /// Gravitational potential energy U (J), zero at the world origin.
    pub potential_energy: f64,
}

/// The energy of a plant state, split by origin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Energy {
    /// Kinetic energy T (J).
    pub kinetic: f64,
    /// Gravitational potential energy (J), zero at the world origin.
    pub gravity: f64,
    /// Potential of the platform's conservative forces (J): the springs ½ K q_u² and the
    /// constant buoyancy (−F_b z_b).
    pub platform: f64,
}

impl Energy {
    /// Total mechanical energy (J).
    pub fn total(&self) -> f64 {
        self.kinetic + self.gravity + self.platform
    }

    /// Σ of the magnitudes of the parts, a scale for relative energy errors.
    pub fn magnitude(&self) -> f64 {
        self.kinetic.abs() + self.gravity.abs() + self.platform.abs()
    }
}
