//! The study behind `lacs analyze pade-bound` — ε_l (Sec 4.5) beside ε_us (4.59) over a list of
//! bandwidths, and the critical bandwidth at ε = 0 (4.53) — and its JSON document: one builder
//! for every front end (the command line prints it with `--json`, the Python package returns
//! it).

use crate::pade_bound::{
    Bracket, DelayModel, EpsLRow, Example, PadeBound, PadeBoundError, Result, RhoChoice,
    SearchOptions, example,
};
use lacs_lti::L1Options;
use serde_json::{Value, json};

/// Largest Padé order accepted.
pub const MAX_ORDER: usize = 20;

/// Settings of a Padé-bound study.
#[derive(Clone, Debug, PartialEq)]
pub struct PadeBoundSettings {
    /// `ch4-unbounded` ((4.104)–(4.105), Sec 4.5.1) or `ch4-finite` ((4.106), Sec 4.5.2).
    pub example: String,
    /// Filter bandwidths k (rad/s); empty: 5, 10, …, 110.
    pub k: Vec<f64>,
    /// ρ_ref; `None`: the example's (1000 for ch4-unbounded, the maximiser of
    /// h_l(ρ) − h(0, ρ) at each k for ch4-finite).
    pub rho: Option<f64>,
    /// Order n of the (n, n) Padé approximant of e^{−εs}.
    pub order: usize,
    /// The exact delay (impulse responses of the delay equations) instead of the Padé model.
    pub exact: bool,
    /// Relative gap of the certified L1 bounds.
    pub l1_tol: f64,
}

impl Default for PadeBoundSettings {
    fn default() -> Self {
        Self {
            example: "ch4-unbounded".into(),
            k: Vec::new(),
            rho: None,
            order: 4,
            exact: false,
            l1_tol: 1e-3,
        }
    }
}

/// A Padé-bound study: the example, the bound evaluator, the critical bandwidth at ε = 0 and
/// one row per bandwidth.
#[derive(Clone, Debug)]
pub struct PadeBoundStudy {
    /// The example of Sec 4.5.
    pub example: Example,
    /// The bound evaluator (gives ρ_ic).
    pub bound: PadeBound,
    /// How ρ_ref was chosen.
    pub choice: RhoChoice,
    /// Padé order used (also reported with the exact delay).
    pub order: usize,
    /// True for the exact delay.
    pub exact: bool,
    /// The smallest bandwidth for which (4.103) holds at ε = 0: safe, estimate, optimistic.
    pub critical_k: [Option<f64>; 3],
    /// ε_l, ε_us and the terms at ε = 0 per bandwidth.
    pub rows: Vec<EpsLRow>,
    /// The same analysis under the other reading of `ρ_ic b_ic`, the peak of the free response
    /// from the example's r0 ([`crate::pade_bound::IcReading::Peak`]).
    pub peak: PadeBound,
    /// `rows` under the peak reading (same bandwidths and ρ choice).
    pub peak_rows: Vec<EpsLRow>,
    /// The maximiser of h_l(ρ) − h(0, ρ) per bandwidth under both readings: (L1, peak).
    pub best_rho: Vec<(f64, f64)>,
}

/// Runs the Padé-bound study of `settings`.
///
/// # Errors
/// [`PadeBoundError::UnknownExample`]; [`PadeBoundError::InvalidParameter`] for an order
/// outside 1..=20, an L1 tolerance outside (0, 0.1), a non-positive bandwidth or ρ; the LTI
/// numerics' errors.
pub fn pade_bound_study(settings: &PadeBoundSettings) -> Result<PadeBoundStudy> {
    let ex = example(&settings.example)?;
    let invalid = |m: String| Err(PadeBoundError::InvalidParameter(m));
    if settings.order == 0 || settings.order > MAX_ORDER {
        return invalid(format!(
            "order {} must be between 1 and {MAX_ORDER}",
            settings.order
        ));
    }
    if !(settings.l1_tol > 0.0 && settings.l1_tol < 0.1) {
        return invalid(format!(
            "L1 tolerance {} must be in (0, 0.1)",
            settings.l1_tol
        ));
    }
    let ks: Vec<f64> = if settings.k.is_empty() {
        (1..=22).map(|i| 5.0 * i as f64).collect()
    } else {
        settings.k.clone()
    };
    if let Some(k) = ks.iter().find(|k| !(k.is_finite() && **k > 0.0)) {
        return invalid(format!("bandwidth k = {k} must be positive"));
    }
    let choice = match settings.rho.or(ex.rho) {
        Some(r) if r.is_finite() && r > 0.0 => RhoChoice::Fixed(r),
        Some(r) => return invalid(format!("ρ_ref = {r} must be positive")),
        None => RhoChoice::MaximiseGap,
    };
    let model = if settings.exact {
        DelayModel::Exact
    } else {
        DelayModel::Pade(settings.order)
    };
    let bound = PadeBound::new(
        ex.system.clone(),
        ex.spec,
        model,
        L1Options {
            rel_tol: settings.l1_tol,
            ..L1Options::default()
        },
    )?;
    let critical_k = bound.critical_k(choice, 0.01, 1e4, 1e-5)?;
    let rows = bound.table(&ks, choice, &SearchOptions::default())?;
    let peak = bound.with_free_response_peak(&ex.r0)?;
    let peak_rows = peak.table(&ks, choice, &SearchOptions::default())?;
    let best_rho = ks
        .iter()
        .map(|&k| {
            Ok((
                bound.rho_for(k, RhoChoice::MaximiseGap)?,
                peak.rho_for(k, RhoChoice::MaximiseGap)?,
            ))
        })
        .collect::<Result<_>>()?;
    Ok(PadeBoundStudy {
        example: ex,
        bound,
        choice,
        order: settings.order,
        exact: settings.exact,
        critical_k,
        rows,
        peak,
        peak_rows,
        best_rho,
    })
}

fn finite(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

fn scaled(b: &Bracket, by: f64) -> Bracket {
    Bracket {
        lower: b.lower * by,
        estimate: b.estimate * by,
        upper: b.upper * by,
    }
}

fn bracket_json(b: &Bracket) -> Value {
    json!({"lower": finite(b.lower), "estimate": finite(b.estimate), "upper": finite(b.upper)})
}

impl PadeBoundStudy {
    /// The document of `lacs analyze pade-bound --json`: the example's constants, `rho_ic`,
    /// `critical_k` (safe, `_estimate`, `_optimistic`) and `eps_l`, one entry per bandwidth
    /// (`k`, `rho`, `eps_l` in three readings, `eps_us` (4.59), the terms `f0`, `rho_d0`,
    /// `h0` at ε = 0 and `h_l` as lower/estimate/upper brackets; infinite bounds are `null`).
    /// Both readings of the initial-condition term: `rho_ic` is the L1 norm (4.50),
    /// `free_response_peak` the peak of `e^{A_m t} r0` (2.65); each row carries `best_rho`
    /// (`l1`, `peak`: the maximiser of h_l(ρ) − h(0, ρ)) and the peak reading's `rho_peak`,
    /// `eps_l_peak` (`_estimate`, `_optimistic`), and the top-level `best_rho` is the first
    /// row's, with its `k`.
    pub fn report(&self) -> Value {
        let ex = &self.example;
        json!({
            "example": ex.id,
            "delay_model": if self.exact { json!("exact") } else { json!(format!("pade-{}", self.order)) },
            "order": self.order,
            "rho_ref": match self.choice {
                RhoChoice::Fixed(r) => json!(r),
                RhoChoice::MaximiseGap => json!("max-gap"),
            },
            "b_d": ex.spec.b_d,
            "b_ic": ex.spec.b_ic,
            "z": ex.spec.z,
            "d_eta": ex.spec.d_eta,
            "rho_ic": bracket_json(&self.bound.rho_ic()),
            "r0": ex.r0,
            "free_response_peak": bracket_json(&scaled(&self.peak.rho_ic(), ex.spec.b_ic)),
            "best_rho": self.best_rho.first().zip(self.rows.first()).map(|(b, r)| json!({
                "k": r.k, "l1": b.0, "peak": b.1,
            })),
            "critical_k": self.critical_k[0],
            "critical_k_estimate": self.critical_k[1],
            "critical_k_optimistic": self.critical_k[2],
            "eps_l": self.rows.iter().zip(&self.peak_rows).zip(&self.best_rho).map(|((r, p), b)| json!({
                "k": r.k,
                "best_rho": {"l1": b.0, "peak": b.1},
                "rho_peak": p.rho,
                "eps_l_peak": p.eps_l.safe,
                "eps_l_peak_estimate": p.eps_l.estimate,
                "eps_l_peak_optimistic": p.eps_l.optimistic,
                "rho": r.rho,
                "eps_l": r.eps_l.safe,
                "eps_l_estimate": r.eps_l.estimate,
                "eps_l_optimistic": r.eps_l.optimistic,
                "eps_us": r.eps_us,
                "f0": bracket_json(&r.at_zero.f),
                "rho_d0": bracket_json(&r.at_zero.rho_d),
                "h0": bracket_json(&r.at_zero.h),
                "h_l": bracket_json(&r.h_l),
            })).collect::<Vec<_>>(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_bad_settings_by_name() {
        for (s, what) in [
            (
                PadeBoundSettings {
                    order: 0,
                    ..Default::default()
                },
                "order",
            ),
            (
                PadeBoundSettings {
                    k: vec![-3.0],
                    ..Default::default()
                },
                "bandwidth",
            ),
            (
                PadeBoundSettings {
                    rho: Some(0.0),
                    ..Default::default()
                },
                "ρ_ref",
            ),
        ] {
            let e = pade_bound_study(&s).unwrap_err().to_string();
            assert!(e.contains(what), "{e}");
        }
    }

    #[test]
    fn report_has_one_row_per_bandwidth_with_eps_l_below_eps_us() {
        let study = pade_bound_study(&PadeBoundSettings {
            k: vec![20.0, 60.0],
            order: 2,
            ..Default::default()
        })
        .unwrap();
        let doc = study.report();
        let rows = doc["eps_l"].as_array().unwrap();
        assert_eq!(rows.len(), 2);
        for r in rows {
            if let Some(e) = r["eps_l"].as_f64() {
                assert!(e <= r["eps_us"].as_f64().unwrap());
            }
        }
        assert_eq!(doc["delay_model"], json!("pade-2"));
    }
}
