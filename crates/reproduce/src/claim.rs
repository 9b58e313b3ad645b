//! A claim of the dissertation as data: the paper's value, ours, the criterion, the verdict.

use serde::Serialize;

/// How a measured value is judged against the paper.
#[derive(Debug, Clone, PartialEq)]
pub enum Criterion {
    /// |measured − paper| ≤ tol.
    Within {
        /// The paper's value.
        paper: f64,
        /// Tolerance (same unit).
        tol: f64,
    },
    /// measured < limit (a design objective such as "overshoot < 5 %").
    Below {
        /// The limit.
        limit: f64,
    },
    /// measured > limit.
    Above {
        /// The limit.
        limit: f64,
    },
    /// A qualitative claim (bounded, diverged, oscillating …) judged by a test on our run.
    Holds {
        /// What the paper says, in words.
        statement: String,
    },
}

/// Verdict of a claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Our value meets the criterion.
    Reproduced,
    /// Measured, but outside the criterion.
    Differs,
    /// Not measured in this run (e.g. skipped by `--quick`).
    NotRun,
}

/// One row of the side-by-side table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    /// Stable identifier, e.g. `fig4.1-bounded-at-0.04`.
    pub id: String,
    /// The study it belongs to.
    pub study: String,
    /// The paper's value (a number or a statement).
    pub paper: serde_json::Value,
    /// Our value (a number, a statement, or null when not run).
    pub measured: serde_json::Value,
    /// Unit of the values ("" for none).
    pub unit: String,
    /// The criterion, in words.
    pub criterion: String,
    /// Verdict.
    pub status: Status,
    /// What we observed, and why we differ where we do.
    pub note: String,
}

fn num(x: f64) -> serde_json::Value {
    serde_json::Number::from_f64(x).map_or_else(
        || serde_json::Value::String(format!("{x}")),
        serde_json::Value::Number,
    )
}

impl Claim {
    /// A numeric claim judged by `criterion`.
    pub fn numeric(
        id: &str,
        study: &str,
        unit: &str,
        criterion: Criterion,
        measured: f64,
        note: impl Into<String>,
    ) -> Self {
        let (paper, text, ok) = match &criterion {
            Criterion::Within { paper, tol } => (
                num(*paper),
                format!("|ours − paper| ≤ {tol}"),
                (measured - paper).abs() <= *tol,
            ),
            Criterion::Below { limit } => (
                serde_json::Value::String(format!("< {limit}")),
                format!("< {limit}"),
                measured < *limit,
            ),
            Criterion::Above { limit } => (
                serde_json::Value::String(format!("> {limit}")),
                format!("> {limit}"),
                measured > *limit,
            ),
            Criterion::Holds { statement } => (
                serde_json::Value::String(statement.clone()),
                "holds".into(),
                measured != 0.0,
            ),
        };
        Self {
            id: id.into(),
            study: study.into(),
            paper,
            measured: num(measured),
            unit: unit.into(),
            criterion: text,
            status: if measured.is_finite() && ok {
                Status::Reproduced
            } else {
                Status::Differs
            },
            note: note.into(),
        }
    }

    /// A qualitative claim: the paper's statement, what we saw, whether it matches.
    pub fn qualitative(
        id: &str,
        study: &str,
        statement: &str,
        observed: &str,
        holds: bool,
        note: impl Into<String>,
    ) -> Self {
        Self {
            id: id.into(),
            study: study.into(),
            paper: serde_json::Value::String(statement.into()),
            measured: serde_json::Value::String(observed.into()),
            unit: String::new(),
            criterion: "holds".into(),
            status: if holds {
                Status::Reproduced
            } else {
                Status::Differs
            },
            note: note.into(),
        }
    }

    /// A claim registered but not measured in this run.
    pub fn not_run(
        id: &str,
        study: &str,
        paper: serde_json::Value,
        unit: &str,
        note: impl Into<String>,
    ) -> Self {
        Self {
            id: id.into(),
            study: study.into(),
            paper,
            measured: serde_json::Value::Null,
            unit: unit.into(),
            criterion: String::new(),
            status: Status::NotRun,
            note: note.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn criteria_decide_status() {
        let w = Claim::numeric(
            "a",
            "s",
            "s",
            Criterion::Within {
                paper: 0.07,
                tol: 0.01,
            },
            0.075,
            "",
        );
        assert_eq!(w.status, Status::Reproduced);
        let w = Claim::numeric(
            "a",
            "s",
            "s",
            Criterion::Within {
                paper: 0.07,
                tol: 0.01,
            },
            0.09,
            "",
        );
        assert_eq!(w.status, Status::Differs);
        let b = Claim::numeric("b", "s", "%", Criterion::Below { limit: 5.0 }, 5.0, "");
        assert_eq!(b.status, Status::Differs);
        let n = Claim::numeric("c", "s", "", Criterion::Below { limit: 5.0 }, f64::NAN, "");
        assert_eq!(n.status, Status::Differs);
    }
}
