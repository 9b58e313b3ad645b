//! Emission of DAG expressions as straight-line Rust: one `let` per node the outputs reach, in
//! the graph's topological order, so every shared subexpression is computed once and the
//! compiler sees the whole computation (no tape dispatch, constants inline).
//!
//! Nodes that depend only on *fixed* variables (the model's parameters, say) are split off into
//! a separate statement list that computes them once into an array `c`; the other statements
//! read them from there. A plant then pays per right-hand side only for what depends on the
//! state.
//!
//! The emitted operations are exactly those of [`crate::Tape`] (`Powi(x, 2)` is `x * x`, other
//! integer powers `powi`, functions their `f64` methods), and Rust does not contract or
//! reassociate floating-point arithmetic, so the code gives the tape's values bit for bit.

use std::collections::HashMap;
use std::fmt::Write;

use crate::graph::{Func, Graph, Id, Node};

/// The straight-line code of a set of outputs (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct StraightLine {
    /// Statements that compute the hoisted values from the fixed variables, ending with the
    /// writes `c[k] = …;` of the values the rest needs (declare `c` before them).
    pub hoisted: Vec<String>,
    /// Number of hoisted values, the length of `c`.
    pub n_hoisted: usize,
    /// Statements that compute the outputs from the other variables and `c`.
    pub body: Vec<String>,
    /// The Rust expression of each output, in order (a local, a variable, an element of `c` or
    /// a literal).
    pub outputs: Vec<String>,
}

/// A Rust literal for `v` that reads back as the same `f64` (parenthesised when negative).
pub fn literal(v: f64) -> String {
    if v.is_nan() {
        "f64::NAN".into()
    } else if v.is_infinite() {
        if v > 0.0 {
            "f64::INFINITY"
        } else {
            "f64::NEG_INFINITY"
        }
        .into()
    } else if v < 0.0 {
        format!("({v:?}_f64)")
    } else {
        format!("{v:?}_f64")
    }
}

/// Straight-line Rust for `outputs` of `graph`. `var_name(k)` spells variable k in the emitted
/// code (`q[2]`, `p[0]`); `fixed(k)` says whether it is a fixed variable, whose dependants are
/// hoisted into `c`. Locals are named `v<id>` (hoisted ones `w<id>`).
pub fn straight_line(
    graph: &Graph,
    outputs: &[Id],
    var_name: &dyn Fn(u32) -> String,
    fixed: &dyn Fn(u32) -> bool,
) -> StraightLine {
    let order = graph.reachable(outputs);
    // Whether each node depends on a non-fixed variable.
    let mut live: HashMap<Id, bool> = HashMap::with_capacity(order.len());
    for &id in &order {
        let l = match graph.node(id) {
            Node::Var(k) => !fixed(k),
            Node::Const(_) => false,
            _ => {
                let (c, k) = graph.children(id);
                c[..k].iter().any(|a| live[a])
            }
        };
        live.insert(id, l);
    }
    // Hoisted nodes that a live node or an output reads go into `c`.
    let mut needed: HashMap<Id, usize> = HashMap::new();
    let needs = |id: Id, needed: &mut HashMap<Id, usize>| {
        // Fixed variables and hoisted operations (constants stay literals).
        let hoistable = !matches!(graph.node(id), Node::Const(_));
        if hoistable && !live[&id] && !needed.contains_key(&id) {
            let k = needed.len();
            needed.insert(id, k);
        }
    };
    for &id in &order {
        if live[&id] && !matches!(graph.node(id), Node::Var(_)) {
            let (c, k) = graph.children(id);
            for &a in &c[..k] {
                needs(a, &mut needed);
            }
        }
    }
    for &o in outputs {
        needs(o, &mut needed);
    }
    let name = |id: Id, in_body: bool| -> String {
        match graph.node(id) {
            Node::Const(bits) => literal(f64::from_bits(bits)),
            _ if in_body && !live[&id] => format!("c[{}]", needed[&id]),
            Node::Var(k) => var_name(k),
            _ if live[&id] => format!("v{}", id.index()),
            _ => format!("w{}", id.index()),
        }
    };
    let mut hoisted = Vec::new();
    let mut body = Vec::new();
    for &id in &order {
        let node = graph.node(id);
        if matches!(node, Node::Var(_) | Node::Const(_)) {
            continue;
        }
        let in_body = live[&id];
        let arg = |a: Id| name(a, in_body);
        let expr = match node {
            Node::Add(a, b) => format!("{} + {}", arg(a), arg(b)),
            Node::Sub(a, b) => format!("{} - {}", arg(a), arg(b)),
            Node::Mul(a, b) => format!("{} * {}", arg(a), arg(b)),
            Node::Div(a, b) => format!("{} / {}", arg(a), arg(b)),
            Node::Neg(a) => format!("-{}", arg(a)),
            Node::Powi(a, 2) => format!("{0} * {0}", arg(a)),
            Node::Powi(a, n) => format!("{}.powi({n})", arg(a)),
            Node::Pow(a, b) => format!("{}.powf({})", arg(a), arg(b)),
            Node::Call(f, a) => call(f, &arg(a)),
            Node::Atan2(a, b) => format!("{}.atan2({})", arg(a), arg(b)),
            Node::Min(a, b) => format!("{}.min({})", arg(a), arg(b)),
            Node::Max(a, b) => format!("{}.max({})", arg(a), arg(b)),
            Node::Var(_) | Node::Const(_) => unreachable!("skipped above"),
        };
        let mut s = String::new();
        if in_body {
            write!(s, "let v{} = {expr};", id.index()).expect("writing to a String");
            body.push(s);
        } else {
            write!(s, "let w{} = {expr};", id.index()).expect("writing to a String");
            hoisted.push(s);
        }
    }
    let mut stores: Vec<(usize, Id)> = needed.iter().map(|(&id, &k)| (k, id)).collect();
    stores.sort_unstable();
    for (k, id) in stores {
        hoisted.push(format!("c[{k}] = {};", name(id, false)));
    }
    StraightLine {
        hoisted,
        n_hoisted: needed.len(),
        body,
        outputs: outputs.iter().map(|&o| name(o, true)).collect(),
    }
}

/// f(x) in Rust, with the same `f64` operation as [`Func::apply`].
fn call(f: Func, x: &str) -> String {
    match f {
        Func::Sin => format!("{x}.sin()"),
        Func::Cos => format!("{x}.cos()"),
        Func::Tan => format!("{x}.tan()"),
        Func::Exp => format!("{x}.exp()"),
        Func::Ln => format!("{x}.ln()"),
        Func::Sqrt => format!("{x}.sqrt()"),
        Func::Abs => format!("{x}.abs()"),
        Func::Tanh => format!("{x}.tanh()"),
        Func::Sign => {
            format!("if {x} > 0.0 {{ 1.0 }} else if {x} < 0.0 {{ -1.0 }} else {{ {x} }}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hoists_what_depends_on_fixed_variables_only() {
        let mut g = Graph::new();
        let (x, p) = (g.var(0), g.var(1));
        let two = g.constant(2.0);
        let pp = g.mul(p, two); // fixed only: hoisted
        let s = g.call(Func::Sin, x);
        let e = g.mul(pp, s);
        let sq = g.powi(e, 2);
        let out = straight_line(
            &g,
            &[sq, pp, x],
            &|k| ["x", "p"][k as usize].to_owned(),
            &|k| k == 1,
        );
        assert_eq!(out.n_hoisted, 1);
        assert_eq!(
            out.hoisted,
            vec![
                format!("let w{} = 2.0_f64 * p;", pp.index()),
                format!("c[0] = w{};", pp.index())
            ]
        );
        assert_eq!(out.body.len(), 3);
        assert_eq!(out.outputs[1], "c[0]");
        assert_eq!(out.outputs[2], "x");
        assert_eq!(literal(-0.25), "(-0.25_f64)");
        assert_eq!(literal(1e-300).parse::<String>().unwrap(), "1e-300_f64");
    }
}
