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

/// Told how far a long study is (sweep points, bisection runs): `(done, total)`.
pub type StudyProgress<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// Settings shared by every study.
#[derive(Clone, Copy)]
pub struct StudyContext<'a> {
    /// Run at the reduced resolution of the default `lacs reproduce` (docs/reproduce.md lists
    /// what each study reduces; claims that need the long sweeps are marked not run); `false`
    /// runs the paper's resolution (`--full`).
    pub quick: bool,
    /// Told the progress of a long study, if anyone listens.
    pub progress: Option<StudyProgress<'a>>,
}

impl StudyContext<'static> {
    /// The reduced resolution, nobody listening.
    pub const REDUCED: StudyContext<'static> = StudyContext {
        quick: true,
        progress: None,
    };
    /// The paper's resolution, nobody listening.
    pub const FULL: StudyContext<'static> = StudyContext {
        quick: false,
        progress: None,
    };
}

impl StudyContext<'_> {
    /// Reports that `done` of `total` steps of the running study are finished.
    pub fn tick(&self, done: usize, total: usize) {
        if let Some(p) = self.progress {
            p(done, total);
        }
    }
}

impl std::fmt::Debug for StudyContext<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StudyContext")
            .field("quick", &self.quick)
            .field("progress", &self.progress.is_some())
            .finish()
    }
}

/// One registered study.
pub trait Study: Sync {
    /// Identifier, e.g. `fig4.1`.
    fn id(&self) -> &'static str;
    /// Title, e.g. "Fig 4.1 — tracking at ε = 0.04".
    fn title(&self) -> &'static str;
    /// Runs it. Errors are reported as claims with status `differs` and a note, never panics.
    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput;
}
