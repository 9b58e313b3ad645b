//! Reproduction of the dissertation as a product feature: a registry of studies, each
//! regenerating one figure and stating its claims as data, and a report writer that puts the
//! paper's values and ours side by side (`summary.json`, SVG figures, a self-contained
//! `index.html`).

pub mod artifacts;
pub mod chapter2;
pub mod chapter3_delay;
pub mod chapter3_hopf;
pub mod chapter4;
pub mod chapter4_pade;
pub mod chapter6_7;
pub mod claim;
pub mod study;

pub use claim::{Claim, Criterion, Status};
pub use study::{Study, StudyContext, StudyFigure, StudyOutput};

use lacs_report::html::{self, ClaimRow, FigureRef, Section};
use lacs_report::output::OutputDir;
use lacs_report::{ReportError, render_svg};
use serde::Serialize;
use std::path::{Path, PathBuf};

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
    ]
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Every claim of every study run.
    pub claims: Vec<Claim>,
}

impl Summary {
    /// Number of claims with this status.
    pub fn count(&self, status: Status) -> usize {
        self.claims.iter().filter(|c| c.status == status).count()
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

fn value_text(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Null => "—".into(),
        serde_json::Value::String(s) => s.clone(),
        serde_json::Value::Number(n) => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e5) {
                format!("{x:.4e}")
            } else {
                format!("{}", (x * 1e6).round() / 1e6)
            }
        }
        other => other.to_string(),
    }
}

/// Runs the studies (all, or those whose id starts with `only`) and writes the report into
/// `out` atomically. `progress` is told each study as it starts.
pub fn reproduce(
    out: &Path,
    ctx: &StudyContext,
    only: Option<&str>,
    mut progress: impl FnMut(usize, usize, &dyn Study),
) -> Result<(Summary, PathBuf), ReproduceError> {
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
    let dir = OutputDir::create(out)?;
    let mut claims = Vec::new();
    let mut sections = Vec::new();
    for (i, s) in studies.iter().enumerate() {
        progress(i, studies.len(), s.as_ref());
        let o = s.run(ctx);
        let mut figs = Vec::new();
        for f in &o.figures {
            dir.write(&f.file_name, render_svg(&f.figure)?.as_bytes())?;
            figs.push(FigureRef {
                caption: f.caption.clone(),
                file_name: f.file_name.clone(),
            });
        }
        sections.push(Section {
            title: s.title().to_string(),
            text: o.text.clone(),
            figures: figs,
        });
        claims.extend(o.claims);
    }
    let summary = Summary { claims };
    dir.write(
        "summary.json",
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    let rows: Vec<ClaimRow> = summary
        .claims
        .iter()
        .map(|c| ClaimRow {
            id: c.id.clone(),
            study: c.study.clone(),
            paper: value_text(&c.paper),
            measured: value_text(&c.measured),
            unit: c.unit.clone(),
            criterion: c.criterion.clone(),
            status: match c.status {
                Status::Reproduced => html::Status::Reproduced,
                Status::Differs => html::Status::Differs,
                Status::NotRun => html::Status::NotRun,
            },
            note: c.note.clone(),
        })
        .collect();
    let intro = format!(
        "Each row is a claim of the dissertation with the paper's value beside ours{}.",
        if ctx.quick {
            " (quick mode: long sweeps are marked not run)"
        } else {
            ""
        }
    );
    let page = html::claims_page(
        "lacs — reproduction of the dissertation",
        &intro,
        &rows,
        &sections,
        dir.path(),
    )?;
    dir.write("index.html", page.as_bytes())?;
    let path = dir.commit()?;
    Ok((summary, path))
}
