//! The commands: each parses its input, calls into the libraries, and prints or writes results.

use crate::stdout::{out, outln};
use crate::{EXIT_DIVERGED, Overrides, TableFormat};
use anyhow::{Result, bail};
use lacs_analysis::critical_delay::{CriticalDelayOptions, critical_delay};
use lacs_report::output::OutputDir;
use lacs_reproduce::streamed::{StreamError, write_run};
use lacs_scenario::Kind;
use lacs_scenario::presets::{NETWORK_PRESETS, PRESETS};
use serde_json::json;
use std::path::{Path, PathBuf};

/// `lacs run`.
pub fn run(
    scenario: &str,
    out: Option<PathBuf>,
    as_json: bool,
    format: TableFormat,
    ov: &Overrides,
) -> Result<u8> {
    let out_dir = out.unwrap_or_else(|| default_out_dir(scenario));
    let sc = match lacs_scenario::kind_of(scenario) {
        Kind::Network => {
            let sc = lacs_scenario::load_network(scenario, &crate::network_cmd::overrides(ov)?)?;
            return crate::network_cmd::run(&sc, &out_dir, as_json, format);
        }
        Kind::Robot => lacs_scenario::load(scenario, &ov.to_set_list()?)?,
    };
    crate::budget::check(
        &format!("lacs run {scenario}"),
        lacs_analysis::budget::streamed_run(&sc, format == TableFormat::Mat)?,
    )?;
    crate::budget::check_disk(
        &format!("lacs run {scenario}"),
        lacs_analysis::budget::streamed_run_disk(&sc, format == TableFormat::Mat)?,
    )?;
    let start = std::time::Instant::now();
    let dir = OutputDir::create(&out_dir)?;
    let streamed = write_run(&sc, &dir, format == TableFormat::Mat).map_err(|e| match e {
        StreamError::Build(e) => anyhow::Error::new(e).context("building the closed loop"),
        e => anyhow::Error::new(e),
    })?;
    let wall = start.elapsed().as_secs_f64();
    let (outcome, stats, metrics) = (
        &streamed.record.outcome,
        &streamed.record.stats,
        &streamed.metrics,
    );
    let report = streamed.summary.clone();
    let written = dir.commit()?;
    if as_json {
        let mut r = report;
        r["output_dir"] = json!(written.display().to_string());
        outln!("{}", serde_json::to_string(&r)?)?;
    } else {
        outln!("{}: {} ({})", sc.name, outcome.status(), outcome)?;
        let fmt = |v: &[Option<f64>]| {
            v.iter()
                .map(|x| x.map_or("—".to_string(), |x| format!("{x:.3}")))
                .collect::<Vec<_>>()
                .join(", ")
        };
        outln!("  overshoot %      [{}]", fmt(&metrics.overshoot_pct))?;
        outln!("  settling time s  [{}]", fmt(&metrics.settling_time_s))?;
        outln!("  RMSD %           [{}]", fmt(&metrics.rmsd_pct))?;
        outln!(
            "  final error      [{}]",
            metrics
                .final_error
                .iter()
                .map(|e| format!("{e:.3e}"))
                .collect::<Vec<_>>()
                .join(", ")
        )?;
        outln!(
            "  max |u|          [{}]",
            metrics
                .max_abs_u
                .iter()
                .map(|e| format!("{e:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        )?;
        outln!("  max ‖r̃‖∞         {:.3e}", metrics.max_prediction_error)?;
        outln!(
            "  {} accepted / {} rejected steps, {} rhs evaluations, {wall:.2} s",
            stats.accepted,
            stats.rejected,
            stats.rhs_evals
        )?;
        outln!("  wrote {}", written.display())?;
    }
    Ok(if !outcome.is_completed() {
        EXIT_DIVERGED
    } else {
        0
    })
}

/// `out/<name>` for `lacs run <name>`: the preset's name, or the file's name without its
/// extension (`my.toml` → `out/my`), whatever name the file gives its scenario.
fn default_out_dir(scenario: &str) -> PathBuf {
    let name = if lacs_scenario::presets::find(scenario).is_some() {
        scenario
    } else {
        Path::new(scenario)
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or(scenario)
    };
    Path::new("out").join(name)
}

/// `lacs scenarios`: single-robot and network presets, then the plant models of the catalog.
pub fn list_scenarios() -> Result<u8> {
    for p in PRESETS {
        let sc = lacs_scenario::parse(&format!("preset:{}", p.name), p.toml)?;
        outln!("{:<22} {}", p.name, sc.description)?;
    }
    for p in NETWORK_PRESETS {
        let sc = lacs_scenario::parse_network(&format!("preset:{}", p.name), p.toml)?;
        outln!("{:<22} {}", p.name, sc.description)?;
    }
    outln!(
        "\nplant models ([plant] model = …; `lacs scenario show <preset>` prints every parameter):"
    )?;
    for e in lacs_scenario::catalog::CATALOG {
        outln!("  {:<20} {}", e.model, e.summary)?;
    }
    Ok(0)
}

/// `lacs scenario show` (either kind).
pub fn show_scenario(name: &str) -> Result<u8> {
    out!("{}", lacs_scenario::show(name)?)?;
    Ok(0)
}

/// `lacs delay critical`.
pub fn critical(
    scenario: &str,
    opts: CriticalDelayOptions,
    as_json: bool,
    ov: &Overrides,
) -> Result<u8> {
    if lacs_scenario::kind_of(scenario) == Kind::Network {
        bail!(
            "`{scenario}` is a network scenario: `lacs delay critical` bisects the input delay of one \
             robot's loop, and a network's delay is the communication delay T on its edges. For T \
             use `lacs network conditions {scenario}` (the delay conditions of Chapter 6), or run \
             the network at chosen delays with `lacs run {scenario} --set delay.communication_s=…`"
        );
    }
    let sc = lacs_scenario::load(scenario, &ov.to_set_list()?)?;
    let CriticalDelayOptions {
        d_max: max_delay,
        bound,
        horizon,
        ..
    } = opts;
    opts.check().map_err(anyhow::Error::msg)?;
    crate::budget::check(
        &format!("lacs delay critical {scenario}"),
        lacs_analysis::budget::critical_delay(&sc, &opts, lacs_analysis::budget::threads())?,
    )?;
    let cd = critical_delay(&sc, &opts)?;
    if as_json {
        outln!(
            "{}",
            serde_json::to_string(&lacs_analysis::critical_delay_report(&sc.name, &opts, &cd))?
        )?;
    } else {
        outln!(
            "{}: critical input delay {:.4} s",
            sc.name,
            cd.critical_delay_s
        )?;
        match cd.first_unstable_s {
            Some(d) => outln!("  first unstable delay {d:.4} s (bound {bound} over {horizon} s)")?,
            None => outln!("  stable over the whole scanned range [0, {max_delay}] s")?,
        }
        if cd.non_monotone {
            let pockets: Vec<String> = cd
                .bounded_pockets
                .iter()
                .map(|(a, b)| format!("[{a:.4}, {b:.4}]"))
                .collect();
            outln!(
                "  non-monotone: bounded again on {} s (scan points); largest bounded delay {:.4} s",
                pockets.join(", "),
                cd.largest_bounded_delay_s
            )?;
        }
        outln!(
            "  {} simulations, {} right-hand-side evaluations",
            cd.simulations,
            cd.rhs_evaluations()
        )?;
        let exhausted = cd.budget_exhausted();
        if exhausted > 0 {
            outln!(
                "  {exhausted} run(s) exhausted the step budget (--max-steps {}) inside the bound and count as unstable; a larger budget decides them",
                opts.max_steps
            )?;
        }
        if let Some(r) = cd.runs.iter().max_by_key(|r| r.rhs_evaluations) {
            let ringing = r.adaptation_loop_rad_s.map_or(String::new(), |w| {
                format!(", adaptation loop at {w:.3e} rad/s")
            });
            outln!(
                "  costliest: delay {:.4} s, {} ({} evaluations, ‖r_t‖∞ = {:.3e}{ringing})",
                r.delay_s,
                r.outcome,
                r.rhs_evaluations,
                r.peak_r
            )?;
        }
    }
    Ok(0)
}

/// `lacs model list`.
pub fn list_models(markdown: bool) -> Result<u8> {
    if markdown {
        out!("{}", lacs_scenario::catalog::markdown())?;
        return Ok(0);
    }
    for e in lacs_scenario::catalog::CATALOG {
        outln!("{:<16} {}", e.model, e.summary)?;
        outln!("{:<16} keys: {}", "", e.keys.join(", "))?;
    }
    Ok(0)
}

/// `lacs model inspect`.
pub fn inspect_model(model: &str, q: &[f64], qd: &[f64], as_json: bool) -> Result<u8> {
    for (flag, v) in [("--q", q), ("--qd", qd)] {
        if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            anyhow::bail!("{flag}: entry {} is {x:?}; the state must be finite", i + 1);
        }
    }
    let qd: Vec<f64> = if qd.is_empty() {
        vec![0.0; q.len()]
    } else {
        qd.to_vec()
    };
    let spec = lacs_scenario::catalog::plant_of(model)?;
    let plant = spec.build()?;
    let ins = plant.inspect(q, &qd).map_err(|e| match e {
        lacs_plants::error::PlantError::Dimension {
            what,
            expected,
            got,
        } => anyhow::anyhow!(
            "--{what}: `{model}` has {expected} coordinates, so --{what} takes {expected} values, got {got}"
        ),
        e => anyhow::Error::new(e).context(format!("inspecting `{model}` ({})", spec.model())),
    })?;
    if as_json {
        outln!(
            "{}",
            serde_json::to_string(&json!({
                "coordinates": ins.coordinates,
                "M": ins.m,
                "h": ins.h,
                "kinetic_energy": ins.kinetic_energy,
                "potential_energy": ins.potential_energy,
            }))?
        )?;
    } else {
        outln!("coordinates: {}", ins.coordinates.join(", "))?;
        outln!("M(q):")?;
        for row in &ins.m {
            outln!(
                "  {}",
                row.iter()
                    .map(|v| format!("{v:12.5e}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            )?;
        }
        outln!(
            "h(q, qd): {}",
            ins.h
                .iter()
                .map(|v| format!("{v:.5e}"))
                .collect::<Vec<_>>()
                .join(", ")
        )?;
        outln!("kinetic energy   {:.6e} J", ins.kinetic_energy)?;
        outln!("potential energy {:.6e} J", ins.potential_energy)?;
    }
    Ok(0)
}
