//! The dissertation's plants, as the closed loop sees them: a state, a right-hand side driven by
//! the (already delayed) control input, and a description of which components the controller may
//! measure. Nothing in a plant reaches the controller except that measurement.
//!
//! - [`chapter4`]: the abstract systems `ṙ = A(t) r + B(ω u(t − ε) + η(t, r))` of Chapter 4,
//!   (4.102) and (4.104)–(4.106).
//! - [`ship_arm`]: the ship-mounted 3-DOF manipulator of Sec 2.5.1, q = [q1, q2, q3, φ_b, x_b, z_b].
//! - [`rover`]: the mobile manipulator on a suspended platform of Sec 2.6 with the no-side-slip
//!   constraint reduced to independent velocities (2.98)–(2.100).
//! - [`fixed_arm`]: the fixed-base 3-DOF arm of Sec 3.1 (geometry chosen and documented there).
//! - [`ship_arms`]: N arms of different sizes on one ship (Sec 6.9, Table 6.1).
//! - [`urdf_arm`]: a URDF arm mounted on any of those platforms.
//! - [`equations`]: plants written as expressions — a Lagrangian from T, U and forces, or a
//!   state-space ẋ = f(t, x, u), y = D x — parsed, differentiated and compiled once.
//! - [`inspect`]: M(q), h(q, q̇) and the energies of a named model, for `lacs model inspect`.
//!
//! The multibody plants are built from the dissertation's kinematic descriptions with
//! `lacs-multibody` (the printed energies are partly garbled and serve as cross-checks; each
//! module says where they disagree). They keep the multibody tree order inside and expose the
//! paper's coordinate order, actuated coordinates first.

pub mod chapter4;
pub mod equations;
pub mod error;
pub mod fixed_arm;
mod generated;
pub mod inspect;
mod mount;
pub mod rover;
pub mod ship_arm;
pub mod ship_arms;
pub mod urdf_arm;

/// How the controller's tracking vector r is formed from a plant state.
#[derive(Debug, Clone, PartialEq)]
pub enum Measurement {
    /// The plant is written directly in the tracking variable: r = x[..dim] (Chapters 4–5).
    Direct {
        /// Length of r.
        dim: usize,
    },
    /// A Lagrangian plant: one [`Channel`] per actuated degree of freedom, from which the closed
    /// loop forms the sliding variable (2.49) (or, for rate channels, the rate error (2.102)).
    Lagrangian {
        /// The measured channels, in control-input order.
        channels: Vec<Channel>,
    },
}

/// One measured channel of a Lagrangian plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// An actuated coordinate: r = q̇ − q̇_d + λ (q − q_d); the output is the position q.
    Position {
        /// State index of the position q.
        q: usize,
        /// State index of its velocity q̇.
        qd: usize,
    },
    /// An actuated rate without a position target (the rover's speed s, (2.102)): r = v − v_d;
    /// the output is the rate v.
    Rate {
        /// State index of the rate v.
        v: usize,
    },
}

impl Channel {
    /// State index of the channel's output (the position, or the rate).
    pub fn output_index(&self) -> usize {
        match *self {
            Channel::Position { q, .. } => q,
            Channel::Rate { v } => v,
        }
    }
}

impl Measurement {
    /// Length of the tracking vector r the controller works with.
    pub fn r_dim(&self) -> usize {
        match self {
            Measurement::Direct { dim } => *dim,
            Measurement::Lagrangian { channels } => channels.len(),
        }
    }
}

/// A plant of the closed loop: `ẋ = f(t, x, u)`, where `u` is the control that reaches the plant
/// (the simulator applies any input delay before calling [`Plant::rhs`]).
pub trait Plant: Send + Sync {
    /// Short identifier, e.g. `ch4-3d`.
    fn name(&self) -> &str;
    /// Plant state dimension.
    fn state_dim(&self) -> usize;
    /// Number of control inputs.
    fn input_dim(&self) -> usize;
    /// Names of the state components, in order, with units where they have one (`r1`, `q1_rad`).
    fn state_names(&self) -> Vec<String>;
    /// What the controller measures.
    fn measurement(&self) -> Measurement;
    /// Right-hand side ẋ = f(t, x, u). Must not allocate.
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]);
    /// The model-based ("computed") torque: the inputs `u` that give the measured channels the
    /// accelerations `accel` at time t and state x (q̈ of a position channel, v̇ of a rate
    /// channel, in channel order), with the unactuated coordinates moving as the full model says
    /// — collocated partial feedback linearisation with the plant's own M(q), h(q, q̇) and
    /// platform forces (the "perfect cancellation" ideal the adaptive controller is compared
    /// against). Must not allocate. The default: the plant offers no model.
    fn model_torque(
        &self,
        t: f64,
        x: &[f64],
        accel: &[f64],
        u: &mut [f64],
    ) -> Result<(), error::PlantError> {
        let _ = (t, x, accel, u);
        Err(error::PlantError::NoModel)
    }
    /// The Lagrangian terms at (q, q̇) in plant coordinate order: M(q), h(q, q̇) with gravity as
    /// the only applied force, T and U (see [`inspect`]), for `lacs model inspect`. The default:
    /// the plant offers no model (the Chapter 4 systems are not Lagrangian).
    fn inspect(&self, q: &[f64], qd: &[f64]) -> Result<inspect::Inspection, error::PlantError> {
        let _ = (q, qd);
        Err(error::PlantError::NoModel)
    }
}
