//! `kind = "pd"` and `kind = "computed-torque"`: the model-free and the model-based baselines
//! of the Chapter 2 comparisons, with their gains in `[controller.pd]` /
//! `[controller.computed-torque]` (`kp`, `kd`, per channel or one number). Computed torque's
//! gains default to the error poles of the adaptive design's reference system: with r = ė + λ e
//! (2.49) and ṙ = a r (a the diagonal of A_m), e obeys (s + λ)(s − a) e = 0, so K_d = λ − a,
//! K_p = −λ a; a rate channel (r = e_v) gets K_d = −a.

use super::ControllerInput;
use crate::error::ScenarioError;
use crate::scenario::ControllerKind;
use crate::schema::RawVector;
use lacs_plants::{Channel, Measurement};
use lacs_sim::{Baseline, BaselineKind};
use serde::Deserialize;
use toml::Spanned;

/// `[controller.pd]`, `[controller.computed-torque]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGains {
    kp: Option<Spanned<RawVector>>,
    kd: Option<Spanned<RawVector>>,
}

/// The channels of a robot plant, or the error that the baseline needs one.
fn channels<'a>(input: &'a ControllerInput) -> Result<&'a [Channel], ScenarioError> {
    match input.measurement {
        Measurement::Lagrangian { channels } => Ok(channels),
        Measurement::Direct { .. } => Err(input.cx.err(
            input.kind_span.clone(),
            "controller.kind",
            format!("the `{}` baseline applies to robot plants only", input.kind),
        )),
    }
}

/// A gain vector per channel (finite, ≥ 0).
fn gains(
    input: &ControllerInput,
    v: &Option<Spanned<RawVector>>,
    name: &str,
    n: usize,
) -> Result<Option<Vec<f64>>, ScenarioError> {
    let Some(v) = v else { return Ok(None) };
    let key = format!("controller.{}.{name}", input.kind);
    let vals = input.cx.per_channel(v, &key, n)?;
    if let Some(bad) = vals.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
        return Err(input.cx.err(
            v.span(),
            &key,
            format!("entries must be finite and ≥ 0, got {bad}"),
        ));
    }
    Ok(Some(vals))
}

pub(super) fn read_pd(input: &ControllerInput) -> Result<ControllerKind, ScenarioError> {
    let ch = channels(input)?;
    let raw: RawGains = input.typed()?.unwrap_or_default();
    let n = ch.len();
    match (
        gains(input, &raw.kp, "kp", n)?,
        gains(input, &raw.kd, "kd", n)?,
    ) {
        (Some(kp), Some(kd)) => Ok(ControllerKind::Baseline(Baseline {
            kind: BaselineKind::Pd,
            kp,
            kd,
        })),
        (kp, _) => {
            let missing = if kp.is_none() { "kp" } else { "kd" };
            let span = input
                .table
                .as_ref()
                .map_or(input.kind_span.clone(), |t| t.span());
            Err(input.cx.err(
                span,
                &format!("controller.pd.{missing}"),
                "the PD baseline needs `[controller.pd]` with `kp` and `kd` (N m/rad and N m s/rad per channel)",
            ))
        }
    }
}

pub(super) fn read_computed_torque(
    input: &ControllerInput,
) -> Result<ControllerKind, ScenarioError> {
    let ch = channels(input)?;
    let raw: RawGains = input.typed()?.unwrap_or_default();
    let n = ch.len();
    let a: Vec<f64> = (0..n).map(|i| input.a_m[(i, i)]).collect();
    let rate = |i: usize| matches!(ch[i], Channel::Rate { .. });
    let kp = gains(input, &raw.kp, "kp", n)?.unwrap_or_else(|| {
        (0..n)
            .map(|i| {
                if rate(i) {
                    0.0
                } else {
                    -input.lambda[i] * a[i]
                }
            })
            .collect()
    });
    let kd = gains(input, &raw.kd, "kd", n)?.unwrap_or_else(|| {
        (0..n)
            .map(|i| {
                if rate(i) {
                    -a[i]
                } else {
                    input.lambda[i] - a[i]
                }
            })
            .collect()
    });
    Ok(ControllerKind::Baseline(Baseline {
        kind: BaselineKind::ComputedTorque,
        kp,
        kd,
    }))
}
