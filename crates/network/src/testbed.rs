//! A light stand-in for N arms on one moving platform, for tests and for benchmarks at many
//! arms: each arm's joints are decoupled second-order systems with their own inertia, damping
//! and gravity-like load, driven by a common prescribed platform motion (heave acceleration and
//! roll) that the controllers do not know. Its cost is linear in the number of arms, unlike the
//! multibody ship model (`lacs_plants::ship_arms::ShipArms`), whose coupled mass matrix makes
//! each right-hand side superlinear in N.
//!
//! Joint k of arm i: `I_ik q̈ = u − c_ik q̇ − g_ik (1 + z̈_p(t)/9.81) sin(q + φ_p(t))`, with
//! `z̈_p(t) = −A_z ω_p² sin(ω_p t)` and `φ_p(t) = A_φ sin(ω_p t)`. With zero loads and unit
//! inertia it is a bank of double integrators.

use lacs_plants::{Channel, Measurement, Plant};

use crate::error::NetworkError;

/// One arm of the [`ArmsOnPlatform`] bank: per joint inertia, damping and load.
#[derive(Debug, Clone, PartialEq)]
pub struct SimpleArm {
    /// Joint inertias I_k (kg m², > 0).
    pub inertia: Vec<f64>,
    /// Viscous damping c_k (N m s/rad, ≥ 0).
    pub damping: Vec<f64>,
    /// Gravity-like load amplitude g_k (N m).
    pub load: Vec<f64>,
}

impl SimpleArm {
    /// A unit double integrator per joint (I = 1, no damping, no load).
    pub fn double_integrator(joints: usize) -> Self {
        Self {
            inertia: vec![1.0; joints],
            damping: vec![0.0; joints],
            load: vec![0.0; joints],
        }
    }

    /// A surrogate of a Table 6.1 arm from its masses (m1, m2, m_e) and lengths (L1, L2):
    /// point-mass inertias about each joint and the matching gravity loads (shoulder rotation
    /// q3 carries no gravity load).
    pub fn from_table_6_1(m: [f64; 3], l: [f64; 2]) -> Self {
        let [m1, m2, me] = m;
        let [l1, l2] = l;
        let g = 9.81;
        let i1 = m1 * l1 * l1 / 3.0 + (m2 + me) * l1 * l1 + m2 * l2 * l2 / 3.0 + me * l2 * l2;
        let i2 = m2 * l2 * l2 / 3.0 + me * l2 * l2;
        let i3 = 0.5 * (m1 + m2 + me) * (l1 + l2).powi(2) / 4.0;
        Self {
            inertia: vec![i1, i2, i3],
            damping: vec![0.5, 0.3, 0.5],
            load: vec![(m1 / 2.0 + m2 + me) * g * l1, (m2 / 2.0 + me) * g * l2, 0.0],
        }
    }
}

/// The prescribed platform motion felt by every arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatformMotion {
    /// Heave amplitude A_z (m).
    pub heave_m: f64,
    /// Roll amplitude A_φ (rad).
    pub roll_rad: f64,
    /// Angular frequency ω_p (rad/s).
    pub freq_rad_s: f64,
}

impl PlatformMotion {
    /// About the Sec 6.9 ship: 2 m peak-to-peak heave, 63° peak-to-peak roll, at 0.5 rad/s.
    pub fn ship_like() -> Self {
        Self {
            heave_m: 1.0,
            roll_rad: 0.55,
            freq_rad_s: 0.5,
        }
    }

    /// A platform at rest.
    pub fn still() -> Self {
        Self {
            heave_m: 0.0,
            roll_rad: 0.0,
            freq_rad_s: 0.0,
        }
    }
}

/// N decoupled arms on a prescribed moving platform. State `[q_1 … q_N | q̇_1 … q̇_N]` (arm i's
/// joints contiguous), inputs the joint torques in the same order, one position channel per
/// joint — the same layout as the multibody ship model's arm part.
#[derive(Debug, Clone)]
pub struct ArmsOnPlatform {
    name: String,
    arms: Vec<SimpleArm>,
    platform: PlatformMotion,
    /// Flattened per-joint parameters: (1/I, c, g).
    params: Vec<(f64, f64, f64)>,
    joints: usize,
}

impl ArmsOnPlatform {
    /// A bank of arms with the same number of joints each.
    ///
    /// # Errors
    /// [`NetworkError::Dimension`] for no arms, arms of different sizes or parameter vectors of
    /// the wrong length; [`NetworkError::Numerics`] for a non-positive inertia or negative
    /// damping.
    pub fn new(arms: Vec<SimpleArm>, platform: PlatformMotion) -> Result<Self, NetworkError> {
        let joints = arms.first().map_or(0, |a| a.inertia.len());
        if arms.is_empty() || joints == 0 {
            return Err(NetworkError::Dimension(
                "need at least one arm with joints".into(),
            ));
        }
        let mut params = Vec::with_capacity(arms.len() * joints);
        for (i, a) in arms.iter().enumerate() {
            if a.inertia.len() != joints || a.damping.len() != joints || a.load.len() != joints {
                return Err(NetworkError::Dimension(format!(
                    "arm {} needs {joints} inertias, dampings and loads",
                    i + 1
                )));
            }
            for k in 0..joints {
                let (inertia, c, g) = (a.inertia[k], a.damping[k], a.load[k]);
                if !(inertia > 0.0 && inertia.is_finite() && c >= 0.0 && g.is_finite()) {
                    return Err(NetworkError::Numerics(format!(
                        "arm {} joint {}: need inertia > 0, damping ≥ 0, finite load",
                        i + 1,
                        k + 1
                    )));
                }
                params.push((1.0 / inertia, c, g));
            }
        }
        Ok(Self {
            name: format!("test-{}arms", arms.len()),
            arms,
            platform,
            params,
            joints,
        })
    }

    /// The Table 6.1 surrogate: four arms with the table's masses and lengths on a ship-like
    /// platform.
    pub fn table_6_1() -> Self {
        let arms = vec![
            SimpleArm::from_table_6_1([11.0, 6.0, 5.5], [0.60, 0.50]),
            SimpleArm::from_table_6_1([12.0, 8.0, 5.0], [0.55, 0.55]),
            SimpleArm::from_table_6_1([9.0, 7.5, 6.0], [0.65, 0.40]),
            SimpleArm::from_table_6_1([10.0, 7.0, 6.5], [0.50, 0.45]),
        ];
        Self::new(arms, PlatformMotion::ship_like()).expect("valid by construction")
    }

    /// Number of arms.
    pub fn arms(&self) -> usize {
        self.arms.len()
    }

    /// Joints per arm.
    pub fn joints(&self) -> usize {
        self.joints
    }
}

impl Plant for ArmsOnPlatform {
    fn name(&self) -> &str {
        &self.name
    }

    fn state_dim(&self) -> usize {
        2 * self.params.len()
    }

    fn input_dim(&self) -> usize {
        self.params.len()
    }

    fn state_names(&self) -> Vec<String> {
        let mut names = Vec::with_capacity(self.state_dim());
        for suffix in ["rad", "rad_s"] {
            for i in 0..self.arms.len() {
                for k in 0..self.joints {
                    names.push(format!("arm{}_q{}_{suffix}", i + 1, k + 1));
                }
            }
        }
        names
    }

    fn measurement(&self) -> Measurement {
        let n = self.params.len();
        Measurement::Lagrangian {
            channels: (0..n)
                .map(|k| Channel::Position { q: k, qd: n + k })
                .collect(),
        }
    }

    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let n = self.params.len();
        let p = &self.platform;
        let (s, w) = ((p.freq_rad_s * t).sin(), p.freq_rad_s);
        let heave_acc = -p.heave_m * w * w * s;
        let roll = p.roll_rad * s;
        let scale = 1.0 + heave_acc / 9.81;
        for (k, &(inv_i, c, g)) in self.params.iter().enumerate() {
            let (q, v) = (x[k], x[n + k]);
            dx[k] = v;
            dx[n + k] = inv_i * (u[k] - c * v - g * scale * (q + roll).sin());
        }
    }
}
