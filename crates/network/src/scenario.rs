//! Network scenario files: the TOML schema (serde with `toml::Spanned` values and
//! `deny_unknown_fields`, as in `lacs-scenario`), validation with errors naming file, line,
//! column and key ([`lacs_scenario::ScenarioError`]), built-in presets and `key=value`
//! overrides.
//!
//! ```toml
//! name = "net-sync"
//! mode = "sync"                 # sync | sync-alternate | consensus | leader
//! [graph]
//! preset = "fig6-3a"            # or: nodes = 4, edges = [[1, 2], { from = 2, to = 3, delay_s = 0.5 }]
//! [delay]
//! t_s = 1.0                     # common T; amplitude_s / freq_rad_s make it T + a sin(ωt)
//! [plant]
//! model = "ship-arms"           # ship-arms (Table 6.1) | test-arms (decoupled surrogate)
//! [controller]
//! gamma = 1e5
//! a_m = [-15.0, -20.0, -10.0]   # diagonal (or full rows)
//! bandwidth_rad_s = 20.0
//! lambda = 1.0
//! [leader]                      # leader mode
//! index = 4
//! gain = 1.0
//! [reference]
//! q_d = [1.0, 1.2, 1.5]         # or joints = [{ amplitude = 1.0, freq_rad_s = 1.2 }, …]
//! [simulation]
//! horizon_s = 20.0              # also dt_out_s, rtol, atol, max_steps (default 400 000),
//!                               # solver = "auto" (default) | "dormand-prince"
//!                               #        | "rosenbrock-w" | "rodas4"
//! ```

use std::ops::Range;

use lacs_dde::Method;
use lacs_scenario::ScenarioError;
use serde::Deserialize;
use toml::Spanned;

use crate::conditions::Design;
use crate::graph::{Digraph, Edge};
use crate::links::LinkDelay;
use crate::network_loop::Mode;
use crate::reference::{Trajectory, Wave};
use crate::run::SimOptions;
use lacs_scenario::presets::Preset;

/// Every built-in network scenario (SPEC 3: Fig 6.4, Fig 7.2, Fig 7.3, Fig 7.4).
pub const NETWORK_PRESETS: &[Preset] = &[
    Preset {
        name: "net-sync",
        toml: include_str!("../presets/net-sync.toml"),
    },
    Preset {
        name: "net-consensus",
        toml: include_str!("../presets/net-consensus.toml"),
    },
    Preset {
        name: "net-leader-const",
        toml: include_str!("../presets/net-leader-const.toml"),
    },
    Preset {
        name: "net-leader-sine",
        toml: include_str!("../presets/net-leader-sine.toml"),
    },
];

/// An edge as written: `[from, to]` or `{ from, to, delay_s }` (1-based).
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum RawEdge {
    /// `[from, to]`.
    Pair([i64; 2]),
    /// `{ from, to, delay_s }`.
    Table {
        /// Sending node.
        from: i64,
        /// Receiving node.
        to: i64,
        /// This edge's delay (s).
        delay_s: Option<f64>,
    },
}

/// `[graph]` (or a whole graph file).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGraph {
    /// A graph preset name.
    pub preset: Option<Spanned<String>>,
    /// Number of nodes (default: the largest node named in `edges`).
    pub nodes: Option<Spanned<i64>>,
    /// The edges.
    pub edges: Option<Spanned<Vec<Spanned<RawEdge>>>>,
    /// A leader (graph files only; scenarios use `[leader]`).
    pub leader: Option<Spanned<i64>>,
}

/// `[delay]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDelay {
    /// Common delay T (s).
    pub t_s: Option<Spanned<f64>>,
    /// Amplitude a of T(t) = T + a sin(ωt) (s).
    pub amplitude_s: Option<Spanned<f64>>,
    /// ω of T(t) (rad/s).
    pub freq_rad_s: Option<Spanned<f64>>,
}

/// `[plant]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPlant {
    /// `ship-arms` or `test-arms`.
    pub model: Spanned<String>,
    /// Initial joint angles per robot (default Table 6.1).
    pub initial_q: Option<Spanned<Vec<Vec<f64>>>>,
}

/// A matrix as its diagonal or as rows.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum RawMatrix {
    /// Diagonal.
    Diagonal(Vec<f64>),
    /// Rows.
    Full(Vec<Vec<f64>>),
}

/// `[controller]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawController {
    /// Γ.
    pub gamma: Option<Spanned<f64>>,
    /// A_m,i (the same for every robot).
    pub a_m: Option<Spanned<RawMatrix>>,
    /// Filter bandwidth k (rad/s).
    pub bandwidth_rad_s: Option<Spanned<f64>>,
    /// λ of (6.2).
    pub lambda: Option<Spanned<f64>>,
    /// θ_b.
    pub theta_b: Option<Spanned<f64>>,
    /// σ_b.
    pub sigma_b: Option<Spanned<f64>>,
    /// Projection tolerance ε.
    pub eps: Option<Spanned<f64>>,
}

/// `[leader]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLeader {
    /// The leader (1-based).
    pub index: Spanned<i64>,
    /// Its tracking gain c.
    pub gain: Option<Spanned<f64>>,
}

/// One joint of `[reference]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWave {
    /// `sine` (default) or `cosine`.
    pub kind: Option<Spanned<String>>,
    /// Constant part (rad).
    pub offset: Option<f64>,
    /// Amplitude (rad).
    pub amplitude: Option<f64>,
    /// Angular frequency (rad/s).
    pub freq_rad_s: Option<f64>,
    /// Phase (rad).
    pub phase: Option<f64>,
}

/// `[reference]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawReference {
    /// Constant q_d.
    pub q_d: Option<Spanned<Vec<f64>>>,
    /// One signal per joint.
    pub joints: Option<Spanned<Vec<RawWave>>>,
}

/// `[simulation]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSimulation {
    /// Horizon (s).
    pub horizon_s: Option<Spanned<f64>>,
    /// Output interval (s).
    pub dt_out_s: Option<Spanned<f64>>,
    /// Relative tolerance.
    pub rtol: Option<Spanned<f64>>,
    /// Absolute tolerance.
    pub atol: Option<Spanned<f64>>,
    /// Cap on attempted integrator steps (default 400 000).
    pub max_steps: Option<Spanned<i64>>,
    /// Adaptive solver: `auto` (default: Dormand–Prince, Rosenbrock–W while the projection
    /// bands make the loop stiff), `dormand-prince`, `rosenbrock-w` or `rodas4`.
    pub solver: Option<Spanned<String>>,
}

/// `[conditions]`: the bounds the stability conditions use.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawConditions {
    /// ω_l (default 1).
    pub omega_l: Option<Spanned<f64>>,
    /// ω_h (default 1).
    pub omega_h: Option<Spanned<f64>>,
    /// Razumikhin p ≥ 1 (default 1).
    pub p: Option<Spanned<f64>>,
}

/// The whole network scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawNetworkScenario {
    /// Name.
    pub name: Option<String>,
    /// One-line description.
    pub description: Option<String>,
    /// `sync`, `sync-alternate`, `consensus` or `leader`.
    pub mode: Spanned<String>,
    /// `[graph]`.
    pub graph: Spanned<RawGraph>,
    /// `[delay]`.
    #[serde(default)]
    pub delay: Option<Spanned<RawDelay>>,
    /// `[plant]`.
    pub plant: Spanned<RawPlant>,
    /// `[controller]`.
    #[serde(default)]
    pub controller: Option<Spanned<RawController>>,
    /// `[leader]`.
    #[serde(default)]
    pub leader: Option<Spanned<RawLeader>>,
    /// `[reference]`.
    #[serde(default)]
    pub reference: Option<Spanned<RawReference>>,
    /// `[simulation]`.
    #[serde(default)]
    pub simulation: Option<Spanned<RawSimulation>>,
    /// `[conditions]`.
    #[serde(default)]
    pub conditions: Option<Spanned<RawConditions>>,
}

/// Which plant carries the robots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlantModel {
    /// The multibody Table 6.1 arms on the Sec 6.9 ship (`lacs_plants::ship_arms`).
    ShipArms,
    /// The decoupled Table 6.1 surrogate on a prescribed ship-like motion
    /// ([`crate::testbed::ArmsOnPlatform`]).
    TestArms,
}

/// Controller tuning shared by every robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Tuning {
    /// Γ.
    pub gamma: f64,
    /// A_m,i, row-major n×n.
    pub a_m: Vec<Vec<f64>>,
    /// Filter bandwidth k (rad/s).
    pub bandwidth_rad_s: f64,
    /// λ.
    pub lambda: f64,
    /// θ_b.
    pub theta_b: f64,
    /// σ_b.
    pub sigma_b: f64,
    /// ε.
    pub eps: f64,
}

/// A validated network scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkScenario {
    /// Name.
    pub name: String,
    /// Description.
    pub description: String,
    /// Where it came from (file or `preset:<name>`).
    pub source_name: String,
    /// The controller.
    pub mode: Mode,
    /// The graph (per-edge delays included).
    pub graph: Digraph,
    /// The delay of every edge without its own.
    pub delay: LinkDelay,
    /// The plant.
    pub plant: PlantModel,
    /// Initial joint angles per robot.
    pub q0: Vec<Vec<f64>>,
    /// Controller tuning.
    pub tuning: Tuning,
    /// q_d(t).
    pub reference: Trajectory,
    /// Integration settings.
    pub simulation: SimOptions,
    /// ω_l, ω_h and p of the conditions.
    pub omega_l: f64,
    /// ω_h.
    pub omega_h: f64,
    /// Razumikhin p.
    pub p: f64,
}

impl NetworkScenario {
    /// The design the conditions refer to.
    pub fn design(&self) -> Design {
        if self.mode == Mode::SyncAlternate {
            Design::Alternate
        } else {
            Design::Standard
        }
    }
}

/// Table 6.1 initial joint angles.
pub const TABLE_6_1_Q0: [[f64; 3]; 4] = [
    [2.0, -0.2, -2.0],
    [-2.0, -0.7, 2.0],
    [0.4, 2.0, -0.6],
    [-1.0, -2.0, 0.9],
];

struct Ctx<'a> {
    source: &'a str,
    text: &'a str,
}

impl Ctx<'_> {
    fn err(&self, span: Range<usize>, key: &str, msg: impl Into<String>) -> ScenarioError {
        ScenarioError::at(self.source, self.text, Some(span), key, msg)
    }

    fn positive(
        &self,
        v: &Option<Spanned<f64>>,
        key: &str,
        default: f64,
    ) -> Result<f64, ScenarioError> {
        match v {
            None => Ok(default),
            Some(s) if s.get_ref().is_finite() && *s.get_ref() > 0.0 => Ok(*s.get_ref()),
            Some(s) => Err(self.err(
                s.span(),
                key,
                format!("must be positive and finite, not {}", s.get_ref()),
            )),
        }
    }
}

fn toml_error(source: &str, text: &str, e: &toml::de::Error) -> ScenarioError {
    let msg = e.message().trim().to_string();
    let key = msg
        .split('`')
        .nth(1)
        .filter(|_| msg.starts_with("unknown field") || msg.starts_with("missing field"))
        .unwrap_or("")
        .to_string();
    ScenarioError::at(source, text, e.span(), &key, msg)
}

/// The graph of a `[graph]` table (or graph file); `key` prefixes error keys.
fn build_graph(cx: &Ctx, g: &Spanned<RawGraph>, key: &str) -> Result<Digraph, ScenarioError> {
    let raw = g.get_ref();
    let k = |s: &str| {
        if key.is_empty() {
            s.to_string()
        } else {
            format!("{key}.{s}")
        }
    };
    if let Some(p) = &raw.preset {
        if raw.edges.is_some() || raw.nodes.is_some() {
            return Err(cx.err(
                p.span(),
                &k("preset"),
                "give either `preset` or `edges`, not both",
            ));
        }
        let mut graph = Digraph::preset(p.get_ref()).ok_or_else(|| {
            cx.err(
                p.span(),
                &k("preset"),
                format!(
                    "unknown graph preset (presets: {})",
                    crate::graph::GRAPH_PRESETS.join(", ")
                ),
            )
        })?;
        if let Some(l) = &raw.leader {
            let idx = leader_index(cx, l, graph.nodes(), &k("leader"))?;
            graph = graph
                .with_leader(Some(idx))
                .map_err(|e| cx.err(l.span(), &k("leader"), e.to_string()))?;
        }
        return Ok(graph);
    }
    let Some(edges) = &raw.edges else {
        return Err(cx.err(g.span(), key, "needs `preset` or `edges`"));
    };
    let mut list = Vec::with_capacity(edges.get_ref().len());
    let mut largest = 0i64;
    for (e_i, e) in edges.get_ref().iter().enumerate() {
        let ekey = k(&format!("edges[{e_i}]"));
        let (from, to, delay) = match e.get_ref() {
            RawEdge::Pair([a, b]) => (*a, *b, None),
            RawEdge::Table { from, to, delay_s } => (*from, *to, *delay_s),
        };
        if from < 1 || to < 1 {
            return Err(cx.err(e.span(), &ekey, "nodes are numbered from 1"));
        }
        if let Some(d) = delay
            && !(d.is_finite() && d >= 0.0)
        {
            return Err(cx.err(
                e.span(),
                &format!("{ekey}.delay_s"),
                format!("delay {d} s must be finite and non-negative"),
            ));
        }
        largest = largest.max(from).max(to);
        list.push(Edge {
            from: (from - 1) as usize,
            to: (to - 1) as usize,
            delay_s: delay,
        });
    }
    let nodes = match &raw.nodes {
        Some(n) if *n.get_ref() >= largest && *n.get_ref() >= 1 => *n.get_ref() as usize,
        Some(n) => {
            return Err(cx.err(
                n.span(),
                &k("nodes"),
                format!(
                    "must be at least {} (the largest node named)",
                    largest.max(1)
                ),
            ));
        }
        None => largest.max(1) as usize,
    };
    let leader = match &raw.leader {
        Some(l) => Some(leader_index(cx, l, nodes, &k("leader"))?),
        None => None,
    };
    Digraph::new(cx.source, nodes, list, leader)
        .map_err(|e| cx.err(edges.span(), &k("edges"), e.to_string()))
}

fn leader_index(
    cx: &Ctx,
    l: &Spanned<i64>,
    nodes: usize,
    key: &str,
) -> Result<usize, ScenarioError> {
    let v = *l.get_ref();
    if v < 1 || v as usize > nodes {
        return Err(cx.err(
            l.span(),
            key,
            format!("leader {v} is out of range: the graph has nodes 1..={nodes}"),
        ));
    }
    Ok((v - 1) as usize)
}

/// Parses and validates network scenario text; `source_name` names it in errors.
///
/// # Errors
/// A [`ScenarioError`] with line, column and key: TOML syntax, unknown keys, a graph that is not
/// strongly connected for `sync`/`consensus` or whose leader does not reach every node, a
/// leader index out of range, a negative delay, sizes that disagree, non-positive tunings.
pub fn parse_network_scenario(
    source_name: &str,
    text: &str,
) -> Result<NetworkScenario, ScenarioError> {
    let raw: RawNetworkScenario =
        toml::from_str(text).map_err(|e| toml_error(source_name, text, &e))?;
    let cx = Ctx {
        source: source_name,
        text,
    };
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
            let gain = cx.positive(&l.get_ref().gain, "leader.gain", 1.0)?;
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

    // Delay.
    let delay = match &raw.delay {
        None => LinkDelay::Constant(0.0),
        Some(d) => {
            let d = d.get_ref();
            let t = match &d.t_s {
                None => 0.0,
                Some(v) if v.get_ref().is_finite() && *v.get_ref() >= 0.0 => *v.get_ref(),
                Some(v) => {
                    return Err(cx.err(
                        v.span(),
                        "delay.t_s",
                        format!("delay {} s must be finite and non-negative", v.get_ref()),
                    ));
                }
            };
            match &d.amplitude_s {
                None => LinkDelay::Constant(t),
                Some(a) => {
                    let amp = *a.get_ref();
                    if !(amp.is_finite() && amp.abs() <= t) {
                        return Err(cx.err(
                            a.span(),
                            "delay.amplitude_s",
                            format!(
                                "|a| = {} s must not exceed T = {t} s, or T(t) turns negative",
                                amp.abs()
                            ),
                        ));
                    }
                    let freq = match &d.freq_rad_s {
                        Some(f) if f.get_ref().is_finite() => *f.get_ref(),
                        Some(f) => {
                            return Err(cx.err(f.span(), "delay.freq_rad_s", "must be finite"));
                        }
                        None => {
                            return Err(cx.err(
                                a.span(),
                                "delay.freq_rad_s",
                                "a time-varying delay needs `freq_rad_s`",
                            ));
                        }
                    };
                    LinkDelay::Sinusoidal {
                        mean_s: t,
                        amplitude_s: amp,
                        freq_rad_s: freq,
                    }
                }
            }
        }
    };

    // Plant and initial angles.
    let pl = raw.plant.get_ref();
    let plant = match pl.model.get_ref().as_str() {
        "ship-arms" => PlantModel::ShipArms,
        "test-arms" => PlantModel::TestArms,
        other => {
            return Err(cx.err(
                pl.model.span(),
                "plant.model",
                format!("unknown model `{other}` (ship-arms, test-arms)"),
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

    // Controller.
    let c = raw
        .controller
        .as_ref()
        .map(|c| c.get_ref().clone())
        .unwrap_or_default();
    let gamma = cx.positive(&c.gamma, "controller.gamma", 1e5)?;
    let a_m = match &c.a_m {
        None => diag(&[-15.0, -20.0, -10.0]),
        Some(m) => {
            let rows = match m.get_ref() {
                RawMatrix::Diagonal(d) => diag(d),
                RawMatrix::Full(r) => r.clone(),
            };
            if rows.len() != n
                || rows
                    .iter()
                    .any(|r| r.len() != n || r.iter().any(|v| !v.is_finite()))
            {
                return Err(cx.err(
                    m.span(),
                    "controller.a_m",
                    format!("needs {n} diagonal entries or {n}×{n} rows"),
                ));
            }
            let mat = nalgebra::DMatrix::from_fn(n, n, |i, j| rows[i][j]);
            if !lacs_control::is_hurwitz(&mat) {
                return Err(cx.err(m.span(), "controller.a_m", "must be Hurwitz"));
            }
            rows
        }
    };
    let tuning = Tuning {
        gamma,
        a_m,
        bandwidth_rad_s: cx.positive(&c.bandwidth_rad_s, "controller.bandwidth_rad_s", 20.0)?,
        lambda: cx.positive(&c.lambda, "controller.lambda", 1.0)?,
        theta_b: cx.positive(&c.theta_b, "controller.theta_b", 100.0)?,
        sigma_b: cx.positive(&c.sigma_b, "controller.sigma_b", 100.0)?,
        eps: cx.positive(&c.eps, "controller.eps", 0.1)?,
    };
    if let Some(e) = &c.eps
        && (tuning.eps >= tuning.theta_b || tuning.eps >= tuning.sigma_b)
    {
        return Err(cx.err(
            e.span(),
            "controller.eps",
            "must be below theta_b and sigma_b",
        ));
    }

    // Reference.
    let r = raw
        .reference
        .as_ref()
        .map(|r| r.get_ref().clone())
        .unwrap_or_default();
    let reference = match (&r.q_d, &r.joints) {
        (Some(_), Some(j)) => {
            return Err(cx.err(
                j.span(),
                "reference.joints",
                "give either `q_d` or `joints`, not both",
            ));
        }
        (Some(q), None) => {
            if q.get_ref().len() != n || q.get_ref().iter().any(|v| !v.is_finite()) {
                return Err(cx.err(
                    q.span(),
                    "reference.q_d",
                    format!("needs {n} finite angles"),
                ));
            }
            Trajectory::constant(q.get_ref())
        }
        (None, Some(j)) => {
            if j.get_ref().len() != n {
                return Err(cx.err(j.span(), "reference.joints", format!("needs {n} joints")));
            }
            let mut joints = Vec::with_capacity(n);
            for (k, w) in j.get_ref().iter().enumerate() {
                let phase0 = match w.kind.as_ref().map(|s| s.get_ref().as_str()) {
                    None | Some("sine") => 0.0,
                    Some("cosine") => std::f64::consts::FRAC_PI_2,
                    Some(other) => {
                        let span = w.kind.as_ref().map_or(j.span(), |s| s.span());
                        return Err(cx.err(
                            span,
                            &format!("reference.joints[{k}].kind"),
                            format!("unknown kind `{other}` (sine, cosine)"),
                        ));
                    }
                };
                let wave = Wave {
                    offset: w.offset.unwrap_or(0.0),
                    amplitude: w.amplitude.unwrap_or(0.0),
                    freq_rad_s: w.freq_rad_s.unwrap_or(0.0),
                    phase: phase0 + w.phase.unwrap_or(0.0),
                };
                if ![wave.offset, wave.amplitude, wave.freq_rad_s, wave.phase]
                    .iter()
                    .all(|v| v.is_finite())
                {
                    return Err(cx.err(
                        j.span(),
                        &format!("reference.joints[{k}]"),
                        "values must be finite",
                    ));
                }
                joints.push(wave);
            }
            Trajectory { joints }
        }
        (None, None) => {
            if mode != Mode::Consensus {
                let span = raw.reference.as_ref().map_or(raw.mode.span(), |r| r.span());
                return Err(cx.err(
                    span,
                    "reference",
                    format!("mode `{mode_s}` needs `reference.q_d` or `reference.joints`"),
                ));
            }
            Trajectory::constant(&[0.0; 3])
        }
    };

    let s = raw
        .simulation
        .as_ref()
        .map(|s| s.get_ref().clone())
        .unwrap_or_default();
    let defaults = SimOptions::default();
    let simulation = SimOptions {
        horizon_s: cx.positive(&s.horizon_s, "simulation.horizon_s", defaults.horizon_s)?,
        dt_s: cx.positive(&s.dt_out_s, "simulation.dt_out_s", defaults.dt_s)?,
        rtol: cx.positive(&s.rtol, "simulation.rtol", defaults.rtol)?,
        atol: cx.positive(&s.atol, "simulation.atol", defaults.atol)?,
        divergence_bound: defaults.divergence_bound,
        method: match &s.solver {
            None => defaults.method,
            Some(v) => match v.get_ref().as_str() {
                "auto" => Method::Auto,
                "dormand-prince" => Method::DormandPrince45,
                "rosenbrock-w" => Method::RosenbrockW,
                "rodas4" => Method::Rodas4,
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
        max_steps: match &s.max_steps {
            None => defaults.max_steps,
            Some(m) if *m.get_ref() >= 1 => *m.get_ref() as usize,
            Some(m) => {
                return Err(cx.err(
                    m.span(),
                    "simulation.max_steps",
                    format!("must be at least 1, not {}", m.get_ref()),
                ));
            }
        },
    };
    let cond = raw
        .conditions
        .as_ref()
        .map(|c| c.get_ref().clone())
        .unwrap_or_default();
    let omega_l = cx.positive(&cond.omega_l, "conditions.omega_l", 1.0)?;
    let omega_h = cx.positive(&cond.omega_h, "conditions.omega_h", omega_l.max(1.0))?;
    if omega_h < omega_l {
        let span = cond.omega_h.as_ref().map_or(raw.mode.span(), |v| v.span());
        return Err(cx.err(span, "conditions.omega_h", "must be at least omega_l"));
    }
    let p = cx.positive(&cond.p, "conditions.p", 1.0)?;
    if p < 1.0 {
        let span = cond.p.as_ref().map_or(raw.mode.span(), |v| v.span());
        return Err(cx.err(span, "conditions.p", "Razumikhin's p must be at least 1"));
    }
    Ok(NetworkScenario {
        name: raw.name.unwrap_or_else(|| source_name.to_string()),
        description: raw.description.unwrap_or_default(),
        source_name: source_name.to_string(),
        mode,
        graph,
        delay,
        plant,
        q0,
        tuning,
        reference,
        simulation,
        omega_l,
        omega_h,
        p,
    })
}

fn diag(d: &[f64]) -> Vec<Vec<f64>> {
    (0..d.len())
        .map(|i| {
            (0..d.len())
                .map(|j| if i == j { d[i] } else { 0.0 })
                .collect()
        })
        .collect()
}

/// The TOML text of a network preset or file, with the name to use in errors.
///
/// # Errors
/// A [`ScenarioError`] when it is neither a preset nor a readable file.
pub fn network_source_text(preset_or_path: &str) -> Result<(String, String), ScenarioError> {
    if let Some(p) = NETWORK_PRESETS.iter().find(|p| p.name == preset_or_path) {
        return Ok((format!("preset:{}", p.name), p.toml.to_string()));
    }
    let path = std::path::Path::new(preset_or_path);
    if !path.exists() {
        let names: Vec<&str> = NETWORK_PRESETS.iter().map(|p| p.name).collect();
        return Err(ScenarioError::at(
            preset_or_path,
            "",
            None,
            "",
            format!(
                "no such network preset or file (presets: {})",
                names.join(", ")
            ),
        ));
    }
    let text = std::fs::read_to_string(path).map_err(|e| {
        ScenarioError::at(preset_or_path, "", None, "", format!("cannot read: {e}"))
    })?;
    Ok((preset_or_path.to_string(), text))
}

/// True when `preset_or_path` names a network preset or a readable TOML file with a
/// network schema, recognised by its top-level `[graph]` table (single-robot scenarios have
/// none; a missing `mode` is then reported by [`load_network_scenario`]). Text that is not
/// TOML is not a network scenario, so the caller's single-robot loader reports its syntax
/// error.
pub fn is_network_source(preset_or_path: &str) -> bool {
    if NETWORK_PRESETS.iter().any(|p| p.name == preset_or_path) {
        return true;
    }
    let Ok(text) = std::fs::read_to_string(preset_or_path) else {
        return false;
    };
    toml::from_str::<toml::Table>(&text)
        .is_ok_and(|t| t.get("graph").is_some_and(toml::Value::is_table))
}

/// Loads a network preset or file, applies `key.path=value` overrides, and validates.
///
/// # Errors
/// As [`parse_network_scenario`]; with overrides, errors point into the effective document.
pub fn load_network_scenario(
    preset_or_path: &str,
    overrides: &[String],
) -> Result<NetworkScenario, ScenarioError> {
    let (source, text) = network_source_text(preset_or_path)?;
    if overrides.is_empty() {
        return parse_network_scenario(&source, &text);
    }
    let effective = lacs_scenario::apply_overrides(&source, &text, overrides)?;
    parse_network_scenario(&format!("{source} (with --set overrides)"), &effective)
}

/// A graph from a preset name, a graph file (top-level `edges`, optional `nodes`, `leader`) or
/// a network scenario file (its `[graph]` table).
///
/// # Errors
/// A [`ScenarioError`] naming the file, line and key.
pub fn load_graph(preset_or_path: &str) -> Result<Digraph, ScenarioError> {
    if let Some(g) = Digraph::preset(preset_or_path) {
        return Ok(g);
    }
    let path = std::path::Path::new(preset_or_path);
    let text = std::fs::read_to_string(path).map_err(|e| {
        ScenarioError::at(
            preset_or_path,
            "",
            None,
            "",
            format!(
                "no such graph preset ({}) or readable file: {e}",
                crate::graph::GRAPH_PRESETS.join(", ")
            ),
        )
    })?;
    let cx = Ctx {
        source: preset_or_path,
        text: &text,
    };
    let table: toml::Table =
        toml::from_str(&text).map_err(|e| toml_error(preset_or_path, &text, &e))?;
    if table.contains_key("graph") {
        let raw: RawNetworkScenario =
            toml::from_str(&text).map_err(|e| toml_error(preset_or_path, &text, &e))?;
        return build_graph(&cx, &raw.graph, "graph");
    }
    let raw: RawGraph = toml::from_str(&text).map_err(|e| toml_error(preset_or_path, &text, &e))?;
    let whole = Spanned::new(0..text.len(), raw);
    build_graph(&cx, &whole, "")
}
