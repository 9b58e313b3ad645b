//! Desired trajectories y_d(t) (and their derivatives), one expression per channel.

/// One channel of a desired trajectory, with an analytic first derivative.
#[derive(Debug, Clone, PartialEq)]
pub enum Signal {
    /// y_d(t) = value.
    Constant(f64),
    /// y_d(t) = offset + amplitude · sin(freq · t + phase), freq in rad/s.
    Sine {
        /// Amplitude.
        amplitude: f64,
        /// Angular frequency (rad/s).
        freq: f64,
        /// Phase (rad): a cosine is a sine with phase π/2.
        phase: f64,
        /// Constant offset.
        offset: f64,
    },
    /// y_d(t) = amplitude · (1 − e^{−rate·t}) · sin(freq · t), the growing sine of Fig 4.5.
    GrowingSine {
        /// Final amplitude.
        amplitude: f64,
        /// Growth rate (1/s).
        rate: f64,
        /// Angular frequency (rad/s).
        freq: f64,
    },
    /// The sum of several signals (the rover's heading sin 0.5t + cos 0.3t, Sec 2.6).
    Sum(Vec<Signal>),
    /// y_d(t) = slope · t + offset (the rover's speed s_d = 0.5 t, Sec 2.6).
    Ramp {
        /// Slope (unit/s).
        slope: f64,
        /// Value at t = 0.
        offset: f64,
    },
}

impl Signal {
    /// The signal multiplied by `alpha`.
    pub fn times(self, alpha: f64) -> Signal {
        match self {
            Signal::Constant(c) => Signal::Constant(alpha * c),
            Signal::Sine {
                amplitude,
                freq,
                phase,
                offset,
            } => Signal::Sine {
                amplitude: alpha * amplitude,
                freq,
                phase,
                offset: alpha * offset,
            },
            Signal::GrowingSine {
                amplitude,
                rate,
                freq,
            } => Signal::GrowingSine {
                amplitude: alpha * amplitude,
                rate,
                freq,
            },
            Signal::Sum(terms) => Signal::Sum(terms.into_iter().map(|s| s.times(alpha)).collect()),
            Signal::Ramp { slope, offset } => Signal::Ramp {
                slope: alpha * slope,
                offset: alpha * offset,
            },
        }
    }

    /// y_d(t).
    pub fn value(&self, t: f64) -> f64 {
        match *self {
            Signal::Constant(c) => c,
            Signal::Sine {
                amplitude,
                freq,
                phase,
                offset,
            } => offset + amplitude * (freq * t + phase).sin(),
            Signal::GrowingSine {
                amplitude,
                rate,
                freq,
            } => amplitude * (1.0 - (-rate * t).exp()) * (freq * t).sin(),
            Signal::Ramp { slope, offset } => slope * t + offset,
            Signal::Sum(ref terms) => terms.iter().map(|s| s.value(t)).sum(),
        }
    }

    /// dy_d/dt (t).
    pub fn derivative(&self, t: f64) -> f64 {
        match *self {
            Signal::Constant(_) => 0.0,
            Signal::Sine {
                amplitude,
                freq,
                phase,
                ..
            } => amplitude * freq * (freq * t + phase).cos(),
            Signal::GrowingSine {
                amplitude,
                rate,
                freq,
            } => {
                let e = (-rate * t).exp();
                amplitude * (rate * e * (freq * t).sin() + (1.0 - e) * freq * (freq * t).cos())
            }
            Signal::Ramp { slope, .. } => slope,
            Signal::Sum(ref terms) => terms.iter().map(|s| s.derivative(t)).sum(),
        }
    }

    /// (y_d(t), dy_d/dt (t)) at once, equal to ([`Signal::value`], [`Signal::derivative`]) bit
    /// for bit: a sine's sin and cos of one argument come from one `sincos` call.
    pub fn value_and_derivative(&self, t: f64) -> (f64, f64) {
        match *self {
            Signal::Sine {
                amplitude,
                freq,
                phase,
                offset,
            } => {
                let (sn, cs) = (freq * t + phase).sin_cos();
                (offset + amplitude * sn, amplitude * freq * cs)
            }
            _ => (self.value(t), self.derivative(t)),
        }
    }

    /// d²y_d/dt² (t), the feedforward acceleration of computed torque.
    pub fn second_derivative(&self, t: f64) -> f64 {
        match *self {
            Signal::Constant(_) | Signal::Ramp { .. } => 0.0,
            Signal::Sine {
                amplitude,
                freq,
                phase,
                ..
            } => -amplitude * freq * freq * (freq * t + phase).sin(),
            Signal::GrowingSine {
                amplitude,
                rate,
                freq,
            } => {
                let e = (-rate * t).exp();
                let (sn, cs) = (freq * t).sin_cos();
                amplitude
                    * (-rate * rate * e * sn + 2.0 * rate * e * freq * cs
                        - (1.0 - e) * freq * freq * sn)
            }
            Signal::Sum(ref terms) => terms.iter().map(|s| s.second_derivative(t)).sum(),
        }
    }
}

/// A desired trajectory: one [`Signal`] per output channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// The channels, in output order.
    pub channels: Vec<Signal>,
}

impl Reference {
    /// Every channel multiplied by `alpha` (the step size α of Fig 2.4).
    pub fn scaled(self, alpha: f64) -> Self {
        Self {
            channels: self.channels.into_iter().map(|s| s.times(alpha)).collect(),
        }
    }

    /// A constant reference.
    pub fn constant(values: &[f64]) -> Self {
        Self {
            channels: values.iter().map(|&v| Signal::Constant(v)).collect(),
        }
    }

    /// Number of channels.
    pub fn dim(&self) -> usize {
        self.channels.len()
    }

    /// y_d(t) into `out`.
    pub fn value(&self, t: f64, out: &mut [f64]) {
        for (o, s) in out.iter_mut().zip(&self.channels) {
            *o = s.value(t);
        }
    }

    /// ẏ_d(t) into `out`.
    pub fn derivative(&self, t: f64, out: &mut [f64]) {
        for (o, s) in out.iter_mut().zip(&self.channels) {
            *o = s.derivative(t);
        }
    }

    /// y_d(t) into `value` and ẏ_d(t) into `derivative`, as [`Reference::value`] and
    /// [`Reference::derivative`] give them, in one pass ([`Signal::value_and_derivative`]).
    pub fn value_and_derivative(&self, t: f64, value: &mut [f64], derivative: &mut [f64]) {
        for ((v, d), s) in value
            .iter_mut()
            .zip(derivative.iter_mut())
            .zip(&self.channels)
        {
            (*v, *d) = s.value_and_derivative(t);
        }
    }

    /// ÿ_d(t) into `out`.
    pub fn second_derivative(&self, t: f64, out: &mut [f64]) {
        for (o, s) in out.iter_mut().zip(&self.channels) {
            *o = s.second_derivative(t);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_and_derivative_equal_the_separate_calls_bit_for_bit() {
        let sigs = [
            Signal::Sine {
                amplitude: 1.5,
                freq: 0.4,
                phase: 0.3,
                offset: 0.2,
            },
            Signal::GrowingSine {
                amplitude: 5.0,
                rate: 0.2,
                freq: 2.0,
            },
            Signal::Ramp {
                slope: 0.5,
                offset: 1.0,
            },
        ];
        for s in &sigs {
            for k in 0..20_000 {
                let t = 0.001_234_5 * f64::from(k);
                let (v, d) = s.value_and_derivative(t);
                assert_eq!(v.to_bits(), s.value(t).to_bits(), "{s:?} at {t}");
                assert_eq!(d.to_bits(), s.derivative(t).to_bits(), "{s:?} at {t}");
            }
        }
    }

    #[test]
    fn derivatives_match_central_differences() {
        let sigs = [
            Signal::Constant(2.0),
            Signal::Sine {
                amplitude: 1.5,
                freq: 0.4,
                phase: 0.3,
                offset: 0.2,
            },
            Signal::GrowingSine {
                amplitude: 5.0,
                rate: 0.2,
                freq: 2.0,
            },
            Signal::Ramp {
                slope: 0.5,
                offset: 1.0,
            },
            Signal::Sum(vec![
                Signal::Sine {
                    amplitude: 1.0,
                    freq: 0.5,
                    phase: 0.0,
                    offset: 0.0,
                },
                Signal::Sine {
                    amplitude: 1.0,
                    freq: 0.3,
                    phase: std::f64::consts::FRAC_PI_2,
                    offset: 0.0,
                },
            ]),
        ];
        for s in &sigs {
            for &t in &[0.0, 0.7, 3.1] {
                let h = 1e-6;
                let fd = (s.value(t + h) - s.value(t - h)) / (2.0 * h);
                assert!((fd - s.derivative(t)).abs() < 1e-7, "{s:?} at {t}");
                let fd2 = (s.derivative(t + h) - s.derivative(t - h)) / (2.0 * h);
                assert!(
                    (fd2 - s.second_derivative(t)).abs() < 1e-7,
                    "second derivative of {s:?} at {t}"
                );
            }
        }
    }
}
