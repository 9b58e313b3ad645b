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
//! Criterion medians, against the hand-written plant of the same system, on a quiet and on a
//! busy run of the shared machine:
//!
//! | system | hand-written `rhs` | from equations | ratio | tape |
//! |---|---|---|---|---|
//! | ship arm, Sec 2.5.1 (`tests/data/ship_arm.toml`; built-in: multibody ABA) | 871 ns / 1.07 µs | 1.32 µs / 1.82 µs | 1.5× / 1.7× | 1181 instructions |
//! | Chapter 4 3-D example (4.102) (`tests/data/ch4_3d.toml`) | 101 ns / 113 ns | 143 ns / 212 ns | 1.4× / 1.9× | 48 instructions |
//!
//! Building the ship-arm plant (parsing, 21 + 6 symbolic derivatives of T, compilation) takes
//! 1.3–1.8 ms, once per run. The target was 3× the hand-written right-hand side.
//!
//! The built-in ship arm itself now takes M and h from straight-line Rust generated from its
//! energies ([`codegen`]); the hand-written figures above are of its multibody path
//! (`ShipArm::rhs_multibody`), and docs/performance-closed-loop.md has the generated one's cost.

mod build;
pub mod codegen;
pub mod error;
pub mod lagrangian;
pub mod spec;
pub mod state_space;

pub use error::EquationError;
pub use lagrangian::LagrangianPlant;
pub use spec::{LagrangianSpec, StateSpaceSpec};
pub use state_space::StateSpacePlant;
