//! A plant's physical parameters as a flat list of documented values, and their rendering as the
//! `[plant]` tables of a scenario file (what `lacs scenario show` prints, so that a copied preset
//! shows every value that can be changed).

use std::fmt::Write as _;

/// One physical parameter of a plant, as it is written in a scenario file.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// Key path below `[plant]`: `g`, `ship.mass`, `arms[2].m1`.
    pub key: String,
    /// The value in effect.
    pub value: ParamValue,
    /// Unit, e.g. `kg`, `N m/rad` (empty for dimensionless values).
    pub unit: &'static str,
    /// What the value is, with the dissertation's symbol.
    pub doc: &'static str,
}

/// The value of a [`Param`].
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    /// A number.
    Number(f64),
    /// A switch.
    Bool(bool),
    /// A list of numbers.
    Numbers(Vec<f64>),
    /// A matrix, row by row.
    Rows(Vec<Vec<f64>>),
    /// A sum of sinusoids Σ a sin(ω t + φ), as `[a, ω, φ]` terms.
    Sines(Vec<[f64; 3]>),
    /// A name or path.
    Text(String),
}

impl Param {
    /// A numeric parameter.
    pub fn number(
        key: impl Into<String>,
        value: f64,
        unit: &'static str,
        doc: &'static str,
    ) -> Self {
        Self {
            key: key.into(),
            value: ParamValue::Number(value),
            unit,
            doc,
        }
    }

    /// A parameter of another kind.
    pub fn new(
        key: impl Into<String>,
        value: ParamValue,
        unit: &'static str,
        doc: &'static str,
    ) -> Self {
        Self {
            key: key.into(),
            value,
            unit,
            doc,
        }
    }

    /// The table the key lives in (`ship`, `arms[2]`, or empty for `[plant]` itself) and the
    /// key's last part.
    fn split(&self) -> (&str, &str) {
        self.key.rsplit_once('.').unwrap_or(("", &self.key))
    }
}

/// A number as TOML that reads back to the same `f64`: `0.25`, `3e7`, `1.25e5`, `-3e5`.
pub fn toml_number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && (v.abs() >= 1e5 || v.abs() < 1e-3) {
        format!("{v:e}")
    } else {
        format!("{v:?}")
    }
}

impl ParamValue {
    /// A matrix, row by row.
    pub fn rows(m: &nalgebra::DMatrix<f64>) -> Self {
        ParamValue::Rows(
            (0..m.nrows())
                .map(|i| m.row(i).iter().copied().collect())
                .collect(),
        )
    }

    /// The value as TOML.
    pub fn to_toml(&self) -> String {
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| toml_number(*x))
                .collect::<Vec<_>>()
                .join(", ")
        };
        match self {
            ParamValue::Number(v) => toml_number(*v),
            ParamValue::Bool(b) => b.to_string(),
            ParamValue::Numbers(v) => format!("[{}]", list(v)),
            ParamValue::Rows(rows) => format!(
                "[{}]",
                rows.iter()
                    .map(|r| format!("[{}]", list(r)))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            ParamValue::Sines(terms) => format!(
                "[{}]",
                terms
                    .iter()
                    .map(|[a, w, p]| format!(
                        "{{ amplitude = {}, freq_rad_s = {}, phase_rad = {} }}",
                        toml_number(*a),
                        toml_number(*w),
                        toml_number(*p)
                    ))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            ParamValue::Text(s) => format!("{s:?}"),
        }
    }
}

/// The lines of `[plant]` itself (keys without a table) and the sub-tables, as TOML text with
/// the unit and meaning of each value in a comment. `skip` names the `[plant]` keys (values or
/// whole sub-tables) the document already writes out: they are left to the document.
pub fn render(params: &[Param], skip: &[&str]) -> (String, String) {
    let line = |out: &mut String, p: &Param, key: &str| {
        let value = format!("{key} = {}", p.value.to_toml());
        let unit = if p.unit.is_empty() {
            String::new()
        } else {
            format!("{}, ", p.unit)
        };
        let _ = writeln!(out, "{value:<28} # {unit}{}", p.doc);
    };
    let mut top = String::new();
    let mut tables = String::new();
    let mut current: Option<&str> = None;
    for p in params {
        let (table, key) = p.split();
        let first = p.key.split(['.', '[']).next().unwrap_or("");
        if skip.contains(&first) {
            continue;
        }
        if table.is_empty() {
            line(&mut top, p, key);
            continue;
        }
        if current != Some(table) {
            let header = match table.split_once('[') {
                Some((name, _)) => format!("[[plant.{name}]]"),
                None => format!("[plant.{table}]"),
            };
            let _ = writeln!(tables, "\n{header}");
            current = Some(table);
        }
        line(&mut tables, p, key);
    }
    (top, tables)
}
