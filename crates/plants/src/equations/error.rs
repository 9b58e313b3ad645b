//! The one error type of the equation plants: which field of the spec (`kinetic`, `potential`,
//! `definitions.px`, `dynamics[1]`, `forces.th`, `outputs[0]`, …), where inside that field's
//! expression string (byte offset and length), and what is wrong. A scenario reader adds the
//! file, line and column of the string.

use lacs_symbolic::{ErrorKind, ExprError};

/// Everything that can be wrong with a [`super::LagrangianSpec`] or [`super::StateSpaceSpec`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EquationError {
    /// The field's text is not an expression.
    #[error("{field}: syntax error at byte {offset}: {message}")]
    Syntax {
        /// The spec field, e.g. `kinetic` or `dynamics[1]`.
        field: String,
        /// Byte offset of the offending token inside the field's string.
        offset: usize,
        /// Its length in bytes.
        len: usize,
        /// What is wrong.
        message: String,
    },
    /// A name that is neither a variable, a parameter nor a definition.
    #[error("{field}: at byte {offset}: {message}")]
    UnknownSymbol {
        /// The spec field.
        field: String,
        /// Byte offset of the name.
        offset: usize,
        /// Its length in bytes.
        len: usize,
        /// The name used.
        name: String,
        /// The names the field may use, in declaration order.
        declared: Vec<String>,
        /// The message, listing the declared names.
        message: String,
    },
    /// Definitions that refer to each other in a circle.
    #[error("{field}: at byte {offset}: {message}")]
    Cycle {
        /// `definitions.<name>` of the first definition on the cycle.
        field: String,
        /// Byte offset of its reference to the next definition on the cycle.
        offset: usize,
        /// Length of that reference.
        len: usize,
        /// The definitions on the cycle, the first repeated at the end.
        cycle: Vec<String>,
        /// The message, showing the cycle.
        message: String,
    },
    /// The kinetic energy is not quadratic in the velocities: M = ∂²T/∂q̇² depends on q̇.
    #[error("{field}: {message}")]
    NotQuadratic {
        /// `kinetic`.
        field: String,
        /// 0: the whole expression is concerned.
        offset: usize,
        /// Length of the kinetic-energy string.
        len: usize,
        /// Which entry of M depends on which velocity.
        message: String,
    },
    /// An output of a state-space plant that is not linear in the state (y = D x needed).
    #[error("{field}: {message}")]
    NonLinearOutput {
        /// `outputs[k]`.
        field: String,
        /// 0: the whole expression is concerned.
        offset: usize,
        /// Length of the output's string.
        len: usize,
        /// Which dependence breaks linearity.
        message: String,
    },
    /// Anything else: a bad or repeated name, a wrong count, an unknown function, a misused
    /// `dt(…)`, a potential that depends on velocities.
    #[error("{field}: at byte {offset}: {message}")]
    Invalid {
        /// The spec field.
        field: String,
        /// Byte offset inside the field's string (0 when the whole string is concerned).
        offset: usize,
        /// Length in bytes.
        len: usize,
        /// What is wrong.
        message: String,
    },
}

impl EquationError {
    /// The spec field the error is about.
    pub fn field(&self) -> &str {
        match self {
            Self::Syntax { field, .. }
            | Self::UnknownSymbol { field, .. }
            | Self::Cycle { field, .. }
            | Self::NotQuadratic { field, .. }
            | Self::NonLinearOutput { field, .. }
            | Self::Invalid { field, .. } => field,
        }
    }

    /// Byte offset and length of the offending text inside the field's string.
    pub fn span(&self) -> (usize, usize) {
        match self {
            Self::Syntax { offset, len, .. }
            | Self::UnknownSymbol { offset, len, .. }
            | Self::Cycle { offset, len, .. }
            | Self::NotQuadratic { offset, len, .. }
            | Self::NonLinearOutput { offset, len, .. }
            | Self::Invalid { offset, len, .. } => (*offset, *len),
        }
    }

    /// The message without the field and position.
    pub fn message(&self) -> &str {
        match self {
            Self::Syntax { message, .. }
            | Self::UnknownSymbol { message, .. }
            | Self::Cycle { message, .. }
            | Self::NotQuadratic { message, .. }
            | Self::NonLinearOutput { message, .. }
            | Self::Invalid { message, .. } => message,
        }
    }

    /// An [`EquationError::Invalid`] about a whole field of `len` bytes.
    pub(crate) fn invalid(
        field: impl Into<String>,
        len: usize,
        message: impl Into<String>,
    ) -> Self {
        Self::Invalid {
            field: field.into(),
            offset: 0,
            len,
            message: message.into(),
        }
    }

    /// The expression error `e` of `field`.
    pub(crate) fn from_expr(field: &str, e: ExprError) -> Self {
        let (field, offset, len, message) =
            (field.to_owned(), e.span.offset, e.span.len, e.message);
        match e.kind {
            ErrorKind::Syntax => Self::Syntax {
                field,
                offset,
                len,
                message,
            },
            ErrorKind::UnknownSymbol { name, declared } => Self::UnknownSymbol {
                field,
                offset,
                len,
                name,
                declared,
                message,
            },
            ErrorKind::UnknownFunction(_) | ErrorKind::Arity | ErrorKind::TimeDerivative => {
                Self::Invalid {
                    field,
                    offset,
                    len,
                    message,
                }
            }
        }
    }
}
