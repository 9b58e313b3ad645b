//! Error values returned by every fallible operation of the crate.

use thiserror::Error;

/// Everything that can go wrong in the LTI and DDE numerics.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LtiError {
    /// Matrix or polynomial dimensions do not fit together.
    #[error("dimension mismatch: {0}")]
    Dimension(String),
    /// An argument is outside its valid range (negative delay, empty polynomial, NaN, ...).
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
    /// A matrix that must be inverted is singular (to working precision).
    #[error("singular matrix: {0}")]
    Singular(String),
    /// The system must be asymptotically stable for this operation (e.g. an L1 norm).
    #[error("system is not asymptotically stable (spectral abscissa {spectral_abscissa})")]
    Unstable {
        /// Largest real part of the eigenvalues of A.
        spectral_abscissa: f64,
    },
    /// An iterative linear-algebra kernel (eigenvalues, SVD) did not converge.
    #[error("no convergence: {0}")]
    NoConvergence(String),
    /// A bound could not be certified (e.g. no exponential-decay rate could be verified).
    #[error("bound not certified: {0}")]
    Uncertified(String),
    /// A transfer function is improper (numerator degree above denominator degree) where a
    /// proper one is needed.
    #[error("improper transfer function: numerator degree {num} > denominator degree {den}")]
    Improper {
        /// Numerator degree.
        num: usize,
        /// Denominator degree.
        den: usize,
    },
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, LtiError>;
