//! Scenario files, one reader for every kind: single-robot files (Chapter 4 systems, robots,
//! plants from equations) and network files (Chapters 6–7). The TOML schema, validation with
//! located errors (one validator per section, shared by both kinds), built-in
//! presets, `--set` overrides, and the wiring of a validated single-robot scenario into a closed
//! loop.
//!
//! ```
//! let sc = lacs_scenario::load("ch4-3d", &[]).unwrap();
//! assert_eq!(sc.controller.gamma, 1e5);
//! let net = lacs_scenario::load_network("net-sync", &[]).unwrap();
//! assert_eq!(net.tuning.bandwidth_rad_s, 20.0);
//! assert_eq!(lacs_scenario::kind_of("net-sync"), lacs_scenario::Kind::Network);
//! ```

pub mod catalog;
pub mod controllers;
mod ctx;
mod document;
pub mod error;
pub mod network;
pub mod presets;
pub mod scenario;
pub mod schema;
mod sections;
mod shape;

pub use error::ScenarioError;
pub use lacs_network::NetworkScenario;
pub use scenario::{
    BuildError, ControllerKind, ControllerSpec, CustomController, FilterSpec, PlantSpec, Scenario,
};

/// The kind of a scenario file: it decides which sections and keys the file takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// One plant and one controller: Chapter 4 systems, robots, plants from equations.
    Robot,
    /// A team of arms over a communication graph (`mode` and `[graph]`).
    Network,
}

impl Kind {
    /// The kind in words, as errors name it.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Robot => "single-robot",
            Kind::Network => "network",
        }
    }
}

/// A validated scenario of either kind.
#[derive(Debug, Clone, PartialEq)]
pub enum Loaded {
    /// A single-robot scenario.
    Robot(Box<Scenario>),
    /// A network scenario.
    Network(Box<NetworkScenario>),
}

/// The kind of a preset or file: network presets, and TOML files with a top-level `mode` key
/// or `[graph]` table, are networks; everything else (including a missing file or text that is
/// not TOML, which the single-robot reader then reports) is read as a single-robot file.
pub fn kind_of(preset_or_path: &str) -> Kind {
    if presets::NETWORK_PRESETS
        .iter()
        .any(|p| p.name == preset_or_path)
    {
        return Kind::Network;
    }
    if presets::PRESETS.iter().any(|p| p.name == preset_or_path) {
        return Kind::Robot;
    }
    let Ok(text) = std::fs::read_to_string(preset_or_path) else {
        return Kind::Robot;
    };
    kind_of_text(&text)
}

/// The kind of scenario text (see [`kind_of`]).
pub fn kind_of_text(text: &str) -> Kind {
    match toml::from_str::<toml::Table>(text) {
        Ok(t) if t.get("graph").is_some_and(toml::Value::is_table) || t.contains_key("mode") => {
            Kind::Network
        }
        _ => Kind::Robot,
    }
}

/// Loads a preset or file of either kind, applies `key.path=value` overrides, and validates it
/// with the reader of its kind ([`kind_of`]).
pub fn load_any(preset_or_path: &str, overrides: &[String]) -> Result<Loaded, ScenarioError> {
    Ok(match kind_of(preset_or_path) {
        Kind::Robot => Loaded::Robot(Box::new(load(preset_or_path, overrides)?)),
        Kind::Network => Loaded::Network(Box::new(load_network(preset_or_path, overrides)?)),
    })
}

/// Parses and validates network scenario text; `source_name` names it in errors
/// ([`network::parse`]).
pub fn parse_network(source_name: &str, text: &str) -> Result<NetworkScenario, ScenarioError> {
    network::parse(source_name, text)
}

/// Loads a network preset or file, applies `key.path=value` overrides, and validates.
///
/// With overrides, errors point into the effective document (its name says so).
pub fn load_network(
    preset_or_path: &str,
    overrides: &[String],
) -> Result<NetworkScenario, ScenarioError> {
    let (source, text) = source_text(preset_or_path)?;
    if kind_of_text(&text) == Kind::Robot {
        return Err(ScenarioError::at(
            &source,
            "",
            None,
            "",
            "is a single-robot scenario; this command takes a network scenario (a top-level \
             `mode` and a `[graph]`, e.g. `net-sync`; `lacs scenarios` lists both kinds)",
        ));
    }
    if overrides.is_empty() {
        return network::parse(&source, &text);
    }
    let effective = apply_overrides(&source, &text, overrides)?;
    network::parse(&format!("{source}{OVERRIDDEN}"), &effective)
}

/// What the source name of a document with `--set` overrides applied ends with.
pub(crate) const OVERRIDDEN: &str = " (with --set overrides)";

use catalog::PlantInput;
use ctx::Ctx;
use schema::RawScenario;

/// Parses and validates single-robot scenario text. `source_name` names the file (or preset) in
/// errors.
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
    scenario::validate(&raw, plant, doc.controller_tables, &cx)
}

/// Loads a single-robot preset name or file path, applies `key.path=value` overrides, and
/// validates.
///
/// With overrides the document is re-serialised after they are applied, and errors point into
/// that effective document (its name says so); without, they point into the file itself.
///
/// A network scenario (preset or file) is an error that says so, rather than a complaint about
/// its `[graph]` table.
pub fn load(preset_or_path: &str, overrides: &[String]) -> Result<Scenario, ScenarioError> {
    let (source, text) = source_text(preset_or_path)?;
    if kind_of_text(&text) == Kind::Network {
        return Err(ScenarioError::at(
            &source,
            "",
            None,
            "",
            "is a network scenario (`mode` and `[graph]`); this command takes a single-robot \
             scenario (`lacs scenarios` lists both kinds)",
        ));
    }
    if overrides.is_empty() {
        return parse(&source, &text);
    }
    let effective = apply_overrides(&source, &text, overrides)?;
    parse(&format!("{source}{OVERRIDDEN}"), &effective)
}

/// The TOML text of a preset (of either kind) or file, with the name to use in errors.
pub fn source_text(preset_or_path: &str) -> Result<(String, String), ScenarioError> {
    if let Some(p) = presets::find(preset_or_path) {
        return Ok((format!("preset:{}", p.name), p.toml.to_string()));
    }
    let path = std::path::Path::new(preset_or_path);
    if !path.exists() {
        let names: Vec<&str> = presets::all().map(|p| p.name).collect();
        let hint = presets::closest(preset_or_path)
            .map_or(String::new(), |n| format!("; did you mean `{n}`?"));
        return Err(ScenarioError::at(
            preset_or_path,
            "",
            None,
            "",
            format!(
                "no such preset or file{hint} (presets: {}; `lacs scenarios` lists them)",
                names.join(", ")
            ),
        ));
    }
    Ok((preset_or_path.to_string(), read_text(preset_or_path)?))
}

/// The text of file `path`; a read error, or bytes that are not UTF-8 (with the position of
/// the first bad byte), name the file.
pub(crate) fn read_text(path: &str) -> Result<String, ScenarioError> {
    let fail = |msg: String| ScenarioError::at(path, "", None, "", msg);
    let bytes = std::fs::read(path).map_err(|e| fail(format!("cannot read: {e}")))?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let good = &e.as_bytes()[..at];
        let line = good.iter().filter(|&&b| b == b'\n').count() + 1;
        let line_start = good.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let column = String::from_utf8_lossy(&good[line_start..]).chars().count() + 1;
        fail(format!(
            "not UTF-8 text: invalid byte 0x{:02x} at byte offset {at} (line {line}, column {column})",
            e.as_bytes()[at]
        ))
    })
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
    let mut seen: Vec<(&str, &str)> = Vec::new();
    for ov in overrides {
        let bad = |msg: String| {
            ScenarioError::at(&format!("--set {}", ov.escape_debug()), "", None, "", msg)
        };
        if ov.chars().any(char::is_control) {
            return Err(bad(
                "contains a line break or another control character; give one key.path=value per --set"
                    .to_string(),
            ));
        }
        let (path, value) = ov
            .split_once('=')
            .ok_or_else(|| bad("expected key.path=value".to_string()))?;
        let path = path.trim();
        let value = value.trim();
        if let Some((_, first)) = seen.iter().find(|(p, _)| *p == path) {
            return Err(bad(format!(
                "`{path}` is given twice (`--set {first}` and `--set {ov}`); give it once"
            )));
        }
        seen.push((path, ov));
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
/// unit and meaning), so a copied preset shows everything that can be changed. A network
/// scenario is validated and printed as written.
pub fn show(preset_or_path: &str) -> Result<String, ScenarioError> {
    let (source, text) = source_text(preset_or_path)?;
    if kind_of_text(&text) == Kind::Network {
        network::parse(&source, &text)?;
        return Ok(text);
    }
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
