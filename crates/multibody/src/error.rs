//! Error values of the crate.

use std::path::PathBuf;

/// Everything that can go wrong when building a model or evaluating its dynamics.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A body, joint or coordinate name is used twice.
    #[error("duplicate name `{0}` in the model")]
    DuplicateName(String),
    /// A parent body id does not refer to a body already in the model.
    #[error("unknown parent body id {0}")]
    UnknownBody(usize),
    /// A joint axis is zero or not finite.
    #[error("joint `{name}`: axis must be a finite non-zero vector")]
    BadAxis {
        /// Joint name.
        name: String,
    },
    /// A placement rotation is not orthonormal with determinant +1, or a value is not finite.
    #[error("joint `{name}`: placement is not a finite rigid transform")]
    BadPlacement {
        /// Joint name.
        name: String,
    },
    /// Mass negative, inertia not symmetric, not positive semi-definite, or not finite.
    #[error("body `{name}`: {reason}")]
    BadInertia {
        /// Body name.
        name: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// A vector or matrix has the wrong length.
    #[error("{what}: expected length {expected}, got {got}")]
    Dimension {
        /// Which argument.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// A coordinate index is out of range or listed twice.
    #[error("coordinate index {index} is out of range or repeated (model has {nv} coordinates)")]
    BadCoordinate {
        /// Offending index.
        index: usize,
        /// Number of coordinates of the model.
        nv: usize,
    },
    /// No coordinate or body carries this name.
    #[error("no coordinate or body named `{0}`")]
    UnknownName(String),
    /// A (reduced) mass matrix is not positive definite, so the accelerations are undefined.
    #[error("{what} is not positive definite (pivot {pivot} is {value:e})")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
        /// Index of the failing pivot.
        pivot: usize,
        /// The non-positive pivot value.
        value: f64,
    },
    /// A URDF file could not be read or parsed.
    #[error("{}: {message}", file.display())]
    Urdf {
        /// The file (or a label for a string source).
        file: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// Shorthand result type.
pub type Result<T> = std::result::Result<T, Error>;

/// Checks that a slice has the expected length.
#[inline]
pub(crate) fn check_len(what: &'static str, got: usize, expected: usize) -> Result<()> {
    if got == expected {
        Ok(())
    } else {
        Err(Error::Dimension {
            what,
            expected,
            got,
        })
    }
}
