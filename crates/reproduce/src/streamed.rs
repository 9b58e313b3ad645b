//! `lacs run --out DIR` without holding the trajectory: rows go to `trajectory.csv` (and
//! `trajectory.mat`) inside the output directory's temporary as the integration produces them,
//! the metrics come from running accumulators and the figures from a thinned copy
//! ([`lacs_report::FigureStream`]), so memory does not grow with the horizon. The files are
//! byte-identical to those written from an in-memory [`lacs_analysis::RunRecord`]
//! ([`crate::artifacts::trajectory_csv`], [`crate::artifacts::run_figures`]).
//!
//! Two passes over the rows: the run itself (CSV and MAT rows, the metrics' first pass, the
//! figures' extents), then one read of `trajectory.csv` back from disk for what needs the run's
//! end first: the metrics' tail (the last quarter of the run) and the thinned figure points (the
//! axes must be known to thin).

use std::fs;
use std::io::BufWriter;
use std::path::Path;

use lacs_analysis::columns::TableLayout;
use lacs_analysis::{RunMetrics, StreamedRecord, run_streaming};
use lacs_report::csv_out::{CsvRows, read_rows};
use lacs_report::mat::MatColumns;
use lacs_report::output::OutputDir;
use lacs_report::{FigureStream, ReportError};
use lacs_scenario::{BuildError, Scenario};
use lacs_sim::{Outcome, SignalSeries, SimResult, Stats, Trajectory};

use crate::artifacts::run_figures;

/// Size of the write buffer of `trajectory.csv`.
const CSV_BUFFER: usize = 1 << 16;
/// The hidden subdirectory of the output's temporary that holds the `.mat` spill files.
const SPILL_DIR: &str = ".mat-columns";

/// What can stop a streamed run.
#[derive(Debug, thiserror::Error)]
pub enum StreamError {
    /// The scenario's loop could not be built.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// Writing an output file failed.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// Formatting `metrics.json` failed.
    #[error("formatting metrics.json: {0}")]
    Json(#[from] serde_json::Error),
}

/// A streamed run's result: the record, its finished metrics and its `metrics.json` document.
#[derive(Debug, Clone)]
pub struct StreamedRun {
    /// The record (outcome, statistics, rows).
    pub record: StreamedRecord,
    /// The metrics.
    pub metrics: RunMetrics,
    /// `metrics.json` (the same as `lacs run --json` prints, before `output_dir`).
    pub summary: serde_json::Value,
}

/// The standard figures of a run, with each series' table column: `(file name, figure stream,
/// per panel per series the column of its y values)`; x is always the time, column 0.
type FigurePlan = Vec<(String, FigureStream, Vec<Vec<usize>>)>;

/// Runs `sc` and writes `trajectory.csv` (and `trajectory.mat` when `mat`), `metrics.json` and
/// the figures into `dir`, streaming the rows. Nothing is committed: the caller commits `dir`.
///
/// # Errors
/// A loop that cannot be built, or a file that cannot be written or read back.
pub fn write_run(sc: &Scenario, dir: &OutputDir, mat: bool) -> Result<StreamedRun, StreamError> {
    let layout = TableLayout::of(&sc.build_loop()?);
    let names = layout.names(sc);
    let csv_path = dir.path().join("trajectory.csv");
    let file = fs::File::create(&csv_path).map_err(|e| io("creating", &csv_path, e))?;
    let mut csv = CsvRows::new(
        BufWriter::with_capacity(CSV_BUFFER, file),
        &csv_path,
        &names,
    )?;
    let spill = dir.path().join(SPILL_DIR);
    let mut columns = if mat {
        fs::create_dir(&spill).map_err(|e| io("creating directory", &spill, e))?;
        Some(MatColumns::new(&names, &spill)?)
    } else {
        None
    };
    let mut figures = figure_plan(sc, &layout, &Outcome::Completed)?;
    let mut failure: Option<ReportError> = None;
    let record = run_streaming(sc, &mut |row| {
        let written = csv
            .row(row)
            .and_then(|()| columns.as_mut().map_or(Ok(()), |m| m.row(row)));
        if let Err(e) = written {
            failure = Some(e);
            return false;
        }
        for (_, stream, cols) in &mut figures {
            for (p, panel) in cols.iter().enumerate() {
                for (s, &c) in panel.iter().enumerate() {
                    stream.observe(p, s, row[0], row[c]);
                }
            }
        }
        true
    })?;
    if let Some(e) = failure {
        return Err(e.into());
    }
    let file = csv
        .finish()?
        .into_inner()
        .map_err(|e| io("writing", &csv_path, e.into_error()))?;
    file.sync_all().map_err(|e| io("flushing", &csv_path, e))?;

    // Second pass: the metrics' tail and the thinned figures.
    let titled = figure_plan(sc, &layout, &record.outcome)?;
    for ((_, stream, _), (_, titled, _)) in figures.iter_mut().zip(titled) {
        stream.set_title(titled.title());
        stream.start_drawing()?;
    }
    let mut metrics = record.metrics.clone();
    let tail_start = metrics.tail_start();
    let (y0, yd0, ny) = (layout.y(0), layout.y_d(0), layout.n_y);
    read_rows(&csv_path, names.len(), |row| {
        if row[0] >= tail_start {
            metrics.tail_row(&row[y0..y0 + ny], &row[yd0..yd0 + ny]);
        }
        for (_, stream, cols) in &mut figures {
            for (p, panel) in cols.iter().enumerate() {
                for (s, &c) in panel.iter().enumerate() {
                    stream.push(p, s, row[0], row[c]);
                }
            }
        }
    })?;
    let metrics = metrics.finish(&record.outcome);

    if let Some(m) = columns {
        let path = dir.path().join("trajectory.mat");
        let file = fs::File::create(&path).map_err(|e| io("creating", &path, e))?;
        let mut out = BufWriter::with_capacity(CSV_BUFFER, file);
        m.finish(&mut out)?;
        let file = out
            .into_inner()
            .map_err(|e| io("writing", &path, e.into_error()))?;
        file.sync_all().map_err(|e| io("flushing", &path, e))?;
        fs::remove_dir(&spill).map_err(|e| io("removing", &spill, e))?;
    }
    let summary = serde_json::to_value(record.summary(sc, metrics.clone()))?;
    dir.write(
        "metrics.json",
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    for (name, stream, _) in figures {
        dir.write(&name, stream.render()?.as_bytes())?;
    }
    Ok(StreamedRun {
        record,
        metrics,
        summary,
    })
}

fn io(action: &'static str, path: &Path, e: std::io::Error) -> ReportError {
    ReportError::Io {
        action,
        path: path.to_owned(),
        source: e,
    }
}

/// The figures of [`run_figures`] for a run with table `layout` that ended with `outcome`, as
/// empty streams with each series' column. Found by handing `run_figures` a one-row trajectory
/// whose every value is its own column number, so that the figures are built by the very code
/// that draws an in-memory run, and each series says which column it plots.
fn figure_plan(
    sc: &Scenario,
    layout: &TableLayout,
    outcome: &Outcome,
) -> Result<FigurePlan, ReportError> {
    let mut next = 1usize;
    let mut take = |n: usize| -> Vec<Vec<f64>> {
        let cols = (next..next + n).map(|c| vec![c as f64]).collect();
        next += n;
        cols
    };
    let y = take(layout.n_y);
    let y_d = take(layout.n_y);
    let u = take(layout.n_u);
    let r = take(layout.n_r);
    let controller = layout
        .signals
        .iter()
        .map(|&(name, symbol, len)| SignalSeries {
            name,
            symbol,
            columns: take(len),
        })
        .collect();
    let stub = SimResult {
        trajectory: Trajectory {
            t: vec![0.0],
            plant: Vec::new(),
            r,
            y,
            y_d,
            u,
            controller,
            r_max: vec![f64::NAN],
        },
        outcome: outcome.clone(),
        stats: Stats::default(),
    };
    let columns = layout.len();
    run_figures(sc, &stub)
        .into_iter()
        .map(|(name, mut figure)| {
            let mut cols = Vec::with_capacity(figure.panels.len());
            for panel in &mut figure.panels {
                let mut panel_cols = Vec::with_capacity(panel.series.len());
                for series in &mut panel.series {
                    let c = match (series.x.as_slice(), series.y.as_slice()) {
                        ([x], [y]) if *x == 0.0 && y.fract() == 0.0 && *y >= 1.0 => *y as usize,
                        _ => columns,
                    };
                    if c >= columns {
                        return Err(ReportError::Header {
                            reason: format!(
                                "series {:?} of figure {name} is not a column of the trajectory table",
                                series.label
                            ),
                        });
                    }
                    series.x.clear();
                    series.y.clear();
                    panel_cols.push(c);
                }
                cols.push(panel_cols);
            }
            Ok((name, FigureStream::new(figure), cols))
        })
        .collect()
}
