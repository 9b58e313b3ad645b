//! Scenario files: the TOML schema, validation with located errors, built-in presets, `--set`
//! overrides, and the wiring of a validated scenario into a closed loop.
//!
//! ```
//! let sc = lacs_scenario::load("ch4-3d", &[]).unwrap();
//! assert_eq!(sc.controller.gamma, 1e5);
//! ```

pub mod catalog;
mod ctx;
mod document;
pub mod error;
pub mod presets;
pub mod scenario;
pub mod schema;

pub use error::ScenarioError;
pub use scenario::{BuildError, ControllerKind, ControllerSpec, FilterSpec, PlantSpec, Scenario};

use catalog::PlantInput;
use ctx::Ctx;
use schema::RawScenario;

/// Parses and validates scenario text. `source_name` names the file (or preset) in errors.
///
/// The plant's own keys go to its catalog entry; every other section has one validator.
pub fn parse(source_name: &str, text: &str) -> Result<Scenario, ScenarioError> {
    let cx = Ctx {
        source: source_name,
        text,
    };
    let doc = document::read(&cx)?;
    let raw: RawScenario = document::typed(&cx, doc.rest, "")?;
    let entry = doc.entry.ok_or_else(|| {
        let model = raw.plant.get_ref().model.get_ref();
        cx.err(
            raw.plant.get_ref().model.span(),
            "plant.model",
            format!(
                "unknown model `{model}`; known: {}",
                catalog::model_names().join(", ")
            ),
        )
    })?;
    let plant = (entry.read)(&PlantInput {
        model: entry.model,
        model_span: doc.model_span,
        cx: &cx,
        table: doc.owned,
    })?;
    scenario::validate(&raw, plant, &cx)
}

/// Loads a preset name or a file path, applies `key.path=value` overrides, and validates.
///
/// With overrides the document is re-serialised after they are applied, and errors point into
/// that effective document (its name says so); without, they point into the file itself.
pub fn load(preset_or_path: &str, overrides: &[String]) -> Result<Scenario, ScenarioError> {
    let (source, text) = source_text(preset_or_path)?;
    if overrides.is_empty() {
        return parse(&source, &text);
    }
    let effective = apply_overrides(&source, &text, overrides)?;
    parse(&format!("{source} (with --set overrides)"), &effective)
}

/// The TOML text of a preset or file, with the name to use in errors.
pub fn source_text(preset_or_path: &str) -> Result<(String, String), ScenarioError> {
    if let Some(p) = presets::find(preset_or_path) {
        return Ok((format!("preset:{}", p.name), p.toml.to_string()));
    }
    let path = std::path::Path::new(preset_or_path);
    if !path.exists() {
        let names: Vec<&str> = presets::PRESETS.iter().map(|p| p.name).collect();
        return Err(ScenarioError::at(
            preset_or_path,
            "",
            None,
            "",
            format!(
                "no such preset or file (presets: {}; `lacs scenarios` lists them)",
                names.join(", ")
            ),
        ));
    }
    let text = std::fs::read_to_string(path).map_err(|e| {
        ScenarioError::at(preset_or_path, "", None, "", format!("cannot read: {e}"))
    })?;
    Ok((preset_or_path.to_string(), text))
}

/// Applies `a.b.c=value` overrides to the document and returns the effective TOML text.
pub fn apply_overrides(
    source: &str,
    text: &str,
    overrides: &[String],
) -> Result<String, ScenarioError> {
    let cx = Ctx { source, text };
    let mut doc: toml::Table =
        toml::from_str(text).map_err(|e| document::toml_error(&cx, &e, ""))?;
    for ov in overrides {
        let bad = |msg: String| ScenarioError::at(&format!("--set {ov}"), "", None, "", msg);
        let (path, value) = ov
            .split_once('=')
            .ok_or_else(|| bad("expected key.path=value".to_string()))?;
        let path = path.trim();
        let value = value.trim();
        let parsed: toml::Value = toml::from_str::<toml::Table>(&format!("v = {value}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(value.to_string()));
        let keys: Vec<&str> = path.split('.').collect();
        if keys.iter().any(|k| k.is_empty()) {
            return Err(bad(format!("malformed key path `{path}`")));
        }
        let mut table = &mut doc;
        for k in &keys[..keys.len() - 1] {
            let entry = table
                .entry(k.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            table = match entry {
                toml::Value::Table(t) => t,
                _ => return Err(bad(format!("`{k}` in `{path}` is not a table"))),
            };
        }
        table.insert(keys[keys.len() - 1].to_string(), parsed);
    }
    toml::to_string(&doc).map_err(|e| {
        ScenarioError::at(source, "", None, "", format!("cannot apply overrides: {e}"))
    })
}

/// The scenario's TOML as `lacs scenario show` prints it: the text itself, with every physical
/// parameter of the plant the text leaves at its default written out in `[plant]` (with its
/// unit and meaning), so a copied preset shows everything that can be changed.
pub fn show(preset_or_path: &str) -> Result<String, ScenarioError> {
    let (source, text) = source_text(preset_or_path)?;
    let sc = parse(&source, &text)?;
    let cx = Ctx {
        source: &source,
        text: &text,
    };
    let written = document::read(&cx)?.owned;
    let skip: Vec<&str> = written
        .get_ref()
        .keys()
        .map(|k| k.get_ref().as_ref())
        .collect();
    let (top, tables) = catalog::params::render(&sc.plant.parameters(), &skip);
    Ok(insert_into_plant_section(&text, &top, &tables))
}

/// `text` with `top` appended to the keys of its `[plant]` table and `tables` after them.
fn insert_into_plant_section(text: &str, top: &str, tables: &str) -> String {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let header = lines
        .iter()
        .position(|l| l.split('#').next().unwrap_or("").trim() == "[plant]");
    let Some(header) = header else {
        return text.to_string();
    };
    let next = lines[header + 1..]
        .iter()
        .position(|l| l.trim_start().starts_with('['))
        .map_or(lines.len(), |k| header + 1 + k);
    // insert after the section's last non-blank line
    let mut end = next;
    while end > header + 1 && lines[end - 1].trim().is_empty() {
        end -= 1;
    }
    let mut out: String = lines[..end].concat();
    if !out.ends_with('\n') {
        out.push('\n');
    }
    out.push_str(top);
    out.push_str(tables);
    out.push('\n');
    out.push_str(lines[end..].concat().trim_start_matches('\n'));
    out
}
