//! `lacs analyze ch2-bounds`: the computable bounds of Chapter 2 for a robot scenario — Lemma 2.3
//! (2.40)–(2.41) along its run, the filter bounds (2.11), (2.16), (2.64), the stability
//! condition (2.65) on k — and, with `--gamma-study`, the prediction error against Γ with its
//! fitted log–log slope beside the bound's.

use crate::stdout::outln;
use anyhow::Result;
use lacs_analysis::chapter2_bounds::{
    BoundsOptions, Chapter2Bounds, chapter2_bounds, gamma_study, study_slopes,
};
use serde_json::json;

/// Arguments of `lacs analyze ch2-bounds`.
#[derive(clap::Args)]
pub struct Ch2BoundsArgs {
    /// Preset name or scenario file of a robot (noise-free; the bounds are evaluated along its
    /// run).
    pub scenario: String,
    /// Also run the scenario at these Γ (comma-separated, e.g. `1e2,1e4,1e6,1e8`) and fit the
    /// slope of log ‖r̃‖∞ against log Γ (Lemma 2.3 says at most −1/2 for a fixed A_sp).
    #[arg(long, value_delimiter = ',', value_name = "GAMMAS")]
    pub gamma_study: Vec<f64>,
    /// In the Γ study, scale the predictor gain with Γ as the default does: A_sp = −0.1 √Γ I.
    #[arg(long)]
    pub scaled_a_sp: bool,
    /// Random configurations sampled for m_l, m_h (besides the run's).
    #[arg(long, default_value_t = 2000)]
    pub configurations: usize,
    /// Random points per ρ sampled for d_ηζ in (2.65).
    #[arg(long, default_value_t = 200)]
    pub jacobian_samples: usize,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub overrides: crate::Overrides,
}

/// Runs `lacs analyze ch2-bounds`; returns the exit code (0, or 1 when the scenario's own run
/// did not complete).
pub fn run(args: Ch2BoundsArgs) -> Result<u8> {
    let sets = args.overrides.to_set_list()?;
    let sc = lacs_scenario::load(&args.scenario, &sets)?;
    let record = lacs_analysis::run(&sc)?;
    let options = BoundsOptions {
        configuration_samples: args.configurations,
        jacobian_samples: args.jacobian_samples,
        ..BoundsOptions::default()
    };
    let bounds = chapter2_bounds(&sc, &record, &options)?;
    let study = gamma_study(&sc, &args.gamma_study, args.scaled_a_sp)?;
    let slopes = study_slopes(&study);
    let status = record.outcome().status();
    if args.json {
        let doc = json!({
            "scenario": sc.name,
            "status": status,
            "bounds": bounds,
            "gamma_study": study,
            "measured_slope": slopes.map(|s| s.0),
            "bound_slope": slopes.map(|s| s.1),
        });
        outln!("{}", serde_json::to_string_pretty(&doc)?)?;
    } else {
        print_text(&bounds, status)?;
        if !study.is_empty() {
            outln!(
                "\nprediction error against Γ (A_sp {}):",
                if args.scaled_a_sp {
                    "= −0.1 √Γ I"
                } else {
                    "as in the scenario"
                }
            )?;
            outln!(
                "  {:>10}  {:>12}  {:>12}  premise  run",
                "Γ",
                "‖r̃‖∞",
                "bound (2.40)"
            )?;
            for p in &study {
                outln!(
                    "  {:>10.3e}  {:>12.4e}  {:>12.4e}  {:<7}  {}",
                    p.gamma,
                    p.measured,
                    p.bound,
                    p.premise_holds,
                    p.status
                )?;
            }
            match slopes {
                Some((m, b)) => outln!("  log–log slope: measured {m:.3}, bound {b:.3}")?,
                None => outln!("  fewer than two completed runs: no slope")?,
            }
        }
    }
    Ok(if status == "completed" { 0 } else { 1 })
}

fn print_text(b: &Chapter2Bounds, status: &str) -> Result<()> {
    let p = &b.prediction;
    outln!("{} (run {status})", b.scenario)?;
    outln!("Lemma 2.3, decomposition θ ≡ 0, σ = ṙ − A_m r − u:")?;
    outln!(
        "  sup ‖σ‖₂ = {:.4e} ({} σ_b − ε = {}), d_σ = {:.4e}, ν_m = {:.4e}",
        p.sigma_peak,
        if p.premise_holds {
            "<"
        } else {
            "≥, premise fails:"
        },
        p.sigma_b - p.eps,
        p.d_sigma,
        p.nu_m
    )?;
    outln!(
        "  ‖r̃‖∞ measured {:.4e} ≤ bound (2.40) {:.4e}: {}",
        p.measured,
        p.bound,
        if p.measured <= p.bound { "yes" } else { "no" }
    )?;
    match (&b.filter, &b.stability) {
        (Some(f), Some(s)) => {
            outln!("Filter bounds, u as joint torque (2.50):")?;
            outln!(
                "  m_l = {:.4e}, m_h = {:.4e} over {} configurations (2.11); b_F ≤ {:.4e} (2.16); b_1 ≤ {:.4e} at k = {} rad/s (2.64)",
                f.m_l,
                f.m_h,
                f.configurations,
                f.b_f,
                f.b_1,
                f.bandwidth_rad_s
            )?;
            outln!(
                "Stability condition (2.65): Z = {:.4e}, Q_1 = {:.4}, Q_2 = {:.4}, ‖𝓗[r(0)δ]‖∞ = {:.4}",
                s.z,
                s.q1,
                s.q2,
                s.h_r0
            )?;
            outln!(
                "  best ρ = {:.4}, L_ρ = {:.4e}, right-hand side {:.4e}: {} (holds for k > {:.4e} rad/s)",
                s.best_rho,
                s.l_rho,
                s.best_rhs,
                if s.holds { "holds" } else { "fails" },
                s.min_bandwidth_rad_s
            )?;
        }
        _ => outln!("Filter bounds and (2.65): need a first-order filter k/(s + k).")?,
    }
    Ok(())
}
