//! The closed-loop simulator: a plant from `lacs-plants`, the adaptive controller from
//! `lacs-control` (or a PD / computed-torque [`baseline`]) and a desired trajectory, wired into
//! one delay-differential equation and integrated by `lacs-dde`.

pub mod baseline;
pub mod closed_loop;
pub mod noise;
pub mod run;
pub mod signal;

pub use baseline::{Baseline, BaselineKind};
pub use closed_loop::{ClosedLoop, InputForm, LoopConfig, LoopController, Signals, WiringError};
pub use lacs_dde::{DivergenceCause, Outcome, Stats};
pub use noise::HeldNoise;
pub use run::{SimOptions, SimResult, Solver, Trajectory, simulate};
pub use signal::{Reference, Signal};
