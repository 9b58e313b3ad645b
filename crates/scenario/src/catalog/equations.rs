//! Plants from equations, no Rust needed: `model = "lagrangian"` (generalised coordinates, the
//! kinetic energy T(q, q̇), the potential U(q) and optional generalised forces Q(t, q, q̇); M(q)
//! and h(q, q̇) are derived symbolically, as the dissertation derives its robots,
//! (2.90)–(2.95)) and `model = "state-space"` (ẋ = f(t, x, u), y = D x, the form of
//! Chapters 4–5). Errors in an expression point at the offending token in the file.

use super::params::{Param, ParamValue};
use super::{PlantInput, PlantModel, PlantSpec};
use crate::ctx::Ctx;
use crate::error::ScenarioError;
use lacs_plants::Plant;
use lacs_plants::equations::{
    EquationError, LagrangianPlant, LagrangianSpec, StateSpacePlant, StateSpaceSpec,
};
use lacs_plants::error::PlantError;
use nalgebra::DMatrix;
use serde::Deserialize;
use std::any::Any;
use std::collections::BTreeMap;
use std::ops::Range;
use std::sync::Arc;
use toml::Spanned;

/// The `[plant]` keys of `lagrangian`.
pub(super) const LAGRANGIAN_KEYS: &[&str] = &[
    "coordinates",
    "actuated",
    "parameters",
    "definitions",
    "kinetic",
    "potential",
    "forces",
];
/// The `[plant]` keys of `state-space`.
pub(super) const STATE_SPACE_KEYS: &[&str] = &[
    "states",
    "inputs",
    "parameters",
    "definitions",
    "dynamics",
    "outputs",
    "input_matrix",
];

type Names = Spanned<Vec<Spanned<String>>>;
type Table<T> = Option<Spanned<BTreeMap<String, Spanned<T>>>>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLagrangian {
    coordinates: Names,
    actuated: Names,
    parameters: Table<f64>,
    definitions: Table<String>,
    kinetic: Spanned<String>,
    potential: Spanned<String>,
    forces: Table<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStateSpace {
    states: Names,
    inputs: Names,
    parameters: Table<f64>,
    definitions: Table<String>,
    dynamics: Names,
    outputs: Names,
    input_matrix: Option<Spanned<Vec<Vec<f64>>>>,
}

/// Where each expression of a spec sits in the file, by the field names the equation errors use.
#[derive(Default)]
struct Spans(BTreeMap<String, (Range<usize>, String)>);

impl Spans {
    fn add(&mut self, field: String, s: &Spanned<String>) {
        self.0.insert(field, (s.span(), s.get_ref().clone()));
    }

    /// The file range of `len` bytes at `offset` inside the expression of `field`: exact when
    /// the string is written without escapes, else the whole string.
    fn locate(&self, text: &str, field: &str, offset: usize, len: usize) -> Option<Range<usize>> {
        let (span, value) = self.0.get(field)?;
        let raw = text.get(span.clone())?;
        for delim in ["\"\"\"", "'''", "\"", "'"] {
            if raw.len() >= 2 * delim.len() && raw.starts_with(delim) && raw.ends_with(delim) {
                let mut start = span.start + delim.len();
                let mut inner = &raw[delim.len()..raw.len() - delim.len()];
                if delim.len() == 3 && inner.starts_with('\n') {
                    start += 1;
                    inner = &inner[1..];
                }
                if inner == value {
                    let a = start + offset.min(inner.len());
                    return Some(a..(a + len.max(1)).min(start + inner.len()).max(a));
                }
                break;
            }
        }
        Some(span.clone())
    }
}

/// An equation error as a located scenario error.
fn located(cx: &Ctx, spans: &Spans, fallback: Range<usize>, e: &EquationError) -> ScenarioError {
    let (offset, len) = e.span();
    let field = e.field();
    let span = spans
        .locate(cx.text, field, offset, len)
        .unwrap_or(fallback);
    let key = if field.is_empty() {
        "plant".to_string()
    } else {
        format!("plant.{field}")
    };
    cx.err(span, &key, e.message().to_string())
}

fn names(v: &Names) -> Vec<String> {
    v.get_ref().iter().map(|s| s.get_ref().clone()).collect()
}

fn pairs<T: Clone>(t: &Table<T>) -> Vec<(String, T)> {
    t.as_ref().map_or(Vec::new(), |t| {
        t.get_ref()
            .iter()
            .map(|(k, v)| (k.clone(), v.get_ref().clone()))
            .collect()
    })
}

fn parameters(cx: &Ctx, t: &Table<f64>) -> Result<Vec<(String, f64)>, ScenarioError> {
    let Some(t) = t else { return Ok(Vec::new()) };
    t.get_ref()
        .iter()
        .map(|(k, v)| Ok((k.clone(), cx.finite(v, &format!("plant.parameters.{k}"))?)))
        .collect()
}

fn add_table(spans: &mut Spans, prefix: &str, t: &Table<String>) {
    if let Some(t) = t {
        for (k, v) in t.get_ref() {
            spans.add(format!("{prefix}.{k}"), v);
        }
    }
}

fn add_list(spans: &mut Spans, prefix: &str, v: &Names) {
    for (i, s) in v.get_ref().iter().enumerate() {
        spans.add(format!("{prefix}[{i}]"), s);
    }
}

/// Named expressions (`definitions.px`, `forces.th`) as parameters.
fn named_texts(table: &str, pairs: &[(String, String)], doc: &'static str) -> Vec<Param> {
    pairs
        .iter()
        .map(|(k, v)| Param::new(format!("{table}.{k}"), ParamValue::Text(v.clone()), "", doc))
        .collect()
}

/// The parameter list of an equation plant: its named constants.
fn constants(params: &[(String, f64)]) -> Vec<Param> {
    params
        .iter()
        .map(|(k, v)| Param::number(format!("parameters.{k}"), *v, "", "named constant"))
        .collect()
}

fn text_list(key: &str, v: &[String], doc: &'static str) -> Param {
    Param::new(
        key,
        ParamValue::Text(format!(
            "[{}]",
            v.iter()
                .map(|s| format!("{s:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
        "",
        doc,
    )
}

/// `lagrangian`: a plant from its energies, compiled once.
#[derive(Debug, Clone)]
pub struct LagrangianModel {
    /// The equations.
    pub spec: LagrangianSpec,
    plant: Arc<LagrangianPlant>,
}

impl LagrangianModel {
    /// Compiles the equations.
    pub fn new(spec: LagrangianSpec) -> Result<Self, EquationError> {
        let plant = Arc::new(LagrangianPlant::new(&spec)?);
        Ok(Self { spec, plant })
    }
}

impl PlantModel for LagrangianModel {
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(LagrangianPlant::clone(&self.plant)))
    }
    fn parameters(&self) -> Vec<Param> {
        let s = &self.spec;
        let mut p = vec![
            text_list("coordinates", &s.coordinates, "generalised coordinates q"),
            text_list(
                "actuated",
                &s.actuated,
                "actuated coordinates, in input order",
            ),
            Param::new(
                "kinetic",
                ParamValue::Text(s.kinetic.clone()),
                "",
                "T(q, q̇)",
            ),
            Param::new(
                "potential",
                ParamValue::Text(s.potential.clone()),
                "",
                "U(q)",
            ),
        ];
        p.extend(constants(&s.parameters));
        p.extend(named_texts("definitions", &s.definitions, "definition"));
        p.extend(named_texts("forces", &s.forces, "generalised force Q"));
        p
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// `state-space`: ẋ = f(t, x, u), y = D x, compiled once, with the input matrix B the
/// controller knows ((4.70): given, or ∂f/∂u at the origin).
#[derive(Debug, Clone)]
pub struct StateSpaceModel {
    /// The equations.
    pub spec: StateSpaceSpec,
    /// The controller's B (n × m).
    pub input_matrix: DMatrix<f64>,
    plant: Arc<StateSpacePlant>,
}

impl StateSpaceModel {
    /// Compiles the equations; `input_matrix` `None` takes B = ∂f/∂u at t = 0, x = 0, u = 0.
    pub fn new(
        spec: StateSpaceSpec,
        input_matrix: Option<DMatrix<f64>>,
    ) -> Result<Self, EquationError> {
        let plant = Arc::new(StateSpacePlant::new(&spec)?);
        let input_matrix = input_matrix.unwrap_or_else(|| plant.input_matrix_at_origin());
        Ok(Self {
            spec,
            input_matrix,
            plant,
        })
    }
}

impl PlantModel for StateSpaceModel {
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(StateSpacePlant::clone(&self.plant)))
    }
    fn parameters(&self) -> Vec<Param> {
        let s = &self.spec;
        let mut p = vec![
            text_list("states", &s.states, "state components x"),
            text_list("inputs", &s.inputs, "inputs u"),
            text_list("dynamics", &s.dynamics, "ẋ = f(t, x, u), in state order"),
            text_list("outputs", &s.outputs, "y = D x, linear in x"),
            Param::new(
                "input_matrix",
                ParamValue::rows(&self.input_matrix),
                "",
                "the input matrix B the controller knows (4.70)",
            ),
        ];
        p.extend(constants(&s.parameters));
        p.extend(named_texts("definitions", &s.definitions, "definition"));
        p
    }
    fn output_matrix(&self) -> Option<DMatrix<f64>> {
        Some(self.plant.output_matrix())
    }
    fn input_matrix(&self, _m: usize) -> DMatrix<f64> {
        self.input_matrix.clone()
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

pub(super) fn read_lagrangian(input: &PlantInput) -> Result<PlantSpec, ScenarioError> {
    let raw: RawLagrangian = input.typed()?;
    let cx = input.cx;
    let mut spans = Spans::default();
    spans.add("kinetic".into(), &raw.kinetic);
    spans.add("potential".into(), &raw.potential);
    add_table(&mut spans, "definitions", &raw.definitions);
    add_table(&mut spans, "forces", &raw.forces);
    add_list(&mut spans, "coordinates", &raw.coordinates);
    add_list(&mut spans, "actuated", &raw.actuated);
    let spec = LagrangianSpec {
        name: input.model.to_string(),
        coordinates: names(&raw.coordinates),
        actuated: names(&raw.actuated),
        parameters: parameters(cx, &raw.parameters)?,
        definitions: pairs(&raw.definitions),
        kinetic: raw.kinetic.get_ref().clone(),
        potential: raw.potential.get_ref().clone(),
        forces: pairs(&raw.forces),
    };
    let model =
        LagrangianModel::new(spec).map_err(|e| located(cx, &spans, input.table.span(), &e))?;
    Ok(PlantSpec::new(input.model, model))
}

pub(super) fn read_state_space(input: &PlantInput) -> Result<PlantSpec, ScenarioError> {
    let raw: RawStateSpace = input.typed()?;
    let cx = input.cx;
    let mut spans = Spans::default();
    add_table(&mut spans, "definitions", &raw.definitions);
    add_list(&mut spans, "dynamics", &raw.dynamics);
    add_list(&mut spans, "outputs", &raw.outputs);
    add_list(&mut spans, "states", &raw.states);
    add_list(&mut spans, "inputs", &raw.inputs);
    let spec = StateSpaceSpec {
        name: input.model.to_string(),
        states: names(&raw.states),
        inputs: names(&raw.inputs),
        parameters: parameters(cx, &raw.parameters)?,
        definitions: pairs(&raw.definitions),
        dynamics: names(&raw.dynamics),
        outputs: names(&raw.outputs),
    };
    let (n, m) = (spec.states.len(), spec.inputs.len());
    let b = match &raw.input_matrix {
        None => None,
        Some(rows) => {
            let r = rows.get_ref();
            if r.len() != n || r.iter().any(|row| row.len() != m) {
                return Err(cx.err(
                    rows.span(),
                    "plant.input_matrix",
                    format!("must be {n}×{m} (states × inputs), row by row"),
                ));
            }
            if r.iter().flatten().any(|v| !v.is_finite()) {
                return Err(cx.err(rows.span(), "plant.input_matrix", "entries must be finite"));
            }
            Some(DMatrix::from_fn(n, m, |i, j| r[i][j]))
        }
    };
    let model =
        StateSpaceModel::new(spec, b).map_err(|e| located(cx, &spans, input.table.span(), &e))?;
    Ok(PlantSpec::new(input.model, model))
}
