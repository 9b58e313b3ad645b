//! CSV tables of f64 columns in a fixed, byte-reproducible format.

use std::collections::HashSet;
use std::fmt::Write as _;
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};

use crate::ReportError;

/// Writes a CSV with a header (names with units, e.g. "t_s", "q1_rad") and rows of f64 in a
/// fixed, locale-independent, shortest-round-trip format, byte-identical for identical input.
///
/// Format: comma separated, `\n` line ends, one header line then one line per row. Numbers are
/// written by [`format_f64`]. Header names containing a comma, quote or line break are quoted
/// as RFC 4180 says. Errors: no columns, an empty or repeated name, a name count that differs
/// from the column count, or columns of different lengths.
pub fn write_columns(header: &[String], columns: &[Vec<f64>]) -> Result<String, ReportError> {
    if header.len() != columns.len() {
        return Err(ReportError::ColumnCount {
            names: header.len(),
            columns: columns.len(),
        });
    }
    check_header(header)?;
    let (first_name, first) = (&header[0], &columns[0]);
    let rows = first.len();
    for (name, column) in header.iter().zip(columns) {
        if column.len() != rows {
            return Err(ReportError::ColumnLength {
                name: name.clone(),
                first: first_name.clone(),
                expected: rows,
                found: column.len(),
            });
        }
    }

    let mut out = String::with_capacity((rows + 1) * columns.len() * 12);
    push_header(&mut out, header);
    for i in 0..rows {
        for (j, column) in columns.iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            push_f64(&mut out, column[i]);
        }
        out.push('\n');
    }
    Ok(out)
}

/// Refuses a header without names, with an empty name or with a name twice.
fn check_header(header: &[String]) -> Result<(), ReportError> {
    if header.is_empty() {
        return Err(ReportError::Header {
            reason: "a table needs at least one column".to_owned(),
        });
    }
    let mut seen = HashSet::with_capacity(header.len());
    for name in header {
        if name.is_empty() {
            return Err(ReportError::Header {
                reason: "a column name is empty".to_owned(),
            });
        }
        if !seen.insert(name.as_str()) {
            return Err(ReportError::Header {
                reason: format!("column name {name:?} appears twice"),
            });
        }
    }
    Ok(())
}

/// Appends the header line.
fn push_header(out: &mut String, header: &[String]) {
    for (j, name) in header.iter().enumerate() {
        if j > 0 {
            out.push(',');
        }
        push_name(out, name);
    }
    out.push('\n');
}

/// A CSV written row by row in [`write_columns`]' format: the same bytes as `write_columns` on
/// the same table, without holding the table. Rows go through the writer it is given (a
/// `BufWriter` on a file, typically).
#[derive(Debug)]
pub struct CsvRows<W: Write> {
    out: W,
    /// The file written, for errors.
    path: PathBuf,
    /// Number of columns.
    columns: usize,
    /// Rows written.
    rows: usize,
    /// The line being formatted.
    line: String,
}

impl<W: Write> CsvRows<W> {
    /// Starts the table with its header line; `path` names the destination in errors. The
    /// header is checked as [`write_columns`] checks it.
    pub fn new(mut out: W, path: &Path, header: &[String]) -> Result<Self, ReportError> {
        check_header(header)?;
        let mut line = String::new();
        push_header(&mut line, header);
        out.write_all(line.as_bytes())
            .map_err(|e| ReportError::io("writing", path, e))?;
        Ok(Self {
            out,
            path: path.to_owned(),
            columns: header.len(),
            rows: 0,
            line,
        })
    }

    /// Appends one row (one value per column).
    pub fn row(&mut self, values: &[f64]) -> Result<(), ReportError> {
        if values.len() != self.columns {
            return Err(ReportError::ColumnCount {
                names: self.columns,
                columns: values.len(),
            });
        }
        self.line.clear();
        for (j, v) in values.iter().enumerate() {
            if j > 0 {
                self.line.push(',');
            }
            push_f64(&mut self.line, *v);
        }
        self.line.push('\n');
        self.out
            .write_all(self.line.as_bytes())
            .map_err(|e| ReportError::io("writing", &self.path, e))?;
        self.rows += 1;
        Ok(())
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Flushes the writer and hands it back.
    pub fn finish(mut self) -> Result<W, ReportError> {
        self.out
            .flush()
            .map_err(|e| ReportError::io("writing", &self.path, e))?;
        Ok(self.out)
    }
}

/// Reads back, row by row, a table that [`write_columns`] or [`CsvRows`] wrote at `path` with
/// `columns` columns: skips the header and hands each row's values to `row`, exactly as they
/// were written (the format round-trips). Returns the number of rows. Memory is one row.
pub fn read_rows(
    path: &Path,
    columns: usize,
    mut row: impl FnMut(&[f64]),
) -> Result<usize, ReportError> {
    let file = std::fs::File::open(path).map_err(|e| ReportError::io("opening", path, e))?;
    let mut reader = std::io::BufReader::with_capacity(1 << 16, file);
    let mut line = String::new();
    let mut values = Vec::with_capacity(columns);
    let mut number = 0;
    loop {
        line.clear();
        let n = reader
            .read_line(&mut line)
            .map_err(|e| ReportError::io("reading", path, e))?;
        if n == 0 {
            break;
        }
        number += 1;
        if number == 1 {
            continue;
        }
        let text = line.strip_suffix('\n').unwrap_or(&line);
        values.clear();
        for cell in text.split(',') {
            let v: f64 = cell.parse().map_err(|_| ReportError::TableRead {
                path: path.to_owned(),
                line: number,
                reason: format!("{cell:?} is not a number"),
            })?;
            values.push(v);
        }
        if values.len() != columns {
            return Err(ReportError::TableRead {
                path: path.to_owned(),
                line: number,
                reason: format!(
                    "{} values where the table has {columns} columns",
                    values.len()
                ),
            });
        }
        row(&values);
    }
    Ok(number.saturating_sub(1))
}

/// One number as [`write_columns`] writes it: the shortest decimal that parses back to the same
/// f64, positional for 1e-5 ≤ |v| < 1e16 (and for zero, written `0` or `-0`), scientific
/// (`1.5e-7`, `2e300`) otherwise; `inf`, `-inf` and `NaN` for the non-finite values.
///
/// Every output parses back exactly with Rust's `str::parse::<f64>`, Python's `float` and
/// pandas' `read_csv`.
pub fn format_f64(v: f64) -> String {
    let mut s = String::new();
    push_f64(&mut s, v);
    s
}

/// Appends [`format_f64`]'s text for `v`.
fn push_f64(out: &mut String, v: f64) {
    // Writing into a String cannot fail.
    let _ = if v.is_nan() {
        out.write_str("NaN")
    } else if v == 0.0 || (1e-5..1e16).contains(&v.abs()) || v.is_infinite() {
        // Display is the shortest round-trip form and spells infinities "inf" / "-inf".
        write!(out, "{v}")
    } else {
        write!(out, "{v:e}")
    };
}

/// Appends a header name, quoted if it contains a separator, quote or line break.
fn push_name(out: &mut String, name: &str) {
    if name.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&name.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(name);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_and_are_spelled_one_way() {
        let values = [
            0.0,
            -0.0,
            1.0,
            -2.5,
            0.1,
            1.0 / 3.0,
            1e-5,
            9.99e-6,
            1.5e-7,
            123456789012345.0,
            1e16,
            2e300,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
        ];
        for v in values {
            let s = format_f64(v);
            let back: f64 = s.parse().unwrap();
            assert_eq!(back.to_bits(), v.to_bits(), "{v:e} -> {s}");
        }
        assert_eq!(format_f64(1.0), "1");
        assert_eq!(format_f64(0.1), "0.1");
        assert_eq!(format_f64(1.5e-7), "1.5e-7");
        assert_eq!(format_f64(2e300), "2e300");
        assert_eq!(format_f64(f64::INFINITY), "inf");
        assert_eq!(format_f64(f64::NEG_INFINITY), "-inf");
        assert_eq!(format_f64(f64::NAN), "NaN");
        assert_eq!(format_f64(-f64::NAN), "NaN");
    }

    /// Row by row gives the bytes of the whole table at once, and reading back gives the
    /// values that were written.
    #[test]
    fn streamed_rows_match_the_table_and_read_back() {
        let header = vec!["t_s".to_string(), "y1".to_string()];
        let columns = vec![vec![0.0, 0.5, 1.0], vec![1.5e-7, f64::INFINITY, -0.0]];
        let whole = write_columns(&header, &columns).unwrap();
        let mut rows = CsvRows::new(Vec::new(), Path::new("t.csv"), &header).unwrap();
        for (a, b) in columns[0].iter().zip(&columns[1]) {
            rows.row(&[*a, *b]).unwrap();
        }
        assert!(rows.row(&[1.0]).is_err());
        assert_eq!(rows.rows(), 3);
        let bytes = rows.finish().unwrap();
        assert_eq!(String::from_utf8(bytes).unwrap(), whole);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        std::fs::write(&path, &whole).unwrap();
        let mut back = Vec::new();
        let n = read_rows(&path, 2, |r| back.push(r.to_vec())).unwrap();
        assert_eq!(n, 3);
        for (i, r) in back.iter().enumerate() {
            assert_eq!(r[0].to_bits(), columns[0][i].to_bits());
            assert_eq!(r[1].to_bits(), columns[1][i].to_bits());
        }
        assert!(read_rows(&path, 3, |_| ()).is_err());
    }
}
