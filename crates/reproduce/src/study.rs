//! A study regenerates one figure of the dissertation and states its claims as data.

use crate::claim::Claim;
use lacs_report::Figure;

/// A figure a study produced.
#[derive(Debug, Clone)]
pub struct StudyFigure {
    /// File name inside the report directory (`fig4_1.svg`).
    pub file_name: String,
    /// Caption.
    pub caption: String,
    /// The figure.
    pub figure: Figure,
}

/// What a study returns.
#[derive(Debug, Clone, Default)]
pub struct StudyOutput {
    /// Claims, measured or marked not run.
    pub claims: Vec<Claim>,
    /// Figures.
    pub figures: Vec<StudyFigure>,
    /// A paragraph on what was run and what we saw.
    pub text: String,
}

impl StudyOutput {
    /// The output of a study that could not run (its setup failed): one `differs` claim `id`
    /// carrying the error, so the failure shows in the report instead of aborting it.
    pub fn failed(study: &str, id: &str, msg: &str) -> Self {
        Self {
            claims: vec![Claim::qualitative(
                id,
                study,
                "study runs",
                "error",
                false,
                msg.to_string(),
            )],
            ..Self::default()
        }
    }
}

/// Settings shared by every study.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StudyContext {
    /// Run only the cheap part of each study (claims that need long sweeps are marked not run).
    pub quick: bool,
}

/// One registered study.
pub trait Study: Sync {
    /// Identifier, e.g. `fig4.1`.
    fn id(&self) -> &'static str;
    /// Title, e.g. "Fig 4.1 — tracking at ε = 0.04".
    fn title(&self) -> &'static str;
    /// Runs it. Errors are reported as claims with status `differs` and a note, never panics.
    fn run(&self, ctx: &StudyContext) -> StudyOutput;
}
