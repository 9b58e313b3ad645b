//! `lacs`: model-free adaptive control of underactuated robots with delays — simulate a scenario,
//! analyse its delay robustness, and reproduce the dissertation's figures.

mod analyze_cmd;
mod budget;
mod ch2_bounds_cmd;
mod commands;
mod completions;
mod lti_margin_cmd;
mod network_cmd;
mod pade_cmd;
mod reproduce_cmd;
mod signals;
mod stdout;
mod sweep_cmd;
mod sweep_plot;

use clap::{CommandFactory, Parser, Subcommand};
use lacs_analysis::critical_delay::{CriticalDelayOptions, SEARCH_MAX_STEPS};
use std::path::PathBuf;
use std::process::ExitCode;

/// Exit code for bad input (malformed scenario, invalid parameter, unknown preset).
pub const EXIT_BAD_INPUT: u8 = 2;
/// Horizon of every run of `lacs delay critical` unless `--horizon` says otherwise (s).
const CRITICAL_HORIZON_S: f64 = 20.0;
/// Exit code when the simulated system diverged (results are still written).
pub const EXIT_DIVERGED: u8 = 1;

#[derive(Parser)]
#[command(
    name = "lacs",
    version,
    about = "Model-free adaptive control of underactuated robots with delays"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Memory budget (GB): an input whose estimated memory exceeds it is refused before
    /// anything runs, with the estimate (exit code 2); `inf` lifts the limit.
    #[arg(long, global = true, value_name = "GB", default_value_t = 2.0)]
    max_memory: f64,
    /// Disk budget (GB) of `lacs run`'s trajectory files, which are streamed to disk: a run
    /// whose files would exceed it is refused before anything runs (exit code 2); `inf` lifts
    /// the limit.
    #[arg(long, global = true, value_name = "GB", default_value_t = 20.0)]
    max_disk: f64,
}

/// Scenario overrides shared by the commands that run a scenario.
#[derive(clap::Args, Clone, Default)]
pub struct Overrides {
    /// Input delay ε (s): the plant receives u(t − ε).
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    pub input_delay: Option<f64>,
    /// Adaptive gain Γ.
    #[arg(long, allow_hyphen_values = true)]
    pub gamma: Option<f64>,
    /// First-order filter bandwidth k (rad/s).
    #[arg(long, value_name = "RAD_PER_S", allow_hyphen_values = true)]
    pub bandwidth: Option<f64>,
    /// Simulation horizon (s).
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    pub horizon: Option<f64>,
    /// Seed of the measurement noise.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Any scenario key, e.g. `--set controller.eps=0.05` (repeatable).
    #[arg(
        long = "set",
        value_name = "KEY.PATH=VALUE",
        allow_hyphen_values = true
    )]
    pub set: Vec<String>,
}

impl Overrides {
    /// All overrides as `key.path=value` strings, first-class flags first.
    ///
    /// # Errors
    /// A flag and a `--set` of the same key (`--gamma 3 --set controller.gamma=4`): which one
    /// is meant is not clear, so neither wins.
    pub fn to_set_list(&self) -> anyhow::Result<Vec<String>> {
        let flags = [
            (
                "--input-delay",
                "delay.input_s",
                self.input_delay.map(toml_float),
            ),
            ("--gamma", "controller.gamma", self.gamma.map(toml_float)),
            (
                "--bandwidth",
                "controller.bandwidth_rad_s",
                self.bandwidth.map(toml_float),
            ),
            (
                "--horizon",
                "simulation.horizon_s",
                self.horizon.map(toml_float),
            ),
            ("--seed", "noise.seed", self.seed.map(|s| s.to_string())),
        ];
        let mut v = Vec::new();
        for (flag, key, value) in flags {
            let Some(value) = value else { continue };
            if let Some(set) = self
                .set
                .iter()
                .find(|s| s.split_once('=').is_some_and(|(k, _)| k.trim() == key))
            {
                anyhow::bail!("`{flag} {value}` and `--set {set}` both set `{key}`; give one");
            }
            v.push(format!("{key}={value}"));
        }
        v.extend(self.set.iter().cloned());
        Ok(v)
    }
}

/// A float as a TOML value (`nan`, `inf` and `-inf` spelled the TOML way).
fn toml_float(x: f64) -> String {
    match x {
        x if x.is_nan() => "nan".to_string(),
        f64::INFINITY => "inf".to_string(),
        f64::NEG_INFINITY => "-inf".to_string(),
        x => format!("{x:?}"),
    }
}

/// Scenario overrides of `delay critical`: those of `run` less the input delay, which the
/// search itself varies.
#[derive(clap::Args, Clone, Default)]
pub struct SearchOverrides {
    /// Adaptive gain Γ.
    #[arg(long, allow_hyphen_values = true)]
    pub gamma: Option<f64>,
    /// First-order filter bandwidth k (rad/s).
    #[arg(long, value_name = "RAD_PER_S", allow_hyphen_values = true)]
    pub bandwidth: Option<f64>,
    /// Horizon of every search run (s); default 20 s.
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    pub horizon: Option<f64>,
    /// Seed of the measurement noise.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Any scenario key, e.g. `--set controller.eps=0.05` (repeatable).
    #[arg(
        long = "set",
        value_name = "KEY.PATH=VALUE",
        allow_hyphen_values = true
    )]
    pub set: Vec<String>,
}

impl SearchOverrides {
    /// The same overrides as those of `run` (no input delay).
    pub fn to_overrides(&self) -> Overrides {
        Overrides {
            input_delay: None,
            gamma: self.gamma,
            bandwidth: self.bandwidth,
            horizon: self.horizon,
            seed: self.seed,
            set: self.set.clone(),
        }
    }
}

/// The files a run writes its trajectory table to.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TableFormat {
    /// trajectory.csv only.
    Csv,
    /// trajectory.csv and trajectory.mat.
    Mat,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate a scenario (a preset name or a TOML file) and write its results.
    Run {
        /// Preset name (see `lacs scenarios`) or path to a scenario TOML file.
        scenario: String,
        /// Output directory (default: out/NAME, NAME the preset or the file name without
        /// `.toml`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print one JSON object on stdout instead of the summary.
        #[arg(long)]
        json: bool,
        /// Trajectory table format: `csv` writes trajectory.csv; `mat` also trajectory.mat
        /// (MATLAB Level 5, one double column per CSV column, same names).
        #[arg(long, value_enum, default_value_t = TableFormat::Csv)]
        format: TableFormat,
        #[command(flatten)]
        overrides: Overrides,
    },
    /// List the built-in scenarios.
    Scenarios,
    /// Inspect a plant model: coordinates, M(q), h(q, q̇), energies.
    Model {
        #[command(subcommand)]
        action: ModelAction,
    },
    /// Inspect built-in scenarios.
    Scenario {
        #[command(subcommand)]
        action: ScenarioAction,
    },
    /// Delay-robustness analyses.
    Delay {
        #[command(subcommand)]
        action: DelayAction,
    },
    /// Analyses of linear delay systems: characteristic roots and Hopf curves.
    Analyze {
        #[command(subcommand)]
        action: analyze_cmd::AnalyzeAction,
    },
    /// Parameter sweeps: a metric over a grid of scenario overrides, resumable and shardable.
    Sweep(sweep_cmd::SweepArgs),
    #[command(flatten)]
    Net(network_cmd::NetworkCommand),
    /// Regenerate the dissertation's figures and claims, side by side with the paper, study by
    /// study (a rerun recomputes only what changed; a stopped run resumes).
    Reproduce(reproduce_cmd::ReproduceArgs),
    /// Print a shell completion script (e.g. `lacs completions bash > ~/.local/share/bash-completion/completions/lacs`).
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
    /// Print the man page (`lacs man | man -l -`), or write one page per command into a directory.
    Man {
        /// Write `lacs.1`, `lacs-run.1`, … into this directory instead.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

#[derive(Subcommand)]
enum ModelAction {
    /// List the plant models of the catalog with their `[plant]` keys and defaults.
    List {
        /// Print the Markdown section of docs/scenario.md.
        #[arg(long)]
        markdown: bool,
    },
    /// Print the coordinate names, M(q), h(q, q̇) = C(q, q̇)q̇ + G(q) (gravity only) and the
    /// kinetic and gravitational potential energies at a state.
    Inspect {
        /// A plant model (`lacs scenarios` lists them) with its default parameters, a scenario
        /// (preset or TOML file, e.g. one with `model = "lagrangian"`) whose plant to inspect, or
        /// a URDF file.
        model: String,
        /// Coordinates, comma-separated, in the model's order.
        #[arg(long, allow_hyphen_values = true, value_delimiter = ',')]
        q: Vec<f64>,
        /// Coordinate rates, comma-separated (default zeros).
        #[arg(long, allow_hyphen_values = true, value_delimiter = ',')]
        qd: Vec<f64>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Subcommand)]
enum ScenarioAction {
    /// Print a preset's or file's TOML (which `lacs run` accepts unchanged), with every
    /// physical parameter of its plant written out at its value.
    Show {
        /// Preset name or scenario file.
        preset: String,
    },
}

#[derive(Subcommand)]
enum DelayAction {
    /// The largest input delay for which the response stays within a bound over the horizon.
    Critical {
        /// Preset name or scenario file.
        scenario: String,
        /// Bound on the monitored norm (‖q_a‖∞ for arms, ‖r‖∞ for Chapter 4 systems).
        #[arg(long, default_value_t = 10.0)]
        bound: f64,
        /// Bisection resolution (s).
        #[arg(long, default_value_t = 5e-4)]
        tol: f64,
        /// Largest delay scanned (s).
        #[arg(long, default_value_t = 0.5)]
        max_delay: f64,
        /// Number of coarse scan intervals before bisection.
        #[arg(long, default_value_t = 50)]
        scan: usize,
        /// Step budget of each run (replaces `simulation.max_steps`); a run that exhausts it counts
        /// as unstable and is reported.
        #[arg(long, default_value_t = SEARCH_MAX_STEPS)]
        max_steps: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        overrides: SearchOverrides,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    signals::clean_up_on_termination();
    if let Err(e) = budget::set(cli.max_memory).and_then(|()| budget::set_disk(cli.max_disk)) {
        stdout::errln!("error: {e:#}");
        return ExitCode::from(EXIT_BAD_INPUT);
    }
    let result = match cli.command {
        Command::Run {
            scenario,
            out,
            json,
            format,
            overrides,
        } => commands::run(&scenario, out, json, format, &overrides),
        Command::Scenarios => commands::list_scenarios(),
        Command::Model {
            action: ModelAction::List { markdown },
        } => commands::list_models(markdown),
        Command::Model {
            action: ModelAction::Inspect { model, q, qd, json },
        } => commands::inspect_model(&model, &q, &qd, json),
        Command::Scenario {
            action: ScenarioAction::Show { preset },
        } => commands::show_scenario(&preset),
        Command::Delay {
            action:
                DelayAction::Critical {
                    scenario,
                    bound,
                    tol,
                    max_delay,
                    scan,
                    max_steps,
                    json,
                    overrides,
                },
        } => commands::critical(
            &scenario,
            CriticalDelayOptions {
                d_max: max_delay,
                scan_intervals: scan,
                tol,
                bound,
                horizon: overrides.horizon.unwrap_or(CRITICAL_HORIZON_S),
                max_steps,
            },
            json,
            &overrides.to_overrides(),
        ),
        Command::Analyze { action } => analyze_cmd::run(action),
        Command::Sweep(args) => sweep_cmd::sweep(args),
        Command::Net(cmd) => network_cmd::dispatch(cmd),
        Command::Reproduce(args) => reproduce_cmd::run(&args),
        Command::Completions { shell } => completions::completions(Cli::command(), shell),
        Command::Man { out } => completions::man(Cli::command(), out.as_deref()),
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            stdout::errln!("error: {}", error_report(&e));
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
}

/// An error and its causes on one line, each cause once: a cause whose text the message
/// already contains (many errors repeat their source) is not repeated.
fn error_report(e: &anyhow::Error) -> String {
    let mut report = e.to_string();
    for cause in e.chain().skip(1) {
        let text = cause.to_string();
        if !report.contains(&text) {
            report.push_str(": ");
            report.push_str(&text);
        }
    }
    report
}
