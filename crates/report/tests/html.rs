//! The claims page: escaping, every claim, status totals, inlined figures, self-containment.

use std::fs;

use lacs_report::html::{ClaimRow, FigureRef, Section, Status, claims_page};
use lacs_report::{Figure, LineStyle, Panel, ReportError, Series, render_svg};

fn row(id: &str, status: Status) -> ClaimRow {
    ClaimRow {
        id: id.to_owned(),
        study: "fig_2_4".to_owned(),
        paper: "< 5".to_owned(),
        measured: "4.2".to_owned(),
        unit: "%".to_owned(),
        criterion: "overshoot < 5 %".to_owned(),
        status,
        note: String::new(),
    }
}

fn rows() -> Vec<ClaimRow> {
    let mut rows = vec![
        row("fig_2_4_overshoot", Status::Reproduced),
        row("fig_2_5_settling", Status::Reproduced),
        row("table_3_1_delay_margin", Status::Differs),
        row("fig_5_2_hopf", Status::NotRun),
    ];
    rows[2].note = "Tom & Jerry's <b>bold</b> \"claim\"".to_owned();
    rows
}

#[test]
fn page_escapes_text_lists_every_claim_and_counts_statuses() {
    let dir = tempfile::tempdir().unwrap();
    let html = claims_page(
        "Results <&>",
        "Intro & more.\n\nSecond <p>aragraph.",
        &rows(),
        &[],
        dir.path(),
    )
    .unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("<title>Results &lt;&amp;&gt;</title>"));
    assert!(html.contains("Tom &amp; Jerry&#39;s &lt;b&gt;bold&lt;/b&gt; &quot;claim&quot;"));
    assert!(!html.contains("<b>bold</b>"));
    assert!(html.contains("<p>Intro &amp; more.</p>"));
    assert!(html.contains("<p>Second &lt;p&gt;aragraph.</p>"));
    assert!(html.contains("&lt; 5"));
    for r in rows() {
        assert!(
            html.contains(&format!("<code>{}</code>", r.id)),
            "missing {}",
            r.id
        );
    }
    assert!(html.contains("2 reproduced"));
    assert!(html.contains("1 differs"));
    assert!(html.contains("1 not run"));
    assert!(html.contains("of 4 claims"));
    assert_eq!(html.matches("<tr class=\"reproduced\">").count(), 2);
    assert_eq!(html.matches("<tr class=\"differs\">").count(), 1);
    assert_eq!(html.matches("<tr class=\"not-run\">").count(), 1);
    // Self-contained: inline style, no scripts, no external resources.
    assert!(html.contains("<style>"));
    for forbidden in ["<script", "<link", "src=", "href=", "http://", "https://"] {
        assert!(!html.contains(forbidden), "page contains {forbidden:?}");
    }
}

#[test]
fn figures_are_inlined_with_captions() {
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
    let sections = vec![Section {
        title: "Chapter 2".into(),
        text: "Step responses.".into(),
        figures: vec![FigureRef {
            caption: "Figure 2.4: q & q_d".into(),
            file_name: "fig_2_4.svg".into(),
        }],
    }];
    let html = claims_page("R", "", &rows(), &sections, dir.path()).unwrap();
    assert!(
        html.contains(svg.trim_end()),
        "the SVG text is inlined verbatim"
    );
    assert!(html.contains("<figcaption>Figure 2.4: q &amp; q_d</figcaption>"));
    assert!(html.contains("<h2>Chapter 2</h2>"));
    assert!(html.find("<table>").unwrap() < html.find("<figure>").unwrap());
}

#[test]
fn unsafe_or_missing_figures_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let section = |file: &str| Section {
        title: "S".into(),
        text: String::new(),
        figures: vec![FigureRef {
            caption: "c".into(),
            file_name: file.into(),
        }],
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
        let err = claims_page("R", "", &[], &[section(file)], dir.path()).unwrap_err();
        assert!(
            matches!(err, ReportError::FigureFile { .. }),
            "{file}: {err}"
        );
    }
    let err = claims_page("R", "", &[], &[section("missing.svg")], dir.path()).unwrap_err();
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
    let section = Section {
        title: "S".into(),
        text: String::new(),
        figures: vec![FigureRef {
            caption: "c".into(),
            file_name: "p.svg".into(),
        }],
    };
    let html = claims_page("R", "", &[], &[section], dir.path()).unwrap();
    assert!(html.contains("<figure>\n<svg width=\"1\"></svg>\n<figcaption>"));
    assert!(!html.contains("<?xml"));
    assert!(html.contains("0 reproduced"));
}
