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
//! `exmex` 0.21 (feature `partial`: parse, evaluate, partial derivatives) was the first
//! candidate. Measured on the ship-arm kinetic energy of Sec 2.5.1 (the `kinetic` of
//! `crates/plants/tests/data/ship_arm.toml`; for exmex its definitions and `dt(…)` expanded by
//! this crate into one 3.4 kB string of 10 variables, since exmex has neither), deriving the 21
//! entries M_ij = ∂²T/∂q̇_i∂q̇_j and evaluating them, release build, 2 shared cores:
//!
//! | | exmex 0.21 | lacs-symbolic |
//! |---|---|---|
//! | parse T | 1.5 ms | (part of the build below) |
//! | derive the 21 entries of M | 3.3 s | 0.49 ms |
//! | size of the result | 20 kB of text, 21 separate trees | 787 DAG nodes in all (T included), a 386-instruction tape |
//! | evaluate all 21 entries | 66 µs, 16 heap allocations | 0.59 µs, none |
//! | error positions | a message string only (`ExError { msg }`) | byte offset and length of the token |
//! | unknown names | become new variables silently | an error listing the declared names |
//!
//! (Values agreed to the last bit.) The gap comes from sharing: the energies of a multibody
//! system repeat the same kinematic subexpressions (sin q1, the link axes, their rates) in every
//! term, and their second derivatives repeat them again; exmex's trees copy them, its partial
//! derivatives grow with every copy, and its evaluation clones the node list per call. Hash-consing
//! keeps each subexpression once across T, U, M, h and the forces, and a single tape evaluates
//! all of them together. The full ship-arm plant (M, h and the sea forces from T, U and Q) builds
//! in 1.3–1.8 ms to an 1181-instruction tape evaluated in 1.3–1.8 µs per right-hand side, 1.5–1.7×
//! the hand-written multibody plant (see `lacs_plants::equations`).

pub mod codegen;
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
