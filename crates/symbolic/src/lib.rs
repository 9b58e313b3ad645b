//! Expressions for plants written as equations: a parser, an expression DAG with hash-consing,
//! symbolic differentiation with simplification, and compilation to a flat instruction tape
//! evaluated into a preallocated workspace.
//!
//! ```
//! use lacs_symbolic::{Graph, Scope, Tape, lower, parse};
//! let mut g = Graph::new();
//! let mut scope = Scope::new();
//! let x = g.var(0);
//! scope.declare("x", x);
//! let e = lower(&mut g, &parse("x^3 + sin(x)").unwrap(), &scope).unwrap();
//! let de = g.derivative(e, 0); // 3 x² + cos x
//! let tape = Tape::compile(&g, &[e, de], 1);
//! let mut ws = tape.workspace();
//! ws[0] = 2.0;
//! tape.eval(&mut ws);
//! assert!((tape.output(&ws, 1) - (12.0 + 2.0_f64.cos())).abs() < 1e-15);
//! ```
//!
//! Errors ([`ExprError`]) carry the byte offset and length of the offending token; an unknown
//! name is reported with the list of declared names.
//!
//! # Why our own, and not `exmex`
//!
//! `exmex` 0.21 (parse, evaluate, partial derivatives) was the first candidate. ENGINE_COMPARISON

pub mod diff;
pub mod error;
pub mod graph;
pub mod lower;
pub mod parse;
pub mod tape;

pub use error::{ErrorKind, ExprError, Span};
pub use graph::{Func, Graph, Id, Node};
pub use lower::{FUNCTIONS, Scope, TimeDerivative, lower};
pub use parse::{Ast, BinOp, parse};
pub use tape::Tape;
