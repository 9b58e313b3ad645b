//! The report page: escaping, every claim, the summary, inlined figures beside their claims,
//! self-containment.

use std::fs;

use lacs_report::html::{Block, Chapter, ClaimRow, FigureRef, SummaryLine, Tone, report_page};
use lacs_report::{Figure, LineStyle, Panel, ReportError, Series, render_svg};

fn row(id: &str, verdict: &str, tone: Tone) -> ClaimRow {
    ClaimRow {
        id: id.to_owned(),
        paper: "< 5 %".to_owned(),
        measured: "4.2 %".to_owned(),
        numeric: true,
        criterion: "< 5 %".to_owned(),
        verdict: verdict.to_owned(),
        tone,
        note: String::new(),
    }
}

fn block(anchor: &str, rows: Vec<ClaimRow>, figures: Vec<FigureRef>) -> Block {
    Block {
        anchor: anchor.to_owned(),
        title: format!("Fig {anchor}"),
        state: None,
        text: String::new(),
        figures,
        rows,
    }
}

fn chapters() -> Vec<Chapter> {
    let mut rows = vec![
        row("fig_2_4_overshoot", "reproduced", Tone::Good),
        row("fig_2_5_settling", "reproduced", Tone::Good),
        row("table_3_1_delay_margin", "differs", Tone::Bad),
        row("fig_5_2_hopf", "not run", Tone::Neutral),
    ];
    rows[2].note = "Tom & Jerry's <b>bold</b> \"claim\"".to_owned();
    vec![Chapter {
        title: "Chapter 2".into(),
        blocks: vec![block("fig2.4", rows, Vec::new())],
    }]
}

fn summary() -> Vec<SummaryLine> {
    vec![
        SummaryLine {
            label: "reproduced".into(),
            tone: Tone::Good,
            count: 2,
            groups: vec![(
                String::new(),
                vec![
                    ("fig_2_4_overshoot".into(), "fig_2_4_overshoot".into()),
                    ("fig_2_5_settling".into(), "fig_2_5_settling".into()),
                ],
            )],
        },
        SummaryLine {
            label: "differs: the paper is in error".into(),
            tone: Tone::Open,
            count: 1,
            groups: vec![(
                "ω = 5 <not> 10".into(),
                vec![(
                    "table_3_1_delay_margin".into(),
                    "table_3_1_delay_margin".into(),
                )],
            )],
        },
    ]
}

#[test]
fn page_escapes_text_lists_every_claim_and_summarises_the_verdicts() {
    let dir = tempfile::tempdir().unwrap();
    let html = report_page(
        "Results <&>",
        "Intro & more.\n\nSecond <p>aragraph.",
        &summary(),
        &chapters(),
        dir.path(),
    )
    .unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("<title>Results &lt;&amp;&gt;</title>"));
    assert!(html.contains("Tom &amp; Jerry&#39;s &lt;b&gt;bold&lt;/b&gt; &quot;claim&quot;"));
    assert!(!html.contains("<b>bold</b>"));
    assert!(html.contains("<p>Intro &amp; more.</p>"));
    assert!(html.contains("<p>Second &lt;p&gt;aragraph.</p>"));
    assert!(html.contains("&lt; 5 %"));
    for r in &chapters()[0].blocks[0].rows {
        assert!(
            html.contains(&format!("<code>{}</code>", r.id)),
            "missing {}",
            r.id
        );
    }
    assert!(html.contains("<dt class=\"good\">2 reproduced</dt>"));
    assert!(html.contains("ω = 5 &lt;not&gt; 10:</span>"));
    assert!(html.contains("<a href=\"#table_3_1_delay_margin\">"));
    assert_eq!(html.matches("<td class=\"verdict good\">").count(), 2);
    assert_eq!(html.matches("<td class=\"verdict bad\">").count(), 1);
    assert_eq!(html.matches("<td class=\"verdict neutral\">").count(), 1);
    assert_eq!(html.matches("<td class=\"num\">").count(), 8);
    assert!(html.find("class=\"summary\"").unwrap() < html.find("<table>").unwrap());
    // Self-contained: inline style, no scripts, no external resources.
    assert!(html.contains("<style>"));
    for forbidden in ["<script", "<link", "src=", "http://", "https://"] {
        assert!(!html.contains(forbidden), "page contains {forbidden:?}");
    }
}

#[test]
fn figures_are_inlined_with_captions_before_their_claims() {
    let dir = tempfile::tempdir().unwrap();
    let mut panel = Panel::new("Step", "t [s]", "q [rad]");
    panel.series = vec![Series::new(
        "q",
        vec![0.0, 1.0, 2.0],
        vec![0.0, 0.9, 1.0],
        LineStyle::Solid,
    )];
    let svg = render_svg(&Figure {
        title: "Figure 2.4".into(),
        panels: vec![panel],
    })
    .unwrap();
    fs::write(dir.path().join("fig_2_4.svg"), &svg).unwrap();
    let mut ch = chapters();
    ch[0].blocks[0].figures = vec![FigureRef {
        caption: "Figure 2.4: q & q_d".into(),
        file_name: "fig_2_4.svg".into(),
    }];
    ch[0].blocks.push(Block {
        state: Some("pending".into()),
        ..block("fig2.5", Vec::new(), Vec::new())
    });
    let html = report_page("R", "", &[], &ch, dir.path()).unwrap();
    assert!(
        html.contains(svg.trim_end()),
        "the SVG text is inlined verbatim"
    );
    assert!(html.contains("<figcaption>Figure 2.4: q &amp; q_d</figcaption>"));
    assert!(html.contains("<h2>Chapter 2</h2>"));
    assert!(html.contains("<section class=\"block\" id=\"fig2.4\">"));
    assert!(html.contains("<span class=\"state neutral\">pending</span>"));
    let figure = html.find("<figure>").unwrap();
    let table = html.find("<table>").unwrap();
    assert!(figure < table && table < html.find("id=\"fig2.5\"").unwrap());
}

#[test]
fn unsafe_or_missing_figures_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let with_figure = |file: &str| {
        vec![Chapter {
            title: "C".into(),
            blocks: vec![block(
                "s",
                Vec::new(),
                vec![FigureRef {
                    caption: "c".into(),
                    file_name: file.into(),
                }],
            )],
        }]
    };
    fs::write(
        dir.path().join("evil.svg"),
        "<svg><script>alert(1)</script></svg>",
    )
    .unwrap();
    fs::write(dir.path().join("handler.svg"), "<svg onload=\"x()\"></svg>").unwrap();
    fs::write(
        dir.path().join("remote.svg"),
        "<svg><image href=\"https://x/y.png\"/></svg>",
    )
    .unwrap();
    fs::write(dir.path().join("notsvg.svg"), "<html></html>").unwrap();
    for file in [
        "evil.svg",
        "handler.svg",
        "remote.svg",
        "notsvg.svg",
        "../x.svg",
        "a/b.svg",
        "fig.png",
    ] {
        let err = report_page("R", "", &[], &with_figure(file), dir.path()).unwrap_err();
        assert!(
            matches!(err, ReportError::FigureFile { .. }),
            "{file}: {err}"
        );
    }
    let err = report_page("R", "", &[], &with_figure("missing.svg"), dir.path()).unwrap_err();
    assert!(matches!(err, ReportError::Io { .. }));
    assert!(err.to_string().contains("missing.svg"));
}

#[test]
fn xml_prolog_is_dropped_when_inlining() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(
        dir.path().join("p.svg"),
        "<?xml version=\"1.0\"?>\n<svg width=\"1\"></svg>\n",
    )
    .unwrap();
    let ch = vec![Chapter {
        title: "C".into(),
        blocks: vec![block(
            "s",
            Vec::new(),
            vec![FigureRef {
                caption: "c".into(),
                file_name: "p.svg".into(),
            }],
        )],
    }];
    let html = report_page("R", "", &[], &ch, dir.path()).unwrap();
    assert!(html.contains("<figure>\n<svg width=\"1\"></svg>\n<figcaption>"));
    assert!(!html.contains("<?xml"));
}
