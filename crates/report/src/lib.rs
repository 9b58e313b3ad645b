//! `lacs-report`: the output side of `lacs run` and `lacs reproduce`.
//!
//! It renders figures to SVG ([`render_svg`]), builds the self-contained HTML page that sets the
//! dissertation's numbers beside ours ([`html::report_page`]), formats CSV tables
//! ([`csv_out::write_columns`]) and writes all of it into an output directory that appears
//! atomically ([`output::OutputDir`]) or file by file ([`output::MarkedDir`]), replacing only
//! files it wrote. It knows nothing about control: callers hand it plain
//! numbers and text.
//!
//! What is hand-written here, and why:
//!
//! - Plot drawing is `plotters` with its SVG backend. Its default `ttf` feature links the system
//!   fontconfig/freetype, which a user's machine may lack, so the crate embeds DejaVu Sans
//!   (`assets/DejaVuSans.ttf`, Bitstream Vera/DejaVu licence in `assets/LICENSE-DejaVu.txt`) and
//!   registers it through `plotters`' `ab_glyph` feature. The font only measures text for the
//!   layout; the SVG names the `sans-serif` family and the viewer draws the glyphs.
//! - The axis type (a private `Scale`) is our own: `plotters`' logarithmic axis places
//!   ticks poorly on ranges shorter than a decade and its linear axis cannot take a formatter that
//!   depends on the scale, so one small type does linear and log10 ticks for both cases.
//! - Thinning long series (min/max per pixel column, "M4") is ours: `plotters` draws every point,
//!   and a 20 000-point trajectory would make a multi-megabyte SVG.
//! - The CSV writer is ours rather than the `csv` crate's, because the byte-exact float format
//!   (shortest round trip, `inf`/`NaN` spelled one way) is the point of it and is a dozen lines.
//! - The MATLAB `.mat` writer ([`mat::write_mat`]) is ours: it writes one array kind (real
//!   double columns, Level 5) in a few dozen lines, byte-for-byte deterministic, where a MAT
//!   crate would bring a reader and a dependency tree the project does not need.
//! - The output directory's atomic rename is ours: no crate in the dependency list does
//!   "write into a hidden sibling, then swap it in only if the old one is ours", and none records
//!   which files are ours or removes the temporaries of killed processes (checked with
//!   `kill(pid, 0)` through `libc`).

pub mod csv_out;
mod error;
pub mod html;
pub mod mat;
pub mod output;
mod plot;
mod scale;
mod thin;

pub use error::ReportError;
pub use plot::{
    Figure, FigureStream, LineStyle, MAX_POINTS_BEFORE_THINNING, OKABE_ITO, PANEL_HEIGHT_PX, Panel,
    Series, WIDTH_PX, render_svg, series_colour,
};
