//! Error values of the network crate.

use lacs_control::ControlError;

/// Everything that can go wrong when building, checking or running a network.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NetworkError {
    /// A malformed graph (node out of range, self loop, repeated edge, bad leader).
    #[error("graph: {0}")]
    Graph(String),
    /// Sizes that do not fit together (robots, joints, inputs, initial states).
    #[error("dimension mismatch: {0}")]
    Dimension(String),
    /// A link delay that is negative, non-finite or not bounded as declared.
    #[error("link delay: {0}")]
    Delay(String),
    /// The graph lacks the connectivity the chosen controller needs.
    #[error("connectivity: {0}")]
    Connectivity(String),
    /// A controller tuning refused by `lacs-control`.
    #[error("controller of robot {robot}: {source}")]
    Control {
        /// The robot (1-based).
        robot: usize,
        /// Why the tuning was refused.
        source: ControlError,
    },
    /// An eigenvalue or Lyapunov computation failed.
    #[error("numerics: {0}")]
    Numerics(String),
}
