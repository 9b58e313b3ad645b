//! The self-contained HTML page that sets the dissertation's numbers beside ours, laid out like
//! a paper's appendix: a summary of the verdicts at the top, then one section per chapter and
//! one block per figure, with the figure next to the table of its claims.

use std::fmt::Write as _;
use std::path::{Component, Path};

use serde::{Deserialize, Serialize};

use crate::ReportError;

/// The colour of a verdict word.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Tone {
    /// Reproduced (green).
    Good,
    /// Differs (red).
    Bad,
    /// Differs with a known cause, or undecided (amber).
    Open,
    /// The project's own addition (blue).
    Own,
    /// Not run or pending (grey).
    Neutral,
}

impl Tone {
    /// The CSS class of this tone.
    fn class(self) -> &'static str {
        match self {
            Tone::Good => "good",
            Tone::Bad => "bad",
            Tone::Open => "open",
            Tone::Own => "own",
            Tone::Neutral => "neutral",
        }
    }
}

/// One row of a claims table: a value of the dissertation and ours.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClaimRow {
    /// Stable identifier of the claim (e.g. "fig2.4-max-overshoot").
    pub id: String,
    /// The dissertation's value, with its unit.
    pub paper: String,
    /// Our value, with its unit.
    pub measured: String,
    /// Whether the two values are numbers (right-aligned) rather than sentences.
    pub numeric: bool,
    /// What counts as reproduced (e.g. "< 5 %").
    pub criterion: String,
    /// The verdict word ("reproduced", "differs", "undecided" …).
    pub verdict: String,
    /// Its colour.
    pub tone: Tone,
    /// Anything a reader should know about this row.
    pub note: String,
}

/// A figure shown in a block: an SVG file next to `index.html`, inlined into the page.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FigureRef {
    /// Caption under the figure.
    pub caption: String,
    /// File name of the SVG, relative to the page's directory (no subdirectories).
    pub file_name: String,
}

/// One figure of the paper (one study): its text, figures and claims.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Block {
    /// Anchor (`id` attribute) of the block, e.g. the study id.
    pub anchor: String,
    /// Heading.
    pub title: String,
    /// A word shown beside the heading when the block has no result yet ("pending", "not run").
    pub state: Option<String>,
    /// Body text; blank lines separate paragraphs.
    pub text: String,
    /// Figures, in order.
    pub figures: Vec<FigureRef>,
    /// The claims this figure supports.
    pub rows: Vec<ClaimRow>,
}

/// A chapter: a heading over its blocks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Chapter {
    /// Heading, e.g. "Chapter 2".
    pub title: String,
    /// Its blocks, in order.
    pub blocks: Vec<Block>,
}

/// One line of the summary: a category, its count, and what falls in it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryLine {
    /// The category, e.g. "reproduced".
    pub label: String,
    /// Its colour.
    pub tone: Tone,
    /// How many claims (or studies) it holds.
    pub count: usize,
    /// Groups of members: an explanation shared by the group ("" for none) and the members'
    /// anchors and names.
    pub groups: Vec<(String, Vec<(String, String)>)>,
}

/// Inline style sheet of the page: at most 1200 px wide, figures two to a row at one scale,
/// tables of fixed layout that wrap long words, so the page fits a 1280 px window.
const CSS: &str = "\
*{box-sizing:border-box}\
body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;margin:1.5rem auto;max-width:1200px;\
padding:0 1rem;color:#1a1a1a;line-height:1.4}\
h1{font-size:1.6rem;margin-bottom:.3rem}h2{font-size:1.35rem;margin-top:2.2rem;\
border-bottom:2px solid #ccc;padding-bottom:.2rem}h3{font-size:1.1rem;margin:1.6rem 0 .4rem}\
.summary{border:1px solid #ccc;border-radius:.4rem;padding:.6rem 1rem;margin:1rem 0}\
.summary dt{font-weight:600;margin-top:.45rem}.summary dd{margin:.1rem 0 0 1.2rem;font-size:.9rem}\
.summary dd a{margin-right:.5rem;white-space:nowrap}.why{color:#444}\
.figures{display:flex;flex-wrap:wrap;gap:1rem}\
figure{margin:.6rem 0;flex:0 1 calc(50% - .5rem);min-width:0}@media (max-width:900px){figure{flex-basis:100%}}figure svg{width:100%;height:auto;display:block}\
figcaption{font-size:.85rem;color:#444;margin-top:.3rem}\
table{border-collapse:collapse;width:100%;table-layout:fixed;font-size:.86rem;margin:.4rem 0 1rem}\
th,td{border:1px solid #d4d4d4;padding:.25rem .4rem;text-align:left;vertical-align:top;\
overflow-wrap:anywhere}\
th{background:#f3f3f3}td.num{text-align:right;font-variant-numeric:tabular-nums}\
col.id{width:14%}col.val{width:14%}col.crit{width:11%}col.verdict{width:10%}col.note{width:37%}\
td.note{font-size:.8rem;color:#333}code{font-size:.85em}\
.good{color:#03673f}.bad{color:#b02a00}.open{color:#8a5a00}.own{color:#1f4e9c}.neutral{color:#5a5a5a}\
td.verdict{font-weight:600}.state{font-weight:400;font-size:.9rem;margin-left:.5rem}";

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

/// A self-contained page (inline CSS, no scripts, no external links): the title, the intro,
/// the summary (one line per category with links to the blocks), then the chapters, each block
/// with its figures (the SVG files' text, read from `dir`, inlined) and its claims table. All
/// text is escaped.
///
/// Errors: a figure name that is not a plain `*.svg` file name, a file that cannot be read, or
/// one that is not an SVG that can be inlined safely (scripts, event handlers, external
/// references).
pub fn report_page(
    title: &str,
    intro: &str,
    summary: &[SummaryLine],
    chapters: &[Chapter],
    dir: &Path,
) -> Result<String, ReportError> {
    let mut page = String::with_capacity(64 * 1024);
    page.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    page.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    push_tag(&mut page, "title", title);
    page.push_str("<style>");
    page.push_str(CSS);
    page.push_str("</style>\n</head>\n<body>\n<header>\n");
    push_tag(&mut page, "h1", title);
    push_paragraphs(&mut page, intro);
    push_summary(&mut page, summary);
    page.push_str("</header>\n<main>\n");
    for chapter in chapters {
        page.push_str("<section class=\"chapter\">\n");
        push_tag(&mut page, "h2", &chapter.title);
        for block in &chapter.blocks {
            push_block(&mut page, block, dir)?;
        }
        page.push_str("</section>\n");
    }
    page.push_str("</main>\n</body>\n</html>\n");
    Ok(page)
}

/// Appends the summary list.
fn push_summary(page: &mut String, summary: &[SummaryLine]) {
    page.push_str("<dl class=\"summary\">\n");
    for line in summary {
        // Writing into a String cannot fail.
        let _ = write!(page, "<dt class=\"{}\">{} ", line.tone.class(), line.count);
        push_escaped(page, &line.label);
        page.push_str("</dt>\n");
        for (why, members) in &line.groups {
            page.push_str("<dd>");
            if !why.is_empty() {
                page.push_str("<span class=\"why\">");
                push_escaped(page, why);
                page.push_str(":</span> ");
            }
            for (anchor, name) in members {
                page.push_str("<a href=\"#");
                push_escaped(page, anchor);
                page.push_str("\">");
                push_escaped(page, name);
                page.push_str("</a> ");
            }
            page.push_str("</dd>\n");
        }
    }
    page.push_str("</dl>\n");
}

/// Appends one block: heading, text, figures, claims table.
fn push_block(page: &mut String, block: &Block, dir: &Path) -> Result<(), ReportError> {
    page.push_str("<section class=\"block\" id=\"");
    push_escaped(page, &block.anchor);
    page.push_str("\">\n<h3>");
    push_escaped(page, &block.title);
    if let Some(state) = &block.state {
        page.push_str("<span class=\"state neutral\">");
        push_escaped(page, state);
        page.push_str("</span>");
    }
    page.push_str("</h3>\n");
    push_paragraphs(page, &block.text);
    if !block.figures.is_empty() {
        page.push_str("<div class=\"figures\">\n");
        for figure in &block.figures {
            let svg = read_inline_svg(dir, &figure.file_name)?;
            page.push_str("<figure>\n");
            page.push_str(svg.trim_end());
            page.push('\n');
            push_tag(page, "figcaption", &figure.caption);
            page.push_str("</figure>\n");
        }
        page.push_str("</div>\n");
    }
    if !block.rows.is_empty() {
        page.push_str(
            "<table>\n<colgroup><col class=\"id\"><col class=\"val\"><col class=\"val\">\
             <col class=\"crit\"><col class=\"verdict\"><col class=\"note\"></colgroup>\n<thead><tr>",
        );
        for heading in ["Claim", "Paper", "Ours", "Criterion", "Verdict", "Note"] {
            push_tag(page, "th", heading);
        }
        page.push_str("</tr></thead>\n<tbody>\n");
        for row in &block.rows {
            push_row(page, row);
        }
        page.push_str("</tbody>\n</table>\n");
    }
    page.push_str("</section>\n");
    Ok(())
}

/// Appends one claims row.
fn push_row(page: &mut String, row: &ClaimRow) {
    page.push_str("<tr id=\"");
    push_escaped(page, &row.id);
    page.push_str("\"><td><code>");
    push_escaped(page, &row.id);
    page.push_str("</code></td>");
    let value_class = if row.numeric { "num" } else { "text" };
    push_cell(page, value_class, &row.paper);
    push_cell(page, value_class, &row.measured);
    push_cell(page, "crit", &row.criterion);
    push_cell(page, &format!("verdict {}", row.tone.class()), &row.verdict);
    push_cell(page, "note", &row.note);
    page.push_str("</tr>\n");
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
