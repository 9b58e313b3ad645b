//! Studies of the critical input delay: Sec 3.1 (fixed-base arm, Figs 3.1–3.3), Sec 3.2 (the LTI
//! estimate τ_m, Fig 3.5) and Sec 2.5.5 (ship arm, Fig 2.7).
//!
//! The fixed-arm loop decomposes the torque as u_T = M(q)(A_m r + u) (3.3), as Sec 3.1 does
//! (`plant.input_form = "inertia-weighted"`); the LTI numbers are given for both torque maps
//! ([`InputForm`]), u_T = M(q)(A_m r + u) and u as torque, so the table shows which reading the
//! paper's values belong to.
//!
//! The predictor-delay variant (Fig 3.3, paper: critical delay "boost\[ed\] … to a maximum of
//! 0.43") is measured under two readings of "critical": the first loss of ‖q_a‖∞ < 10 on
//! [0, 20] s (the criterion of the other variants), and the smallest delay at which the error
//! oscillation no longer decays (Sec 3.1 describes the instability as "unbounded local growth and
//! sustained finite-amplitude oscillations"). Its scan covers [0, 1] s on a 20 ms grid, since
//! above the first loss the bound holds again at some delays.

use crate::artifacts::{
    controls_panel, outputs_panel, prediction_error_panel, run_title, tracking_error_peak_to_peak,
};
use crate::claim::{Claim, Criterion};
use crate::study::{Study, StudyContext, StudyFigure, StudyOutput};
use lacs_analysis::columns::SignalUnits;
use lacs_analysis::critical_delay::{
    CriticalDelay, CriticalDelayError, CriticalDelayOptions, SEARCH_MAX_STEPS, critical_delay,
    critical_delay_near,
};
use lacs_analysis::linearize::InputForm;
use lacs_analysis::lti_margin::{
    DelayMarginOptions, LtiLoop, LtiMargin, MarginOptions, SigmaCurves, lti_delay_margin,
    lti_margin,
};
use lacs_report::{Figure, LineStyle, Panel, Series};
use lacs_scenario::{FilterSpec, Scenario};
use lacs_sim::{Outcome, SimResult, Solver, simulate};

fn db(x: f64) -> f64 {
    20.0 * x.max(1e-300).log10()
}

/// The two upper panels of Fig 3.5: σ_i(L_o(jω)) with ω_gc marked, and σ_i(I + L_o⁻¹(jω))
/// with β_σ marked, in dB against ω (rad/s, log axis).
pub fn fig_3_5_sigma_panels(curves: &SigmaCurves, margin: &LtiMargin) -> (Panel, Panel) {
    let w = &curves.omega_rad_s;
    let mut top = Panel::new("Singular values of L_o(jω)", "ω (rad/s)", "σ (dB)");
    let mut mid = Panel::new("Singular values of I + L_o⁻¹(jω)", "ω (rad/s)", "σ (dB)");
    top.log_x = true;
    mid.log_x = true;
    let n = curves.loop_gain.first().map_or(0, Vec::len);
    let mut lo_range = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..n {
        let y: Vec<f64> = curves.loop_gain.iter().map(|s| db(s[i])).collect();
        for v in &y {
            lo_range = (lo_range.0.min(*v), lo_range.1.max(*v));
        }
        top.series.push(Series::new(
            format!("σ{}", i + 1),
            w.clone(),
            y,
            LineStyle::Solid,
        ));
        let y: Vec<f64> = curves.return_difference.iter().map(|s| db(s[i])).collect();
        mid.series.push(Series::new(
            format!("σ{}", i + 1),
            w.clone(),
            y,
            LineStyle::Solid,
        ));
    }
    if let Some(gc) = margin.omega_gc_rad_s {
        top.series.push(Series::new(
            format!("ω_gc = {gc:.2} rad/s"),
            vec![gc, gc],
            vec![lo_range.0, lo_range.1],
            LineStyle::Dashed,
        ));
    }
    if let (Some(&a), Some(&b)) = (w.first(), w.last()) {
        mid.series.push(Series::new(
            format!("β_σ = {:.2} dB", margin.beta_sigma_db),
            vec![a, b],
            vec![margin.beta_sigma_db; 2],
            LineStyle::Dashed,
        ));
    }
    (top, mid)
}

fn fixed_arm(sets: &[String]) -> Result<Scenario, String> {
    lacs_scenario::load("fixed-arm", sets).map_err(|e| e.to_string())
}

fn run(sc: &Scenario) -> Result<SimResult, String> {
    let mut cl = sc.build_loop().map_err(|e| e.to_string())?;
    Ok(simulate(&mut cl, &sc.simulation))
}

fn describe(res: &SimResult) -> String {
    match res.outcome {
        Outcome::Diverged { t, .. } => format!("diverged (‖q_a‖∞ > 10) at t = {t:.2} s"),
        Outcome::Completed => format!(
            "bounded; error peak-to-peak {:.3} on [5, 10) s, {:.3} on [15, 20] s",
            tracking_error_peak_to_peak(res, 5.0, 10.0),
            tracking_error_peak_to_peak(res, 15.0, 20.0)
        ),
        ref other => other.to_string(),
    }
}

fn decays(res: &SimResult) -> bool {
    matches!(res.outcome, Outcome::Completed)
        && tracking_error_peak_to_peak(res, 15.0, 20.0)
            < tracking_error_peak_to_peak(res, 5.0, 10.0)
}

fn run_figure(sc: &Scenario, res: &SimResult) -> Figure {
    let units = SignalUnits::of(sc);
    Figure {
        title: run_title(sc, res),
        panels: vec![
            outputs_panel(res, &units),
            controls_panel(res, &units),
            prediction_error_panel(res, &units),
        ],
    }
}

/// Step budget of one run of the predictor-delay scan: a bounded 20 s run takes about 3e4 steps.
const PREDICTOR_MAX_STEPS: usize = 200_000;
/// Peak-to-peak error (rad) below which a run counts as settled rather than oscillating.
const SETTLED_PTP: f64 = 1e-6;

/// The predictor-delay variant of Sec 3.1 (Fig 3.3) over a delay grid: where the bound
/// ‖q_a‖∞ < 10 is first lost, where the error oscillation stops decaying, and where the bound
/// holds again above the first loss.
struct PredictorScan {
    /// Largest delay below the first loss of ‖q_a‖∞ < 10 on [0, 20] s (bisected); `None` when
    /// the bound holds on the whole grid.
    critical: Option<f64>,
    /// Smallest delay at which the error peak-to-peak on [15, 20] s is no smaller than on
    /// [5, 10) s (bisected); `None` when every grid delay decays.
    growth_onset: Option<f64>,
    /// Grid delays above the first loss at which the bound holds again.
    bounded_again: Vec<f64>,
    /// Delays (grid or bisection) whose explicit run exhausted its step budget and were rerun
    /// with Rodas4.
    stiff_reruns: Vec<f64>,
}

/// Outcome of one predictor-delay run: (bounded on [0, horizon], error oscillation decays).
fn predictor_run(
    base: &Scenario,
    d: f64,
    opts: &CriticalDelayOptions,
    stiff: &mut Vec<f64>,
) -> Result<(bool, bool), String> {
    let mut sc = base.clone();
    sc.input_delay_s = d;
    sc.predictor_delay_s = d;
    sc.simulation.t_end = opts.horizon;
    sc.simulation.divergence_bound = opts.bound;
    sc.simulation.max_steps = PREDICTOR_MAX_STEPS;
    let mut res = run(&sc)?;
    if matches!(res.outcome, Outcome::MaxStepsReached { .. }) {
        // A runaway that makes the explicit steps stability-limited: settle it implicitly.
        stiff.push(d);
        sc.simulation.solver = Solver::Rodas4;
        res = run(&sc)?;
    }
    let bounded = matches!(res.outcome, Outcome::Completed);
    let late = tracking_error_peak_to_peak(&res, 15.0, 20.0);
    let decays =
        bounded && (late < SETTLED_PTP || late < tracking_error_peak_to_peak(&res, 5.0, 10.0));
    Ok((bounded, decays))
}

/// Bisection between a delay `lo` where `good` holds and `hi` where it fails, to `tol`: the
/// final bracket (lo, hi).
fn bisect(
    mut lo: f64,
    mut hi: f64,
    tol: f64,
    mut good: impl FnMut(f64) -> Result<bool, String>,
) -> Result<(f64, f64), String> {
    while hi - lo > tol {
        let mid = 0.5 * (lo + hi);
        if good(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((lo, hi))
}

/// Critical input delay by simulation with the predictor delay tied to the input delay
/// (Sec 3.1, Fig 3.3): a scan of the whole grid [0, d_max], then bisections of the first loss of
/// the bound and of the first non-decaying delay.
fn predictor_scan(base: &Scenario, opts: &CriticalDelayOptions) -> Result<PredictorScan, String> {
    let n = opts.scan_intervals;
    let mut stiff = Vec::new();
    let grid: Vec<f64> = (0..=n).map(|k| opts.d_max * k as f64 / n as f64).collect();
    let mut runs = Vec::with_capacity(grid.len());
    for &d in &grid {
        runs.push(predictor_run(base, d, opts, &mut stiff)?);
    }
    let first = |pick: fn(&(bool, bool)) -> bool| runs.iter().position(|r| !pick(r));
    let critical = match first(|r| r.0) {
        None => None,
        Some(0) => Some(0.0),
        Some(k) => Some(
            bisect(grid[k - 1], grid[k], opts.tol, |d| {
                predictor_run(base, d, opts, &mut stiff).map(|r| r.0)
            })?
            .0,
        ),
    };
    let growth_onset = match first(|r| r.1) {
        None => None,
        Some(0) => Some(0.0),
        Some(k) => Some(
            bisect(grid[k - 1], grid[k], opts.tol, |d| {
                predictor_run(base, d, opts, &mut stiff).map(|r| r.1)
            })?
            .1,
        ),
    };
    let bounded_again = match first(|r| r.0) {
        Some(k) => (k..grid.len())
            .filter(|&j| runs[j].0)
            .map(|j| grid[j])
            .collect(),
        None => Vec::new(),
    };
    stiff.sort_by(f64::total_cmp);
    stiff.dedup();
    Ok(PredictorScan {
        critical,
        growth_onset,
        bounded_again,
        stiff_reruns: stiff,
    })
}

/// The exact delay margin of the large-Γ linear loop (3.3 torque decomposition), for notes.
fn lti_exact(sc: &Scenario, form: InputForm) -> String {
    let opts = DelayMarginOptions {
        tau_max_s: 0.5,
        scan_intervals: 25,
        tol_s: 1e-4,
        n_collocation: 16,
    };
    match LtiLoop::from_scenario(sc, form).and_then(|lp| lti_delay_margin(&lp, &opts)) {
        Ok(Some(d)) => format!("{d:.4} s"),
        Ok(None) => "above 0.5 s".into(),
        Err(e) => format!("not computed ({e})"),
    }
}

const SIM_OPTS: CriticalDelayOptions = CriticalDelayOptions {
    d_max: 0.5,
    scan_intervals: 20,
    tol: 5e-4,
    bound: 10.0,
    horizon: 20.0,
    max_steps: SEARCH_MAX_STEPS,
};

/// Sec 3.1, Figs 3.1–3.3: the fixed-base arm under input delay, and its critical delays.
pub struct Sec3_1;

impl Study for Sec3_1 {
    fn id(&self) -> &'static str {
        "sec3.1"
    }

    fn title(&self) -> &'static str {
        "Sec 3.1, Figs 3.1–3.3 — fixed-base arm: delay-induced instability"
    }

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let mut out = StudyOutput::default();
        let cases: [(&str, &str, f64, f64, &str); 3] = [
            (
                "fig3.1",
                "fig3_1.svg",
                0.06,
                0.0,
                "decaying transient oscillations at ε = 0.06",
            ),
            (
                "fig3.2",
                "fig3_2.svg",
                0.068,
                0.0,
                "slowly decaying oscillations at ε = 0.068",
            ),
            (
                "fig3.3",
                "fig3_3.svg",
                0.068,
                0.068,
                "ε = 0.068 with the same delay in the predictor: oscillations largely removed",
            ),
        ];
        for (id, file, eps, pred, statement) in cases {
            let sc = match fixed_arm(&[
                format!("delay.input_s={eps}"),
                format!("delay.predictor_s={pred}"),
            ]) {
                Ok(s) => s,
                Err(e) => return StudyOutput::failed(study, "sec3.1-setup", &e),
            };
            let res = match run(&sc) {
                Ok(r) => r,
                Err(e) => return StudyOutput::failed(study, "sec3.1-setup", &e),
            };
            out.claims.push(Claim::qualitative(
                &format!("{id}-eps-{eps}"),
                study,
                statement,
                &describe(&res),
                decays(&res),
                "decaying read as bounded over 20 s with a smaller error peak-to-peak on [15, 20] s than on [5, 10) s; the loop uses the torque decomposition u_T = M(q)(A_m r + u) of (3.3) (plant.input_form = \"inertia-weighted\"); fed to the joints as plain torque the same loop diverges even without delay (its large-Γ linearisation has a right-half-plane pair, see fig3.5)",
            ));
            out.figures.push(StudyFigure {
                file_name: file.into(),
                caption: format!(
                    "{}: outputs, controls and prediction error, input delay {eps} s, predictor delay {pred} s.",
                    &id.replace("fig", "Fig ")
                ),
                figure: run_figure(&sc, &res),
            });
        }
        let variants: [(&str, f64, Vec<String>); 3] = [
            ("sec3.1-critical-delay-bw20", 0.07, vec![]),
            (
                "sec3.1-critical-delay-bw10",
                0.119,
                vec!["controller.bandwidth_rad_s=10.0".into()],
            ),
            (
                "sec3.1-critical-delay-second-order",
                0.098,
                vec![
                    "controller.filter.num=[13.0, 2.0]".into(),
                    "controller.filter.den=[1.0, 13.0, 2.0]".into(),
                ],
            ),
        ];
        for (id, paper, sets) in variants {
            let sc = match fixed_arm(&sets) {
                Ok(s) => s,
                Err(e) => return StudyOutput::failed(study, id, &e),
            };
            let lti_note = format!(
                "; exact delay margin of the large-Γ linear loop: {} with the torque decomposition (3.3), {} with u as torque",
                lti_exact(&sc, InputForm::ComputedTorque),
                lti_exact(&sc, InputForm::Torque)
            );
            if ctx.quick {
                out.claims.push(Claim::not_run(
                    id,
                    study,
                    serde_json::json!(paper),
                    "s",
                    format!("critical delay by simulation not run at reduced resolution{lti_note}"),
                ));
                continue;
            }
            match critical_delay(&sc, &SIM_OPTS) {
                Ok(c) => out.claims.push(Claim::numeric(
                    id,
                    study,
                    "s",
                    Criterion::Within { paper, tol: 0.005 },
                    c.critical_delay_s,
                    format!(
                        "largest input delay with ‖q_a‖∞ < 10 on [0, 20] s, scan of [0, 0.5] in 20 steps then bisection to 5e-4 s{lti_note}"
                    ),
                )),
                Err(e) => out.claims.push(Claim::qualitative(
                    id,
                    study,
                    "measured",
                    "error",
                    false,
                    e.to_string(),
                )),
            }
        }
        self.predictor_claims(ctx, &mut out);
        out.text = "The fixed-base arm of Sec 3.1 (geometry of crates/plants/src/fixed_arm.rs) with q_d = (1, 1, 1), Λ = diag(3, 3, 1), Γ = 1e6, A_m = diag(−3, −4, −3), A_sp = −100 I, bandwidth 20 rad/s, the torque decomposed as u_T = M(q)(A_m r + u) (3.3). The notes give the exact delay margin of the same loop linearised for large Γ, once with the paper's torque decomposition u_T = M(q)(A_m r + u) (3.3) and once with u as torque.".into();
        out
    }
}

impl Sec3_1 {
    /// The predictor-delay variant (Fig 3.3: predictor delay = input delay), paper 0.43 s,
    /// under two readings of "critical": the first loss of ‖q_a‖∞ < 10 on [0, 20] s (the
    /// criterion of the other rows) and the onset of non-decaying oscillation ("unbounded local
    /// growth and sustained finite-amplitude oscillations", Sec 3.1).
    fn predictor_claims(&self, ctx: &StudyContext, out: &mut StudyOutput) {
        let study = self.id();
        let ids = [
            "sec3.1-critical-delay-predictor",
            "sec3.1-growth-onset-predictor",
        ];
        if ctx.quick {
            for id in ids {
                out.claims.push(Claim::not_run(
                    id,
                    study,
                    serde_json::json!(0.43),
                    "s",
                    format!(
                        "a scan of [0, {}] s in {} steps with bisections (≈ 70 runs of 20 s): paper's resolution only (--full)",
                        PREDICTOR_OPTS.d_max, PREDICTOR_OPTS.scan_intervals
                    ),
                ));
            }
            return;
        }
        let scan = match fixed_arm(&[]).and_then(|sc| predictor_scan(&sc, &PREDICTOR_OPTS)) {
            Ok(s) => s,
            Err(e) => {
                for id in ids {
                    out.claims.push(Claim::qualitative(
                        id,
                        study,
                        "measured",
                        "error",
                        false,
                        e.clone(),
                    ));
                }
                return;
            }
        };
        let fmt = |v: &[f64]| {
            let items: Vec<String> = v.iter().map(|d| format!("{d:.2}")).collect();
            format!("[{}]", items.join(", "))
        };
        let grid = format!(
            "predictor delay = input delay; scan of [0, {}] s in {} steps, bisection to {} s",
            PREDICTOR_OPTS.d_max, PREDICTOR_OPTS.scan_intervals, PREDICTOR_OPTS.tol
        );
        let stiff = if scan.stiff_reruns.is_empty() {
            String::new()
        } else {
            format!(
                "; delays rerun with Rodas4 after the explicit run exhausted {PREDICTOR_MAX_STEPS} steps: {}",
                fmt(&scan.stiff_reruns)
            )
        };
        let onset = scan
            .growth_onset
            .map_or("none on the grid".into(), |d| format!("{d:.4} s"));
        let critical = scan
            .critical
            .map_or(format!("above {} s", PREDICTOR_OPTS.d_max), |d| {
                format!("{d:.4} s")
            });
        out.claims.push(Claim::numeric(
            ids[0],
            study,
            "s",
            Criterion::Within {
                paper: 0.43,
                tol: 0.005,
            },
            scan.critical.unwrap_or(f64::INFINITY),
            format!(
                "largest input delay below the first loss of ‖q_a‖∞ < 10 on [0, 20] s, {grid}; the error oscillation already stops decaying at {onset} (sec3.1-growth-onset-predictor); above the first loss the arm swings by several rad and the bound holds again at grid delays {}{stiff}",
                fmt(&scan.bounded_again)
            ),
        )
        .when_not_finite(&format!(
            "bounded at every delay up to {} s",
            PREDICTOR_OPTS.d_max
        )));
        out.claims.push(Claim::numeric(
            ids[1],
            study,
            "s",
            Criterion::Within {
                paper: 0.43,
                tol: 0.005,
            },
            scan.growth_onset.unwrap_or(f64::INFINITY),
            format!(
                "smallest input delay at which the error peak-to-peak on [15, 20] s is not below that on [5, 10) s (the decay test of the fig3.x rows; a run settled below {SETTLED_PTP} rad counts as decaying), {grid}; the 10 rad bound is first lost above {critical}{stiff}"
            ),
        )
        .when_not_finite(&format!(
            "decaying at every delay up to {} s",
            PREDICTOR_OPTS.d_max
        )));
    }
}

/// Critical delays in milliseconds, one per Γ, as text ("1.20, 0.98 ms"; "none" for a failed
/// search).
fn delays_ms(d: &[f64]) -> String {
    let v: Vec<String> = d
        .iter()
        .map(|x| {
            if x.is_finite() {
                format!("{:.2}", x * 1e3)
            } else {
                "none".into()
            }
        })
        .collect();
    format!("{} ms", v.join(", "))
}

/// The critical-delay table of Fig 2.7 as text, one row per bandwidth.
fn table_ms(ks: &[f64], table: &[Vec<f64>]) -> String {
    ks.iter()
        .zip(table)
        .map(|(k, row)| format!("k = {k} rad/s: {}", delays_ms(row)))
        .collect::<Vec<_>>()
        .join("; ")
}

/// Scan of the predictor-delay variant: [0, 1] s, twice the scan range of the other variants.
const PREDICTOR_OPTS: CriticalDelayOptions = CriticalDelayOptions {
    d_max: 1.0,
    scan_intervals: 50,
    tol: 5e-4,
    bound: 10.0,
    horizon: 20.0,
    max_steps: SEARCH_MAX_STEPS,
};

const BANDWIDTHS: [f64; 7] = [10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0];

/// Fig 3.5: the LTI estimate τ_m (3.17)–(3.18) and the bandwidth sweep.
pub struct Fig3_5;

impl Study for Fig3_5 {
    fn id(&self) -> &'static str {
        "fig3.5"
    }

    fn title(&self) -> &'static str {
        "Fig 3.5 — LTI time-delay margin τ_m of the fixed-base arm"
    }

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let mut out = StudyOutput::default();
        let base = match fixed_arm(&[]) {
            Ok(s) => s,
            Err(e) => return StudyOutput::failed(study, "fig3.5-setup", &e),
        };
        let margin_of = |sc: &Scenario, form| {
            LtiLoop::from_scenario(sc, form)
                .and_then(|lp| lti_margin(&lp, &MarginOptions::default()).map(|m| (lp, m)))
                .map_err(|e| e.to_string())
        };
        let ((lp, ct), (_, tq)) = match (
            margin_of(&base, InputForm::ComputedTorque),
            margin_of(&base, InputForm::Torque),
        ) {
            (Ok(a), Ok(b)) => (a, b),
            (Err(e), _) | (_, Err(e)) => return StudyOutput::failed(study, "fig3.5-setup", &e),
        };
        let torque_note = format!(
            "with the (3.3) torque decomposition u_T = M(q)(A_m r + u); the arm geometry is not printed (ours: crates/plants/src/fixed_arm.rs), so L2 and these values are ours, not the paper's; with u applied as plain torque instead (the simulated loop uses (3.3)): ω_gc = {:.2} rad/s, β_σ = {:.2} dB, φ_m = {:.3} rad, τ_m = {:.4} s, but that linear loop is unstable without delay (rightmost pole {:.3} ± {:.3}i), so τ_m is no margin there",
            tq.omega_gc_rad_s.unwrap_or(f64::NAN),
            tq.beta_sigma_db,
            tq.phi_m_rad,
            tq.tau_m_s.unwrap_or(f64::NAN),
            tq.nominal_spectral_abscissa,
            tq.nominal_rightmost_im
        );
        let rows: [(&str, &str, f64, f64, f64); 4] = [
            (
                "fig3.5-omega-gc",
                "rad/s",
                22.0,
                1.0,
                ct.omega_gc_rad_s.unwrap_or(f64::NAN),
            ),
            ("fig3.5-beta-sigma", "dB", -1.28, 0.1, ct.beta_sigma_db),
            ("fig3.5-phi-m", "rad", 0.892, 0.01, ct.phi_m_rad),
            (
                "fig3.5-tau-m",
                "s",
                0.041,
                0.001,
                ct.tau_m_s.unwrap_or(f64::NAN),
            ),
        ];
        for (id, unit, paper, tol, measured) in rows {
            out.claims.push(Claim::numeric(
                id,
                study,
                unit,
                Criterion::Within { paper, tol },
                measured,
                torque_note.clone(),
            ));
        }
        let omegas = sigma_grid();
        match lacs_analysis::lti_margin::sigma_curves(&lp, &omegas) {
            Ok(curves) => {
                let (top, mid) = fig_3_5_sigma_panels(&curves, &ct);
                out.figures.push(StudyFigure {
                    file_name: "fig3_5_sigma.svg".into(),
                    caption: "Fig 3.5 (upper panels): singular values of L_o(jω) with ω_gc, and of I + L_o⁻¹(jω) with β_σ; bandwidth 20, torque decomposition (3.3).".into(),
                    figure: Figure {
                        title: "Fig 3.5 — fixed-base arm, bandwidth 20 rad/s".into(),
                        panels: vec![top, mid],
                    },
                });
            }
            Err(e) => return StudyOutput::failed(study, "fig3.5-setup", &e.to_string()),
        }
        // bandwidth sweep
        let mut tau_ct = Vec::new();
        let mut exact_ct = Vec::new();
        let mut sim = Vec::new();
        for bw in BANDWIDTHS {
            let mut sc = base.clone();
            sc.controller.filter = FilterSpec::FirstOrder { bandwidth: bw };
            let m = match margin_of(&sc, InputForm::ComputedTorque) {
                Ok((_, m)) => m,
                Err(e) => return StudyOutput::failed(study, "fig3.5-setup", &e),
            };
            tau_ct.push(m.tau_m_s.unwrap_or(f64::NAN));
            if !ctx.quick {
                let opts = DelayMarginOptions {
                    tau_max_s: 0.5,
                    scan_intervals: 25,
                    tol_s: 1e-4,
                    n_collocation: 16,
                };
                exact_ct.push(
                    LtiLoop::from_scenario(&sc, InputForm::ComputedTorque)
                        .and_then(|lp| lti_delay_margin(&lp, &opts))
                        .ok()
                        .flatten()
                        .unwrap_or(f64::NAN),
                );
                sim.push(
                    critical_delay(&sc, &SIM_OPTS)
                        .map(|c| c.critical_delay_s)
                        .unwrap_or(f64::NAN),
                );
            }
        }
        let fmt = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:.4}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut panel = Panel::new(
            "Critical delay vs filter bandwidth",
            "bandwidth (rad/s)",
            "delay (s)",
        );
        panel.series.push(Series::new(
            "τ_m (LTI estimate, (3.3) form)",
            BANDWIDTHS.to_vec(),
            tau_ct.clone(),
            LineStyle::Markers,
        ));
        if ctx.quick {
            out.claims.push(Claim::not_run(
                "fig3.5-tau-m-below-simulated",
                study,
                serde_json::json!("τ_m < simulated critical delay for every bandwidth 10…40"),
                "",
                format!(
                    "simulated critical delays not run at reduced resolution; τ_m at bandwidths {BANDWIDTHS:?}: {}",
                    fmt(&tau_ct)
                ),
            ));
        } else {
            panel.series.push(Series::new(
                "exact delay margin of the linear loop",
                BANDWIDTHS.to_vec(),
                exact_ct.clone(),
                LineStyle::Markers,
            ));
            panel.series.push(Series::new(
                "critical delay by simulation (our loop)",
                BANDWIDTHS.to_vec(),
                sim.clone(),
                LineStyle::Markers,
            ));
            let holds = tau_ct.iter().zip(&sim).all(|(t, s)| t < s);
            out.claims.push(Claim::qualitative(
                "fig3.5-tau-m-below-simulated",
                study,
                "τ_m < simulated critical delay for every bandwidth 10…40",
                &format!("τ_m {}; simulated {}", fmt(&tau_ct), fmt(&sim)),
                holds,
                format!(
                    "bandwidths {BANDWIDTHS:?}; exact delay margins of the (3.3)-form linear loop {}; τ_m below them at every bandwidth: {}",
                    fmt(&exact_ct),
                    tau_ct.iter().zip(&exact_ct).all(|(t, e)| t < e)
                ),
            ));
        }
        out.figures.push(StudyFigure {
            file_name: "fig3_5_bandwidth.svg".into(),
            caption: "Fig 3.5 (lower panel): τ_m and critical delays against the filter bandwidth."
                .into(),
            figure: Figure {
                title: "Fig 3.5 — bandwidth sweep".into(),
                panels: vec![panel],
            },
        });
        out.text = "L_o(s) = (I − C)⁻¹C(I − L̄H̄)B of the fixed arm linearised about q_d = (1, 1, 1) (Jacobians by central differences of the plant), evaluated on 1200 log-spaced frequencies in [1e-2, 1e4] rad/s with refinement; SVDs by faer.".into();
        out
    }
}

/// The frequency grid of the Fig 3.5 plots (rad/s).
fn sigma_grid() -> Vec<f64> {
    (0..400)
        .map(|k| 10f64.powf(-1.0 + 4.0 * k as f64 / 399.0))
        .collect()
}

/// Fig 2.7: critical delay of the ship arm against Γ for k = 10…40 and the model-reference form.
pub struct Fig2_7;

impl Study for Fig2_7 {
    fn id(&self) -> &'static str {
        "fig2.7"
    }

    fn title(&self) -> &'static str {
        "Fig 2.7 — ship arm: critical delay against the adaptive gain"
    }

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let mut out = StudyOutput::default();
        let claims = [
            (
                "fig2.7-model-reference-1e-3",
                "model-reference d_crit ≈ 1e-3 for all Γ",
            ),
            (
                "fig2.7-filtered-not-decaying",
                "filtered d_crit well above zero and not decaying as Γ grows",
            ),
            ("fig2.7-larger-k-smaller-dcrit", "larger k → smaller d_crit"),
            (
                "fig2.7-model-reference-1e-3-largest-bounded",
                "model-reference d_crit ≈ 1e-3 for all Γ",
            ),
        ];
        let not_run = |out: &mut StudyOutput, note: &str| {
            for (id, statement) in claims {
                out.claims.push(Claim::not_run(
                    id,
                    study,
                    serde_json::json!(statement),
                    "s",
                    note,
                ));
            }
        };
        if ctx.quick {
            not_run(
                &mut out,
                "the ship-arm sweep takes about 16 min of two cores: not run at reduced resolution (the full 52-point sweep, its commands and results are in docs/chapter2.md)",
            );
            return out;
        }
        let base = match lacs_scenario::load("ship-step", &["simulation.horizon_s=20.0".into()]) {
            Ok(s) => s,
            Err(e) => return StudyOutput::failed(study, "fig2.7-setup", &e.to_string()),
        };
        // probe: one run at zero delay must complete before a sweep is worth starting
        let probe = match run(&base) {
            Ok(r) => r,
            Err(e) => return StudyOutput::failed(study, "fig2.7-setup", &e),
        };
        if !matches!(probe.outcome, Outcome::Completed) {
            not_run(
                &mut out,
                &format!(
                    "a single ship-step run at zero delay did not complete ({}, {} accepted steps), so critical delays cannot be measured yet",
                    probe.outcome, probe.stats.accepted
                ),
            );
            return out;
        }
        let gammas = [1e2, 1e4, 1e6, 1e8];
        let ks = [10.0, 20.0, 30.0, 40.0];
        let opts = CriticalDelayOptions {
            d_max: 0.1,
            scan_intervals: 20,
            tol: 5e-4,
            bound: 10.0,
            horizon: 20.0,
            max_steps: SEARCH_MAX_STEPS,
        };
        let mut panel = Panel::new("d_crit vs Γ", "Γ", "d_crit (s)");
        panel.log_x = true;
        let mut table: Vec<Vec<f64>> = Vec::new();
        // runs that ran out of step budget inside the bound (they count as unstable), and
        // searches whose scan found the loop bounded again above its first loss
        let (mut exhausted, mut non_monotone) = (0, 0);
        // both readings of Sec 2.5.5: (first loss of boundedness, largest bounded delay)
        let mut tally = |found: Result<CriticalDelay, CriticalDelayError>| {
            found.map_or((f64::NAN, f64::NAN), |c| {
                exhausted += c.budget_exhausted();
                non_monotone += usize::from(c.non_monotone);
                (c.critical_delay_s, c.largest_bounded_delay_s)
            })
        };
        let searches = ks.len() * gammas.len() + gammas.len();
        let mut done = 0;
        // each bandwidth's row is continued along Γ from its scanned first point, as
        // `lacs sweep --continuation` does: the first loss of boundedness is what the row reports
        for k in ks {
            let mut row: Vec<f64> = Vec::new();
            for g in gammas {
                let mut sc = base.clone();
                sc.controller.gamma = g;
                sc.controller.a_sp = None;
                sc.controller.filter = FilterSpec::FirstOrder { bandwidth: k };
                let found = match row.last() {
                    Some(&previous) if previous.is_finite() => {
                        critical_delay_near(&sc, &opts, previous)
                    }
                    _ => critical_delay(&sc, &opts),
                };
                row.push(tally(found).0);
                done += 1;
                ctx.tick(done, searches);
            }
            panel.series.push(Series::new(
                format!("k = {k}"),
                gammas.to_vec(),
                row.clone(),
                LineStyle::Markers,
            ));
            table.push(row);
        }
        let mr_opts = CriticalDelayOptions {
            d_max: 0.01,
            tol: 5e-5,
            ..opts
        };
        let mr_base = match lacs_scenario::load(
            "ship-step",
            &[
                "simulation.horizon_s=20.0".into(),
                "controller.variant=\"model-reference\"".into(),
            ],
        ) {
            Ok(s) => s,
            Err(e) => return StudyOutput::failed(study, "fig2.7-setup", &e.to_string()),
        };
        let mr_both: Vec<(f64, f64)> = gammas
            .iter()
            .map(|&g| {
                let mut sc = mr_base.clone();
                sc.controller.gamma = g;
                sc.controller.a_sp = None;
                let d = tally(critical_delay(&sc, &mr_opts));
                done += 1;
                ctx.tick(done, searches);
                d
            })
            .collect();
        let mr: Vec<f64> = mr_both.iter().map(|d| d.0).collect();
        panel.series.push(Series::new(
            "model reference",
            gammas.to_vec(),
            mr.clone(),
            LineStyle::Markers,
        ));
        let mr_largest: Vec<f64> = mr_both.iter().map(|d| d.1).collect();
        panel.series.push(Series::new(
            "model reference, largest bounded delay",
            gammas.to_vec(),
            mr_largest.clone(),
            LineStyle::Markers,
        ));
        let note = format!(
            "Γ ∈ {gammas:?}, k ∈ {ks:?}; the filtered rows continued along Γ from a scan at Γ = {:e}; {exhausted} run(s) exhausted the step budget inside the bound and count as unstable; {non_monotone} search(es) non-monotone (bounded again above the first loss)",
            gammas[0]
        );
        const FIRST_LOSS: &str = "d_crit is the first loss of boundedness: the largest delay below which every scanned delay keeps ‖q_a‖∞ < 10";
        const LARGEST_BOUNDED: &str = "d_crit is the text's \"largest value of d for which ‖q_a‖∞ < 10 on [0, 20]\": the upper edge of the highest bounded pocket, above the first loss when the scan is non-monotone";
        let near_1ms = |d: &[f64]| d.iter().all(|d| *d > 2e-4 && *d < 5e-3);
        out.claims.push(
            Claim::qualitative(
                claims[0].0,
                study,
                claims[0].1,
                &delays_ms(&mr),
                near_1ms(&mr),
                note.clone(),
            )
            .reading(FIRST_LOSS),
        );
        out.claims.push(
            Claim::qualitative(
                claims[3].0,
                study,
                claims[3].1,
                &delays_ms(&mr_largest),
                near_1ms(&mr_largest),
                note.clone(),
            )
            .reading(LARGEST_BOUNDED),
        );
        let filt_ok = table
            .iter()
            .all(|row| row.iter().all(|d| *d > 5e-3) && row[row.len() - 1] >= 0.5 * row[0]);
        out.claims.push(Claim::qualitative(
            claims[1].0,
            study,
            claims[1].1,
            &table_ms(&ks, &table),
            filt_ok,
            note.clone(),
        ));
        let mono = (0..gammas.len()).all(|j| table.windows(2).all(|w| w[1][j] <= w[0][j]));
        out.claims.push(Claim::qualitative(
            claims[2].0,
            study,
            claims[2].1,
            &table_ms(&ks, &table),
            mono,
            note,
        ));
        out.figures.push(StudyFigure {
            file_name: "fig2_7.svg".into(),
            caption: "Fig 2.7: critical delay of the ship arm against Γ (coarse grid).".into(),
            figure: Figure {
                title: "Fig 2.7".into(),
                panels: vec![panel],
            },
        });
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sec 3.1, Fig 3.3: with the predictor delayed by the input delay the fixed arm tolerates
    /// far more than 0.07 s (paper: up to 0.43 s). Three points of the scan: at 0.40 s the
    /// oscillation decays, at 0.52 s it no longer decays but stays below 10 rad, at 0.56 s the
    /// 10 rad bound is lost.
    #[test]
    fn predictor_delay_scan_points() {
        let base = fixed_arm(&[]).unwrap();
        let mut stiff = Vec::new();
        let at = |d: f64, stiff: &mut Vec<f64>| predictor_run(&base, d, &PREDICTOR_OPTS, stiff);
        assert_eq!(at(0.40, &mut stiff).unwrap(), (true, true));
        assert_eq!(at(0.52, &mut stiff).unwrap(), (true, false));
        assert!(!at(0.56, &mut stiff).unwrap().0);
    }

    #[test]
    fn bisection_brackets_the_switch() {
        let (lo, hi) = bisect(0.0, 1.0, 1e-3, |d| Ok(d < 0.3141)).unwrap();
        assert!(lo < 0.3141 && 0.3141 <= hi && hi - lo <= 1e-3, "{lo} {hi}");
    }
}
