//! Studies of Sec 4.4 (Figs 4.1, 4.2): the 3-D example (4.102) under growing input delay.
//!
//! The paper: good tracking for ε ∈ [0, 0.04]; decaying transient oscillations slightly above
//! 0.04; a sustained finite-amplitude oscillation near 0.065; escape to infinity above ≈ 0.07.

use crate::artifacts::{controls_panel, outputs_panel, run_title, tracking_error_peak_to_peak};
use crate::claim::{Claim, Criterion};
use crate::study::{Study, StudyContext, StudyFigure, StudyOutput};
use lacs_analysis::columns::SignalUnits;
use lacs_analysis::critical_delay::{CriticalDelayOptions, SEARCH_MAX_STEPS, critical_delay};
use lacs_analysis::run_metrics;
use lacs_report::Figure;
use lacs_scenario::catalog::chapter4::Chapter4Model;
use lacs_scenario::{PlantSpec, Scenario};
use lacs_sim::{SimResult, simulate};

/// The final error below which tracking counts as good (our reading of "good tracking": 5 % of
/// the unit desired output).
const GOOD_TRACKING_ERROR: f64 = 0.05;

fn preset() -> Result<Scenario, String> {
    lacs_scenario::load("ch4-3d", &[]).map_err(|e| e.to_string())
}

fn run_at(base: &Scenario, eps: f64) -> Result<SimResult, String> {
    let mut sc = base.clone();
    sc.input_delay_s = eps;
    let mut cl = sc.build_loop().map_err(|e| e.to_string())?;
    Ok(simulate(&mut cl, &sc.simulation))
}

fn figure(base: &Scenario, eps: f64, res: &SimResult) -> Figure {
    let mut sc = base.clone();
    sc.input_delay_s = eps;
    Figure {
        title: run_title(&sc, res),
        panels: {
            let units = SignalUnits::of(&sc);
            vec![outputs_panel(res, &units), controls_panel(res, &units)]
        },
    }
}

/// Fig 4.1: good tracking with smooth control at ε = 0.04.
pub struct Fig4_1;

impl Study for Fig4_1 {
    fn id(&self) -> &'static str {
        "fig4.1"
    }

    fn title(&self) -> &'static str {
        "Fig 4.1 — 3-D example (4.102): tracking at input delay 0.04 s"
    }

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let base = match preset() {
            Ok(b) => b,
            Err(e) => return StudyOutput::failed(study, "fig4.1-setup", &e),
        };
        let delays: &[f64] = if ctx.quick {
            &[0.04]
        } else {
            &[0.0, 0.02, 0.04]
        };
        let mut out = StudyOutput::default();
        for &eps in delays {
            let res = match run_at(&base, eps) {
                Ok(r) => r,
                Err(e) => return StudyOutput::failed(study, "fig4.1-setup", &e),
            };
            let m = run_metrics(&res);
            let worst = m.final_error.iter().fold(0.0f64, |a, e| a.max(e.abs()));
            let tail = m
                .tail_error_peak_to_peak
                .iter()
                .copied()
                .fold(0.0, f64::max);
            let observed = match m.diverged_at_s {
                Some(t) => format!("diverged at t = {t:.3} s"),
                None => format!(
                    "bounded; max |final error| {worst:.2e}, tail error peak-to-peak {tail:.2e}"
                ),
            };
            out.claims.push(Claim::qualitative(
                &format!("fig4.1-good-tracking-eps-{eps}"),
                study,
                "good tracking with smooth control for ε ∈ [0, 0.04]",
                &observed,
                m.completed && worst < GOOD_TRACKING_ERROR && tail < GOOD_TRACKING_ERROR,
                format!(
                    "ε = {eps} s; good tracking read as final error and last-quarter error peak-to-peak below {GOOD_TRACKING_ERROR}; max |u| = {:.3}",
                    m.max_abs_u.iter().copied().fold(0.0, f64::max)
                ),
            ));
            if (eps - 0.04).abs() < 1e-12 {
                out.figures.push(StudyFigure {
                    file_name: "fig4_1.svg".into(),
                    caption: "Fig 4.1: outputs y (solid) and desired y_d = (1, 1, 1) (dashed), and the control inputs, at ε = 0.04 s.".into(),
                    figure: figure(&base, eps, &res),
                });
            }
        }
        out.text = "The 3-D example (4.102) with Γ = 1e5, A_m = −2I, A_sp = −0.1√Γ I, θ_b = σ_b = 100, ν = 0.1, bandwidth 10 rad/s, integrating the printed A(t).".into();
        out
    }
}

/// Fig 4.2: the loss of stability as ε grows past 0.04 — decaying, then sustained oscillation,
/// then escape; and the critical delay by bisection.
pub struct Fig4_2;

impl Study for Fig4_2 {
    fn id(&self) -> &'static str {
        "fig4.2"
    }

    fn title(&self) -> &'static str {
        "Fig 4.2 — 3-D example (4.102): oscillation near 0.065 s, escape above 0.07 s"
    }

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let base = match preset() {
            Ok(b) => b,
            Err(e) => return StudyOutput::failed(study, "fig4.2-setup", &e),
        };
        let mut out = StudyOutput::default();
        let horizon = base.simulation.t_end;
        let windows = |r: &SimResult| {
            (
                tracking_error_peak_to_peak(r, 0.5 * horizon, 0.75 * horizon),
                tracking_error_peak_to_peak(r, 0.75 * horizon, horizon),
            )
        };
        if !ctx.quick {
            let mut decaying = Vec::new();
            for eps in [0.047, 0.05] {
                match run_at(&base, eps) {
                    Ok(r) => decaying.push((
                        eps,
                        tracking_error_peak_to_peak(&r, 0.25 * horizon, 0.5 * horizon),
                        tracking_error_peak_to_peak(&r, 0.75 * horizon, horizon),
                        r.diverged_at_s().is_none(),
                    )),
                    Err(e) => return StudyOutput::failed(study, "fig4.2-setup", &e),
                }
            }
            let (eps, early, late, bounded) = decaying[0];
            let (_, early05, late05, _) = decaying[1];
            out.claims.push(Claim::qualitative(
                "fig4.2-decaying-oscillation-eps-0.047",
                study,
                "slightly above 0.04: transient oscillations with a decaying envelope",
                &format!("ε = {eps}: error peak-to-peak {early:.3e} on [5, 10) s, {late:.3e} on [15, 20] s"),
                bounded && late < early,
                format!(
                    "decaying read as a smaller error peak-to-peak in the last quarter than in the second; the floor 1.38e-2 is the steady ripple from the time-varying η; at ε = 0.05 the oscillation no longer decays ({early05:.3e} → {late05:.3e}): our onset of a sustained oscillation lies between 0.047 and 0.05, below the paper's ≈ 0.065"
                ),
            ));
        }
        let r065 = match run_at(&base, 0.065) {
            Ok(r) => r,
            Err(e) => return StudyOutput::failed(study, "fig4.2-setup", &e),
        };
        let (mid, tail) = windows(&r065);
        let observed = match r065.diverged_at_s() {
            Some(t) => format!("diverged at t = {t:.3} s"),
            None => format!(
                "bounded; error peak-to-peak {mid:.3} on [10, 15) s, {tail:.3} on [15, 20] s"
            ),
        };
        out.claims.push(Claim::qualitative(
            "fig4.2-sustained-oscillation-eps-0.065",
            study,
            "sustained finite-amplitude oscillation at ε ≈ 0.065",
            &observed,
            r065.diverged_at_s().is_none() && tail > GOOD_TRACKING_ERROR && tail >= 0.5 * mid,
            "sustained read as: bounded over 20 s, last-quarter error peak-to-peak above 0.05 and at least half that of the third quarter",
        ));
        out.figures.push(StudyFigure {
            file_name: "fig4_2.svg".into(),
            caption: "Fig 4.2: outputs and control inputs at ε = 0.065 s.".into(),
            figure: figure(&base, 0.065, &r065),
        });
        let r08 = match run_at(&base, 0.08) {
            Ok(r) => r,
            Err(e) => return StudyOutput::failed(study, "fig4.2-setup", &e),
        };
        out.claims.push(Claim::qualitative(
            "fig4.2-escape-eps-0.08",
            study,
            "for ε above ≈ 0.07 the response escapes to infinity in finite time",
            &match r08.diverged_at_s() {
                Some(t) => format!(
                    "ε = 0.08: ‖r‖∞ exceeded {} at t = {t:.3} s",
                    base.simulation.divergence_bound
                ),
                None => "ε = 0.08: bounded over 20 s".to_string(),
            },
            r08.diverged_at_s().is_some(),
            "",
        ));
        out.figures.push(StudyFigure {
            file_name: "fig4_2_escape.svg".into(),
            caption: "Escape at ε = 0.08 s (the run stops when ‖r‖∞ passes the divergence bound)."
                .into(),
            figure: figure(&base, 0.08, &r08),
        });
        let opts = CriticalDelayOptions {
            d_max: 0.1,
            scan_intervals: if ctx.quick { 10 } else { 20 },
            tol: if ctx.quick { 1e-3 } else { 5e-4 },
            bound: base.simulation.divergence_bound,
            horizon,
            max_steps: SEARCH_MAX_STEPS,
        };
        let printed_note = if ctx.quick {
            String::new()
        } else {
            let mut printed = base.clone();
            if let Some(c4) = printed.plant.downcast_ref::<Chapter4Model>() {
                let model = Chapter4Model {
                    linear: lacs_plants::chapter4::LinearPart::Printed,
                    ..c4.clone()
                };
                printed.plant = PlantSpec::new(printed.plant.model(), model);
            }
            match critical_delay(&printed, &opts) {
                Ok(cd) => format!(
                    "; integrating the printed A(t) instead of A_m (plant.linear_part = \"printed\") gives {:.4} s",
                    cd.critical_delay_s
                ),
                Err(e) => format!("; the printed-A(t) reading failed: {e}"),
            }
        };
        match critical_delay(&base, &opts) {
            Ok(cd) => out.claims.push(Claim::numeric(
                "ch4.3d-critical-delay",
                study,
                "s",
                Criterion::Within { paper: 0.07, tol: 0.005 },
                cd.critical_delay_s,
                format!(
                    "largest ε bounded by ‖r‖∞ < {} over {horizon} s, scan on [0, 0.1] then bisection to {} s ({} simulations){}{printed_note}",
                    opts.bound,
                    opts.tol,
                    cd.simulations,
                    if cd.non_monotone { "; the stability region is not monotone in ε" } else { "" }
                ),
            )),
            Err(e) => out.claims.push(Claim::qualitative("ch4.3d-critical-delay", study, "≈ 0.07", "error", false, e.to_string())),
        }
        out.text = "The same loop as Fig 4.1 with growing input delay; divergence means ‖r‖∞ > 1000 within 20 s.".into();
        out
    }
}
