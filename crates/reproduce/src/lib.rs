//! Reproduction of the dissertation as a product feature: a registry of studies, each
//! regenerating one figure and stating its claims as data, and a report writer that puts the
//! paper's values and ours side by side (`summary.json`, SVG figures, a self-contained
//! `index.html`).
//!
//! The report is built like a build system builds: each finished study is stored under the
//! output directory ([`cache`]), keyed by its inputs, so a rerun recomputes only what changed
//! and a killed run resumes; the page and `summary.json` are rewritten after every study.

pub mod artifacts;
pub mod cache;
pub mod chapter2;
pub mod chapter3_delay;
pub mod chapter3_hopf;
pub mod chapter4;
pub mod chapter4_pade;
pub mod chapter6_7;
pub mod chapter6_7_claims;
pub mod claim;
pub mod page;
pub mod plan;
pub mod streamed;
pub mod study;

pub use claim::{Category, Claim, Criterion, Status};
pub use study::{Study, StudyContext, StudyFigure, StudyOutput};

use lacs_report::html::FigureRef;
use lacs_report::output::MarkedDir;
use lacs_report::{ReportError, render_svg};
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Every registered study, in report order.
pub fn registry() -> Vec<Box<dyn Study>> {
    vec![
        Box::new(chapter2::Fig2_3),
        Box::new(chapter2::Fig2_4),
        Box::new(chapter2::Fig2_5),
        Box::new(chapter2::Fig2_6),
        Box::new(chapter2::Fig2_9),
        Box::new(chapter4::Fig4_1),
        Box::new(chapter4::Fig4_2),
        Box::new(chapter4_pade::Fig4_3),
        Box::new(chapter4_pade::Fig4_4),
        Box::new(chapter4_pade::Fig4_5),
        Box::new(chapter3_delay::Sec3_1),
        Box::new(chapter3_delay::Fig3_5),
        Box::new(chapter3_delay::Fig2_7),
        Box::new(chapter3_hopf::Fig3_6),
        Box::new(chapter3_hopf::Fig3_7),
        Box::new(chapter3_hopf::Fig3_8),
        Box::new(chapter6_7::Fig6_4),
        Box::new(chapter6_7::Fig7_2),
        Box::new(chapter6_7::Fig7_3),
        Box::new(chapter6_7::Fig7_4),
        Box::new(chapter6_7::BandwidthTradeOff),
        Box::new(chapter6_7_claims::Sec6Conditions),
        Box::new(chapter6_7_claims::Sec7Observations),
    ]
}

/// Where a study stands in a report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StudyState {
    /// Finished (now or by an earlier run of the same build); its claims are in the report.
    Done,
    /// Selected and not finished yet.
    Pending,
    /// Not selected (`--only`) and not finished by an earlier run of this build.
    NotRun,
}

/// One study's line in `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyLine {
    /// Study id.
    pub id: String,
    /// Title.
    pub title: String,
    /// Where it stands.
    pub state: StudyState,
}

/// `summary.json`: deterministic (no times), so an interrupted and resumed run writes the same
/// file as an uninterrupted one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// "reduced" (the default) or "full".
    pub resolution: String,
    /// Every registered study and where it stands.
    pub studies: Vec<StudyLine>,
    /// Every claim of every finished study.
    pub claims: Vec<Claim>,
}

impl Summary {
    /// Number of claims with this status.
    pub fn count(&self, status: Status) -> usize {
        self.claims.iter().filter(|c| c.status == status).count()
    }

    /// Number of claims in this category.
    pub fn count_category(&self, category: Category) -> usize {
        self.claims
            .iter()
            .filter(|c| c.category == category)
            .count()
    }

    /// Number of studies in this state.
    pub fn count_studies(&self, state: StudyState) -> usize {
        self.studies.iter().filter(|s| s.state == state).count()
    }
}

/// Errors writing the report.
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    /// No study matched the filter.
    #[error("no study matches `{0}`; known: {1}")]
    UnknownStudy(String, String),
    /// Writing failed.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// JSON serialisation failed.
    #[error("summary.json: {0}")]
    Json(#[from] serde_json::Error),
}

/// How to run `reproduce`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Options<'a> {
    /// Run only studies whose id starts with this.
    pub only: Option<&'a str>,
    /// The paper's resolution instead of the reduced one.
    pub full: bool,
    /// Recompute selected studies even if a stored result is valid.
    pub force: bool,
}

/// What `reproduce` tells its observer.
#[derive(Clone, Copy)]
pub enum Event<'a> {
    /// The studies to compute (not reused), with their expected costs (s), before the first.
    Planned {
        /// `(study, expected seconds)` in run order.
        studies: &'a [(&'a dyn Study, f64)],
        /// Selected studies reused from the output directory.
        reused: usize,
    },
    /// A study starts.
    Started {
        /// The study.
        study: &'a dyn Study,
        /// Its expected cost (s).
        expected_s: f64,
    },
    /// A long study is `done` of `total` steps through (sweep points, bisection runs).
    Step {
        /// Steps finished.
        done: usize,
        /// Steps in all.
        total: usize,
    },
    /// A study finished and its result is stored.
    Finished {
        /// The study.
        study: &'a dyn Study,
        /// Wall time (s).
        seconds: f64,
    },
}

/// Observer of a run: returning `ControlFlow::Break` after a [`Event::Finished`] stops the run
/// there (the report then shows the rest as pending); other events ignore the answer.
pub type Observer<'a> = &'a (dyn Fn(Event<'_>) -> ControlFlow<()> + Sync);

/// The studies `only` selects (all for `None`), or the error naming the known ones.
pub fn select(only: Option<&str>) -> Result<Vec<Box<dyn Study>>, ReproduceError> {
    let studies: Vec<Box<dyn Study>> = registry()
        .into_iter()
        .filter(|s| only.is_none_or(|o| s.id().starts_with(o)))
        .collect();
    if studies.is_empty() {
        let known: Vec<&str> = registry().iter().map(|s| s.id()).collect();
        return Err(ReproduceError::UnknownStudy(
            only.unwrap_or_default().to_string(),
            known.join(", "),
        ));
    }
    Ok(studies)
}

/// Expected wall time of `study` at a resolution: what its last stored run at that resolution
/// took in `dir`, else the measured cost of its [`plan::Plan`].
pub fn expected_cost_s(dir: &Path, study: &dyn Study, quick: bool) -> f64 {
    cache::load(dir, study.id())
        .filter(|e| e.quick == quick)
        .map(|e| e.seconds)
        .or_else(|| plan::plan_of(study.id()).map(|p| p.cost_s(quick)))
        .unwrap_or(1.0)
}

/// Runs the selected studies into `out`, reusing every stored result that is valid for this
/// build and resolution (unless `force`), storing each finished study at once and rewriting
/// `index.html` and `summary.json` after each. The report lists every registered study:
/// selected ones not finished yet as pending, unselected ones from earlier runs of this build
/// if stored, else as not run.
pub fn reproduce(
    out: &Path,
    opts: &Options<'_>,
    observer: Observer<'_>,
) -> Result<(Summary, PathBuf), ReproduceError> {
    let quick = !opts.full;
    let selected = select(opts.only)?;
    let dir = MarkedDir::open(out)?;
    let all = registry();
    // Stored results valid for this build and resolution, by registry index.
    let mut done: Vec<Option<cache::Entry>> = all
        .iter()
        .map(|s| cache::load_valid(dir.path(), s.id(), &cache::key(s.id(), quick)))
        .collect();
    let is_selected = |id: &str| selected.iter().any(|s| s.id() == id);
    if opts.force {
        for (slot, s) in done.iter_mut().zip(&all) {
            if is_selected(s.id()) {
                *slot = None;
            }
        }
    }
    let todo: Vec<(&dyn Study, f64)> = all
        .iter()
        .zip(&done)
        .filter(|(s, d)| d.is_none() && is_selected(s.id()))
        .map(|(s, _)| (s.as_ref(), expected_cost_s(dir.path(), s.as_ref(), quick)))
        .collect();
    let reused = selected.len() - todo.len();
    let _ = observer(Event::Planned {
        studies: &todo,
        reused,
    });
    let write = |done: &[Option<cache::Entry>]| -> Result<Summary, ReproduceError> {
        let summary = summary_of(&all, done, &is_selected, quick);
        dir.write(
            "summary.json",
            serde_json::to_string_pretty(&summary)?.as_bytes(),
        )?;
        let html = page::render(&all, done, &summary, dir.path())?;
        dir.write("index.html", html.as_bytes())?;
        Ok(summary)
    };
    let mut summary = write(&done)?;
    let step = |d: usize, t: usize| {
        let _ = observer(Event::Step { done: d, total: t });
    };
    for &(study, expected_s) in &todo {
        let _ = observer(Event::Started { study, expected_s });
        let start = Instant::now();
        let ctx = StudyContext {
            quick,
            progress: Some(&step),
        };
        let entry = run_study(&dir, study, &ctx, start)?;
        let seconds = entry.seconds;
        let index = all
            .iter()
            .position(|s| s.id() == study.id())
            .unwrap_or_default();
        done[index] = Some(entry);
        summary = write(&done)?;
        if observer(Event::Finished { study, seconds }).is_break() {
            break;
        }
    }
    Ok((summary, dir.path().to_owned()))
}

/// Runs one study, writes its figures and stores its entry.
fn run_study(
    dir: &MarkedDir,
    study: &dyn Study,
    ctx: &StudyContext<'_>,
    start: Instant,
) -> Result<cache::Entry, ReproduceError> {
    let o = study.run(ctx);
    let mut figures = Vec::new();
    for f in &o.figures {
        dir.write(&f.file_name, render_svg(&f.figure)?.as_bytes())?;
        figures.push(FigureRef {
            caption: f.caption.clone(),
            file_name: f.file_name.clone(),
        });
    }
    let claims = match plan::plan_of(study.id()) {
        Some(p) => o.claims.into_iter().map(|c| p.file(c, ctx.quick)).collect(),
        None => o.claims,
    };
    let entry = cache::Entry {
        key: cache::key(study.id(), ctx.quick),
        id: study.id().to_string(),
        quick: ctx.quick,
        seconds: start.elapsed().as_secs_f64(),
        text: o.text,
        figures,
        claims,
    };
    cache::store(dir, &entry)
}

/// The summary of a report in progress.
fn summary_of(
    all: &[Box<dyn Study>],
    done: &[Option<cache::Entry>],
    is_selected: &dyn Fn(&str) -> bool,
    quick: bool,
) -> Summary {
    let studies = all
        .iter()
        .zip(done)
        .map(|(s, d)| StudyLine {
            id: s.id().to_string(),
            title: s.title().to_string(),
            state: match (d, is_selected(s.id())) {
                (Some(_), _) => StudyState::Done,
                (None, true) => StudyState::Pending,
                (None, false) => StudyState::NotRun,
            },
        })
        .collect();
    Summary {
        resolution: if quick { "reduced" } else { "full" }.to_string(),
        studies,
        claims: done
            .iter()
            .flatten()
            .flat_map(|e| e.claims.iter().cloned())
            .collect(),
    }
}
