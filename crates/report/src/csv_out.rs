//! CSV tables of f64 columns in a fixed, byte-reproducible format.

use std::collections::HashSet;
use std::fmt::Write as _;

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
    let (Some(first_name), Some(first)) = (header.first(), columns.first()) else {
        return Err(ReportError::Header {
            reason: "a table needs at least one column".to_owned(),
        });
    };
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
    for (j, name) in header.iter().enumerate() {
        if j > 0 {
            out.push(',');
        }
        push_name(&mut out, name);
    }
    out.push('\n');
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
}
