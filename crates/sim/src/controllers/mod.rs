//! The controllers of this crate, one file each, and the catalog of the baselines a scenario can
//! name.
//!
//! - [`adaptive`]: the filtered adaptive controller (2.72)–(2.75) of `lacs-control`;
//! - [`pd`]: PD on the measured channels of a robot plant;
//! - [`computed_torque`]: computed torque with the plant's own model.
//!
//! PD and computed torque are the comparison rows of the Chapter 2 studies; [`Baseline`] is how a
//! scenario names one of them with its gains. Another controller implements
//! [`crate::Controller`] in its own file (in this crate or any other) and is handed to
//! [`crate::ClosedLoop::new`].

pub mod adaptive;
pub mod computed_torque;
pub mod pd;

pub use computed_torque::ComputedTorque;
pub use pd::Pd;

use crate::controller::Controller;

/// Which baseline controller (`[controller] kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaselineKind {
    /// [`Pd`]: u = −K_p e − K_d ė.
    Pd,
    /// [`ComputedTorque`]: u = model_torque(q̈_d − K_d ė − K_p e).
    ComputedTorque,
}

impl BaselineKind {
    /// The scenario name: `pd` or `computed-torque`.
    pub fn name(self) -> &'static str {
        match self {
            BaselineKind::Pd => "pd",
            BaselineKind::ComputedTorque => "computed-torque",
        }
    }
}

/// A baseline controller as a scenario names it: its kind and per-channel gains.
#[derive(Debug, Clone, PartialEq)]
pub struct Baseline {
    /// PD or computed torque.
    pub kind: BaselineKind,
    /// K_p per channel (position channels; unused on rate channels). PD: N m/rad; computed
    /// torque: 1/s².
    pub kp: Vec<f64>,
    /// K_d per channel. PD: N m s/rad; computed torque: 1/s.
    pub kd: Vec<f64>,
}

impl Baseline {
    /// The controller, for [`crate::ClosedLoop::new`] (its gains are checked when wired).
    pub fn controller(&self) -> Box<dyn Controller> {
        let (kp, kd) = (self.kp.clone(), self.kd.clone());
        match self.kind {
            BaselineKind::Pd => Box::new(Pd::new(kp, kd)),
            BaselineKind::ComputedTorque => Box::new(ComputedTorque::new(kp, kd)),
        }
    }
}
