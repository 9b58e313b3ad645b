//! Generalised forces per coordinate: linear springs, linear dampers and functions of time,
//! added to τ before forward dynamics (the dissertation's sea forces −K q_u − C q̇_u + D_uu(t),
//! (2.93), and the suspension −C_p φ̇_p + D(t) of (2.96) are of this form).

use std::fmt;
use std::sync::Arc;

use crate::error::{Error, Result, check_len};
use crate::model::Model;

/// One term A sin(ω t + φ) of a [`TimeFunction`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sine {
    /// Amplitude A (units of the quantity).
    pub amplitude: f64,
    /// Angular frequency ω (rad/s).
    pub omega_rad_s: f64,
    /// Phase φ (rad).
    pub phase_rad: f64,
}

/// A closure returning a value and its first two time derivatives at t.
pub type TimeClosure = Arc<dyn Fn(f64) -> [f64; 3] + Send + Sync>;

/// A known scalar function of time with its first two derivatives, used for forcing terms
/// D(t) and prescribed coordinates q_p(t).
#[derive(Clone)]
pub enum TimeFunction {
    /// A constant value.
    Constant(f64),
    /// offset + Σ A sin(ω t + φ), e.g. D(t) = 3e7 sin 0.5t in (2.93).
    Sines {
        /// Constant part.
        offset: f64,
        /// Sinusoidal terms.
        terms: Vec<Sine>,
    },
    /// Any function: the closure returns [f(t), f'(t), f''(t)].
    Custom(TimeClosure),
}

impl fmt::Debug for TimeFunction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TimeFunction::Constant(c) => f.debug_tuple("Constant").field(c).finish(),
            TimeFunction::Sines { offset, terms } => f
                .debug_struct("Sines")
                .field("offset", offset)
                .field("terms", terms)
                .finish(),
            TimeFunction::Custom(_) => f.write_str("Custom(..)"),
        }
    }
}

impl TimeFunction {
    /// The single sinusoid A sin(ω t + φ).
    pub fn sine(amplitude: f64, omega_rad_s: f64, phase_rad: f64) -> Self {
        TimeFunction::Sines {
            offset: 0.0,
            terms: vec![Sine {
                amplitude,
                omega_rad_s,
                phase_rad,
            }],
        }
    }

    /// The single cosine A cos(ω t) = A sin(ω t + π/2).
    pub fn cosine(amplitude: f64, omega_rad_s: f64) -> Self {
        Self::sine(amplitude, omega_rad_s, std::f64::consts::FRAC_PI_2)
    }

    /// offset + Σ terms.
    pub fn sines(offset: f64, terms: Vec<Sine>) -> Self {
        TimeFunction::Sines { offset, terms }
    }

    /// Wraps a closure returning [f(t), f'(t), f''(t)].
    pub fn custom(f: impl Fn(f64) -> [f64; 3] + Send + Sync + 'static) -> Self {
        TimeFunction::Custom(Arc::new(f))
    }

    /// f(t).
    pub fn value(&self, t: f64) -> f64 {
        match self {
            TimeFunction::Constant(c) => *c,
            TimeFunction::Sines { offset, terms } => {
                offset
                    + terms
                        .iter()
                        .map(|s| s.amplitude * (s.omega_rad_s * t + s.phase_rad).sin())
                        .sum::<f64>()
            }
            TimeFunction::Custom(f) => f(t)[0],
        }
    }

    /// [f(t), f'(t), f''(t)].
    pub fn eval(&self, t: f64) -> [f64; 3] {
        match self {
            TimeFunction::Constant(c) => [*c, 0.0, 0.0],
            TimeFunction::Sines { offset, terms } => {
                let mut out = [*offset, 0.0, 0.0];
                for s in terms {
                    let (sn, cs) = (s.omega_rad_s * t + s.phase_rad).sin_cos();
                    let w = s.omega_rad_s;
                    out[0] += s.amplitude * sn;
                    out[1] += s.amplitude * w * cs;
                    out[2] -= s.amplitude * w * w * sn;
                }
                out
            }
            TimeFunction::Custom(f) => f(t),
        }
    }
}

/// One generalised-force term acting on one coordinate.
#[derive(Clone, Debug)]
pub enum ForceTerm {
    /// Linear spring Q_i = −k (q_i − rest).
    Spring {
        /// Coordinate index.
        coordinate: usize,
        /// Stiffness k (N/m or N m/rad).
        stiffness: f64,
        /// Rest value of the coordinate.
        rest: f64,
    },
    /// Linear damper Q_i = −c q̇_i.
    Damper {
        /// Coordinate index.
        coordinate: usize,
        /// Damping c (N s/m or N m s/rad).
        damping: f64,
    },
    /// A known function of time Q_i = D(t).
    Time {
        /// Coordinate index.
        coordinate: usize,
        /// The forcing D(t).
        function: TimeFunction,
    },
}

/// A sum of per-coordinate generalised forces Q(t, q, q̇), evaluated without allocating.
#[derive(Clone, Debug)]
pub struct ForceModel {
    nv: usize,
    terms: Vec<ForceTerm>,
}

impl ForceModel {
    /// No forces, for a model with `model.nv()` coordinates.
    pub fn new(model: &Model) -> Self {
        Self {
            nv: model.nv(),
            terms: Vec::new(),
        }
    }

    fn check(&self, coordinate: usize) -> Result<()> {
        if coordinate < self.nv {
            Ok(())
        } else {
            Err(Error::BadCoordinate {
                index: coordinate,
                nv: self.nv,
            })
        }
    }

    /// Adds a linear spring −k (q_i − rest) on coordinate i.
    pub fn spring(mut self, coordinate: usize, stiffness: f64, rest: f64) -> Result<Self> {
        self.check(coordinate)?;
        self.terms.push(ForceTerm::Spring {
            coordinate,
            stiffness,
            rest,
        });
        Ok(self)
    }

    /// Adds a linear damper −c q̇_i on coordinate i.
    pub fn damper(mut self, coordinate: usize, damping: f64) -> Result<Self> {
        self.check(coordinate)?;
        self.terms.push(ForceTerm::Damper {
            coordinate,
            damping,
        });
        Ok(self)
    }

    /// Adds a known forcing D(t) on coordinate i.
    pub fn time_force(mut self, coordinate: usize, function: TimeFunction) -> Result<Self> {
        self.check(coordinate)?;
        self.terms.push(ForceTerm::Time {
            coordinate,
            function,
        });
        Ok(self)
    }

    /// The terms, in the order they were added.
    pub fn terms(&self) -> &[ForceTerm] {
        &self.terms
    }

    /// Adds Q(t, q, q̇) to `tau`.
    pub fn add_to(&self, t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) -> Result<()> {
        check_len("q", q.len(), self.nv)?;
        check_len("qd", qd.len(), self.nv)?;
        check_len("tau", tau.len(), self.nv)?;
        for term in &self.terms {
            match term {
                ForceTerm::Spring {
                    coordinate,
                    stiffness,
                    rest,
                } => tau[*coordinate] -= stiffness * (q[*coordinate] - rest),
                ForceTerm::Damper {
                    coordinate,
                    damping,
                } => tau[*coordinate] -= damping * qd[*coordinate],
                ForceTerm::Time {
                    coordinate,
                    function,
                } => tau[*coordinate] += function.value(t),
            }
        }
        Ok(())
    }

    /// Writes Q(t, q, q̇) to `out`.
    pub fn evaluate(&self, t: f64, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<()> {
        out.iter_mut().for_each(|x| *x = 0.0);
        self.add_to(t, q, qd, out)
    }

    /// Energy stored in the springs, Σ ½ k (q_i − rest)² (for energy balances).
    pub fn spring_energy(&self, q: &[f64]) -> Result<f64> {
        check_len("q", q.len(), self.nv)?;
        Ok(self
            .terms
            .iter()
            .map(|term| match term {
                ForceTerm::Spring {
                    coordinate,
                    stiffness,
                    rest,
                } => 0.5 * stiffness * (q[*coordinate] - rest).powi(2),
                _ => 0.0,
            })
            .sum())
    }
}
