//! `lacs analyze`: analyses of linear delay systems — characteristic roots (`spectrum`) and
//! curves of critical delays by Hopf continuation (`hopf`).

use anyhow::Result;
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
        AnalyzeAction::Spectrum(args) => spectrum(args),
        AnalyzeAction::Hopf(args) => hopf(args),
        AnalyzeAction::LtiMargin(args) => crate::lti_margin_cmd::run(args),
        AnalyzeAction::PadeBound(args) => crate::pade_cmd::run(args),
    }
}

fn spectrum(_args: SpectrumArgs) -> Result<u8> {
    anyhow::bail!("lacs analyze spectrum is not available in this build yet")
}

fn hopf(_args: HopfArgs) -> Result<u8> {
    anyhow::bail!("lacs analyze hopf is not available in this build yet")
}
