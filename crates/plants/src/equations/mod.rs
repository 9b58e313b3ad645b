//! Plants from equations, no Rust needed: a [`LagrangianPlant`] from its energies T(q, q̇),
//! U(q) and generalised forces (the Euler–Lagrange form (2.92) derived symbolically), and a
//! [`StateSpacePlant`] from ẋ = f(t, x, u), y = D x (the Chapter 4–5 form (4.1)).
//!
//! The expressions are parsed, differentiated and compiled once, when the plant is built, with
//! `lacs-symbolic` (hash-consed DAG, symbolic derivatives, instruction tape); a right-hand side
//! is one tape evaluation into a preallocated workspace (plus, for the Lagrangian plant, an
//! n×n Cholesky solve) and allocates nothing. Errors ([`EquationError`]) name the spec field
//! and the byte offset and length of the offending text inside its string.
//!
//! # Cost (2 cores, `cargo bench -p lacs-plants --bench plants`)
//!
//! BENCH_NUMBERS

mod build;
pub mod error;
pub mod lagrangian;
pub mod spec;
pub mod state_space;

pub use error::EquationError;
pub use lagrangian::LagrangianPlant;
pub use spec::{LagrangianSpec, StateSpaceSpec};
pub use state_space::StateSpacePlant;
