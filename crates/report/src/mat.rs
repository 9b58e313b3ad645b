//! MATLAB `.mat` files (Level 5, "v5"), the format `load` in MATLAB and Octave and
//! `scipy.io.loadmat` read: one real double column vector per table column, named as the CSV
//! header names it.
//!
//! Hand-written rather than a dependency: we write one kind of array (real doubles, no
//! compression, no cells or structs), which is a fixed 128-byte header and four tagged
//! sub-elements per variable, and the output must be byte-for-byte deterministic like the CSV.
//! Layout as in MathWorks' "MAT-File Format" (Level 5): little-endian, every data element an
//! 8-byte tag (type, byte count) and its data padded to a multiple of 8 bytes.

use crate::ReportError;

/// Text at the start of the 116-byte descriptive field of the header.
const HEADER_TEXT: &str = "MATLAB 5.0 MAT-file, written by lacs";
/// Data type miINT8.
const MI_INT8: u32 = 1;
/// Data type miINT32.
const MI_INT32: u32 = 5;
/// Data type miUINT32.
const MI_UINT32: u32 = 6;
/// Data type miDOUBLE.
const MI_DOUBLE: u32 = 9;
/// Data type miMATRIX.
const MI_MATRIX: u32 = 14;
/// Array class mxDOUBLE_CLASS.
const MX_DOUBLE_CLASS: u32 = 6;
/// Longest variable name MATLAB accepts.
const MAX_NAME_LEN: usize = 63;

/// A `.mat` file holding each of `columns` as an n×1 double variable named by `names`.
///
/// Names must be MATLAB identifiers (a letter, then letters, digits or `_`, at most 63
/// characters), distinct, as many as the columns; columns must have one length. Non-finite
/// values are stored as they are (MATLAB's `Inf`, `NaN`).
pub fn write_mat(names: &[String], columns: &[Vec<f64>]) -> Result<Vec<u8>, ReportError> {
    if names.len() != columns.len() {
        return Err(ReportError::ColumnCount {
            names: names.len(),
            columns: columns.len(),
        });
    }
    check_names(names)?;
    let rows = columns.first().map_or(0, Vec::len);
    for (name, column) in names.iter().zip(columns) {
        if column.len() != rows {
            return Err(ReportError::ColumnLength {
                name: name.clone(),
                first: names[0].clone(),
                expected: rows,
                found: column.len(),
            });
        }
    }
    let rows_i32 = i32::try_from(rows).map_err(|_| ReportError::Header {
        reason: format!("{rows} rows exceed a .mat dimension"),
    })?;
    let mut out = header();
    for (name, column) in names.iter().zip(columns) {
        let mut body = Vec::with_capacity(64 + 8 * rows);
        element(
            &mut body,
            MI_UINT32,
            &[MX_DOUBLE_CLASS.to_le_bytes(), [0; 4]].concat(),
        );
        element(
            &mut body,
            MI_INT32,
            &[rows_i32.to_le_bytes(), 1i32.to_le_bytes()].concat(),
        );
        element(&mut body, MI_INT8, name.as_bytes());
        let data: Vec<u8> = column.iter().flat_map(|v| v.to_le_bytes()).collect();
        element(&mut body, MI_DOUBLE, &data);
        let size = u32::try_from(body.len()).map_err(|_| ReportError::Header {
            reason: format!("column {name:?} exceeds the 4 GiB of a .mat v5 variable"),
        })?;
        out.extend_from_slice(&MI_MATRIX.to_le_bytes());
        out.extend_from_slice(&size.to_le_bytes());
        out.extend_from_slice(&body);
    }
    Ok(out)
}

/// A `.mat` file written row by row, with [`write_mat`]'s bytes for the same table: each
/// column's doubles go to its own spill file in `spill_dir` as the rows arrive (a `.mat`
/// variable holds one column contiguously, so rows cannot go straight into it), and
/// [`MatColumns::finish`] writes the header and the variables, copying each spill file, then
/// removes the spill files. Memory is a write buffer per column, whatever the number of rows.
#[derive(Debug)]
pub struct MatColumns {
    names: Vec<String>,
    spill: Vec<(std::path::PathBuf, std::io::BufWriter<std::fs::File>)>,
    rows: usize,
}

impl MatColumns {
    /// Checks `names` as [`write_mat`] does and opens one spill file per column in `spill_dir`
    /// (which must exist).
    pub fn new(names: &[String], spill_dir: &std::path::Path) -> Result<Self, ReportError> {
        check_names(names)?;
        let mut spill = Vec::with_capacity(names.len());
        for (j, _) in names.iter().enumerate() {
            let path = spill_dir.join(format!("column-{j}.f64"));
            let file =
                std::fs::File::create(&path).map_err(|e| ReportError::io("creating", &path, e))?;
            spill.push((path, std::io::BufWriter::with_capacity(1 << 13, file)));
        }
        Ok(Self {
            names: names.to_vec(),
            spill,
            rows: 0,
        })
    }

    /// Appends one row (one value per column).
    pub fn row(&mut self, values: &[f64]) -> Result<(), ReportError> {
        use std::io::Write as _;
        if values.len() != self.names.len() {
            return Err(ReportError::ColumnCount {
                names: self.names.len(),
                columns: values.len(),
            });
        }
        for ((path, out), v) in self.spill.iter_mut().zip(values) {
            out.write_all(&v.to_le_bytes())
                .map_err(|e| ReportError::io("writing", &*path, e))?;
        }
        self.rows += 1;
        Ok(())
    }

    /// Writes the `.mat` file to `out` and removes the spill files.
    pub fn finish(self, out: &mut impl std::io::Write) -> Result<(), ReportError> {
        let rows_i32 = i32::try_from(self.rows).map_err(|_| ReportError::Header {
            reason: format!("{} rows exceed a .mat dimension", self.rows),
        })?;
        let write = |out: &mut dyn std::io::Write, bytes: &[u8]| {
            out.write_all(bytes)
                .map_err(|e| ReportError::io("writing", "trajectory.mat", e))
        };
        write(out, &header())?;
        for (name, (path, spill)) in self.names.iter().zip(self.spill) {
            drop(
                spill
                    .into_inner()
                    .map_err(|e| ReportError::io("writing", &path, e.into_error()))?,
            );
            let mut head = Vec::with_capacity(64);
            element(
                &mut head,
                MI_UINT32,
                &[MX_DOUBLE_CLASS.to_le_bytes(), [0; 4]].concat(),
            );
            element(
                &mut head,
                MI_INT32,
                &[rows_i32.to_le_bytes(), 1i32.to_le_bytes()].concat(),
            );
            element(&mut head, MI_INT8, name.as_bytes());
            let data_len = 8 * self.rows;
            let size =
                u32::try_from(head.len() + 8 + data_len).map_err(|_| ReportError::Header {
                    reason: format!("column {name:?} exceeds the 4 GiB of a .mat v5 variable"),
                })?;
            // Below 4 GiB, checked with the whole variable just above.
            let data_len_u32 = u32::try_from(data_len).unwrap_or(u32::MAX);
            write(out, &MI_MATRIX.to_le_bytes())?;
            write(out, &size.to_le_bytes())?;
            write(out, &head)?;
            write(out, &MI_DOUBLE.to_le_bytes())?;
            write(out, &data_len_u32.to_le_bytes())?;
            let mut file =
                std::fs::File::open(&path).map_err(|e| ReportError::io("opening", &path, e))?;
            std::io::copy(&mut file, out).map_err(|e| ReportError::io("copying", &path, e))?;
            std::fs::remove_file(&path).map_err(|e| ReportError::io("removing", &path, e))?;
        }
        Ok(())
    }
}

/// [`write_mat`]'s checks of the names: MATLAB identifiers, each once.
fn check_names(names: &[String]) -> Result<(), ReportError> {
    let mut seen = std::collections::HashSet::new();
    for name in names {
        if !is_identifier(name) {
            return Err(ReportError::Header {
                reason: format!(
                    "{name:?} is not a MATLAB variable name (a letter, then letters, digits or _, at most {MAX_NAME_LEN})"
                ),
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

/// The 128-byte header: descriptive text padded with spaces to 116 bytes, 8 bytes of
/// subsystem offset (none), version 0x0100 and the endian indicator `IM` (little-endian).
fn header() -> Vec<u8> {
    let mut h = vec![b' '; 116];
    h[..HEADER_TEXT.len()].copy_from_slice(HEADER_TEXT.as_bytes());
    h.extend_from_slice(&[0; 8]);
    h.extend_from_slice(&0x0100u16.to_le_bytes());
    h.extend_from_slice(b"IM");
    h
}

/// Appends one data element: its tag (type, byte count) and the data, zero-padded to 8 bytes.
fn element(out: &mut Vec<u8>, data_type: u32, data: &[u8]) {
    // Callers keep every element below 4 GiB (checked on the whole variable).
    let len = u32::try_from(data.len()).unwrap_or(u32::MAX);
    out.extend_from_slice(&data_type.to_le_bytes());
    out.extend_from_slice(&len.to_le_bytes());
    out.extend_from_slice(data);
    out.resize(out.len() + (8 - data.len() % 8) % 8, 0);
}

/// Whether `name` is a valid MATLAB variable name.
fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && name.len() <= MAX_NAME_LEN
}

#[cfg(test)]
mod tests {
    use super::*;

    fn u32_at(b: &[u8], at: usize) -> u32 {
        u32::from_le_bytes(b[at..at + 4].try_into().unwrap())
    }

    /// The header, one variable's tags, dimensions, padded name and data sit where the Level 5
    /// layout puts them.
    #[test]
    fn one_column_is_laid_out_as_level_5_says() {
        let b = write_mat(&["t_s".into()], &[vec![0.0, 0.5, f64::NAN]]).unwrap();
        assert!(b.starts_with(b"MATLAB 5.0 MAT-file"));
        assert_eq!(&b[124..128], &[0x00, 0x01, b'I', b'M']);
        assert_eq!(u32_at(&b, 128), MI_MATRIX);
        // flags (16) + dims (16) + name "t_s" padded (16) + 3 doubles (8 + 24)
        assert_eq!(u32_at(&b, 132), 16 + 16 + 16 + 32);
        assert_eq!(b.len(), 136 + 80);
        assert_eq!(
            (u32_at(&b, 136), u32_at(&b, 144)),
            (MI_UINT32, MX_DOUBLE_CLASS)
        );
        assert_eq!(
            (u32_at(&b, 152), u32_at(&b, 160), u32_at(&b, 164)),
            (MI_INT32, 3, 1)
        );
        assert_eq!((u32_at(&b, 168), u32_at(&b, 172)), (MI_INT8, 3));
        assert_eq!(&b[176..184], b"t_s\0\0\0\0\0");
        assert_eq!((u32_at(&b, 184), u32_at(&b, 188)), (MI_DOUBLE, 24));
        let last = f64::from_le_bytes(b[208..216].try_into().unwrap());
        assert!(last.is_nan());
        assert_eq!(f64::from_le_bytes(b[200..208].try_into().unwrap()), 0.5);
    }

    #[test]
    fn names_that_matlab_refuses_are_errors() {
        for bad in ["1y", "y-1", "", "y d"] {
            assert!(write_mat(&[bad.into()], &[vec![1.0]]).is_err(), "{bad:?}");
        }
        assert!(write_mat(&["a".into(), "a".into()], &[vec![1.0], vec![2.0]]).is_err());
        assert!(write_mat(&["a".into(), "b".into()], &[vec![1.0], vec![]]).is_err());
        assert!(write_mat(&["a".into()], &[]).is_err());
        assert!(write_mat(&["x".repeat(64)], &[vec![1.0]]).is_err());
    }

    /// Row by row through spill files gives the bytes of the whole table at once.
    #[test]
    fn streamed_columns_match_the_whole_table() {
        let names = vec![
            "t_s".to_string(),
            "y1".to_string(),
            "longer_name_7".to_string(),
        ];
        let columns = vec![
            vec![0.0, 0.5, 1.0, 1.5],
            vec![1.0, f64::NAN, -2.0, 3.0],
            vec![9.0, 8.0, 7.0, 6.0],
        ];
        let whole = write_mat(&names, &columns).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let mut m = MatColumns::new(&names, dir.path()).unwrap();
        for ((a, b), c) in columns[0].iter().zip(&columns[1]).zip(&columns[2]) {
            m.row(&[*a, *b, *c]).unwrap();
        }
        let mut out = Vec::new();
        m.finish(&mut out).unwrap();
        assert_eq!(out, whole);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        assert!(MatColumns::new(&["1y".to_string()], dir.path()).is_err());
    }
}
