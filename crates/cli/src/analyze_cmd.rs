//! `lacs analyze`: analyses of linear delay systems — characteristic roots (`spectrum`) and
//! curves of critical delays by Hopf continuation (`hopf`) — and the bounds of the theorems.

use crate::stdout::{errln, outln};
use anyhow::{Context, Result, bail};
use lacs_analysis::dde_reports::{HopfSettings, hopf_study, spectrum, spectrum_report};
use lacs_analysis::dde_spectrum::{LinearSystem, load_system};
use lacs_lti::Branch;
use lacs_report::csv_out::{format_f64, write_columns};
use lacs_report::output::OutputDir;
use lacs_report::{Figure, render_svg};
use lacs_reproduce::chapter3_hopf::{branches_panel, intervals_panel, roots_panel};
use std::path::PathBuf;

/// The `lacs analyze` subcommands.
#[derive(clap::Subcommand)]
pub enum AnalyzeAction {
    /// Rightmost characteristic roots of a linear DDE z' = A0 z + Σ A_k z(t − τ_k), by
    /// Chebyshev collocation refined by Newton, with their residuals.
    Spectrum(SpectrumArgs),
    /// Curves of critical delay versus a parameter by pseudo-arclength continuation of
    /// det Δ(jΩ) = 0, with folds, crossing directions and the delay intervals along a line.
    Hopf(HopfArgs),
    /// The LTI estimate of the time-delay margin of Sec 3.2 (ω_gc, β_σ, φ_m, τ_m) with the
    /// singular-value plots of Fig 3.5.
    LtiMargin(crate::lti_margin_cmd::LtiMarginArgs),
    /// The Padé lower bound ε_l on the time-delay margin of a Chapter 4 example (Sec 4.5), with
    /// ε_us (4.59) and the critical bandwidth at ε = 0.
    PadeBound(crate::pade_cmd::PadeBoundArgs),
    /// The computable bounds of Chapter 2 for a robot scenario: Lemma 2.3 (2.40) along its run,
    /// the filter bounds (2.11), (2.16), (2.64) and the stability condition (2.65) on k.
    Ch2Bounds(crate::ch2_bounds_cmd::Ch2BoundsArgs),
}

/// Arguments of `lacs analyze spectrum`.
#[derive(clap::Args)]
pub struct SpectrumArgs {
    /// `scalar-l1` (the example of Sec 3.3) or a TOML file with `a0` and `[[delayed]]` matrices.
    pub system: String,
    /// Adaptive gain Γ of `scalar-l1`.
    #[arg(long, allow_hyphen_values = true)]
    pub gamma: Option<f64>,
    /// Input delay τ (s) of `scalar-l1`.
    #[arg(long, allow_hyphen_values = true)]
    pub tau: Option<f64>,
    /// Filter bandwidth ω (rad/s) of `scalar-l1`.
    #[arg(long, allow_hyphen_values = true)]
    pub omega: Option<f64>,
    /// Any parameter of the system, `name=value` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// Number of rightmost roots reported.
    #[arg(long, default_value_t = 8)]
    pub count: usize,
    /// Chebyshev collocation intervals.
    #[arg(long, default_value_t = 24)]
    pub collocation: usize,
    /// Write the roots (CSV) and their plot in the complex plane (SVG) to this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `lacs analyze hopf`.
#[derive(clap::Args)]
pub struct HopfArgs {
    /// `scalar-l1` (the example of Sec 3.3) or a TOML file with a `[param]` table.
    pub system: String,
    /// The continued parameter (`gamma` or `omega` for `scalar-l1`).
    #[arg(long, default_value = "gamma")]
    pub param: String,
    /// Parameter window `a..b`.
    #[arg(long, default_value = "1..5000")]
    pub range: String,
    /// Largest delay (s).
    #[arg(long, default_value_t = 1.0)]
    pub tau_max: f64,
    /// Gain Γ of `scalar-l1` when it is not the parameter.
    #[arg(long, allow_hyphen_values = true)]
    pub gamma: Option<f64>,
    /// Bandwidth ω of `scalar-l1` when it is not the parameter.
    #[arg(long, allow_hyphen_values = true)]
    pub omega: Option<f64>,
    /// Any other parameter of the system, `name=value` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// Parameter values where crossings are searched before continuing.
    #[arg(long, default_value_t = 6)]
    pub seeds: usize,
    /// Rightmost roots tracked when searching crossings (raise it, with --seeds, when the
    /// interval check along --at reports a missed curve).
    #[arg(long, default_value_t = 12)]
    pub roots: usize,
    /// List the stable and unstable delay intervals along this parameter value.
    #[arg(long, allow_hyphen_values = true)]
    pub at: Option<f64>,
    /// Output directory for branches.csv and branches.svg.
    #[arg(long, default_value = "out/hopf")]
    pub out: PathBuf,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs one `lacs analyze` subcommand; returns the process exit code.
pub fn run(action: AnalyzeAction) -> Result<u8> {
    match action {
        AnalyzeAction::Spectrum(args) => spectrum_cmd(args),
        AnalyzeAction::Hopf(args) => hopf(args),
        AnalyzeAction::LtiMargin(args) => crate::lti_margin_cmd::run(args),
        AnalyzeAction::PadeBound(args) => crate::pade_cmd::run(args),
        AnalyzeAction::Ch2Bounds(args) => crate::ch2_bounds_cmd::run(args),
    }
}

/// The system with `--gamma`, `--omega` and `--set name=value` applied.
fn system_with(
    spec: &str,
    gamma: Option<f64>,
    omega: Option<f64>,
    set: &[String],
) -> Result<LinearSystem> {
    let mut sys = load_system(spec)?;
    if let Some(g) = gamma {
        sys.set_param("gamma", g)?;
    }
    if let Some(w) = omega {
        sys.set_param("omega", w)?;
    }
    for kv in set {
        let (k, v) = kv
            .split_once('=')
            .with_context(|| format!("--set {kv}: expected NAME=VALUE"))?;
        let v: f64 = v
            .trim()
            .parse()
            .with_context(|| format!("--set {kv}: `{v}` is not a number"))?;
        sys.set_param(k.trim(), v)?;
    }
    Ok(sys)
}

fn spectrum_cmd(args: SpectrumArgs) -> Result<u8> {
    let mut sys = system_with(&args.system, args.gamma, args.omega, &args.set)?;
    if let Some(tau) = args.tau {
        sys.set_delay(tau)?;
    }
    let roots = spectrum(&sys, args.count, args.collocation).context("--count / --collocation")?;
    if let Some(dir) = &args.out {
        let out = OutputDir::create(dir)?;
        let cols = vec![
            roots.iter().map(|r| r.re).collect(),
            roots.iter().map(|r| r.im).collect(),
            roots.iter().map(|r| r.residual).collect(),
        ];
        let header = ["re_1_s", "im_rad_s", "residual"].map(String::from);
        out.write("roots.csv", write_columns(&header, &cols)?.as_bytes())?;
        let fig = Figure {
            title: format!("Characteristic roots of {}", sys.name),
            panels: vec![roots_panel(
                &format!(
                    "{} rightmost roots (collocation N = {})",
                    roots.len(),
                    args.collocation
                ),
                &roots,
            )],
        };
        out.write("roots.svg", render_svg(&fig)?.as_bytes())?;
        out.commit()?;
    }
    if args.json {
        outln!("{}", spectrum_report(&roots))?;
    } else {
        outln!("{} — rightmost characteristic roots", sys.name)?;
        outln!(
            "{:>14} {:>14} {:>10}",
            "Re λ (1/s)",
            "Im λ (rad/s)",
            "residual"
        )?;
        for r in &roots {
            // a collocation eigenvalue far from the origin may not be refined to a root
            let converged = r.residual <= 1e-6 * (1.0 + r.re.hypot(r.im));
            outln!(
                "{:>14.6} {:>14.6} {:>10.1e}{}",
                r.re,
                r.im,
                r.residual,
                if converged {
                    ""
                } else {
                    "  not converged: raise --collocation"
                }
            )?;
        }
        let unstable = roots.iter().filter(|r| r.re > 0.0).count();
        outln!(
            "{}",
            if unstable == 0 {
                "all listed roots in the left half plane: stable".to_string()
            } else {
                format!("{unstable} root(s) in the right half plane: unstable")
            }
        )?;
        if let Some(dir) = &args.out {
            outln!("wrote {}/roots.csv and roots.svg", dir.display())?;
        }
    }
    Ok(0)
}

/// `a..b` with finite a < b.
fn parse_range(s: &str) -> Result<(f64, f64)> {
    let (a, b) = s
        .split_once("..")
        .with_context(|| format!("--range {s}: expected a..b"))?;
    let a: f64 = a
        .trim()
        .parse()
        .with_context(|| format!("--range {s}: bad start"))?;
    let b: f64 = b
        .trim()
        .parse()
        .with_context(|| format!("--range {s}: bad end"))?;
    if !(a.is_finite() && b.is_finite() && a < b) {
        bail!("--range {s}: needs finite a < b");
    }
    Ok((a, b))
}

fn hopf(args: HopfArgs) -> Result<u8> {
    let sys = system_with(&args.system, args.gamma, args.omega, &args.set)?;
    let range = parse_range(&args.range)?;
    let study = hopf_study(
        &sys,
        &HopfSettings {
            param: args.param.clone(),
            range,
            tau_max_s: args.tau_max,
            seeds: args.seeds,
            roots: args.roots,
            at: args.at,
        },
    )
    .context("--param / --range / --tau-max / --seeds / --roots / --at")?;
    let (branches, folds, log_param) = (&study.branches, &study.folds, study.log_param);
    let name = &args.param;
    let line = study.line.as_ref().map(|l| (l.at, &l.cuts, &l.intervals));
    let out = OutputDir::create(&args.out)?;
    out.write("branches.csv", branches_csv(name, branches).as_bytes())?;
    let axis = match name.as_str() {
        "gamma" => "Γ".to_string(),
        "omega" => "ω (rad/s)".to_string(),
        other => other.to_string(),
    };
    let mut panels = vec![branches_panel(
        &format!("Hopf curves of {}", sys.name),
        &axis,
        &[(String::new(), branches.clone())],
        log_param,
    )];
    if let Some((at, _, intervals)) = &line {
        panels.push(intervals_panel(
            &format!("delay intervals along {name} = {at}"),
            intervals,
            &[],
        ));
    }
    let fig = Figure {
        title: format!("Critical delay versus {name}"),
        panels,
    };
    out.write("branches.svg", render_svg(&fig)?.as_bytes())?;
    let summary = study.report();
    let missed = study.missed();
    if !missed.is_empty() {
        errln!(
            "warning: a Hopf curve was missed ({}); raise --seeds / --roots",
            missed.join("; ")
        );
    }
    out.write(
        "hopf.json",
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    let dir = out.commit()?;
    if args.json {
        outln!("{summary}")?;
    } else {
        outln!(
            "{}: {} Hopf branch(es) over {name} ∈ [{}, {}], τ ≤ {} s; {} fold(s)",
            sys.name,
            branches.len(),
            range.0,
            range.1,
            args.tau_max,
            folds.len()
        )?;
        for (p, tau) in folds {
            outln!("  fold at {name} = {p:.4}, τ = {tau:.5} s")?;
        }
        if let Some((at, cuts, intervals)) = &line {
            outln!("along {name} = {at}:")?;
            for c in *cuts {
                outln!(
                    "  cut at τ = {:.5} s, Ω = {:.4} rad/s, {}",
                    c.tau,
                    c.omega,
                    if c.crossing > 0.0 {
                        "loses stability"
                    } else {
                        "regains stability"
                    }
                )?;
            }
            for iv in *intervals {
                outln!(
                    "  τ ∈ [{:.5}, {:.5}] s: {} ({} right-half-plane roots)",
                    iv.from_s,
                    iv.to_s,
                    if iv.is_stable() { "stable" } else { "unstable" },
                    iv.unstable_roots
                )?;
            }
        }
        outln!(
            "wrote {}/branches.csv, branches.svg, hopf.json",
            dir.display()
        )?;
    }
    Ok(0)
}

/// `branch,<param>,tau_s,omega_hopf_rad_s`, one row per continuation point.
fn branches_csv(param: &str, branches: &[Branch]) -> String {
    let mut s = format!("branch,{param},tau_s,omega_hopf_rad_s\n");
    for (i, b) in branches.iter().enumerate() {
        for (p, tau, om) in &b.points {
            s.push_str(&format!(
                "{i},{},{},{}\n",
                format_f64(*p),
                format_f64(*tau),
                format_f64(*om)
            ));
        }
    }
    s
}
