//! Compilation of DAG expressions to a flat instruction tape, and its evaluation into a
//! preallocated workspace (no allocation per evaluation).
//!
//! Workspace layout: the inputs first (slot k holds variable k), then the constants (written
//! once by [`Tape::workspace`]), then one slot per instruction, in order. Every node the outputs
//! reach is computed exactly once per evaluation, so the common subexpressions shared by the
//! DAG are shared by the evaluation too.

use std::collections::HashMap;

use crate::graph::{Func, Graph, Id, Node};

/// What a run of instructions computes; operands are workspace slots.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    Add,
    Sub,
    Mul,
    Div,
    Neg,
    Square,
    Powi,
    Pow,
    Call(FuncKey),
    Atan2,
    Min,
    Max,
}

/// [`Func`] with an order, so that runs sort deterministically.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct FuncKey(u8);

const FUNCS: [Func; 9] = [
    Func::Sin,
    Func::Cos,
    Func::Tan,
    Func::Exp,
    Func::Ln,
    Func::Sqrt,
    Func::Abs,
    Func::Tanh,
    Func::Sign,
];

impl FuncKey {
    fn of(f: Func) -> Self {
        Self(
            FUNCS
                .iter()
                .position(|&g| g == f)
                .expect("every Func is listed") as u8,
        )
    }
}

/// The kind of an operation node.
fn kind(node: Node) -> Kind {
    match node {
        Node::Add(..) => Kind::Add,
        Node::Sub(..) => Kind::Sub,
        Node::Mul(..) => Kind::Mul,
        Node::Div(..) => Kind::Div,
        Node::Neg(_) => Kind::Neg,
        Node::Powi(_, 2) => Kind::Square,
        Node::Powi(..) => Kind::Powi,
        Node::Pow(..) => Kind::Pow,
        Node::Call(f, _) => Kind::Call(FuncKey::of(f)),
        Node::Atan2(..) => Kind::Atan2,
        Node::Min(..) => Kind::Min,
        Node::Max(..) => Kind::Max,
        Node::Var(_) | Node::Const(_) => unreachable!("inputs and constants are not instructions"),
    }
}

/// A run of `len` instructions of one kind, writing the consecutive slots from
/// `first + start`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Run {
    kind: Kind,
    start: u32,
    len: u32,
}

/// A compiled set of expressions of `n_inputs` variables.
///
/// The instructions are scheduled by level (an instruction's level is one more than its
/// operands' highest) and, within a level, grouped by kind: every level's instructions are
/// independent of each other, so a run of one kind is a tight loop without a dispatch per
/// instruction — on the 1181-instruction ship-arm tape this took an evaluation from 6.9 µs
/// (one `match` per instruction in dependency order, branch-mispredicted) to the figure in the
/// crate docs.
#[derive(Debug, Clone)]
pub struct Tape {
    n_inputs: usize,
    constants: Vec<f64>,
    runs: Vec<Run>,
    /// First operand slot of each instruction.
    lhs: Vec<u32>,
    /// Second operand slot (binary kinds) or exponent (`Powi`, as `i32` bits).
    rhs: Vec<u32>,
    outputs: Vec<u32>,
}

impl Tape {
    /// Compiles the expressions `outputs` of `graph`, whose variables must all be below
    /// `n_inputs`.
    ///
    /// # Panics
    /// If an output depends on a variable ≥ `n_inputs` (a caller's bookkeeping error).
    pub fn compile(graph: &Graph, outputs: &[Id], n_inputs: usize) -> Self {
        let order = graph.reachable(outputs);
        let mut slot: HashMap<Id, u32> = HashMap::with_capacity(order.len());
        let slot_no = |k: usize| u32::try_from(k).expect("fewer than 2^32 workspace slots");
        let mut constants = Vec::new();
        let mut level: HashMap<Id, u32> = HashMap::with_capacity(order.len());
        let mut ops = Vec::new();
        for &id in &order {
            match graph.node(id) {
                Node::Var(k) => {
                    assert!((k as usize) < n_inputs, "variable {k} is not an input");
                    slot.insert(id, k);
                    level.insert(id, 0);
                }
                Node::Const(bits) => {
                    slot.insert(id, slot_no(n_inputs + constants.len()));
                    constants.push(f64::from_bits(bits));
                    level.insert(id, 0);
                }
                node => {
                    let (c, k) = graph.children(id);
                    let l = 1 + c[..k].iter().map(|a| level[a]).max().unwrap_or(0);
                    level.insert(id, l);
                    ops.push((l, kind(node), id));
                }
            }
        }
        ops.sort_unstable();
        let first = n_inputs + constants.len();
        let mut runs: Vec<Run> = Vec::new();
        let (mut lhs, mut rhs) = (Vec::with_capacity(ops.len()), Vec::with_capacity(ops.len()));
        for (k, &(l, kind, id)) in ops.iter().enumerate() {
            let (c, _) = graph.children(id);
            lhs.push(slot[&c[0]]);
            rhs.push(match graph.node(id) {
                Node::Powi(_, n) => n as u32,
                _ => slot[&c[1]],
            });
            slot.insert(id, slot_no(first + k));
            match runs.last_mut() {
                Some(r) if r.kind == kind && ops[k - 1].0 == l => r.len += 1,
                _ => runs.push(Run {
                    kind,
                    start: slot_no(k),
                    len: 1,
                }),
            }
        }
        Self {
            n_inputs,
            outputs: outputs.iter().map(|o| slot[o]).collect(),
            constants,
            runs,
            lhs,
            rhs,
        }
    }

    /// Number of input variables (the first slots of the workspace).
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// Number of compiled expressions.
    pub fn n_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// Number of instructions one evaluation executes.
    pub fn len(&self) -> usize {
        self.lhs.len()
    }

    /// Whether the tape has no instruction (every output is an input or a constant).
    pub fn is_empty(&self) -> bool {
        self.lhs.is_empty()
    }

    /// A workspace for [`Tape::eval`]: inputs zero, constants in place.
    pub fn workspace(&self) -> Vec<f64> {
        let mut ws = vec![0.0; self.n_inputs + self.constants.len() + self.len()];
        ws[self.n_inputs..self.n_inputs + self.constants.len()].copy_from_slice(&self.constants);
        ws
    }

    /// Evaluates every instruction; the inputs must already be in `ws[..n_inputs]` and `ws`
    /// must come from [`Tape::workspace`]. Read the results with [`Tape::output`].
    pub fn eval(&self, ws: &mut [f64]) {
        let first = self.n_inputs + self.constants.len();
        assert_eq!(ws.len(), first + self.len(), "workspace of another tape");
        for run in &self.runs {
            let range = run.start as usize..(run.start + run.len) as usize;
            let (a, b) = (&self.lhs[range.clone()], &self.rhs[range.clone()]);
            let (done, out) = ws.split_at_mut(first + range.start);
            let out = &mut out[..range.len()];
            let unary = |out: &mut [f64], f: &dyn Fn(f64) -> f64| {
                for (o, &x) in out.iter_mut().zip(a) {
                    *o = f(done[x as usize]);
                }
            };
            macro_rules! binary {
                ($f:expr) => {
                    for ((o, &x), &y) in out.iter_mut().zip(a).zip(b) {
                        *o = $f(done[x as usize], done[y as usize]);
                    }
                };
            }
            match run.kind {
                Kind::Add => binary!(|x, y| x + y),
                Kind::Sub => binary!(|x, y| x - y),
                Kind::Mul => binary!(|x, y| x * y),
                Kind::Div => binary!(|x, y| x / y),
                Kind::Pow => binary!(f64::powf),
                Kind::Atan2 => binary!(f64::atan2),
                Kind::Min => binary!(f64::min),
                Kind::Max => binary!(f64::max),
                Kind::Neg => unary(out, &|x| -x),
                Kind::Square => unary(out, &|x| x * x),
                Kind::Call(key) => {
                    let f = FUNCS[key.0 as usize];
                    unary(out, &|x| f.apply(x));
                }
                Kind::Powi => {
                    for ((o, &x), &n) in out.iter_mut().zip(a).zip(b) {
                        *o = done[x as usize].powi(n as i32);
                    }
                }
            }
        }
    }

    /// Output k of the last [`Tape::eval`] on `ws`.
    pub fn output(&self, ws: &[f64], k: usize) -> f64 {
        ws[self.outputs[k] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn evaluates_shared_subexpressions_once() {
        let mut g = Graph::new();
        let (x, y) = (g.var(0), g.var(1));
        let s = g.add(x, y);
        let sq = g.powi(s, 2);
        let c = g.call(Func::Cos, s);
        let three = g.constant(3.0);
        let e = g.mul(three, c);
        let tape = Tape::compile(&g, &[sq, e, x], 2);
        // x + y; then (·)² and cos (one level, two runs); then 3·cos.
        assert_eq!(tape.runs.len(), 4);
        assert_eq!(tape.len(), 4); // x + y, (·)², cos, 3·
        let mut ws = tape.workspace();
        ws[0] = 0.5;
        ws[1] = 1.5;
        tape.eval(&mut ws);
        assert_eq!(tape.output(&ws, 0), 4.0);
        assert_eq!(tape.output(&ws, 1), 3.0 * 2.0_f64.cos());
        assert_eq!(tape.output(&ws, 2), 0.5);
    }
}
