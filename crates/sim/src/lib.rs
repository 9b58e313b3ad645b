//! The closed-loop simulator: a plant from `lacs-plants`, a [`Controller`] (the adaptive
//! controller of `lacs-control`, PD, computed torque or one written elsewhere) and a desired
//! trajectory, wired into one delay-differential equation and integrated by `lacs-dde`.

pub mod closed_loop;
pub mod controller;
pub mod controllers;
pub mod noise;
pub mod run;
pub mod signal;

pub use closed_loop::{ClosedLoop, InputForm, LoopConfig, Signals, WiringError};
pub use controller::{Controller, ControllerInput, SignalSpec};
pub use controllers::{Baseline, BaselineKind, ComputedTorque, Pd};
pub use lacs_dde::{DivergenceCause, Outcome, Stats};
pub use noise::HeldNoise;
pub use run::{
    MAX_HISTORY_BYTES, Row, SignalSeries, SimOptions, SimResult, Solver, StreamedRun, Trajectory,
    history_limit, simulate, simulate_streaming,
};
pub use signal::{Reference, Signal};
