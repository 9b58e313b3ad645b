//! The controller catalog: the one list of controllers a scenario can name with
//! `[controller] kind`. The adaptive controller of the dissertation (the default) is tuned by
//! the keys of `[controller]` itself; every other controller reads its own table
//! `[controller.<kind>]`, validated by its entry alone.
//!
//! A new controller is its implementation of `lacs_sim::Controller` (one file in
//! `crates/sim/src/controllers/`), one file here that reads and validates its table, and one
//! [`ControllerEntry`] in [`CONTROLLERS`].

mod adaptive;
mod baseline;

use crate::ctx::Ctx;
use crate::error::ScenarioError;
use crate::scenario::ControllerKind;
use lacs_plants::Measurement;
use nalgebra::DMatrix;
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;
use toml::de::DeValue;

/// What a controller's reader is given: its own table (if the file has one) and what the
/// shared `[controller]` keys and the plant say.
pub(crate) struct ControllerInput<'a, 't> {
    /// The validation context.
    pub cx: &'a Ctx<'t>,
    /// The `kind` name.
    pub kind: &'static str,
    /// Span of the `kind` value (or of `[controller]`), for errors about the choice itself.
    pub kind_span: Range<usize>,
    /// `[controller.<kind>]`, as written.
    pub table: Option<Spanned<DeValue<'t>>>,
    /// How the plant is measured.
    pub measurement: &'a Measurement,
    /// A_m of `[controller]` (the reference model ṙ = A_m r).
    pub a_m: &'a DMatrix<f64>,
    /// Λ of the sliding variable (2.49), per channel.
    pub lambda: &'a [f64],
}

impl<'t> ControllerInput<'_, 't> {
    /// The controller's table deserialized into its type (unknown keys refused, values
    /// located); `None` when the file has no such table.
    pub(crate) fn typed<T: Deserialize<'t>>(&self) -> Result<Option<T>, ScenarioError> {
        self.table
            .clone()
            .map(|v| crate::document::typed_value(self.cx, v, &format!("controller.{}", self.kind)))
            .transpose()
    }
}

/// One controller of the catalog.
pub struct ControllerEntry {
    /// The `[controller] kind` name (and the name of its table).
    pub kind: &'static str,
    /// One line for the docs and the CLI.
    pub summary: &'static str,
    /// Reads and validates the controller's own table.
    pub(crate) read:
        for<'a, 't> fn(&ControllerInput<'a, 't>) -> Result<ControllerKind, ScenarioError>,
}

/// Every controller a scenario can name.
pub const CONTROLLERS: &[ControllerEntry] = &[
    ControllerEntry {
        kind: "adaptive",
        summary: "the filtered adaptive controller (2.72)-(2.75), tuned by the keys of [controller]",
        read: adaptive::read,
    },
    ControllerEntry {
        kind: "pd",
        summary: "PD on each measured channel, u = -K_p e - K_d e' ([controller.pd] kp, kd)",
        read: baseline::read_pd,
    },
    ControllerEntry {
        kind: "computed-torque",
        summary: "computed torque with the plant's own model ([controller.computed-torque] kp, kd; defaults from A_m and λ)",
        read: baseline::read_computed_torque,
    },
];

/// The entry of a kind name.
pub fn find(kind: &str) -> Option<&'static ControllerEntry> {
    CONTROLLERS.iter().find(|e| e.kind == kind)
}

/// Whether `[controller] <key>` names a controller's own table.
pub(crate) fn is_table(key: &str) -> bool {
    CONTROLLERS.iter().any(|e| e.kind == key)
}
