//! Studies of Sec 4.5 (Figs 4.3–4.5): the Padé lower bound ε_l on the time-delay margin of the
//! 2-D examples (4.104)–(4.106), beside ε_us (4.59) and margins found by forward simulation.
//!
//! Forward simulations use fixed-step RK4 with h = min(1 ms, 0.025/k): with the adaptive Dormand–Prince
//! integrator the `ch4-unbounded` loop stops with a step-size underflow at t = 2ε for some
//! delays (e.g. ε = 0.04 s at k = 10), which a critical-delay search would count as a loss of
//! stability; RK4 at 1 ms and 0.5 ms agree to 1e-14 on that run. At large k a 1 ms step is too
//! coarse (finite example, k = 100: margin 0.004 s at 1 ms, 0.01225 s at 0.25 ms), hence the
//! step shrinks with 1/k.

use crate::claim::{Claim, Criterion};
use crate::study::{Study, StudyContext, StudyFigure, StudyOutput};
use lacs_analysis::critical_delay::{CriticalDelayOptions, SEARCH_MAX_STEPS, critical_delay};
use lacs_analysis::pade_bound::{
    DelayModel, EpsLRow, L1Options, PadeBound, RhoChoice, SearchOptions, example,
};
use lacs_report::{Figure, LineStyle, Panel, Series};

/// Fixed RK4 step of the forward simulations at bandwidth k (s).
fn sim_step_s(k: f64) -> f64 {
    (0.025 / k).min(1e-3)
}

fn analysis(id: &str, model: DelayModel) -> Result<PadeBound, String> {
    let ex = example(id).map_err(|e| e.to_string())?;
    PadeBound::new(
        ex.system,
        ex.spec,
        model,
        L1Options {
            rel_tol: 1e-4,
            ..L1Options::default()
        },
    )
    .map_err(|e| e.to_string())
}

/// Forward-simulation margin: the largest ε with ‖r‖∞ < bound over 20 s, for a preset with
/// bandwidth k, a reference table and a linear-part reading.
fn sim_margin(
    preset: &str,
    k: f64,
    reference: &str,
    linear_part: &str,
    bound: f64,
    eps_us: f64,
    quick: bool,
) -> Result<f64, String> {
    let sets = vec![
        format!("controller.bandwidth_rad_s={k:?}"),
        format!("simulation.fixed_step_s={:?}", sim_step_s(k)),
        format!("plant.linear_part=\"{linear_part}\""),
        format!("reference={reference}"),
    ];
    let sc = lacs_scenario::load(preset, &sets).map_err(|e| e.to_string())?;
    let opts = CriticalDelayOptions {
        d_max: 2.0 * eps_us,
        scan_intervals: if quick { 16 } else { 40 },
        tol: 2e-3 * eps_us,
        bound,
        horizon: 20.0,
        max_steps: SEARCH_MAX_STEPS,
    };
    critical_delay(&sc, &opts)
        .map(|c| c.critical_delay_s)
        .map_err(|e| e.to_string())
}

fn ks(quick: bool) -> Vec<f64> {
    if quick {
        vec![5.0, 20.0, 60.0]
    } else {
        (1..=22).map(|i| 5.0 * i as f64).collect()
    }
}

fn safe(row: &EpsLRow) -> f64 {
    row.eps_l.safe.unwrap_or(0.0)
}

fn eps_panel(title: &str, rows: &[EpsLRow]) -> Panel {
    let mut p = Panel::new(title, "filter bandwidth k (rad/s)", "input delay (s)");
    let k: Vec<f64> = rows.iter().map(|r| r.k).collect();
    p.series.push(Series::new(
        "ε_l (Padé n = 4, upper bounds)",
        k.clone(),
        rows.iter().map(safe).collect(),
        LineStyle::Solid,
    ));
    p.series.push(Series::new(
        "ε_us = π/(2kω) (4.59)",
        k,
        rows.iter().map(|r| r.eps_us).collect(),
        LineStyle::Dashed,
    ));
    p
}

fn ratio_text(xs: &[f64]) -> String {
    if xs.is_empty() {
        return "—".into();
    }
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    format!(
        "min {:.3}, median {:.3}, max {:.3}",
        v[0],
        v[v.len() / 2],
        v[v.len() - 1]
    )
}

/// Padé-order dependence of ε_l at bandwidth k and ρ: orders 2, 4, 6, 8 and the exact delay.
fn order_claim(
    study: &str,
    id: &str,
    k: f64,
    rho: f64,
    orders: &[usize],
) -> Result<(Claim, Vec<(String, f64)>), String> {
    let fine = SearchOptions {
        scan: 16,
        rel_tol: 1e-6,
    };
    let mut vals = Vec::new();
    for &n in orders {
        let pb = analysis(id, DelayModel::Pade(n))?;
        let e = pb.eps_l(k, rho, &fine).map_err(|e| e.to_string())?;
        vals.push((format!("n = {n}"), e.safe.unwrap_or(f64::NAN)));
    }
    let pb = analysis(id, DelayModel::Exact)?;
    let exact = pb
        .eps_l(k, rho, &fine)
        .map_err(|e| e.to_string())?
        .estimate
        .unwrap_or(f64::NAN);
    vals.push(("exact delay".into(), exact));
    let get = |n: &str| vals.iter().find(|(l, _)| l == n).map(|v| v.1);
    let (e4, e6) = (get("n = 4"), get("n = 6"));
    let rel = [e4, e6]
        .iter()
        .flatten()
        .map(|v| (v - exact).abs() / exact)
        .fold(f64::NAN, f64::max);
    let listing = vals
        .iter()
        .map(|(l, v)| format!("{l}: {v:.6}"))
        .collect::<Vec<_>>()
        .join(", ");
    Ok((
        Claim::numeric(
            &format!("{study}-pade-order-k{k}"),
            study,
            "relative",
            Criterion::Below { limit: 1e-3 },
            rel,
            format!(
                "ε_l (s) at k = {k}, ρ = {rho:.1}, bisection to 1e-6 ε_us: {listing}. Measured: the larger relative distance of the n = 4 and n = 6 values (n = 4 alone at reduced resolution) from the exact-delay ε_l (impulse responses of the delay equations by the trapezoidal rule, an independent route without Padé)."
            ),
        ),
        vals,
    ))
}

/// Fig 4.3: h(ε, ρ = 1000) for several k against h_l; the critical k at ε = 0.
pub struct Fig4_3;

impl Study for Fig4_3 {
    fn id(&self) -> &'static str {
        "fig4.3"
    }

    fn title(&self) -> &'static str {
        "Fig 4.3 — h(ε, ρ) of (4.103) against h_l(ρ), unbounded example (4.104)–(4.105), ρ = 1000"
    }

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let pb = match analysis("ch4-unbounded", DelayModel::Pade(4)) {
            Ok(p) => p,
            Err(e) => return StudyOutput::failed(study, "fig4.3-setup", &e),
        };
        let rho = 1000.0;
        let mut out = StudyOutput::default();
        match pb.critical_k(RhoChoice::Fixed(rho), 0.1, 100.0, 1e-5) {
            Ok([s, e, o]) => out.claims.push(Claim::numeric(
                "fig4.3-critical-k",
                study,
                "rad/s",
                Criterion::Within { paper: 2.25, tol: 0.1 },
                s.unwrap_or(f64::NAN),
                format!(
                    "smallest k with h(0, 1000) ≤ h_l(1000) (4.53), from the certified upper bounds of f(0), ρ_d(0) and ρ_ic (Z = 0.5, b_d = 10, b_ic = 5); estimate {}, from lower bounds {}. The paper's value is printed as 'approximately 2.25'.",
                    e.map_or("—".into(), |v| format!("{v:.4}")),
                    o.map_or("—".into(), |v| format!("{v:.4}"))
                ),
            )),
            Err(e) => return StudyOutput::failed(study, "fig4.3-critical-k", &e.to_string()),
        }
        let hl = pb.h_l(rho);
        let curve_ks: &[f64] = if ctx.quick {
            &[10.0, 40.0]
        } else {
            &[5.0, 10.0, 20.0, 40.0, 70.0, 110.0]
        };
        let mut panel = Panel::new(
            "h(ε, ρ) for several k; the dashed line is h_l(ρ)",
            "input delay ε (s)",
            "h(ε, ρ)",
        );
        let mut slopes = Vec::new();
        let mut eps_max: f64 = 0.0;
        for &k in curve_ks {
            let eus = pb.system.eps_us(k);
            let n = if ctx.quick { 12 } else { 40 };
            let mut x = Vec::new();
            let mut y = Vec::new();
            for i in 0..n {
                let eps = 0.98 * eus * i as f64 / (n - 1) as f64;
                match pb.h(k, eps, rho) {
                    Ok(p) if p.h.upper <= 2.0 * hl.estimate => {
                        x.push(eps);
                        y.push(p.h.upper);
                    }
                    Ok(_) => break,
                    Err(e) => return StudyOutput::failed(study, "fig4.3-h", &e.to_string()),
                }
            }
            match pb.eps_l(k, rho, &SearchOptions::default()) {
                Ok(e) => {
                    if let (Some(el), Some(&h0)) = (e.safe, y.first()) {
                        slopes.push((k, (hl.lower - h0) / el));
                    }
                }
                Err(e) => return StudyOutput::failed(study, "fig4.3-eps-l", &e.to_string()),
            }
            eps_max = eps_max.max(x.last().copied().unwrap_or(0.0));
            panel
                .series
                .push(Series::new(format!("k = {k}"), x, y, LineStyle::Solid));
        }
        panel.series.push(Series::new(
            "h_l(1000)",
            vec![0.0, eps_max],
            vec![hl.estimate, hl.estimate],
            LineStyle::Dashed,
        ));
        // "the higher the bandwidth, the faster the variation of h": dh/dε at ε = 0 grows with k
        let raw = slopes;
        let increasing = raw.windows(2).all(|w| w[1].1 > w[0].1);
        out.claims.push(Claim::qualitative(
            "fig4.3-faster-variation-with-k",
            study,
            "the higher the filter bandwidth, the faster the variation of the h(ε, ρ) curve",
            &raw.iter()
                .map(|(k, s)| format!("k = {k}: dh/dε ≈ {s:.3} /s"))
                .collect::<Vec<_>>()
                .join("; "),
            increasing,
            "variation read as the mean rate (h_l − h(0, ρ))/ε_l at which h climbs from its ε = 0 value to h_l",
        ));
        out.figures.push(StudyFigure {
            file_name: "fig4_3.svg".into(),
            caption: format!(
                "Fig 4.3: h(ε, 1000) (upper bounds, (4, 4) Padé) for k = {curve_ks:?}, and h_l(1000) = {:.4}; each curve is drawn up to 2 h_l.",
                hl.estimate
            ),
            figure: Figure {
                title: "Unbounded example: h(ε, ρ = 1000) and h_l".into(),
                panels: vec![panel],
            },
        });
        out.text = format!(
            "f, ρ_d from the (4, 4) Padé realisations of Φ (4.41) and Ψ (4.42) with certified L1 brackets (relative gap 1e-4); ρ_ic = {:.5} ∈ [{:.5}, {:.5}]; Z = 0.5 (η(t, 0) = 0.5 − 0.8e^(−0.3t) ≤ 0.5); L_ρ = 2(ρ + 1)/ρ.",
            pb.rho_ic().estimate,
            pb.rho_ic().lower,
            pb.rho_ic().upper
        );
        out
    }
}

/// The forward-simulation part shared by Figs 4.4 and 4.5: margins for each reference and
/// reading, the lower-bound and tightness claims, and the panel series.
#[allow(clippy::too_many_arguments)]
fn simulated_margins(
    study: &str,
    preset: &str,
    rows: &[EpsLRow],
    references: &[(&str, &str)],
    readings: &[&str],
    bound_of: &dyn Fn(&EpsLRow) -> f64,
    quick: bool,
    sim_ks: &[f64],
    out: &mut StudyOutput,
    panel: &mut Panel,
) {
    for &reading in readings {
        let mut all: Vec<(f64, f64, f64)> = Vec::new(); // (k, ε_l, margin)
        let mut by_ref: Vec<Vec<f64>> = Vec::new();
        for &(label, table) in references {
            let mut x = Vec::new();
            let mut y = Vec::new();
            for r in rows.iter().filter(|r| sim_ks.contains(&r.k)) {
                match sim_margin(preset, r.k, table, reading, bound_of(r), r.eps_us, quick) {
                    Ok(m) => {
                        x.push(r.k);
                        y.push(m);
                        all.push((r.k, safe(r), m));
                    }
                    Err(e) => {
                        out.claims.push(Claim::qualitative(
                            &format!("{study}-sim-{reading}"),
                            study,
                            "forward simulation runs",
                            "error",
                            false,
                            e,
                        ));
                        return;
                    }
                }
            }
            by_ref.push(y.clone());
            if reading == "design" {
                panel.series.push(Series::new(
                    format!("simulated margin, {label}"),
                    x,
                    y,
                    LineStyle::Markers,
                ));
            }
        }
        let violations: Vec<String> = all
            .iter()
            .filter(|(_, e, m)| e > m)
            .map(|(k, e, m)| format!("k = {k}: ε_l {e:.4} > {m:.4}"))
            .collect();
        let lower: Vec<f64> = all.iter().map(|(_, e, m)| e / m).collect();
        let upper: Vec<f64> = all
            .iter()
            .map(|(k, _, m)| {
                let eus = rows
                    .iter()
                    .find(|r| r.k == *k)
                    .map_or(f64::NAN, |r| r.eps_us);
                eus / m
            })
            .collect();
        let reading_note = if reading == "design" {
            "(4.4) with A_m, the form the analysis assumes"
        } else {
            "the printed A(t) = [[0, 1], [sin t, cos t]] of (4.104)"
        };
        out.claims.push(Claim::qualitative(
            &format!("{study}-eps-l-below-sim-margin-{reading}"),
            study,
            "ε_l is a lower bound on the time-delay margin for every k",
            &if violations.is_empty() {
                format!("ε_l ≤ simulated margin in all {} runs", all.len())
            } else {
                violations.join("; ")
            },
            violations.is_empty() && !all.is_empty(),
            format!(
                "linear part: {reading_note}; margins by bisection of ε (‖r‖∞ < bound over 20 s, RK4 at min(1 ms, 0.025/k)) for references {:?}; ε_l/margin: {}",
                references.iter().map(|r| r.0).collect::<Vec<_>>(),
                ratio_text(&lower)
            ),
        ));
        if reading == "design" {
            let tight = !lower.is_empty()
                && lower.iter().all(|r| *r >= 0.5)
                && upper.iter().all(|r| (0.5..=2.0).contains(r));
            out.claims.push(Claim::qualitative(
                &format!("{study}-tight"),
                study,
                "ε_l and ε_us are tight estimates of the time-delay margin",
                &format!(
                    "ε_l/margin: {}; ε_us/margin: {}",
                    ratio_text(&lower),
                    ratio_text(&upper)
                ),
                tight,
                "tight read as ε_l/margin ≥ 0.5 and ε_us/margin within [0.5, 2] for every run",
            ));
            if by_ref.len() >= 2 {
                let spread = (0..by_ref[0].len())
                    .map(|i| {
                        let v: Vec<f64> = by_ref.iter().filter_map(|r| r.get(i).copied()).collect();
                        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
                        (hi - lo) / hi
                    })
                    .fold(0.0, f64::max);
                out.claims.push(Claim::numeric(
                    &format!("{study}-references-agree"),
                    study,
                    "relative",
                    Criterion::Below { limit: 0.05 },
                    spread,
                    "largest (max − min)/max of the simulated margins over the references at one k (paper: 'virtually identical')",
                ));
            }
        }
    }
}

/// Fig 4.4: ε_l(k), ε_us(k) and simulated margins, unbounded example, ρ = 1000.
pub struct Fig4_4;

impl Study for Fig4_4 {
    fn id(&self) -> &'static str {
        "fig4.4"
    }

    fn title(&self) -> &'static str {
        "Fig 4.4 — ε_l(k), ε_us(k) and forward-simulation margins, unbounded example (ρ = 1000)"
    }

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let pb = match analysis("ch4-unbounded", DelayModel::Pade(4)) {
            Ok(p) => p,
            Err(e) => return StudyOutput::failed(study, "fig4.4-setup", &e),
        };
        let ks = ks(ctx.quick);
        let rows = match pb.table(&ks, RhoChoice::Fixed(1000.0), &SearchOptions::default()) {
            Ok(r) => r,
            Err(e) => return StudyOutput::failed(study, "fig4.4-eps-l", &e.to_string()),
        };
        let mut out = StudyOutput::default();
        let mut panel = eps_panel("Unbounded example (4.104)–(4.105), ρ = 1000", &rows);
        let below = rows
            .iter()
            .all(|r| r.eps_l.safe.is_some_and(|e| e < r.eps_us));
        out.claims.push(Claim::qualitative(
            "fig4.4-eps-l-below-eps-us",
            study,
            "ε_l < ε_us (Sec 4.2.3) and both fall as k grows",
            &format!(
                "ε_l/ε_us from {:.3} (k = {}) to {:.3} (k = {})",
                safe(&rows[0]) / rows[0].eps_us,
                rows[0].k,
                safe(&rows[rows.len() - 1]) / rows[rows.len() - 1].eps_us,
                rows[rows.len() - 1].k
            ),
            below && rows.windows(2).all(|w| safe(&w[1]) < safe(&w[0])),
            "ε_l from the certified upper bounds, (4, 4) Padé, bisection to 1e-3 ε_us",
        ));
        let sim_ks: Vec<f64> = if ctx.quick { vec![20.0] } else { ks.clone() };
        let readings: &[&str] = if ctx.quick {
            &["design"]
        } else {
            &["design", "printed"]
        };
        let refs: &[(&str, &str)] = if ctx.quick {
            &[("unit step", "{values=[1.0]}")]
        } else {
            &[
                ("unit step", "{values=[1.0]}"),
                (
                    "unit sine",
                    "{channels=[{kind=\"sine\",amplitude=1.0,freq_rad_s=1.0}]}",
                ),
            ]
        };
        simulated_margins(
            study,
            "ch4-unbounded",
            &rows,
            refs,
            readings,
            &|_| 1000.0,
            ctx.quick,
            &sim_ks,
            &mut out,
            &mut panel,
        );
        let orders: &[usize] = if ctx.quick { &[2, 4] } else { &[2, 4, 6, 8] };
        let order_ks: &[f64] = if ctx.quick {
            &[20.0]
        } else {
            &[10.0, 50.0, 110.0]
        };
        for &k in order_ks {
            out.claims.push(
                order_claim(study, "ch4-unbounded", k, 1000.0, orders).map_or_else(
                    |e| {
                        Claim::qualitative(
                            &format!("{study}-pade-order-k{k}"),
                            study,
                            "ε_l for Padé orders 2, 4, 6, 8 and the exact delay",
                            "error",
                            false,
                            e,
                        )
                    },
                    |(c, _)| c,
                ),
            );
        }
        out.figures.push(StudyFigure {
            file_name: "fig4_4.svg".into(),
            caption: "Fig 4.4: ε_l (certified upper bounds, (4, 4) Padé), ε_us (4.59) and the margins of forward simulations from r0 = (0.5, −1) (blow-up beyond ‖r‖∞ = 1000 within 20 s), design reading (4.4).".into(),
            figure: Figure {
                title: "Unbounded example: delay margins versus bandwidth".into(),
                panels: vec![panel],
            },
        });
        out.text = if ctx.quick {
            "Reduced resolution: ε_l at k = 5, 20, 60; one forward-simulation margin (unit step, k = 20); Padé orders 2 and 4 only.".into()
        } else {
            "ε_l for k = 5 … 110; forward-simulation margins for the unit step and y_d = sin t, in the design (4.4) and printed A(t) readings; Padé orders 2, 4, 6, 8 against the exact delay at k = 10, 50, 110.".into()
        };
        out
    }
}

/// Fig 4.5: the finite-range example (4.106): ρ maximising h_l − h(0, ρ), ε_l(k), ε_us(k) and
/// simulated margins for three references.
pub struct Fig4_5;

impl Study for Fig4_5 {
    fn id(&self) -> &'static str {
        "fig4.5"
    }

    fn title(&self) -> &'static str {
        "Fig 4.5 — finite-range example (4.106): ρ maximising h_l − h(0, ρ), ε_l(k), ε_us(k), simulated margins"
    }

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let pb = match analysis("ch4-finite", DelayModel::Pade(4)) {
            Ok(p) => p,
            Err(e) => return StudyOutput::failed(study, "fig4.5-setup", &e),
        };
        let ks = ks(ctx.quick);
        let rows = match pb.table(&ks, RhoChoice::MaximiseGap, &SearchOptions::default()) {
            Ok(r) => r,
            Err(e) => return StudyOutput::failed(study, "fig4.5-eps-l", &e.to_string()),
        };
        let mut out = StudyOutput::default();
        let rhos: Vec<f64> = rows.iter().map(|r| r.rho).collect();
        let rho_mid = rows.iter().find(|r| r.k == 20.0).map_or(rhos[0], |r| r.rho);
        let p0 = pb.h(20.0, 0.0, 1.0);
        let c = p0.as_ref().map_or(f64::NAN, |p| {
            pb.rho_ic().estimate * 2.0 + p.rho_d.estimate * 5.0
        });
        out.claims.push(Claim::numeric(
            "fig4.5-best-rho",
            study,
            "",
            Criterion::Within { paper: 22.0, tol: 2.0 },
            rho_mid,
            format!(
                "maximiser of h_l(ρ) − h(0, ρ) at k = 20 (it moves only from {:.3} to {:.3} over k = {} … {}); d_η(δ) = 0.03δ + 0.5, Z = 0 (η(t, 0) = 0 for (4.106)), b_d = 5, b_ic = 2. The maximiser depends only on c = ρ_ic b_ic + ρ_d(0) b_d = {c:.3} (ρ_ic = {:.4}, checked against a sampled impulse response; ρ_d(0) → ‖H K_d‖ as k grows); ρ = 22 would need c ≈ 7.4, i.e. smaller ρ_ic or ρ_d(0) than the L1 norms (4.37) of (4.50) and (4.42) give.",
                rhos.iter().copied().fold(f64::INFINITY, f64::min),
                rhos.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                ks[0],
                ks[ks.len() - 1],
                pb.rho_ic().estimate
            ),
        ));
        // the other reading of ρ_ic b_ic: the peak of the free response from the simulations' r0
        let peak_rho = example("ch4-finite")
            .map_err(|e| e.to_string())
            .and_then(|ex| {
                pb.with_free_response_peak(&ex.r0)
                    .map_err(|e| e.to_string())
            })
            .and_then(|peak| {
                let rho = peak
                    .rho_for(20.0, RhoChoice::MaximiseGap)
                    .map_err(|e| e.to_string())?;
                Ok((rho, peak.rho_ic().estimate * 2.0))
            });
        let (rho_peak, ic_peak) = peak_rho.unwrap_or((f64::NAN, f64::NAN));
        out.claims.push(
            Claim::numeric(
                "fig4.5-peak-best-rho",
                study,
                "",
                Criterion::Within { paper: 22.0, tol: 2.0 },
                rho_peak,
                format!(
                    "the maximiser of h_l(ρ) − h(0, ρ) at k = 20 with ρ_ic b_ic = ‖e^(A_m t) r0‖_L∞ = {ic_peak:.4} for the simulations' r0 = (−2, 2) (the term (2.65) and (7.10) use) instead of the L1 bound (4.50) over every ‖r0‖∞ ≤ b_ic ({:.4}); every other term as in fig4.5-best-rho",
                    pb.rho_ic().estimate * 2.0
                ),
            )
            .reading("ρ_ic b_ic is the peak of the one free response the simulations start from, as in (2.65) and (7.10)")
            .same_at_every_resolution(),
        );
        // which ρ actually maximises ε_l (the quantity the heuristic stands in for), at k = 20
        if !ctx.quick {
            let grid = [12.0, 16.0, 22.0, 29.3, 40.0, 60.0, 100.0];
            let vals: Vec<(f64, f64)> = grid
                .iter()
                .filter_map(|&rho| {
                    pb.eps_l(20.0, rho, &SearchOptions::default())
                        .ok()
                        .map(|e| (rho, e.safe.unwrap_or(0.0)))
                })
                .collect();
            let best = vals
                .iter()
                .copied()
                .fold(
                    (f64::NAN, f64::NEG_INFINITY),
                    |a, b| if b.1 > a.1 { b } else { a },
                );
            let at22 = vals.iter().find(|v| v.0 == 22.0).map_or(f64::NAN, |v| v.1);
            out.claims.push(Claim::qualitative(
                "fig4.5-rho-22-tighter",
                study,
                "ρ = 22 gives a bound on the time-delay margin tighter than other values in some range",
                &vals
                    .iter()
                    .map(|(r, e)| format!("ρ = {r}: ε_l = {e:.5}"))
                    .collect::<Vec<_>>()
                    .join("; "),
                at22 >= best.1,
                format!("k = 20; the largest ε_l on this grid is at ρ = {}", best.0),
            ));
        }
        let mut panel = eps_panel(
            "Finite-range example (4.106), ρ maximising h_l − h(0, ρ)",
            &rows,
        );
        let sim_ks: Vec<f64> = if ctx.quick { vec![20.0] } else { ks.clone() };
        let readings: &[&str] = if ctx.quick {
            &["design"]
        } else {
            &["design", "printed"]
        };
        let refs: &[(&str, &str)] = if ctx.quick {
            &[("y_d = 5", "{values=[5.0]}")]
        } else {
            &[
                ("y_d = 5", "{values=[5.0]}"),
                (
                    "y_d = 5 sin t",
                    "{channels=[{kind=\"sine\",amplitude=5.0,freq_rad_s=1.0}]}",
                ),
                (
                    "y_d = 5(1 − e^(−0.2t)) sin 2t",
                    "{channels=[{kind=\"growing-sine\",amplitude=5.0,rate_1_s=0.2,freq_rad_s=2.0}]}",
                ),
            ]
        };
        simulated_margins(
            study,
            "ch4-finite",
            &rows,
            refs,
            readings,
            &|r| r.rho,
            ctx.quick,
            &sim_ks,
            &mut out,
            &mut panel,
        );
        if !ctx.quick {
            let rho = rho_mid;
            out.claims.push(
                order_claim(study, "ch4-finite", 20.0, rho, &[2, 4, 6, 8]).map_or_else(
                    |e| {
                        Claim::qualitative(
                            "fig4.5-pade-order-k20",
                            study,
                            "ε_l for Padé orders 2, 4, 6, 8 and the exact delay",
                            "error",
                            false,
                            e,
                        )
                    },
                    |(c, _)| c,
                ),
            );
        }
        out.figures.push(StudyFigure {
            file_name: "fig4_5.svg".into(),
            caption: "Fig 4.5: ε_l at the ρ maximising h_l − h(0, ρ), ε_us (4.59), and forward-simulation margins from r0 = (−2, 2) (‖r‖∞ bounded by that ρ over 20 s), design reading (4.4).".into(),
            figure: Figure {
                title: "Finite-range example: delay margins versus bandwidth".into(),
                panels: vec![panel],
            },
        });
        out.text = "Z = 0 because η(t, 0) = 0 for (4.106); L_ρ = (ρ + 1)/ρ · (0.03(ρ + 1) + 0.5). The simulated margin is the largest ε with ‖r‖∞ below the same ρ_ref over 20 s.".into();
        out
    }
}
