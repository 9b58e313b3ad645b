//! `kind = "adaptive"`: the dissertation's controller, (2.72)–(2.75) and (4.69)–(4.72). Its
//! tuning is `[controller]` itself (read by `crate::sections::controller`), so it has no table
//! of its own.

use super::ControllerInput;
use crate::error::ScenarioError;
use crate::scenario::ControllerKind;

pub(super) fn read(input: &ControllerInput) -> Result<ControllerKind, ScenarioError> {
    if let Some(t) = &input.table {
        return Err(input.cx.err(
            t.span(),
            "controller.adaptive",
            "the adaptive controller is tuned by the keys of `[controller]` itself",
        ));
    }
    Ok(ControllerKind::Adaptive)
}
