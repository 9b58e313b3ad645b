//! Studies of Chapter 2 (Secs 2.5–2.6): the ship-mounted arm in high sea (Figs 2.3–2.6) and the
//! mobile manipulator on rough terrain (Figs 2.9–2.10), each with two baselines on the same plant
//! and task — PD (no model) and computed torque with the full model (the "perfect cancellation"
//! ideal) — as extra rows, and the question of the filter bandwidth's unit: the text calls k
//! "10 (Hz)" but uses it as the pole of k/(s + k); both readings (k = 10 rad/s, and
//! k = 2π·10 rad/s) are run and compared with the paper.
//!
//! What the controller output u is, is read two ways, and every adaptive claim is measured
//! under both (rows without suffix: the first; rows ending in `-inertia-weighted`: the second):
//!
//! - u is the joint torque (the default, `plant.input_form = "torque"`). Chapter 2 says so
//!   throughout: u is the actuated block of the generalised forces in (2.1) and (2.92), μ = M_a⁻¹ u
//!   enters (2.50), and Sec 2.5.5 delays the plant input by "replac\[ing\] u(t) in Eq. (2.1), and in
//!   the definition of μ preceding Eq. (2.50), by u(t − d)".
//! - u_T = M_a(q)(A_m r + u), the decomposition (3.3) that Sec 3.1 applies to the same controller
//!   ("designed in Chapter 2") on the fixed-base arm, noting that "the dependence on M(q) may be
//!   removed without loss of generality" (`plant.input_form = "inertia-weighted"`, M_a the
//!   reduced inertia (2.7)). The filter loop then has the gain k instead of k M_a⁻¹(q), so the
//!   reference-system delay bound is π/(2k) instead of π/(2 k λ_max(M_a⁻¹)).
//!
//! Baseline gains (chosen once, not tuned to any result): computed torque gets the error poles
//! of the adaptive design's reference system, K_d = λ − a, K_p = −λ a per channel (a the
//! diagonal of A_m; a rate channel gets K_d = −a); PD gets the same gains multiplied by the
//! diagonal of the plant's inertia matrix at a nominal pose (N m/rad, N m s/rad: a PD tuned on
//! the nominal inertia, without gravity, platform or coupling model). The nominal pose of the ship
//! arm is q_a = (1, 1, 1), the unit step's target (at q1 = 0 the arm is vertical and its yaw
//! inertia nearly vanishes, which would leave q3 almost without feedback); the rover's is its
//! initial pose. The baselines output torque, so they are run under the first reading only.
//!
//! The runs with a 50 ms input delay start with the explicit solver; a run that exhausts its
//! step budget is run again with Rodas4 (full mode), which follows the runaway of an unstable
//! loop to the divergence bound instead of creeping along at tiny explicit steps.

use crate::artifacts::{controls_panel, outputs_panel, run_title};
use crate::claim::{Basis, Claim, Criterion};
use crate::study::{Study, StudyContext, StudyFigure, StudyOutput};
use lacs_analysis::columns::SignalUnits;
use lacs_analysis::{RunMetrics, run_metrics};
use lacs_plants::Channel;
use lacs_plants::Measurement;
use lacs_report::Figure;
use lacs_scenario::{ControllerKind, Scenario};
use lacs_sim::{Baseline, BaselineKind, Outcome, SimResult, Solver, simulate};
use nalgebra::{DMatrix, SymmetricEigen};

/// Tolerance of the overshoot comparison with the paper (percentage points).
const OVERSHOOT_TOL_PCT: f64 = 1.0;
/// What an infinite settling time of the 10 s step runs means.
const NEVER_SETTLES: &str = "never settles in the 2 % band within 10 s";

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
    fn id(self) -> &'static str {
        match self {
            Ctrl::Adaptive => "adaptive",
            Ctrl::Pd => "pd",
            Ctrl::ComputedTorque => "computed-torque",
        }
    }
}

/// The two readings of the controller output u (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Reading {
    /// u is the joint torque, (2.1), (2.50), (2.92).
    Torque,
    /// u_T = M_a(q)(A_m r + u), (3.3).
    InertiaWeighted,
}

impl Reading {
    /// Suffix of the claim ids measured under this reading.
    fn suffix(self) -> &'static str {
        match self {
            Reading::Torque => "",
            Reading::InertiaWeighted => "-inertia-weighted",
        }
    }

    /// The scenario override selecting this reading.
    fn set(self) -> String {
        match self {
            Reading::Torque => "plant.input_form=\"torque\"".into(),
            Reading::InertiaWeighted => "plant.input_form=\"inertia-weighted\"".into(),
        }
    }

    /// The reading in words, for notes.
    fn label(self) -> &'static str {
        match self {
            Reading::Torque => "u as joint torque (2.1)",
            Reading::InertiaWeighted => "u_T = M_a(q)(A_m r + u) (3.3)",
        }
    }
}

/// One loop of a comparison: a controller under a reading of u.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Variant {
    ctrl: Ctrl,
    reading: Reading,
}

impl Variant {
    /// The adaptive controller under both readings, then the two baselines (torque only).
    const ALL: [Variant; 4] = [
        Variant {
            ctrl: Ctrl::Adaptive,
            reading: Reading::Torque,
        },
        Variant {
            ctrl: Ctrl::Adaptive,
            reading: Reading::InertiaWeighted,
        },
        Variant {
            ctrl: Ctrl::Pd,
            reading: Reading::Torque,
        },
        Variant {
            ctrl: Ctrl::ComputedTorque,
            reading: Reading::Torque,
        },
    ];

    /// Identifier used in the objective rows, e.g. `adaptive-inertia-weighted`.
    fn id(self) -> String {
        format!("{}{}", self.ctrl.id(), self.reading.suffix())
    }

    fn adaptive(self) -> bool {
        self.ctrl == Ctrl::Adaptive
    }

    /// The preset with `overrides`, this reading and this controller.
    fn scenario(self, preset: &str, overrides: &[String]) -> Result<Scenario, String> {
        let mut sets = overrides.to_vec();
        sets.push(self.reading.set());
        load(preset, &sets).and_then(|sc| with_controller(&sc, self.ctrl))
    }
}

fn load(preset: &str, overrides: &[String]) -> Result<Scenario, String> {
    lacs_scenario::load(preset, overrides).map_err(|e| e.to_string())
}

/// The diagonal of the inertia matrix of the measured channels at the nominal pose (module docs).
fn nominal_inertia(sc: &Scenario) -> Result<Vec<f64>, String> {
    let x = &sc.initial_state;
    let plant = sc.plant.build().map_err(|e| e.to_string())?;
    match sc.plant.model() {
        "ship-arm" => {
            let q = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0];
            let m = plant.inspect(&q, &[0.0; 6]).map_err(|e| e.to_string())?.m;
            Ok((0..3).map(|i| m[i][i]).collect())
        }
        "rover" => {
            // plant order q1, q2, phi_p, phi_h, x_v, y_v; channels q1, q2, φ_h and the speed
            // along b1 (x_v at heading 0).
            let m = plant
                .inspect(&x[..6], &[0.0; 6])
                .map_err(|e| e.to_string())?
                .m;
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

/// A run with the input delay: the explicit solver within `budget` steps, then, if the budget
/// is exhausted and `stiff_fallback`, Rodas4 (module docs). The flag says whether it reran.
fn run_delayed(
    sc: &Scenario,
    budget: usize,
    stiff_fallback: bool,
) -> Result<(SimResult, RunMetrics, bool), String> {
    let mut sc = sc.clone();
    sc.simulation.max_steps = budget;
    let (res, m) = run(&sc)?;
    if stiff_fallback && matches!(res.outcome, Outcome::MaxStepsReached { .. }) {
        sc.simulation.solver = Solver::Rodas4;
        let (res, m) = run(&sc)?;
        return Ok((res, m, true));
    }
    Ok((res, m, false))
}

fn max_of(v: &[Option<f64>]) -> Option<f64> {
    v.iter()
        .try_fold(f64::NEG_INFINITY, |a, x| x.map(|x| a.max(x)))
}

/// Per-joint values to three decimals, `missing` where a joint has none.
fn fmt_list_or(v: &[Option<f64>], missing: &str) -> String {
    let items: Vec<String> = v
        .iter()
        .map(|x| x.map_or(missing.into(), |x| format!("{x:.3}")))
        .collect();
    format!("[{}]", items.join(", "))
}

/// Per-joint values to three decimals, "—" where a joint has none.
fn fmt_list(v: &[Option<f64>]) -> String {
    fmt_list_or(v, "—")
}

/// A worst-case value in words: "1.194 %", or `missing` when there is none.
fn worst_text(x: Option<f64>, unit: &str, missing: &str) -> String {
    x.filter(|x| x.is_finite())
        .map_or(missing.to_string(), |x| format!("{x:.3} {unit}"))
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

/// A "stays bounded" claim of a delayed run, filed by what stopped the run: a divergence inside
/// the horizon decides it at every resolution, a stop at the step budget leaves it undecided.
fn bounded_claim(c: Claim, m: &RunMetrics) -> Claim {
    if m.diverged_at_s.is_some() {
        c.same_at_every_resolution()
    } else {
        c.step_budget(!m.completed)
    }
}

/// Files the claims of a controller comparison: the PD and computed-torque baselines are the
/// project's additions; a difference of an adaptive row is under the reading of u it names.
fn file_by_variant(mut out: StudyOutput) -> StudyOutput {
    for c in &mut out.claims {
        let baseline = c.id.contains("-pd") || c.id.contains("-computed-torque");
        *c = if baseline {
            c.clone().project()
        } else if c.basis == Basis::Unexplained && !c.id.ends_with("-k-units") {
            c.clone().reading(format!(
                "the paper does not say how the controller output u enters the arm: the rows without a suffix read it as {}, the rows with the suffix -inertia-weighted as {}",
                Reading::Torque.label(),
                Reading::InertiaWeighted.label()
            ))
        } else {
            c.clone()
        };
    }
    out
}

fn figure(sc: &Scenario, res: &SimResult, file: &str, caption: &str) -> StudyFigure {
    StudyFigure {
        file_name: file.into(),
        caption: caption.into(),
        figure: Figure {
            title: run_title(sc, res),
            panels: {
                let units = SignalUnits::of(sc);
                vec![outputs_panel(res, &units), controls_panel(res, &units)]
            },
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

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        // The hull (1e5 kg) hardly feels the 15 kg arm: the cheap computed-torque run gives the
        // same ship motion as the adaptive one (reduced resolution), the full mode uses the adaptive run.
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

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let alphas: &[f64] = if ctx.quick { &ALPHAS[..1] } else { &ALPHAS };
        let mut out = StudyOutput::default();
        let mut text = String::from(
            "Max over the joints (and over α) of the overshoot and 2 % settling time. ",
        );
        for v in Variant::ALL {
            let (mut worst_os, mut worst_ts) = (Some(0.0f64), Some(0.0f64));
            let mut rows = Vec::new();
            for &alpha in alphas {
                let r = v
                    .scenario("ship-step", &[format!("reference.alpha={alpha}")])
                    .and_then(|sc| run(&sc).map(|r| (sc, r)));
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
                    fmt_list_or(&m.settling_time_s, "never"),
                    m.final_error
                        .iter()
                        .map(|e| (e * 1e4).round() / 1e4)
                        .collect::<Vec<_>>(),
                    outcome(&m)
                ));
                if v.adaptive() && alpha == 1.0 {
                    let (file, caption) = match v.reading {
                        Reading::Torque => (
                            "fig2_4.svg",
                            "Fig 2.4: joint angles (solid) and the step q_d = (1, 1, 1) (dashed), α = 1, adaptive controller, u as joint torque; control torques below.",
                        ),
                        Reading::InertiaWeighted => (
                            "fig2_4_inertia_weighted.svg",
                            "Fig 2.4: joint angles (solid) and the step q_d = (1, 1, 1) (dashed), α = 1, adaptive controller, torque u_T = M_a(q)(A_m r + u) (3.3); controller outputs u below.",
                        ),
                    };
                    out.figures.push(figure(&sc, &res, file, caption));
                }
            }
            let scope = if ctx.quick {
                "α = 1 only (reduced resolution)".to_string()
            } else {
                format!("α ∈ {alphas:?}")
            };
            let detail = rows.join("; ");
            let id = v.id();
            let os = worst_os.unwrap_or(f64::NAN);
            let ts = worst_ts.unwrap_or(f64::INFINITY);
            let unsettled = if worst_ts.is_none() {
                " — some joint never stays in the 2 % band within the 10 s run (or the run diverged)"
            } else {
                ""
            };
            if v.adaptive() {
                let sfx = v.reading.suffix();
                let reading = v.reading.label();
                out.claims.push(Claim::numeric(
                    &format!("fig2.4-max-overshoot{sfx}"),
                    study,
                    "%",
                    Criterion::Within {
                        paper: 4.1,
                        tol: OVERSHOOT_TOL_PCT,
                    },
                    os,
                    format!("{reading}, {scope}, k = 10 rad/s; {detail}"),
                ));
                out.claims.push(
                    Claim::numeric(
                        &format!("fig2.4-max-settling{sfx}"),
                        study,
                        "s",
                        Criterion::Within {
                            paper: 2.76,
                            tol: SETTLING_TOL_S,
                        },
                        ts,
                        format!("{reading}, {scope}{unsettled}"),
                    )
                    .when_not_finite(NEVER_SETTLES),
                );
            }
            out.claims.push(Claim::numeric(
                &format!("fig2.4-overshoot-objective-{id}"),
                study,
                "%",
                Criterion::Below { limit: 5.0 },
                os,
                format!("design objective, {id} controller, {scope}; {detail}"),
            ));
            out.claims.push(
                Claim::numeric(
                    &format!("fig2.4-settling-objective-{id}"),
                    study,
                    "s",
                    Criterion::Below { limit: 3.0 },
                    ts,
                    format!("design objective, {id} controller, {scope}{unsettled}"),
                )
                .when_not_finite(NEVER_SETTLES),
            );
            text.push_str(&format!(
                "{id}: overshoot {}, settling {}. ",
                worst_text(worst_os, "%", "not measured (the run did not complete)"),
                worst_text(worst_ts, "s", "never within the 10 s run")
            ));
        }
        // The k-units question on the α = 1 step: k = 10 rad/s against k = 2π·10 rad/s, under
        // both readings of u.
        if ctx.quick {
            out.claims.push(Claim::not_run(
                "fig2.4-k-units",
                study,
                serde_json::Value::String("k = 10 read as rad/s or as 2π·10 rad/s".into()),
                "",
                "the α = 1 step at k = 2π·10 rad/s takes 1.6 M steps (≈ 10 s): paper's resolution only (--full)",
            ));
        } else {
            let k_hz = 2.0 * std::f64::consts::PI * 10.0;
            let score = |m: &RunMetrics| {
                let os = max_of(&m.overshoot_pct).unwrap_or(f64::NAN);
                let ts = max_of(&m.settling_time_s).unwrap_or(f64::INFINITY);
                (os, ts)
            };
            let step = |reading: Reading, k: f64| {
                load(
                    "ship-step",
                    &[reading.set(), format!("controller.bandwidth_rad_s={k}")],
                )
                .and_then(|sc| run(&sc))
                .map(|(_, m)| score(&m))
            };
            let runs = [
                step(Reading::Torque, 10.0),
                step(Reading::Torque, k_hz),
                step(Reading::InertiaWeighted, 10.0),
                step(Reading::InertiaWeighted, k_hz),
            ];
            match runs {
                [
                    Ok((os_r, ts_r)),
                    Ok((os_h, ts_h)),
                    Ok((os_ri, ts_ri)),
                    Ok((os_hi, ts_hi)),
                ] => {
                    let rad_closer = (os_r - 4.1).abs() < (os_h - 4.1).abs();
                    let never = |t: f64| worst_text(Some(t), "s", "never settles");
                    let (ts_r, ts_h, ts_ri, ts_hi) =
                        (never(ts_r), never(ts_h), never(ts_ri), never(ts_hi));
                    out.claims.push(Claim::qualitative(
                        "fig2.4-k-units",
                        study,
                        "k = 10 is the pole of k/(s + k) in rad/s (the text says \"10 (Hz)\")",
                        &format!(
                            "u as torque: k = 10 rad/s: max overshoot {os_r:.3} %, max settling {ts_r}; k = 2π·10 rad/s: {os_h:.3} %, {ts_h}"
                        ),
                        rad_closer,
                        format!(
                            "paper 4.1 %, 2.76 s. With u as torque neither reading reproduces the overshoot and the rad/s reading is the closer one. With the (3.3) torque: k = 10 rad/s {os_ri:.3} %, {ts_ri}; k = 2π·10 rad/s {os_hi:.3} %, {ts_hi}. The delay results decide: the 50 ms runs of Figs 2.6 and 2.9 can only stay bounded if k·0.05 s < π/2 under (3.3), i.e. k < 31 rad/s (see fig2.6-k-units-inertia-weighted). We use k in rad/s throughout."
                        ),
                    ));
                }
                runs => {
                    let e = runs.into_iter().find_map(Result::err).unwrap_or_default();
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
        file_by_variant(out)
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

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let mut out = StudyOutput::default();
        let mut text = String::from("RMSD% per joint. ");
        for v in Variant::ALL {
            // The (3.3) loop is cheap (6 k steps over 20 s): its quick run is the full one.
            let quick = ctx.quick && v.reading == Reading::Torque;
            let horizon = if quick { QUICK_SINE_HORIZON_S } else { 20.0 };
            let r = v
                .scenario("ship-sine", &[format!("simulation.horizon_s={horizon}")])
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
            let id = v.id();
            let detail = format!(
                "{id}, {horizon} s: RMSD% {}, {}, {} accepted / {} rejected steps",
                fmt_list(&m.rmsd_pct),
                outcome(&m),
                res.stats.accepted,
                res.stats.rejected
            );
            if v.adaptive() {
                let cid = format!("fig2.5-max-rmsd{}", v.reading.suffix());
                if quick {
                    out.claims.push(Claim::not_run(
                        &cid,
                        study,
                        serde_json::json!(3.64),
                        "%",
                        "the paper's RMSD% is over 20 s; the reduced resolution runs 5 s (see the objective rows)",
                    ));
                } else {
                    out.claims.push(Claim::numeric(
                        &cid,
                        study,
                        "%",
                        Criterion::Within {
                            paper: 3.64,
                            tol: RMSD_TOL_PCT,
                        },
                        worst,
                        format!("{}; {detail}", v.reading.label()),
                    ));
                }
                let (file, caption) = match v.reading {
                    Reading::Torque => (
                        "fig2_5.svg",
                        "Fig 2.5: joint angles (solid) and the sinusoid q_d (dashed), adaptive controller, u as joint torque; control torques below.",
                    ),
                    Reading::InertiaWeighted => (
                        "fig2_5_inertia_weighted.svg",
                        "Fig 2.5: joint angles (solid) and the sinusoid q_d (dashed), adaptive controller, torque u_T = M_a(q)(A_m r + u) (3.3); controller outputs u below.",
                    ),
                };
                out.figures.push(figure(&sc, &res, file, caption));
            }
            if quick {
                out.claims.push(Claim::not_run(
                    &format!("fig2.5-rmsd-objective-{id}"),
                    study,
                    serde_json::Value::String("< 5".into()),
                    "%",
                    format!("the reduced resolution ran 5 s, where the initial error (q0 = 0.5 against q_d(0) = (0, 0, 1)) dominates the RMSD, so it is not judged: {detail}"),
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
        file_by_variant(out)
    }
}

/// λ_max of the actuated block of M⁻¹ (the input gain M_a⁻¹ of (2.50)) along a run of the ship
/// arm of `sc`.
fn ship_input_gain_max(sc: &Scenario, res: &SimResult) -> Result<(f64, f64), String> {
    let p = sc.plant.build().map_err(|e| e.to_string())?;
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

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let mut out = StudyOutput::default();
        let delayed = DelayedRuns::new(ctx);
        let mut text = String::new();
        // The outcome of the adaptive (3.3) run at k = 10 rad/s, for the k-units row.
        let mut at_rad = None;
        for v in Variant::ALL {
            let r = v
                .scenario("ship-sine-delay-noise", &delayed.overrides())
                .and_then(|sc| delayed.run(&sc).map(|r| (sc, r)));
            let (sc, (res, m, rerun)) = match r {
                Ok(r) => r,
                Err(e) => return StudyOutput::failed(study, "fig2.6-setup", &e),
            };
            let id = v.id();
            let detail = format!(
                "{id}, {} s: RMSD% {}, {}{}",
                delayed.horizon,
                fmt_list(&m.rmsd_pct),
                outcome(&m),
                if rerun {
                    " (rerun with Rodas4 after the explicit solver exhausted its step budget)"
                } else {
                    ""
                }
            );
            out.claims.push(bounded_claim(
                Claim::qualitative(
                    &format!("fig2.6-bounded-{id}"),
                    study,
                    "the loop stays bounded with the 50 ms input delay and the velocity noise",
                    &outcome(&m),
                    m.completed,
                    format!("{}; {detail}", delayed.scope()),
                ),
                &m,
            ));
            text.push_str(&format!("{detail}. "));
            if v.adaptive() && v.reading == Reading::InertiaWeighted {
                at_rad = Some((m.completed, outcome(&m)));
            }
            if ctx.quick {
                continue;
            }
            let worst = if !m.completed {
                f64::NAN
            } else {
                max_of(&m.rmsd_pct).unwrap_or(f64::NAN)
            };
            if v.adaptive() {
                out.claims.push(Claim::numeric(
                    &format!("fig2.6-max-rmsd{}", v.reading.suffix()),
                    study,
                    "%",
                    Criterion::Within {
                        paper: 4.21,
                        tol: RMSD_TOL_PCT,
                    },
                    worst,
                    format!(
                        "{}; {detail}; see fig2.6-critical-delay-* for the delay bound",
                        v.reading.label()
                    ),
                ));
                let (file, caption) = match v.reading {
                    Reading::Torque => (
                        "fig2_6.svg",
                        "Fig 2.6: joint angles (solid) and q_d (dashed) with 50 ms input delay and held velocity noise, adaptive controller, u as joint torque.",
                    ),
                    Reading::InertiaWeighted => (
                        "fig2_6_inertia_weighted.svg",
                        "Fig 2.6: joint angles (solid) and q_d (dashed) with 50 ms input delay and held velocity noise, adaptive controller, torque u_T = M_a(q)(A_m r + u) (3.3).",
                    ),
                };
                out.figures.push(figure(&sc, &res, file, caption));
            }
            out.claims.push(Claim::numeric(
                &format!("fig2.6-rmsd-objective-{id}"),
                study,
                "%",
                Criterion::Below { limit: 5.0 },
                worst,
                format!("design objective; {detail}"),
            ));
        }
        if ctx.quick {
            for sfx in ["", "-inertia-weighted"] {
                out.claims.push(Claim::not_run(
                    &format!("fig2.6-max-rmsd{sfx}"),
                    study,
                    serde_json::json!(4.21),
                    "%",
                    "the paper's RMSD% is over 20 s; the reduced resolution runs 3 s (see the fig2.6-bounded-* rows)",
                ));
            }
            out.text = text;
            return file_by_variant(out);
        }
        // Why the torque reading cannot hold 50 ms: the reference-system delay bound against k.
        let gain = load("ship-sine", &[])
            .and_then(|sc| run(&sc).and_then(|(res, _)| ship_input_gain_max(&sc, &res)));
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
                    "u as torque: reference-system bound π/(2 k λ_max(M_a⁻¹)) = {bound:.4} s at k = {k} rad/s with λ_max = {lmax:.2}; under (3.3) the bound is π/(2k) = {:.4} s; the bisection is not run: near the critical delay the loop's fast oscillation drives the explicit integrator past 1e7 steps and 5 GB of dense history on a 2 s horizon",
                    std::f64::consts::PI / (2.0 * k)
                ),
            ));
            text.push_str(&format!("k = {k} rad/s: bound {bound:.4} s. "));
        }
        // The k-units question under (3.3): the 50 ms run at k = 10 rad/s and at 2π·10 rad/s.
        let k_hz = 2.0 * std::f64::consts::PI * 10.0;
        let at_hz = Variant {
            ctrl: Ctrl::Adaptive,
            reading: Reading::InertiaWeighted,
        }
        .scenario(
            "ship-sine-delay-noise",
            &[format!("controller.bandwidth_rad_s={k_hz}")],
        )
        .and_then(|sc| delayed.run(&sc));
        match (at_hz, at_rad) {
            (Ok((_, m_hz, _)), Some((bounded_rad, rad))) => {
                out.claims.push(Claim::qualitative(
                    "fig2.6-k-units-inertia-weighted",
                    study,
                    "the 50 ms run stays bounded (Fig 2.6), which under (3.3) needs k·0.05 s < π/2: k = 10 is in rad/s",
                    &format!("k = 10 rad/s: {rad}; k = 2π·10 rad/s: {}", outcome(&m_hz)),
                    bounded_rad && !m_hz.completed,
                    "under (3.3) the filter loop with fast adaptation is u̇ ≈ −k u(t − ε) + …, stable for k ε < π/2: k ε = 0.5 at k = 10 rad/s, π at 2π·10 rad/s",
                ));
            }
            (Err(e), _) => return StudyOutput::failed(study, "fig2.6-setup", &e),
            (_, None) => {
                return StudyOutput::failed(study, "fig2.6-setup", "no (3.3) 50 ms run");
            }
        }
        out.text = text;
        file_by_variant(out)
    }
}

/// The 50 ms runs of Figs 2.6 and 2.9: 3 s within 5e4 explicit steps in quick mode (a bounded
/// run takes about 1e4; computed torque on the ship diverges at t ≈ 2.8 s), the paper's 20 s
/// within 5e5 steps and a Rodas4 rerun in full mode.
struct DelayedRuns {
    horizon: f64,
    budget: usize,
    stiff_fallback: bool,
}

impl DelayedRuns {
    fn new(ctx: &StudyContext<'_>) -> Self {
        if ctx.quick {
            Self {
                horizon: 3.0,
                budget: 50_000,
                stiff_fallback: false,
            }
        } else {
            Self {
                horizon: 20.0,
                budget: 500_000,
                stiff_fallback: true,
            }
        }
    }

    fn overrides(&self) -> Vec<String> {
        vec![format!("simulation.horizon_s={}", self.horizon)]
    }

    fn run(&self, sc: &Scenario) -> Result<(SimResult, RunMetrics, bool), String> {
        run_delayed(sc, self.budget, self.stiff_fallback)
    }

    /// What "bounded" was judged on, for notes.
    fn scope(&self) -> String {
        if self.stiff_fallback {
            format!(
                "bounded read as ‖q_a‖∞ below the divergence bound over [0, {}] s",
                self.horizon
            )
        } else {
            format!(
                "reduced resolution: bounded read as reaching t = {} s within {} explicit steps below the divergence bound (the paper's run is 20 s; --full reruns a stalled run with Rodas4)",
                self.horizon, self.budget
            )
        }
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

    fn run(&self, ctx: &StudyContext<'_>) -> StudyOutput {
        let study = self.id();
        let mut out = StudyOutput::default();
        let names = ["q1", "q2", "phi_h", "s"];
        let paper = [4.47, 4.87, 3.02, 2.08];
        let delayed = DelayedRuns::new(ctx);
        let mut text = String::new();
        for v in Variant::ALL {
            let r = v
                .scenario("rover", &delayed.overrides())
                .and_then(|sc| delayed.run(&sc).map(|r| (sc, r)));
            let (sc, (res, m, rerun)) = match r {
                Ok(r) => r,
                Err(e) => return StudyOutput::failed(study, "fig2.9-setup", &e),
            };
            let id = v.id();
            let detail = format!(
                "{id}, {} s: RMSD% {}, {}, {} accepted steps{}",
                delayed.horizon,
                fmt_list(&m.rmsd_pct),
                outcome(&m),
                res.stats.accepted,
                if rerun {
                    " (rerun with Rodas4 after the explicit solver exhausted its step budget)"
                } else {
                    ""
                }
            );
            text.push_str(&format!("{detail}. "));
            out.claims.push(bounded_claim(
                Claim::qualitative(
                    &format!("fig2.9-bounded-{id}"),
                    study,
                    "the rover loop stays bounded with the 50 ms input delay and the velocity noise",
                    &outcome(&m),
                    m.completed,
                    format!("{}; {detail}", delayed.scope()),
                ),
                &m,
            ));
            if ctx.quick {
                if v.adaptive() {
                    for (i, n) in names.iter().enumerate() {
                        out.claims.push(Claim::not_run(
                            &format!("fig2.9-rmsd-{n}{}", v.reading.suffix()),
                            study,
                            serde_json::json!(paper[i]),
                            "%",
                            "the paper's RMSD% is over 20 s; the reduced resolution runs 3 s (see the fig2.9-bounded-* rows)",
                        ));
                    }
                }
                continue;
            }
            for (i, n) in names.iter().enumerate() {
                let val = if m.completed {
                    m.rmsd_pct[i].unwrap_or(f64::NAN)
                } else {
                    f64::NAN
                };
                let (cid, crit) = if v.adaptive() {
                    (
                        format!("fig2.9-rmsd-{n}{}", v.reading.suffix()),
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
                out.claims.push(Claim::numeric(
                    &cid,
                    study,
                    "%",
                    crit,
                    val,
                    format!("{}; {detail}", v.reading.label()),
                ));
            }
            if v.adaptive() {
                let (file, caption) = match v.reading {
                    Reading::Torque => (
                        "fig2_9.svg",
                        "Figs 2.9–2.10: q1, q2, φ_h and the speed s (solid) against their references (dashed), adaptive controller, u as joint torque, 50 ms input delay and velocity noise.",
                    ),
                    Reading::InertiaWeighted => (
                        "fig2_9_inertia_weighted.svg",
                        "Figs 2.9–2.10: q1, q2, φ_h and the speed s (solid) against their references (dashed), adaptive controller, torque u_T = M_a(q)(A_m r + u) (3.3), 50 ms input delay and velocity noise.",
                    ),
                };
                out.figures.push(figure(&sc, &res, file, caption));
            }
        }
        out.text = text;
        file_by_variant(out)
    }
}
