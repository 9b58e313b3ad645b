//! `[graph]` of a network file, and graph files (top-level `edges`, optional `nodes` and
//! `leader`): the digraph with its per-edge delays, nodes numbered from 1 in the file.

use super::schema::{RawEdge, RawGraph, RawNetworkScenario};
use crate::ctx::Ctx;
use crate::document;
use crate::error::ScenarioError;
use lacs_network::graph::{Digraph, Edge, GRAPH_PRESETS};
use toml::Spanned;

/// The most nodes a graph may have. The reader holds a neighbour list per node; what the
/// analyses hold (dense n × n matrices) is checked against the memory budget before they run.
pub const MAX_GRAPH_NODES: i64 = 1_000_000;

/// The graph of a `[graph]` table (or graph file); `key` prefixes error keys.
pub(crate) fn build_graph(
    cx: &Ctx,
    g: &Spanned<RawGraph>,
    key: &str,
) -> Result<Digraph, ScenarioError> {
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
                    GRAPH_PRESETS.join(", ")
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
        if from.max(to) > MAX_GRAPH_NODES {
            return Err(cx.err(
                e.span(),
                &ekey,
                format!(
                    "node {}: a graph has at most {MAX_GRAPH_NODES} nodes",
                    from.max(to)
                ),
            ));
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
        Some(n) if *n.get_ref() > MAX_GRAPH_NODES => {
            return Err(cx.err(
                n.span(),
                &k("nodes"),
                format!(
                    "{} nodes: a graph has at most {MAX_GRAPH_NODES} (each node is one robot arm)",
                    n.get_ref()
                ),
            ));
        }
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

pub(crate) fn leader_index(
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

/// A graph from a graph preset name, a network scenario preset (its `[graph]` table), a graph
/// file (top-level `edges`, optional `nodes`, `leader`) or a network scenario file (its
/// `[graph]` table).
///
/// # Errors
/// A [`ScenarioError`] naming the file, line and key.
pub fn load_graph(preset_or_path: &str) -> Result<Digraph, ScenarioError> {
    if let Some(g) = Digraph::preset(preset_or_path) {
        return Ok(g);
    }
    let (source, text) = match crate::presets::NETWORK_PRESETS
        .iter()
        .find(|p| p.name == preset_or_path)
    {
        Some(p) => (format!("preset:{}", p.name), p.toml.to_string()),
        None => {
            if !std::path::Path::new(preset_or_path).exists() {
                let hint = crate::presets::closest(preset_or_path)
                    .filter(|n| crate::presets::NETWORK_PRESETS.iter().any(|p| p.name == *n))
                    .map_or(String::new(), |n| format!("; did you mean `{n}`?"));
                return Err(ScenarioError::at(
                    preset_or_path,
                    "",
                    None,
                    "",
                    format!(
                        "no such graph preset ({}), network preset or file{hint}",
                        GRAPH_PRESETS.join(", ")
                    ),
                ));
            }
            (
                preset_or_path.to_string(),
                crate::read_text(preset_or_path)?,
            )
        }
    };
    parse_graph(&source, &text)
}

/// A graph from graph-file text (top-level `edges`, optional `nodes`, `leader`) or network
/// scenario text (its `[graph]` table); `source_name` names it in errors.
///
/// # Errors
/// A [`ScenarioError`] naming the source, line and key.
pub fn parse_graph(source_name: &str, text: &str) -> Result<Digraph, ScenarioError> {
    let cx = Ctx {
        source: source_name,
        text,
    };
    let root = document::parse(&cx)?;
    if root.get_ref().contains_key("graph") {
        let raw: RawNetworkScenario = document::typed(&cx, root, "")?;
        return build_graph(&cx, &raw.graph, "graph");
    }
    let raw: RawGraph = document::typed(&cx, root, "")?;
    let whole = Spanned::new(0..text.len(), raw);
    build_graph(&cx, &whole, "")
}
