//! Pieces several catalog entries share: gravity, forcings written as sums of sinusoids, and
//! the final check that a validated model builds.

use super::params::{Param, ParamValue};
use super::{PlantInput, PlantModel, PlantSpec};
use crate::ctx::Ctx;
use crate::error::ScenarioError;
use lacs_multibody::{Sine, TimeFunction};
use serde::Deserialize;
use toml::Spanned;

/// One term a sin(ω t + φ) of a forcing: `{ amplitude = 3e7, freq_rad_s = 0.5, phase_rad = 0 }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSine {
    amplitude: Spanned<f64>,
    freq_rad_s: Spanned<f64>,
    phase_rad: Option<Spanned<f64>>,
}

/// A forcing given as a list of sine terms; the default when absent.
pub(crate) fn sines(
    cx: &Ctx,
    raw: &Option<Spanned<Vec<Spanned<RawSine>>>>,
    key: &str,
    default: &TimeFunction,
) -> Result<TimeFunction, ScenarioError> {
    let Some(terms) = raw else {
        return Ok(default.clone());
    };
    let terms = terms
        .get_ref()
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let t = t.get_ref();
            let k = |f: &str| format!("{key}[{i}].{f}");
            Ok(Sine {
                amplitude: cx.finite(&t.amplitude, &k("amplitude"))?,
                omega_rad_s: cx.non_negative(&t.freq_rad_s, &k("freq_rad_s"))?,
                phase_rad: cx.opt(&t.phase_rad, &k("phase_rad"), 0.0, Ctx::finite)?,
            })
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    Ok(TimeFunction::sines(0.0, terms))
}

/// A forcing as a parameter value (a constant c is the term c sin(0 t + π/2)).
pub(crate) fn sines_value(f: &TimeFunction) -> ParamValue {
    match f {
        TimeFunction::Constant(c) if *c == 0.0 => ParamValue::Sines(Vec::new()),
        TimeFunction::Constant(c) => {
            ParamValue::Sines(vec![[*c, 0.0, std::f64::consts::FRAC_PI_2]])
        }
        TimeFunction::Sines { terms, .. } => ParamValue::Sines(
            terms
                .iter()
                .map(|t| [t.amplitude, t.omega_rad_s, t.phase_rad])
                .collect(),
        ),
        TimeFunction::Custom(_) => ParamValue::Text("custom".into()),
    }
}

/// A link's radius (its links are homogeneous solid cylinders): the given value, else the
/// default radius `r0` of the default length `l0`, scaled to a changed length `l` in the
/// paper's proportion L/5.
pub(crate) fn link_radius(
    cx: &Ctx,
    raw: &Option<Spanned<f64>>,
    key: &str,
    (l, l0, r0): (f64, f64, f64),
) -> Result<f64, ScenarioError> {
    let default = if l == l0 { r0 } else { l / 5.0 };
    cx.opt(raw, key, default, Ctx::non_negative)
}

/// Gravity `g` over the default 9.81 m/s².
pub(crate) fn gravity(cx: &Ctx, raw: &Option<Spanned<f64>>) -> Result<f64, ScenarioError> {
    cx.opt(raw, "plant.g", 9.81, Ctx::non_negative)
}

/// The `g` parameter.
pub(crate) fn gravity_param(g: f64) -> Param {
    Param::number("g", g, "m/s²", "gravity along −w3")
}

/// The plant spec of a validated model, once it is known to build (what the plant itself
/// refuses is blamed on the owned keys).
pub(crate) fn checked(
    input: &PlantInput,
    model: impl PlantModel + 'static,
) -> Result<PlantSpec, ScenarioError> {
    if let Err(e) = model.build() {
        let span = if input.table.get_ref().is_empty() {
            input.model_span.clone()
        } else {
            input.table.span()
        };
        return Err(input.cx.err(span, "plant", e.to_string()));
    }
    Ok(PlantSpec::new(input.model, model))
}
