//! The crate's one error type.

use std::path::PathBuf;

/// Everything that can go wrong while rendering or writing output.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file system operation failed on `path`.
    #[error("{action} {path}: {source}")]
    Io {
        /// What was being done ("writing", "renaming … to", …).
        action: &'static str,
        /// The path it was done to.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },

    /// The output path exists but was not written by lacs (no `.lacs-output` marker), so it is
    /// left alone.
    #[error(
        "refusing to replace {path}: it exists and was not created by lacs (no .lacs-output marker); \
         remove it or choose another output path"
    )]
    NotOurs {
        /// The existing path.
        path: PathBuf,
    },

    /// The output directory carries the lacs marker but holds entries its marker does not list
    /// (files someone else put there), so it is left alone.
    #[error(
        "refusing to replace {path}: it holds {} lacs did not write ({}); move {} elsewhere or \
         choose another output path",
        if files.len() == 1 { "an entry" } else { "entries" },
        list_some(files),
        if files.len() == 1 { "it" } else { "them" }
    )]
    ForeignFiles {
        /// The output directory.
        path: PathBuf,
        /// The entries lacs did not write, relative to `path` (directories end in `/`).
        files: Vec<String>,
    },

    /// An output path has no final component to name the directory by (e.g. `/` or `..`).
    #[error("output path {path} does not name a directory (it needs a final file name)")]
    NoDirectoryName {
        /// The path given.
        path: PathBuf,
    },

    /// A file name inside an output directory is not a plain relative path.
    #[error(
        "invalid output file name {name:?}: use a relative path without `..` or line breaks, not the marker `.lacs-output`"
    )]
    InvalidFileName {
        /// The name given.
        name: String,
    },

    /// A series has different numbers of x and y values.
    #[error("series {series:?} in panel {panel:?} has {x_len} x values but {y_len} y values")]
    SeriesLength {
        /// The panel's title.
        panel: String,
        /// The series' label.
        series: String,
        /// Number of x values.
        x_len: usize,
        /// Number of y values.
        y_len: usize,
    },

    /// `plotters` reported an error while drawing.
    #[error("drawing figure {figure:?}: {message}")]
    Render {
        /// The figure's title.
        figure: String,
        /// The drawing library's message.
        message: String,
    },

    /// The embedded font could not be registered with the plotting library.
    #[error("the embedded DejaVu Sans font could not be loaded")]
    Font,

    /// A CSV has a different number of header names and columns.
    #[error("CSV has {names} header names but {columns} columns")]
    ColumnCount {
        /// Number of header names.
        names: usize,
        /// Number of columns.
        columns: usize,
    },

    /// A CSV column is not as long as the first one.
    #[error("CSV column {name:?} has {found} rows but column {first:?} has {expected}")]
    ColumnLength {
        /// The offending column's name.
        name: String,
        /// The first column's name.
        first: String,
        /// The first column's length.
        expected: usize,
        /// The offending column's length.
        found: usize,
    },

    /// A CSV header is empty or repeats a name.
    #[error("CSV header is invalid: {reason}")]
    Header {
        /// Why.
        reason: String,
    },

    /// A table lacs wrote could not be read back (a line that is not a row of numbers).
    #[error("{path}, line {line}: {reason}")]
    TableRead {
        /// The table's path.
        path: PathBuf,
        /// The line (1-based).
        line: usize,
        /// What is wrong with it.
        reason: String,
    },

    /// A figure referenced from the HTML page is not an SVG next to `index.html` that can be
    /// inlined safely.
    #[error("figure {path}: {reason}")]
    FigureFile {
        /// The figure's path.
        path: PathBuf,
        /// Why it cannot be inlined.
        reason: &'static str,
    },
}

/// The first few names of `names`, comma-separated, with a count of the rest.
fn list_some(names: &[String]) -> String {
    const SHOWN: usize = 8;
    let mut text = names
        .iter()
        .take(SHOWN)
        .map(String::as_str)
        .collect::<Vec<_>>()
        .join(", ");
    if names.len() > SHOWN {
        text.push_str(&format!(" and {} more", names.len() - SHOWN));
    }
    text
}

impl ReportError {
    /// Wraps an I/O error with what was being done and to which path.
    pub(crate) fn io(
        action: &'static str,
        path: impl Into<PathBuf>,
        source: std::io::Error,
    ) -> Self {
        Self::Io {
            action,
            path: path.into(),
            source,
        }
    }
}
