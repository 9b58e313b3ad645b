//! One validator per TOML section, shared by every file kind: each takes the section as
//! written ([`crate::schema`]) and the [`Kind`] of file it is in, refuses the keys that do not
//! apply to that kind, and returns the validated values with located errors.

pub(crate) mod controller;
pub(crate) mod delay;
pub(crate) mod reference;
pub(crate) mod simulation;

use crate::Kind;
use crate::ctx::Ctx;
use crate::error::ScenarioError;
use std::ops::Range;

/// Refuses the first key of `keys` (its span, if the file gives it, and its dotted name) that a
/// file of `kind` does not take.
pub(crate) fn refuse(
    cx: &Ctx,
    kind: Kind,
    keys: &[(Option<Range<usize>>, &str)],
) -> Result<(), ScenarioError> {
    match keys.iter().find(|(span, _)| span.is_some()) {
        Some((Some(span), key)) => Err(cx.err(
            span.clone(),
            key,
            format!("does not apply to {} files", kind.name()),
        )),
        _ => Ok(()),
    }
}
