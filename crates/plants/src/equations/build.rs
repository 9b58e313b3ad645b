//! What both equation plants share: declaring variables and parameters, resolving the
//! definitions in dependency order (a topological sort that reports cycles), and parsing one
//! field into the common expression DAG.

use std::collections::HashMap;

use lacs_symbolic::{Ast, Graph, Id, Scope, Span, TimeDerivative, lower, parse};

use super::error::EquationError;

/// The expression DAG of one plant and the names its expressions may use.
pub(crate) struct Builder {
    pub graph: Graph,
    pub scope: Scope,
}

fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

impl Builder {
    pub fn new() -> Self {
        Self {
            graph: Graph::new(),
            scope: Scope::new(),
        }
    }

    /// Declares `name` (from spec field `field`) as input variable `var`.
    pub fn variable(&mut self, field: &str, name: &str, var: u32) -> Result<Id, EquationError> {
        let id = self.graph.var(var);
        self.declare(field, name, id)?;
        Ok(id)
    }

    /// Declares `name` as the node `id`; the name must be an identifier, not `pi`, and new.
    pub fn declare(&mut self, field: &str, name: &str, id: Id) -> Result<(), EquationError> {
        let bad = |m: String| EquationError::invalid(field, name.len(), m);
        if !is_identifier(name) {
            return Err(bad(format!(
                "`{name}` is not a name (letters, digits and `_`, not starting with a digit)"
            )));
        }
        if name == "pi" {
            return Err(bad("`pi` is the constant π and cannot be redeclared".into()));
        }
        if !self.scope.declare(name, id) {
            return Err(bad(format!("`{name}` is declared twice")));
        }
        Ok(())
    }

    /// Declares the parameters as constants.
    pub fn parameters(&mut self, params: &[(String, f64)]) -> Result<(), EquationError> {
        for (name, v) in params {
            let field = format!("parameters.{name}");
            if !v.is_finite() {
                return Err(EquationError::invalid(
                    field,
                    name.len(),
                    format!("the value {v} is not finite"),
                ));
            }
            let c = self.graph.constant(*v);
            self.declare(&field, name, c)?;
        }
        Ok(())
    }

    /// Makes `dt(…)` available in the expressions parsed from now on.
    pub fn time_derivative(&mut self, d: TimeDerivative) {
        self.scope.set_time_derivative(d);
    }

    /// Parses and lowers the expression of `field`.
    pub fn expr(&mut self, field: &str, src: &str) -> Result<Id, EquationError> {
        let ast = parse(src).map_err(|e| EquationError::from_expr(field, e))?;
        lower(&mut self.graph, &ast, &self.scope).map_err(|e| EquationError::from_expr(field, e))
    }

    /// Resolves the definitions in dependency order and declares each; a cycle is reported at
    /// its first definition's reference to the next one.
    pub fn definitions(&mut self, defs: &[(String, String)]) -> Result<(), EquationError> {
        let mut asts = Vec::with_capacity(defs.len());
        let mut index = HashMap::new();
        for (k, (name, src)) in defs.iter().enumerate() {
            let field = format!("definitions.{name}");
            if index.insert(name.as_str(), k).is_some() || self.scope.get(name).is_some() {
                return Err(EquationError::invalid(
                    field,
                    src.len(),
                    format!("`{name}` is declared twice"),
                ));
            }
            asts.push(parse(src).map_err(|e| EquationError::from_expr(&field, e))?);
        }
        let deps: Vec<Vec<(usize, Span)>> = asts
            .iter()
            .map(|a: &Ast| {
                a.names()
                    .into_iter()
                    .filter_map(|(n, s)| index.get(n).map(|&j| (j, s)))
                    .collect()
            })
            .collect();
        let mut state = vec![0u8; defs.len()];
        let mut order = Vec::with_capacity(defs.len());
        for k in 0..defs.len() {
            let mut path = Vec::new();
            if let Err(cycle) = visit(k, &deps, &mut state, &mut order, &mut path) {
                let (first, next) = (cycle[0], cycle[1]);
                let span = deps[first]
                    .iter()
                    .find(|(j, _)| *j == next)
                    .map(|&(_, s)| s)
                    .expect("the cycle follows references");
                let names: Vec<String> = cycle.iter().map(|&i| defs[i].0.clone()).collect();
                return Err(EquationError::Cycle {
                    field: format!("definitions.{}", defs[first].0),
                    offset: span.offset,
                    len: span.len,
                    message: format!(
                        "definitions refer to each other in a cycle: {}",
                        names.join(" → ")
                    ),
                    cycle: names,
                });
            }
        }
        for k in order {
            let (name, _) = &defs[k];
            let field = format!("definitions.{name}");
            let id = lower(&mut self.graph, &asts[k], &self.scope).map_err(|e| {
                let mut err = EquationError::from_expr(&field, e);
                // The scope holds only the definitions resolved so far: list them all.
                if let EquationError::UnknownSymbol {
                    name,
                    declared,
                    message,
                    ..
                } = &mut err
                {
                    for (d, _) in defs {
                        if !declared.contains(d) {
                            declared.push(d.clone());
                        }
                    }
                    *message = format!(
                        "unknown symbol `{name}` (declared: {}; constant: pi)",
                        declared.join(", ")
                    );
                }
                err
            })?;
            self.declare(&field, name, id)?;
        }
        Ok(())
    }
}

/// Depth-first visit for the topological sort; on a cycle, returns it (first repeated last).
fn visit(
    k: usize,
    deps: &[Vec<(usize, Span)>],
    state: &mut [u8],
    order: &mut Vec<usize>,
    path: &mut Vec<usize>,
) -> Result<(), Vec<usize>> {
    if state[k] == 2 {
        return Ok(());
    }
    state[k] = 1;
    path.push(k);
    for &(j, _) in &deps[k] {
        match state[j] {
            1 => {
                let start = path.iter().position(|&p| p == j).expect("j is on the path");
                let mut cycle = path[start..].to_vec();
                cycle.push(j);
                return Err(cycle);
            }
            0 => visit(j, deps, state, order, path)?,
            _ => {}
        }
    }
    path.pop();
    state[k] = 2;
    order.push(k);
    Ok(())
}
