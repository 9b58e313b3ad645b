//! Symbolic differentiation on the DAG: one forward pass over the nodes an expression reaches,
//! in id (topological) order, so each shared subexpression is differentiated once. The pass
//! computes a directional derivative Σ_k s_k ∂e/∂v_k for seed expressions s_k; a partial
//! derivative is the seed 1 on one variable, and the total time derivative `dt(e)` =
//! Σ_i ∂e/∂q_i q̇_i + ∂e/∂t is the seeds q_i → q̇_i, t → 1. The results go through the
//! simplifying constructors of [`Graph`], so zero terms vanish as they are formed.

use std::collections::HashMap;

use crate::graph::{Func, Graph, Id, Node};

impl Graph {
    /// ∂e/∂v for input variable `var`.
    pub fn derivative(&mut self, e: Id, var: u32) -> Id {
        let one = self.constant(1.0);
        self.directional(e, &[(var, one)])
    }

    /// Σ_k s_k ∂e/∂v_k for the seeds (v_k, s_k): the derivative of e along the direction s.
    pub fn directional(&mut self, e: Id, seeds: &[(u32, Id)]) -> Id {
        let zero = self.constant(0.0);
        let order = self.reachable(&[e]);
        let mut d: HashMap<Id, Id> = HashMap::with_capacity(order.len());
        for id in order {
            let node = self.node(id);
            let dv = |d: &HashMap<Id, Id>, a: Id| d[&a];
            let r = match node {
                Node::Const(_) => zero,
                Node::Var(k) => seeds
                    .iter()
                    .find(|(v, _)| *v == k)
                    .map_or(zero, |&(_, s)| s),
                Node::Add(a, b) => {
                    let (da, db) = (dv(&d, a), dv(&d, b));
                    self.add(da, db)
                }
                Node::Sub(a, b) => {
                    let (da, db) = (dv(&d, a), dv(&d, b));
                    self.sub(da, db)
                }
                Node::Neg(a) => {
                    let da = dv(&d, a);
                    self.neg(da)
                }
                Node::Mul(a, b) => {
                    let (da, db) = (dv(&d, a), dv(&d, b));
                    let l = self.mul(da, b);
                    let r = self.mul(a, db);
                    self.add(l, r)
                }
                Node::Div(a, b) => {
                    let (da, db) = (dv(&d, a), dv(&d, b));
                    // d(a/b) = da/b − (a/b) db / b
                    let l = self.div(da, b);
                    let q = self.mul(id, db);
                    let r = self.div(q, b);
                    self.sub(l, r)
                }
                _ => self.derivative_of_call(id, node, &d, zero),
            };
            d.insert(id, r);
        }
        d[&e]
    }

    /// The rules for powers and functions; zero when every argument's derivative is zero.
    fn derivative_of_call(&mut self, id: Id, node: Node, d: &HashMap<Id, Id>, zero: Id) -> Id {
        let (c, k) = self.children(id);
        if c[..k].iter().all(|a| d[a] == zero) {
            return zero;
        }
        let da = d[&c[0]];
        let db = d[&c[1]];
        match node {
            Node::Powi(a, n) => {
                let p = self.powi(a, n - 1);
                let k = self.constant(f64::from(n));
                let kp = self.mul(k, p);
                self.mul(kp, da)
            }
            Node::Pow(a, b) => {
                // d(a^b) = a^b (db ln a + b da / a)
                let ln = self.call(Func::Ln, a);
                let l = self.mul(db, ln);
                let bda = self.mul(b, da);
                let r = self.div(bda, a);
                let s = self.add(l, r);
                self.mul(id, s)
            }
            Node::Call(f, a) => {
                let fp = match f {
                    Func::Sin => self.call(Func::Cos, a),
                    Func::Cos => {
                        let s = self.call(Func::Sin, a);
                        self.neg(s)
                    }
                    Func::Tan => {
                        let c = self.call(Func::Cos, a);
                        let c2 = self.powi(c, 2);
                        self.powi(c2, -1)
                    }
                    Func::Exp => id,
                    Func::Ln => self.powi(a, -1),
                    Func::Sqrt => {
                        let two = self.constant(2.0);
                        let t = self.mul(two, id);
                        self.powi(t, -1)
                    }
                    Func::Abs => self.call(Func::Sign, a),
                    Func::Tanh => {
                        let one = self.constant(1.0);
                        let t2 = self.powi(id, 2);
                        self.sub(one, t2)
                    }
                    Func::Sign => zero,
                };
                self.mul(fp, da)
            }
            Node::Atan2(y, x) => {
                // d atan2(y, x) = (x dy − y dx) / (x² + y²)
                let l = self.mul(x, da);
                let r = self.mul(y, db);
                let num = self.sub(l, r);
                let (x2, y2) = (self.powi(x, 2), self.powi(y, 2));
                let den = self.add(x2, y2);
                self.div(num, den)
            }
            Node::Min(a, b) | Node::Max(a, b) => {
                // min, max = (a + b)/2 ∓ |a − b|/2
                let half = self.constant(0.5);
                let sum = self.add(da, db);
                let mean = self.mul(half, sum);
                let diff = self.sub(a, b);
                let sg = self.call(Func::Sign, diff);
                let dd = self.sub(da, db);
                let t = self.mul(sg, dd);
                let ht = self.mul(half, t);
                if matches!(node, Node::Min(..)) {
                    self.sub(mean, ht)
                } else {
                    self.add(mean, ht)
                }
            }
            _ => unreachable!("handled in Graph::directional"),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::graph::{Func, Graph};

    #[test]
    fn product_and_chain_rules() {
        let mut g = Graph::new();
        let (x, y) = (g.var(0), g.var(1));
        let s = g.call(Func::Sin, x);
        let e = g.mul(s, y); // y sin x
        let dx = g.derivative(e, 0);
        let c = g.call(Func::Cos, x);
        assert_eq!(dx, g.mul(c, y));
        assert_eq!(g.derivative(e, 1), s);
        let zero = g.constant(0.0);
        assert_eq!(g.derivative(e, 2), zero);
    }

    #[test]
    fn second_derivative_of_a_quadratic_form_is_free_of_the_rates() {
        // T = ½ m (v cos q)², ∂²T/∂v² = m cos² q.
        let mut g = Graph::new();
        let (q, v, m) = (g.var(0), g.var(1), g.var(2));
        let c = g.call(Func::Cos, q);
        let vc = g.mul(v, c);
        let sq = g.powi(vc, 2);
        let half = g.constant(0.5);
        let hm = g.mul(half, m);
        let t = g.mul(hm, sq);
        let d1 = g.derivative(t, 1);
        let d2 = g.derivative(d1, 1);
        assert_eq!(g.variables(&[d2]), vec![0, 2]);
    }
}
