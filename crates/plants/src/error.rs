//! Errors of plant construction and model inspection.

/// Everything that can go wrong when building a plant or inspecting a model.
#[derive(Debug, thiserror::Error)]
pub enum PlantError {
    /// A vector has the wrong length.
    #[error("{what}: expected {expected} values, got {got}")]
    Dimension {
        /// Which argument (e.g. `q`).
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// A physical parameter is out of its range (a length ≤ 0, a negative mass, a non-finite
    /// value, …).
    #[error("parameter `{name}` = {value}: {reason}")]
    Parameter {
        /// Parameter name, as in the params struct.
        name: String,
        /// The value given.
        value: f64,
        /// What is required of it.
        reason: &'static str,
    },
    /// A URDF arm that has no moving joint gives a plant without inputs.
    #[error("{source_name}: the arm has no revolute or prismatic joint")]
    NoActuatedJoint {
        /// The file (or label) the arm came from.
        source_name: String,
    },
    /// The plant offers no model for computed torque ([`crate::Plant::model_torque`]).
    #[error("the plant offers no model for computed torque")]
    NoModel,
    /// The model-based torque is undefined at this state (a singular mass matrix of the
    /// unactuated coordinates, or non-finite values).
    #[error("computed torque undefined at this state: {0}")]
    Singular(&'static str),
    /// The multibody layer refused the model or the evaluation (e.g. a URDF parse error or a
    /// mass matrix that is not positive definite).
    #[error(transparent)]
    Multibody(#[from] lacs_multibody::Error),
}

/// Checks a slice length.
pub(crate) fn check_len(what: &'static str, got: usize, expected: usize) -> Result<(), PlantError> {
    if got == expected {
        Ok(())
    } else {
        Err(PlantError::Dimension {
            what,
            expected,
            got,
        })
    }
}

/// A parameter that must be finite and > 0 (lengths, the ship's mass).
pub(crate) fn positive(name: &str, value: f64) -> Result<(), PlantError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(PlantError::Parameter {
            name: name.to_owned(),
            value,
            reason: "must be finite and positive",
        })
    }
}

/// A parameter that must be finite and ≥ 0 (masses, stiffnesses, damping, gravity).
pub(crate) fn non_negative(name: &str, value: f64) -> Result<(), PlantError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(PlantError::Parameter {
            name: name.to_owned(),
            value,
            reason: "must be finite and non-negative",
        })
    }
}

/// A parameter that must be finite (offsets such as d_A, which may be negative).
pub(crate) fn finite(name: &str, value: f64) -> Result<(), PlantError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(PlantError::Parameter {
            name: name.to_owned(),
            value,
            reason: "must be finite",
        })
    }
}
