//! Errors of parsing and lowering an expression, located by byte offset in its source string.

/// Where in an expression string a problem sits: byte offset and length of the offending token.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Span {
    /// Byte offset of the token's first byte.
    pub offset: usize,
    /// Length of the token in bytes (0 at the end of the input).
    pub len: usize,
}

impl Span {
    /// The span of `len` bytes from `offset`.
    pub fn new(offset: usize, len: usize) -> Self {
        Self { offset, len }
    }
}

/// What kind of problem an [`ExprError`] is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ErrorKind {
    /// The text is not an expression (a stray character, a missing operand or parenthesis).
    Syntax,
    /// A name that the scope does not declare.
    UnknownSymbol {
        /// The name used.
        name: String,
        /// The names the scope declares, in declaration order.
        declared: Vec<String>,
    },
    /// A function name that is not one of [`crate::FUNCTIONS`].
    UnknownFunction(String),
    /// A known function called with the wrong number of arguments.
    Arity,
    /// `dt(…)` where no time derivative is defined, or of an expression containing velocities.
    TimeDerivative,
}

/// A problem in one expression string, with the offending token's position.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("at byte {}: {message}", span.offset)]
pub struct ExprError {
    /// Which token (byte offset and length inside the expression string).
    pub span: Span,
    /// What kind of problem.
    pub kind: ErrorKind,
    /// What is wrong, in the user's terms.
    pub message: String,
}

impl ExprError {
    /// An error of `kind` at `span`.
    pub fn new(span: Span, kind: ErrorKind, message: impl Into<String>) -> Self {
        Self {
            span,
            kind,
            message: message.into(),
        }
    }

    /// A syntax error at `span`.
    pub fn syntax(span: Span, message: impl Into<String>) -> Self {
        Self::new(span, ErrorKind::Syntax, message)
    }
}
