//! The plant catalog: the one list of built-in plant models. The scenario reader, `lacs model
//! inspect`, `lacs scenarios`, the CLI help and the docs all read [`CATALOG`].
//!
//! A new built-in plant is one file in this folder (its `[plant]` keys as a serde table, their
//! validation and defaults, and a [`PlantModel`] that builds the plant) plus one [`PlantEntry`]
//! in [`CATALOG`]. Keys shared by every plant (`model`, `initial_state`, `initial_q`,
//! `input_form`) are read by the scenario reader; an entry owns the keys it lists in
//! [`PlantEntry::keys`], and a key owned by another model is refused with the models that take it.

pub mod chapter4;
mod common;
pub mod equations;
pub mod params;
pub mod robots;
pub mod ship;
pub mod urdf;

use crate::ctx::Ctx;
use crate::error::ScenarioError;
use lacs_plants::Plant;
use lacs_plants::error::PlantError;
use nalgebra::DMatrix;
use params::Param;
use serde::Deserialize;
use std::any::Any;
use std::fmt;
use std::ops::Range;
use std::sync::Arc;
use toml::Spanned;
use toml::de::DeTable;

/// A validated plant model with its parameters: what a scenario's `[plant]` section describes.
pub trait PlantModel: fmt::Debug + Send + Sync {
    /// Instantiates the plant (a fresh one per run).
    fn build(&self) -> Result<Box<dyn Plant>, PlantError>;
    /// Every physical parameter in effect, in the order `lacs scenario show` prints them.
    fn parameters(&self) -> Vec<Param>;
    /// The output matrix D of a plant written in its tracking variable (y = D r, Chapters 4–5);
    /// `None` for the robots (y = q_a).
    fn output_matrix(&self) -> Option<DMatrix<f64>> {
        None
    }
    /// The input matrix B the controller uses, for `m` inputs (the identity for the robots,
    /// (2.50); B of (4.70) for the Chapter 4 systems).
    fn input_matrix(&self, m: usize) -> DMatrix<f64> {
        DMatrix::identity(m, m)
    }
    /// The initial state when the scenario gives neither `initial_state` nor `initial_q`
    /// (`None`: the plant starts at rest at zero).
    fn default_initial_state(&self) -> Option<Vec<f64>> {
        None
    }
    /// The design's A_m when `[controller] a_m` is not given (`None`: it must be given).
    fn default_a_m(&self) -> Option<DMatrix<f64>> {
        None
    }
    /// The model as `Any`, for code that changes one model's parameters after validation.
    fn as_any(&self) -> &dyn Any;
}

/// The `[plant]` keys a catalog entry owns, as the reader hands them over.
pub struct PlantInput<'a, 't> {
    /// The `model` name.
    pub(crate) model: &'a str,
    /// Span of the `model` value, for errors about the plant as a whole.
    pub(crate) model_span: Range<usize>,
    /// The validation context.
    pub(crate) cx: &'a Ctx<'t>,
    /// The owned keys found in `[plant]`, with their spans in the file.
    pub(crate) table: Spanned<DeTable<'t>>,
}

impl<'t> PlantInput<'_, 't> {
    /// The owned keys deserialized into the entry's table type (unknown keys refused, values
    /// located in the file).
    pub(crate) fn typed<T: Deserialize<'t>>(&self) -> Result<T, ScenarioError> {
        crate::document::typed(self.cx, self.table.clone(), "plant")
    }
}

/// One model of the catalog.
pub struct PlantEntry {
    /// The `[plant] model` name.
    pub model: &'static str,
    /// One line for `lacs scenarios`, the CLI help and the docs.
    pub summary: &'static str,
    /// The `[plant]` keys the model reads besides the shared ones.
    pub keys: &'static [&'static str],
    /// Reads and validates the owned keys.
    pub(crate) read: for<'a, 't> fn(&PlantInput<'a, 't>) -> Result<PlantSpec, ScenarioError>,
}

/// Every built-in plant model.
pub const CATALOG: &[PlantEntry] = &[
    PlantEntry {
        model: "ch4-3d",
        summary: "Chapter 4, 3-D example (4.102): constant input gain",
        keys: chapter4::KEYS,
        read: chapter4::read,
    },
    PlantEntry {
        model: "ch4-unbounded",
        summary: "Chapter 4, 2-D example (4.104)-(4.105), unbounded rho range",
        keys: chapter4::KEYS,
        read: chapter4::read,
    },
    PlantEntry {
        model: "ch4-finite",
        summary: "Chapter 4, 2-D example (4.106), finite rho range",
        keys: chapter4::KEYS,
        read: chapter4::read,
    },
    PlantEntry {
        model: "ship-arm",
        summary: "Sec 2.5.1: 3-DOF arm on a ship in high sea (roll, surge, heave unactuated)",
        keys: ship::SHIP_ARM_KEYS,
        read: ship::read_ship_arm,
    },
    PlantEntry {
        model: "ship-4arms",
        summary: "Sec 6.9, Table 6.1: four arms on one ship, one 12-input system",
        keys: ship::SHIP_ARMS_KEYS,
        read: ship::read_ship_arms,
    },
    PlantEntry {
        model: "rover",
        summary: "Sec 2.6: mobile manipulator with pitch suspension and no side slip",
        keys: robots::ROVER_KEYS,
        read: robots::read_rover,
    },
    PlantEntry {
        model: "fixed-arm",
        summary: "Sec 3.1: fixed-base 3-DOF arm",
        keys: robots::FIXED_ARM_KEYS,
        read: robots::read_fixed_arm,
    },
    PlantEntry {
        model: "lagrangian",
        summary: "your own plant from its energies: coordinates, T(q, q̇), U(q), forces Q(t, q, q̇)",
        keys: equations::LAGRANGIAN_KEYS,
        read: equations::read_lagrangian,
    },
    PlantEntry {
        model: "state-space",
        summary: "your own plant ẋ = f(t, x, u), y = D x from expressions (the Chapter 4-5 form)",
        keys: equations::STATE_SPACE_KEYS,
        read: equations::read_state_space,
    },
    PlantEntry {
        model: "urdf",
        summary: "a URDF arm on a fixed base, the ship or the rover platform",
        keys: urdf::KEYS,
        read: urdf::read,
    },
];

/// The catalog entry of a model name.
pub fn find(model: &str) -> Option<&'static PlantEntry> {
    CATALOG.iter().find(|e| e.model == model)
}

/// The model names, in catalog order.
pub fn model_names() -> Vec<&'static str> {
    CATALOG.iter().map(|e| e.model).collect()
}

/// Every key some entry owns.
pub(crate) fn owned_keys() -> impl Iterator<Item = &'static str> {
    CATALOG.iter().flat_map(|e| e.keys.iter().copied())
}

/// The models that take a key, for the error about a key given to another model.
pub(crate) fn models_taking(key: &str) -> Vec<&'static str> {
    CATALOG
        .iter()
        .filter(|e| e.keys.contains(&key))
        .map(|e| e.model)
        .collect()
}

/// The plant of a scenario: a catalog model with its validated parameters.
#[derive(Clone)]
pub struct PlantSpec {
    model: String,
    inner: Arc<dyn PlantModel>,
}

impl fmt::Debug for PlantSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("PlantSpec")
            .field("model", &self.model)
            .field("inner", &self.inner)
            .finish()
    }
}

/// Two plants are the same when they are the same model with the same parameters.
impl PartialEq for PlantSpec {
    fn eq(&self, other: &Self) -> bool {
        self.model == other.model && self.inner.parameters() == other.inner.parameters()
    }
}

impl PlantSpec {
    /// A plant of model `model` (a catalog name, or a user's own label) described by `inner`.
    pub fn new(model: impl Into<String>, inner: impl PlantModel + 'static) -> Self {
        Self {
            model: model.into(),
            inner: Arc::new(inner),
        }
    }

    /// A plant written in Rust (any [`Plant`] that can be cloned): each run gets a clone. It
    /// has no parameters in the scenario file; its own fields are its parameters.
    pub fn from_plant<P: Plant + Clone + fmt::Debug + 'static>(model: &str, plant: P) -> Self {
        Self::new(model, RustPlant(plant))
    }

    /// The model name.
    pub fn model(&self) -> &str {
        &self.model
    }

    /// Instantiates the plant.
    pub fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        self.inner.build()
    }

    /// Every physical parameter in effect.
    pub fn parameters(&self) -> Vec<Param> {
        self.inner.parameters()
    }

    /// See [`PlantModel::output_matrix`].
    pub fn output_matrix(&self) -> Option<DMatrix<f64>> {
        self.inner.output_matrix()
    }

    /// See [`PlantModel::input_matrix`].
    pub fn input_matrix(&self, m: usize) -> DMatrix<f64> {
        self.inner.input_matrix(m)
    }

    /// See [`PlantModel::default_initial_state`].
    pub fn default_initial_state(&self) -> Option<Vec<f64>> {
        self.inner.default_initial_state()
    }

    /// See [`PlantModel::default_a_m`].
    pub fn default_a_m(&self) -> Option<DMatrix<f64>> {
        self.inner.default_a_m()
    }

    /// The model as its concrete type, if it is one.
    pub fn downcast_ref<T: 'static>(&self) -> Option<&T> {
        self.inner.as_any().downcast_ref()
    }
}

/// The plant a name stands for: a catalog model with its default parameters, a URDF file on a
/// fixed base, or the plant of a scenario (preset or file), for `lacs model inspect`.
pub fn plant_of(name: &str) -> Result<PlantSpec, ScenarioError> {
    if let Some(entry) = find(name) {
        let cx = Ctx {
            source: name,
            text: "",
        };
        return (entry.read)(&PlantInput {
            model: entry.model,
            model_span: 0..0,
            cx: &cx,
            table: Spanned::new(0..0, DeTable::new()),
        });
    }
    if name.ends_with(".urdf") && std::path::Path::new(name).is_file() {
        let model = urdf::UrdfModel {
            path: name.into(),
            platform: lacs_plants::urdf_arm::Platform::Fixed,
            g: 9.81,
        };
        if let Err(e) = model.build() {
            return Err(ScenarioError::at(name, "", None, "", e.to_string()));
        }
        return Ok(PlantSpec::new("urdf", model));
    }
    if crate::kind_of(name) == crate::Kind::Network {
        return network_plant(name);
    }
    crate::load(name, &[]).map(|sc| sc.plant)
}

/// The plant of a network scenario: its `[plant] model` with the catalog's defaults, which is
/// what a network file's plant is unless it sets more keys (then an error says what to use).
fn network_plant(name: &str) -> Result<PlantSpec, ScenarioError> {
    let (source, text) = crate::source_text(name)?;
    let doc: toml::Table = toml::from_str(&text)
        .map_err(|e| ScenarioError::at(&source, "", None, "", e.to_string()))?;
    let plant = doc.get("plant").and_then(toml::Value::as_table);
    let model = plant
        .and_then(|p| p.get("model"))
        .and_then(toml::Value::as_str);
    match (model, plant.map(toml::Table::len)) {
        (Some(model), Some(1)) if find(model).is_some() => plant_of(model),
        _ => Err(ScenarioError::at(
            &source,
            "",
            None,
            "plant",
            "a network scenario whose [plant] sets more than a catalog `model`: inspect that \
             model by name (`lacs model list`)",
        )),
    }
}

/// The catalog as Markdown: each model with its summary, its `[plant]` keys and, where the
/// model has defaults, every parameter with its default, unit and meaning (the section of
/// `docs/scenario.md` that `lacs model list --markdown` prints).
pub fn markdown() -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    for e in CATALOG {
        let _ = writeln!(out, "### `model = \"{}\"`\n\n{}.", e.model, e.summary);
        let keys: Vec<String> = e.keys.iter().map(|k| format!("`{k}`")).collect();
        let _ = writeln!(out, "\nIts own `[plant]` keys: {}.\n", keys.join(", "));
        let Ok(spec) = plant_of(e.model) else {
            continue;
        };
        let _ = writeln!(out, "| key | default | unit | meaning |\n|---|---|---|---|");
        for p in spec.parameters() {
            let _ = writeln!(
                out,
                "| `{}` | `{}` | {} | {} |",
                p.key,
                p.value.to_toml(),
                p.unit,
                p.doc
            );
        }
        out.push('\n');
    }
    out
}

/// A plant written in Rust, see [`PlantSpec::from_plant`].
#[derive(Debug, Clone)]
struct RustPlant<P>(P);

impl<P: Plant + Clone + fmt::Debug + 'static> PlantModel for RustPlant<P> {
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(self.0.clone()))
    }
    fn parameters(&self) -> Vec<Param> {
        vec![Param::new(
            "rust",
            params::ParamValue::Text(format!("{:?}", self.0)),
            "",
            "a plant written in Rust",
        )]
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}
