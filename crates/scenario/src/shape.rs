//! Values a file may write in more than one shape (a matrix, a per-channel vector, a graph
//! edge): each is read as a plain TOML value and matched against its shapes by hand, so a value
//! of no shape is refused with the shapes it could take and what was found instead, and a
//! table of the wrong keys is refused naming the key (serde's untagged enums can do neither).

use crate::network::schema::RawEdge;
use crate::schema::{RawMatrix, RawVector};
use serde::de::{Deserialize, Deserializer, Error};
use toml::Value;

/// A number (an integer is taken as the float it is).
fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Float(x) => Some(*x),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// A list of numbers.
fn numbers(v: &Value) -> Option<Vec<f64>> {
    v.as_array()?.iter().map(number).collect()
}

/// What `v` is, for "…, got …": its type, or for a list the first entry of the wrong kind.
fn found(v: &Value) -> String {
    match v {
        Value::Array(items) => match items.iter().find(|x| number(x).is_none()) {
            Some(x) if x.is_array() => "a list of lists that are not all lists of numbers".into(),
            Some(x) => format!("a list with a {} in it", x.type_str()),
            None => "a list of numbers".into(),
        },
        other => format!("a {}", other.type_str()),
    }
}

impl<'de> Deserialize<'de> for RawMatrix {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Value::deserialize(d)?;
        if let Some(a) = number(&v) {
            return Ok(RawMatrix::Scalar(a));
        }
        if let Some(diag) = numbers(&v) {
            return Ok(RawMatrix::Diagonal(diag));
        }
        if let Some(rows) = v
            .as_array()
            .and_then(|rows| rows.iter().map(numbers).collect::<Option<Vec<_>>>())
        {
            return Ok(RawMatrix::Full(rows));
        }
        Err(D::Error::custom(format!(
            "expected a matrix: a number a (for a·I), a list of numbers (the diagonal) or a list of rows (lists of numbers), got {}",
            found(&v)
        )))
    }
}

impl<'de> Deserialize<'de> for RawVector {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Value::deserialize(d)?;
        if let Some(a) = number(&v) {
            return Ok(RawVector::Scalar(a));
        }
        numbers(&v).map(RawVector::Full).ok_or_else(|| {
            D::Error::custom(format!(
                "expected a number (the same for every channel) or a list of numbers (one per channel), got {}",
                found(&v)
            ))
        })
    }
}

/// The shapes of an edge, for messages.
const EDGE_SHAPES: &str =
    "an edge is `[from, to]` or `{ from = …, to = …, delay_s = … }` (delay_s optional)";

impl<'de> Deserialize<'de> for RawEdge {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Value::deserialize(d)?;
        let shown = v.to_string();
        let bad = |msg: String| D::Error::custom(format!("edge {shown}: {msg}"));
        let node = |x: &Value, what: &str| {
            x.as_integer().ok_or_else(|| {
                bad(format!(
                    "`{what}` must be a node number (an integer), got a {}",
                    x.type_str()
                ))
            })
        };
        match v {
            Value::Array(items) => match &items[..] {
                [a, b] => Ok(RawEdge::Pair([node(a, "from")?, node(b, "to")?])),
                _ => Err(bad(format!(
                    "{EDGE_SHAPES}; got a list of {} entries",
                    items.len()
                ))),
            },
            Value::Table(t) => {
                if let Some(k) = t
                    .keys()
                    .find(|k| !["from", "to", "delay_s"].contains(&k.as_str()))
                {
                    return Err(bad(format!("unknown key `{k}`; {EDGE_SHAPES}")));
                }
                let get = |k: &str| {
                    t.get(k)
                        .ok_or_else(|| bad(format!("missing `{k}`; {EDGE_SHAPES}")))
                };
                let delay_s = match t.get("delay_s") {
                    None => None,
                    Some(x) => Some(number(x).ok_or_else(|| {
                        bad(format!(
                            "`delay_s` must be a number of seconds, got a {}",
                            x.type_str()
                        ))
                    })?),
                };
                Ok(RawEdge::Table {
                    from: node(get("from")?, "from")?,
                    to: node(get("to")?, "to")?,
                    delay_s,
                })
            }
            other => Err(bad(format!("{EDGE_SHAPES}; got a {}", other.type_str()))),
        }
    }
}
