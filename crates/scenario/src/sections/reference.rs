//! `[reference]`: the desired output, a constant (`values`) or one signal per channel
//! (`channels`); network files take `constant`, `sine` and `cosine` channels, one per joint.

use super::refuse;
use crate::Kind;
use crate::ctx::Ctx;
use crate::error::ScenarioError;
use crate::schema::{RawReference, RawSignal};
use lacs_network::reference::{Trajectory, Wave};
use lacs_sim::{Reference, Signal};
use toml::Spanned;

/// The reference of a single-robot file with `p_out` outputs.
pub(crate) fn robot(
    cx: &Ctx,
    raw: &Spanned<RawReference>,
    p_out: usize,
) -> Result<Reference, ScenarioError> {
    let rr = raw.get_ref();
    let reference = match (&rr.values, &rr.channels) {
        (Some(v), None) => Reference::constant(&cx.vector(v, "reference.values", p_out)?),
        (None, Some(ch)) => {
            if ch.get_ref().len() != p_out {
                return Err(cx.err(
                    ch.span(),
                    "reference.channels",
                    format!(
                        "must have {p_out} channels (one per output), got {}",
                        ch.get_ref().len()
                    ),
                ));
            }
            let channels = ch
                .get_ref()
                .iter()
                .enumerate()
                .map(|(i, s)| signal(cx, s, i))
                .collect::<Result<Vec<_>, _>>()?;
            Reference { channels }
        }
        _ => {
            return Err(cx.err(
                raw.span(),
                "reference",
                "give exactly one of `values` (a constant) or `channels` (one signal per output)",
            ));
        }
    };

    Ok(match &rr.alpha {
        Some(a) => reference.scaled(cx.finite(a, "reference.alpha")?),
        None => reference,
    })
}

/// The reference of a network file with `n` joints per robot; `None` when the file has none.
pub(crate) fn network(
    cx: &Ctx,
    raw: Option<&Spanned<RawReference>>,
    n: usize,
) -> Result<Option<Trajectory>, ScenarioError> {
    let Some(raw) = raw else { return Ok(None) };
    let rr = raw.get_ref();
    refuse(
        cx,
        Kind::Network,
        &[(rr.alpha.as_ref().map(Spanned::span), "reference.alpha")],
    )?;
    match (&rr.values, &rr.channels) {
        (None, None) => Ok(None),
        (Some(v), None) => Ok(Some(Trajectory::constant(&cx.vector(
            v,
            "reference.values",
            n,
        )?))),
        (None, Some(ch)) => {
            if ch.get_ref().len() != n {
                return Err(cx.err(
                    ch.span(),
                    "reference.channels",
                    format!(
                        "must have {n} channels (one per joint), got {}",
                        ch.get_ref().len()
                    ),
                ));
            }
            let mut joints = Vec::with_capacity(n);
            for (i, s) in ch.get_ref().iter().enumerate() {
                joints.push(match signal(cx, s, i)? {
                    Signal::Constant(v) => Wave::constant(v),
                    Signal::Sine {
                        amplitude,
                        freq,
                        phase,
                        offset,
                    } => Wave {
                        offset,
                        amplitude,
                        freq_rad_s: freq,
                        phase,
                    },
                    _ => {
                        return Err(cx.err(
                            s.get_ref().kind.span(),
                            &format!("reference.channels[{i}].kind"),
                            "network files take `constant`, `sine` or `cosine` channels",
                        ));
                    }
                });
            }
            Ok(Some(Trajectory { joints }))
        }
        (Some(_), Some(c)) => Err(cx.err(
            c.span(),
            "reference.channels",
            "give either `values` or `channels`, not both",
        )),
    }
}

fn signal(cx: &Ctx, s: &Spanned<RawSignal>, i: usize) -> Result<Signal, ScenarioError> {
    let r = s.get_ref();
    let key = |k: &str| format!("reference.channels[{i}].{k}");
    let need = |v: &Option<Spanned<f64>>, k: &str| -> Result<f64, ScenarioError> {
        match v {
            Some(v) => cx.finite(v, &key(k)),
            None => Err(cx.err(
                s.span(),
                &key(k),
                format!("`{}` signals need `{k}`", r.kind.get_ref()),
            )),
        }
    };
    let or0 = |v: &Option<Spanned<f64>>, k: &str| -> Result<f64, ScenarioError> {
        v.as_ref().map_or(Ok(0.0), |v| cx.finite(v, &key(k)))
    };
    let allowed: &[&str] = match r.kind.get_ref().as_str() {
        "constant" => &["value"],
        "sine" | "cosine" => &["amplitude", "freq_rad_s", "phase_rad", "offset"],
        "growing-sine" => &["amplitude", "rate_1_s", "freq_rad_s"],
        "ramp" => &["slope", "offset"],
        "sum" => &["terms"],
        other => {
            return Err(cx.err(
                r.kind.span(),
                &key("kind"),
                format!("unknown signal kind `{other}`; known: constant, sine, cosine, growing-sine, ramp, sum"),
            ));
        }
    };
    for (name, present) in [
        ("value", r.value.is_some()),
        ("amplitude", r.amplitude.is_some()),
        ("freq_rad_s", r.freq_rad_s.is_some()),
        ("phase_rad", r.phase_rad.is_some()),
        ("offset", r.offset.is_some()),
        ("rate_1_s", r.rate_1_s.is_some()),
        ("slope", r.slope.is_some()),
        ("terms", r.terms.is_some()),
    ] {
        if present && !allowed.contains(&name) {
            return Err(cx.err(
                s.span(),
                &key(name),
                format!(
                    "`{}` signals take only {}",
                    r.kind.get_ref(),
                    allowed.join(", ")
                ),
            ));
        }
    }
    Ok(match r.kind.get_ref().as_str() {
        "constant" => Signal::Constant(need(&r.value, "value")?),
        "sine" | "cosine" => {
            let shift = if r.kind.get_ref() == "cosine" {
                std::f64::consts::FRAC_PI_2
            } else {
                0.0
            };
            Signal::Sine {
                amplitude: need(&r.amplitude, "amplitude")?,
                freq: need(&r.freq_rad_s, "freq_rad_s")?,
                phase: or0(&r.phase_rad, "phase_rad")? + shift,
                offset: or0(&r.offset, "offset")?,
            }
        }
        "sum" => match &r.terms {
            Some(terms) if !terms.is_empty() => Signal::Sum(
                terms
                    .iter()
                    .map(|t| signal(cx, t, i))
                    .collect::<Result<Vec<_>, _>>()?,
            ),
            _ => {
                return Err(cx.err(
                    s.span(),
                    &key("terms"),
                    "`sum` signals need a non-empty `terms` array",
                ));
            }
        },
        "growing-sine" => Signal::GrowingSine {
            amplitude: need(&r.amplitude, "amplitude")?,
            rate: need(&r.rate_1_s, "rate_1_s")?,
            freq: need(&r.freq_rad_s, "freq_rad_s")?,
        },
        _ => Signal::Ramp {
            slope: need(&r.slope, "slope")?,
            offset: or0(&r.offset, "offset")?,
        },
    })
}
