//! Baseline controllers for the robot plants, the comparison rows of the Chapter 2 studies: a PD
//! controller and computed torque with the full model.
//!
//! Both work on the same measured channels as the adaptive controller (a position channel gives
//! e = q − q_d and the measured ė = q̇ + noise − q̇_d; a rate channel gives the rate error
//! e_v = v + noise − v_d):
//!
//! - PD: u = −K_p e − K_d ė on a position channel, u = −K_d e_v on a rate channel. It knows no
//!   model: gravity and the platform motion are rejected only through the gains.
//! - Computed torque: the demanded accelerations a = q̈_d − K_d ė − K_p e (position channels) and
//!   a = v̇_d − K_d e_v (rate channels) are turned into inputs by the plant's own model
//!   ([`lacs_plants::Plant::model_torque`], collocated partial feedback linearisation with M(q),
//!   h(q, q̇) and the platform forces, at the measured state). Without delay or noise the errors
//!   obey ë + K_d ė + K_p e = 0 exactly: the "perfect cancellation" ideal.
//!
//! They live here rather than in `lacs-control` because computed torque needs the plant, which
//! the controller crate never sees.

/// Which baseline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaselineKind {
    /// u = −K_p e − K_d ė.
    Pd,
    /// u = model_torque(q̈_d − K_d ė − K_p e).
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

/// A baseline controller: its kind and per-channel gains.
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
