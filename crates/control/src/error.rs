//! Errors of the control crate.

/// Everything that can go wrong when building a controller, a filter or solving a Lyapunov
/// equation. Each message names the offending parameter.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// A matrix that must be square is not.
    #[error("`{name}` must be square, got {rows}×{cols}")]
    NotSquare {
        /// Parameter name.
        name: &'static str,
        /// Number of rows found.
        rows: usize,
        /// Number of columns found.
        cols: usize,
    },
    /// A matrix or vector has the wrong size.
    #[error("`{name}` has the wrong size: expected {expected}, got {found}")]
    DimensionMismatch {
        /// Parameter name.
        name: &'static str,
        /// Expected size, e.g. "3×3" or "length 3".
        expected: String,
        /// Size found.
        found: String,
    },
    /// A matrix or vector is empty where at least one entry is needed.
    #[error("`{name}` must not be empty")]
    Empty {
        /// Parameter name.
        name: &'static str,
    },
    /// A parameter contains NaN or an infinity.
    #[error("`{name}` contains a non-finite value")]
    NonFinite {
        /// Parameter name.
        name: &'static str,
    },
    /// A matrix that must be Hurwitz (every eigenvalue with negative real part) is not.
    #[error("`{name}` must be Hurwitz (every eigenvalue with negative real part)")]
    NotHurwitz {
        /// Parameter name.
        name: &'static str,
    },
    /// A scalar that must be strictly positive is not.
    #[error("`{name}` must be > 0, got {value}")]
    NotPositive {
        /// Parameter name.
        name: &'static str,
        /// Value found.
        value: f64,
    },
    /// The projection tolerance is outside (0, bound).
    #[error("`eps` must lie in (0, {bound_name}) = (0, {bound}), got {eps}")]
    ToleranceOutOfRange {
        /// Tolerance found.
        eps: f64,
        /// Name of the bound it is compared with.
        bound_name: &'static str,
        /// Value of that bound.
        bound: f64,
    },
    /// An initial estimate lies outside its projection ball, so (2.34) would not apply.
    #[error("`{name}` has Euclidean norm {norm}, above its bound {bound_name} = {bound}")]
    InitialEstimateOutOfBounds {
        /// Parameter name.
        name: &'static str,
        /// Euclidean norm of the estimate.
        norm: f64,
        /// Name of the bound.
        bound_name: &'static str,
        /// Value of the bound.
        bound: f64,
    },
    /// A matrix that must be invertible (or of full column rank) is singular to working precision.
    #[error("`{name}` is singular (or rank deficient) to working precision")]
    Singular {
        /// Parameter or expression name.
        name: &'static str,
    },
    /// A matrix that must be symmetric is not.
    #[error("`{name}` must be symmetric")]
    NotSymmetric {
        /// Parameter name.
        name: &'static str,
    },
    /// The Lyapunov equation has no unique solution (A has eigenvalues λᵢ + λⱼ = 0).
    #[error("the Lyapunov equation for `{name}` is singular: no unique solution")]
    SingularLyapunov {
        /// Name of the system matrix.
        name: &'static str,
    },
    /// The Kronecker Lyapunov solver is meant for small matrices only.
    #[error("`{name}` is {n}×{n}; the Lyapunov solver handles at most {max}×{max}")]
    TooLarge {
        /// Parameter name.
        name: &'static str,
        /// Size found.
        n: usize,
        /// Largest size handled.
        max: usize,
    },
    /// A polynomial's leading (highest-power) coefficient is zero.
    #[error("the leading coefficient of `{name}` is zero")]
    ZeroLeadingCoefficient {
        /// Parameter name.
        name: &'static str,
    },
    /// A filter numerator has every coefficient zero.
    #[error("the filter numerator is identically zero")]
    ZeroNumerator,
    /// A filter transfer function is not strictly proper.
    #[error(
        "the filter must be strictly proper: numerator degree {num_degree} must be below denominator degree {den_degree}"
    )]
    NotStrictlyProper {
        /// Degree of the numerator.
        num_degree: usize,
        /// Degree of the denominator.
        den_degree: usize,
    },
    /// A filter denominator has a root with non-negative real part (Routh–Hurwitz test failed).
    #[error("the filter denominator {den:?} is not Hurwitz (Routh–Hurwitz test failed)")]
    UnstableFilter {
        /// Denominator coefficients, highest power first, as given.
        den: Vec<f64>,
    },
}
