//! The expression DAG: hash-consed nodes (a node is stored once, so equal subexpressions are
//! shared automatically), built through constructors that simplify as they go — constants are
//! folded, `0 + x`, `1 * x`, `0 * x`, `x - x`, `x / 1`, `--x` collapse, commutative operands are
//! put in a canonical order, and integer powers become [`Node::Powi`].
//!
//! Children are always created before their parents, so node ids are a topological order; the
//! derivative pass ([`crate::diff`]) and the compiler ([`crate::tape`]) rely on it.

use std::collections::HashMap;

/// A node handle inside one [`Graph`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub(crate) u32);

impl Id {
    /// The node's position in its graph (ids grow from children to parents).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A one-argument function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Func {
    /// sin x
    Sin,
    /// cos x
    Cos,
    /// tan x
    Tan,
    /// eˣ
    Exp,
    /// natural logarithm
    Ln,
    /// √x
    Sqrt,
    /// |x|
    Abs,
    /// tanh x
    Tanh,
    /// sign x (−1, 0 or 1; derivative 0)
    Sign,
}

impl Func {
    /// f(x).
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Sqrt => x.sqrt(),
            Func::Abs => x.abs(),
            Func::Tanh => x.tanh(),
            Func::Sign => {
                if x > 0.0 {
                    1.0
                } else if x < 0.0 {
                    -1.0
                } else {
                    x
                }
            }
        }
    }
}

/// One node of the DAG.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant (its `f64` bits; −0 is stored as +0).
    Const(u64),
    /// Input variable number k.
    Var(u32),
    /// a + b
    Add(Id, Id),
    /// a − b
    Sub(Id, Id),
    /// a · b
    Mul(Id, Id),
    /// a / b
    Div(Id, Id),
    /// −a
    Neg(Id),
    /// aⁿ for an integer n
    Powi(Id, i32),
    /// a^b
    Pow(Id, Id),
    /// f(a)
    Call(Func, Id),
    /// atan2(y, x)
    Atan2(Id, Id),
    /// min(a, b)
    Min(Id, Id),
    /// max(a, b)
    Max(Id, Id),
}

/// The expression DAG (see the module docs).
#[derive(Debug, Clone, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Node, Id>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of distinct nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the graph has no node.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind an id.
    pub fn node(&self, id: Id) -> Node {
        self.nodes[id.index()]
    }

    /// The value of a constant node, `None` for anything else.
    pub fn value(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id = Id(u32::try_from(self.nodes.len()).expect("fewer than 2^32 nodes"));
        self.nodes.push(node);
        self.index.insert(node, id);
        id
    }

    /// The constant v.
    pub fn constant(&mut self, v: f64) -> Id {
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern(Node::Const(v.to_bits()))
    }

    /// Input variable number k.
    pub fn var(&mut self, k: u32) -> Id {
        self.intern(Node::Var(k))
    }

    fn ordered(a: Id, b: Id) -> (Id, Id) {
        if a <= b { (a, b) } else { (b, a) }
    }

    /// a + b, simplified.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        match (self.value(a), self.value(b), self.node(a), self.node(b)) {
            (Some(x), Some(y), ..) => self.constant(x + y),
            (Some(0.0), ..) => b,
            (_, Some(0.0), ..) => a,
            (_, _, _, Node::Neg(c)) => self.sub(a, c),
            (_, _, Node::Neg(c), _) => self.sub(b, c),
            _ => {
                let (a, b) = Self::ordered(a, b);
                self.intern(Node::Add(a, b))
            }
        }
    }

    /// a − b, simplified.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        if a == b {
            return self.constant(0.0);
        }
        match (self.value(a), self.value(b), self.node(b)) {
            (Some(x), Some(y), _) => self.constant(x - y),
            (_, Some(0.0), _) => a,
            (Some(0.0), ..) => self.neg(b),
            (_, _, Node::Neg(c)) => self.add(a, c),
            _ => self.intern(Node::Sub(a, b)),
        }
    }

    /// a · b, simplified (constants first, `c1 (c2 x)` folded, signs pulled out, `x x` = x²).
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        let (a, b) = if self.value(b).is_some() && self.value(a).is_none() {
            (b, a)
        } else {
            (a, b)
        };
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(0.0), None) => return a,
            (Some(1.0), None) => return b,
            (Some(-1.0), None) => return self.neg(b),
            (Some(x), None) => {
                if let Node::Mul(c, y) = self.node(b)
                    && let Some(cv) = self.value(c)
                {
                    let k = self.constant(x * cv);
                    return self.mul(k, y);
                }
                if let Node::Neg(y) = self.node(b) {
                    let k = self.constant(-x);
                    return self.mul(k, y);
                }
                return self.intern(Node::Mul(a, b));
            }
            _ => {}
        }
        if let Node::Neg(x) = self.node(a) {
            let p = self.mul(x, b);
            return self.neg(p);
        }
        if let Node::Neg(y) = self.node(b) {
            let p = self.mul(a, y);
            return self.neg(p);
        }
        if a == b {
            return self.powi(a, 2);
        }
        let (a, b) = Self::ordered(a, b);
        self.intern(Node::Mul(a, b))
    }

    /// a / b, simplified.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => self.constant(x / y),
            (Some(0.0), _) => a,
            (_, Some(1.0)) => a,
            (_, Some(-1.0)) => self.neg(a),
            _ if a == b => self.constant(1.0),
            _ => self.intern(Node::Div(a, b)),
        }
    }

    /// −a, simplified.
    pub fn neg(&mut self, a: Id) -> Id {
        match (self.value(a), self.node(a)) {
            (Some(x), _) => self.constant(-x),
            (_, Node::Neg(x)) => x,
            (_, Node::Sub(x, y)) => self.sub(y, x),
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// aⁿ, simplified.
    pub fn powi(&mut self, a: Id, n: i32) -> Id {
        match (n, self.value(a), self.node(a)) {
            (0, ..) => self.constant(1.0),
            (1, ..) => a,
            (_, Some(x), _) => self.constant(x.powi(n)),
            (_, _, Node::Powi(x, m)) if m.checked_mul(n).is_some() => self.powi(x, m * n),
            (_, _, Node::Neg(x)) if n % 2 == 0 => self.powi(x, n),
            _ => self.intern(Node::Powi(a, n)),
        }
    }

    /// a^b: an integer constant exponent gives [`Graph::powi`], ½ gives √a.
    pub fn pow(&mut self, a: Id, b: Id) -> Id {
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => self.constant(x.powf(y)),
            (_, Some(y)) if y.fract() == 0.0 && y.abs() <= 64.0 => self.powi(a, y as i32),
            (_, Some(0.5)) => self.call(Func::Sqrt, a),
            _ => self.intern(Node::Pow(a, b)),
        }
    }

    /// f(a), folded when a is a constant.
    pub fn call(&mut self, f: Func, a: Id) -> Id {
        match self.value(a) {
            Some(x) => self.constant(f.apply(x)),
            None => self.intern(Node::Call(f, a)),
        }
    }

    /// atan2(y, x), folded when both are constants.
    pub fn atan2(&mut self, y: Id, x: Id) -> Id {
        match (self.value(y), self.value(x)) {
            (Some(a), Some(b)) => self.constant(a.atan2(b)),
            _ => self.intern(Node::Atan2(y, x)),
        }
    }

    /// min(a, b), folded when both are constants.
    pub fn min(&mut self, a: Id, b: Id) -> Id {
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => self.constant(x.min(y)),
            _ if a == b => a,
            _ => {
                let (a, b) = Self::ordered(a, b);
                self.intern(Node::Min(a, b))
            }
        }
    }

    /// max(a, b), folded when both are constants.
    pub fn max(&mut self, a: Id, b: Id) -> Id {
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => self.constant(x.max(y)),
            _ if a == b => a,
            _ => {
                let (a, b) = Self::ordered(a, b);
                self.intern(Node::Max(a, b))
            }
        }
    }

    /// The children of a node (0, 1 or 2 of them).
    pub(crate) fn children(&self, id: Id) -> ([Id; 2], usize) {
        match self.node(id) {
            Node::Const(_) | Node::Var(_) => ([id, id], 0),
            Node::Neg(a) | Node::Powi(a, _) | Node::Call(_, a) => ([a, a], 1),
            Node::Add(a, b)
            | Node::Sub(a, b)
            | Node::Mul(a, b)
            | Node::Div(a, b)
            | Node::Pow(a, b)
            | Node::Atan2(a, b)
            | Node::Min(a, b)
            | Node::Max(a, b) => ([a, b], 2),
        }
    }

    /// Every node reachable from `roots`, in ascending id (topological) order.
    pub fn reachable(&self, roots: &[Id]) -> Vec<Id> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<Id> = roots.to_vec();
        let mut out = Vec::new();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.index()], true) {
                continue;
            }
            out.push(id);
            let (c, k) = self.children(id);
            stack.extend_from_slice(&c[..k]);
        }
        out.sort_unstable();
        out
    }

    /// The input variables the expressions `roots` depend on, ascending.
    pub fn variables(&self, roots: &[Id]) -> Vec<u32> {
        self.reachable(roots)
            .into_iter()
            .filter_map(|id| match self.node(id) {
                Node::Var(k) => Some(k),
                _ => None,
            })
            .collect()
    }

    /// The expression as fully inlined infix text (every shared subexpression written out
    /// again), with variable k printed by `var_name(k)` — for exporting to other tools.
    pub fn to_infix(&self, id: Id, var_name: &dyn Fn(u32) -> String) -> String {
        let mut s = String::new();
        self.write_infix(id, var_name, &mut s);
        s
    }

    fn write_infix(&self, id: Id, var_name: &dyn Fn(u32) -> String, s: &mut String) {
        let bin = |a: Id, op: &str, b: Id, s: &mut String| {
            s.push('(');
            self.write_infix(a, var_name, s);
            s.push_str(op);
            self.write_infix(b, var_name, s);
            s.push(')');
        };
        match self.node(id) {
            Node::Const(bits) => {
                let v = f64::from_bits(bits);
                if v < 0.0 {
                    s.push_str(&format!("({v:?})"));
                } else {
                    s.push_str(&format!("{v:?}"));
                }
            }
            Node::Var(k) => s.push_str(&var_name(k)),
            Node::Add(a, b) => bin(a, "+", b, s),
            Node::Sub(a, b) => bin(a, "-", b, s),
            Node::Mul(a, b) => bin(a, "*", b, s),
            Node::Div(a, b) => bin(a, "/", b, s),
            Node::Pow(a, b) => bin(a, "^", b, s),
            Node::Neg(a) => {
                s.push_str("(-");
                self.write_infix(a, var_name, s);
                s.push(')');
            }
            Node::Powi(a, n) => {
                s.push('(');
                self.write_infix(a, var_name, s);
                s.push_str(&format!("^({n}))"));
            }
            Node::Call(f, a) => {
                s.push_str(&format!("{f:?}(").to_lowercase());
                self.write_infix(a, var_name, s);
                s.push(')');
            }
            Node::Atan2(a, b) | Node::Min(a, b) | Node::Max(a, b) => {
                let name = match self.node(id) {
                    Node::Atan2(..) => "atan2(",
                    Node::Min(..) => "min(",
                    _ => "max(",
                };
                s.push_str(name);
                self.write_infix(a, var_name, s);
                s.push(',');
                self.write_infix(b, var_name, s);
                s.push(')');
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_subexpressions_are_one_node() {
        let mut g = Graph::new();
        let (x, y) = (g.var(0), g.var(1));
        let a = g.mul(x, y);
        let b = g.mul(y, x);
        assert_eq!(a, b);
        let s = g.call(Func::Sin, a);
        let n = g.len();
        assert_eq!(g.call(Func::Sin, b), s);
        assert_eq!(g.len(), n);
    }

    #[test]
    fn identities_and_folding() {
        let mut g = Graph::new();
        let x = g.var(0);
        let (zero, one, two) = (g.constant(0.0), g.constant(1.0), g.constant(2.0));
        assert_eq!(g.add(x, zero), x);
        assert_eq!(g.mul(one, x), x);
        assert_eq!(g.mul(x, zero), zero);
        assert_eq!(g.sub(x, x), zero);
        assert_eq!(g.div(x, one), x);
        let nx = g.neg(x);
        assert_eq!(g.neg(nx), x);
        let four = g.add(two, two);
        assert_eq!(g.value(four), Some(4.0));
        let p = g.pow(x, two);
        assert_eq!(g.node(p), Node::Powi(x, 2));
        let m = g.mul(two, x);
        let mm = g.mul(two, m);
        assert_eq!(g.node(mm), Node::Mul(four, x));
    }
}
