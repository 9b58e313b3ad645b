//! Computed torque with the full model, the "perfect cancellation" comparison row of the
//! Chapter 2 studies.
//!
//! The demanded accelerations a = q̈_d − K_d ė − K_p e (position channels) and a = v̇_d − K_d e_v
//! (rate channels), with the errors of [`crate::controllers::Pd`], are turned into inputs by the
//! plant's own model ([`lacs_plants::Plant::model_torque`]: collocated partial feedback
//! linearisation with M(q), h(q, q̇) and the platform forces, at the measured state). Without
//! delay or noise the errors obey ë + K_d ė + K_p e = 0 exactly. It lives in `lacs-sim` rather
//! than `lacs-control` because it needs the plant, which the controller crate never sees.

use crate::closed_loop::{LoopConfig, WiringError};
use crate::controller::{Controller, ControllerInput};
use crate::controllers::pd::ChannelFeedback;
use lacs_plants::Plant;

/// Computed torque u = model_torque(q̈_d − K_d ė − K_p e) per channel.
#[derive(Debug, Clone)]
pub struct ComputedTorque {
    feedback: ChannelFeedback,
    /// The demanded accelerations (scratch).
    accel: Vec<f64>,
}

impl ComputedTorque {
    /// Computed torque with K_p (1/s²; unused on rate channels) and K_d (1/s) per channel; the
    /// gains are checked against the plant when the loop is wired.
    pub fn new(kp: Vec<f64>, kd: Vec<f64>) -> Self {
        Self {
            feedback: ChannelFeedback::new(kp, kd),
            accel: Vec::new(),
        }
    }
}

impl Controller for ComputedTorque {
    fn name(&self) -> &'static str {
        "computed-torque"
    }

    /// The checks of PD, and a plant that offers its model at the initial state.
    fn wire(
        &mut self,
        plant: &dyn Plant,
        x0_plant: &[f64],
        _config: &LoopConfig,
    ) -> Result<(), WiringError> {
        self.feedback.wire(self.name(), plant)?;
        let n = plant.input_dim();
        if x0_plant.len() == plant.state_dim() {
            let mut u = vec![0.0; n];
            if let Err(e) = plant.model_torque(0.0, x0_plant, &vec![0.0; n], &mut u) {
                return Err(WiringError(format!(
                    "computed torque on {}: {e}",
                    plant.name()
                )));
            }
        }
        self.accel = vec![0.0; n];
        Ok(())
    }

    fn input_dim(&self) -> usize {
        self.feedback.dim()
    }

    /// NaN inputs when the plant's model refuses the measured state.
    fn control(&mut self, input: &ControllerInput<'_>, u: &mut [f64]) {
        self.feedback.evaluate(input, &mut self.accel, true);
        let x_meas = self.feedback.measured_state();
        if input
            .plant
            .model_torque(input.t, x_meas, &self.accel, u)
            .is_err()
        {
            u.fill(f64::NAN);
        }
    }
}
