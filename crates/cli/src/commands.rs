//! The commands: each parses its input, calls into the libraries, and prints or writes results.

use crate::{EXIT_DIVERGED, Overrides};
use anyhow::{Context, Result};
use lacs_analysis::critical_delay::{CriticalDelayOptions, critical_delay};
use lacs_analysis::run_metrics;
use lacs_report::output::OutputDir;
use lacs_report::render_svg;
use lacs_reproduce::artifacts::{run_figures, trajectory_csv};
use lacs_reproduce::{Status, StudyContext};
use lacs_scenario::presets::PRESETS;
use lacs_sim::{Outcome, simulate};
use serde_json::json;
use std::path::{Path, PathBuf};

fn outcome_json(outcome: &Outcome) -> serde_json::Value {
    match outcome {
        Outcome::Completed => json!({"status": "completed"}),
        Outcome::Diverged { t, cause } => {
            json!({"status": "diverged", "diverged_at_s": t, "cause": format!("{cause:?}")})
        }
        Outcome::StepSizeUnderflow { t, h } => {
            json!({"status": "step-size-underflow", "at_s": t, "h": h})
        }
        Outcome::MaxStepsReached { t } => json!({"status": "max-steps", "at_s": t}),
        Outcome::InvalidInput(msg) => {
            json!({"status": "invalid-input", "message": msg.to_string()})
        }
    }
}

/// `lacs run`.
pub fn run(scenario: &str, out: Option<PathBuf>, as_json: bool, ov: &Overrides) -> Result<u8> {
    if crate::network_cmd::is_network(scenario) {
        return crate::network_cmd::run(scenario, out, as_json, ov);
    }
    let sc = lacs_scenario::load(scenario, &ov.to_set_list())?;
    let mut cl = sc.build_loop().context("building the closed loop")?;
    let start = std::time::Instant::now();
    let res = simulate(&mut cl, &sc.simulation);
    let wall = start.elapsed().as_secs_f64();
    let metrics = run_metrics(&res);
    let status = match res.outcome {
        Outcome::Completed => "completed",
        Outcome::Diverged { .. } => "diverged",
        Outcome::MaxStepsReached { .. } => "step-budget-exhausted",
        _ => "failed",
    };
    // The predictor–adaptation loop's ringing frequency at the final ‖r_t‖∞: what sets the
    // explicit steps when that loop is excited.
    let adaptation_loop_rad_s = res
        .trajectory
        .r_max
        .last()
        .and_then(|&m| cl.controller().adaptation_loop_frequency(m));
    let out_dir = out.unwrap_or_else(|| Path::new("out").join(&sc.name));
    let dir = OutputDir::create(&out_dir)?;
    dir.write(
        "trajectory.csv",
        trajectory_csv(&res, &cl.plant().state_names())?.as_bytes(),
    )?;
    let report = json!({
        "scenario": sc.name,
        "status": status,
        "diverged_at_s": res.diverged_at_s(),
        "outcome": outcome_json(&res.outcome),
        "input_delay_s": sc.input_delay_s,
        "metrics": metrics,
        "integrator": {
            "solver": match sc.simulation.fixed_step {
                Some(_) => "rk4",
                None => sc.simulation.solver.name(),
            },
            "accepted_steps": res.stats.accepted,
            "rejected_steps": res.stats.rejected,
            "rhs_evaluations": res.stats.rhs_evals,
            "jacobians": res.stats.jacobians,
            "switches": res.stats.switches,
            "adaptation_loop_rad_s": adaptation_loop_rad_s,
        },
    });
    dir.write(
        "metrics.json",
        serde_json::to_string_pretty(&report)?.as_bytes(),
    )?;
    for (name, fig) in run_figures(&sc, &res) {
        dir.write(&name, render_svg(&fig)?.as_bytes())?;
    }
    let written = dir.commit()?;
    if as_json {
        let mut r = report;
        r["output_dir"] = json!(written.display().to_string());
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!(
            "{}: {status}{}",
            sc.name,
            match res.diverged_at_s() {
                Some(t) => format!(" (diverged at t = {t:.3} s)"),
                None => String::new(),
            }
        );
        let fmt = |v: &[Option<f64>]| {
            v.iter()
                .map(|x| x.map_or("—".to_string(), |x| format!("{x:.3}")))
                .collect::<Vec<_>>()
                .join(", ")
        };
        println!("  overshoot %      [{}]", fmt(&metrics.overshoot_pct));
        println!("  settling time s  [{}]", fmt(&metrics.settling_time_s));
        println!("  RMSD %           [{}]", fmt(&metrics.rmsd_pct));
        println!(
            "  final error      [{}]",
            metrics
                .final_error
                .iter()
                .map(|e| format!("{e:.3e}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        println!(
            "  max |u|          [{}]",
            metrics
                .max_abs_u
                .iter()
                .map(|e| format!("{e:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        println!("  max ‖r̃‖∞         {:.3e}", metrics.max_prediction_error);
        println!(
            "  {} accepted / {} rejected steps, {} rhs evaluations, {wall:.2} s",
            res.stats.accepted, res.stats.rejected, res.stats.rhs_evals
        );
        println!("  wrote {}", written.display());
    }
    Ok(if !matches!(res.outcome, Outcome::Completed) {
        EXIT_DIVERGED
    } else {
        0
    })
}

/// The `description = "…"` line of a preset's TOML text.
fn description_of(toml_text: &str) -> &str {
    toml_text
        .lines()
        .find_map(|l| l.strip_prefix("description = \""))
        .and_then(|d| d.strip_suffix('"'))
        .unwrap_or("")
}

/// `lacs scenarios`: single-robot and network presets.
pub fn list_scenarios() -> Result<u8> {
    for p in PRESETS {
        let sc = lacs_scenario::parse(&format!("preset:{}", p.name), p.toml)?;
        println!("{:<22} {}", p.name, sc.description);
    }
    for p in lacs_network::NETWORK_PRESETS {
        println!("{:<22} {}", p.name, description_of(p.toml));
    }
    Ok(0)
}

/// `lacs scenario show`.
pub fn show_scenario(name: &str) -> Result<u8> {
    let text = lacs_scenario::presets::find(name)
        .map(|p| p.toml)
        .or_else(|| {
            lacs_network::NETWORK_PRESETS
                .iter()
                .find(|p| p.name == name)
                .map(|p| p.toml)
        })
        .with_context(|| {
            let names: Vec<&str> = PRESETS
                .iter()
                .map(|p| p.name)
                .chain(lacs_network::NETWORK_PRESETS.iter().map(|p| p.name))
                .collect();
            format!("no preset `{name}` (presets: {})", names.join(", "))
        })?;
    print!("{text}");
    Ok(0)
}

/// `lacs delay critical`.
pub fn critical(
    scenario: &str,
    opts: CriticalDelayOptions,
    as_json: bool,
    ov: &Overrides,
) -> Result<u8> {
    let sc = lacs_scenario::load(scenario, &ov.to_set_list())?;
    let CriticalDelayOptions {
        d_max: max_delay,
        bound,
        horizon,
        ..
    } = opts;
    let cd = critical_delay(&sc, &opts)?;
    if as_json {
        println!(
            "{}",
            serde_json::to_string(
                &json!({"scenario": sc.name, "options": opts, "result": cd, "critical_delay_s": cd.critical_delay_s})
            )?
        );
    } else {
        println!(
            "{}: critical input delay {:.4} s",
            sc.name, cd.critical_delay_s
        );
        match cd.first_unstable_s {
            Some(d) => println!("  first unstable delay {d:.4} s (bound {bound} over {horizon} s)"),
            None => println!("  stable over the whole scanned range [0, {max_delay}] s"),
        }
        if cd.non_monotone {
            let back: Vec<String> = cd
                .scan
                .windows(2)
                .filter(|w| !w[0].1 && w[1].1)
                .map(|w| format!("{:.4}", w[1].0))
                .collect();
            println!("  non-monotone: stable again from {} s", back.join(", "));
        }
        println!(
            "  {} simulations, {} right-hand-side evaluations",
            cd.simulations,
            cd.rhs_evaluations()
        );
        let exhausted = cd.budget_exhausted();
        if exhausted > 0 {
            println!(
                "  {exhausted} run(s) exhausted the step budget (--max-steps {}) inside the bound and count as unstable; a larger budget decides them",
                opts.max_steps
            );
        }
        if let Some(r) = cd.runs.iter().max_by_key(|r| r.rhs_evaluations) {
            let ringing = r.adaptation_loop_rad_s.map_or(String::new(), |w| {
                format!(", adaptation loop at {w:.3e} rad/s")
            });
            println!(
                "  costliest: delay {:.4} s, {} ({} evaluations, ‖r_t‖∞ = {:.3e}{ringing})",
                r.delay_s, r.outcome, r.rhs_evaluations, r.peak_r
            );
        }
    }
    Ok(0)
}

/// `lacs reproduce`.
pub fn reproduce(out: &Path, quick: bool, only: Option<&str>) -> Result<u8> {
    let start = std::time::Instant::now();
    let (summary, path) =
        lacs_reproduce::reproduce(out, &StudyContext { quick }, only, |i, n, s| {
            eprintln!(
                "[{}/{}] {} ({:.1} s)",
                i + 1,
                n,
                s.title(),
                start.elapsed().as_secs_f64()
            );
        })?;
    println!(
        "{} claims: {} reproduced, {} differ, {} not run — {}",
        summary.claims.len(),
        summary.count(Status::Reproduced),
        summary.count(Status::Differs),
        summary.count(Status::NotRun),
        path.join("index.html").display()
    );
    for c in summary
        .claims
        .iter()
        .filter(|c| c.status == Status::Differs)
    {
        println!(
            "  differs: {} — paper {}, ours {}",
            c.id, c.paper, c.measured
        );
    }
    Ok(0)
}

/// `lacs model inspect`.
pub fn inspect_model(
    model: &str,
    q: &[f64],
    qd: &[f64],
    platform: &str,
    as_json: bool,
) -> Result<u8> {
    use lacs_plants::inspect::{inspect, inspect_urdf, model_names};
    let qd: Vec<f64> = if qd.is_empty() {
        vec![0.0; q.len()]
    } else {
        qd.to_vec()
    };
    let ins = if model_names().contains(&model) {
        inspect(model, q, &qd)?
    } else if Path::new(model).is_file() {
        let p = lacs_plants::urdf_arm::Platform::from_name(platform)
            .with_context(|| format!("unknown platform `{platform}` (fixed, ship, rover)"))?;
        inspect_urdf(model, &p, q, &qd)?
    } else {
        anyhow::bail!(
            "no model or URDF file `{model}` (models: {})",
            model_names().join(", ")
        );
    };
    if as_json {
        println!(
            "{}",
            serde_json::to_string(&json!({
                "coordinates": ins.coordinates,
                "M": ins.m,
                "h": ins.h,
                "kinetic_energy": ins.kinetic_energy,
                "potential_energy": ins.potential_energy,
            }))?
        );
    } else {
        println!("coordinates: {}", ins.coordinates.join(", "));
        println!("M(q):");
        for row in &ins.m {
            println!(
                "  {}",
                row.iter()
                    .map(|v| format!("{v:12.5e}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            );
        }
        println!(
            "h(q, qd): {}",
            ins.h
                .iter()
                .map(|v| format!("{v:.5e}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        println!("kinetic energy   {:.6e} J", ins.kinetic_energy);
        println!("potential energy {:.6e} J", ins.potential_energy);
    }
    Ok(0)
}
