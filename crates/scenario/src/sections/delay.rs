//! `[delay]`: the input and predictor delays of one robot, or the communication delay of a
//! network (constant T, or T + a sin(ωt)); each kind refuses the other's keys.

use super::refuse;
use crate::Kind;
use crate::ctx::Ctx;
use crate::error::ScenarioError;
use crate::schema::RawDelay;
use lacs_network::links::{LinkDelay, PreHistory};
use toml::Spanned;

/// The input delay ε and the predictor delay (s) of a single-robot file.
pub(crate) fn robot(
    cx: &Ctx,
    raw: Option<&Spanned<RawDelay>>,
) -> Result<(f64, f64), ScenarioError> {
    let Some(d) = raw.map(Spanned::get_ref) else {
        return Ok((0.0, 0.0));
    };
    refuse(
        cx,
        Kind::Robot,
        &[
            (
                d.communication_s.as_ref().map(Spanned::span),
                "delay.communication_s",
            ),
            (
                d.amplitude_s.as_ref().map(Spanned::span),
                "delay.amplitude_s",
            ),
            (d.freq_rad_s.as_ref().map(Spanned::span), "delay.freq_rad_s"),
            (
                d.pre_history.as_ref().map(Spanned::span),
                "delay.pre_history",
            ),
        ],
    )?;
    Ok((
        cx.opt(&d.input_s, "delay.input_s", 0.0, Ctx::non_negative)?,
        cx.opt(&d.predictor_s, "delay.predictor_s", 0.0, Ctx::non_negative)?,
    ))
}

/// What a network's delayed links deliver before t = 0 (`delay.pre_history`, default
/// `initial`).
pub(crate) fn pre_history(
    cx: &Ctx,
    raw: Option<&Spanned<RawDelay>>,
) -> Result<PreHistory, ScenarioError> {
    let Some(p) = raw.and_then(|d| d.get_ref().pre_history.as_ref()) else {
        return Ok(PreHistory::Initial);
    };
    PreHistory::parse(p.get_ref()).ok_or_else(|| {
        cx.err(
            p.span(),
            "delay.pre_history",
            format!(
                "unknown pre-history `{}`: expected `initial` or `zero`",
                p.get_ref()
            ),
        )
    })
}

/// The delay of every network edge without its own.
pub(crate) fn network(
    cx: &Ctx,
    raw: Option<&Spanned<RawDelay>>,
) -> Result<LinkDelay, ScenarioError> {
    let Some(d) = raw.map(Spanned::get_ref) else {
        return Ok(LinkDelay::Constant(0.0));
    };
    refuse(
        cx,
        Kind::Network,
        &[
            (d.input_s.as_ref().map(Spanned::span), "delay.input_s"),
            (
                d.predictor_s.as_ref().map(Spanned::span),
                "delay.predictor_s",
            ),
        ],
    )?;
    let t = cx.opt(
        &d.communication_s,
        "delay.communication_s",
        0.0,
        Ctx::non_negative,
    )?;
    let Some(a) = &d.amplitude_s else {
        return Ok(LinkDelay::Constant(t));
    };
    let amp = *a.get_ref();
    if !(amp.is_finite() && amp.abs() <= t) {
        return Err(cx.err(
            a.span(),
            "delay.amplitude_s",
            format!(
                "|a| = {} s must not exceed T = {t} s, or T(t) turns negative",
                amp.abs()
            ),
        ));
    }
    let freq = match &d.freq_rad_s {
        Some(f) => cx.finite(f, "delay.freq_rad_s")?,
        None => {
            return Err(cx.err(
                a.span(),
                "delay.freq_rad_s",
                "a time-varying delay needs `freq_rad_s`",
            ));
        }
    };
    Ok(LinkDelay::Sinusoidal {
        mean_s: t,
        amplitude_s: amp,
        freq_rad_s: freq,
    })
}
