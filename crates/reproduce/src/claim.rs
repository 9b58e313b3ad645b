//! A claim of the dissertation as data: the paper's value, ours, the criterion, the verdict,
//! and the category a reader sorts it into (reproduced, why it differs, undecided, not run).

use serde::{Deserialize, Serialize};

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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Our value meets the criterion.
    Reproduced,
    /// Measured, but outside the criterion.
    Differs,
    /// Not measured in this run (e.g. not run at the default reduced resolution).
    NotRun,
}

/// Whose claim it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Origin {
    /// A statement or number of the dissertation.
    #[default]
    Paper,
    /// The project's own addition: a baseline the paper does not run, or a threshold or
    /// analysis the paper never states.
    Project,
}

/// What we know about why a measured claim may differ from the paper.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind", content = "text")]
pub enum Basis {
    /// Nothing: a difference is unexplained.
    #[default]
    Unexplained,
    /// The paper's value is in error; the text is the evidence.
    PaperError(String),
    /// The paper is ambiguous and we chose a reading; the text says which.
    Reading(String),
    /// The run stopped at the integrator's step budget before the verdict was reached.
    StepBudget,
}

/// The category of a claim in the report's summary, derived from status, origin and basis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Category {
    /// Our value meets the paper's criterion.
    Reproduced,
    /// Differs, and the evidence says the paper is in error.
    DiffersPaperError,
    /// Differs under the reading we chose of an ambiguous passage.
    DiffersReading,
    /// Differs for reasons we do not know.
    DiffersUnexplained,
    /// Differs at the reduced resolution of the default run: only `--full` decides it.
    UndecidedReducedResolution,
    /// The run hit the step budget before deciding.
    UndecidedStepBudget,
    /// The project's own addition (baseline, threshold or analysis the paper never states).
    ProjectAddition,
    /// Not measured at this resolution.
    #[default]
    NotRun,
}

impl Category {
    /// Every category, in the order of the report's summary.
    pub const ALL: [Category; 8] = [
        Category::Reproduced,
        Category::DiffersPaperError,
        Category::DiffersReading,
        Category::DiffersUnexplained,
        Category::UndecidedReducedResolution,
        Category::UndecidedStepBudget,
        Category::ProjectAddition,
        Category::NotRun,
    ];

    /// The heading a reader sees.
    pub fn label(self) -> &'static str {
        match self {
            Category::Reproduced => "reproduced",
            Category::DiffersPaperError => "differs: the paper is in error",
            Category::DiffersReading => "differs under our reading of an ambiguous passage",
            Category::DiffersUnexplained => "differs for reasons we do not know",
            Category::UndecidedReducedResolution => "undecided at reduced resolution",
            Category::UndecidedStepBudget => "undecided: step budget",
            Category::ProjectAddition => "the project's own additions",
            Category::NotRun => "not run",
        }
    }
}

/// One row of the side-by-side table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    /// Whose claim it is.
    #[serde(default)]
    pub origin: Origin,
    /// What we know about a difference.
    #[serde(default)]
    pub basis: Basis,
    /// Whether this claim is computed the same way at every resolution (so a reduced run
    /// decides it).
    #[serde(default)]
    pub same_at_every_resolution: bool,
    /// Whether it was measured at the reduced resolution of the default run.
    #[serde(default)]
    pub reduced_resolution: bool,
    /// Where the report's summary files it (set by [`Claim::categorise`]).
    #[serde(default)]
    pub category: Category,
}

/// Text of a measured value that is not a finite number, unless the study says what it means
/// (see [`Claim::when_not_finite`]).
pub const NOT_FINITE: &str = "no finite value";

fn num(x: f64) -> serde_json::Value {
    serde_json::Number::from_f64(x).map_or_else(
        || serde_json::Value::String(NOT_FINITE.into()),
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
        let status = if measured.is_finite() && ok {
            Status::Reproduced
        } else {
            Status::Differs
        };
        Self::paper_claim(
            [id, study, unit],
            paper,
            num(measured),
            text,
            status,
            note.into(),
        )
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
        Self::paper_claim(
            [id, study, ""],
            serde_json::Value::String(statement.into()),
            serde_json::Value::String(observed.into()),
            "holds".into(),
            if holds {
                Status::Reproduced
            } else {
                Status::Differs
            },
            note.into(),
        )
    }

    /// A claim registered but not measured in this run.
    pub fn not_run(
        id: &str,
        study: &str,
        paper: serde_json::Value,
        unit: &str,
        note: impl Into<String>,
    ) -> Self {
        Self::paper_claim(
            [id, study, unit],
            paper,
            serde_json::Value::Null,
            String::new(),
            Status::NotRun,
            note.into(),
        )
    }

    /// A claim of the paper with no reading, evidence or resolution recorded yet, filed.
    fn paper_claim(
        [id, study, unit]: [&str; 3],
        paper: serde_json::Value,
        measured: serde_json::Value,
        criterion: String,
        status: Status,
        note: String,
    ) -> Self {
        Self {
            id: id.into(),
            study: study.into(),
            paper,
            measured,
            unit: unit.into(),
            criterion,
            status,
            note,
            origin: Origin::Paper,
            basis: Basis::Unexplained,
            same_at_every_resolution: false,
            reduced_resolution: false,
            category: Category::NotRun,
        }
        .categorised()
    }
}

impl Claim {
    /// Marks the claim as the project's own addition (a baseline, or a threshold the paper
    /// never states).
    pub fn project(mut self) -> Self {
        self.origin = Origin::Project;
        self.categorised()
    }

    /// States the evidence that the paper's value is in error.
    pub fn paper_error(mut self, evidence: impl Into<String>) -> Self {
        self.basis = Basis::PaperError(evidence.into());
        self.categorised()
    }

    /// States the reading we chose of an ambiguous passage.
    pub fn reading(mut self, reading: impl Into<String>) -> Self {
        self.basis = Basis::Reading(reading.into());
        self.categorised()
    }

    /// Records that the run behind the claim stopped at the step budget (when `hit`).
    pub fn step_budget(mut self, hit: bool) -> Self {
        if hit {
            self.basis = Basis::StepBudget;
        }
        self.categorised()
    }

    /// Records that the claim is computed the same way at every resolution.
    pub fn same_at_every_resolution(mut self) -> Self {
        self.same_at_every_resolution = true;
        self
    }

    /// Says in words what a measured value that is not a finite number means (e.g. "never
    /// settles within 10 s"), in place of [`NOT_FINITE`].
    pub fn when_not_finite(mut self, text: &str) -> Self {
        if self.measured == serde_json::Value::String(NOT_FINITE.into()) {
            self.measured = serde_json::Value::String(text.into());
        }
        self
    }

    /// Records whether the claim was measured at reduced resolution (only claims that are not
    /// [`same_at_every_resolution`](Self::same_at_every_resolution) are marked) and files it.
    pub fn at_resolution(mut self, reduced: bool) -> Self {
        self.reduced_resolution = reduced && !self.same_at_every_resolution;
        self.categorised()
    }

    /// The category from status, origin, basis and resolution.
    pub fn categorise(&self) -> Category {
        match (self.status, self.origin) {
            (Status::NotRun, _) => Category::NotRun,
            (_, Origin::Project) => Category::ProjectAddition,
            (Status::Reproduced, Origin::Paper) => Category::Reproduced,
            (Status::Differs, Origin::Paper) => match &self.basis {
                Basis::StepBudget => Category::UndecidedStepBudget,
                _ if self.reduced_resolution => Category::UndecidedReducedResolution,
                Basis::PaperError(_) => Category::DiffersPaperError,
                Basis::Reading(_) => Category::DiffersReading,
                Basis::Unexplained => Category::DiffersUnexplained,
            },
        }
    }

    /// The claim with its category field set.
    fn categorised(mut self) -> Self {
        self.category = self.categorise();
        self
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

    #[test]
    fn categories_separate_paper_errors_readings_additions_and_reduced_runs() {
        let differs = || Claim::numeric("d", "s", "s", Criterion::Below { limit: 1.0 }, 2.0, "");
        assert_eq!(differs().category, Category::DiffersUnexplained);
        assert_eq!(
            differs().paper_error("x").category,
            Category::DiffersPaperError
        );
        assert_eq!(differs().reading("y").category, Category::DiffersReading);
        assert_eq!(differs().project().category, Category::ProjectAddition);
        assert_eq!(
            differs().reading("y").at_resolution(true).category,
            Category::UndecidedReducedResolution
        );
        assert_eq!(
            differs()
                .same_at_every_resolution()
                .at_resolution(true)
                .category,
            Category::DiffersUnexplained
        );
        assert_eq!(
            differs().step_budget(true).category,
            Category::UndecidedStepBudget
        );
        let ok = Claim::numeric("r", "s", "s", Criterion::Below { limit: 1.0 }, 0.5, "");
        assert_eq!(ok.at_resolution(true).category, Category::Reproduced);
        let nr = Claim::not_run("n", "s", serde_json::Value::Null, "", "");
        assert_eq!(nr.project().category, Category::NotRun);
    }

    #[test]
    fn a_value_that_is_not_finite_is_said_in_words() {
        let c = Claim::numeric(
            "t",
            "s",
            "s",
            Criterion::Below { limit: 3.0 },
            f64::INFINITY,
            "",
        )
        .when_not_finite("never settles within 10 s");
        assert_eq!(c.measured, serde_json::json!("never settles within 10 s"));
        let plain = Claim::numeric("t", "s", "s", Criterion::Below { limit: 3.0 }, f64::NAN, "");
        assert_eq!(plain.measured, serde_json::json!(NOT_FINITE));
    }
}
