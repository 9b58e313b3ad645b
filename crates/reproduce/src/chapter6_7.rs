//! Studies of Secs 6.9 and 7.4 (Figs 6.4, 7.2, 7.3, 7.4) on the four Table 6.1 arms on one
//! ship, and the bandwidth trade-off of Sec 6.9 ("an increase in the filter bandwidth results
//! in improved synchronization performance … with a trade-off in the system robustness"); also
//! the trajectory table and figures of a network run, which `lacs run net-…` writes.
//!
//! Fig 6.3(a) is not printed: the synchronisation runs use the directed ring `fig6-3a`
//! (1 → 2 → 3 → 4 → 1). Figs 7.2–7.4 use `fig7-1a` (S_1 = {2, 4}, S_2 = {1, 4}, S_3 = {2},
//! S_4 = {3}, left null vector ∝ [1, 2, 3, 3]) and `fig7-1b` (node 4 leads).
//!
//! The text sets the filter bandwidth to "20 (Hz)"; SPEC 3 reads k = 20 rad/s. Each network
//! preset takes the reading under which it reaches its horizon: `net-sync` k = 20 rad/s (both
//! do), the consensus and leader presets 2π·20 rad/s. The studies run every preset at both
//! readings ([`SPEC3_K20`] sets the first), since the ship-arm consensus at k = 20 rad/s does not stay
//! bounded while at k = 2π·20 rad/s it does: the consensus reference loop (7.3)–(7.5) on these
//! heavy arms needs k ≈ 34 rad/s (`lacs_network::bandwidth`; see the claim notes).

use crate::claim::{Claim, Criterion};
use crate::study::{Study, StudyContext, StudyFigure, StudyOutput};
use lacs_network::bandwidth::{critical_bandwidth, scenario_reference};
use lacs_network::metrics::{PAPER_CONSENSUS, PAPER_PREDICTION};
use lacs_network::run::NetworkRun;
use lacs_network::{NetworkResult, NetworkScenario, network_conditions, run_network};
use lacs_report::csv_out::write_columns;
use lacs_report::mat::write_mat;
use lacs_report::{Figure, LineStyle, Panel, ReportError, Series};

/// The text's filter bandwidth, "20 (Hz)", in rad/s.
pub const BANDWIDTH_20_HZ_RAD_S: f64 = 2.0 * std::f64::consts::PI * 20.0;

/// The overrides of a consensus or leader preset (which run at 2π·20 rad/s) for SPEC 3's
/// reading k = 20 rad/s, with the default step cap of a network run.
pub const SPEC3_K20: [&str; 2] = [
    "controller.bandwidth_rad_s=20.0",
    "simulation.max_steps=400000",
];

/// [`SPEC3_K20`] as the override list [`lacs_scenario::load_network`] takes.
fn k20() -> Vec<String> {
    SPEC3_K20.iter().map(|s| s.to_string()).collect()
}

/// Step cap for the runs at k = 2π·20 rad/s. Some θ̂ or σ̂ rides its projection band
/// (‖·‖ > θ_b − ε, update outwards) in 98 % of the accepted Dormand–Prince steps of `net-sync`,
/// where the radial mode of Proj (2.33), about −Γ·2yᵀθ̂/(2εθ_b − ε²), is stiff and holds
/// explicit steps to ~1.5e-5 s (1.3–5.1 M steps per preset). The default `auto` solver hands
/// those steps to the Rosenbrock–W method on the loop's projection Jacobians and needs 0.44–1.43 M
/// attempted steps; the cap still leaves room for `simulation.solver="dormand-prince"`.
const STIFF_MAX_STEPS: usize = 6_000_000;

/// Our reading of "converge to synchronized trajectories" / "consensus": the largest pairwise
/// joint-angle difference over the last 5 s below 0.05 rad.
const SYNC_LIMIT_RAD: f64 = 0.05;

/// Our reading of "converge to the respective desired values": final |q − q_d| below 0.05 rad.
const FINAL_ERROR_LIMIT_RAD: f64 = 0.05;

/// Tolerance on the consensus configuration against the paper's printed values (rad).
const CONSENSUS_TOL_RAD: f64 = 0.05;

/// `trajectory.csv` of a network run: `t_s`, the desired angles `q_d{k}_rad`, then for every
/// arm i and joint k `arm{i}_q{k}_rad`, `arm{i}_r{k}_rad_s` (r = ė + λe) and `arm{i}_u{k}_N_m`.
///
/// # Errors
/// [`ReportError`] if the columns disagree in length.
pub fn network_trajectory_csv(res: &NetworkResult) -> Result<String, ReportError> {
    let (header, cols) = network_trajectory_table(res);
    write_columns(&header, &cols)
}

/// `trajectory.mat` of a network run: the columns of [`network_trajectory_csv`], one n×1
/// double variable each, named as the CSV header names it.
///
/// # Errors
/// [`ReportError`] if the columns disagree in length.
pub fn network_trajectory_mat(res: &NetworkResult) -> Result<Vec<u8>, ReportError> {
    let (header, cols) = network_trajectory_table(res);
    write_mat(&header, &cols)
}

/// The names and columns of a network run's trajectory table ([`NetworkRun::columns`]).
fn network_trajectory_table(res: &NetworkResult) -> (Vec<String>, Vec<Vec<f64>>) {
    res.run
        .columns()
        .into_iter()
        .map(|(name, c)| (name, c.to_vec()))
        .unzip()
}

fn joint_panels(run: &NetworkRun, what: &str, unit: &str, with_qd: bool) -> Vec<Panel> {
    let n = run.q_d.len();
    (0..n)
        .map(|k| {
            let mut p = Panel::new(
                format!("joint {}: {what}", k + 1),
                "t (s)",
                format!("{what}{} ({unit})", k + 1),
            );
            for i in 0..run.q.len() {
                let y = match what {
                    "u" => &run.u[i][k],
                    _ => &run.q[i][k],
                };
                p.series.push(Series::new(
                    format!("arm {}", i + 1),
                    run.t.clone(),
                    y.clone(),
                    LineStyle::Solid,
                ));
            }
            if with_qd {
                p.series.push(Series::new(
                    "q_d",
                    run.t.clone(),
                    run.q_d[k].clone(),
                    LineStyle::Dashed,
                ));
            }
            p
        })
        .collect()
}

/// The figures of a network run: `joints.svg` (every arm's q_a per joint, q_d dashed where
/// there is one), `controls.svg` (u per joint) and `tracking.svg` (‖r_i‖∞ per arm).
pub fn network_run_figures(res: &NetworkResult, title: &str) -> Vec<(String, Figure)> {
    let run = &res.run;
    let with_qd =
        res.metrics.consensus_reached.is_none() || res.metrics.leader_final_error.is_some();
    let head = if title.is_empty() {
        format!("{} ({})", res.name, res.run.outcome.brief())
    } else {
        format!("{title} ({})", res.run.outcome.brief())
    };
    let mut r_panel = Panel::new("‖r_i‖∞ per arm", "t (s)", "‖r_i‖∞ (rad/s)");
    for (i, ri) in run.r.iter().enumerate() {
        let y: Vec<f64> = (0..run.t.len())
            .map(|s| ri.iter().fold(0.0, |a: f64, c| a.max(c[s].abs())))
            .collect();
        r_panel.series.push(Series::new(
            format!("arm {}", i + 1),
            run.t.clone(),
            y,
            LineStyle::Solid,
        ));
    }
    vec![
        (
            "joints.svg".into(),
            Figure {
                title: head.clone(),
                panels: joint_panels(run, "q", "rad", with_qd),
            },
        ),
        (
            "controls.svg".into(),
            Figure {
                title: head.clone(),
                panels: joint_panels(run, "u", "N m", false),
            },
        ),
        (
            "tracking.svg".into(),
            Figure {
                title: head,
                panels: vec![r_panel],
            },
        ),
    ]
}

fn load(name: &str, sets: &[String]) -> Result<NetworkScenario, String> {
    lacs_scenario::load_network(name, sets).map_err(|e| e.to_string())
}

fn run(sc: &NetworkScenario) -> Result<NetworkResult, String> {
    run_network(sc).map_err(|e| e.to_string())
}

/// Per joint, the largest over arms of RMS(q_a − q_d) on t ≥ t0 divided by q_d's peak-to-peak
/// on the same window, in %.
fn rmsd_pct_from(run: &NetworkRun, t0: f64) -> Vec<f64> {
    (0..run.q_d.len())
        .map(|k| {
            let idx: Vec<usize> = (0..run.t.len()).filter(|&s| run.t[s] >= t0).collect();
            let qd: Vec<f64> = idx.iter().map(|&s| run.q_d[k][s]).collect();
            let p2p = qd.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - qd.iter().copied().fold(f64::INFINITY, f64::min);
            run.q
                .iter()
                .map(|qi| {
                    let ms = idx
                        .iter()
                        .map(|&s| (qi[k][s] - run.q_d[k][s]).powi(2))
                        .sum::<f64>()
                        / idx.len().max(1) as f64;
                    100.0 * ms.sqrt() / p2p
                })
                .fold(f64::NAN, f64::max)
        })
        .collect()
}

/// Our reading of "smooth and clean" control signals: over the last 10 s, the RMS change of u
/// between 10 ms samples below 10 % of u's RMS (a 1 rad/s sinusoid gives about 1.4 %; chatter
/// near the sampling rate gives about 100 %).
const CHATTER_LIMIT: f64 = 0.1;

/// Worst over arms and joints of RMS(Δu) / RMS(u) on t ≥ t0, Δu between successive samples.
fn chatter_index(run: &NetworkRun, t0: f64) -> f64 {
    let start = run.t.iter().position(|&t| t >= t0).unwrap_or(run.t.len());
    run.u
        .iter()
        .flatten()
        .map(|u| {
            let w = &u[start.min(u.len())..];
            if w.len() < 2 {
                return f64::NAN;
            }
            let du =
                w.windows(2).map(|p| (p[1] - p[0]).powi(2)).sum::<f64>() / (w.len() - 1) as f64;
            let uu = w.iter().map(|v| v * v).sum::<f64>() / w.len() as f64;
            (du / uu).sqrt()
        })
        .fold(f64::NAN, f64::max)
}

fn chatter_claim(study: &str, id: &str, res: &NetworkResult, label: &str) -> Claim {
    Claim::numeric(
        id,
        study,
        "",
        Criterion::Below {
            limit: CHATTER_LIMIT,
        },
        if res.completed {
            chatter_index(&res.run, end_time(res) - 10.0)
        } else {
            f64::NAN
        },
        format!(
            "paper: \"the control signals are smooth and clean\"; ours: worst arm and joint of RMS(Δu)/RMS(u) between 10 ms samples over the last 10 s, {label}"
        ),
    )
}

fn end_time(res: &NetworkResult) -> f64 {
    res.run.t.last().copied().unwrap_or(0.0)
}

fn stop_text(res: &NetworkResult) -> String {
    if res.completed {
        format!(
            "completed {:.0} s in {} steps",
            end_time(res),
            res.accepted_steps
        )
    } else {
        format!(
            "stopped at t = {:.2} s ({}) after {} steps",
            end_time(res),
            res.outcome,
            res.accepted_steps + res.rejected_steps
        )
    }
}

fn figure_of(res: &NetworkResult, file: &str, caption: &str) -> StudyFigure {
    let figs = network_run_figures(res, caption);
    let mut panels = Vec::new();
    for (name, f) in figs {
        if name != "tracking.svg" {
            panels.extend(f.panels);
        }
    }
    StudyFigure {
        file_name: file.into(),
        caption: caption.into(),
        figure: Figure {
            title: format!("{caption} — {}", stop_text(res)),
            panels,
        },
    }
}

/// Fig 6.4: tracking synchronisation, T = 1 s on every edge of the directed ring `fig6-3a`.
pub struct Fig6_4;

impl Study for Fig6_4 {
    fn id(&self) -> &'static str {
        "fig6.4"
    }

    fn title(&self) -> &'static str {
        "Fig 6.4: tracking synchronisation of four ship arms, T = 1 s, directed ring fig6-3a"
    }

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let sc = match load("net-sync", &[]) {
            Ok(s) => s,
            Err(e) => return StudyOutput::failed(study, "fig6.4-setup", &e),
        };
        let res = match run(&sc) {
            Ok(r) => r,
            Err(e) => return StudyOutput::failed(study, "fig6.4-setup", &e),
        };
        let mut out = StudyOutput::default();
        let sync = res.metrics.sync_error.unwrap_or(f64::NAN);
        out.claims.push(Claim::numeric(
            "fig6.4-sync-error-k20",
            study,
            "rad",
            Criterion::Below {
                limit: SYNC_LIMIT_RAD,
            },
            sync,
            format!(
                "paper: \"quickly converge to synchronized trajectories\"; ours: max over arm pairs and joints of |q_ai − q_aj| over the last 5 s at k = 20 rad/s (SPEC 3), {}. The same run with T = 0 gives about 0.43 rad, so the residual is not caused by the delay but by the filtered adaptive loop at this bandwidth on the ship arms.",
                stop_text(&res)
            ),
        ));
        let tail = rmsd_pct_from(&res.run, 10.0);
        let worst_tail = tail.iter().copied().fold(f64::NAN, f64::max);
        out.claims.push(Claim::numeric(
            "fig6.4-rmsd-after-10s",
            study,
            "%",
            Criterion::Below { limit: 5.0 },
            worst_tail,
            format!(
                "the Chapter 2 goal RMSD% < 5 (Sec 2.5), applied to Fig 6.4 after the transient (t ≥ 10 s), worst arm per joint: {:?}",
                tail.iter().map(|v| (v * 100.0).round() / 100.0).collect::<Vec<_>>()
            ),
        ));
        let whole = res
            .metrics
            .tracking_rmsd_pct
            .iter()
            .map(|v| v.unwrap_or(f64::NAN))
            .fold(f64::NAN, f64::max);
        out.claims.push(Claim::numeric(
            "fig6.4-rmsd-whole-run",
            study,
            "%",
            Criterion::Below { limit: 5.0 },
            whole,
            "over the whole run, including the start from the Table 6.1 angles (up to 3 rad from q_d(0)); after t = 10 s joint 1 (shoulder pitch) still overshoots q_d by about 0.3–0.5 rad at its peaks, every arm alike (see the figure), so the arms synchronise better than they track",
        ));
        out.claims.push(chatter_claim(
            study,
            "fig6.4-smooth-control-k20",
            &res,
            "k = 20 rad/s",
        ));
        out.figures.push(figure_of(
            &res,
            "fig6_4.svg",
            "Fig 6.4: joint angles of the four arms and q_d (dashed), and control torques; T = 1 s, graph fig6-3a, k = 20 rad/s",
        ));
        if ctx.quick {
            out.claims.push(Claim::not_run(
                "fig6.4-sync-error-20hz",
                study,
                serde_json::json!(format!("< {SYNC_LIMIT_RAD}")),
                "rad",
                "paper's resolution only (--full): at k = 2π·20 rad/s the estimates ride their projection bands (about 10 s with the auto solver)",
            ));
        } else {
            let r20 = load(
                "net-sync",
                &[
                    format!("controller.bandwidth_rad_s={BANDWIDTH_20_HZ_RAD_S}"),
                    format!("simulation.max_steps={STIFF_MAX_STEPS}"),
                ],
            )
            .and_then(|s| run(&s));
            if let Ok(r) = &r20 {
                out.claims.push(chatter_claim(
                    study,
                    "fig6.4-smooth-control-20hz",
                    r,
                    "k = 2π·20 rad/s",
                ));
            }
            match r20 {
                Ok(r) => out.claims.push(Claim::numeric(
                    "fig6.4-sync-error-20hz",
                    study,
                    "rad",
                    Criterion::Below {
                        limit: SYNC_LIMIT_RAD,
                    },
                    if r.completed {
                        r.metrics.sync_error.unwrap_or(f64::NAN)
                    } else {
                        f64::NAN
                    },
                    format!(
                        "as above at the text's \"20 (Hz)\" = {BANDWIDTH_20_HZ_RAD_S:.2} rad/s; {}; RMSD% after 10 s {:?}",
                        stop_text(&r),
                        rmsd_pct_from(&r.run, 10.0)
                            .iter()
                            .map(|v| (v * 100.0).round() / 100.0)
                            .collect::<Vec<_>>()
                    ),
                )),
                Err(e) => out.claims.push(Claim::qualitative(
                    "fig6.4-sync-error-20hz",
                    study,
                    "runs",
                    &e,
                    false,
                    "",
                )),
            }
        }
        out.text = format!(
            "Graph fig6-3a (directed ring 1→2→3→4→1; Fig 6.3(a) is not printed), T = 1 s on every edge, q_d = [sin 1.2t, sin 0.8t, cos t], Γ = 1e5, λ = 1, A_m = −diag(15, 20, 10), k = 20 rad/s. {}.",
            stop_text(&res)
        );
        out
    }
}

/// The frozen-configuration reference loop (7.3)–(7.5) of a consensus or leader preset at
/// both readings of "20 (Hz)": its spectral abscissa without the consensus modes (negative when
/// stable) and the critical bandwidth. Milliseconds, so the reduced resolution runs it too.
fn reference_claims(study: &str, preset: &str, out: &mut StudyOutput) {
    let sc = match load(preset, &[]) {
        Ok(s) => s,
        Err(e) => {
            out.claims.push(Claim::qualitative(
                &format!("{study}-reference-loop"),
                study,
                "stable at the paper's bandwidth",
                &e,
                false,
                "",
            ));
            return;
        }
    };
    let critical = |sc: &NetworkScenario| {
        critical_bandwidth(1.0, 1000.0, |k| scenario_reference(sc, k))
            .ok()
            .flatten()
            .unwrap_or(f64::NAN)
    };
    let k_star = critical(&sc);
    let k_leader = load("net-leader-const", &[]).map_or(f64::NAN, |s| critical(&s));
    for (tag, k, label) in [
        ("k20", 20.0, "k = 20 rad/s (SPEC 3)"),
        (
            "20hz",
            BANDWIDTH_20_HZ_RAD_S,
            "k = 2π·20 rad/s (the text's \"20 (Hz)\")",
        ),
    ] {
        let abscissa = scenario_reference(&sc, k)
            .and_then(|r| r.abscissa())
            .unwrap_or(f64::NAN);
        out.claims.push(Claim::numeric(
            &format!("{study}-reference-loop-{tag}"),
            study,
            "1/s",
            Criterion::Below { limit: 0.0 },
            abscissa,
            format!(
                "paper: the consensus controller works at its bandwidth; ours: largest real part of the reference loop (7.3)–(7.5) in the fast-adaptation limit, frozen at the Table 6.1 angles (ω = M_a⁻¹ there, smallest eigenvalue 0.07 on arms 1 and 2), T = 0, without gravity and ship, consensus modes excluded, at {label}; it is stable only for k > {k_star:.1} rad/s (the leader presets' loop, L + c e_4e_4ᵀ (7.35), needs {k_leader:.1} rad/s). The filter must cancel the L q̇ term of ṙ (7.1), which heavy arms and a slow filter do not do in time"
            ),
        ));
    }
}

fn consensus_claims(
    study: &str,
    tag: &str,
    res: &NetworkResult,
    label: &str,
    out: &mut StudyOutput,
) {
    let reached = res.metrics.consensus_reached.clone().unwrap_or_default();
    let spread = res.metrics.consensus_spread.clone().unwrap_or_default();
    for (k, &paper) in PAPER_CONSENSUS.iter().enumerate() {
        let measured = if res.completed {
            reached.get(k).copied().unwrap_or(f64::NAN)
        } else {
            f64::NAN
        };
        out.claims.push(Claim::numeric(
            &format!("fig7.2-consensus-joint{}-{tag}", k + 1),
            study,
            "rad",
            Criterion::Within {
                paper,
                tol: CONSENSUS_TOL_RAD,
            },
            measured,
            format!(
                "joint {} (the paper prints joints in the order 3, 1, 2: [0.1503, −0.2134, −0.0892]); {label}; mean over arms of the last second {:.4}, spread {:.4} rad; {}",
                k + 1,
                reached.get(k).copied().unwrap_or(f64::NAN),
                spread.get(k).copied().unwrap_or(f64::NAN),
                stop_text(res)
            ),
        ));
    }
}

/// Fig 7.2: consensus (7.1) on the unbalanced strongly connected graph `fig7-1a`, T = 1 s.
pub struct Fig7_2;

impl Study for Fig7_2 {
    fn id(&self) -> &'static str {
        "fig7.2"
    }

    fn title(&self) -> &'static str {
        "Fig 7.2: consensus of four ship arms on fig7-1a, T = 1 s, against the unbiased prediction and the paper"
    }

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let mut out = StudyOutput::default();
        let info = match lacs_scenario::network::load_graph("fig7-1a")
            .map_err(|e| e.to_string())
            .and_then(|g| g.info().map_err(|e| e.to_string()))
        {
            Ok(i) => i,
            Err(e) => return StudyOutput::failed(study, "fig7.2-setup", &e.to_string()),
        };
        let printed_l = [0.209, 0.417, 0.626, 0.626];
        let l = info.left_null_vector.clone().unwrap_or_default();
        let l_err = printed_l
            .iter()
            .zip(&l)
            .map(|(a, b)| (a - b).abs())
            .fold(if l.len() == 4 { 0.0 } else { f64::NAN }, f64::max);
        out.claims.push(Claim::numeric(
            "fig7.2-left-null-vector",
            study,
            "",
            Criterion::Within {
                paper: 0.0,
                tol: 5e-4,
            },
            l_err,
            format!(
                "largest |l_ours − l_paper| over the entries; paper lᵀ = [0.209 0.417 0.626 0.626], ours {:?}",
                l.iter().map(|v| (v * 1e4).round() / 1e4).collect::<Vec<_>>()
            ),
        ));
        let sc = match load("net-consensus", &k20()) {
            Ok(s) => s,
            Err(e) => return StudyOutput::failed(study, "fig7.2-setup", &e),
        };
        let predicted = sc
            .graph
            .predicted_consensus(&sc.q0)
            .ok()
            .flatten()
            .unwrap_or_default();
        for (k, &paper) in PAPER_PREDICTION.iter().enumerate() {
            out.claims.push(Claim::numeric(
                &format!("fig7.2-prediction-joint{}", k + 1),
                study,
                "rad",
                Criterion::Within {
                    paper,
                    tol: 1e-4,
                },
                predicted.get(k).copied().unwrap_or(f64::NAN),
                "α^k = lᵀq0^k / lᵀ1 with the Table 6.1 q0 (the paper prints joints 3, 1, 2: [0.3222, −0.4222, −0.1778])",
            ));
        }
        let zero_history = sc
            .graph
            .zero_history_consensus(&sc.q0, 1.0)
            .ok()
            .flatten()
            .unwrap_or_default();
        for (k, &paper) in PAPER_CONSENSUS.iter().enumerate() {
            out.claims.push(
                Claim::numeric(
                    &format!("fig7.2-zero-history-prediction-joint{}", k + 1),
                    study,
                    "rad",
                    Criterion::Within {
                        paper,
                        tol: CONSENSUS_TOL_RAD,
                    },
                    zero_history.get(k).copied().unwrap_or(f64::NAN),
                    "closed form of the delayed protocol (7.6) started from a zero pre-history, lᵀq0^k / lᵀ(I + TD)1 = (9/21)·α^k, T = 1 s (from rest at q0 it is lᵀ(I + TD)q0^k / lᵀ(I + TD)1)",
                )
                .reading("the delayed signals start from zero: nothing is received before t = 0")
                .same_at_every_resolution(),
            );
        }
        reference_claims(study, "net-consensus", &mut out);
        if ctx.quick {
            for tag in ["k20", "zero-history"] {
                for (k, &paper) in PAPER_CONSENSUS.iter().enumerate() {
                    out.claims.push(Claim::not_run(
                        &format!("fig7.2-consensus-joint{}-{tag}", k + 1),
                        study,
                        serde_json::json!(paper),
                        "rad",
                        "paper's resolution only (--full): the ship-arm consensus runs take about 20 s",
                    ));
                }
            }
            out.text =
                "Reduced resolution: graph facts, the unbiased prediction and the reference-loop condition only."
                    .into();
            return out;
        }
        match run(&sc) {
            Ok(res) => {
                consensus_claims(study, "k20", &res, "k = 20 rad/s (SPEC 3)", &mut out);
                out.figures.push(figure_of(
                    &res,
                    "fig7_2.svg",
                    "Fig 7.2: consensus (7.1) on fig7-1a, T = 1 s, k = 20 rad/s",
                ));
            }
            Err(e) => return StudyOutput::failed(study, "fig7.2-run", &e),
        }
        let r20 = load(
            "net-consensus",
            &[
                format!("controller.bandwidth_rad_s={BANDWIDTH_20_HZ_RAD_S}"),
                format!("simulation.max_steps={STIFF_MAX_STEPS}"),
            ],
        )
        .and_then(|s| run(&s));
        match r20 {
            Ok(res) => {
                consensus_claims(
                    study,
                    "20hz",
                    &res,
                    "k = 2π·20 rad/s (the text's \"20 (Hz)\")",
                    &mut out,
                );
                out.figures.push(figure_of(
                    &res,
                    "fig7_2_20hz.svg",
                    "Fig 7.2 at k = 2π·20 rad/s: consensus (7.1) on fig7-1a, T = 1 s",
                ));
            }
            Err(e) => return StudyOutput::failed(study, "fig7.2-run-20hz", &e),
        }
        let zero = load(
            "net-consensus",
            &[
                format!("controller.bandwidth_rad_s={BANDWIDTH_20_HZ_RAD_S}"),
                format!("simulation.max_steps={STIFF_MAX_STEPS}"),
                "delay.pre_history=\"zero\"".to_string(),
            ],
        )
        .and_then(|s| run(&s));
        match zero {
            Ok(res) => {
                let before = out.claims.len();
                consensus_claims(
                    study,
                    "zero-history",
                    &res,
                    "k = 2π·20 rad/s, delayed signals zero before t = 0 (delay.pre_history = \"zero\")",
                    &mut out,
                );
                for c in &mut out.claims[before..] {
                    *c = c.clone().reading(
                        "the delayed signals start from zero: nothing is received before t = 0",
                    );
                }
            }
            Err(e) => return StudyOutput::failed(study, "fig7.2-run-zero-history", &e),
        }
        out.text = format!(
            "Unbiased prediction {:?} (joint order 1, 2, 3); the delayed protocol (7.6) from rest predicts {:?}. At k = 20 rad/s the arms do not settle: r grows to about 100 and the run stops with |q| > 10 rad at t = 12.1 s (Dormand–Prince, with its steps held by the projection bands, reaches its step cap at t = 10.5 s first). This is the continuous loop, not the integrator: Dormand–Prince at rtol 1e-6 and 1e-9 and fixed-step RK4 at h = 2e-6 s give the same joint angles to 1e-6 rad over the first 4 s, r growing from 7 to 18.6 within 1 s with no estimate near its projection bound, and the auto solver stays within 6e-4 rad of Dormand–Prince up to t = 10.5 s. The reference loop (7.3)–(7.5) frozen at the initial angles is unstable below k ≈ 34 rad/s (see the reference-loop claims), and the same controller on double integrators I q̈ = u reaches the predicted consensus for I = 6 and grows for I = 8.5, where kω crosses 20·3/23. The consensus bias at k = 2π·20 rad/s is gravity's: measured 20 s runs (mean over arms at t = 20 s) give [−0.96, −0.37, 0.28] with the ship and gravity, [−1.44, −0.43, 0.38] with the sea forcing off, and [−0.453, −0.227, 0.368] with gravity off (sea on or off), which is the delayed-protocol prediction; none of these switches gives the paper's [−0.21, −0.09, 0.15], which is close to half the unbiased prediction in every joint (ratios 0.51, 0.50, 0.47). Starting the delayed signals from zero instead of q0 does: the invariant of (7.6) then gives lᵀq0 / lᵀ(I + TD)1 = (9/21)·α = [−0.181, −0.076, 0.138], and the 20 s run with delay.pre_history = \"zero\" reaches [−0.225, −0.078, 0.110] (spread below 0.005 rad), within 0.011, 0.011 and 0.041 rad of the paper (the zero-history claims).",
            predicted,
            sc.graph
                .delayed_consensus(&sc.q0, 1.0)
                .ok()
                .flatten()
                .unwrap_or_default()
        );
        out
    }
}

fn leader_study(
    study: &'static str,
    preset: &str,
    sets: &[String],
    caption: &str,
    out: &mut StudyOutput,
) {
    let res = match load(preset, sets).and_then(|s| run(&s)) {
        Ok(r) => r,
        Err(e) => {
            *out = StudyOutput::failed(study, &format!("{study}-setup"), &e);
            return;
        }
    };
    let tag = if sets.is_empty() { "k20" } else { "20hz" };
    let lead = res.metrics.leader_final_error.clone().unwrap_or_default();
    let worst_lead = lead.iter().copied().fold(f64::NAN, f64::max);
    out.claims.push(Claim::numeric(
        &format!("{study}-leader-final-error-{tag}"),
        study,
        "rad",
        Criterion::Below {
            limit: FINAL_ERROR_LIMIT_RAD,
        },
        if res.completed { worst_lead } else { f64::NAN },
        format!(
            "paper: the leader's angles \"converge to the respective desired values\"; ours: largest |q_4 − q_d| at the end, per joint {:?}; {}",
            lead.iter().map(|v| (v * 1e4).round() / 1e4).collect::<Vec<_>>(),
            stop_text(&res)
        ),
    ));
    let run = &res.run;
    let last = run.t.len().saturating_sub(1);
    let worst_follower = (0..3)
        .flat_map(|i| (0..3).map(move |k| (i, k)))
        .map(|(i, k)| (run.q[i][k][last] - run.q_d[k][last]).abs())
        .fold(f64::NAN, f64::max);
    out.claims.push(Claim::numeric(
        &format!("{study}-followers-final-error-{tag}"),
        study,
        "rad",
        Criterion::Below {
            limit: FINAL_ERROR_LIMIT_RAD,
        },
        if res.completed {
            worst_follower
        } else {
            f64::NAN
        },
        format!(
            "paper: \"the joint angles of the robots follow those of the leader\"; ours: largest |q_i − q_d(t_end)| over followers 1–3 and joints; {}",
            stop_text(&res)
        ),
    ));
    let lags = res.metrics.follower_lag_s.clone().unwrap_or_default();
    let lag_vals: Vec<f64> = lags.iter().flatten().copied().collect();
    let min_lag = lag_vals.iter().copied().fold(f64::NAN, f64::min);
    out.claims.push(Claim::numeric(
        &format!("{study}-follower-lag-{tag}"),
        study,
        "s",
        Criterion::Above { limit: 0.0 },
        if res.completed { min_lag } else { f64::NAN },
        format!(
            "paper: followers lag the leader (\"a phase gap\"); ours: smallest best-fit time shift of a follower behind the leader, per follower {:?} s",
            lag_vals
                .iter()
                .map(|v| (v * 1e3).round() / 1e3)
                .collect::<Vec<_>>()
        ),
    ));
    out.figures.push(figure_of(
        &res,
        &format!("{}_{tag}.svg", study.replace('.', "_")),
        caption,
    ));
}

/// Fig 7.3: leader–follower consensus (7.35), arm 4 leads, constant q_d = [1, 1.2, 1.5], T = 1 s.
pub struct Fig7_3;

impl Study for Fig7_3 {
    fn id(&self) -> &'static str {
        "fig7.3"
    }

    fn title(&self) -> &'static str {
        "Fig 7.3: leader–follower consensus, constant q_d, T = 1 s (fig7-1b, arm 4 leads)"
    }

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        leader_figure(
            self.id(),
            "net-leader-const",
            ctx,
            "Fig 7.3: leader–follower (7.35), q_d = [1, 1.2, 1.5] (dashed), T = 1 s",
        )
    }
}

/// Fig 7.4: leader–follower consensus (7.35), q_d = [sin 0.2t, sin 0.2t, cos 0.2t], T = 0.5 s.
pub struct Fig7_4;

impl Study for Fig7_4 {
    fn id(&self) -> &'static str {
        "fig7.4"
    }

    fn title(&self) -> &'static str {
        "Fig 7.4: leader–follower consensus, sinusoidal q_d, T = 0.5 s (fig7-1b, arm 4 leads)"
    }

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        leader_figure(
            self.id(),
            "net-leader-sine",
            ctx,
            "Fig 7.4: leader–follower (7.35), q_d = [sin 0.2t, sin 0.2t, cos 0.2t] (dashed), T = 0.5 s",
        )
    }
}

fn leader_figure(
    study: &'static str,
    preset: &str,
    ctx: &StudyContext,
    caption: &str,
) -> StudyOutput {
    let mut out = StudyOutput::default();
    if ctx.quick {
        for what in [
            "leader-final-error",
            "followers-final-error",
            "follower-lag",
        ] {
            out.claims.push(Claim::not_run(
                &format!("{study}-{what}-k20"),
                study,
                serde_json::Value::Null,
                if what == "follower-lag" { "s" } else { "rad" },
                "paper's resolution only (--full): the ship-arm leader–follower runs take 20 s or more",
            ));
        }
        return out;
    }
    leader_study(
        study,
        preset,
        &k20(),
        &format!("{caption}, k = 20 rad/s"),
        &mut out,
    );
    leader_study(
        study,
        preset,
        &[
            format!("controller.bandwidth_rad_s={BANDWIDTH_20_HZ_RAD_S}"),
            format!("simulation.max_steps={STIFF_MAX_STEPS}"),
        ],
        &format!("{caption}, k = 2π·20 rad/s"),
        &mut out,
    );
    out
}

/// The bandwidths of the trade-off sweep (rad/s).
pub const SWEEP_BANDWIDTHS_RAD_S: [f64; 3] = [10.0, 20.0, 40.0];

/// Sec 6.9: higher filter bandwidth k, better synchronisation, smaller delay tolerance.
pub struct BandwidthTradeOff;

impl Study for BandwidthTradeOff {
    fn id(&self) -> &'static str {
        "sec6.9-bandwidth"
    }

    fn title(&self) -> &'static str {
        "Sec 6.9: filter bandwidth trade-off — synchronisation error and delay tolerance against k"
    }

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let mut out = StudyOutput::default();
        let base = match load("net-sync", &[]) {
            Ok(s) => s,
            Err(e) => return StudyOutput::failed(study, "sec6.9-setup", &e),
        };
        // The LMI (6.67) with P, Q as in (6.64) holds at no T ≥ 0 for these k (it is only
        // sufficient), so its largest eigenvalue at T = 1 s, i.e. how far it is from holding,
        // stands in for a delay bound.
        let mut lmi = Vec::new();
        for &k in &SWEEP_BANDWIDTHS_RAD_S {
            let mut s = base.clone();
            s.tuning.bandwidth_rad_s = k;
            match network_conditions(&s) {
                Ok(c) => lmi.push((c.krasovskii.lmi_max_eigenvalue, c.krasovskii.holds)),
                Err(e) => return StudyOutput::failed(study, "sec6.9-lmi", &e.to_string()),
            }
        }
        let growing = lmi.windows(2).all(|w| w[1].0 > w[0].0);
        out.claims.push(Claim::qualitative(
            "sec6.9-lmi-violation-grows-with-k",
            study,
            "higher bandwidth, smaller delay tolerance",
            &format!(
                "largest eigenvalue of the (6.67) LMI at T = 1 s for k = {:?} rad/s: {:?} (holds: {:?})",
                SWEEP_BANDWIDTHS_RAD_S,
                lmi.iter().map(|v| format!("{:.3e}", v.0)).collect::<Vec<_>>(),
                lmi.iter().map(|v| v.1).collect::<Vec<_>>()
            ),
            growing,
            format!(
                "the sufficient LMI certifies no delay at these k (it fails already at T = 0), so only its trend is compared: it is violated more as k grows. ω bounds [{}, {}] as in the scenario; at the Table 6.1 angles the smallest eigenvalue of M_a⁻¹ is 0.072, 0.074, 0.16, 0.23 (arms 1–4) and the largest 3.4",
                base.omega_l, base.omega_h
            ),
        ));
        if ctx.quick {
            out.claims.push(Claim::not_run(
                "sec6.9-sync-error-decreases-with-k",
                study,
                serde_json::json!("higher bandwidth, better synchronisation"),
                "",
                "paper's resolution only (--full): one 20 s ship-arm run per bandwidth",
            ));
            out.claims.push(Claim::not_run(
                "sec6.9-simulated-delay-tolerance",
                study,
                serde_json::json!("higher bandwidth, smaller delay tolerance"),
                "",
                "paper's resolution only (--full): a delay scan per bandwidth",
            ));
            return out;
        }
        let mut errors = Vec::new();
        let mut tolerance = Vec::new();
        let delays = [0.5, 1.0, 2.0, 4.0];
        for &k in &SWEEP_BANDWIDTHS_RAD_S {
            let mut s = base.clone();
            s.tuning.bandwidth_rad_s = k;
            let e = run(&s)
                .map(|r| {
                    if r.completed {
                        r.metrics.sync_error.unwrap_or(f64::NAN)
                    } else {
                        f64::NAN
                    }
                })
                .unwrap_or(f64::NAN);
            errors.push(e);
            // Largest scanned delay up to which every run completes with a sync error below
            // 10× the T = 1 s value of this bandwidth.
            let mut ok_up_to = 0.0;
            for &d in &delays {
                let mut sd = s.clone();
                sd.delay = lacs_network::links::LinkDelay::Constant(d);
                let good = run(&sd).is_ok_and(|r| {
                    r.completed
                        && r.metrics
                            .sync_error
                            .is_some_and(|x| x.is_finite() && x < 10.0 * e.max(SYNC_LIMIT_RAD))
                });
                if !good {
                    break;
                }
                ok_up_to = d;
            }
            tolerance.push(ok_up_to);
        }
        let decreasing = errors.windows(2).all(|w| w[1] < w[0]);
        out.claims.push(Claim::qualitative(
            "sec6.9-sync-error-decreases-with-k",
            study,
            "higher bandwidth, better synchronisation",
            &format!(
                "sync error (last 5 s, T = 1 s) at k = {:?} rad/s: {:?} rad",
                SWEEP_BANDWIDTHS_RAD_S,
                errors
                    .iter()
                    .map(|v| (v * 1e4).round() / 1e4)
                    .collect::<Vec<_>>()
            ),
            decreasing,
            "net-sync with only k changed; NaN marks a run that did not reach 20 s",
        ));
        let tol_decreasing = tolerance.windows(2).all(|w| w[1] <= w[0]);
        out.claims.push(Claim::qualitative(
            "sec6.9-simulated-delay-tolerance",
            study,
            "higher bandwidth, smaller delay tolerance",
            &format!(
                "largest scanned T ∈ {delays:?} s with a completed, synchronising run at k = {:?} rad/s: {:?} s",
                SWEEP_BANDWIDTHS_RAD_S, tolerance
            ),
            tol_decreasing && tolerance.first() != tolerance.last(),
            "a run counts as synchronising when it completes with a sync error below 10× that of the same k at T = 1 s (at least 0.5 rad); equal tolerances at every k do not show the trade-off. The link delay enters only u^sync (6.13), and the delay-independent Razumikhin test with perfect cancellation (6.18) holds for this A_m and ring, so a communication delay need not destabilise at any k; the robustness the text trades is against delays inside each arm's loop",
        ));
        out
    }
}
