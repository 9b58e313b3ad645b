//! SVG rendering: labels, styles, log axes, undrawable points, empty panels, thinning,
//! determinism.

use lacs_report::{
    Figure, LineStyle, MAX_POINTS_BEFORE_THINNING, Panel, ReportError, Series, render_svg,
    series_colour,
};

/// Two panels: solid + dashed + markers on linear axes with a diverging (inf/NaN) tail, and a
/// log–log panel.
fn sample_figure() -> Figure {
    let t: Vec<f64> = (0..200).map(|i| f64::from(i) * 0.05).collect();
    let response: Vec<f64> = t
        .iter()
        .map(|&t| {
            if t < 8.0 {
                1.0 - (-t).exp() * (3.0 * t).cos()
            } else {
                f64::INFINITY
            }
        })
        .collect();
    let mut reference = vec![1.0; t.len()];
    reference[120] = f64::NAN;
    let samples_t: Vec<f64> = t.iter().step_by(20).copied().collect();
    let samples_y: Vec<f64> = samples_t.iter().map(|&t| 1.0 - (-t).exp()).collect();
    let w: Vec<f64> = (0..100)
        .map(|i| 10f64.powf(-2.0 + 4.0 * f64::from(i) / 99.0))
        .collect();
    let gain: Vec<f64> = w.iter().map(|&w| 1.0 / (1.0 + w * w).sqrt()).collect();

    let mut linear = Panel::new("Step response", "t [s]", "q1 [rad]");
    linear.series = vec![
        Series::new(
            "adaptive <&> controller",
            t.clone(),
            response,
            LineStyle::Solid,
        ),
        Series::new("reference", t.clone(), reference, LineStyle::Dashed),
        Series::new("samples", samples_t, samples_y, LineStyle::Markers),
    ];
    let mut log = Panel::new("Gain", "ω [rad/s]", "|G(jω)|");
    log.log_x = true;
    log.log_y = true;
    log.series = vec![Series::new("first order", w, gain, LineStyle::Solid)];
    Figure {
        title: "Figure 2.4 (reproduced)".to_owned(),
        panels: vec![linear, log],
    }
}

/// Number of `(x,y)` pairs in all `<polyline points="…">` attributes of the SVG.
fn polyline_points(svg: &str) -> usize {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|tag| {
            let start = tag.find("points=\"")? + "points=\"".len();
            let end = tag[start..].find('"')? + start;
            Some(tag[start..end].split_whitespace().count())
        })
        .sum()
}

#[test]
fn figure_with_two_panels_renders_labels_styles_and_log_ticks() {
    let svg = render_svg(&sample_figure()).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..80]);
    assert!(svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<svg").count(), 1);
    for text in [
        "Figure 2.4 (reproduced)",
        "Step response",
        "t [s]",
        "q1 [rad]",
        "Gain",
        "ω [rad/s]",
        "|G(jω)|",
        "adaptive &lt;&amp;&gt; controller",
        "reference",
        "samples",
        "first order",
    ] {
        assert!(svg.contains(text), "missing {text:?}");
    }
    // Log axes are labelled at powers of ten.
    for tick in [">\n0.01\n<", ">\n1\n<", ">\n100\n<"] {
        assert!(svg.contains(tick), "missing log tick {tick:?}");
    }
    // Markers are circles; dashes are many short polylines in the second palette colour.
    assert!(svg.contains("<circle"));
    let (r, g, b) = series_colour(1);
    let dashed = format!("stroke=\"#{r:02X}{g:02X}{b:02X}\"");
    assert!(
        svg.matches(&dashed).count() > 20,
        "dashed series is not dashed"
    );
    // Undrawable points never reach the output.
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
}

/// The `x` attribute of the `<text>` element whose content is exactly `content`.
fn text_x(svg: &str, content: &str) -> Option<i32> {
    svg.split("<text").skip(1).find_map(|tag| {
        let body = tag.split_once('>')?.1;
        if body.split("</text>").next()?.trim() != content {
            return None;
        }
        let start = tag.find(" x=\"")? + 4;
        let end = tag[start..].find('"')? + start;
        tag[start..end].parse().ok()
    })
}

/// The largest pixel x of the polylines stroked in the colour of series `index`.
fn rightmost_series_pixel(svg: &str, index: usize) -> Option<i32> {
    let (r, g, b) = series_colour(index);
    let stroke = format!("stroke=\"#{r:02X}{g:02X}{b:02X}\"");
    svg.split("<polyline")
        .skip(1)
        .filter(|tag| {
            tag.split_once('>')
                .is_some_and(|(attrs, _)| attrs.contains(&stroke))
        })
        .filter_map(|tag| {
            let start = tag.find("points=\"")? + "points=\"".len();
            let end = tag[start..].find('"')? + start;
            tag[start..end]
                .split_whitespace()
                .filter_map(|p| p.split_once(',')?.0.parse::<i32>().ok())
                .max()
        })
        .max()
}

/// Legends sit in a column right of the plot: every label starts right of every data pixel,
/// so a curve that reaches the upper right corner (where the legend used to be) is not hidden.
#[test]
fn legends_sit_right_of_the_data() {
    let t: Vec<f64> = (0..200).map(|i| f64::from(i) / 10.0).collect();
    let mut panel = Panel::new("Outputs", "t (s)", "y (rad)");
    for (k, label) in ["y1", "a much longer label y2"].into_iter().enumerate() {
        let y = t.iter().map(|&x| x * (k + 1) as f64).collect();
        panel
            .series
            .push(Series::new(label, t.clone(), y, LineStyle::Solid));
    }
    let svg = render_svg(&Figure {
        title: String::new(),
        panels: vec![panel],
    })
    .unwrap();
    let data_right = (0..2)
        .filter_map(|k| rightmost_series_pixel(&svg, k))
        .max()
        .expect("series drawn");
    for label in ["y1", "a much longer label y2"] {
        let x = text_x(&svg, label).unwrap_or_else(|| panic!("no legend text {label}"));
        assert!(
            x > data_right,
            "{label} at x = {x}, data reaches x = {data_right}"
        );
        let width = i32::try_from(lacs_report::WIDTH_PX).unwrap();
        assert!(
            x < width - 100,
            "{label} at x = {x} leaves no room for its text"
        );
    }
}

#[test]
fn rendering_is_deterministic() {
    let figure = sample_figure();
    let a = render_svg(&figure).unwrap();
    let b = render_svg(&figure).unwrap();
    assert_eq!(a, b);
}

#[test]
fn empty_panels_render_axes_and_a_no_data_note() {
    let all_nan = Series::new(
        "diverged",
        vec![0.0, 1.0],
        vec![f64::NAN, f64::INFINITY],
        LineStyle::Solid,
    );
    let mut diverged = Panel::new("Diverged", "t [s]", "u [N m]");
    diverged.series = vec![all_nan];
    let mut log_nonpositive = Panel::new("Log of non-positive", "x", "y");
    log_nonpositive.log_y = true;
    log_nonpositive.series = vec![Series::new(
        "",
        vec![1.0, 2.0],
        vec![0.0, -1.0],
        LineStyle::Markers,
    )];
    let figure = Figure {
        title: String::new(),
        panels: vec![
            Panel::new("Nothing", "t [s]", "e [rad]"),
            diverged,
            log_nonpositive,
        ],
    };
    let svg = render_svg(&figure).unwrap();
    assert_eq!(svg.matches("no data").count(), 3);
    assert!(svg.contains("Nothing") && svg.contains("e [rad]"));
    assert!(svg.contains("diverged (no drawable points)"));
    // Axes with tick labels are still drawn (0 … 1 default range).
    assert!(svg.contains(">\n0\n<") || svg.contains(">\n0.0\n<"));

    let no_panels = render_svg(&Figure::default()).unwrap();
    assert!(no_panels.starts_with("<svg") && no_panels.contains("no data"));
}

#[test]
fn constant_and_single_point_series_get_a_real_range() {
    let mut panel = Panel::new("Constant", "t [s]", "y");
    panel.series = vec![Series::new(
        "c",
        vec![0.0, 1.0, 2.0],
        vec![2.5; 3],
        LineStyle::Solid,
    )];
    let mut single = Panel::new("Single", "t [s]", "y");
    single.series = vec![Series::new("p", vec![3.0], vec![-7.0], LineStyle::Markers)];
    let svg = render_svg(&Figure {
        title: "ranges".into(),
        panels: vec![panel, single],
    })
    .unwrap();
    // The constant is centred in a ±10 % range: 2.5 is a tick label.
    assert!(svg.contains(">\n2.5\n<"), "constant range has no 2.5 tick");
    assert!(svg.contains("<circle"));
}

#[test]
fn mismatched_lengths_are_an_error_naming_the_series() {
    let mut panel = Panel::new("P", "x", "y");
    panel.series = vec![Series::new(
        "bad",
        vec![0.0, 1.0],
        vec![0.0],
        LineStyle::Solid,
    )];
    let err = render_svg(&Figure {
        title: "F".into(),
        panels: vec![panel],
    })
    .unwrap_err();
    assert!(matches!(
        err,
        ReportError::SeriesLength {
            x_len: 2,
            y_len: 1,
            ..
        }
    ));
    assert!(err.to_string().contains("\"bad\""));
}

/// The `y` attribute of the `<text>` element whose content is exactly `content`.
fn text_y(svg: &str, content: &str) -> Option<i32> {
    svg.split("<text").skip(1).find_map(|tag| {
        let body = tag.split_once('>')?.1;
        if body.split("</text>").next()?.trim() != content {
            return None;
        }
        let start = tag.find(" y=\"")? + 4;
        let end = tag[start..].find('"')? + start;
        tag[start..end].parse().ok()
    })
}

/// The smallest pixel y (the highest point) of the polylines stroked in the colour of series
/// `index`.
fn highest_series_pixel(svg: &str, index: usize) -> Option<i32> {
    let (r, g, b) = series_colour(index);
    let stroke = format!("stroke=\"#{r:02X}{g:02X}{b:02X}\"");
    svg.split("<polyline")
        .skip(1)
        .filter(|tag| {
            tag.split_once('>')
                .is_some_and(|(attrs, _)| attrs.contains(&stroke))
        })
        .filter_map(|tag| {
            let start = tag.find("points=\"")? + "points=\"".len();
            let end = tag[start..].find('"')? + start;
            tag[start..end]
                .split_whitespace()
                .filter_map(|p| p.split_once(',')?.1.parse::<i32>().ok())
                .min()
        })
        .min()
}

#[test]
fn long_series_are_thinned_but_keep_their_envelope() {
    // 20 000 points of a ±1 oscillation with a single one-sample spike to 8 in the middle: a
    // stride decimation would drop the spike, the per-column envelope must keep it.
    let n = 20_000;
    let t: Vec<f64> = (0..n).map(|i| f64::from(i) / f64::from(n)).collect();
    let mut y: Vec<f64> = t.iter().map(|&t| (2000.0 * t).sin()).collect();
    y[10_001] = 8.0;
    let mut panel = Panel::new("Long", "t [s]", "q [rad]");
    panel.series = vec![Series::new("q", t, y, LineStyle::Solid)];
    let svg = render_svg(&Figure {
        title: "thinning".into(),
        panels: vec![panel],
    })
    .unwrap();
    let drawn = polyline_points(&svg);
    assert!(drawn < MAX_POINTS_BEFORE_THINNING, "{drawn} points drawn");
    assert!(svg.len() < 120_000, "SVG is {} bytes", svg.len());
    // The spike reaches the y = 8 tick (the legend sample line sits lower, inside the plot).
    let tick = text_y(&svg, "8").expect("a y tick labelled 8");
    let top = highest_series_pixel(&svg, 0).unwrap();
    assert!(
        (top - tick).abs() <= 1,
        "spike drawn at y = {top}, tick 8 at y = {tick}"
    );
}

#[test]
fn dense_dashed_series_stay_small() {
    // A dashed 20 000-point oscillation: dashing the drawn path naively makes ~1 MB of SVG.
    let n = 20_000;
    let t: Vec<f64> = (0..n).map(|i| f64::from(i) / f64::from(n)).collect();
    let y: Vec<f64> = t.iter().map(|&t| (2000.0 * t).sin()).collect();
    let mut panel = Panel::new("Dense", "t [s]", "q [rad]");
    panel.series = vec![Series::new("bound", t, y, LineStyle::Dashed)];
    let svg = render_svg(&Figure {
        title: "dashed".into(),
        panels: vec![panel],
    })
    .unwrap();
    assert!(svg.len() < 150_000, "SVG is {} bytes", svg.len());
    let (r, g, b) = series_colour(0);
    let dashes = svg
        .matches(&format!("stroke=\"#{r:02X}{g:02X}{b:02X}\""))
        .count();
    assert!((20..=420).contains(&dashes), "{dashes} dashes");
}
