//! Scenario errors: every one names the source (file or preset), the line and column, and the key.

use annotate_snippets::{AnnotationKind, Level, Renderer, Snippet};
use std::ops::Range;

/// A scenario that cannot be run, with its location.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    /// File path or `preset:<name>`.
    pub source_name: String,
    /// 1-based line of the offending value (0 when unknown).
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// Dotted key path, e.g. `controller.gamma` (empty when the error is not about one key).
    pub key: String,
    /// What is wrong, in the user's terms.
    pub message: String,
    /// The rendered source excerpt with the span underlined.
    pub excerpt: String,
}

impl ScenarioError {
    /// An error at byte range `span` of `text`.
    pub fn at(
        source_name: &str,
        text: &str,
        span: Option<Range<usize>>,
        key: &str,
        message: impl Into<String>,
    ) -> Self {
        let message = message.into();
        let (line, column, excerpt) = match span {
            Some(span) if span.start <= text.len() => {
                let span = span.start..span.end.min(text.len()).max(span.start);
                let before = &text[..span.start];
                let line = before.matches('\n').count() + 1;
                let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
                let title = if key.is_empty() {
                    message.clone()
                } else {
                    format!("`{key}`: {message}")
                };
                let report = &[Level::ERROR.primary_title(title.as_str()).element(
                    Snippet::source(text)
                        .path(source_name)
                        .annotation(AnnotationKind::Primary.span(span).label(message.as_str())),
                )];
                (line, column, Renderer::plain().render(report))
            }
            _ => (0, 0, String::new()),
        };
        Self {
            source_name: source_name.to_string(),
            line,
            column,
            key: key.to_string(),
            message,
            excerpt,
        }
    }
}

impl std::fmt::Display for ScenarioError {
    /// One report: the rendered excerpt when there is one (its title names the key and the
    /// message, its arrow line the file, line and column), else `source:line:column: `key`:
    /// message` on one line.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if !self.excerpt.is_empty() {
            let body = self
                .excerpt
                .strip_prefix("error: ")
                .unwrap_or(&self.excerpt);
            return write!(f, "{body}");
        }
        write!(f, "{}", self.source_name)?;
        if self.line > 0 {
            write!(f, ":{}:{}", self.line, self.column)?;
        }
        if !self.key.is_empty() {
            write!(f, ": `{}`", self.key)?;
        }
        write!(f, ": {}", self.message)?;
        Ok(())
    }
}

impl std::error::Error for ScenarioError {}
