//! The plain-data descriptions of the equation plants, as a scenario file gives them.

/// A Lagrangian plant M(q) q̈ + h(q, q̇) = Q(t, q, q̇) + B u (the Euler–Lagrange form (2.92))
/// described by its energies.
///
/// Expressions may use time `t`, the coordinates, their velocities `<name>_dot`, the
/// parameters, the definitions, the constant `pi`, the functions of [`lacs_symbolic::FUNCTIONS`]
/// and `dt(e)` = Σ_i ∂e/∂q_i q̇_i + ∂e/∂t, the total time derivative of an expression of
/// (t, q) (so a kinetic energy can be written from positions: `0.5*m*(dt(px)^2 + dt(pz)^2)`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LagrangianSpec {
    /// Plant name (the closed loop's identifier).
    pub name: String,
    /// The generalised coordinates q, in state order.
    pub coordinates: Vec<String>,
    /// The actuated coordinates, in control-input order: u_i is the generalised force on the
    /// i-th of them.
    pub actuated: Vec<String>,
    /// Named constants.
    pub parameters: Vec<(String, f64)>,
    /// Named intermediate expressions; they may refer to each other in any order (no cycles).
    pub definitions: Vec<(String, String)>,
    /// The kinetic energy T(q, q̇), quadratic in q̇.
    pub kinetic: String,
    /// The potential energy U(q).
    pub potential: String,
    /// Generalised forces Q_j(t, q, q̇) on named coordinates (springs, dampers, disturbances);
    /// coordinates not listed get none.
    pub forces: Vec<(String, String)>,
}

/// A state-space plant ẋ = f(t, x, u), y = D x (the form of Chapters 4–5, e.g. (4.1)).
///
/// Expressions may use time `t`, the states, the inputs, the parameters, the definitions, the
/// constant `pi` and the functions of [`lacs_symbolic::FUNCTIONS`] (not `dt`); outputs may use
/// the states, parameters and definitions only, and must be linear in the states.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StateSpaceSpec {
    /// Plant name (the closed loop's identifier).
    pub name: String,
    /// The state components x, in order.
    pub states: Vec<String>,
    /// The inputs u, in order.
    pub inputs: Vec<String>,
    /// Named constants.
    pub parameters: Vec<(String, f64)>,
    /// Named intermediate expressions; they may refer to each other in any order (no cycles).
    pub definitions: Vec<(String, String)>,
    /// ẋ_i = f_i(t, x, u), one per state, in state order.
    pub dynamics: Vec<String>,
    /// The measured outputs y_k = D_k x.
    pub outputs: Vec<String>,
}
