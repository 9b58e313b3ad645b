//! The Chapter 4 systems `ṙ = A(t) r + B(ω u(t − ε) + η(t, r))`, (4.102) and (4.104)–(4.106):
//! `ch4-3d`, `ch4-unbounded`, `ch4-finite`, with `linear_part` and the input gain `omega`.

use super::common::checked;
use super::params::{Param, ParamValue};
use super::{PlantInput, PlantModel, PlantSpec};
use crate::ctx::Ctx;
use crate::error::ScenarioError;
use crate::schema::RawMatrix;
use lacs_plants::Plant;
use lacs_plants::chapter4::{Chapter4Plant, Example, LinearPart};
use lacs_plants::error::PlantError;
use nalgebra::DMatrix;
use serde::Deserialize;
use std::any::Any;
use toml::Spanned;

/// The `[plant]` keys of the Chapter 4 models.
pub(super) const KEYS: &[&str] = &["linear_part", "omega"];

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawChapter4 {
    linear_part: Option<Spanned<String>>,
    omega: Option<Spanned<RawMatrix>>,
}

/// A Chapter 4 system with its linear part and input gain.
#[derive(Debug, Clone)]
pub struct Chapter4Model {
    /// Which example.
    pub example: Example,
    /// The linear part the plant integrates: the printed A(t) or the design's A_m.
    pub linear: LinearPart,
    /// Input gain ω.
    pub omega: DMatrix<f64>,
}

impl PlantModel for Chapter4Model {
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(Chapter4Plant::with_omega(
            self.example,
            self.linear,
            &self.omega,
        )))
    }
    fn parameters(&self) -> Vec<Param> {
        vec![
            Param::new(
                "linear_part",
                ParamValue::Text(
                    match self.linear {
                        LinearPart::Design => "design",
                        LinearPart::Printed => "printed",
                    }
                    .into(),
                ),
                "",
                "the plant's linear part: `design` (A_m) or `printed` (the text's A(t))",
            ),
            Param::new(
                "omega",
                ParamValue::rows(&self.omega),
                "",
                "input gain ω (4.1)",
            ),
        ]
    }
    fn output_matrix(&self) -> Option<DMatrix<f64>> {
        Some(self.example.d())
    }
    fn input_matrix(&self, _m: usize) -> DMatrix<f64> {
        self.example.b()
    }
    fn default_initial_state(&self) -> Option<Vec<f64>> {
        Some(self.example.r0().as_slice().to_vec())
    }
    fn default_a_m(&self) -> Option<DMatrix<f64>> {
        Some(self.example.a_m())
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

pub(super) fn read(input: &PlantInput) -> Result<PlantSpec, ScenarioError> {
    let raw: RawChapter4 = input.typed()?;
    let cx = input.cx;
    let example = Example::from_id(input.model).ok_or_else(|| {
        cx.err(
            input.model_span.clone(),
            "plant.model",
            format!("`{}` is not a Chapter 4 example", input.model),
        )
    })?;
    let linear = match &raw.linear_part {
        None => LinearPart::Design,
        Some(s) => match s.get_ref().as_str() {
            "printed" => LinearPart::Printed,
            "design" => LinearPart::Design,
            other => {
                return Err(cx.err(
                    s.span(),
                    "plant.linear_part",
                    format!("must be `printed` or `design`, got `{other}`"),
                ));
            }
        },
    };
    let omega = match &raw.omega {
        Some(o) => nonsingular(cx, o, cx.matrix(o, "plant.omega", example.m())?)?,
        None => example.omega(),
    };
    checked(
        input,
        Chapter4Model {
            example,
            linear,
            omega,
        },
    )
}

/// The input gain ω of (4.1) if it is nonsingular: with a singular ω some direction of u never
/// reaches the plant, and no controller tracks every reference.
fn nonsingular(
    cx: &Ctx,
    raw: &Spanned<RawMatrix>,
    omega: DMatrix<f64>,
) -> Result<DMatrix<f64>, ScenarioError> {
    let sv = omega.singular_values();
    let (lo, hi) = (sv.min(), sv.max());
    if hi > 0.0 && lo > 1e-12 * hi {
        return Ok(omega);
    }
    Err(cx.err(
        raw.span(),
        "plant.omega",
        format!(
            "the input gain ω must be nonsingular (some input direction would never reach the plant); its smallest singular value is {lo:.3e}, the largest {hi:.3e}"
        ),
    ))
}
