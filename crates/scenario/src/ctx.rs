//! The validation context every section validator shares: the source name and text for
//! located errors, and the checks of numbers, vectors and matrices.

use crate::error::ScenarioError;
use crate::schema::{RawMatrix, RawVector};
use nalgebra::DMatrix;
use std::ops::Range;
use toml::Spanned;

/// Validation context: the source text and its name, for located errors.
pub(crate) struct Ctx<'a> {
    /// File path or `preset:<name>`.
    pub source: &'a str,
    /// The text the spans point into.
    pub text: &'a str,
}

impl Ctx<'_> {
    pub(crate) fn err(
        &self,
        span: Range<usize>,
        key: &str,
        msg: impl Into<String>,
    ) -> ScenarioError {
        ScenarioError::at(self.source, self.text, Some(span), key, msg)
    }

    /// The scenario `name`, or `default` when the file gives none. The name becomes the
    /// default output directory `out/NAME`, so it must be one plain path component: not empty,
    /// not `.` or `..`, no `/` or `\\`, no control characters.
    pub(crate) fn name(
        &self,
        v: Option<&Spanned<String>>,
        default: &str,
    ) -> Result<String, ScenarioError> {
        let Some(v) = v else {
            return Ok(default.to_string());
        };
        let name = v.get_ref();
        let why = if name.is_empty() {
            Some("is empty")
        } else if name == "." || name == ".." {
            Some("is `.` or `..`")
        } else if name.contains(['/', '\\']) {
            Some("contains a path separator (`/` or `\\`)")
        } else if name.chars().any(char::is_control) {
            Some("contains a control character")
        } else {
            None
        };
        match why {
            Some(why) => Err(self.err(
                v.span(),
                "name",
                format!(
                    "{why}: the name is the output directory out/NAME, one plain path component"
                ),
            )),
            None => Ok(name.clone()),
        }
    }

    pub(crate) fn finite(&self, v: &Spanned<f64>, key: &str) -> Result<f64, ScenarioError> {
        let x = *v.get_ref();
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(v.span(), key, format!("must be a finite number, got {x:?}")))
        }
    }

    pub(crate) fn positive(&self, v: &Spanned<f64>, key: &str) -> Result<f64, ScenarioError> {
        let x = self.finite(v, key)?;
        if x > 0.0 {
            Ok(x)
        } else {
            Err(self.err(v.span(), key, format!("must be > 0, got {x:?}")))
        }
    }

    /// A tolerance: in (0, 1) (a relative or absolute error of 1 or more accepts any step).
    pub(crate) fn tolerance(&self, v: &Spanned<f64>, key: &str) -> Result<f64, ScenarioError> {
        let x = self.positive(v, key)?;
        if x < 1.0 {
            Ok(x)
        } else {
            Err(self.err(
                v.span(),
                key,
                format!("must be below 1 (a tolerance of 1 or more accepts any step), got {x:?}"),
            ))
        }
    }

    pub(crate) fn non_negative(&self, v: &Spanned<f64>, key: &str) -> Result<f64, ScenarioError> {
        let x = self.finite(v, key)?;
        if x >= 0.0 {
            Ok(x)
        } else {
            Err(self.err(v.span(), key, format!("must be ≥ 0, got {x:?}")))
        }
    }

    pub(crate) fn opt(
        &self,
        v: &Option<Spanned<f64>>,
        key: &str,
        default: f64,
        check: impl Fn(&Self, &Spanned<f64>, &str) -> Result<f64, ScenarioError>,
    ) -> Result<f64, ScenarioError> {
        match v {
            Some(s) => check(self, s, key),
            None => Ok(default),
        }
    }

    pub(crate) fn vector(
        &self,
        v: &Spanned<Vec<f64>>,
        key: &str,
        len: usize,
    ) -> Result<Vec<f64>, ScenarioError> {
        let x = v.get_ref();
        if x.len() != len {
            return Err(self.err(
                v.span(),
                key,
                format!("must have {len} entries, got {}", x.len()),
            ));
        }
        if let Some(bad) = x.iter().find(|e| !e.is_finite()) {
            return Err(self.err(
                v.span(),
                key,
                format!("entries must be finite, got {bad:?}"),
            ));
        }
        Ok(x.clone())
    }

    pub(crate) fn matrix(
        &self,
        v: &Spanned<RawMatrix>,
        key: &str,
        n: usize,
    ) -> Result<DMatrix<f64>, ScenarioError> {
        let m = match v.get_ref() {
            RawMatrix::Scalar(a) => DMatrix::from_diagonal_element(n, n, *a),
            RawMatrix::Diagonal(d) => {
                if d.len() != n {
                    return Err(self.err(
                        v.span(),
                        key,
                        format!("diagonal must have {n} entries, got {}", d.len()),
                    ));
                }
                DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(d))
            }
            RawMatrix::Full(rows) => {
                if rows.len() != n || rows.iter().any(|r| r.len() != n) {
                    let shape: Vec<usize> = rows.iter().map(Vec::len).collect();
                    return Err(self.err(
                        v.span(),
                        key,
                        format!(
                            "must be {n}×{n}, got {} rows of lengths {shape:?}",
                            rows.len()
                        ),
                    ));
                }
                DMatrix::from_fn(n, n, |i, j| rows[i][j])
            }
        };
        if m.iter().any(|e| !e.is_finite()) {
            return Err(self.err(v.span(), key, "entries must be finite"));
        }
        Ok(m)
    }

    /// A vector given in full or as one number, for `n` channels.
    pub(crate) fn per_channel(
        &self,
        v: &Spanned<RawVector>,
        key: &str,
        n: usize,
    ) -> Result<Vec<f64>, ScenarioError> {
        let vals = match v.get_ref() {
            RawVector::Scalar(x) => vec![*x; n],
            RawVector::Full(x) => x.clone(),
        };
        if vals.len() != n {
            return Err(self.err(
                v.span(),
                key,
                format!(
                    "must have {n} entries (one per channel) or be one number, got {}",
                    vals.len()
                ),
            ));
        }
        Ok(vals)
    }
}
