//! PD on the measured channels of a robot plant, the model-free comparison row of the Chapter 2
//! studies: u = −K_p e − K_d ė on a position channel, u = −K_d e_v on a rate channel.
//!
//! A position channel gives e = q − q_d and the measured ė = q̇ + noise − q̇_d; a rate channel
//! gives the rate error e_v = v + noise − v_d. PD knows no model: gravity and the platform motion
//! are rejected only through the gains. The same feedback, with a feedforward, is the demanded
//! acceleration of [`crate::controllers::ComputedTorque`].

use crate::closed_loop::{LoopConfig, WiringError};
use crate::controller::{Controller, ControllerInput};
use lacs_plants::{Channel, Measurement, Plant};

/// PD control u = −K_p e − K_d ė per channel.
#[derive(Debug, Clone)]
pub struct Pd {
    feedback: ChannelFeedback,
}

impl Pd {
    /// PD with K_p (N m/rad; unused on rate channels) and K_d (N m s/rad) per channel; the gains
    /// are checked against the plant when the loop is wired.
    pub fn new(kp: Vec<f64>, kd: Vec<f64>) -> Self {
        Self {
            feedback: ChannelFeedback::new(kp, kd),
        }
    }
}

impl Controller for Pd {
    fn name(&self) -> &'static str {
        "pd"
    }

    /// A robot plant with one input per channel; finite non-negative gains per channel.
    fn wire(
        &mut self,
        plant: &dyn Plant,
        _x0_plant: &[f64],
        _config: &LoopConfig,
    ) -> Result<(), WiringError> {
        self.feedback.wire(self.name(), plant)
    }

    fn input_dim(&self) -> usize {
        self.feedback.dim()
    }

    fn control(&mut self, input: &ControllerInput<'_>, u: &mut [f64]) {
        self.feedback.evaluate(input, u, false);
    }
}

/// The PD feedback on the measured channels shared by PD and computed torque: gains, the
/// channels and preallocated scratch.
#[derive(Debug, Clone)]
pub(crate) struct ChannelFeedback {
    /// K_p per channel.
    kp: Vec<f64>,
    /// K_d per channel.
    kd: Vec<f64>,
    /// The plant's measured channels (set when wired).
    channels: Vec<Channel>,
    /// y_d(t).
    yd: Vec<f64>,
    /// ẏ_d(t).
    yd_dot: Vec<f64>,
    /// ÿ_d(t).
    ydd: Vec<f64>,
    /// The measured plant state (velocity noise added).
    x_meas: Vec<f64>,
}

impl ChannelFeedback {
    /// Gains per channel, unchecked until [`ChannelFeedback::wire`].
    pub(crate) fn new(kp: Vec<f64>, kd: Vec<f64>) -> Self {
        Self {
            kp,
            kd,
            channels: Vec::new(),
            yd: Vec::new(),
            yd_dot: Vec::new(),
            ydd: Vec::new(),
            x_meas: Vec::new(),
        }
    }

    /// Number of channels (entries of K_p).
    pub(crate) fn dim(&self) -> usize {
        self.kp.len()
    }

    /// Checks that `plant` is a robot plant with one input per channel and that the gains are
    /// finite and non-negative, one per channel; sizes the scratch. `name` is the controller's.
    pub(crate) fn wire(&mut self, name: &str, plant: &dyn Plant) -> Result<(), WiringError> {
        let Measurement::Lagrangian { channels } = plant.measurement() else {
            return Err(WiringError(format!(
                "the {name} baseline needs a robot (Lagrangian) plant, not {}",
                plant.name()
            )));
        };
        let n = channels.len();
        if plant.input_dim() != n {
            return Err(WiringError(format!(
                "the plant {} has {} inputs for {n} channels",
                plant.name(),
                plant.input_dim()
            )));
        }
        for (key, g) in [("kp", &self.kp), ("kd", &self.kd)] {
            if g.len() != n {
                return Err(WiringError(format!(
                    "{key} has {} entries, the plant has {n} channels",
                    g.len()
                )));
            }
            if let Some(bad) = g.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
                return Err(WiringError(format!(
                    "{key} entries must be finite and ≥ 0, got {bad}"
                )));
            }
        }
        self.channels = channels;
        self.yd = vec![0.0; n];
        self.yd_dot = vec![0.0; n];
        self.ydd = vec![0.0; n];
        self.x_meas = vec![0.0; plant.state_dim()];
        Ok(())
    }

    /// Per channel i into `out[i]`: the feedback −K_p e − K_d ė (position) or −K_d e_v (rate),
    /// plus the feedforward q̈_d (position) or v̇_d (rate) when `feedforward`. Also records the
    /// measured state ([`ChannelFeedback::measured_state`]).
    pub(crate) fn evaluate(
        &mut self,
        input: &ControllerInput<'_>,
        out: &mut [f64],
        feedforward: bool,
    ) {
        let (t, x, config) = (input.t, input.x_plant, input.config);
        config.reference.value(t, &mut self.yd);
        config.reference.derivative(t, &mut self.yd_dot);
        config.reference.second_derivative(t, &mut self.ydd);
        self.x_meas.copy_from_slice(x);
        for (i, ch) in self.channels.iter().enumerate() {
            let noise = config.noise.as_ref().map_or(0.0, |n| n.sample(t, i));
            let (kp, kd) = (self.kp[i], self.kd[i]);
            let (fb, ff) = match *ch {
                Channel::Position { q, qd } => {
                    self.x_meas[qd] += noise;
                    let e = x[q] - self.yd[i];
                    let e_dot = x[qd] + noise - self.yd_dot[i];
                    (-kp * e - kd * e_dot, self.ydd[i])
                }
                Channel::Rate { v } => {
                    self.x_meas[v] += noise;
                    (-kd * (x[v] + noise - self.yd[i]), self.yd_dot[i])
                }
            };
            out[i] = if feedforward { ff + fb } else { fb };
        }
    }

    /// The plant state as measured at the last [`ChannelFeedback::evaluate`] (velocity noise
    /// added).
    pub(crate) fn measured_state(&self) -> &[f64] {
        &self.x_meas
    }
}
