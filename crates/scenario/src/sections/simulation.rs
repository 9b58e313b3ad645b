//! `[simulation]`: horizon, output interval, tolerances, step budget, solver (both kinds);
//! largest step and fixed RK4 step (single-robot files only).

use super::refuse;
use crate::Kind;
use crate::ctx::Ctx;
use crate::error::ScenarioError;
use crate::schema::RawSimulation;
use lacs_sim::Solver;
use toml::Spanned;

/// The values of `[simulation]` in effect, defaults filled in.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Simulation {
    /// Horizon (s).
    pub horizon_s: f64,
    /// Output interval (s).
    pub dt_out_s: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step (s).
    pub h_max_s: f64,
    /// Bound on the monitored norm above which the run counts as diverged.
    pub divergence_bound: f64,
    /// Step budget.
    pub max_steps: usize,
    /// The adaptive solver.
    pub solver: Solver,
    /// Fixed RK4 step (s), if any.
    pub fixed_step_s: Option<f64>,
}

/// Validates `[simulation]` of a file of `kind`; `d` holds that kind's defaults (its
/// `fixed_step_s` is ignored).
pub(crate) fn read(
    cx: &Ctx,
    kind: Kind,
    raw: Option<&Spanned<RawSimulation>>,
    d: &Simulation,
) -> Result<Simulation, ScenarioError> {
    let default_sim = RawSimulation::default();
    let s = raw.map_or(&default_sim, |s| s.get_ref());
    if kind == Kind::Network {
        refuse(
            cx,
            kind,
            &[
                (s.h_max_s.as_ref().map(Spanned::span), "simulation.h_max_s"),
                (
                    s.fixed_step_s.as_ref().map(Spanned::span),
                    "simulation.fixed_step_s",
                ),
            ],
        )?;
    }
    let divergence_bound = match &s.divergence_bound {
        Some(v) if v.get_ref().is_nan() || *v.get_ref() <= 0.0 => {
            return Err(cx.err(
                v.span(),
                "simulation.divergence_bound",
                "must be > 0 (inf allowed)",
            ));
        }
        Some(v) => *v.get_ref(),
        None => d.divergence_bound,
    };
    let sim = Simulation {
        horizon_s: cx.opt(
            &s.horizon_s,
            "simulation.horizon_s",
            d.horizon_s,
            Ctx::positive,
        )?,
        dt_out_s: cx.opt(
            &s.dt_out_s,
            "simulation.dt_out_s",
            d.dt_out_s,
            Ctx::positive,
        )?,
        rtol: cx.opt(&s.rtol, "simulation.rtol", d.rtol, Ctx::tolerance)?,
        atol: cx.opt(&s.atol, "simulation.atol", d.atol, Ctx::tolerance)?,
        h_max_s: cx.opt(&s.h_max_s, "simulation.h_max_s", d.h_max_s, Ctx::positive)?,
        divergence_bound,
        max_steps: match &s.max_steps {
            None => d.max_steps,
            Some(v) if *v.get_ref() > 0 => *v.get_ref() as usize,
            Some(v) => return Err(cx.err(v.span(), "simulation.max_steps", "must be > 0")),
        },
        solver: match &s.solver {
            None => Solver::Auto,
            Some(v) => match v.get_ref().as_str() {
                "dormand-prince" => Solver::DormandPrince45,
                "rodas4" => Solver::Rodas4,
                "rosenbrock-w" => Solver::RosenbrockW,
                "auto" => Solver::Auto,
                other => {
                    return Err(cx.err(
                        v.span(),
                        "simulation.solver",
                        format!(
                            "must be `auto`, `dormand-prince`, `rosenbrock-w` or `rodas4`, got `{other}`"
                        ),
                    ));
                }
            },
        },
        fixed_step_s: match &s.fixed_step_s {
            Some(h) => Some(cx.positive(h, "simulation.fixed_step_s")?),
            None => None,
        },
    };
    if sim.dt_out_s > sim.horizon_s {
        let span = s.dt_out_s.as_ref().map_or(0..0, |v| v.span());
        return Err(cx.err(span, "simulation.dt_out_s", "must not exceed the horizon"));
    }
    Ok(sim)
}
