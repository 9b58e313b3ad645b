//! Network scenario files (Chapters 6–7): `mode`, `[graph]`, `[leader]`, `[conditions]` and the
//! network `[plant]` are read here; `[delay]`, `[controller]`, `[reference]` and `[simulation]`
//! by the section validators single-robot files use. The result is the
//! plain-data [`NetworkScenario`] that `lacs_network` runs.
//!
//! ```toml
//! name = "net-sync"
//! mode = "sync"                 # sync | sync-alternate | consensus | leader
//! [graph]
//! preset = "fig6-3a"            # or: nodes = 4, edges = [[1, 2], { from = 2, to = 3, delay_s = 0.5 }]
//! [delay]
//! communication_s = 1.0         # common T; amplitude_s / freq_rad_s make it T + a sin(ωt)
//! [plant]
//! model = "ship-4arms"          # ship-4arms (Table 6.1) | test-arms (decoupled surrogate)
//! [controller]
//! gamma = 1e5
//! a_m = [-15.0, -20.0, -10.0]   # diagonal (or full rows, or one number)
//! bandwidth_rad_s = 20.0
//! lambda = 1.0
//! [leader]                      # leader mode
//! index = 4
//! gain = 1.0
//! [reference]
//! values = [1.0, 1.2, 1.5]      # or channels = [{ kind = "sine", amplitude = 1.0, freq_rad_s = 1.2 }, …]
//! [simulation]
//! horizon_s = 20.0              # also dt_out_s, rtol, atol, divergence_bound, max_steps
//!                               # (default 400 000), solver = "auto" (default)
//!                               # | "dormand-prince" | "rosenbrock-w" | "rodas4"
//! ```

mod graph;
pub mod schema;

pub use graph::{MAX_GRAPH_NODES, load_graph, parse_graph};

use crate::Kind;
use crate::ctx::Ctx;
use crate::document;
use crate::error::ScenarioError;
use crate::sections::simulation::{self, Simulation};
use crate::sections::{controller, delay, reference};
use graph::{build_graph, leader_index};
use lacs_dde::Method;
use lacs_network::network_loop::Mode;
use lacs_network::reference::Trajectory;
use lacs_network::run::SimOptions;
use lacs_network::scenario::{NetworkScenario, PlantModel, TABLE_6_1_Q0};
use lacs_sim::Solver;
use schema::RawNetworkScenario;
use toml::Spanned;

/// Parses and validates network scenario text; `source_name` names it in errors.
///
/// # Errors
/// A [`ScenarioError`] with line, column and key: TOML syntax, unknown keys, a graph that is not
/// strongly connected for `sync`/`consensus` or whose leader does not reach every node, a
/// leader index out of range, a negative delay, sizes that disagree, non-positive tunings, a
/// key that only single-robot files take.
pub fn parse(source_name: &str, text: &str) -> Result<NetworkScenario, ScenarioError> {
    let cx = Ctx {
        source: source_name,
        text,
    };
    let raw: RawNetworkScenario = document::typed(&cx, document::parse(&cx)?, "")?;
    let graph = build_graph(&cx, &raw.graph, "graph")?;
    let mode_s = raw.mode.get_ref().as_str();
    let leader = raw.leader.as_ref();
    let mode = match mode_s {
        "sync" => Mode::Sync,
        "sync-alternate" => Mode::SyncAlternate,
        "consensus" => Mode::Consensus,
        "leader" => {
            let Some(l) = leader else {
                return Err(cx.err(
                    raw.mode.span(),
                    "mode",
                    "mode `leader` needs a `[leader]` table with `index`",
                ));
            };
            let idx = leader_index(&cx, &l.get_ref().index, graph.nodes(), "leader.index")?;
            let gain = cx.opt(&l.get_ref().gain, "leader.gain", 1.0, Ctx::positive)?;
            Mode::Leader { leader: idx, gain }
        }
        other => {
            return Err(cx.err(
                raw.mode.span(),
                "mode",
                format!("unknown mode `{other}` (sync, sync-alternate, consensus, leader)"),
            ));
        }
    };
    let graph_key_span = raw
        .graph
        .get_ref()
        .preset
        .as_ref()
        .map(|p| (p.span(), "graph.preset"))
        .or_else(|| {
            raw.graph
                .get_ref()
                .edges
                .as_ref()
                .map(|e| (e.span(), "graph.edges"))
        })
        .unwrap_or((raw.graph.span(), "graph"));
    match mode {
        Mode::Sync | Mode::SyncAlternate | Mode::Consensus if !graph.is_strongly_connected() => {
            return Err(cx.err(
                graph_key_span.0,
                graph_key_span.1,
                format!("mode `{mode_s}` needs a strongly connected graph (Sec 6.1, 7.1); this one is not"),
            ));
        }
        Mode::Leader { leader, .. } if !graph.roots().contains(&leader) => {
            return Err(cx.err(
                graph_key_span.0,
                graph_key_span.1,
                format!("leader {} does not reach every node of the graph (7.35 needs a spanning tree rooted at the leader)", leader + 1),
            ));
        }
        _ => {}
    }
    let graph = match mode {
        Mode::Leader { leader, .. } => graph
            .with_leader(Some(leader))
            .map_err(|e| cx.err(raw.mode.span(), "leader.index", e.to_string()))?,
        _ => graph,
    };

    let delay = delay::network(&cx, raw.delay.as_ref())?;
    let pre_history = delay::pre_history(&cx, raw.delay.as_ref())?;

    // Plant and initial angles.
    let pl = raw.plant.get_ref();
    let plant = match pl.model.get_ref().as_str() {
        "ship-4arms" => PlantModel::Ship4Arms,
        "test-arms" => PlantModel::TestArms,
        other => {
            return Err(cx.err(
                pl.model.span(),
                "plant.model",
                format!("unknown model `{other}` (ship-4arms, test-arms)"),
            ));
        }
    };
    if graph.nodes() != 4 {
        return Err(cx.err(
            graph_key_span.0,
            graph_key_span.1,
            format!(
                "the Table 6.1 plants have 4 arms; the graph has {} nodes",
                graph.nodes()
            ),
        ));
    }
    let q0: Vec<Vec<f64>> = match &pl.initial_q {
        None => TABLE_6_1_Q0.iter().map(|r| r.to_vec()).collect(),
        Some(q) => {
            if q.get_ref().len() != 4
                || q.get_ref()
                    .iter()
                    .any(|r| r.len() != 3 || r.iter().any(|v| !v.is_finite()))
            {
                return Err(cx.err(
                    q.span(),
                    "plant.initial_q",
                    "needs 4 rows of 3 finite joint angles",
                ));
            }
            q.get_ref().clone()
        }
    };
    let n = 3;

    let tuning = controller::network(&cx, raw.controller.as_ref(), n)?;

    let reference = match reference::network(&cx, raw.reference.as_ref(), n)? {
        Some(r) => r,
        None if mode == Mode::Consensus => Trajectory::constant(&[0.0; 3]),
        None => {
            let span = raw.reference.as_ref().map_or(raw.mode.span(), |r| r.span());
            return Err(cx.err(
                span,
                "reference",
                format!("mode `{mode_s}` needs `reference.values` or `reference.channels`"),
            ));
        }
    };

    let d = SimOptions::default();
    let s = simulation::read(
        &cx,
        Kind::Network,
        raw.simulation.as_ref(),
        &Simulation {
            horizon_s: d.horizon_s,
            dt_out_s: d.dt_s,
            rtol: d.rtol,
            atol: d.atol,
            h_max_s: f64::INFINITY,
            divergence_bound: d.divergence_bound,
            max_steps: d.max_steps,
            solver: Solver::Auto,
            fixed_step_s: None,
        },
    )?;
    let simulation = SimOptions {
        horizon_s: s.horizon_s,
        dt_s: s.dt_out_s,
        rtol: s.rtol,
        atol: s.atol,
        divergence_bound: s.divergence_bound,
        max_steps: s.max_steps,
        method: match s.solver {
            Solver::Auto => Method::Auto,
            Solver::DormandPrince45 => Method::DormandPrince45,
            Solver::RosenbrockW => Method::RosenbrockW,
            Solver::Rodas4 => Method::Rodas4,
        },
    };
    let cond = raw
        .conditions
        .as_ref()
        .map(|c| c.get_ref().clone())
        .unwrap_or_default();
    let omega_l = cx.opt(&cond.omega_l, "conditions.omega_l", 1.0, Ctx::positive)?;
    let omega_h = cx.opt(
        &cond.omega_h,
        "conditions.omega_h",
        omega_l.max(1.0),
        Ctx::positive,
    )?;
    if omega_h < omega_l {
        let span = cond.omega_h.as_ref().map_or(raw.mode.span(), |v| v.span());
        return Err(cx.err(span, "conditions.omega_h", "must be at least omega_l"));
    }
    let p = cx.opt(&cond.p, "conditions.p", 1.0, Ctx::positive)?;
    if p < 1.0 {
        let span = cond.p.as_ref().map_or(raw.mode.span(), |v| v.span());
        return Err(cx.err(span, "conditions.p", "Razumikhin's p must be at least 1"));
    }
    let nonneg = |v: &Option<Spanned<f64>>, key: &str, default: f64| {
        cx.opt(v, key, default, Ctx::non_negative)
    };
    let eta = lacs_network::k_conditions::EtaBounds {
        d0: nonneg(&cond.eta_d0, "conditions.eta_d0", 0.0)?,
        d1: nonneg(&cond.eta_d1, "conditions.eta_d1", 0.0)?,
        z: nonneg(&cond.eta_z, "conditions.eta_z", 0.0)?,
        q_bar: nonneg(&cond.q_bar, "conditions.q_bar", 0.0)?,
        r1: cx.opt(&cond.r1, "conditions.r1", 1.0, Ctx::positive)?,
        r2: nonneg(&cond.r2, "conditions.r2", 0.0)?,
    };
    if eta.r1 < 1.0 {
        let span = cond.r1.as_ref().map_or(raw.mode.span(), |v| v.span());
        return Err(cx.err(span, "conditions.r1", "R_1 of (7.8) must be at least 1"));
    }
    let name = cx.name(raw.name.as_ref(), &default_name(source_name))?;
    Ok(NetworkScenario {
        name,
        description: raw
            .description
            .map_or_else(String::new, Spanned::into_inner),
        source_name: source_name.to_string(),
        mode,
        graph,
        delay,
        pre_history,
        plant,
        q0,
        tuning,
        reference,
        simulation,
        omega_l,
        omega_h,
        p,
        eta,
    })
}

/// The name of a network file that gives none: the file's stem (`dir/team.toml` → `team`).
fn default_name(source_name: &str) -> String {
    let path = source_name.trim_end_matches(crate::OVERRIDDEN);
    std::path::Path::new(path).file_stem().map_or_else(
        || "network".to_string(),
        |s| s.to_string_lossy().into_owned(),
    )
}
