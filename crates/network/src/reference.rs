//! The desired joint trajectory q_d(t): one signal per joint,
//! q_d,k(t) = offset + amplitude · sin(freq · t + phase), which covers the dissertation's
//! constants ([1, 1.2, 1.5]), sines (sin 1.2t, sin 0.2t) and cosines (cos t = sin(t + π/2)).

use serde::{Deserialize, Serialize};

/// One joint's desired angle: offset + amplitude · sin(freq · t + phase).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wave {
    /// Constant part (rad).
    pub offset: f64,
    /// Amplitude (rad).
    pub amplitude: f64,
    /// Angular frequency (rad/s).
    pub freq_rad_s: f64,
    /// Phase (rad).
    pub phase: f64,
}

impl Wave {
    /// A constant angle.
    pub fn constant(v: f64) -> Self {
        Self {
            offset: v,
            amplitude: 0.0,
            freq_rad_s: 0.0,
            phase: 0.0,
        }
    }

    /// a · sin(ω t).
    pub fn sine(amplitude: f64, freq_rad_s: f64) -> Self {
        Self {
            offset: 0.0,
            amplitude,
            freq_rad_s,
            phase: 0.0,
        }
    }

    /// a · cos(ω t).
    pub fn cosine(amplitude: f64, freq_rad_s: f64) -> Self {
        Self {
            phase: std::f64::consts::FRAC_PI_2,
            ..Self::sine(amplitude, freq_rad_s)
        }
    }

    /// Value at t.
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        self.offset + self.amplitude * (self.freq_rad_s * t + self.phase).sin()
    }

    /// Time derivative at t.
    #[inline]
    pub fn derivative(&self, t: f64) -> f64 {
        self.amplitude * self.freq_rad_s * (self.freq_rad_s * t + self.phase).cos()
    }
}

/// q_d(t), one [`Wave`] per joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// The joints' signals.
    pub joints: Vec<Wave>,
}

impl Trajectory {
    /// Constant angles.
    pub fn constant(values: &[f64]) -> Self {
        Self {
            joints: values.iter().map(|&v| Wave::constant(v)).collect(),
        }
    }

    /// Number of joints.
    pub fn dim(&self) -> usize {
        self.joints.len()
    }

    /// q_d(t) into `out`.
    #[inline]
    pub fn value(&self, t: f64, out: &mut [f64]) {
        for (o, w) in out.iter_mut().zip(&self.joints) {
            *o = w.value(t);
        }
    }

    /// q̇_d(t) into `out`.
    #[inline]
    pub fn derivative(&self, t: f64, out: &mut [f64]) {
        for (o, w) in out.iter_mut().zip(&self.joints) {
            *o = w.derivative(t);
        }
    }

    /// q_d,k(t).
    #[inline]
    pub fn joint_value(&self, t: f64, k: usize) -> f64 {
        self.joints[k].value(t)
    }

    /// q̇_d,k(t).
    #[inline]
    pub fn joint_derivative(&self, t: f64, k: usize) -> f64 {
        self.joints[k].derivative(t)
    }

    /// Peak-to-peak amplitude of joint k over [0, ∞) (2|a| for a sinusoid, 0 for a constant).
    pub fn peak_to_peak(&self, k: usize) -> f64 {
        let w = &self.joints[k];
        if w.freq_rad_s == 0.0 {
            0.0
        } else {
            2.0 * w.amplitude.abs()
        }
    }
}
