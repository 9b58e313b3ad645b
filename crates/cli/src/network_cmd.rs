//! Networks of arms on one ship (Chapters 6–7): `lacs graph info`, `lacs network conditions`,
//! and `lacs run` of network scenarios (dispatched here from [`crate::commands::run`]).

use crate::stdout::outln;
use crate::{EXIT_DIVERGED, Overrides, TableFormat};
use anyhow::{Result, bail};
use clap::Subcommand;
use lacs_analysis::network_summary;
use lacs_network::{GraphInfo, NetworkScenario, conditions_report, run_network};
use lacs_report::output::OutputDir;
use lacs_report::render_svg;
use lacs_reproduce::chapter6_7::{
    network_run_figures, network_trajectory_csv, network_trajectory_mat,
};
use lacs_scenario::network::load_graph;
use serde_json::json;
use std::path::Path;

/// The two network command groups, flattened into the top-level command list.
#[derive(Subcommand)]
pub enum NetworkCommand {
    /// Communication graphs: connectivity, balance, Laplacian, left null vector.
    Graph {
        #[command(subcommand)]
        action: GraphAction,
    },
    /// Networked controllers: the stability conditions of Chapter 6.
    Network {
        #[command(subcommand)]
        action: NetworkAction,
    },
}

/// `lacs graph …`.
#[derive(Subcommand)]
pub enum GraphAction {
    /// Facts of a graph: strongly connected, balanced, spanning tree, D, A_d, L, eig(L), the
    /// left null vector (unit 2-norm, positive).
    Info {
        /// Graph preset (`fig6-3a`, `fig7-1a`, `fig7-1b`), network preset (`net-sync`, …: its
        /// graph), graph file (top-level `edges`) or network scenario file (its `[graph]`).
        graph: String,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
}

/// `lacs network …`.
#[derive(Subcommand)]
pub enum NetworkAction {
    /// Razumikhin threshold (6.18)/(6.55), Lyapunov–Krasovskii LMI (6.67)–(6.70) and the
    /// condition on k (6.80) (synchronisation) or (7.11) (consensus) for a network scenario's
    /// graph, A_m, k, T and `[conditions]` bounds: holds or fails, by how much, and whether
    /// (6.80) conflicts with the LMI over a k scan (Remark 6.3).
    Conditions {
        /// Network preset (`net-sync`, …) or network scenario file.
        scenario: String,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Any scenario key, e.g. `--set conditions.omega_h=13` (repeatable).
        #[arg(
            long = "set",
            value_name = "KEY.PATH=VALUE",
            allow_hyphen_values = true
        )]
        set: Vec<String>,
    },
}

/// Runs a network command.
pub fn dispatch(cmd: NetworkCommand) -> Result<u8> {
    match cmd {
        NetworkCommand::Graph {
            action: GraphAction::Info { graph, json },
        } => info(&graph, json),
        NetworkCommand::Network {
            action:
                NetworkAction::Conditions {
                    scenario,
                    json,
                    set,
                },
        } => conditions(&scenario, json, &set),
    }
}

fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

fn vec_text(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:.4}")).collect();
    format!("[{}]", items.join(", "))
}

fn info(graph: &str, as_json: bool) -> Result<u8> {
    let g = load_graph(graph)?;
    crate::budget::check(
        &format!("lacs graph info {graph}"),
        lacs_analysis::budget::graph(g.nodes()),
    )?;
    let g: GraphInfo = g.info()?;
    if as_json {
        outln!("{}", serde_json::to_string(&g)?)?;
        return Ok(0);
    }
    outln!("{}: {} nodes, {} edges", g.name, g.nodes, g.edges.len())?;
    for (i, s) in g.in_neighbours.iter().enumerate() {
        let s: Vec<String> = s.iter().map(|j| j.to_string()).collect();
        outln!("  S_{} = {{{}}}", i + 1, s.join(", "))?;
    }
    outln!("  strongly connected  {}", yes_no(g.strongly_connected))?;
    outln!("  balanced            {}", yes_no(g.balanced))?;
    outln!("  spanning tree       {}", yes_no(g.has_spanning_tree))?;
    if let Some(l) = g.leader {
        outln!(
            "  leader              {l} (reaches every node: {})",
            yes_no(g.leader_is_root.unwrap_or(false))
        )?;
    }
    outln!("  Laplacian L = D − A_d:")?;
    for row in &g.laplacian {
        let r: Vec<String> = row.iter().map(|x| format!("{x:5.1}")).collect();
        outln!("    [{}]", r.join(" "))?;
    }
    let eig: Vec<String> = g
        .laplacian_eigenvalues
        .iter()
        .map(|[re, im]| {
            if im.abs() < 1e-12 {
                format!("{re:.4}")
            } else {
                format!("{re:.4}{im:+.4}i")
            }
        })
        .collect();
    outln!("  eig(L)              {}", eig.join(", "))?;
    match &g.left_null_vector {
        Some(l) => outln!("  left null vector    {}", vec_text(l))?,
        None => outln!("  left null vector    none (no spanning tree)")?,
    }
    Ok(0)
}

fn conditions(scenario: &str, as_json: bool, set: &[String]) -> Result<u8> {
    let sc = lacs_scenario::load_network(scenario, set)?;
    crate::budget::check(
        &format!("lacs network conditions {scenario}"),
        lacs_analysis::budget::graph(sc.graph.nodes()),
    )?;
    let report = conditions_report(&sc)?;
    if as_json {
        outln!("{}", serde_json::to_string(&report)?)?;
        return Ok(0);
    }
    let c = &report.conditions;
    let verdict = |h: bool| if h { "holds" } else { "fails" };
    outln!(
        "{}: graph {}, k = {} rad/s, T = {} s, ω ∈ [{}, {}], {:?} design",
        sc.name,
        sc.graph.name(),
        c.krasovskii.k,
        c.krasovskii.delay_s,
        sc.omega_l,
        sc.omega_h,
        c.design
    )?;
    for (label, r) in [
        (
            "Razumikhin, perfect cancellation (6.18)",
            &c.razumikhin_ideal,
        ),
        ("Razumikhin, adaptive network (6.55)", &c.razumikhin),
    ] {
        outln!(
            "  {label}: {} — a = {:.4} vs threshold {:.4} (margin {:+.4})",
            verdict(r.holds),
            r.a,
            r.threshold,
            r.margin
        )?;
    }
    let k = &c.krasovskii;
    outln!(
        "  Lyapunov–Krasovskii LMI (6.67): {} — largest eigenvalue {:.4e} (margin {:+.4e}); (6.69) {:.4e}, (6.70) {:.4e}",
        verdict(k.holds),
        k.lmi_max_eigenvalue,
        k.margin,
        k.cond_6_69_max_eigenvalue,
        k.cond_6_70_max_eigenvalue
    )?;
    let kc = &report.k_condition;
    let num = |x: f64| {
        if x.is_finite() {
            format!("{x:.4e}")
        } else {
            "∞".to_string()
        }
    };
    outln!(
        "  condition on k {}: {} — b_1 = {} vs bound {} at ρ_ref = {} (margin {}); ρ_ic = {:.4}, L = {}, d from A_m = {}, Z = {}{}",
        kc.equation,
        verdict(kc.holds),
        num(kc.b1),
        num(kc.bound),
        num(kc.rho_ref),
        num(kc.margin),
        kc.rho_ic,
        num(kc.l),
        kc.d_from_a_m,
        kc.eta.z,
        kc.rho_ref_min
            .map_or(String::new(), |r| format!("; ‖r_ref‖∞ < {r:.4}"))
    )?;
    if let Some(conf) = &report.remark_6_3 {
        let (lo, hi, n) = lacs_network::CONFLICT_K_RANGE;
        let lmi_k: Vec<String> = conf
            .k_grid
            .iter()
            .zip(&conf.lmi_holds)
            .filter(|(_, h)| **h)
            .map(|(k, _)| format!("{k:.3}"))
            .collect();
        outln!(
            "  Remark 6.3 over {n} values of k in [{lo}, {hi}] rad/s: (6.80) holds from k = {}; the LMI holds at {}; {}",
            conf.k_min
                .map_or("no k in the range".to_string(), |k| format!("{k:.4} rad/s")),
            if lmi_k.is_empty() {
                "no k".to_string()
            } else {
                format!("k = {}", lmi_k.join(", "))
            },
            if conf.conflict {
                "they conflict"
            } else {
                "some k satisfies both"
            }
        )?;
    }
    if report.verdict.is_empty() {
        outln!("  every condition holds")?;
    } else {
        for v in &report.verdict {
            outln!("  ! {v}")?;
        }
    }
    Ok(0)
}

/// `lacs run` flags as network-scenario overrides; flags a network has no use for are refused.
pub fn overrides(ov: &Overrides) -> Result<Vec<String>> {
    if ov.input_delay.is_some() {
        bail!(
            "--input-delay: network scenarios have no input delay; set the link delay with --set delay.communication_s=…"
        );
    }
    if ov.seed.is_some() {
        bail!("--seed: network scenarios have no measurement noise");
    }
    ov.to_set_list()
}

fn opt_vec(v: &Option<Vec<f64>>) -> String {
    v.as_deref().map_or("—".into(), vec_text)
}

/// `lacs run` of a validated network scenario: writes trajectory.csv, metrics.json and SVG
/// plots; exit 0 when the horizon is reached, 1 when the run stopped early (diverged, step-size
/// collapse or step cap — results up to the stop are still written).
pub fn run(sc: &NetworkScenario, out_dir: &Path, as_json: bool, format: TableFormat) -> Result<u8> {
    crate::budget::check(
        &format!("lacs run {}", sc.name),
        lacs_analysis::budget::network_run(sc, crate::budget::max_bytes())?,
    )?;
    let res = run_network(sc)?;
    let rep = serde_json::to_value(network_summary(&res, sc))?;
    let delay_s = rep["delay"]["max_link_s"].as_f64().unwrap_or(0.0);
    let dir = OutputDir::create(out_dir)?;
    dir.write("trajectory.csv", network_trajectory_csv(&res)?.as_bytes())?;
    if format == TableFormat::Mat {
        dir.write("trajectory.mat", &network_trajectory_mat(&res)?)?;
    }
    dir.write(
        "metrics.json",
        serde_json::to_string_pretty(&rep)?.as_bytes(),
    )?;
    for (name, fig) in network_run_figures(&res, &sc.name) {
        dir.write(&name, render_svg(&fig)?.as_bytes())?;
    }
    let written = dir.commit()?;
    let completed = res.completed;
    if as_json {
        let mut r = rep;
        r["output_dir"] = json!(written.display().to_string());
        outln!("{}", serde_json::to_string(&r)?)?;
    } else {
        let m = &res.metrics;
        outln!(
            "{}: {} ({}, graph {}, T = {} s)",
            sc.name,
            rep["status"].as_str().unwrap_or(""),
            res.outcome,
            sc.graph.name(),
            delay_s
        )?;
        if let Some(e) = m.sync_error {
            outln!("  sync error (last 5 s)   {e:.4} rad")?;
        }
        let rmsd: Vec<String> = m
            .tracking_rmsd_pct
            .iter()
            .map(|x| x.map_or("—".into(), |x| format!("{x:.2}")))
            .collect();
        outln!("  tracking RMSD %         [{}]", rmsd.join(", "))?;
        if m.consensus_reached.is_some() {
            outln!(
                "  consensus reached       {}",
                opt_vec(&m.consensus_reached)
            )?;
            outln!(
                "  consensus predicted     {}",
                opt_vec(&m.consensus_predicted)
            )?;
        }
        if let Some(lag) = &m.follower_lag_s {
            let l: Vec<String> = lag
                .iter()
                .map(|x| x.map_or("leader".into(), |x| format!("{x:.3}")))
                .collect();
            outln!("  follower lag s          [{}]", l.join(", "))?;
        }
        let u: Vec<String> = m.max_abs_u.iter().map(|x| format!("{x:.1}")).collect();
        outln!("  max |u| N m             [{}]", u.join(", "))?;
        outln!(
            "  {} accepted / {} rejected steps, {} rhs evaluations, {:.2} s",
            res.accepted_steps,
            res.rejected_steps,
            res.rhs_evals,
            res.wall_time_s
        )?;
        outln!("  wrote {}", written.display())?;
    }
    Ok(if completed { 0 } else { EXIT_DIVERGED })
}
