//! The report page of `lacs reproduce`: a summary of the verdicts by category, then the claims
//! grouped by chapter and figure, each figure next to its claims, with values in words where
//! they are not numbers.

use std::collections::BTreeMap;
use std::path::Path;

use lacs_report::ReportError;
use lacs_report::html::{self, Block, Chapter, ClaimRow, SummaryLine, Tone};

use crate::cache::Entry;
use crate::claim::{Basis, Category, Claim, Status};
use crate::{Study, StudyState, Summary, plan};

/// Title of the page.
const TITLE: &str = "lacs — reproduction of the dissertation";

/// The chapter number of a study id (`fig2.7` → 2, `sec6.9-bandwidth` → 6).
pub fn chapter_of(id: &str) -> u32 {
    id.trim_start_matches(|c: char| c.is_ascii_alphabetic())
        .split(|c: char| !c.is_ascii_digit())
        .next()
        .and_then(|d| d.parse().ok())
        .unwrap_or(0)
}

/// Heading of chapter `n`.
fn chapter_title(n: u32) -> String {
    let topic = match n {
        2 => "the ship arm and the rover",
        3 => "delay-induced instability, delay margins and Hopf bifurcations",
        4 => "delay bounds of the filtered loop: the 3-D example and the Padé bounds",
        6 => "networks of ship arms: tracking synchronisation",
        7 => "networks of ship arms: consensus and leader–follower",
        _ => "",
    };
    if topic.is_empty() {
        format!("Chapter {n}")
    } else {
        format!("Chapter {n} — {topic}")
    }
}

/// A number in at most four significant digits (shortest form if shorter), never `inf`.
fn number_text(x: f64) -> String {
    if !x.is_finite() {
        return crate::claim::NOT_FINITE.into();
    }
    let plain = format!("{x}");
    if plain.len() <= 7 {
        return plain;
    }
    if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e5) {
        return format!("{x:.3e}");
    }
    let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
    let fixed = format!("{x:.digits$}");
    if fixed.contains('.') {
        fixed
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    } else {
        fixed
    }
}

/// Whether `s` is a comparison with a number ("< 5", "> 0.1").
fn is_bound(s: &str) -> bool {
    let rest = s.trim_start_matches(['<', '>', '≤', '≥']).trim();
    rest.len() < s.len() && rest.parse::<f64>().is_ok()
}

/// A value with its unit, and whether it reads as a number.
fn value_text(v: &serde_json::Value, unit: &str) -> (String, bool) {
    let with_unit = |t: String| {
        if unit.is_empty() {
            t
        } else {
            format!("{t} {unit}")
        }
    };
    match v {
        serde_json::Value::Null => ("—".into(), true),
        serde_json::Value::Number(n) => {
            (with_unit(number_text(n.as_f64().unwrap_or(f64::NAN))), true)
        }
        serde_json::Value::String(s) if is_bound(s) => (with_unit(s.clone()), true),
        serde_json::Value::String(s) => (s.clone(), false),
        other => (other.to_string(), false),
    }
}

/// The verdict word and colour of a claim.
fn verdict(c: &Claim, quick: bool) -> (String, Tone) {
    let reduced = if c.reduced_resolution {
        " (reduced resolution)"
    } else {
        ""
    };
    match c.category {
        Category::Reproduced => (format!("reproduced{reduced}"), Tone::Good),
        Category::DiffersPaperError => ("differs: paper in error".into(), Tone::Open),
        Category::DiffersReading => ("differs under our reading".into(), Tone::Open),
        Category::DiffersUnexplained => ("differs".into(), Tone::Bad),
        Category::UndecidedReducedResolution => {
            ("undecided at reduced resolution".into(), Tone::Open)
        }
        Category::UndecidedStepBudget => ("undecided: step budget".into(), Tone::Open),
        Category::ProjectAddition => (
            match c.status {
                Status::Reproduced => format!("our addition: met{reduced}"),
                _ => format!("our addition: not met{reduced}"),
            },
            Tone::Own,
        ),
        Category::NotRun if quick => ("not run at reduced resolution".into(), Tone::Neutral),
        Category::NotRun => ("not run".into(), Tone::Neutral),
    }
}

/// The note of a row: the basis of a difference first (a reading is stated once above the
/// block's table, see [`readings`]), then the study's note.
fn note(c: &Claim) -> String {
    let lead = match (&c.basis, c.status) {
        (Basis::PaperError(e), Status::Differs) => format!("Paper in error: {e}. "),
        (Basis::StepBudget, Status::Differs) => {
            "The run stopped at the step budget before the horizon. ".into()
        }
        _ => String::new(),
    };
    format!("{lead}{}", c.note)
}

/// The readings of ambiguous passages behind the differing claims of one study, each once, in
/// order of first use: stated above the study's table instead of in every row.
fn readings(claims: &[Claim]) -> Vec<&str> {
    let mut out: Vec<&str> = Vec::new();
    for c in claims {
        if let (Basis::Reading(r), Status::Differs) = (&c.basis, c.status)
            && !out.contains(&r.as_str())
        {
            out.push(r);
        }
    }
    out
}

/// One claims row.
fn row(c: &Claim, quick: bool) -> ClaimRow {
    let (paper, paper_num) = value_text(&c.paper, &c.unit);
    let (measured, measured_num) = value_text(&c.measured, &c.unit);
    let (verdict, tone) = verdict(c, quick);
    ClaimRow {
        id: c.id.clone(),
        paper,
        measured,
        numeric: paper_num && measured_num,
        criterion: if c.criterion.is_empty() {
            "—".into()
        } else if c.criterion.starts_with(['<', '>', '|']) && !c.unit.is_empty() {
            format!("{} {}", c.criterion, c.unit)
        } else {
            c.criterion.clone()
        },
        verdict,
        tone,
        note: note(c),
    }
}

/// The summary lines: one per claim category, then the studies still pending.
fn summary_lines(summary: &Summary) -> Vec<SummaryLine> {
    let mut lines = Vec::new();
    for cat in Category::ALL {
        let members: Vec<&Claim> = summary
            .claims
            .iter()
            .filter(|c| c.category == cat)
            .collect();
        if members.is_empty() {
            continue;
        }
        let mut groups: BTreeMap<String, Vec<(String, String)>> = BTreeMap::new();
        for c in &members {
            let why = match (&c.basis, cat) {
                (Basis::PaperError(e), Category::DiffersPaperError) => e.clone(),
                (Basis::Reading(r), Category::DiffersReading) => r.clone(),
                _ => String::new(),
            };
            groups
                .entry(why)
                .or_default()
                .push((c.id.clone(), c.id.clone()));
        }
        let tone = match cat {
            Category::Reproduced => Tone::Good,
            Category::DiffersUnexplained => Tone::Bad,
            Category::ProjectAddition => Tone::Own,
            Category::NotRun => Tone::Neutral,
            _ => Tone::Open,
        };
        lines.push(SummaryLine {
            label: cat.label().to_string(),
            tone,
            count: members.len(),
            groups: groups.into_iter().collect(),
        });
    }
    for (state, label) in [
        (StudyState::Pending, "studies pending (not finished yet)"),
        (StudyState::NotRun, "studies not run in this report"),
    ] {
        let studies: Vec<(String, String)> = summary
            .studies
            .iter()
            .filter(|s| s.state == state)
            .map(|s| (s.id.clone(), s.id.clone()))
            .collect();
        if !studies.is_empty() {
            lines.push(SummaryLine {
                label: label.into(),
                tone: Tone::Neutral,
                count: studies.len(),
                groups: vec![(String::new(), studies)],
            });
        }
    }
    lines
}

/// The intro paragraph.
fn intro(summary: &Summary) -> String {
    let quick = summary.resolution == "reduced";
    let done = summary.count_studies(StudyState::Done);
    let mut text = format!(
        "Each table sets a claim of the dissertation beside our value, under the figure it belongs to. {} of {} studies finished, {} claims.",
        done,
        summary.studies.len(),
        summary.claims.len()
    );
    if quick {
        text.push_str(
            " This report was run at the reduced resolution of the default `lacs reproduce` (each study's reduction is in docs/reproduce.md and `lacs reproduce --list`): a claim measured at reduced resolution says so, a difference there is undecided, and the claims that need the long sweeps are not run. `lacs reproduce --full` runs the paper's resolution.",
        );
    } else {
        text.push_str(" This report was run at the paper's resolution (`--full`).");
    }
    text
}

/// The whole page for the studies `all`, with the finished ones' entries in `done`.
pub fn render(
    all: &[Box<dyn Study>],
    done: &[Option<Entry>],
    summary: &Summary,
    dir: &Path,
) -> Result<String, ReportError> {
    let quick = summary.resolution == "reduced";
    let mut chapters: BTreeMap<u32, Vec<Block>> = BTreeMap::new();
    for ((study, entry), line) in all.iter().zip(done).zip(&summary.studies) {
        let plan = plan::plan_of(study.id());
        let resolution = plan.map(|p| if quick { p.reduced } else { p.full });
        let block = match entry {
            Some(e) => Block {
                anchor: study.id().to_string(),
                title: study.title().to_string(),
                state: None,
                text: {
                    let mut text = match resolution {
                        Some(r) if quick => format!("{}\n\nReduced resolution: {r}.", e.text),
                        _ => e.text.clone(),
                    };
                    for r in readings(&e.claims) {
                        text.push_str(&format!("\n\nReading of an ambiguous passage: {r}."));
                    }
                    text
                },
                figures: e.figures.clone(),
                rows: e.claims.iter().map(|c| row(c, quick)).collect(),
            },
            None => Block {
                anchor: study.id().to_string(),
                title: study.title().to_string(),
                state: Some(match line.state {
                    StudyState::Pending => "pending".into(),
                    _ => "not run in this report".into(),
                }),
                text: resolution
                    .map(|r| format!("Computes: {r}."))
                    .unwrap_or_default(),
                figures: Vec::new(),
                rows: Vec::new(),
            },
        };
        chapters
            .entry(chapter_of(study.id()))
            .or_default()
            .push(block);
    }
    let chapters: Vec<Chapter> = chapters
        .into_iter()
        .map(|(n, blocks)| Chapter {
            title: chapter_title(n),
            blocks,
        })
        .collect();
    html::report_page(
        TITLE,
        &intro(summary),
        &summary_lines(summary),
        &chapters,
        dir,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chapters_come_from_study_ids() {
        assert_eq!(chapter_of("fig2.7"), 2);
        assert_eq!(chapter_of("sec6.9-bandwidth"), 6);
        assert_eq!(chapter_of("fig4.5"), 4);
    }

    #[test]
    fn numbers_are_short_and_carry_their_unit() {
        assert_eq!(number_text(4.1), "4.1");
        assert_eq!(number_text(1.194214473525257), "1.194");
        assert_eq!(number_text(76.24696110238294), "76.25");
        assert_eq!(number_text(8.534653935978012e-05), "8.535e-5");
        assert_eq!(number_text(f64::INFINITY), crate::claim::NOT_FINITE);
        assert_eq!(
            value_text(&serde_json::json!(2.0), "s"),
            ("2 s".into(), true)
        );
        assert_eq!(
            value_text(&serde_json::json!("< 5"), "%"),
            ("< 5 %".into(), true)
        );
        assert_eq!(
            value_text(&serde_json::json!("never settles"), "s"),
            ("never settles".into(), false)
        );
    }
}
