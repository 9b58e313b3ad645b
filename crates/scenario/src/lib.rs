//! Scenario files: the TOML schema, validation with located errors, built-in presets, `--set`
//! overrides, and the wiring of a validated scenario into a closed loop.
//!
//! ```
//! let sc = lacs_scenario::load("ch4-3d", &[]).unwrap();
//! assert_eq!(sc.controller.gamma, 1e5);
//! ```

pub mod error;
pub mod presets;
pub mod scenario;
pub mod schema;

pub use error::ScenarioError;
pub use scenario::{BuildError, ControllerKind, ControllerSpec, FilterSpec, PlantSpec, Scenario};

use schema::RawScenario;

/// Parses and validates scenario text. `source_name` names the file (or preset) in errors.
pub fn parse(source_name: &str, text: &str) -> Result<Scenario, ScenarioError> {
    let raw: RawScenario = toml::from_str(text).map_err(|e| toml_error(source_name, text, &e))?;
    scenario::validate(&raw, source_name, text)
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

fn toml_error(source: &str, text: &str, e: &toml::de::Error) -> ScenarioError {
    let msg = e.message().trim().to_string();
    // serde names the offending key in messages such as "unknown field `foo`, expected …"
    let key = msg
        .split('`')
        .nth(1)
        .filter(|_| msg.starts_with("unknown field") || msg.starts_with("missing field"))
        .unwrap_or("")
        .to_string();
    let key = if key.is_empty() {
        e.span().map_or(String::new(), |s| key_at(text, s.start))
    } else {
        key
    };
    ScenarioError::at(source, text, e.span(), &key, msg)
}

/// The dotted key of the line containing byte `pos` (table header + key), best effort.
fn key_at(text: &str, pos: usize) -> String {
    let mut table = String::new();
    let mut key = String::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let trimmed = line.trim();
        if trimmed.starts_with('[') {
            table = trimmed
                .trim_matches(|c| c == '[' || c == ']')
                .trim()
                .to_string();
            key.clear();
        } else if let Some((k, _)) = trimmed.split_once('=') {
            key = k.trim().to_string();
        }
        offset += line.len();
        if offset > pos {
            break;
        }
    }
    match (table.is_empty(), key.is_empty()) {
        (true, _) => key,
        (false, true) => table,
        (false, false) => format!("{table}.{key}"),
    }
}

/// Applies `a.b.c=value` overrides to the document and returns the effective TOML text.
pub fn apply_overrides(
    source: &str,
    text: &str,
    overrides: &[String],
) -> Result<String, ScenarioError> {
    let mut doc: toml::Table = toml::from_str(text).map_err(|e| toml_error(source, text, &e))?;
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
