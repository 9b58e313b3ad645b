//! Figures (panels of line/marker series) and their SVG rendering.

use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::element::{Circle, EmptyElement, PathElement, Text};
use plotters::prelude::{
    ChartBuilder, Color, DashedLineSeries, DrawingArea, DrawingAreaErrorKind, DrawingBackend,
    IntoDrawingArea, LineSeries, PointSeries, RGBColor, SVGBackend, ShapeStyle, TRANSPARENT, WHITE,
};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, IntoFont, TextStyle};
use serde::{Deserialize, Serialize};

use crate::ReportError;
use crate::scale::{Scale, to_plot};
use crate::thin::{M4Stream, thin_m4};

/// The embedded DejaVu Sans, used to measure text for the layout.
static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Width of every figure, in pixels.
pub const WIDTH_PX: u32 = 900;
/// Height of one panel, in pixels; panels are stacked vertically.
pub const PANEL_HEIGHT_PX: u32 = 320;
/// Height of the figure title strip, in pixels.
const TITLE_HEIGHT_PX: u32 = 40;
/// Series with more drawable points than this are thinned to their envelope per pixel column.
pub const MAX_POINTS_BEFORE_THINNING: usize = 4000;
/// Length of a dash, in pixels.
const DASH_PX: i32 = 8;
/// Gap between dashes, in pixels.
const GAP_PX: i32 = 5;
/// Dashes per segment above which the dash pattern is stretched: a dense oscillation drawn dashed
/// would otherwise become tens of thousands of tiny SVG elements.
const MAX_DASHES: f64 = 400.0;
/// Labelled ticks aimed for on x axes.
const X_LABELS: usize = 10;
/// Labelled ticks aimed for on y axes.
const Y_LABELS: usize = 7;
/// Legend text size, in pixels.
const LEGEND_FONT_PX: u32 = 14;
/// Height of one legend entry, in pixels.
const LEGEND_ROW_PX: i32 = 20;
/// Width of a legend entry's line sample and the gap after it, in pixels.
const LEGEND_SAMPLE_PX: u32 = 28;
/// Padding left and right of the legend column, in pixels.
const LEGEND_PAD_PX: u32 = 8;
/// Font family name the embedded font is registered under.
const FAMILY: &str = "sans-serif";

/// The Okabe–Ito colour-blind-safe palette, reordered so that the first colours contrast most
/// on white (yellow, the weakest, comes last).
pub const OKABE_ITO: [(u8, u8, u8); 8] = [
    (0, 114, 178),   // blue
    (213, 94, 0),    // vermillion
    (0, 158, 115),   // bluish green
    (204, 121, 167), // reddish purple
    (230, 159, 0),   // orange
    (86, 180, 233),  // sky blue
    (0, 0, 0),       // black
    (240, 228, 66),  // yellow
];

/// The colour of the series at `index` in a panel (RGB), cycling through [`OKABE_ITO`].
pub fn series_colour(index: usize) -> (u8, u8, u8) {
    OKABE_ITO[index % OKABE_ITO.len()]
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum LineStyle {
    /// A continuous line.
    Solid,
    /// A dashed line (dashes follow the drawn path; on a very long path, such as a dense
    /// oscillation, the dash pattern is stretched to keep the SVG small).
    Dashed,
    /// A marker at each point, no line.
    Markers,
}

/// One curve: `y` against `x`, with a legend label (empty: no legend entry).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates, as many as `x`.
    pub y: Vec<f64>,
    /// Line or markers.
    pub style: LineStyle,
}

impl Series {
    /// A series from its parts.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>, style: LineStyle) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            style,
        }
    }
}

/// One set of axes with its series.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Panel {
    /// Title above the axes.
    pub title: String,
    /// x-axis label, with its unit in parentheses (e.g. `t (s)`, the one style of every figure).
    pub x_label: String,
    /// y-axis label, with unit.
    pub y_label: String,
    /// The curves, coloured by index with [`series_colour`].
    pub series: Vec<Series>,
    /// Logarithmic x axis (points with x ≤ 0 are not drawn).
    pub log_x: bool,
    /// Logarithmic y axis (points with y ≤ 0 are not drawn).
    pub log_y: bool,
}

impl Panel {
    /// A panel with linear axes and no series yet.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Self::default()
        }
    }
}

/// A figure: a title and panels stacked vertically, all [`WIDTH_PX`] wide.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Figure {
    /// Title at the top.
    pub title: String,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// Registers the embedded font with `plotters` once per process.
fn ensure_font() -> Result<(), ReportError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok()
    });
    if ok { Ok(()) } else { Err(ReportError::Font) }
}

/// Renders to SVG text. Non-finite points are skipped (a diverged run has inf/NaN tails);
/// empty panels render an axis with a "no data" note; ranges are padded and never degenerate.
///
/// Points that cannot be drawn (non-finite, or ≤ 0 on a log axis) break the line rather than
/// being bridged. Series longer than [`MAX_POINTS_BEFORE_THINNING`] drawable points are thinned
/// to first/min/max/last per pixel column, which keeps their envelope. A figure without panels
/// renders one empty panel. The output is byte-identical for identical input.
pub fn render_svg(figure: &Figure) -> Result<String, ReportError> {
    ensure_font()?;
    let placeholder = Panel::default();
    let prepared: Vec<PreparedPanel> = if figure.panels.is_empty() {
        vec![PreparedPanel::new(&placeholder)?]
    } else {
        figure
            .panels
            .iter()
            .map(PreparedPanel::new)
            .collect::<Result<_, _>>()?
    };
    render_prepared(figure, &prepared)
}

/// The figure's height in pixels for `panels` panels.
fn figure_height(figure: &Figure, panels: usize) -> u32 {
    let panels = u32::try_from(panels).unwrap_or(u32::MAX);
    PANEL_HEIGHT_PX
        .saturating_mul(panels)
        .saturating_add(if figure.title.is_empty() {
            0
        } else {
            TITLE_HEIGHT_PX
        })
}

/// The drawing areas of the panels of `figure` (with `panels` panels) on `root`.
fn panel_areas<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure,
    panels: usize,
) -> Result<Vec<DrawingArea<DB, Shift>>, DrawingAreaErrorKind<DB::ErrorType>> {
    let body = if figure.title.is_empty() {
        root.clone()
    } else {
        root.titled(&figure.title, (FAMILY, 28))?
    };
    Ok(body.split_evenly((panels, 1)))
}

/// Renders prepared panels as the SVG of `figure`.
fn render_prepared(figure: &Figure, prepared: &[PreparedPanel<'_>]) -> Result<String, ReportError> {
    let height = figure_height(figure, prepared.len());
    let mut svg = String::new();
    {
        let render_error = |e: String| ReportError::Render {
            figure: figure.title.clone(),
            message: e,
        };
        let root = SVGBackend::with_string(&mut svg, (WIDTH_PX, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| render_error(e.to_string()))?;
        let areas =
            panel_areas(&root, figure, prepared.len()).map_err(|e| render_error(e.to_string()))?;
        for (area, panel) in areas.iter().zip(prepared) {
            draw_panel(area, panel).map_err(|e| render_error(e.to_string()))?;
        }
        root.present().map_err(|e| render_error(e.to_string()))?;
    }
    Ok(svg)
}

/// The width in pixels of each panel's plotting area in `figure` (what thinning divides into
/// columns): the layout of [`render_svg`], built on a scratch canvas.
fn plot_widths(figure: &Figure) -> Result<Vec<u32>, ReportError> {
    let mut scratch = String::new();
    let render_error = |e: String| ReportError::Render {
        figure: figure.title.clone(),
        message: e,
    };
    let height = figure_height(figure, figure.panels.len());
    let root = SVGBackend::with_string(&mut scratch, (WIDTH_PX, height)).into_drawing_area();
    let areas =
        panel_areas(&root, figure, figure.panels.len()).map_err(|e| render_error(e.to_string()))?;
    let mut widths = Vec::with_capacity(areas.len());
    for (area, panel) in areas.iter().zip(&figure.panels) {
        let (plot_area, _) = split_legend(area, panel);
        let chart = chart_builder(&plot_area, panel)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .map_err(|e| render_error(e.to_string()))?;
        widths.push(chart.plotting_area().dim_in_pixel().0);
    }
    Ok(widths)
}

/// The panel's area split into the plot and the legend column right of it.
fn split_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>) {
    let labels: Vec<&str> = panel
        .series
        .iter()
        .map(|s| s.label.as_str())
        .filter(|l| !l.is_empty())
        .collect();
    let legend_width = legend_width(&labels, area.dim_in_pixel().0);
    area.split_horizontally(area.dim_in_pixel().0 - legend_width)
}

/// The chart builder of a panel: margins, label areas and caption.
fn chart_builder<'a, 'b, DB: DrawingBackend>(
    plot_area: &'a DrawingArea<DB, Shift>,
    panel: &'b Panel,
) -> ChartBuilder<'a, 'b, DB> {
    let mut builder = ChartBuilder::on(plot_area);
    builder
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70);
    if !panel.title.is_empty() {
        builder.caption(&panel.title, (FAMILY, 20));
    }
    builder
}

/// A series reduced to drawable plot-space segments.
struct PreparedSeries<'a> {
    /// The source series.
    series: &'a Series,
    /// Runs of consecutive drawable points.
    segments: Vec<Vec<(f64, f64)>>,
    /// Number of drawable points over all segments.
    points: usize,
    /// Whether `segments` are already thinned (a [`FigureStream`] thins as points arrive).
    thinned: bool,
}

/// A panel with its series in plot space and its axes.
struct PreparedPanel<'a> {
    /// The source panel.
    panel: &'a Panel,
    /// The series, in panel order.
    series: Vec<PreparedSeries<'a>>,
    /// The x axis.
    x: Scale,
    /// The y axis.
    y: Scale,
}

impl<'a> PreparedPanel<'a> {
    /// Checks lengths, splits series at undrawable points and fits the axes to what remains.
    fn new(panel: &'a Panel) -> Result<Self, ReportError> {
        let mut x_extent: Option<(f64, f64)> = None;
        let mut y_extent: Option<(f64, f64)> = None;
        let mut series = Vec::with_capacity(panel.series.len());
        for s in &panel.series {
            if s.x.len() != s.y.len() {
                return Err(ReportError::SeriesLength {
                    panel: panel.title.clone(),
                    series: s.label.clone(),
                    x_len: s.x.len(),
                    y_len: s.y.len(),
                });
            }
            let mut segments = Vec::new();
            let mut current = Vec::new();
            let mut points = 0;
            for (&x, &y) in s.x.iter().zip(&s.y) {
                match (to_plot(x, panel.log_x), to_plot(y, panel.log_y)) {
                    (Some(px), Some(py)) => {
                        extend(&mut x_extent, px);
                        extend(&mut y_extent, py);
                        current.push((px, py));
                        points += 1;
                    }
                    _ => {
                        if !current.is_empty() {
                            segments.push(std::mem::take(&mut current));
                        }
                    }
                }
            }
            if !current.is_empty() {
                segments.push(current);
            }
            series.push(PreparedSeries {
                series: s,
                segments,
                points,
                thinned: false,
            });
        }
        Ok(Self {
            panel,
            series,
            x: Scale::for_data(x_extent, panel.log_x, X_LABELS),
            y: Scale::for_data(y_extent, panel.log_y, Y_LABELS),
        })
    }

    /// Whether no series has a drawable point.
    fn is_empty(&self) -> bool {
        self.series.iter().all(|s| s.points == 0)
    }
}

/// Length in pixels of the polyline through plot-space `points` in a plotting area of
/// `width` × `height` pixels.
fn pixel_length(points: &[(f64, f64)], panel: &PreparedPanel<'_>, width: f64, height: f64) -> f64 {
    points
        .windows(2)
        .map(|w| {
            let dx = (panel.x.fraction_of(w[1].0) - panel.x.fraction_of(w[0].0)) * width;
            let dy = (panel.y.fraction_of(w[1].1) - panel.y.fraction_of(w[0].1)) * height;
            dx.hypot(dy)
        })
        .sum()
}

/// Widens `extent` to include `v`.
fn extend(extent: &mut Option<(f64, f64)>, v: f64) {
    *extent = Some(match *extent {
        None => (v, v),
        Some((lo, hi)) => (lo.min(v), hi.max(v)),
    });
}

/// Draws one panel into `area`.
fn draw_panel<'a, DB: DrawingBackend + 'a>(
    area: &'a DrawingArea<DB, Shift>,
    prepared: &PreparedPanel<'_>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let panel = prepared.panel;
    let (plot_area, legend_area) = split_legend(area, panel);
    let mut builder = chart_builder(&plot_area, panel);
    let mut chart = builder.build_cartesian_2d(prepared.x.clone(), prepared.y.clone())?;
    chart
        .configure_mesh()
        .x_labels(X_LABELS)
        .y_labels(Y_LABELS)
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style((FAMILY, 15))
        .axis_desc_style((FAMILY, 16))
        .draw()?;

    let (plot_width, plot_height) = chart.plotting_area().dim_in_pixel();
    let (plot_width, plot_height) = (f64::from(plot_width.max(1)), f64::from(plot_height.max(1)));
    let mut thinned = Vec::new();
    let mut any_label = false;
    for (index, prepared_series) in prepared.series.iter().enumerate() {
        let (r, g, b) = series_colour(index);
        let colour = RGBColor(r, g, b);
        let style = prepared_series.series.style;
        let line = colour.stroke_width(2);
        let label = prepared_series.series.label.as_str();
        let mut first = true;
        // A series with nothing to draw still gets its legend entry.
        let empty = [Vec::new()];
        let segments = if prepared_series.segments.is_empty() {
            &empty[..]
        } else {
            &prepared_series.segments[..]
        };
        for segment in segments {
            let points: &[(f64, f64)] = if prepared_series.points > MAX_POINTS_BEFORE_THINNING
                && !prepared_series.thinned
            {
                thinned.clear();
                thin_m4(
                    segment,
                    |x| (prepared.x.fraction_of(x) * plot_width).floor() as i64,
                    &mut thinned,
                );
                &thinned
            } else {
                segment
            };
            match style {
                LineStyle::Solid => {
                    chart.draw_series(LineSeries::new(points.iter().copied(), line))?
                }
                LineStyle::Dashed => {
                    let length = pixel_length(points, prepared, plot_width, plot_height);
                    let k = (length / (f64::from(DASH_PX + GAP_PX) * MAX_DASHES)).max(1.0) as i32;
                    chart.draw_series(DashedLineSeries::new(
                        points.iter().copied(),
                        DASH_PX.saturating_mul(k),
                        GAP_PX.saturating_mul(k),
                        line,
                    ))?
                }
                LineStyle::Markers => chart.draw_series(PointSeries::of_element(
                    points.iter().copied(),
                    3,
                    colour.filled(),
                    &|c, s, st| Circle::new(c, s, st),
                ))?,
            };
            if first && !label.is_empty() {
                any_label = true;
            }
            first = false;
        }
    }
    if any_label {
        let top = chart.plotting_area().get_pixel_range().1.start - legend_area.get_base_pixel().1;
        draw_legend(&legend_area, prepared, top)?;
    }
    if prepared.is_empty() {
        let style = TextStyle::from((FAMILY, 20).into_font())
            .pos(Pos::new(HPos::Center, VPos::Center))
            .color(&RGBColor(110, 110, 110));
        let centre = (prepared.x.middle(), prepared.y.middle());
        chart
            .plotting_area()
            .draw(&Text::new("no data", centre, style))?;
    }
    Ok(())
}

/// Width in pixels of the legend column beside a panel `width` pixels wide: enough for the
/// longest of `labels` (and its line sample), at most a third of the panel; 0 without labels.
fn legend_width(labels: &[&str], width: u32) -> u32 {
    let Some(longest) = labels.iter().map(|l| text_width(l, LEGEND_FONT_PX)).max() else {
        return 0;
    };
    (longest + LEGEND_SAMPLE_PX + 2 * LEGEND_PAD_PX).min(width / 3)
}

/// Width of `text` in pixels at `size` px of the embedded font (its advance widths).
fn text_width(text: &str, size: u32) -> u32 {
    let font = (FAMILY, f64::from(size)).into_font();
    font.box_size(text).map_or_else(
        // A rough average advance if the font cannot measure.
        |_| u32::try_from(text.chars().count()).unwrap_or(u32::MAX) * size * 6 / 10,
        |(w, _)| w,
    )
}

/// Draws the legend of `prepared` into `area` (the column right of the plot), one entry per
/// labelled series from `top` pixels down: its line, dash or marker sample, then the label
/// (with "(no drawable points)" when nothing of it could be drawn). Entries that do not fit the
/// column's height are left out.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    prepared: &PreparedPanel<'_>,
    top: i32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let height = i32::try_from(area.dim_in_pixel().1).unwrap_or(i32::MAX);
    let style = TextStyle::from((FAMILY, LEGEND_FONT_PX).into_font())
        .pos(Pos::new(HPos::Left, VPos::Center));
    let x0 = i32::try_from(LEGEND_PAD_PX).unwrap_or(0);
    let mut y = top.max(0) + LEGEND_ROW_PX / 2;
    for (index, prepared_series) in prepared.series.iter().enumerate() {
        let label = &prepared_series.series.label;
        if label.is_empty() {
            continue;
        }
        if y + LEGEND_ROW_PX / 2 > height {
            break;
        }
        let (r, g, b) = series_colour(index);
        let (left_len, left, right, marker) =
            legend_parts(prepared_series.series.style, RGBColor(r, g, b));
        area.draw(
            &(EmptyElement::at((x0, y))
                + PathElement::new(vec![(0, 0), (left_len, 0)], left)
                + PathElement::new(vec![(13, 0), (20, 0)], right)
                + Circle::new((10, 0), 3, marker)),
        )?;
        let text = if prepared_series.points == 0 {
            format!("{label} (no drawable points)")
        } else {
            label.clone()
        };
        let text_x = x0 + i32::try_from(LEGEND_SAMPLE_PX).unwrap_or(28);
        area.draw(&Text::new(text, (text_x, y), style.clone()))?;
        y += LEGEND_ROW_PX;
    }
    Ok(())
}

/// The legend's sample of a series drawn as `style`: two line pieces and a marker, relative to
/// the legend slot, with the parts the style does not use left transparent (and so not drawn).
/// Returns the styles of the left piece (and its length), the right piece and the marker.
fn legend_parts(style: LineStyle, colour: RGBColor) -> (i32, ShapeStyle, ShapeStyle, ShapeStyle) {
    let line = colour.stroke_width(2);
    let hidden: ShapeStyle = TRANSPARENT.into();
    match style {
        LineStyle::Solid => (20, line, hidden, hidden),
        LineStyle::Dashed => (7, line, line, hidden),
        LineStyle::Markers => (20, hidden, hidden, colour.filled()),
    }
}

/// A figure whose series arrive point by point, drawn with [`render_svg`]'s bytes while holding
/// only what the drawing keeps: every point of a series short enough not to be thinned, and the
/// thinned envelope (first, lowest, highest, last point per pixel column) of a longer one.
///
/// Thinning needs the axes, which depend on all the points, so the points are given twice:
/// first to [`FigureStream::observe`] (extents and counts), then, after
/// [`FigureStream::start_drawing`], in the same order to [`FigureStream::push`]. Memory is bounded
/// by the plot width for series whose x increases (time series), whatever their length.
#[derive(Debug)]
pub struct FigureStream {
    /// The figure's titles, labels and styles; the series' data are not used.
    figure: Figure,
    panels: Vec<PanelStream>,
    /// Plot widths (pixels) per panel, set by `start_drawing`.
    widths: Vec<f64>,
}

/// One panel of a [`FigureStream`].
#[derive(Debug)]
struct PanelStream {
    x_extent: Option<(f64, f64)>,
    y_extent: Option<(f64, f64)>,
    x: Option<Scale>,
    y: Option<Scale>,
    series: Vec<SeriesStream>,
}

/// One series of a [`FigureStream`].
#[derive(Debug, Default)]
struct SeriesStream {
    /// Drawable points seen by `observe`.
    points: usize,
    /// Drawable points seen by `push`.
    pushed: usize,
    /// Finished segments (thinned when the series is).
    segments: Vec<Vec<(f64, f64)>>,
    /// The segment being built.
    current: Vec<(f64, f64)>,
    /// The pixel column run being thinned, for a thinned series.
    run: M4Stream,
}

impl FigureStream {
    /// A stream for `figure`'s panels and series (their data are ignored).
    pub fn new(figure: Figure) -> Self {
        let panels = figure
            .panels
            .iter()
            .map(|p| PanelStream {
                x_extent: None,
                y_extent: None,
                x: None,
                y: None,
                series: p.series.iter().map(|_| SeriesStream::default()).collect(),
            })
            .collect();
        Self {
            figure,
            panels,
            widths: Vec::new(),
        }
    }

    /// Sets the figure's title (before [`FigureStream::start_drawing`]: the layout depends on
    /// it).
    pub fn set_title(&mut self, title: &str) {
        self.figure.title = title.to_string();
    }

    /// The figure's title.
    pub fn title(&self) -> &str {
        &self.figure.title
    }

    /// First pass: point (x, y) of series `series` of panel `panel` (indices into the figure).
    pub fn observe(&mut self, panel: usize, series: usize, x: f64, y: f64) {
        let (log_x, log_y) = (
            self.figure.panels[panel].log_x,
            self.figure.panels[panel].log_y,
        );
        let p = &mut self.panels[panel];
        if let (Some(px), Some(py)) = (to_plot(x, log_x), to_plot(y, log_y)) {
            extend(&mut p.x_extent, px);
            extend(&mut p.y_extent, py);
            p.series[series].points += 1;
        }
    }

    /// Ends the first pass: fixes the axes and the pixel columns.
    pub fn start_drawing(&mut self) -> Result<(), ReportError> {
        ensure_font()?;
        for (p, panel) in self.panels.iter_mut().zip(&self.figure.panels) {
            p.x = Some(Scale::for_data(p.x_extent, panel.log_x, X_LABELS));
            p.y = Some(Scale::for_data(p.y_extent, panel.log_y, Y_LABELS));
        }
        self.widths = plot_widths(&self.figure)?
            .into_iter()
            .map(|w| f64::from(w.max(1)))
            .collect();
        Ok(())
    }

    /// Second pass: the same points as [`FigureStream::observe`] got, in the same order.
    pub fn push(&mut self, panel: usize, series: usize, x: f64, y: f64) {
        let (log_x, log_y) = (
            self.figure.panels[panel].log_x,
            self.figure.panels[panel].log_y,
        );
        let width = self.widths.get(panel).copied().unwrap_or(1.0);
        let p = &mut self.panels[panel];
        let s = &mut p.series[series];
        let thin = s.points > MAX_POINTS_BEFORE_THINNING;
        match (to_plot(x, log_x), to_plot(y, log_y)) {
            (Some(px), Some(py)) => {
                s.pushed += 1;
                if thin {
                    let scale = p.x.as_ref();
                    let column = scale.map_or(0, |sc| (sc.fraction_of(px) * width).floor() as i64);
                    s.run.push(column, (px, py), &mut s.current);
                } else {
                    s.current.push((px, py));
                }
            }
            _ => s.end_segment(),
        }
    }

    /// Renders the figure from what the two passes kept.
    pub fn render(mut self) -> Result<String, ReportError> {
        if self.figure.panels.is_empty() {
            return render_svg(&self.figure);
        }
        ensure_font()?;
        for p in &mut self.panels {
            for s in &mut p.series {
                s.end_segment();
            }
        }
        let mut prepared = Vec::with_capacity(self.panels.len());
        for (p, panel) in self.panels.iter_mut().zip(&self.figure.panels) {
            let series = p
                .series
                .iter_mut()
                .zip(&panel.series)
                .map(|(s, source)| PreparedSeries {
                    series: source,
                    segments: std::mem::take(&mut s.segments),
                    points: s.points,
                    thinned: true,
                })
                .collect();
            prepared.push(PreparedPanel {
                panel,
                series,
                x: p.x
                    .clone()
                    .unwrap_or_else(|| Scale::for_data(p.x_extent, panel.log_x, X_LABELS)),
                y: p.y
                    .clone()
                    .unwrap_or_else(|| Scale::for_data(p.y_extent, panel.log_y, Y_LABELS)),
            });
        }
        render_prepared(&self.figure, &prepared)
    }
}

impl SeriesStream {
    /// Closes the segment being built at an undrawable point (or at the end).
    fn end_segment(&mut self) {
        self.run.flush(&mut self.current);
        if !self.current.is_empty() {
            self.segments.push(std::mem::take(&mut self.current));
        }
    }
}
