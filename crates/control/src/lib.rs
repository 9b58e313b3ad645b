//! `lacs-control`: the filtered adaptive controller of the dissertation "Stability and robustness
//! of adaptive controllers for underactuated Lagrangian systems and robotic networks", as pure
//! numerics.
//!
//! The crate provides
//!
//! - [`projection`]: the norm-ball projection operator Proj of (2.32)–(2.33), which keeps the
//!   adaptive estimates bounded (2.34) and preserves the Lyapunov inequality (2.35);
//! - [`lyapunov`]: a solver for AᵀP + PA = −Q and a Hurwitz test built on it;
//! - [`filter`]: strictly proper, stable SISO low-pass filters C(s) in controllable canonical form
//!   (k/(s + k) of (2.73), or any rational C(s) such as (13s + 2)/(s² + 13s + 2) of Sec 3.1);
//! - [`adaptive`]: the controller itself — state predictor (2.72)/(4.72), adaptive laws
//!   (2.74)–(2.75)/(4.70)–(4.71), filtered control (2.73)/(4.69) — and its unfiltered
//!   model-reference counterpart (Sec 2.5.5).
//!
//! The controller knows nothing of plants, delays or integrators: its state is a slice inside a
//! larger state vector owned by the caller, and every method that is evaluated once per
//! right-hand-side call ([`adaptive::AdaptiveController::derivative`],
//! [`adaptive::AdaptiveController::control`]) reads slices, writes slices and allocates nothing.
//!
//! The Lyapunov solver and the Hurwitz test are written here instead of taken from a crate:
//! nalgebra has no Lyapunov solver, and its Schur decomposition / `complex_eigenvalues` can loop
//! forever on some inputs, so neither eigenvalues nor Schur forms are used. The matrices involved
//! (A_sp, A_m) are small (n ≤ a dozen), for which the Kronecker (vectorised) formulation solved by
//! a fully pivoted LU factorisation is exact up to rounding and cheap; it runs once per controller,
//! never per step. Filter stability is decided exactly by the Routh–Hurwitz criterion on the
//! denominator coefficients.
//!
//! # Example
//!
//! ```
//! use lacs_control::{AdaptiveController, AdaptiveParams};
//! use nalgebra::DMatrix;
//!
//! // Ship-arm tuning of Sec 2.5.2: Γ = 1e6, A_m = −diag(30, 20, 15), k = 10, θ_b = σ_b = 100, ε = 0.1.
//! let a_m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-30.0, -20.0, -15.0]));
//! let params = AdaptiveParams::chapter2(a_m, 1e6, 10.0, 100.0, 100.0, 0.1)?;
//! let ctrl = AdaptiveController::new(params)?;
//! let r = [0.1, -0.2, 0.3];
//! let mut xc = vec![0.0; ctrl.state_dim()];
//! ctrl.initial_state(&r, &mut xc);
//! let r_max = 0.3; // running maximum of ‖r‖∞, kept by the caller
//! let (mut u, mut dxc) = ([0.0; 3], vec![0.0; ctrl.state_dim()]);
//! ctrl.control(&xc, r_max, &[], &mut u);
//! ctrl.derivative(&xc, &r, r_max, &u, &[], &mut dxc);
//! assert_eq!(u, [0.0; 3]); // u(0) = 0 (2.73)
//! # Ok::<(), lacs_control::ControlError>(())
//! ```

#![warn(missing_docs)]

pub mod adaptive;
mod error;
pub mod filter;
pub mod lyapunov;
pub mod projection;

pub use adaptive::{AdaptiveController, AdaptiveParams, Variant, reference_gain};
pub use error::ControlError;
pub use filter::LowPassFilter;
pub use lyapunov::{is_hurwitz, solve_lyapunov};
pub use projection::{convex_bound, proj, proj_in_place, proj_jacobian};
