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

/// A problem in one expression string, with the offending token's position.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("at byte {}: {message}", span.offset)]
pub struct ExprError {
    /// Which token (byte offset and length inside the expression string).
    pub span: Span,
    /// What is wrong, in the user's terms.
    pub message: String,
}

impl ExprError {
    /// An error at `span`.
    pub fn new(span: Span, message: impl Into<String>) -> Self {
        Self {
            span,
            message: message.into(),
        }
    }
}
