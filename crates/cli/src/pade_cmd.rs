//! `lacs analyze pade-bound`: the Padé lower bound ε_l on the time-delay margin of the Chapter 4
//! examples (Sec 4.5), beside its upper bound ε_us (4.59), and the critical bandwidth at ε = 0.

use crate::stdout::outln;
use anyhow::{Context, Result};
use lacs_analysis::pade_report::{PadeBoundSettings, pade_bound_study};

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

/// Runs `lacs analyze pade-bound`; returns the exit code.
pub fn run(args: PadeBoundArgs) -> Result<u8> {
    let study = pade_bound_study(&PadeBoundSettings {
        example: args.example.clone(),
        k: args.k.clone(),
        rho: args.rho,
        order: args.order,
        exact: args.exact,
        l1_tol: args.l1_tol,
    })
    .context("the Padé bound (Sec 4.5)")?;
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&study.report())?)?;
        return Ok(0);
    }
    let (ex, pb, ck, rows) = (&study.example, &study.bound, study.critical_k, &study.rows);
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
        "second reading: ρ_ic b_ic → peak of e^(A_m t) r0 = {:.6} (r0 = {:?}, as in (2.65))",
        study.peak.rho_ic().estimate * ex.spec.b_ic,
        ex.r0
    )?;
    outln!(
        "{:>8} {:>10} {:>12} {:>12} {:>10} {:>10} {:>12} {:>12} {:>12}",
        "k",
        "ρ_ref",
        "ε_l (safe)",
        "ε_us",
        "ε_l/ε_us",
        "h(0)",
        "best ρ (L1)",
        "best ρ (peak)",
        "ε_l (peak)"
    )?;
    for ((r, p), b) in rows.iter().zip(&study.peak_rows).zip(&study.best_rho) {
        outln!(
            "{:>8.3} {:>10.3} {:>12} {:>12.6} {:>10} {:>10.5} {:>12.3} {:>12.3} {:>12}",
            r.k,
            r.rho,
            fmt(r.eps_l.safe),
            r.eps_us,
            r.eps_l
                .safe
                .map_or("—".to_string(), |e| format!("{:.4}", e / r.eps_us)),
            r.at_zero.h.upper,
            b.0,
            b.1,
            fmt(p.eps_l.safe)
        )?;
    }
    Ok(0)
}
