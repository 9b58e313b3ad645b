//! Directed communication graphs (Sec 6.1): in-neighbour sets S_i, the in-degree matrix D, the
//! adjacency A_d (A_d\[i\]\[j\] = 1 when j sends to i), the Laplacian L = D − A_d, its eigenvalues
//! and left null vector, connectivity checks, and the unbiased consensus prediction
//! α^k = lᵀ q0^k / lᵀ 1 of Sec 7.4.
//!
//! Nodes are 0-based inside the crate and 1-based in files, presets and [`GraphInfo`] (as in
//! the dissertation).

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::NetworkError;

/// One directed edge: `from` sends its measurements to `to` (0-based), optionally with its own
/// communication delay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// Sending node (0-based).
    pub from: usize,
    /// Receiving node (0-based).
    pub to: usize,
    /// This edge's constant delay (s); `None` means the network's common delay T.
    pub delay_s: Option<f64>,
}

/// A simple directed graph on `nodes` nodes (no self loops, no repeated edges), with an optional
/// leader (Sec 7.3).
#[derive(Debug, Clone, PartialEq)]
pub struct Digraph {
    name: String,
    nodes: usize,
    edges: Vec<Edge>,
    /// `in_neighbours[i]` = S_i, sorted.
    in_neighbours: Vec<Vec<usize>>,
    leader: Option<usize>,
}

/// Built-in graph names, for error messages and listings.
pub const GRAPH_PRESETS: &[&str] = &["fig6-3a", "fig7-1a", "fig7-1b"];

/// Edges (1-based `[from, to]`) of the Fig 7.1a graph: S_1 = {2, 4}, S_2 = {1, 4}, S_3 = {2},
/// S_4 = {3} (SPEC 3), whose Laplacian has left null vector ∝ [1, 2, 3, 3].
const FIG7_1A: &[[usize; 2]] = &[[2, 1], [4, 1], [1, 2], [4, 2], [2, 3], [3, 4]];

impl Digraph {
    /// A graph from 0-based edges.
    ///
    /// # Errors
    /// [`NetworkError::Graph`] for no nodes, an endpoint out of range, a self loop, a repeated
    /// edge, a negative or non-finite edge delay, or a leader out of range.
    pub fn new(
        name: &str,
        nodes: usize,
        edges: Vec<Edge>,
        leader: Option<usize>,
    ) -> Result<Self, NetworkError> {
        let bad = |msg: String| Err(NetworkError::Graph(msg));
        if nodes == 0 {
            return bad("a graph needs at least one node".into());
        }
        let mut in_neighbours = vec![Vec::new(); nodes];
        for (k, e) in edges.iter().enumerate() {
            if e.from >= nodes || e.to >= nodes {
                return bad(format!(
                    "edge #{} [{}, {}] names a node outside 1..={nodes}",
                    k + 1,
                    e.from + 1,
                    e.to + 1
                ));
            }
            if e.from == e.to {
                return bad(format!(
                    "edge #{} is a self loop on node {}",
                    k + 1,
                    e.from + 1
                ));
            }
            if in_neighbours[e.to].contains(&e.from) {
                return bad(format!(
                    "edge #{} [{}, {}] is repeated",
                    k + 1,
                    e.from + 1,
                    e.to + 1
                ));
            }
            if let Some(d) = e.delay_s
                && !(d.is_finite() && d >= 0.0)
            {
                return bad(format!(
                    "edge #{} has delay {d} s: it must be finite and non-negative",
                    k + 1
                ));
            }
            in_neighbours[e.to].push(e.from);
        }
        if let Some(l) = leader
            && l >= nodes
        {
            return bad(format!("leader {} is outside 1..={nodes}", l + 1));
        }
        in_neighbours.iter_mut().for_each(|s| s.sort_unstable());
        Ok(Self {
            name: name.to_string(),
            nodes,
            edges,
            in_neighbours,
            leader,
        })
    }

    /// A graph from 1-based `[from, to]` pairs without per-edge delays.
    ///
    /// # Errors
    /// As [`Digraph::new`]; a node numbered 0 is out of range.
    pub fn from_pairs(
        name: &str,
        nodes: usize,
        pairs: &[[usize; 2]],
        leader_1based: Option<usize>,
    ) -> Result<Self, NetworkError> {
        let mut edges = Vec::with_capacity(pairs.len());
        for (k, p) in pairs.iter().enumerate() {
            if p[0] == 0 || p[1] == 0 {
                return Err(NetworkError::Graph(format!(
                    "edge #{} [{}, {}]: nodes are numbered from 1",
                    k + 1,
                    p[0],
                    p[1]
                )));
            }
            edges.push(Edge {
                from: p[0] - 1,
                to: p[1] - 1,
                delay_s: None,
            });
        }
        let leader = match leader_1based {
            Some(0) => {
                return Err(NetworkError::Graph(
                    "leader 0: nodes are numbered from 1".into(),
                ));
            }
            Some(l) => Some(l - 1),
            None => None,
        };
        Self::new(name, nodes, edges, leader)
    }

    /// The built-in graph of that name:
    ///
    /// - `fig6-3a`: the directed ring 1 → 2 → 3 → 4 → 1. Fig 6.3a is not printed; the ring is
    ///   the sparsest strongly connected digraph on four nodes (every arm hears exactly one
    ///   neighbour), so it is the hardest strongly connected case for synchronisation, and it is
    ///   balanced, so its consensus value is the plain average.
    /// - `fig7-1a`: S_1 = {2, 4}, S_2 = {1, 4}, S_3 = {2}, S_4 = {3}: unbalanced and strongly
    ///   connected, left null vector ∝ [1, 2, 3, 3] (Fig 7.1a).
    /// - `fig7-1b`: the same edges with node 4 as the leader (Fig 7.1b): arms 1 and 2 exchange
    ///   measurements with each other and both hear the leader, arm 3 hears only arm 2.
    pub fn preset(name: &str) -> Option<Self> {
        let g = match name {
            "fig6-3a" => Self::from_pairs(name, 4, &[[1, 2], [2, 3], [3, 4], [4, 1]], None),
            "fig7-1a" => Self::from_pairs(name, 4, FIG7_1A, None),
            "fig7-1b" => Self::from_pairs(name, 4, FIG7_1A, Some(4)),
            _ => return None,
        };
        g.ok()
    }

    /// The graph's name (preset name or file path).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of nodes N.
    pub fn nodes(&self) -> usize {
        self.nodes
    }

    /// The edges, in the order given.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// The leader (0-based), if one is declared.
    pub fn leader(&self) -> Option<usize> {
        self.leader
    }

    /// The same graph with another leader (0-based; `None` for none).
    ///
    /// # Errors
    /// [`NetworkError::Graph`] when the leader is out of range.
    pub fn with_leader(mut self, leader: Option<usize>) -> Result<Self, NetworkError> {
        if let Some(l) = leader
            && l >= self.nodes
        {
            return Err(NetworkError::Graph(format!(
                "leader {} is outside 1..={}",
                l + 1,
                self.nodes
            )));
        }
        self.leader = leader;
        Ok(self)
    }

    /// S_i: the nodes node `i` receives from (0-based, sorted).
    pub fn in_neighbours(&self, i: usize) -> &[usize] {
        &self.in_neighbours[i]
    }

    /// In-degree |S_i| of every node.
    pub fn in_degrees(&self) -> Vec<usize> {
        self.in_neighbours.iter().map(Vec::len).collect()
    }

    /// Out-degree of every node.
    pub fn out_degrees(&self) -> Vec<usize> {
        let mut out = vec![0; self.nodes];
        for e in &self.edges {
            out[e.from] += 1;
        }
        out
    }

    /// The in-degree matrix D = diag(|S_i|) (Sec 6.1).
    pub fn in_degree_matrix(&self) -> DMatrix<f64> {
        let d: Vec<f64> = self.in_degrees().iter().map(|&k| k as f64).collect();
        DMatrix::from_diagonal(&nalgebra::DVector::from_vec(d))
    }

    /// The adjacency A_d: A_d\[i\]\[j\] = 1 when j ∈ S_i (j sends to i) (Sec 6.1).
    pub fn adjacency(&self) -> DMatrix<f64> {
        let mut a = DMatrix::zeros(self.nodes, self.nodes);
        for e in &self.edges {
            a[(e.to, e.from)] = 1.0;
        }
        a
    }

    /// The Laplacian L = D − A_d (Sec 6.1).
    pub fn laplacian(&self) -> DMatrix<f64> {
        self.in_degree_matrix() - self.adjacency()
    }

    /// Nodes reachable from `start` along edges (forward) or against them (backward).
    fn reach(&self, start: usize, forward: bool) -> Vec<bool> {
        let mut seen = vec![false; self.nodes];
        let mut stack = vec![start];
        seen[start] = true;
        while let Some(v) = stack.pop() {
            for e in &self.edges {
                let (a, b) = if forward {
                    (e.from, e.to)
                } else {
                    (e.to, e.from)
                };
                if a == v && !seen[b] {
                    seen[b] = true;
                    stack.push(b);
                }
            }
        }
        seen
    }

    /// True when every node reaches every other along directed paths.
    pub fn is_strongly_connected(&self) -> bool {
        self.reach(0, true).iter().all(|&s| s) && self.reach(0, false).iter().all(|&s| s)
    }

    /// True when every node's in-degree equals its out-degree (then lᵀ ∝ 1ᵀ).
    pub fn is_balanced(&self) -> bool {
        self.in_degrees() == self.out_degrees()
    }

    /// The roots: nodes from which every node is reachable (0-based). Non-empty exactly when
    /// the graph has a directed spanning tree.
    pub fn roots(&self) -> Vec<usize> {
        (0..self.nodes)
            .filter(|&v| self.reach(v, true).iter().all(|&s| s))
            .collect()
    }

    /// True when the graph has a directed spanning tree (zero is then a simple eigenvalue of L).
    pub fn has_spanning_tree(&self) -> bool {
        !self.roots().is_empty()
    }

    /// Eigenvalues of L as (re, im) pairs, sorted by real part then imaginary part (by `faer`).
    ///
    /// # Errors
    /// [`NetworkError::Numerics`] if the eigenvalue iteration fails.
    pub fn laplacian_eigenvalues(&self) -> Result<Vec<[f64; 2]>, NetworkError> {
        let mut ev = eigenvalues(&self.laplacian())?;
        ev.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        Ok(ev)
    }

    /// The left null vector l of L (lᵀ L = 0), normalised to unit 2-norm with non-negative
    /// entries; `None` without a spanning tree (zero is then not a simple eigenvalue). Strictly
    /// positive for a strongly connected graph; zero outside the roots otherwise.
    ///
    /// Computed exactly (up to rounding) by an LU solve of Lᵀ l = 0 with one equation replaced
    /// by Σ l = 1, which is nonsingular when zero is a simple eigenvalue.
    pub fn left_null_vector(&self) -> Option<Vec<f64>> {
        if !self.has_spanning_tree() {
            return None;
        }
        let n = self.nodes;
        let mut m = self.laplacian().transpose();
        let mut rhs = nalgebra::DVector::zeros(n);
        for j in 0..n {
            m[(n - 1, j)] = 1.0;
        }
        rhs[n - 1] = 1.0;
        let l = m.lu().solve(&rhs)?;
        let norm = l.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        Some(l.iter().map(|v| (v / norm).max(0.0)).collect())
    }

    /// The unbiased consensus prediction α^k = lᵀ q0^k / lᵀ 1 for every joint k (Sec 7.4), from
    /// the initial joint angles `q0[i][k]` of node i; `None` without a spanning tree.
    ///
    /// # Errors
    /// [`NetworkError::Dimension`] when `q0` does not have one row per node of equal length.
    pub fn predicted_consensus(&self, q0: &[Vec<f64>]) -> Result<Option<Vec<f64>>, NetworkError> {
        self.weighted_consensus(q0, 0.0, false)
    }

    /// The consensus of the delayed first-order network q̇_i = Σ_{j∈S_i}(q_j(t − T) − q_i(t))
    /// (7.6) from constant initial histories q0: the invariant lᵀ q(t) + T lᵀ A_d q0 gives
    /// α^k = lᵀ (I + T D) q0^k / lᵀ (I + T D) 1. With T = 0 this is the unbiased prediction.
    ///
    /// # Errors
    /// [`NetworkError::Dimension`] when `q0` does not have one row per node of equal length.
    pub fn delayed_consensus(
        &self,
        q0: &[Vec<f64>],
        delay_s: f64,
    ) -> Result<Option<Vec<f64>>, NetworkError> {
        self.weighted_consensus(q0, delay_s, false)
    }

    /// The consensus of (7.6) started from a zero pre-history (nothing received before t = 0):
    /// the same invariant gives α^k = lᵀ q0^k / lᵀ (I + T D) 1.
    ///
    /// # Errors
    /// [`NetworkError::Dimension`] when `q0` does not have one row per node of equal length.
    pub fn zero_history_consensus(
        &self,
        q0: &[Vec<f64>],
        delay_s: f64,
    ) -> Result<Option<Vec<f64>>, NetworkError> {
        self.weighted_consensus(q0, delay_s, true)
    }

    /// lᵀ(I + T D)q0 / lᵀ(I + T D)1, or lᵀq0 / lᵀ(I + T D)1 with `zero_history`.
    fn weighted_consensus(
        &self,
        q0: &[Vec<f64>],
        delay_s: f64,
        zero_history: bool,
    ) -> Result<Option<Vec<f64>>, NetworkError> {
        if q0.len() != self.nodes {
            return Err(NetworkError::Dimension(format!(
                "{} initial configurations for {} nodes",
                q0.len(),
                self.nodes
            )));
        }
        let joints = q0.first().map_or(0, Vec::len);
        if q0.iter().any(|q| q.len() != joints) {
            return Err(NetworkError::Dimension(
                "initial configurations of different lengths".into(),
            ));
        }
        let Some(l) = self.left_null_vector() else {
            return Ok(None);
        };
        let deg = self.in_degrees();
        let w: Vec<f64> = l
            .iter()
            .zip(&deg)
            .map(|(li, &d)| li * (1.0 + delay_s * d as f64))
            .collect();
        let total: f64 = w.iter().sum();
        let w = if zero_history { l } else { w };
        Ok(Some(
            (0..joints)
                .map(|k| w.iter().zip(q0).map(|(wi, q)| wi * q[k]).sum::<f64>() / total)
                .collect(),
        ))
    }

    /// The largest constant delay among the edges that carry one.
    pub fn max_edge_delay(&self) -> Option<f64> {
        self.edges
            .iter()
            .filter_map(|e| e.delay_s)
            .fold(None, |m, d| Some(m.map_or(d, |m: f64| m.max(d))))
    }
}

/// What `lacs graph info` prints: the graph's facts in 1-based numbering.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraphInfo {
    /// Preset name or file path.
    pub name: String,
    /// Number of nodes N.
    pub nodes: usize,
    /// Edges as 1-based `[from, to]` (from sends to to).
    pub edges: Vec<[usize; 2]>,
    /// S_i for every node (1-based).
    pub in_neighbours: Vec<Vec<usize>>,
    /// True when every node reaches every other.
    pub strongly_connected: bool,
    /// True when in-degree equals out-degree at every node.
    pub balanced: bool,
    /// True when a directed spanning tree exists.
    pub has_spanning_tree: bool,
    /// Nodes from which every node is reachable (1-based).
    pub roots: Vec<usize>,
    /// The declared leader (1-based), if any.
    pub leader: Option<usize>,
    /// Whether the leader reaches every node (needed by the leader–follower law (7.35)).
    pub leader_is_root: Option<bool>,
    /// In-degree matrix D, rows.
    pub in_degree: Vec<Vec<f64>>,
    /// Adjacency A_d (A_d\[i\]\[j\] = 1 when j sends to i), rows.
    pub adjacency: Vec<Vec<f64>>,
    /// Laplacian L = D − A_d, rows.
    pub laplacian: Vec<Vec<f64>>,
    /// Eigenvalues of L as `[re, im]`, sorted by real part.
    pub laplacian_eigenvalues: Vec<[f64; 2]>,
    /// Left null vector of L, unit 2-norm, non-negative; `null` without a spanning tree.
    pub left_null_vector: Option<Vec<f64>>,
}

/// The eigenvalues (re, im) of a square matrix, unsorted (by `lacs_lti`'s faer eigensolver).
///
/// # Errors
/// [`NetworkError::Numerics`] if the eigenvalue iteration fails.
pub(crate) fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<[f64; 2]>, NetworkError> {
    let m = lacs_lti::Matrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)]);
    Ok(m.eigenvalues()
        .map_err(|e| NetworkError::Numerics(e.to_string()))?
        .iter()
        .map(|z| [z.re, z.im])
        .collect())
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

impl Digraph {
    /// The graph's facts for reports.
    ///
    /// # Errors
    /// [`NetworkError::Numerics`] if the eigenvalue iteration fails.
    pub fn info(&self) -> Result<GraphInfo, NetworkError> {
        let roots = self.roots();
        Ok(GraphInfo {
            name: self.name.clone(),
            nodes: self.nodes,
            edges: self.edges.iter().map(|e| [e.from + 1, e.to + 1]).collect(),
            in_neighbours: self
                .in_neighbours
                .iter()
                .map(|s| s.iter().map(|j| j + 1).collect())
                .collect(),
            strongly_connected: self.is_strongly_connected(),
            balanced: self.is_balanced(),
            has_spanning_tree: !roots.is_empty(),
            leader: self.leader.map(|l| l + 1),
            leader_is_root: self.leader.map(|l| roots.contains(&l)),
            roots: roots.iter().map(|r| r + 1).collect(),
            in_degree: rows(&self.in_degree_matrix()),
            adjacency: rows(&self.adjacency()),
            laplacian: rows(&self.laplacian()),
            laplacian_eigenvalues: self.laplacian_eigenvalues()?,
            left_null_vector: self.left_null_vector(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// SPEC 3 / Fig 7.1a: S_1 = {2, 4}, S_2 = {1, 4}, S_3 = {2}, S_4 = {3} is strongly
    /// connected and unbalanced, and its Laplacian's left null vector is ∝ [1, 2, 3, 3]
    /// (printed normalised as [0.209 0.417 0.626 0.626]).
    #[test]
    fn fig7_1a_left_null_vector_is_1_2_3_3() {
        let g = Digraph::preset("fig7-1a").unwrap();
        assert!(g.is_strongly_connected());
        assert!(!g.is_balanced());
        assert_eq!(g.in_neighbours(0), &[1, 3]);
        assert_eq!(g.in_neighbours(1), &[0, 3]);
        assert_eq!(g.in_neighbours(2), &[1]);
        assert_eq!(g.in_neighbours(3), &[2]);
        let l = g.left_null_vector().unwrap();
        let s = 23f64.sqrt(); // ‖[1, 2, 3, 3]‖
        for (li, want) in l.iter().zip([1.0, 2.0, 3.0, 3.0]) {
            assert!((li - want / s).abs() < 1e-12, "{l:?}");
        }
        for (li, printed) in l.iter().zip([0.209, 0.417, 0.626, 0.626]) {
            assert!((li - printed).abs() < 6e-4, "{l:?}");
        }
        let lap = g.laplacian();
        for j in 0..4 {
            let col: f64 = (0..4).map(|i| l[i] * lap[(i, j)]).sum();
            assert!(col.abs() < 1e-12);
        }
    }

    /// Sec 7.4: with Table 6.1's initial angles the unbiased prediction is
    /// [0.3222, −0.4222, −0.1778] in the paper's joint order (3, 1, 2), i.e.
    /// [−0.4222, −0.1778, 0.3222] for joints 1, 2, 3.
    #[test]
    fn fig7_1a_predicted_consensus_matches_paper() {
        let g = Digraph::preset("fig7-1a").unwrap();
        let q0 = vec![
            vec![2.0, -0.2, -2.0],
            vec![-2.0, -0.7, 2.0],
            vec![0.4, 2.0, -0.6],
            vec![-1.0, -2.0, 0.9],
        ];
        let a = g.predicted_consensus(&q0).unwrap().unwrap();
        for (ai, paper) in a.iter().zip([-0.4222, -0.1778, 0.3222]) {
            assert!((ai - paper).abs() < 5e-5, "{a:?}");
        }
        // With T = 0 the delayed formula is the unbiased one.
        assert_eq!(g.delayed_consensus(&q0, 0.0).unwrap().unwrap(), a);
        // From a zero pre-history at T = 1 s: lᵀ1 / lᵀ(I + TD)1 = 9/21 of the unbiased value
        // (l ∝ [1, 2, 3, 3], in-degrees [2, 2, 1, 1]), within 0.033 rad of the paper's
        // consensus [−0.2134, −0.0892, 0.1503].
        let z = g.zero_history_consensus(&q0, 1.0).unwrap().unwrap();
        for ((zi, ai), paper) in z.iter().zip(&a).zip([-0.2134, -0.0892, 0.1503]) {
            assert!((zi - ai * 9.0 / 21.0).abs() < 1e-12, "{z:?}");
            assert!((zi - paper).abs() < 0.033, "{z:?}");
        }
    }

    /// Sec 6.1: L always has the eigenvalue 0 with right eigenvector 1; for a strongly
    /// connected graph the other eigenvalues have positive real part. The directed 4-ring has
    /// eigenvalues 1 − e^{2πik/4} = 0, 1 ± i, 2.
    #[test]
    fn ring_laplacian_spectrum_and_balance() {
        let g = Digraph::preset("fig6-3a").unwrap();
        assert!(g.is_strongly_connected() && g.is_balanced());
        let ev = g.laplacian_eigenvalues().unwrap();
        let want = [[0.0, 0.0], [1.0, -1.0], [1.0, 1.0], [2.0, 0.0]];
        for (e, w) in ev.iter().zip(want) {
            assert!(
                (e[0] - w[0]).abs() < 1e-12 && (e[1] - w[1]).abs() < 1e-12,
                "{ev:?}"
            );
        }
        let l = g.left_null_vector().unwrap();
        assert!(l.iter().all(|v| (v - 0.5).abs() < 1e-12));
        let lap = g.laplacian();
        for i in 0..4 {
            assert_eq!((0..4).map(|j| lap[(i, j)]).sum::<f64>(), 0.0);
        }
    }

    /// A chain 1 → 2 → 3 is not strongly connected but has the spanning tree rooted at 1; its
    /// left null vector is e_1 (all weight on the root). Two disjoint edges have no spanning
    /// tree and no left null vector.
    #[test]
    fn chain_roots_and_missing_spanning_tree() {
        let g = Digraph::from_pairs("chain", 3, &[[1, 2], [2, 3]], None).unwrap();
        assert!(!g.is_strongly_connected());
        assert_eq!(g.roots(), vec![0]);
        let l = g.left_null_vector().unwrap();
        assert!((l[0] - 1.0).abs() < 1e-12 && l[1].abs() < 1e-12 && l[2].abs() < 1e-12);
        let g = Digraph::from_pairs("split", 4, &[[1, 2], [3, 4]], None).unwrap();
        assert!(!g.has_spanning_tree());
        assert_eq!(g.left_null_vector(), None);
        assert_eq!(g.predicted_consensus(&vec![vec![1.0]; 4]).unwrap(), None);
    }

    /// Malformed edge lists are refused with the offending edge named.
    #[test]
    fn malformed_edges_are_refused() {
        let e = Digraph::from_pairs("g", 3, &[[1, 4]], None).unwrap_err();
        assert!(e.to_string().contains("edge #1 [1, 4]"), "{e}");
        let e = Digraph::from_pairs("g", 3, &[[2, 2]], None).unwrap_err();
        assert!(e.to_string().contains("self loop"), "{e}");
        let e = Digraph::from_pairs("g", 3, &[[1, 2], [1, 2]], None).unwrap_err();
        assert!(e.to_string().contains("repeated"), "{e}");
        let e = Digraph::from_pairs("g", 3, &[[0, 2]], None).unwrap_err();
        assert!(e.to_string().contains("numbered from 1"), "{e}");
        let e = Digraph::from_pairs("g", 3, &[[1, 2]], Some(5)).unwrap_err();
        assert!(e.to_string().contains("leader 5"), "{e}");
    }

    /// Fig 7.1b: node 4 leads and reaches every node.
    #[test]
    fn fig7_1b_leader_is_root() {
        let info = Digraph::preset("fig7-1b").unwrap().info().unwrap();
        assert_eq!(info.leader, Some(4));
        assert_eq!(info.leader_is_root, Some(true));
        assert!(info.strongly_connected);
        assert_eq!(
            info.in_neighbours,
            vec![vec![2, 4], vec![1, 4], vec![2], vec![3]]
        );
    }
}
