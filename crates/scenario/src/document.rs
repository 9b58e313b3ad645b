//! Reading a scenario document: TOML text into a spanned tree, the plant model's own keys taken
//! out for its catalog entry, and typed deserialization with errors located in the file.

use crate::catalog::{self, PlantEntry};
use crate::ctx::Ctx;
use crate::error::ScenarioError;
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// The parsed document with the plant's owned keys split off.
pub(crate) struct Document<'t> {
    /// Everything but the plant's owned keys.
    pub rest: Spanned<DeTable<'t>>,
    /// The catalog entry of `[plant] model`, when it names one.
    pub entry: Option<&'static PlantEntry>,
    /// Span of the `model` value.
    pub model_span: Range<usize>,
    /// The owned keys of that entry found in `[plant]`.
    pub owned: Spanned<DeTable<'t>>,
    /// The sub-tables of `[controller]` named after a catalog controller
    /// (`[controller.pd]`, …), each with the span of its name.
    pub controller_tables: Vec<(String, Range<usize>, Spanned<DeValue<'t>>)>,
}

/// Parses `text` and splits off the keys of `[plant]` that its model's catalog entry owns. A
/// key owned only by other models is refused here, naming the models that take it.
pub(crate) fn read<'t>(cx: &Ctx<'t>) -> Result<Document<'t>, ScenarioError> {
    let mut root = parse(cx)?;
    let mut owned = DeTable::new();
    let mut entry = None;
    let mut model_span = 0..0;
    if let Some(plant) = root.get_mut().get_mut("plant") {
        let plant_span = plant.span();
        if let DeValue::Table(table) = plant.get_mut() {
            if let Some(model) = table.get("model") {
                model_span = model.span();
                if let DeValue::String(name) = model.get_ref() {
                    entry = catalog::find(name);
                }
            }
            let mine: &[&str] = entry.map_or(&[], |e| e.keys);
            let keys: Vec<String> = table.keys().map(|k| k.get_ref().to_string()).collect();
            for key in keys {
                if mine.contains(&key.as_str()) {
                    if let Some((k, v)) = table.remove_entry(key.as_str()) {
                        owned.insert(k, v);
                    }
                } else if entry.is_some() && catalog::owned_keys().any(|k| k == key) {
                    let span = table
                        .get_key_value(key.as_str())
                        .map_or(plant_span.clone(), |(k, _)| k.span());
                    let model = entry.map_or("", |e| e.model);
                    return Err(cx.err(
                        span,
                        &format!("plant.{key}"),
                        format!(
                            "applies to {} only, not `{model}`",
                            catalog::models_taking(&key)
                                .iter()
                                .map(|m| format!("`model = \"{m}\"`"))
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    ));
                }
            }
        }
    }
    let mut controller_tables = Vec::new();
    if let Some(controller) = root.get_mut().get_mut("controller")
        && let DeValue::Table(table) = controller.get_mut()
    {
        let names: Vec<String> = table
            .keys()
            .map(|k| k.get_ref().to_string())
            .filter(|k| crate::controllers::is_table(k))
            .collect();
        for name in names {
            if let Some((k, v)) = table.remove_entry(name.as_str()) {
                controller_tables.push((name, k.span(), v));
            }
        }
    }
    let owned_span = root.span();
    Ok(Document {
        rest: root,
        entry,
        model_span,
        owned: Spanned::new(owned_span, owned),
        controller_tables,
    })
}

/// Parses `text` into a spanned tree (no plant keys split off: network files).
pub(crate) fn parse<'t>(cx: &Ctx<'t>) -> Result<Spanned<DeTable<'t>>, ScenarioError> {
    DeTable::parse(cx.text).map_err(|e| toml_error(cx, &e, ""))
}

/// Deserializes a spanned table into `T`; `prefix` is the table's dotted key, for the error.
pub(crate) fn typed<'t, T: Deserialize<'t>>(
    cx: &Ctx<'t>,
    table: Spanned<DeTable<'t>>,
    prefix: &str,
) -> Result<T, ScenarioError> {
    T::deserialize(toml::de::Deserializer::from(table)).map_err(|e| toml_error(cx, &e, prefix))
}

/// Deserializes a spanned value (a sub-table) into `T`; `prefix` is its dotted key.
pub(crate) fn typed_value<'t, T: Deserialize<'t>>(
    cx: &Ctx<'t>,
    value: Spanned<DeValue<'t>>,
    prefix: &str,
) -> Result<T, ScenarioError> {
    T::deserialize(toml::de::ValueDeserializer::from(value)).map_err(|e| toml_error(cx, &e, prefix))
}

/// A located error from the TOML parser or serde, with the key it concerns.
pub(crate) fn toml_error(cx: &Ctx, e: &toml::de::Error, prefix: &str) -> ScenarioError {
    let msg = e.message().trim().to_string();
    // serde names the offending key in messages such as "unknown field `foo`, expected …"
    let named = msg
        .split('`')
        .nth(1)
        .filter(|_| msg.starts_with("unknown field") || msg.starts_with("missing field"))
        .map(|k| match prefix {
            "" => k.to_string(),
            p => format!("{p}.{k}"),
        });
    // the line's own table and key name it best (a field of a nested table); a missing field
    // has no line of its own
    let located = e
        .span()
        .map(|s| key_at(cx.text, s.start))
        .filter(|k| !msg.starts_with("missing field") && !k.is_empty());
    let key = located.or(named).unwrap_or_default();
    ScenarioError::at(cx.source, cx.text, e.span(), &key, msg)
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
