//! `lacs analyze pade-bound`: the Padé lower bound ε_l on the time-delay margin of the Chapter 4
//! examples (Sec 4.5), beside its upper bound ε_us (4.59), and the critical bandwidth at ε = 0.

use crate::stdout::outln;
use anyhow::{Context, Result, bail};
use lacs_analysis::pade_bound::{
    Bracket, DelayModel, PadeBound, RhoChoice, SearchOptions, example,
};
use lacs_lti::L1Options;
use serde_json::json;

/// Arguments of `lacs analyze pade-bound`.
#[derive(clap::Args)]
pub struct PadeBoundArgs {
    /// `ch4-unbounded` ((4.104)–(4.105), Sec 4.5.1) or `ch4-finite` ((4.106), Sec 4.5.2).
    pub example: String,
    /// Filter bandwidths k (rad/s), comma-separated (default 5, 10, …, 110).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub k: Vec<f64>,
    /// ρ_ref (default: 1000 for ch4-unbounded; for ch4-finite the maximiser of
    /// h_l(ρ) − h(0, ρ) at each k).
    #[arg(long, allow_hyphen_values = true)]
    pub rho: Option<f64>,
    /// Order n of the (n, n) Padé approximant of e^{−εs}.
    #[arg(long, default_value_t = 4)]
    pub order: usize,
    /// Use the exact delay (impulse responses of the delay equations, no certified bounds)
    /// instead of the Padé approximant.
    #[arg(long)]
    pub exact: bool,
    /// Relative gap of the certified L1 bounds.
    #[arg(long, default_value_t = 1e-3)]
    pub l1_tol: f64,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

fn bracket_json(b: &Bracket) -> serde_json::Value {
    json!({"lower": finite(b.lower), "estimate": finite(b.estimate), "upper": finite(b.upper)})
}

fn finite(x: f64) -> serde_json::Value {
    if x.is_finite() {
        json!(x)
    } else {
        serde_json::Value::Null
    }
}

/// Runs `lacs analyze pade-bound`; returns the exit code.
pub fn run(args: PadeBoundArgs) -> Result<u8> {
    let ex = example(&args.example)?;
    if args.order == 0 || args.order > 20 {
        bail!("--order {} must be between 1 and 20", args.order);
    }
    if !(args.l1_tol > 0.0 && args.l1_tol < 0.1) {
        bail!("--l1-tol {} must be in (0, 0.1)", args.l1_tol);
    }
    let ks: Vec<f64> = if args.k.is_empty() {
        (1..=22).map(|i| 5.0 * i as f64).collect()
    } else {
        args.k.clone()
    };
    if let Some(k) = ks.iter().find(|k| !(k.is_finite() && **k > 0.0)) {
        bail!("--k {k}: bandwidths must be positive");
    }
    let choice = match args.rho.or(ex.rho) {
        Some(r) if r.is_finite() && r > 0.0 => RhoChoice::Fixed(r),
        Some(r) => bail!("--rho {r} must be positive"),
        None => RhoChoice::MaximiseGap,
    };
    let model = if args.exact {
        DelayModel::Exact
    } else {
        DelayModel::Pade(args.order)
    };
    let pb = PadeBound::new(
        ex.system.clone(),
        ex.spec,
        model,
        L1Options {
            rel_tol: args.l1_tol,
            ..L1Options::default()
        },
    )?;
    let ck = pb
        .critical_k(choice, 0.01, 1e4, 1e-5)
        .context("critical bandwidth at ε = 0")?;
    let rows = pb.table(&ks, choice, &SearchOptions::default())?;
    let rho_text = match choice {
        RhoChoice::Fixed(r) => json!(r),
        RhoChoice::MaximiseGap => json!("max-gap"),
    };
    if args.json {
        let out = json!({
            "example": ex.id,
            "delay_model": if args.exact { json!("exact") } else { json!(format!("pade-{}", args.order)) },
            "order": args.order,
            "rho_ref": rho_text,
            "b_d": ex.spec.b_d,
            "b_ic": ex.spec.b_ic,
            "z": ex.spec.z,
            "d_eta": ex.spec.d_eta,
            "rho_ic": bracket_json(&pb.rho_ic()),
            "critical_k": ck[0],
            "critical_k_estimate": ck[1],
            "critical_k_optimistic": ck[2],
            "eps_l": rows.iter().map(|r| json!({
                "k": r.k,
                "rho": r.rho,
                "eps_l": r.eps_l.safe,
                "eps_l_estimate": r.eps_l.estimate,
                "eps_l_optimistic": r.eps_l.optimistic,
                "eps_us": r.eps_us,
                "f0": bracket_json(&r.at_zero.f),
                "rho_d0": bracket_json(&r.at_zero.rho_d),
                "h0": bracket_json(&r.at_zero.h),
                "h_l": bracket_json(&r.h_l),
            })).collect::<Vec<_>>(),
        });
        outln!("{}", serde_json::to_string_pretty(&out)?)?;
        return Ok(0);
    }
    let fmt = |x: Option<f64>| x.map_or("—".to_string(), |v| format!("{v:.6}"));
    outln!(
        "{}: {} delay, ρ_ic ∈ [{:.6}, {:.6}], Z = {}, b_d = {}, b_ic = {}",
        ex.id,
        if args.exact {
            "exact".to_string()
        } else {
            format!("({0}, {0}) Padé", args.order)
        },
        pb.rho_ic().lower,
        pb.rho_ic().upper,
        ex.spec.z,
        ex.spec.b_d,
        ex.spec.b_ic
    )?;
    outln!(
        "critical k at ε = 0 (condition (4.103) holds above): {} (estimate {})",
        fmt(ck[0]),
        fmt(ck[1])
    )?;
    outln!(
        "{:>8} {:>10} {:>12} {:>12} {:>10} {:>10}",
        "k",
        "ρ_ref",
        "ε_l (safe)",
        "ε_us",
        "ε_l/ε_us",
        "h(0)"
    )?;
    for r in &rows {
        outln!(
            "{:>8.3} {:>10.3} {:>12} {:>12.6} {:>10} {:>10.5}",
            r.k,
            r.rho,
            fmt(r.eps_l.safe),
            r.eps_us,
            r.eps_l
                .safe
                .map_or("—".to_string(), |e| format!("{:.4}", e / r.eps_us)),
            r.at_zero.h.upper
        )?;
    }
    Ok(0)
}
