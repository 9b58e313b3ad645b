//! `lacs analyze lti-margin`: the LTI estimate of the time-delay margin of Sec 3.2 for a
//! scenario — ω_gc, β_σ, φ_m (3.17), τ_m (3.18) — with the singular-value plots of Fig 3.5 and
//! the exact delay margin of the same linear loop.

use crate::stdout::outln;
use crate::{EXIT_DIVERGED, Overrides};
use anyhow::Result;
use lacs_analysis::linearize::{InputForm, linearize_scenario};
use lacs_analysis::lti_margin::{
    DelayMarginOptions, LtiLoop, MarginOptions, lti_delay_margin, lti_margin, margin_report,
    sigma_curves,
};
use lacs_report::csv_out::write_columns;
use lacs_report::output::OutputDir;
use lacs_report::{Figure, render_svg};
use lacs_reproduce::chapter3_delay::fig_3_5_sigma_panels;
use serde_json::json;
use std::path::PathBuf;

/// Which torque map the linearisation uses.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum InputFormArg {
    /// u is the joint torque (our closed loop).
    Torque,
    /// u_T = M(q)(A_m r + u), the decomposition (3.3) of the dissertation.
    ComputedTorque,
}

/// Arguments of `lacs analyze lti-margin`.
#[derive(clap::Args)]
pub struct LtiMarginArgs {
    /// Preset name or scenario TOML (a fully actuated arm with a constant reference).
    pub scenario: String,
    /// Torque map of the linearisation (default: the scenario's `plant.input_form`; `torque`
    /// there is `torque` here, `inertia-weighted` (3.3) is `computed-torque`).
    #[arg(long, value_enum)]
    pub input_form: Option<InputFormArg>,
    /// Lowest frequency of the scan (rad/s).
    #[arg(long, default_value_t = 1e-2)]
    pub omega_min: f64,
    /// Highest frequency of the scan (rad/s).
    #[arg(long, default_value_t = 1e4)]
    pub omega_max: f64,
    /// Log-spaced frequencies scanned before refinement.
    #[arg(long, default_value_t = 1200)]
    pub points: usize,
    /// Largest delay of the exact delay-margin scan of the linear loop (s).
    #[arg(long, default_value_t = 0.5)]
    pub tau_max: f64,
    /// Write sigma.csv, margin.json and the two Fig 3.5 singular-value plots here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub overrides: LoopOverrides,
}

/// The scenario overrides that change the linear loop: the filter bandwidth and any key (the
/// margin is the delay itself, and the linearisation runs no simulation, so neither an input
/// delay, Γ, a horizon nor a noise seed means anything here).
#[derive(clap::Args)]
pub struct LoopOverrides {
    /// First-order filter bandwidth k (rad/s).
    #[arg(long, value_name = "RAD_PER_S", allow_hyphen_values = true)]
    pub bandwidth: Option<f64>,
    /// Any scenario key, e.g. `--set controller.a_m=[-10,-10,-10]` (repeatable).
    #[arg(
        long = "set",
        value_name = "KEY.PATH=VALUE",
        allow_hyphen_values = true
    )]
    pub set: Vec<String>,
}

impl LoopOverrides {
    /// The overrides as `key.path=value` strings, `--bandwidth` first; a flag and a `--set` of
    /// the same key conflict ([`Overrides::to_set_list`]).
    fn to_set_list(&self) -> anyhow::Result<Vec<String>> {
        Overrides {
            bandwidth: self.bandwidth,
            set: self.set.clone(),
            ..Overrides::default()
        }
        .to_set_list()
    }
}

/// Runs `lacs analyze lti-margin`; exit code 1 when the linear loop is unstable without delay.
pub fn run(args: LtiMarginArgs) -> Result<u8> {
    let sc = lacs_scenario::load(&args.scenario, &args.overrides.to_set_list()?)?;
    let form = match args.input_form {
        Some(InputFormArg::Torque) => InputForm::Torque,
        Some(InputFormArg::ComputedTorque) => InputForm::ComputedTorque,
        None => match sc.input_form {
            lacs_sim::InputForm::Torque => InputForm::Torque,
            lacs_sim::InputForm::InertiaWeighted => InputForm::ComputedTorque,
        },
    };
    let lin = linearize_scenario(&sc, form)
        .map_err(|e| anyhow::anyhow!("linearising the plant (Sec 3.2): {e}"))?;
    let lp = LtiLoop::from_scenario(&sc, form)?;
    let opts = MarginOptions {
        omega_min_rad_s: args.omega_min,
        omega_max_rad_s: args.omega_max,
        n_grid: args.points,
    };
    let m = lti_margin(&lp, &opts)?;
    let exact = lti_delay_margin(
        &lp,
        &DelayMarginOptions {
            tau_max_s: args.tau_max,
            ..DelayMarginOptions::default()
        },
    )?;
    let mut report = margin_report(&sc.name, form, &lin, &m, exact);
    if let Some(out) = &args.out {
        let grid: Vec<f64> = (0..400)
            .map(|k| {
                let (a, b) = (args.omega_min.log10(), args.omega_max.log10());
                10f64.powf(a + (b - a) * k as f64 / 399.0)
            })
            .collect();
        let curves = sigma_curves(&lp, &grid)?;
        let n = lp.n();
        let mut header = vec!["omega_rad_s".to_string()];
        let mut cols = vec![grid.clone()];
        for i in 0..n {
            header.push(format!("sigma{}_lo", i + 1));
            cols.push(curves.loop_gain.iter().map(|s| s[i]).collect());
        }
        for i in 0..n {
            header.push(format!("sigma{}_i_plus_lo_inv", i + 1));
            cols.push(curves.return_difference.iter().map(|s| s[i]).collect());
        }
        let dir = OutputDir::create(out)?;
        dir.write("sigma.csv", write_columns(&header, &cols)?.as_bytes())?;
        let (top, mid) = fig_3_5_sigma_panels(&curves, &m);
        for (name, panel) in [
            ("fig3_5_loop_gain.svg", top),
            ("fig3_5_return_difference.svg", mid),
        ] {
            let fig = Figure {
                title: format!("{} — LTI margin (Sec 3.2)", sc.name),
                panels: vec![panel],
            };
            dir.write(name, render_svg(&fig)?.as_bytes())?;
        }
        dir.write(
            "margin.json",
            serde_json::to_string_pretty(&report)?.as_bytes(),
        )?;
        let written = dir.commit()?;
        report["output_dir"] = json!(written.display().to_string());
    }
    if args.json {
        outln!("{}", serde_json::to_string(&report)?)?;
    } else {
        let opt = |x: Option<f64>, p: usize| x.map_or("—".to_string(), |v| format!("{v:.p$}"));
        outln!("{}: LTI time-delay margin (Sec 3.2)", sc.name)?;
        outln!("  ω_gc  {} rad/s", opt(m.omega_gc_rad_s, 3))?;
        outln!("  β_σ   {:.3} dB ({:.4})", m.beta_sigma_db, m.beta_sigma)?;
        outln!(
            "  φ_m   {:.4} rad ({:.2}°)",
            m.phi_m_rad,
            m.phi_m_rad.to_degrees()
        )?;
        outln!("  τ_m   {} s", opt(m.tau_m_s, 4))?;
        outln!(
            "  exact delay margin of the linear loop {} s",
            opt(exact, 4)
        )?;
        if !m.nominally_stable {
            outln!(
                "  the linear loop is unstable without delay (pole {:.3} ± {:.3}i): τ_m is no margin",
                m.nominal_spectral_abscissa,
                m.nominal_rightmost_im
            )?;
        }
    }
    Ok(if m.nominally_stable { 0 } else { EXIT_DIVERGED })
}
