//! `lacs sweep`: a parameter sweep of a scenario (critical delay and run metrics over a grid), with
//! a progress bar, resume, shards, and `lacs sweep merge`.

use crate::stdout::{errln, outln};
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use lacs_analysis::critical_delay::{CriticalDelayOptions, SEARCH_MAX_STEPS};
use lacs_analysis::sweep::{
    HEADER_FILE, Metric, MetricSpec, Param, Progress, RESULTS_CSV, RESULTS_JSON, RunOptions, Shard,
    Sweep, atomic_temporary, merge, write_atomic,
};
use serde_json::json;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `lacs sweep …` and `lacs sweep merge …`.
#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    action: Option<SweepAction>,
    #[command(flatten)]
    run: SweepRunArgs,
}

#[derive(clap::Subcommand)]
enum SweepAction {
    /// Merge sweep directories (e.g. the shards of one sweep) into OUT; the results equal those
    /// of an unsharded run byte for byte.
    Merge {
        /// Output directory (must not hold a sweep yet).
        out: PathBuf,
        /// The sweep directories to merge.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
    },
}

/// A sweep over the cartesian product of the parameters (first parameter slowest).
#[derive(clap::Args)]
struct SweepRunArgs {
    /// Preset name or scenario file.
    #[arg(required = true)]
    scenario: Option<String>,
    /// A swept scenario key: `name=a..b:log:n`, `name=a..b:lin:n` or `name=v1,v2,…` (repeatable).
    /// Aliases: gamma, bandwidth, input-delay, predictor-delay.
    #[arg(
        long = "param",
        value_name = "SPEC",
        required = true,
        allow_hyphen_values = true
    )]
    params: Vec<String>,
    /// What to compute at each point (repeatable): critical-delay, rmsd, max-overshoot,
    /// max-settling, final-error, max-u, diverged-at.
    #[arg(
        long = "metric",
        value_name = "METRIC",
        default_value = "critical-delay"
    )]
    metrics: Vec<Metric>,
    /// Controller variant for every point (`filtered` or `model-reference`).
    #[arg(long)]
    variant: Option<String>,
    /// Any scenario key for every point, e.g. `--set controller.eps=0.05` (repeatable).
    #[arg(
        long = "set",
        value_name = "KEY.PATH=VALUE",
        allow_hyphen_values = true
    )]
    set: Vec<String>,
    /// Critical delay: bound on the monitored norm.
    #[arg(long, default_value_t = 10.0)]
    bound: f64,
    /// Horizon (s) of every simulation; the critical delay uses 20 s without it, run metrics the
    /// scenario's horizon.
    #[arg(long, value_name = "SECONDS")]
    horizon: Option<f64>,
    /// Critical delay: bisection resolution (s).
    #[arg(long, default_value_t = 5e-4)]
    tol: f64,
    /// Critical delay: largest delay scanned (s).
    #[arg(long, default_value_t = 0.5)]
    max_delay: f64,
    /// Critical delay: number of coarse scan intervals before bisection.
    #[arg(long, default_value_t = 50)]
    scan: usize,
    /// Critical delay: step budget of each run (replaces `simulation.max_steps`); a run that
    /// exhausts it counts as unstable and is counted in `budget_exhausted`.
    #[arg(long, default_value_t = SEARCH_MAX_STEPS)]
    max_steps: usize,
    /// Critical delay: continue each search from the previous point along the last `--param`
    /// (a few simulations per point instead of a scan; only a chain's first point scans, so
    /// `largest_bounded_delay_s` and `non_monotone` stay empty on the others).
    #[arg(long)]
    continuation: bool,
    /// Sweep directory (default: out/sweep/SCENARIO_NAME, with a shard suffix).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Continue the sweep in the directory: finished points are not recomputed.
    #[arg(long)]
    resume: bool,
    /// Compute only the points with index % n == i (with --continuation, whole chains: the
    /// points with (index / number of values of the last parameter) % n == i).
    #[arg(long, value_name = "I/N")]
    shard: Option<Shard>,
    /// Stop after computing this many points (continue later with --resume).
    #[arg(long, value_name = "N")]
    max_points: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// Runs `lacs sweep` or `lacs sweep merge`.
pub fn sweep(args: SweepArgs) -> Result<u8> {
    match args.action {
        Some(SweepAction::Merge { out, dirs }) => merge_dirs(&out, &dirs),
        None => run(args.run),
    }
}

/// The files a sweep writes into `dir` through a fixed temporary ([`atomic_temporary`]): their
/// temporaries are removed on SIGINT, SIGTERM or SIGHUP.
fn remove_temporaries_on_termination(dir: &Path) {
    for name in [
        HEADER_FILE,
        RESULTS_JSON,
        RESULTS_CSV,
        "timing.json",
        crate::sweep_plot::SWEEP_SVG,
    ] {
        lacs_report::output::remove_on_termination(atomic_temporary(dir, name));
    }
}

fn merge_dirs(out: &Path, dirs: &[PathBuf]) -> Result<u8> {
    remove_temporaries_on_termination(out);
    let rep = merge(out, dirs)?;
    crate::sweep_plot::write_sweep_plot(out)?;
    outln!(
        "merged {} points from {} directories into {}",
        rep.points,
        dirs.len(),
        out.display()
    )?;
    Ok(0)
}

fn run(a: SweepRunArgs) -> Result<u8> {
    let scenario = a.scenario.context("a scenario is required")?;
    let mut base = Vec::new();
    if let Some(v) = &a.variant {
        base.push(format!("controller.variant={v}"));
    }
    base.extend(a.set.iter().cloned());
    let cd = CriticalDelayOptions {
        d_max: a.max_delay,
        scan_intervals: a.scan,
        tol: a.tol,
        bound: a.bound,
        horizon: a.horizon.unwrap_or(CriticalDelayOptions::default().horizon),
        max_steps: a.max_steps,
    };
    let metric = MetricSpec::new(&a.metrics, cd, a.horizon)?.with_continuation(a.continuation)?;
    // The grid's size is checked before its values are built and held.
    let points: f64 = a
        .params
        .iter()
        .map(|p| Param::count_values(p).unwrap_or(1) as f64)
        .product();
    crate::budget::check(
        &format!("lacs sweep {scenario}"),
        lacs_analysis::budget::sweep(points, &Default::default(), 1),
    )?;
    let params = a
        .params
        .iter()
        .map(|p| Param::parse(p))
        .collect::<Result<Vec<_>, _>>()?;
    let sw = Sweep::new(&scenario, &base, params, metric)?;
    check_budget(&scenario, &sw)?;
    let shard = a.shard.unwrap_or_default();
    let dir = a.out.unwrap_or_else(|| {
        let name = &sw.spec().scenario_name;
        let leaf = if shard.count > 1 {
            format!("{name}-shard-{}-of-{}", shard.index, shard.count)
        } else {
            name.clone()
        };
        Path::new("out").join("sweep").join(leaf)
    });
    remove_temporaries_on_termination(&dir);
    let bar = if a.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr())
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{wide_bar}] {pos}/{len} points, ETA {eta_precise}",
        )?
        .progress_chars("=> "),
    );
    let start = Instant::now();
    let report = sw.run(
        &dir,
        &RunOptions {
            shard,
            resume: a.resume,
            max_points: a.max_points,
            cancel: None,
        },
        &|e| match e {
            Progress::Start { to_compute, .. } => {
                bar.set_length(to_compute as u64);
                bar.reset_eta();
            }
            Progress::Point { .. } => bar.inc(1),
        },
    )?;
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    let per_sim = (report.simulations > 0).then(|| wall / report.simulations as f64);
    let timing = json!({
        "wall_s": wall,
        "threads": report.threads,
        "points_computed": report.computed,
        "points_reused": report.reused,
        "simulations": report.simulations,
        "wall_s_per_point": (report.computed > 0).then(|| wall / report.computed as f64),
        "wall_s_per_simulation": per_sim,
        "thread_s_per_simulation": per_sim.map(|s| s * report.threads as f64),
        "timeline": report.timeline,
    });
    let mut bytes = serde_json::to_vec_pretty(&timing)?;
    bytes.push(b'\n');
    write_atomic(&dir, "timing.json", &bytes)?;
    errln!(
        "{} points computed, {} reused, {} simulations in {wall:.2} s on {} thread(s){}",
        report.computed,
        report.reused,
        report.simulations,
        report.threads,
        per_sim.map_or(String::new(), |s| format!(
            " ({:.1} ms per simulation)",
            1e3 * s
        )),
    );
    if report.dropped_torn_line {
        errln!("  dropped a torn last line of points.jsonl (its point was recomputed)");
    }
    if report.complete {
        let plot = match crate::sweep_plot::write_sweep_plot(&dir)? {
            Some(p) => format!(" and {}", p.display()),
            None => String::new(),
        };
        outln!(
            "{}: {} of {} points{} — wrote {}, {}{plot}",
            sw.spec().scenario_name,
            report.shard_points,
            report.total_points,
            if shard.count > 1 {
                format!(" (shard {}/{})", shard.index, shard.count)
            } else {
                String::new()
            },
            dir.join(RESULTS_CSV).display(),
            dir.join(RESULTS_JSON).display()
        )?;
    } else {
        outln!(
            "{}: {} of {} points of this shard finished — continue with --resume --out {}",
            sw.spec().scenario_name,
            report.reused + report.computed,
            report.shard_points,
            dir.display()
        )?;
    }
    Ok(0)
}

/// Refuses a sweep whose grid and concurrent points exceed the memory budget. A point's
/// memory depends on its values (a swept horizon or output step), so every corner of the grid
/// (each parameter at its first or last value; of the first [`CORNER_PARAMS`] parameters) is
/// estimated and the largest counts.
fn check_budget(scenario: &str, sw: &Sweep) -> Result<()> {
    use lacs_analysis::budget;
    let spec = sw.spec();
    let points: f64 = spec.params.iter().map(|p| p.values.len() as f64).product();
    let what = format!("lacs sweep {scenario}");
    let mut worst: Option<budget::Estimate> = None;
    for index in corner_indices(
        &spec
            .params
            .iter()
            .map(|p| p.values.len())
            .collect::<Vec<_>>(),
    ) {
        let sc = sw.point_scenario(index)?;
        let e = budget::sweep_point(&sc, &spec.metric)?;
        if worst.as_ref().is_none_or(|w| e.bytes() > w.bytes()) {
            worst = Some(e);
        }
    }
    crate::budget::check(
        &what,
        budget::sweep(points, &worst.unwrap_or_default(), budget::threads()),
    )
}

/// Parameters whose first and last values [`check_budget`] combines (2⁶ = 64 corners); later
/// parameters stay at their first value.
const CORNER_PARAMS: usize = 6;

/// Flat grid indices (first parameter slowest) of the corners of a grid with these value
/// counts.
fn corner_indices(lens: &[usize]) -> Vec<usize> {
    let k = lens.len().min(CORNER_PARAMS);
    (0..1usize << k)
        .map(|mask| {
            lens.iter().enumerate().fold(0usize, |flat, (i, &n)| {
                let at_last = i < k && mask & (1 << i) != 0;
                flat.saturating_mul(n)
                    .saturating_add(if at_last { n.saturating_sub(1) } else { 0 })
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(subcommand)]
        command: Top,
    }

    #[derive(clap::Subcommand)]
    enum Top {
        Sweep(SweepArgs),
    }

    fn lacs_sweep(args: &[&str]) -> Result<u8> {
        let cli = Cli::try_parse_from(std::iter::once("lacs").chain(args.iter().copied()))?;
        let Top::Sweep(a) = cli.command;
        sweep(a)
    }

    #[test]
    fn two_shards_merged_equal_the_unsharded_command_output() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = |n: &str| tmp.path().join(n).to_str().unwrap().to_string();
        let common = [
            "sweep",
            "ch4-3d",
            "--param",
            "gamma=1e3..1e5:log:3",
            "--metric",
            "final-error",
            "--metric",
            "max-u",
            "--variant",
            "model-reference",
            "--horizon",
            "2",
            "--quiet",
        ];
        let with = |extra: &[&str]| -> Vec<String> {
            common.iter().chain(extra).map(|s| s.to_string()).collect()
        };
        let run = |args: Vec<String>| {
            let v: Vec<&str> = args.iter().map(String::as_str).collect();
            lacs_sweep(&v)
        };
        assert_eq!(run(with(&["--out", &dir("all")])).unwrap(), 0);
        for i in 0..2 {
            let s = format!("{i}/2");
            assert_eq!(
                run(with(&["--shard", &s, "--out", &dir(&format!("s{i}"))])).unwrap(),
                0
            );
        }
        lacs_sweep(&["sweep", "merge", &dir("m"), &dir("s0"), &dir("s1")]).unwrap();
        for f in [RESULTS_CSV, RESULTS_JSON] {
            assert_eq!(
                std::fs::read(tmp.path().join("all").join(f)).unwrap(),
                std::fs::read(tmp.path().join("m").join(f)).unwrap(),
                "{f}"
            );
        }
        // --variant is a base override of every point
        let v: serde_json::Value = serde_json::from_slice(
            &std::fs::read(tmp.path().join("all").join(RESULTS_JSON)).unwrap(),
        )
        .unwrap();
        assert_eq!(
            v["spec"]["base_overrides"],
            json!(["controller.variant=model-reference"])
        );
        assert_eq!(v["rows"].as_array().unwrap().len(), 3);
        // timings live apart from the results
        let t: serde_json::Value = serde_json::from_slice(
            &std::fs::read(tmp.path().join("all").join("timing.json")).unwrap(),
        )
        .unwrap();
        assert_eq!(t["simulations"], 3);
    }

    #[test]
    fn bad_specs_are_usage_errors() {
        // a malformed --param is read as text and refused by its parser (the grid's size is
        // checked before its values are built), still before any run
        let e = Param::parse("gamma=1..2:cubic:3").unwrap_err();
        assert!(
            e.to_string().contains("spacing must be `lin` or `log`"),
            "{e}"
        );
        for (args, want) in [
            (
                vec!["sweep", "ch4-3d", "--param", "gamma=1,2", "--metric", "rms"],
                "unknown metric `rms`",
            ),
            (
                vec!["sweep", "ch4-3d", "--param", "gamma=1,2", "--shard", "2/2"],
                "i must be below n",
            ),
            (vec!["sweep", "ch4-3d"], "--param"),
        ] {
            let e = Cli::try_parse_from(std::iter::once("lacs").chain(args.iter().copied()))
                .err()
                .unwrap_or_else(|| panic!("{args:?} parsed"));
            assert_eq!(e.exit_code(), crate::EXIT_BAD_INPUT as i32);
            assert!(e.to_string().contains(want), "{args:?}: {e}");
        }
    }
}
