//! Studies of Chapter 2 (Secs 2.5–2.6): the ship-mounted arm in high sea (Figs 2.3–2.6) and the
//! mobile manipulator on rough terrain (Figs 2.9–2.10), each with two baselines on the same plant
//! and task — PD (no model) and computed torque with the full model (the "perfect cancellation"
//! ideal) — as extra rows, and the question of the filter bandwidth's unit: the text calls k
//! "10 (Hz)" but uses it as the pole of k/(s + k); both readings (k = 10 rad/s, and
//! k = 2π·10 rad/s) are run and compared with the paper.
//!
//! Baseline gains (chosen once, not tuned to any result): computed torque gets the error poles
//! of the adaptive design's reference system, K_d = λ − a, K_p = −λ a per channel (a the
//! diagonal of A_m; a rate channel gets K_d = −a); PD gets the same gains multiplied by the
//! diagonal of the plant's inertia matrix at a nominal pose (N m/rad, N m s/rad: a PD tuned on
//! the nominal inertia, without gravity, platform or coupling model). The nominal pose of the ship
//! arm is q_a = (1, 1, 1), the unit step's target (at q1 = 0 the arm is vertical and its yaw
//! inertia nearly vanishes, which would leave q3 almost without feedback); the rover's is its
//! initial pose.

use crate::artifacts::{controls_panel, outputs_panel, run_title};
use crate::claim::{Claim, Criterion};
use crate::study::{Study, StudyContext, StudyFigure, StudyOutput};
use lacs_analysis::{RunMetrics, run_metrics};
use lacs_plants::Channel;
use lacs_plants::Measurement;
use lacs_plants::rover::Rover;
use lacs_plants::ship_arm::ShipArm;
use lacs_report::Figure;
use lacs_scenario::{ControllerKind, PlantSpec, Scenario};
use lacs_sim::{Baseline, BaselineKind, SimResult, simulate};
use nalgebra::{DMatrix, SymmetricEigen};

/// Tolerance of the overshoot comparison with the paper (percentage points).
const OVERSHOOT_TOL_PCT: f64 = 1.0;
/// Tolerance of the settling-time comparison with the paper (s).
const SETTLING_TOL_S: f64 = 0.3;
/// Tolerance of the RMSD% comparisons with the paper (percentage points).
const RMSD_TOL_PCT: f64 = 0.5;
/// Step sizes of Fig 2.4.
const ALPHAS: [f64; 5] = [1.0, 1.25, 1.5, 1.75, 2.0];
/// Horizon of the quick-mode sinusoid (s).
const QUICK_SINE_HORIZON_S: f64 = 5.0;

/// The three controllers of every Chapter 2 comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ctrl {
    Adaptive,
    Pd,
    ComputedTorque,
}

impl Ctrl {
    const ALL: [Ctrl; 3] = [Ctrl::Adaptive, Ctrl::Pd, Ctrl::ComputedTorque];

    fn id(self) -> &'static str {
        match self {
            Ctrl::Adaptive => "adaptive",
            Ctrl::Pd => "pd",
            Ctrl::ComputedTorque => "computed-torque",
        }
    }
}

fn load(preset: &str, overrides: &[String]) -> Result<Scenario, String> {
    lacs_scenario::load(preset, overrides).map_err(|e| e.to_string())
}

/// The diagonal of the inertia matrix of the measured channels at the nominal pose (module docs).
fn nominal_inertia(sc: &Scenario) -> Result<Vec<f64>, String> {
    let x = &sc.initial_state;
    match sc.plant {
        PlantSpec::ShipArm => {
            let p = ShipArm::paper();
            let q = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0];
            let m = p.inspect(&q, &[0.0; 6]).map_err(|e| e.to_string())?.m;
            Ok((0..3).map(|i| m[i][i]).collect())
        }
        PlantSpec::Rover => {
            // plant order q1, q2, phi_p, phi_h, x_v, y_v; channels q1, q2, φ_h and the speed
            // along b1 (x_v at heading 0).
            let p = Rover::paper();
            let m = p.inspect(&x[..6], &[0.0; 6]).map_err(|e| e.to_string())?.m;
            Ok(vec![m[0][0], m[1][1], m[3][3], m[4][4]])
        }
        _ => Err("Chapter 2 baselines are defined for the ship arm and the rover".into()),
    }
}

/// The scenario with its controller replaced (see the module docs for the gains).
fn with_controller(sc: &Scenario, ctrl: Ctrl) -> Result<Scenario, String> {
    let mut out = sc.clone();
    let kind = match ctrl {
        Ctrl::Adaptive => return Ok(out),
        Ctrl::Pd => BaselineKind::Pd,
        Ctrl::ComputedTorque => BaselineKind::ComputedTorque,
    };
    let plant = sc.plant.build().map_err(|e| e.to_string())?;
    let Measurement::Lagrangian { channels } = plant.measurement() else {
        return Err("baselines need a robot plant".into());
    };
    let c = &sc.controller;
    let (mut kp, mut kd) = (Vec::new(), Vec::new());
    for (i, ch) in channels.iter().enumerate() {
        let a = c.a_m[(i, i)];
        match ch {
            Channel::Position { .. } => {
                kp.push(-c.lambda[i] * a);
                kd.push(c.lambda[i] - a);
            }
            Channel::Rate { .. } => {
                kp.push(0.0);
                kd.push(-a);
            }
        }
    }
    if kind == BaselineKind::Pd {
        let m = nominal_inertia(sc)?;
        for i in 0..kp.len() {
            kp[i] *= m[i];
            kd[i] *= m[i];
        }
    }
    out.controller.kind = ControllerKind::Baseline(Baseline { kind, kp, kd });
    Ok(out)
}

fn run(sc: &Scenario) -> Result<(SimResult, RunMetrics), String> {
    let mut cl = sc.build_loop().map_err(|e| e.to_string())?;
    let res = simulate(&mut cl, &sc.simulation);
    let m = run_metrics(&res);
    Ok((res, m))
}

fn max_of(v: &[Option<f64>]) -> Option<f64> {
    v.iter()
        .try_fold(f64::NEG_INFINITY, |a, x| x.map(|x| a.max(x)))
}

fn fmt_list(v: &[Option<f64>]) -> String {
    let items: Vec<String> = v
        .iter()
        .map(|x| x.map_or("none".into(), |x| format!("{x:.3}")))
        .collect();
    format!("[{}]", items.join(", "))
}

fn outcome(m: &RunMetrics) -> String {
    match (m.diverged_at_s, m.completed) {
        (Some(t), _) => format!("diverged at t = {t:.3} s"),
        (None, true) => "completed".into(),
        (None, false) => format!(
            "stopped at t = {:.3} s without reaching the horizon (step budget or step-size underflow)",
            m.final_time_s
        ),
    }
}

fn figure(sc: &Scenario, res: &SimResult, file: &str, caption: &str) -> StudyFigure {
    StudyFigure {
        file_name: file.into(),
        caption: caption.into(),
        figure: Figure {
            title: run_title(sc, res),
            panels: vec![outputs_panel(res), controls_panel(res)],
        },
    }
}

fn ptp(v: &[f64]) -> f64 {
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    hi - lo
}

/// Fig 2.3: the ship's motion in high sea over the 20 s sinusoid run.
pub struct Fig2_3;

impl Study for Fig2_3 {
    fn id(&self) -> &'static str {
        "fig2.3"
    }

    fn title(&self) -> &'static str {
        "Fig 2.3 — ship motion in high sea: roll, surge and heave over 20 s"
    }

    fn run(&self, ctx: &StudyContext) -> StudyOutput {
        let study = self.id();
        // The hull (1e5 kg) hardly feels the 15 kg arm: the cheap computed-torque run gives the
        // same ship motion as the adaptive one (quick mode), the full mode uses the adaptive run.
        let ctrl = if ctx.quick {
            Ctrl::ComputedTorque
        } else {
            Ctrl::Adaptive
        };
        let res = load("ship-sine", &[])
            .and_then(|sc| with_controller(&sc, ctrl))
            .and_then(|sc| run(&sc));
        let (res, _) = match res {
            Ok(r) => r,
            Err(e) => return StudyOutput::failed(study, "fig2.3-setup", &e),
        };
        let tr = &res.trajectory;
        let roll_deg = ptp(&tr.plant[3]).to_degrees();
        let (x, z) = (ptp(&tr.plant[4]), ptp(&tr.plant[5]));
        let note = format!(
            "peak-to-peak over the 20 s sinusoid run with the {} controller, start-up transient included (the roll tends to ≈ 67° once the C_φ/K_φ = 10 s transient has died out)",
            ctrl.id()
        );
        let mut out = StudyOutput::default();
        out.claims.push(Claim::numeric(
            "fig2.3-roll-ptp",
            study,
            "deg",
            Criterion::Within {
                paper: 76.0,
                tol: 3.0,
            },
            roll_deg,
            note.clone(),
        ));
        for (id, v) in [("fig2.3-surge-ptp", x), ("fig2.3-heave-ptp", z)] {
            out.claims.push(Claim::numeric(
                id,
                study,
                "m",
                Criterion::Within {
                    paper: 2.0,
                    tol: 0.2,
                },
                v,
                note.clone(),
            ));
        }
        out.text = format!(
            "Ship roll φ_b, surge x_b and heave z_b under the sea forces (2.93): roll {roll_deg:.2}° peak-to-peak, surge {x:.3} m, heave {z:.3} m (paper: about 76° and 2 m)."
        );
        out
    }
}

/// Fig 2.4: steps q_d = α (1, 1, 1), α ∈ [1, 2]: overshoot and 2 % settling time, and the
/// k-units question.
pub struct Fig2_4;

impl Study for Fig2_4 {
    fn id(&self) -> &'static str {
        "fig2.4"
    }

    fn title(&self) -> &'static str {
        "Fig 2.4 — ship arm, steps α (1, 1, 1): overshoot and settling, with PD and computed-torque baselines"
    }

    fn run(&self, ctx: &StudyContext) -> StudyOutput {
        let study = self.id();
        let alphas: &[f64] = if ctx.quick { &ALPHAS[..1] } else { &ALPHAS };
        let mut out = StudyOutput::default();
        let mut text = String::from(
            "Max over the joints (and over α) of the overshoot and 2 % settling time. ",
        );
        for ctrl in Ctrl::ALL {
            let (mut worst_os, mut worst_ts) = (Some(0.0f64), Some(0.0f64));
            let mut rows = Vec::new();
            for &alpha in alphas {
                let r = load("ship-step", &[format!("reference.alpha={alpha}")])
                    .and_then(|sc| with_controller(&sc, ctrl).map(|c| (sc, c)))
                    .and_then(|(_, sc)| run(&sc).map(|r| (sc, r)));
                let (sc, (res, m)) = match r {
                    Ok(r) => r,
                    Err(e) => return StudyOutput::failed(study, "fig2.4-setup", &e),
                };
                let (os, ts) = if !m.completed {
                    (None, None)
                } else {
                    (max_of(&m.overshoot_pct), max_of(&m.settling_time_s))
                };
                worst_os = worst_os.zip(os).map(|(a, b)| a.max(b));
                worst_ts = worst_ts.zip(ts).map(|(a, b)| a.max(b));
                rows.push(format!(
                    "α = {alpha}: overshoot {} %, settling {} s, final error {:?}, {}",
                    fmt_list(&m.overshoot_pct),
                    fmt_list(&m.settling_time_s),
                    m.final_error
                        .iter()
                        .map(|e| (e * 1e4).round() / 1e4)
                        .collect::<Vec<_>>(),
                    outcome(&m)
                ));
                if ctrl == Ctrl::Adaptive && alpha == 1.0 {
                    out.figures.push(figure(
                        &sc,
                        &res,
                        "fig2_4.svg",
                        "Fig 2.4: joint angles (solid) and the step q_d = (1, 1, 1) (dashed), α = 1, adaptive controller; control torques below.",
                    ));
                }
            }
            let scope = if ctx.quick {
                "α = 1 only (quick mode)".to_string()
            } else {
                format!("α ∈ {alphas:?}")
            };
            let detail = rows.join("; ");
            let id = ctrl.id();
            let os = worst_os.unwrap_or(f64::NAN);
            let ts = worst_ts.unwrap_or(f64::INFINITY);
            let unsettled = if worst_ts.is_none() {
                " — some joint never stays in the 2 % band within the 10 s run (or the run diverged)"
            } else {
                ""
            };
            if ctrl == Ctrl::Adaptive {
                out.claims.push(Claim::numeric(
                    "fig2.4-max-overshoot",
                    study,
                    "%",
                    Criterion::Within {
                        paper: 4.1,
                        tol: OVERSHOOT_TOL_PCT,
                    },
                    os,
                    format!("{scope}, k = 10 rad/s; {detail}"),
                ));
                out.claims.push(Claim::numeric(
                    "fig2.4-max-settling",
                    study,
                    "s",
                    Criterion::Within {
                        paper: 2.76,
                        tol: SETTLING_TOL_S,
                    },
                    ts,
                    format!("{scope}{unsettled}"),
                ));
            }
            out.claims.push(Claim::numeric(
                &format!("fig2.4-overshoot-objective-{id}"),
                study,
                "%",
                Criterion::Below { limit: 5.0 },
                os,
                format!("design objective, {id} controller, {scope}; {detail}"),
            ));
            out.claims.push(Claim::numeric(
                &format!("fig2.4-settling-objective-{id}"),
                study,
                "s",
                Criterion::Below { limit: 3.0 },
                ts,
                format!("design objective, {id} controller, {scope}{unsettled}"),
            ));
            text.push_str(&format!("{id}: overshoot {os:.3} %, settling {ts:.3} s. "));
        }
        // The k-units question on the α = 1 step: k = 10 rad/s against k = 2π·10 rad/s.
        if ctx.quick {
            out.claims.push(Claim::not_run(
                "fig2.4-k-units",
                study,
                serde_json::Value::String("k = 10 read as rad/s or as 2π·10 rad/s".into()),
                "",
                "the α = 1 step at k = 2π·10 rad/s takes 1.6 M steps (≈ 10 s): full mode only",
            ));
        } else {
            let k_hz = 2.0 * std::f64::consts::PI * 10.0;
            let both = [
                "controller.bandwidth=10".to_string(),
                format!("controller.bandwidth={k_hz}"),
            ]
            .map(|o| load("ship-step", &[o]).and_then(|sc| run(&sc)));
            match both {
                [Ok((_, a)), Ok((_, b))] => {
                    let score = |m: &RunMetrics| {
                        let os = max_of(&m.overshoot_pct).unwrap_or(f64::NAN);
                        let ts = max_of(&m.settling_time_s).unwrap_or(f64::INFINITY);
                        (os, ts)
                    };
                    let ((os_r, ts_r), (os_h, ts_h)) = (score(&a), score(&b));
                    let rad_closer = (os_r - 4.1).abs() < (os_h - 4.1).abs();
                    out.claims.push(Claim::qualitative(
                        "fig2.4-k-units",
                        study,
                        "k = 10 is the pole of k/(s + k) in rad/s (the text says \"10 (Hz)\")",
                        &format!(
                            "k = 10 rad/s: max overshoot {os_r:.3} %, max settling {} s; k = 2π·10 rad/s: {os_h:.3} %, {} s",
                            fmt_list(&[max_of(&a.settling_time_s)]),
                            fmt_list(&[max_of(&b.settling_time_s)])
                        ),
                        rad_closer,
                        format!(
                            "paper 4.1 %, 2.76 s. Neither reading reproduces the paper's overshoot; the rad/s reading is the closer one (a wider filter only damps the overshoot further, {ts_h:.3} s vs {ts_r:.3} s settling), and it is the only one compatible with the delay results: the reference-system delay bound π/(2 k λ_max(M_a⁻¹)) shrinks by 2π with k in Hz. We use k in rad/s throughout."
                        ),
                    ));
                }
                [a, b] => {
                    let e = a.err().or(b.err()).unwrap_or_default();
                    out.claims.push(Claim::qualitative(
                        "fig2.4-k-units",
                        study,
                        "k-units question",
                        "error",
                        false,
                        e,
                    ));
                }
            }
        }
        out.text = text;
        out
    }
}

/// Fig 2.5: the sinusoid q1d = q2d = sin 0.4t, q3d = cos 0.4t from q0 = (0.5, 0.5, 0.5).
pub struct Fig2_5;

impl Study for Fig2_5 {
    fn id(&self) -> &'static str {
        "fig2.5"
    }

    fn title(&self) -> &'static str {
        "Fig 2.5 — ship arm, sinusoid: RMSD%, with PD and computed-torque baselines"
    }

    fn run(&self, ctx: &StudyContext) -> StudyOutput {
        let study = self.id();
        let overrides: Vec<String> = if ctx.quick {
            vec![format!("simulation.horizon={QUICK_SINE_HORIZON_S}")]
        } else {
            vec![]
        };
        let horizon = if ctx.quick {
            QUICK_SINE_HORIZON_S
        } else {
            20.0
        };
        let mut out = StudyOutput::default();
        let mut text = format!("RMSD% per joint over {horizon} s. ");
        for ctrl in Ctrl::ALL {
            let r = load("ship-sine", &overrides)
                .and_then(|sc| with_controller(&sc, ctrl))
                .and_then(|sc| run(&sc).map(|r| (sc, r)));
            let (sc, (res, m)) = match r {
                Ok(r) => r,
                Err(e) => return StudyOutput::failed(study, "fig2.5-setup", &e),
            };
            let worst = if !m.completed {
                f64::NAN
            } else {
                max_of(&m.rmsd_pct).unwrap_or(f64::NAN)
            };
            let id = ctrl.id();
            let detail = format!(
                "{id}, {horizon} s: RMSD% {}, {}, {} accepted / {} rejected steps",
                fmt_list(&m.rmsd_pct),
                outcome(&m),
                res.stats.accepted,
                res.stats.rejected
            );
            if ctrl == Ctrl::Adaptive {
                if ctx.quick {
                    out.claims.push(Claim::not_run(
                        "fig2.5-max-rmsd",
                        study,
                        serde_json::json!(3.64),
                        "%",
                        "the paper's RMSD% is over 20 s; quick mode runs 5 s (see the objective rows)",
                    ));
                } else {
                    out.claims.push(Claim::numeric(
                        "fig2.5-max-rmsd",
                        study,
                        "%",
                        Criterion::Within {
                            paper: 3.64,
                            tol: RMSD_TOL_PCT,
                        },
                        worst,
                        detail.clone(),
                    ));
                }
                out.figures.push(figure(
                    &sc,
                    &res,
                    "fig2_5.svg",
                    "Fig 2.5: joint angles (solid) and the sinusoid q_d (dashed), adaptive controller; control torques below.",
                ));
            }
            if ctx.quick {
                out.claims.push(Claim::not_run(
                    &format!("fig2.5-rmsd-objective-{id}"),
                    study,
                    serde_json::Value::String("< 5".into()),
                    "%",
                    format!("quick mode ran 5 s, where the initial error (q0 = 0.5 against q_d(0) = (0, 0, 1)) dominates the RMSD, so it is not judged: {detail}"),
                ));
            } else {
                out.claims.push(Claim::numeric(
                    &format!("fig2.5-rmsd-objective-{id}"),
                    study,
                    "%",
                    Criterion::Below { limit: 5.0 },
                    worst,
                    format!("design objective; {detail}"),
                ));
            }
            text.push_str(&format!("{detail}. "));
        }
        out.text = text;
        out
    }
}

/// λ_max of the actuated block of M⁻¹ (the input gain M_a⁻¹ of (2.50)) along a ship-arm run.
fn ship_input_gain_max(res: &SimResult) -> Result<(f64, f64), String> {
    let p = ShipArm::paper();
    let (mut worst, mut at) = (0.0f64, 0.0);
    for (k, &t) in res.trajectory.t.iter().enumerate() {
        let q: Vec<f64> = (0..6).map(|i| res.trajectory.plant[i][k]).collect();
        let m = p.inspect(&q, &[0.0; 6]).map_err(|e| e.to_string())?.m;
        let m = DMatrix::from_fn(6, 6, |i, j| m[i][j]);
        let inv = m.cholesky().ok_or("M is not positive definite")?.inverse();
        let aa = inv.view((0, 0), (3, 3)).into_owned();
        let lmax = SymmetricEigen::new(aa)
            .eigenvalues
            .iter()
            .copied()
            .fold(0.0, f64::max);
        if lmax > worst {
            (worst, at) = (lmax, t);
        }
    }
    Ok((worst, at))
}

/// Fig 2.6: the sinusoid with a 50 ms input delay and held velocity noise, and the
/// reference-system delay bound π/(2 k λ_max(M_a⁻¹)) (the analogue of (4.59)) for k = 10, 5,
/// 2 rad/s.
pub struct Fig2_6;

impl Study for Fig2_6 {
    fn id(&self) -> &'static str {
        "fig2.6"
    }

    fn title(&self) -> &'static str {
        "Fig 2.6 — ship arm, sinusoid with 50 ms input delay and velocity noise"
    }

    fn run(&self, ctx: &StudyContext) -> StudyOutput {
        let study = self.id();
        let mut out = StudyOutput::default();
        if ctx.quick {
            out.claims.push(Claim::not_run(
                "fig2.6-max-rmsd",
                study,
                serde_json::json!(4.21),
                "%",
                "three 20 s delayed runs and critical-delay searches: full mode only",
            ));
            return out;
        }
        let mut text = String::new();
        for ctrl in Ctrl::ALL {
            let r = load("ship-sine-delay-noise", &[])
                .and_then(|sc| with_controller(&sc, ctrl))
                .and_then(|sc| run(&sc).map(|r| (sc, r)));
            let (sc, (res, m)) = match r {
                Ok(r) => r,
                Err(e) => return StudyOutput::failed(study, "fig2.6-setup", &e),
            };
            let worst = if !m.completed {
                f64::NAN
            } else {
                max_of(&m.rmsd_pct).unwrap_or(f64::NAN)
            };
            let id = ctrl.id();
            let detail = format!("{id}: RMSD% {}, {}", fmt_list(&m.rmsd_pct), outcome(&m));
            if ctrl == Ctrl::Adaptive {
                out.claims.push(Claim::numeric(
                    "fig2.6-max-rmsd",
                    study,
                    "%",
                    Criterion::Within {
                        paper: 4.21,
                        tol: RMSD_TOL_PCT,
                    },
                    worst,
                    format!("{detail}; see fig2.6-critical-delay-* for why"),
                ));
                out.figures.push(figure(
                    &sc,
                    &res,
                    "fig2_6.svg",
                    "Fig 2.6: joint angles (solid) and q_d (dashed) with 50 ms input delay and held velocity noise, adaptive controller.",
                ));
            }
            out.claims.push(Claim::numeric(
                &format!("fig2.6-rmsd-objective-{id}"),
                study,
                "%",
                Criterion::Below { limit: 5.0 },
                worst,
                format!("design objective; {detail}"),
            ));
            text.push_str(&format!("{detail}. "));
        }
        // Why: the critical delay of the noise-free sinusoid against k, beside the bound.
        let gain = load("ship-sine", &[])
            .and_then(|sc| run(&sc))
            .and_then(|(res, _)| ship_input_gain_max(&res));
        let (lmax, t_at) = match gain {
            Ok(g) => g,
            Err(e) => return StudyOutput::failed(study, "fig2.6-setup", &e),
        };
        text.push_str(&format!(
            "Along the undelayed sinusoid λ_max of the actuated block of M⁻¹ peaks at {lmax:.2} (t = {t_at:.2} s). "
        ));
        for k in [10.0, 5.0, 2.0] {
            let bound = std::f64::consts::PI / (2.0 * k * lmax);
            out.claims.push(Claim::not_run(
                &format!("fig2.6-critical-delay-k{k}"),
                study,
                serde_json::Value::String("> 0.05 (the paper's 50 ms run is stable)".into()),
                "s",
                format!(
                    "reference-system bound π/(2 k λ_max(M_a⁻¹)) = {bound:.4} s at k = {k} rad/s with λ_max = {lmax:.2}; the bisection is not run: near the critical delay the loop's fast oscillation drives the explicit integrator past 1e7 steps and 5 GB of dense history on a 2 s horizon"
                ),
            ));
            text.push_str(&format!("k = {k} rad/s: bound {bound:.4} s. "));
        }
        out.text = text;
        out
    }
}

/// Figs 2.9–2.10: the mobile manipulator on rough terrain with 50 ms input delay and noise.
pub struct Fig2_9;

impl Study for Fig2_9 {
    fn id(&self) -> &'static str {
        "fig2.9"
    }

    fn title(&self) -> &'static str {
        "Figs 2.9–2.10 — mobile manipulator on rough terrain: RMSD% of q1, q2, φ_h and s"
    }

    fn run(&self, ctx: &StudyContext) -> StudyOutput {
        let study = self.id();
        let mut out = StudyOutput::default();
        let names = ["q1", "q2", "phi_h", "s"];
        let paper = [4.47, 4.87, 3.02, 2.08];
        if ctx.quick {
            for (i, n) in names.iter().enumerate() {
                out.claims.push(Claim::not_run(
                    &format!("fig2.9-rmsd-{n}"),
                    study,
                    serde_json::json!(paper[i]),
                    "%",
                    "20 s rover runs with delay (the adaptive one is stiff): full mode only",
                ));
            }
            return out;
        }
        let mut text = String::new();
        for ctrl in Ctrl::ALL {
            let r = load("rover", &[])
                .and_then(|sc| with_controller(&sc, ctrl))
                .and_then(|sc| run(&sc).map(|r| (sc, r)));
            let (sc, (res, m)) = match r {
                Ok(r) => r,
                Err(e) => return StudyOutput::failed(study, "fig2.9-setup", &e),
            };
            let id = ctrl.id();
            let status = match (&res.outcome, m.diverged_at_s) {
                (_, Some(t)) => format!("diverged at t = {t:.3} s"),
                (lacs_sim::Outcome::Completed, None) => "completed".into(),
                (o, None) => format!("stopped early: {o:?}"),
            };
            let completed = matches!(res.outcome, lacs_sim::Outcome::Completed);
            let detail = format!(
                "{id}: RMSD% {}, {status}, {} accepted steps",
                fmt_list(&m.rmsd_pct),
                res.stats.accepted
            );
            for (i, n) in names.iter().enumerate() {
                let v = if completed {
                    m.rmsd_pct[i].unwrap_or(f64::NAN)
                } else {
                    f64::NAN
                };
                let (cid, crit) = if ctrl == Ctrl::Adaptive {
                    (
                        format!("fig2.9-rmsd-{n}"),
                        Criterion::Within {
                            paper: paper[i],
                            tol: RMSD_TOL_PCT,
                        },
                    )
                } else {
                    (
                        format!("fig2.9-rmsd-objective-{n}-{id}"),
                        Criterion::Below { limit: 5.0 },
                    )
                };
                out.claims
                    .push(Claim::numeric(&cid, study, "%", crit, v, detail.clone()));
            }
            if ctrl == Ctrl::Adaptive {
                out.figures.push(figure(
                    &sc,
                    &res,
                    "fig2_9.svg",
                    "Figs 2.9–2.10: q1, q2, φ_h and the speed s (solid) against their references (dashed), adaptive controller, 50 ms input delay and velocity noise.",
                ));
            }
            text.push_str(&format!("{detail}. "));
        }
        out.text = text;
        out
    }
}
