//! `lacs-multibody`: rigid multibody dynamics of kinematic trees in f64 — the mass matrix M(q)
//! (composite-rigid-body algorithm), the bias forces h(q, q̇) = C(q, q̇) q̇ + G(q) and inverse
//! dynamics (recursive Newton–Euler), forward dynamics q̈ = M⁻¹(τ − h), energies and body
//! placements, plus the pieces the dissertation's plants need on top: per-coordinate springs,
//! dampers and forcing functions ([`ForceModel`]), coordinates prescribed as functions of time
//! ([`PrescribedMotion`]), velocity constraints reduced to independent velocities
//! q̇ = S(q) v ((2.98)–(2.100), [`constrained_forward_dynamics`]) and URDF import.
//!
//! Why hand-written: no open Rust rigid-body crate gives M(q) and h(q, q̇) in f64 for a tree
//! whose base moves through ordinary (possibly prescribed) coordinates — `rapier3d` steps
//! impulses without exposing a bias-force API, `featherstone` is f32, `k` is kinematics only.
//! The spatial algebra follows Featherstone, *Rigid Body Dynamics Algorithms* (2008), on
//! nalgebra fixed-size types.
//!
//! Design (as in Pinocchio): a constant [`Model`] built with [`ModelBuilder`], a reusable
//! [`Data`] workspace, and free functions such as [`crba`]`(&model, &mut data, q)` that write
//! into `data` and allocate nothing per call. Coordinates are indexed like q; every joint has
//! one coordinate (revolute or prismatic) or none (fixed). The modules' pages give the
//! equations each part implements; everything is also re-exported at the crate root.
//!
//! ```
//! use lacs_multibody::{BodyInertia, Data, ModelBuilder, Se3, WORLD, forward_dynamics};
//! use nalgebra::Vector3;
//!
//! let mut b = ModelBuilder::new().gravity(Vector3::new(0.0, 0.0, -9.81));
//! let l1 = b.add_revolute("q1", WORLD, Se3::identity(), Vector3::x(),
//!     BodyInertia::solid_cylinder_z(6.0, 0.05, 0.25)).unwrap();
//! b.add_revolute("q2", l1, Se3::translation(Vector3::new(0.0, 0.0, 0.25)), Vector3::x(),
//!     BodyInertia::point_mass(5.0, Vector3::new(0.0, 0.0, 0.2))).unwrap();
//! let model = b.build();
//! let mut data = Data::new(&model);
//! let qdd = forward_dynamics(&model, &mut data, &[0.1, 0.2], &[0.0, 0.0], &[0.0, 0.0]).unwrap();
//! assert_eq!(qdd.len(), 2);
//! ```

pub mod algorithms;
pub mod constraint;
pub mod data;
pub mod error;
pub mod forces;
mod linalg;
pub mod model;
pub mod prescribed;
pub mod spatial;
pub mod urdf;
pub mod urdf_check;

pub use algorithms::{
    bias_forces, coriolis_forces, crba, forward_dynamics, forward_dynamics_forced,
    forward_kinematics, gravity_forces, kinetic_energy, point_position, point_velocity,
    potential_energy, rnea,
};
pub use constraint::{ConstrainedRates, ConstraintData, VelocityMap, constrained_forward_dynamics};
pub use data::Data;
pub use error::{Error, Result};
pub use forces::{ForceModel, ForceTerm, Sine, TimeClosure, TimeFunction};
pub use model::{Body, BodyId, BodyInertia, JointKind, Model, ModelBuilder, WORLD};
pub use prescribed::{PrescribedMotion, forward_dynamics_prescribed};
pub use spatial::Se3;
pub use urdf::{model_from_urdf_file, model_from_urdf_str};
