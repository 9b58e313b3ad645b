//! The self-contained HTML page that sets the dissertation's numbers beside ours.

use std::fmt::Write as _;
use std::path::{Component, Path};

use serde::{Deserialize, Serialize};

use crate::ReportError;

/// The outcome of checking one claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Status {
    /// Our number meets the claim's criterion.
    Reproduced,
    /// Our number was measured and does not meet the criterion.
    Differs,
    /// The study behind the claim was not run.
    NotRun,
}

impl Status {
    /// The word shown in the table ("reproduced", "differs", "not run").
    pub fn label(self) -> &'static str {
        match self {
            Status::Reproduced => "reproduced",
            Status::Differs => "differs",
            Status::NotRun => "not run",
        }
    }

    /// The CSS class of rows with this status.
    fn class(self) -> &'static str {
        match self {
            Status::Reproduced => "reproduced",
            Status::Differs => "differs",
            Status::NotRun => "not-run",
        }
    }
}

/// One row of the claims table: a number from the dissertation and ours.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClaimRow {
    /// Stable identifier of the claim (e.g. "fig_2_4_overshoot").
    pub id: String,
    /// The study that measures it.
    pub study: String,
    /// The dissertation's value, as printed there.
    pub paper: String,
    /// Our value.
    pub measured: String,
    /// Unit of both values.
    pub unit: String,
    /// What counts as reproduced (e.g. "|Δ| ≤ 5 %").
    pub criterion: String,
    /// The outcome.
    pub status: Status,
    /// Anything a reader should know about this row.
    pub note: String,
}

/// A figure shown in a section: an SVG file next to `index.html`, inlined into the page.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FigureRef {
    /// Caption under the figure.
    pub caption: String,
    /// File name of the SVG, relative to the page's directory (no subdirectories).
    pub file_name: String,
}

/// A titled block of text with figures, after the claims table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Section {
    /// Heading.
    pub title: String,
    /// Body text; blank lines separate paragraphs.
    pub text: String,
    /// Figures, in order.
    pub figures: Vec<FigureRef>,
}

/// Inline style sheet of the page.
const CSS: &str = "\
body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;margin:2rem auto;max-width:72rem;\
padding:0 1rem;color:#1a1a1a;line-height:1.45}\
h1{font-size:1.6rem;margin-bottom:.3rem}h2{font-size:1.25rem;margin-top:2rem;\
border-bottom:1px solid #ddd;padding-bottom:.2rem}\
.totals{font-size:1.05rem}.totals span{padding:.1rem .45rem;border-radius:.3rem;margin-right:.3rem}\
table{border-collapse:collapse;width:100%;font-size:.92rem}\
th,td{border:1px solid #ccc;padding:.3rem .5rem;text-align:left;vertical-align:top}\
th{background:#f3f3f3}td.num{font-variant-numeric:tabular-nums;white-space:nowrap}\
.reproduced{background:#dcf1e6;color:#045c3c}.differs{background:#fbe1d3;color:#8c3300}\
.not-run{background:#ececec;color:#4d4d4d}\
tr.reproduced td,tr.differs td,tr.not-run td{color:#1a1a1a}\
td.status{font-weight:600}tr.reproduced td.status{color:#045c3c}\
tr.differs td.status{color:#8c3300}tr.not-run td.status{color:#4d4d4d}\
figure{margin:1.2rem 0}figure svg{max-width:100%;height:auto;display:block}\
figcaption{font-size:.9rem;color:#444;margin-top:.3rem}";

/// Substrings (compared in lower case) that would make an inlined SVG run code or fetch
/// anything, which a self-contained page must not do (event handler attributes are found by
/// `has_event_handler`).
const FORBIDDEN_IN_SVG: [&str; 7] = [
    "<script",
    "javascript:",
    "<foreignobject",
    "href=\"http",
    "href='http",
    "url(http",
    "@import",
];

/// A self-contained page (inline CSS, no scripts, no external links): a header with totals
/// (n reproduced / differs / not run), the claims table (status coloured), then the sections
/// with their figures embedded inline (the SVG files' text, read from `dir`, so the page is
/// self-contained) and captions. All text is escaped.
///
/// Errors: a figure name that is not a plain `*.svg` file name, a file that cannot be read, or
/// one that is not an SVG that can be inlined safely (scripts, event handlers, external
/// references).
pub fn claims_page(
    title: &str,
    intro: &str,
    rows: &[ClaimRow],
    sections: &[Section],
    dir: &Path,
) -> Result<String, ReportError> {
    let count = |status: Status| rows.iter().filter(|r| r.status == status).count();
    let mut page = String::with_capacity(16 * 1024);
    page.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    page.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    push_tag(&mut page, "title", title);
    page.push_str("<style>");
    page.push_str(CSS);
    page.push_str("</style>\n</head>\n<body>\n<header>\n");
    push_tag(&mut page, "h1", title);
    // Writing into a String cannot fail.
    let _ = writeln!(
        page,
        "<p class=\"totals\"><span class=\"reproduced\">{} reproduced</span>\
         <span class=\"differs\">{} differs</span><span class=\"not-run\">{} not run</span>\
         of {} claims</p>",
        count(Status::Reproduced),
        count(Status::Differs),
        count(Status::NotRun),
        rows.len()
    );
    push_paragraphs(&mut page, intro);
    page.push_str("</header>\n<main>\n<section>\n<h2>Claims</h2>\n<table>\n<thead><tr>");
    for heading in [
        "Claim",
        "Study",
        "Paper",
        "Measured",
        "Unit",
        "Criterion",
        "Status",
        "Note",
    ] {
        push_tag(&mut page, "th", heading);
    }
    page.push_str("</tr></thead>\n<tbody>\n");
    for row in rows {
        let _ = write!(page, "<tr class=\"{}\"><td><code>", row.status.class());
        push_escaped(&mut page, &row.id);
        page.push_str("</code></td>");
        push_tag(&mut page, "td", &row.study);
        push_cell(&mut page, "num", &row.paper);
        push_cell(&mut page, "num", &row.measured);
        push_tag(&mut page, "td", &row.unit);
        push_tag(&mut page, "td", &row.criterion);
        push_cell(&mut page, "status", row.status.label());
        push_tag(&mut page, "td", &row.note);
        page.push_str("</tr>\n");
    }
    page.push_str("</tbody>\n</table>\n</section>\n");
    for section in sections {
        page.push_str("<section>\n");
        push_tag(&mut page, "h2", &section.title);
        push_paragraphs(&mut page, &section.text);
        for figure in &section.figures {
            let svg = read_inline_svg(dir, &figure.file_name)?;
            page.push_str("<figure>\n");
            page.push_str(svg.trim_end());
            page.push('\n');
            push_tag(&mut page, "figcaption", &figure.caption);
            page.push_str("</figure>\n");
        }
        page.push_str("</section>\n");
    }
    page.push_str("</main>\n</body>\n</html>\n");
    Ok(page)
}

/// Escapes `&`, `<`, `>`, `"` and `'` for HTML text and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    push_escaped(&mut out, text);
    out
}

/// Appends `text` escaped.
fn push_escaped(out: &mut String, text: &str) {
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            other => out.push(other),
        }
    }
}

/// Appends `<tag>text</tag>` with the text escaped.
fn push_tag(out: &mut String, tag: &str, text: &str) {
    let _ = write!(out, "<{tag}>");
    push_escaped(out, text);
    let _ = writeln!(out, "</{tag}>");
}

/// Appends a table cell of CSS class `class`.
fn push_cell(out: &mut String, class: &str, text: &str) {
    let _ = write!(out, "<td class=\"{class}\">");
    push_escaped(out, text);
    out.push_str("</td>");
}

/// Appends one `<p>` per blank-line-separated paragraph of `text`.
fn push_paragraphs(out: &mut String, text: &str) {
    let text = text.replace("\r\n", "\n");
    for paragraph in text.split("\n\n").map(str::trim).filter(|p| !p.is_empty()) {
        push_tag(out, "p", paragraph);
    }
}

/// Reads `dir/file_name` and returns its `<svg …>…</svg>` element, checked to be safe inline.
fn read_inline_svg(dir: &Path, file_name: &str) -> Result<String, ReportError> {
    let path = dir.join(file_name);
    let relative = Path::new(file_name);
    let mut components = relative.components();
    let plain = matches!(
        (components.next(), components.next()),
        (Some(Component::Normal(_)), None)
    );
    let is_svg = relative
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    if !plain || !is_svg {
        return Err(ReportError::FigureFile {
            path,
            reason: "a figure must be a plain *.svg file name next to index.html",
        });
    }
    let text = std::fs::read_to_string(&path).map_err(|e| ReportError::io("reading", &path, e))?;
    let svg = strip_prolog(&text);
    if !svg.starts_with("<svg") || !svg.trim_end().ends_with("</svg>") {
        return Err(ReportError::FigureFile {
            path,
            reason: "not an SVG document (expected a single <svg> element)",
        });
    }
    let lower = svg.to_ascii_lowercase();
    let forbidden = FORBIDDEN_IN_SVG.iter().any(|s| lower.contains(s)) || has_event_handler(&lower);
    if forbidden {
        return Err(ReportError::FigureFile {
            path,
            reason: "the SVG contains scripts or external references and cannot be inlined",
        });
    }
    Ok(svg.to_owned())
}

/// Whether lower-cased SVG text has an `on…=` attribute (an event handler) inside a tag.
fn has_event_handler(lower: &str) -> bool {
    let mut in_tag = false;
    let bytes = lower.as_bytes();
    for (i, &b) in bytes.iter().enumerate() {
        match b {
            b'<' => in_tag = true,
            b'>' => in_tag = false,
            b' ' | b'\t' | b'\n' | b'\r' if in_tag => {
                let rest = &bytes[i + 1..];
                if rest.starts_with(b"on") {
                    let name_len = rest[2..]
                        .iter()
                        .take_while(|c| c.is_ascii_alphabetic())
                        .count();
                    if name_len > 0 && rest.get(2 + name_len) == Some(&b'=') {
                        return true;
                    }
                }
            }
            _ => {}
        }
    }
    false
}

/// Skips leading whitespace, an XML declaration, comments and a doctype before the root element.
fn strip_prolog(text: &str) -> &str {
    let mut rest = text.trim_start_matches('\u{feff}').trim_start();
    loop {
        let end = if rest.starts_with("<?") {
            rest.find("?>").map(|i| i + 2)
        } else if rest.starts_with("<!--") {
            rest.find("-->").map(|i| i + 3)
        } else if rest.starts_with("<!") {
            rest.find('>').map(|i| i + 1)
        } else {
            None
        };
        match end {
            Some(i) => rest = rest[i..].trim_start(),
            None => return rest,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prolog_and_doctype_are_skipped() {
        let text = "<?xml version=\"1.0\"?>\n<!-- made by hand -->\n<!DOCTYPE svg>\n<svg></svg>";
        assert_eq!(strip_prolog(text), "<svg></svg>");
    }

    #[test]
    fn event_handlers_are_detected_only_as_attributes() {
        assert!(has_event_handler("<svg onload=\"x()\">"));
        assert!(!has_event_handler("<svg><text>turn on = off</text></svg>"));
        assert!(!has_event_handler("<svg font-family=\"sans\">"));
    }
}
