//! A figure streamed point by point ([`FigureStream`]) renders the very bytes of the whole
//! figure ([`render_svg`]): thinned and unthinned series, breaks at undrawable points, log axes,
//! dashed lines, markers, empty series and panels.

use lacs_report::{Figure, FigureStream, LineStyle, Panel, Series, render_svg};

/// Streams `figure` through both passes and renders it.
fn streamed(figure: &Figure) -> String {
    let mut template = figure.clone();
    for p in &mut template.panels {
        for s in &mut p.series {
            s.x.clear();
            s.y.clear();
        }
    }
    let mut stream = FigureStream::new(template);
    let feed = |stream: &mut FigureStream, second: bool| {
        for (p, panel) in figure.panels.iter().enumerate() {
            for (s, series) in panel.series.iter().enumerate() {
                for (&x, &y) in series.x.iter().zip(&series.y) {
                    if second {
                        stream.push(p, s, x, y);
                    } else {
                        stream.observe(p, s, x, y);
                    }
                }
            }
        }
    };
    feed(&mut stream, false);
    stream.start_drawing().unwrap();
    feed(&mut stream, true);
    stream.render().unwrap()
}

fn series(label: &str, n: usize, f: impl Fn(f64) -> f64, style: LineStyle) -> Series {
    let x: Vec<f64> = (0..n).map(|k| k as f64 * 1e-3).collect();
    let y = x.iter().map(|&t| f(t)).collect();
    Series::new(label, x, y, style)
}

#[test]
fn streamed_figures_render_the_bytes_of_whole_ones() {
    let mut fast = Panel::new("Fast oscillation", "t (s)", "y (rad)");
    fast.series.push(series(
        "y1",
        20_000,
        |t| (t * 900.0).sin(),
        LineStyle::Solid,
    ));
    fast.series.push(series(
        "y_d1",
        20_000,
        |t| (t * 3.0).cos(),
        LineStyle::Dashed,
    ));
    fast.series
        .push(series("", 3_000, |t| t * t, LineStyle::Solid));
    let mut gaps = Panel::new("Breaks", "t (s)", "u (N m)");
    gaps.series.push(series(
        "u1",
        9_000,
        |t| {
            if (2.0..2.5).contains(&t) {
                f64::NAN
            } else {
                t.sin()
            }
        },
        LineStyle::Solid,
    ));
    gaps.series.push(series(
        "u2",
        50,
        |t| if t > 0.04 { f64::INFINITY } else { t },
        LineStyle::Markers,
    ));
    let mut log = Panel::new("Log", "t (s)", "|e|");
    log.log_y = true;
    log.series.push(series(
        "e",
        12_000,
        |t| (-t).exp() * (t * 40.0).sin(),
        LineStyle::Solid,
    ));
    let mut empty = Panel::new("Nothing", "t (s)", "x");
    empty
        .series
        .push(Series::new("x", Vec::new(), Vec::new(), LineStyle::Solid));
    let figure = Figure {
        title: "run — input delay 0.05 s — diverged at t = 3.214 s".to_string(),
        panels: vec![fast, gaps, log, empty],
    };
    let whole = render_svg(&figure).unwrap();
    let streamed = streamed(&figure);
    assert!(whole.len() > 10_000);
    assert!(
        streamed == whole,
        "{} vs {} bytes",
        streamed.len(),
        whole.len()
    );
    let untitled = Figure {
        title: String::new(),
        ..figure
    };
    assert!(streamed_eq(&untitled));
}

fn streamed_eq(figure: &Figure) -> bool {
    streamed(figure) == render_svg(figure).unwrap()
}
