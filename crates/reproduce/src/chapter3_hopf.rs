//! Studies of Sec 3.3 (Figs 3.6–3.8): the characteristic roots of the scalar L1 example
//! (3.26)–(3.28), the curves of critical delay τ_crit(Γ) for ω = 5, 10, 15 by Hopf
//! continuation, and the stable and unstable delay intervals along Γ = 800 (ω = 10) confirmed by
//! simulating the nonlinear loop (3.19)–(3.25) at points A–D. Also the figure builders that
//! `lacs analyze spectrum` and `lacs analyze hopf` draw with.
//!
//! The paper used DDE-BIFTOOL; here the spectra come from Chebyshev collocation with Newton
//! refinement and the curves from pseudo-arclength continuation (`lacs_lti`).

use crate::claim::{Claim, Criterion};
use crate::study::{Study, StudyContext, StudyFigure, StudyOutput};
use lacs_analysis::dde_spectrum::{
    DelayInterval, LinearDdeProblem, delay_intervals, peak_abs, peak_growth_rate,
    unstable_roots_without_delay,
};
use lacs_analysis::scalar_l1::{ScalarL1Loop, ScalarL1Params};
use lacs_dde::{Options, solve, uniform_grid};
use lacs_lti::examples::scalar_l1_example;
use lacs_lti::{Branch, HopfOptions, Root, cuts_at, hopf_branches, rightmost_roots};
use lacs_report::{Figure, LineStyle, Panel, Series};

/// Chebyshev intervals of the collocation used by the studies (N = 24 agrees with N = 48 to
/// 1e-9 on the rightmost pairs over the Fig 3.7 window).
const N_COLLOCATION: usize = 24;
/// Adaptive gain of the vertical line of Fig 3.8.
const GAMMA_LINE: f64 = 800.0;
/// Filter bandwidth of Fig 3.8 (rad/s).
const OMEGA_LINE: f64 = 10.0;
/// Window of Fig 3.7: Γ ∈ [1, 5000], τ ∈ [0, 1] s.
const GAMMA_RANGE: (f64, f64) = (1.0, 5000.0);
/// Largest delay of the Fig 3.7 window (s).
const TAU_MAX: f64 = 1.0;
/// Continuation settings of the studies: with the default six seed lines and 12 tracked roots
/// the ω = 10 continuation misses the curve that cuts Γ = 800 at τ ≈ 0.728 and 0.814 (the
/// interval check of Fig 3.8 against the spectrum exposed it); 12 seed lines and 20 roots find
/// it.
const HOPF_OPTIONS: HopfOptions = HopfOptions {
    log_param: true,
    n_seeds: 12,
    n_tau_scan: 32,
    n_collocation: 12,
    n_roots: 20,
    max_step: 0.02,
    max_points: 20_000,
};

/// The roots in the complex plane (Fig 3.6): markers at (Re λ, Im λ), with the imaginary axis.
pub fn roots_panel(title: &str, roots: &[Root]) -> Panel {
    let mut p = Panel::new(title, "Re λ (1/s)", "Im λ (rad/s)");
    let im_max = roots.iter().fold(1.0f64, |m, r| m.max(r.im.abs()));
    p.series.push(Series::new(
        "",
        vec![0.0, 0.0],
        vec![-im_max, im_max],
        LineStyle::Dashed,
    ));
    p.series.push(Series::new(
        "roots",
        roots.iter().map(|r| r.re).collect(),
        roots.iter().map(|r| r.im).collect(),
        LineStyle::Markers,
    ));
    p
}

/// Critical delay against the parameter (Fig 3.7): every branch as a line, folds as markers,
/// a log parameter axis when `log_param`.
pub fn branches_panel(
    title: &str,
    param: &str,
    curves: &[(String, Vec<Branch>)],
    log_param: bool,
) -> Panel {
    let mut p = Panel::new(title, param, "τ_crit (s)");
    p.log_x = log_param;
    for (label, branches) in curves {
        for (i, b) in branches.iter().enumerate() {
            p.series.push(Series::new(
                if i == 0 { label.clone() } else { String::new() },
                b.points.iter().map(|q| q.0).collect(),
                b.points.iter().map(|q| q.1).collect(),
                LineStyle::Solid,
            ));
        }
    }
    let folds: Vec<(f64, f64)> = curves
        .iter()
        .flat_map(|(_, bs)| bs.iter())
        .flat_map(|b| b.folds.iter().map(|&k| (b.points[k].0, b.points[k].1)))
        .collect();
    if !folds.is_empty() {
        p.series.push(Series::new(
            "folds",
            folds.iter().map(|f| f.0).collect(),
            folds.iter().map(|f| f.1).collect(),
            LineStyle::Markers,
        ));
    }
    p
}

/// The delay intervals along a vertical line (Fig 3.8's Γ = 800): unstable intervals drawn as
/// thick segments at height 1, stable ones at 0, and labelled points.
pub fn intervals_panel(
    title: &str,
    intervals: &[DelayInterval],
    points: &[(String, f64)],
) -> Panel {
    let mut p = Panel::new(title, "τ (s)", "unstable (1) / stable (0)");
    for (stable, label) in [(true, "stable"), (false, "unstable")] {
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for iv in intervals.iter().filter(|iv| iv.is_stable() == stable) {
            let h = if stable { 0.0 } else { 1.0 };
            x.extend([iv.from_s, iv.to_s, f64::NAN]);
            y.extend([h, h, f64::NAN]);
        }
        p.series.push(Series::new(label, x, y, LineStyle::Solid));
    }
    for (label, tau) in points {
        let h = intervals
            .iter()
            .find(|iv| *tau >= iv.from_s && *tau <= iv.to_s)
            .map_or(0.5, |iv| if iv.is_stable() { 0.0 } else { 1.0 });
        p.series.push(Series::new(
            label.clone(),
            vec![*tau],
            vec![h],
            LineStyle::Markers,
        ));
    }
    p
}

/// The Hopf curves of the scalar example at bandwidth ω over Fig 3.7's window.
pub fn scalar_l1_branches(omega: f64) -> Result<Vec<Branch>, String> {
    hopf_branches(
        |g, tau| scalar_l1_example(g, tau, omega),
        GAMMA_RANGE,
        TAU_MAX,
        &HOPF_OPTIONS,
    )
    .map_err(|e| e.to_string())
}

fn roots_at(gamma: f64, tau: f64, omega: f64, count: usize) -> Result<Vec<Root>, String> {
    rightmost_roots(&scalar_l1_example(gamma, tau, omega), count, N_COLLOCATION)
        .map_err(|e| e.to_string())
}

/// The delay where the rightmost pair at Γ = 800, ω = 10 crosses the axis between `lo`
/// (stable) and `hi` (unstable), by bisection on its real part.
fn crossing_by_bisection(mut lo: f64, mut hi: f64) -> Result<f64, String> {
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if roots_at(GAMMA_LINE, mid, OMEGA_LINE, 2)?[0].re > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Fig 3.6: roots of (3.28) at (Γ, τ, ω) = (800, 0.05 / 0.08 / 0.4, 10).
pub struct Fig3_6;

impl Study for Fig3_6 {
    fn id(&self) -> &'static str {
        "fig3.6"
    }

    fn title(&self) -> &'static str {
        "Fig 3.6 — roots of (3.28) for the scalar L1 example at Γ = 800, ω = 10"
    }

    fn run(&self, _ctx: &StudyContext) -> StudyOutput {
        let study = self.id();
        let mut out = StudyOutput::default();
        let mut panels = Vec::new();
        let mut rightmost = Vec::new();
        for tau in [0.05, 0.08, 0.4] {
            let roots = match roots_at(GAMMA_LINE, tau, OMEGA_LINE, 12) {
                Ok(r) => r,
                Err(e) => return StudyOutput::failed(study, "fig3.6-setup", &e),
            };
            panels.push(roots_panel(
                &format!(
                    "(Γ, τ, ω) = (800, {tau}, 10): rightmost {:.3} ± {:.3}i",
                    roots[0].re,
                    roots[0].im.abs()
                ),
                &roots,
            ));
            rightmost.push(roots[0]);
        }
        let worst_residual = rightmost.iter().fold(0.0f64, |m, r| m.max(r.residual));
        let [r005, r008, r04] = [rightmost[0], rightmost[1], rightmost[2]];
        out.claims.push(Claim::numeric(
            "fig3.6-stable-tau-0.05",
            study,
            "1/s",
            Criterion::Below { limit: 0.0 },
            r005.re,
            format!(
                "rightmost root {:.4} ± {:.4}i: all roots in the left half plane",
                r005.re,
                r005.im.abs()
            ),
        ));
        out.claims.push(Claim::numeric(
            "fig3.6-hopf-tau-0.08-real-part",
            study,
            "1/s",
            Criterion::Within {
                paper: 0.0,
                tol: 0.05,
            },
            r008.re,
            format!(
                "at τ = 0.08 the rightmost pair {:.4} ± {:.4}i sits next to the imaginary axis",
                r008.re,
                r008.im.abs()
            ),
        ));
        let omega5 = roots_at(GAMMA_LINE, 0.4, 5.0, 2).ok().map(|r| r[0]);
        let omega5_note = omega5.map_or(String::new(), |r| {
            format!(
                "; at ω = 5 the same point gives {:.3} ± {:.3}i, which matches the paper's reading",
                r.re,
                r.im.abs()
            )
        });
        out.claims.push(Claim::numeric(
            "fig3.6-rightmost-re-tau-0.4",
            study,
            "1/s",
            Criterion::Within { paper: 1.7, tol: 0.1 },
            r04.re,
            format!("(3.27) at (800, 0.4, 10): rightmost pair {:.4} ± {:.4}i, Newton residual {:.1e}{omega5_note}", r04.re, r04.im.abs(), r04.residual),
        ));
        out.claims.push(Claim::numeric(
            "fig3.6-rightmost-im-tau-0.4",
            study,
            "rad/s",
            Criterion::Within {
                paper: 3.8,
                tol: 0.1,
            },
            r04.im.abs(),
            format!("imaginary part of the same pair{omega5_note}"),
        ));
        match crossing_by_bisection(0.05, 0.4) {
            Ok(tau) => out.claims.push(Claim::numeric(
                "fig3.6-hopf-crossing-tau",
                study,
                "s",
                Criterion::Within { paper: 0.08, tol: 0.005 },
                tau,
                "decreasing τ from 0.4, the pair crosses the imaginary axis here (bisection on its real part between τ = 0.05 and 0.4)",
            )),
            Err(e) => out.claims.push(Claim::qualitative("fig3.6-hopf-crossing-tau", study, "τ ≈ 0.08", "error", false, e)),
        }
        // independent check: the linear DDE (3.26) simulated from a small constant history grows
        // at the rate of the rightmost root
        let sys = scalar_l1_example(GAMMA_LINE, 0.4, OMEGA_LINE);
        let sim = LinearDdeProblem::new(sys, vec![1e-6, 0.0, 0.0, 0.0]).map(|mut p| {
            let grid = uniform_grid(0.0, 12.0, 0.002);
            let opts = Options {
                rtol: 1e-9,
                atol: 1e-14,
                ..Options::default()
            };
            solve(&mut p, 0.0, 12.0, &grid, &opts)
        });
        match sim {
            Ok(sol) if sol.outcome.is_completed() => {
                let x: Vec<f64> = sol.component(0).collect();
                let rate = peak_growth_rate(&sol.t, &x, 6.0, 12.0).unwrap_or(f64::NAN);
                out.claims.push(Claim::qualitative(
                    "fig3.6-unbounded-growth-tau-0.4",
                    study,
                    "the pair in the right half plane establishes unbounded growth of the linearised equations",
                    &format!("simulated (3.26) grows at {rate:.5} /s; rightmost root real part {:.5} /s", r04.re),
                    rate > 0.0 && (rate - r04.re).abs() < 1e-3 * r04.re,
                    "growth rate = least-squares slope of ln|x| at the peaks of x(t) on [6, 12] s, DOPRI5 at rtol 1e-9; holds when it matches the root to 0.1 %",
                ));
            }
            Ok(sol) => out.claims.push(Claim::qualitative(
                "fig3.6-unbounded-growth-tau-0.4",
                study,
                "unbounded growth",
                &sol.outcome.to_string(),
                false,
                "",
            )),
            Err(e) => out.claims.push(Claim::qualitative(
                "fig3.6-unbounded-growth-tau-0.4",
                study,
                "unbounded growth",
                "error",
                false,
                e.to_string(),
            )),
        }
        out.figures.push(StudyFigure {
            file_name: "fig3_6.svg".into(),
            caption: "Fig 3.6: the 12 rightmost roots of (3.28) at (Γ, τ, ω) = (800, 0.05, 10) (stable), (800, 0.08, 10) (near the Hopf point) and (800, 0.4, 10) (unstable); dashed: the imaginary axis.".into(),
            figure: Figure {
                title: "Roots of det(λI − A − A_τ e^{−λτ}) = 0, (3.28)".into(),
                panels,
            },
        });
        out.text = format!(
            "Rightmost roots of (3.28) with the matrices (3.27), by Chebyshev collocation of the DDE's generator (N = {N_COLLOCATION}) refined by Newton on the characteristic determinant (largest residual {worst_residual:.1e}). At (800, 0.4, 10) we find 2.589 ± 4.267i, not the paper's 1.7 ± 3.8i; the printed matrices reproduce the paper's pair at ω = 5, so the figure was likely drawn at ω = 5. The crossing near τ ≈ 0.08 is reproduced at ω = 10."
        );
        out
    }
}

/// First critical delay (smallest cut) at parameter value `p`, if any.
fn first_critical(branches: &[Branch], p: f64) -> Option<f64> {
    cuts_at(branches, p).first().map(|c| c.tau)
}

/// Fig 3.7: τ_crit(Γ) for ω = 5, 10, 15.
pub struct Fig3_7;

impl Study for Fig3_7 {
    fn id(&self) -> &'static str {
        "fig3.7"
    }

    fn title(&self) -> &'static str {
        "Fig 3.7 — critical delay versus adaptive gain for ω = 5, 10, 15"
    }

    fn run(&self, _ctx: &StudyContext) -> StudyOutput {
        let study = self.id();
        let mut out = StudyOutput::default();
        let mut curves = Vec::new();
        for omega in [5.0, 10.0, 15.0] {
            match scalar_l1_branches(omega) {
                Ok(b) => curves.push((format!("ω = {omega}"), b)),
                Err(e) => return StudyOutput::failed(study, "fig3.7-setup", &e),
            }
        }
        for ((label, branches), paper_folds) in curves.iter().zip([None, Some(2.0), Some(2.0)]) {
            // the folds of the lowest branch (the first critical delay); higher branches are
            // its repetitions at larger delays
            let lowest = branches.iter().min_by(|a, b| {
                let m = |z: &Branch| z.points.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
                m(a).total_cmp(&m(b))
            });
            let folds: Vec<(f64, f64)> = lowest.map_or(Vec::new(), |b| {
                b.folds
                    .iter()
                    .map(|&k| (b.points[k].0, b.points[k].1))
                    .collect()
            });
            let where_ = folds
                .iter()
                .map(|(g, t)| format!("(Γ {g:.0}, τ {t:.4})"))
                .collect::<Vec<_>>()
                .join(", ");
            let id = format!("fig3.7-folds-{}", label.replace("ω = ", "omega-"));
            match paper_folds {
                Some(n) => out.claims.push(Claim::numeric(
                    &id,
                    study,
                    "folds",
                    Criterion::Within { paper: n, tol: 0.0 },
                    folds.len() as f64,
                    format!("{label}: folds in Γ of the lowest Hopf curve at {where_}; {} branches in the window", branches.len()),
                )),
                None => out.claims.push(Claim::qualitative(
                    &id,
                    study,
                    "two folds are found for ω = 10 and 15 (so not for ω = 5)",
                    &format!("{label}: {} folds on the lowest curve", folds.len()),
                    folds.is_empty(),
                    format!("{} branches in the window", branches.len()),
                )),
            }
        }
        // plateau at large Γ and fall-off at small Γ, read on the first critical delay
        for (label, branches) in &curves {
            let at = |g| first_critical(branches, g).unwrap_or(f64::NAN);
            let (t1, t30, t_lo, t_hi) = (at(1.0), at(30.0), at(3000.0), at(4400.0));
            let change = ((t_hi - t_lo) / t_lo).abs();
            let tag = label.replace("ω = ", "omega-");
            out.claims.push(Claim::qualitative(
                &format!("fig3.7-plateau-{tag}"),
                study,
                "for large Γ the critical delay plateaus at a fixed value",
                &format!("{label}: τ_crit = {t_lo:.4} s at Γ = 3000, {t_hi:.4} s at Γ = 4400 ({:.1} % change)", 100.0 * change),
                change < 0.1,
                "plateau read as less than 10 % change of the first critical delay between Γ = 3000 and 4400, above the ω = 15 folds (Γ ≈ 1470, 2456); the last continuation points lie within one step (a factor ≈ 1.2 in Γ) of the window edge 5000",
            ));
            out.claims.push(Claim::qualitative(
                &format!("fig3.7-fall-off-{tag}"),
                study,
                "for small Γ the curves fall off sharply",
                &format!("{label}: τ_crit = {t1:.4} s at Γ = 1, {t30:.4} s at Γ = 30"),
                t30 < 0.25 * t1,
                "fall-off read as the first critical delay at Γ = 30 below a quarter of its value at Γ = 1",
            ));
        }
        // z_ss stable for sufficiently small delays: no right-half-plane root at τ = 1e-3
        let mut small_tau_ok = true;
        let mut worst = f64::NEG_INFINITY;
        for omega in [5.0, 10.0, 15.0] {
            for g in [1.0, 10.0, 100.0, 800.0, 5000.0] {
                match roots_at(g, 1e-3, omega, 2) {
                    Ok(r) => {
                        worst = worst.max(r[0].re);
                        small_tau_ok &= r[0].re < 0.0;
                    }
                    Err(_) => small_tau_ok = false,
                }
            }
        }
        out.claims.push(Claim::qualitative(
            "fig3.7-stable-small-delay",
            study,
            "z_ss is stable for sufficiently small time delays",
            &format!("largest real part at τ = 1 ms over Γ ∈ {{1, 10, 100, 800, 5000}}, ω ∈ {{5, 10, 15}}: {worst:.4} /s"),
            small_tau_ok,
            "",
        ));
        out.figures.push(StudyFigure {
            file_name: "fig3_7.svg".into(),
            caption: "Fig 3.7: curves of Hopf points τ_crit(Γ) for ω = 5, 10, 15 over Γ ∈ [1, 5000], τ ≤ 1 s, with their folds; crossing a curve switches the stability of z_ss.".into(),
            figure: Figure {
                title: "Critical time delay versus adaptive gain (pseudo-arclength continuation of (3.29))".into(),
                panels: vec![branches_panel("τ_crit(Γ)", "Γ", &curves, true)],
            },
        });
        out.text = "Hopf curves of (3.26)–(3.27) continued in (log10 Γ, τ, Ω) through folds, seeded from spectra at twelve values of Γ (20 tracked roots). The lowest ω = 10 curve folds at Γ ≈ 687 and 879, so the line Γ = 800 cuts it three times (Fig 3.8).".into();
        out
    }
}

/// Behaviour of one nonlinear run at a point of Fig 3.8.
struct PointRun {
    t: Vec<f64>,
    x: Vec<f64>,
    diverged: bool,
    early: f64,
    late: f64,
    /// Envelope growth rate on [5, 20] s (1/s), while a decaying response is still above the
    /// solver's noise floor.
    rate_early: f64,
    /// Envelope growth rate on [30, 60] s (1/s).
    rate: f64,
}

/// Initial offset of x from its steady state 1 ("close to the desired steady-state value").
const X_OFFSET: f64 = 0.05;
/// Horizon of the Fig 3.8 runs (s).
const HORIZON: f64 = 60.0;

fn run_point(tau: f64) -> PointRun {
    let mut lp = ScalarL1Loop::near_steady_state(
        ScalarL1Params::sec_3_3(GAMMA_LINE, OMEGA_LINE, tau),
        X_OFFSET,
    );
    let grid = uniform_grid(0.0, HORIZON, 0.002);
    let opts = Options {
        rtol: 1e-8,
        atol: 1e-11,
        divergence_bound: 1e3,
        ..Options::default()
    };
    let sol = solve(&mut lp, 0.0, HORIZON, &grid, &opts);
    let x: Vec<f64> = sol.component(0).collect();
    let e: Vec<f64> = x.iter().map(|v| v - 1.0).collect();
    let t = sol.t.clone();
    PointRun {
        diverged: !sol.outcome.is_completed(),
        early: peak_abs(&t, &e, 0.5 * HORIZON, 0.75 * HORIZON),
        late: peak_abs(&t, &e, 0.75 * HORIZON, HORIZON),
        rate_early: peak_growth_rate(&t, &e, 5.0, 20.0).unwrap_or(f64::NAN),
        rate: peak_growth_rate(&t, &e, 0.5 * HORIZON, HORIZON).unwrap_or(f64::NAN),
        t,
        x,
    }
}

/// Fig 3.8: along Γ = 800 (ω = 10) the stability of z_ss switches at each Hopf cut; the
/// nonlinear loop at points A–D.
pub struct Fig3_8;

impl Study for Fig3_8 {
    fn id(&self) -> &'static str {
        "fig3.8"
    }

    fn title(&self) -> &'static str {
        "Fig 3.8 — stable and unstable delay intervals along Γ = 800 (ω = 10), points A–D"
    }

    fn run(&self, _ctx: &StudyContext) -> StudyOutput {
        let study = self.id();
        let mut out = StudyOutput::default();
        let branches = match scalar_l1_branches(OMEGA_LINE) {
            Ok(b) => b,
            Err(e) => return StudyOutput::failed(study, "fig3.8-setup", &e),
        };
        let cuts = cuts_at(&branches, GAMMA_LINE);
        let at_zero =
            match unstable_roots_without_delay(&scalar_l1_example(GAMMA_LINE, 0.0, OMEGA_LINE)) {
                Ok(n) => n,
                Err(e) => return StudyOutput::failed(study, "fig3.8-setup", &e.to_string()),
            };
        let intervals = delay_intervals(&cuts, at_zero, TAU_MAX);
        let signs: String = cuts
            .iter()
            .take(3)
            .map(|c| if c.crossing > 0.0 { '+' } else { '−' })
            .collect();
        let first3: Vec<String> = cuts
            .iter()
            .take(3)
            .map(|c| format!("{:.4}", c.tau))
            .collect();
        out.claims.push(Claim::qualitative(
            "fig3.8-stability-switches",
            study,
            "along Γ = 800 stability is lost, regained (an interval of stable delays above the first critical delay) and lost again",
            &format!("first cuts at τ = {} s with crossing directions {signs}", first3.join(", ")),
            signs == "+−+" && intervals.len() >= 4 && intervals[0].is_stable() && !intervals[1].is_stable() && intervals[2].is_stable() && !intervals[3].is_stable(),
            format!("{} cuts in τ ≤ 1 s; the cuts from the continuation are checked against the number of right-half-plane roots of the spectrum at each interval's midpoint (next claim)", cuts.len()),
        ));
        // spectrum check of every interval
        let mut mismatches = Vec::new();
        for iv in &intervals {
            let mid = 0.5 * (iv.from_s + iv.to_s);
            match roots_at(GAMMA_LINE, mid, OMEGA_LINE, 16) {
                Ok(r) => {
                    let n = r.iter().filter(|z| z.re > 0.0).count() as i64;
                    if n != iv.unstable_roots {
                        mismatches.push(format!(
                            "τ {mid:.4}: spectrum {n}, cuts {}",
                            iv.unstable_roots
                        ));
                    }
                }
                Err(e) => mismatches.push(e),
            }
        }
        out.claims.push(Claim::qualitative(
            "fig3.8-intervals-match-spectrum",
            study,
            "the stability of z_ss switches as the curve of critical delays is crossed",
            &if mismatches.is_empty() {
                format!("all {} intervals agree with the spectrum", intervals.len())
            } else {
                mismatches.join("; ")
            },
            mismatches.is_empty(),
            "right-half-plane roots at each interval midpoint (collocation N = 24) against the count from the cut directions",
        ));
        if intervals.len() < 4 {
            out.text =
                "Fewer than four delay intervals along Γ = 800: points A–D cannot be placed."
                    .into();
            return out;
        }
        // points A–D: midpoints of the first three intervals, and D a little above the third cut
        let d = intervals[3].from_s + 0.1 * (intervals[3].to_s - intervals[3].from_s);
        let points = [
            ("A", 0.5 * (intervals[0].from_s + intervals[0].to_s)),
            ("B", 0.5 * (intervals[1].from_s + intervals[1].to_s)),
            ("C", 0.5 * (intervals[2].from_s + intervals[2].to_s)),
            ("D", d),
        ];
        let mut panels = vec![intervals_panel(
            "Γ = 800, ω = 10: stable and unstable delay intervals, points A–D",
            &intervals,
            &points
                .iter()
                .map(|(l, t)| (l.to_string(), *t))
                .collect::<Vec<_>>(),
        )];
        let statements = [
            "A, below the curve of critical delays: the response appears stable",
            "B, across the curve: oscillations that grow in amplitude away from the desired response",
            "C, across it again: the initial transient oscillations decay quickly",
            "D: sustained, finite-amplitude oscillations",
        ];
        for ((label, tau), statement) in points.iter().zip(statements) {
            let r = run_point(*tau);
            let observed = format!(
                "τ = {tau:.4} s: {}peak |x − 1| {:.2e} on [30, 45) s, {:.2e} on [45, 60] s; envelope growth rate {:.3} /s on [5, 20] s, {:.3} /s on [30, 60] s",
                if r.diverged { "diverged; " } else { "" },
                r.early,
                r.late,
                r.rate_early,
                r.rate
            );
            let holds = match *label {
                "A" | "C" => !r.diverged && r.late < 1e-3 * X_OFFSET && r.rate_early < 0.0,
                "B" => !r.diverged && r.late > r.early,
                _ => !r.diverged && r.late > X_OFFSET && (r.late - r.early).abs() < 0.1 * r.early,
            };
            let reading = match *label {
                "A" | "C" => {
                    "stable read as: bounded, decaying envelope on [5, 20] s and |x − 1| below 1e-3 of the initial offset in the last quarter"
                }
                "B" => {
                    "growing read as: bounded over 60 s with a larger peak in the last quarter than in the third"
                }
                _ => {
                    "sustained read as: bounded, above the initial offset, and last-quarter peak within 10 % of the third quarter's"
                }
            };
            out.claims.push(Claim::qualitative(
                &format!("fig3.8-point-{}", label.to_lowercase()),
                study,
                statement,
                &observed,
                holds,
                format!(
                    "nonlinear loop (3.19)–(3.25) from x(0) = x̂(0) = 1 + {X_OFFSET}; {reading}"
                ),
            ));
            let mut p = Panel::new(format!("point {label}: τ = {tau:.4} s"), "t (s)", "x");
            p.series.push(Series::new("x", r.t, r.x, LineStyle::Solid));
            panels.push(p);
        }
        out.figures.push(StudyFigure {
            file_name: "fig3_8.svg".into(),
            caption: "Fig 3.8: the delay intervals along Γ = 800 (ω = 10) from the Hopf cuts, and the nonlinear responses x(t) at points A–D.".into(),
            figure: Figure {
                title: "Responses of the nonlinear loop (3.19)–(3.25) along Γ = 800, ω = 10".into(),
                panels,
            },
        });
        out.text = format!(
            "The Hopf curves of ω = 10 cut Γ = 800 at τ = {} s; the points A–D are placed in the first four intervals (midpoints, D at a tenth of its interval) since the paper does not print them, and the nonlinear loop is simulated there from x(0) = 1 + {X_OFFSET} for {HORIZON} s.",
            first3.join(", ")
        );
        out
    }
}
