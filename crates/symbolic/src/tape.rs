//! Compilation of DAG expressions to a flat instruction tape, and its evaluation into a
//! preallocated workspace (no allocation per evaluation).
//!
//! Workspace layout: the inputs first (slot k holds variable k), then the constants (written
//! once by [`Tape::workspace`]), then one slot per instruction, in order. Every node the outputs
//! reach is computed exactly once per evaluation, so the common subexpressions shared by the
//! DAG are shared by the evaluation too.

use std::collections::HashMap;

use crate::graph::{Func, Graph, Id, Node};

/// One instruction; operands are workspace slots, the result goes to the instruction's slot.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Instr {
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Neg(u32),
    Square(u32),
    Powi(u32, i32),
    Pow(u32, u32),
    Call(Func, u32),
    Atan2(u32, u32),
    Min(u32, u32),
    Max(u32, u32),
}

/// A compiled set of expressions of `n_inputs` variables.
#[derive(Debug, Clone)]
pub struct Tape {
    n_inputs: usize,
    constants: Vec<f64>,
    code: Vec<Instr>,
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
        for &id in &order {
            match graph.node(id) {
                Node::Var(k) => {
                    assert!((k as usize) < n_inputs, "variable {k} is not an input");
                    slot.insert(id, k);
                }
                Node::Const(bits) => {
                    slot.insert(id, slot_no(n_inputs + constants.len()));
                    constants.push(f64::from_bits(bits));
                }
                _ => {}
            }
        }
        let first = n_inputs + constants.len();
        let mut code = Vec::new();
        for &id in &order {
            let s = |a: Id| slot[&a];
            let instr = match graph.node(id) {
                Node::Var(_) | Node::Const(_) => continue,
                Node::Add(a, b) => Instr::Add(s(a), s(b)),
                Node::Sub(a, b) => Instr::Sub(s(a), s(b)),
                Node::Mul(a, b) => Instr::Mul(s(a), s(b)),
                Node::Div(a, b) => Instr::Div(s(a), s(b)),
                Node::Neg(a) => Instr::Neg(s(a)),
                Node::Powi(a, 2) => Instr::Square(s(a)),
                Node::Powi(a, n) => Instr::Powi(s(a), n),
                Node::Pow(a, b) => Instr::Pow(s(a), s(b)),
                Node::Call(f, a) => Instr::Call(f, s(a)),
                Node::Atan2(a, b) => Instr::Atan2(s(a), s(b)),
                Node::Min(a, b) => Instr::Min(s(a), s(b)),
                Node::Max(a, b) => Instr::Max(s(a), s(b)),
            };
            slot.insert(id, slot_no(first + code.len()));
            code.push(instr);
        }
        Self {
            n_inputs,
            outputs: outputs.iter().map(|o| slot[o]).collect(),
            constants,
            code,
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
        self.code.len()
    }

    /// Whether the tape has no instruction (every output is an input or a constant).
    pub fn is_empty(&self) -> bool {
        self.code.is_empty()
    }

    /// A workspace for [`Tape::eval`]: inputs zero, constants in place.
    pub fn workspace(&self) -> Vec<f64> {
        let mut ws = vec![0.0; self.n_inputs + self.constants.len() + self.code.len()];
        ws[self.n_inputs..self.n_inputs + self.constants.len()].copy_from_slice(&self.constants);
        ws
    }

    /// Evaluates every instruction; the inputs must already be in `ws[..n_inputs]` and `ws`
    /// must come from [`Tape::workspace`]. Read the results with [`Tape::output`].
    pub fn eval(&self, ws: &mut [f64]) {
        let first = self.n_inputs + self.constants.len();
        assert_eq!(ws.len(), first + self.code.len(), "workspace of another tape");
        for (k, instr) in self.code.iter().enumerate() {
            let r = |i: u32| ws[i as usize];
            let v = match *instr {
                Instr::Add(a, b) => r(a) + r(b),
                Instr::Sub(a, b) => r(a) - r(b),
                Instr::Mul(a, b) => r(a) * r(b),
                Instr::Div(a, b) => r(a) / r(b),
                Instr::Neg(a) => -r(a),
                Instr::Square(a) => r(a) * r(a),
                Instr::Powi(a, n) => r(a).powi(n),
                Instr::Pow(a, b) => r(a).powf(r(b)),
                Instr::Call(f, a) => f.apply(r(a)),
                Instr::Atan2(a, b) => r(a).atan2(r(b)),
                Instr::Min(a, b) => r(a).min(r(b)),
                Instr::Max(a, b) => r(a).max(r(b)),
            };
            ws[first + k] = v;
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
