//! Name resolution: a syntax tree to a DAG node, with the names a [`Scope`] declares.
//!
//! Functions: `sin cos tan exp ln log sqrt abs tanh sign` (one argument; `log` is the natural
//! logarithm), `atan2(y, x) min(a, b) max(a, b)`, and `dt(e)`, the total time derivative, where
//! the scope provides one ([`Scope::set_time_derivative`]). Constants: `pi`.

use std::collections::HashMap;

use crate::error::{ErrorKind, ExprError, Span};
use crate::graph::{Func, Graph, Id};
use crate::parse::{Ast, BinOp};

/// The function names [`lower`] knows.
pub const FUNCTIONS: &[&str] = &[
    "sin", "cos", "tan", "exp", "ln", "log", "sqrt", "abs", "tanh", "sign", "atan2", "min", "max",
    "dt",
];

/// The total time derivative d/dt e = Σ_k ∂e/∂v_k s_k available inside a scope: the seeds
/// (v_k, s_k) pair each time-varying variable with its rate (a coordinate q with q̇, time t with
/// 1); the rate variables themselves must not appear in the argument (that would need
/// accelerations).
#[derive(Debug, Clone, Default)]
pub struct TimeDerivative {
    /// (variable, its rate expression).
    pub seeds: Vec<(u32, Id)>,
    /// The rate variables (q̇), with their names, forbidden inside `dt(…)`.
    pub rates: Vec<(u32, String)>,
}

/// The names an expression may use, each bound to a DAG node, in declaration order.
#[derive(Debug, Clone, Default)]
pub struct Scope {
    names: Vec<String>,
    map: HashMap<String, Id>,
    time_derivative: Option<TimeDerivative>,
}

impl Scope {
    /// A scope declaring nothing.
    pub fn new() -> Self {
        Self::default()
    }

    /// Declares `name` as `id`; false (and nothing changed) if the name is already declared.
    pub fn declare(&mut self, name: &str, id: Id) -> bool {
        if self.map.contains_key(name) {
            return false;
        }
        self.names.push(name.to_owned());
        self.map.insert(name.to_owned(), id);
        true
    }

    /// The node a name is bound to.
    pub fn get(&self, name: &str) -> Option<Id> {
        self.map.get(name).copied()
    }

    /// The declared names, in declaration order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Makes `dt(…)` available.
    pub fn set_time_derivative(&mut self, d: TimeDerivative) {
        self.time_derivative = Some(d);
    }

    fn unknown(&self, name: &str, span: Span) -> ExprError {
        let declared = if self.names.is_empty() {
            "none".to_owned()
        } else {
            self.names.join(", ")
        };
        ExprError::new(
            span,
            ErrorKind::UnknownSymbol {
                name: name.to_owned(),
                declared: self.names.clone(),
            },
            format!("unknown symbol `{name}` (declared: {declared}; constant: pi)"),
        )
    }
}

/// Resolves the names of `ast` in `scope` and builds its node in `graph`.
pub fn lower(graph: &mut Graph, ast: &Ast, scope: &Scope) -> Result<Id, ExprError> {
    Ok(match ast {
        Ast::Num(v) => graph.constant(*v),
        Ast::Name(name, span) => match scope.get(name) {
            Some(id) => id,
            None if name == "pi" => graph.constant(std::f64::consts::PI),
            None => return Err(scope.unknown(name, *span)),
        },
        Ast::Neg(a) => {
            let a = lower(graph, a, scope)?;
            graph.neg(a)
        }
        Ast::Binary(op, a, b) => {
            let a = lower(graph, a, scope)?;
            let b = lower(graph, b, scope)?;
            match op {
                BinOp::Add => graph.add(a, b),
                BinOp::Sub => graph.sub(a, b),
                BinOp::Mul => graph.mul(a, b),
                BinOp::Div => graph.div(a, b),
                BinOp::Pow => graph.pow(a, b),
            }
        }
        Ast::Call(name, span, args) => call(graph, name, *span, args, scope)?,
    })
}

fn call(
    graph: &mut Graph,
    name: &str,
    span: Span,
    args: &[Ast],
    scope: &Scope,
) -> Result<Id, ExprError> {
    let one = match name {
        "sin" => Some(Func::Sin),
        "cos" => Some(Func::Cos),
        "tan" => Some(Func::Tan),
        "exp" => Some(Func::Exp),
        "ln" | "log" => Some(Func::Ln),
        "sqrt" => Some(Func::Sqrt),
        "abs" => Some(Func::Abs),
        "tanh" => Some(Func::Tanh),
        "sign" => Some(Func::Sign),
        _ => None,
    };
    let arity = match name {
        "atan2" | "min" | "max" => 2,
        _ if one.is_some() || name == "dt" => 1,
        _ => {
            return Err(ExprError::new(
                span,
                ErrorKind::UnknownFunction(name.to_owned()),
                format!(
                    "unknown function `{name}` (known: {})",
                    FUNCTIONS.join(", ")
                ),
            ));
        }
    };
    if args.len() != arity {
        return Err(ExprError::new(
            span,
            ErrorKind::Arity,
            format!(
                "`{name}` takes {arity} argument{}, got {}",
                if arity == 1 { "" } else { "s" },
                args.len()
            ),
        ));
    }
    let a = lower(graph, &args[0], scope)?;
    if let Some(f) = one {
        return Ok(graph.call(f, a));
    }
    if name == "dt" {
        let Some(d) = &scope.time_derivative else {
            return Err(ExprError::new(
                span,
                ErrorKind::TimeDerivative,
                "`dt` (the time derivative) is not available in this expression",
            ));
        };
        let used = graph.variables(&[a]);
        if let Some((_, rate)) = d.rates.iter().find(|(v, _)| used.contains(v)) {
            return Err(ExprError::new(
                span,
                ErrorKind::TimeDerivative,
                format!(
                    "the argument of `dt` depends on the velocity `{rate}`: its time \
                     derivative would need accelerations"
                ),
            ));
        }
        return Ok(graph.directional(a, &d.seeds));
    }
    let b = lower(graph, &args[1], scope)?;
    Ok(match name {
        "atan2" => graph.atan2(a, b),
        "min" => graph.min(a, b),
        _ => graph.max(a, b),
    })
}
