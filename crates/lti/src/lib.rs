//! `lacs-lti`: linear time-invariant numerics for the delay analyses of `lacs`.
//!
//! What it holds:
//! - state-space systems [`Ss`] and transfer functions [`Tf`] / [`TfMatrix`], their series,
//!   parallel and feedback connections, evaluation on `s = jω`;
//! - singular-value responses ([`sigma`]) and gain-crossover detection ([`gain_crossover`]);
//! - the (n, n) Padé approximant of a delay ([`pade()`]);
//! - the matrix exponential ([`expm()`]), a Lyapunov solver ([`lyapunov`]), impulse responses
//!   and L1 norms with lower and upper bounds ([`l1_norm`]);
//! - characteristic roots of linear delay equations by spectral collocation with Newton
//!   refinement ([`rightmost_roots`]) and Hopf-curve continuation ([`hopf_branches`]).
//!
//! Why it is written here rather than taken from a crate: the Rust LTI crates either pull in
//! a GUI and Fortran LAPACK or cover only toy cases, and no crate computes L1 norms with error
//! bounds, DDE spectra or Hopf curves. Small dense kernels (products, LU) are hand-written
//! because the matrices are tiny; every eigenvalue problem and every SVD is delegated to
//! `faer`, whose results are reliable where nalgebra's SVD-with-vectors and Schur are not.
//! Polynomials are stored highest power first, as in python-control, whose vocabulary
//! (`ss`, `tf`, `freqresp`, `pade`, `sigma`) the API follows.

pub mod dde;
pub mod error;
pub mod examples;
pub mod expm;
pub mod freq;
pub mod hopf;
pub mod l1;
pub mod lyap;
pub mod matrix;
pub mod pade;
pub mod poly;
pub mod ss;
pub mod tf;

pub use dde::{DdeLinear, Root, rightmost_roots};
pub use error::{LtiError, Result};
pub use expm::{balance, expm};
pub use faer::c64;
pub use freq::{crossing_of, gain_crossover, logspace, sigma, sigma_max};
pub use hopf::{Branch, Cut, HopfOptions, cuts_at, hopf_branches};
pub use l1::{L1Bounds, L1Options, RowBounds, impulse, l1_norm};
pub use lyap::lyapunov;
pub use matrix::{CMatrix, Dense, Matrix, Scalar};
pub use pade::{pade, pade_tf};
pub use ss::Ss;
pub use tf::{Tf, TfMatrix};
