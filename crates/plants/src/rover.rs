//! The mobile manipulator with a suspended platform on rough terrain (Sec 2.6, Fig 2.8,
//! SPEC 2.2), with the no-side-slip constraint reduced to independent velocities
//! (2.98)–(2.100).
//!
//! # Layout
//!
//! Coordinates, in plant order (that of (2.96)–(2.97), q = [q_r | q_v]):
//! q = `[q1, q2, phi_p, phi_h, x_v, y_v]` — the arm joints q1 (about a2) and q2 (about link 1's
//! second axis), the platform pitch φ_p about b2 (unactuated, on the suspension), the heading
//! φ_h about w3, and the position x_v, y_v of the platform's centre of mass B along w1, w2.
//!
//! State (11, "six position coordinates and five velocity coordinates", Sec 2.6.1):
//! x = `[q | w]` with w = `[q1_dot, q2_dot, phi_p_dot, s, phi_h_dot]`, s the speed along b1.
//! The coordinate rates are q̇ = S(q) w (2.98): ẋ_v = s cos φ_h, ẏ_v = s sin φ_h, the others
//! passed through, so the constraint A(φ_h) q̇_v = −sin φ_h ẋ_v + cos φ_h ẏ_v = 0 holds
//! identically. The accelerations solve Sᵀ M S ẇ = Sᵀ(τ − h − M Ṡ w) ((2.100), with the Ṡ w
//! term that the printed (2.100) drops).
//!
//! Inputs (4): u = `[u1, u2, u_h, u_s]` — the joint torques u1, u2 (N m), the yaw torque u_h
//! (N m, the generalised force conjugate to φ̇_h) and the drive force u_s (N, along b1,
//! conjugate to s). Together they are ū_v = Sᵀ B u_v of (2.100); for wheel torques use
//! [`RoverPlatform::wheel_inputs`]: u_s = (u_r + u_l)/r_w, u_h = b (u_r − u_l)/(2 r_w) (2.96).
//! Measurement: position channels for q1, q2, φ_h and a rate channel for s (r_s = s − s_d,
//! (2.102)).
//!
//! # Geometry
//!
//! b is w rotated φ_h about w3; the platform triad a is b rotated φ_p about b2 (right-handed);
//! joint A is at L_BA a1 from B; link 1's triad is a rotated q1 about a2 and link 1 runs L1 along
//! its third axis to D; link 2's triad is link 1's rotated q2 about its second axis, link 2 runs
//! L2 along its third axis to the payload E. Links are homogeneous solid cylinders of radius
//! length / 5 (as in Sec 2.5.1). B stays at a constant height (planar motion of the chassis).
//!
//! # Cross-check with the printed energies (2.94), (2.95)
//!
//! Checked in `tests/printed_energies.rs`: the arm block ½(J1 + J2 + L1² m̂4 + L2² m̂5 +
//! 2 L1 L2 m̂2 c2) q̇1², ½(J2 + L2² m̂5) q̇2², (J2 + L2² m̂5 + L1 L2 m̂2 c2) q̇1 q̇2 and
//! ½ m̂8 (ẋ_v² + ẏ_v²) agree. Disagreements: (i) (2.95) prints
//! g(c_p (L1 m̂1 c1 + L2 m̂2 c12) − 3 L_BA m_e s_p); the derivation gives
//! g(L1 m̂1 cos(q1 + φ_p) + L2 m̂2 cos(q1 + q2 + φ_p) − L_BA (m1 + m2 + m_e) sin φ_p): the
//! −s_p (L1 m̂1 s1 + L2 m̂2 s12) part is missing (the printed (2.94) does use c_{1p}, s_{1p}
//! there), and 3 m_e = 15 stands where m1 + m2 + m_e = 16; (ii) in the φ̇_p² coefficient of (2.94),
//! L_BA² m̂6 and 2 L_BA (L1 m̂7 s1 + L2 m2 s12) leave out the payload: the derivation gives
//! L_BA² (m1 + m2 + m_e) and 2 L_BA (L1 m̂1 s1 + L2 m̂2 s12), and likewise the φ̇_p q̇1 and
//! φ̇_p q̇2 couplings print L_BA (L1 m̂7 s1 + 0.5 L2 m2 s12) and 0.5 L2 L_BA m2 s12 where the
//! derivation gives L_BA (L1 m̂1 s1 + L2 m̂2 s12) and L_BA L2 m̂2 s12; (iii) the φ̇_h² coefficient is too
//! garbled (indices such as c_{122p2}) to compare entry by entry and is checked only through the
//! Lagrangian identities of the multibody crate.

use lacs_multibody::{BodyInertia, Model, ModelBuilder, Se3, TimeFunction, WORLD};
use nalgebra::Vector3;

use crate::error::{PlantError, finite, non_negative, positive};
use crate::inspect::{Energy, Inspection};
use crate::mount::{ArmMount, RoverCore, rover_base};

/// The suspended platform and chassis of Sec 2.6 (without the arm).
#[derive(Debug, Clone)]
pub struct RoverPlatform {
    /// Platform mass m_p (kg).
    pub mass: f64,
    /// Platform principal moments of inertia about a1, a2, a3 through B (kg m²).
    pub inertia: [f64; 3],
    /// Distance L_BA from the platform's centre of mass B to joint A along a1 (m).
    pub l_ba: f64,
    /// Suspension stiffness K_p (N m/rad).
    pub k_p: f64,
    /// Suspension damping C_p (N m s/rad).
    pub c_p: f64,
    /// Pitch disturbance D_uu(t) transmitted by the suspension (N m).
    pub pitch_disturbance: TimeFunction,
    /// Driving-wheel radius r_w (m), for [`RoverPlatform::wheel_inputs`].
    pub wheel_radius: f64,
    /// Platform width b between the driving wheels (m), for [`RoverPlatform::wheel_inputs`].
    pub width: f64,
}

impl RoverPlatform {
    /// The platform of Sec 2.6.2: m_p = 20, moments (0.75, 1.75, 2.5), L_BA = 0.1, K_p = 50,
    /// C_p = 1, D_uu(t) = 3 sin 5t + 3 sin 3t, r_w = 0.1, b = 0.5.
    pub fn sec_2_6() -> Self {
        Self {
            mass: 20.0,
            inertia: [0.75, 1.75, 2.5],
            l_ba: 0.1,
            k_p: 50.0,
            c_p: 1.0,
            pitch_disturbance: TimeFunction::sines(
                0.0,
                vec![
                    lacs_multibody::Sine {
                        amplitude: 3.0,
                        omega_rad_s: 5.0,
                        phase_rad: 0.0,
                    },
                    lacs_multibody::Sine {
                        amplitude: 3.0,
                        omega_rad_s: 3.0,
                        phase_rad: 0.0,
                    },
                ],
            ),
            wheel_radius: 0.1,
            width: 0.5,
        }
    }

    /// The same platform without suspension damping and without the pitch disturbance (the
    /// suspension spring kept): its motion conserves energy.
    pub fn passive(mut self) -> Self {
        self.c_p = 0.0;
        self.pitch_disturbance = TimeFunction::Constant(0.0);
        self
    }

    /// The inputs [u_h, u_s] (yaw torque, drive force along b1) produced by right and left wheel
    /// torques (2.96): u_h = b (u_r − u_l) / (2 r_w), u_s = (u_r + u_l) / r_w.
    pub fn wheel_inputs(&self, u_right: f64, u_left: f64) -> [f64; 2] {
        [
            self.width * (u_right - u_left) / (2.0 * self.wheel_radius),
            (u_right + u_left) / self.wheel_radius,
        ]
    }

    pub(crate) fn validate(&self) -> Result<(), PlantError> {
        non_negative("platform.mass", self.mass)?;
        for (i, v) in self.inertia.iter().enumerate() {
            non_negative(&format!("platform.inertia[{i}]"), *v)?;
        }
        finite("platform.l_ba", self.l_ba)?;
        non_negative("platform.k_p", self.k_p)?;
        non_negative("platform.c_p", self.c_p)?;
        positive("platform.wheel_radius", self.wheel_radius)?;
        positive("platform.width", self.width)
    }
}

/// The rover's 2-DOF arm (Sec 2.6.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoverArmParams {
    /// Link 1 length L1 (m).
    pub l1: f64,
    /// Link 2 length L2 (m).
    pub l2: f64,
    /// Link 1 mass m1 (kg).
    pub m1: f64,
    /// Link 2 mass m2 (kg).
    pub m2: f64,
    /// Payload mass m_e (kg).
    pub m_e: f64,
    /// Link 1 radius (m), a homogeneous solid cylinder (L1/5 in the paper's proportions).
    pub r1: f64,
    /// Link 2 radius (m) (L2/5).
    pub r2: f64,
}

impl RoverArmParams {
    /// L1 = 0.25, L2 = 0.2, m1 = 6, m2 = 5, m_e = 5 (Sec 2.6.2), links of radius L/5.
    pub fn sec_2_6() -> Self {
        let (l1, l2) = (0.25, 0.2);
        Self {
            l1,
            l2,
            m1: 6.0,
            m2: 5.0,
            m_e: 5.0,
            r1: l1 / 5.0,
            r2: l2 / 5.0,
        }
    }
}

/// Parameters of [`Rover`].
#[derive(Debug, Clone)]
pub struct RoverParams {
    /// The arm.
    pub arm: RoverArmParams,
    /// The platform and suspension.
    pub platform: RoverPlatform,
    /// Gravity g (m/s², along −w3).
    pub g: f64,
}

impl RoverParams {
    /// The parameters of Sec 2.6.2 (SPEC 2.2).
    pub fn sec_2_6() -> Self {
        Self {
            arm: RoverArmParams::sec_2_6(),
            platform: RoverPlatform::sec_2_6(),
            g: 9.81,
        }
    }
}

impl Default for RoverParams {
    fn default() -> Self {
        Self::sec_2_6()
    }
}

/// The fixed-base model of the rover's arm: q1 about y (a2), q2 about link 1's y at L1 along its
/// z; bodies `q1` (link 1) and `q2` (link 2 with the payload at L2).
pub fn rover_arm_model(arm: &RoverArmParams) -> Result<Model, PlantError> {
    positive("arm.l1", arm.l1)?;
    positive("arm.l2", arm.l2)?;
    non_negative("arm.m1", arm.m1)?;
    non_negative("arm.m2", arm.m2)?;
    non_negative("arm.r1", arm.r1)?;
    non_negative("arm.r2", arm.r2)?;
    non_negative("arm.m_e", arm.m_e)?;
    let mut b = ModelBuilder::new();
    let link1 = b.add_revolute(
        "q1",
        WORLD,
        Se3::identity(),
        Vector3::y(),
        BodyInertia::solid_cylinder_z(arm.m1, arm.r1, arm.l1),
    )?;
    b.add_revolute(
        "q2",
        link1,
        Se3::translation(Vector3::new(0.0, 0.0, arm.l1)),
        Vector3::y(),
        BodyInertia::solid_cylinder_z(arm.m2, arm.r2, arm.l2).combined(&BodyInertia::point_mass(
            arm.m_e,
            Vector3::new(0.0, 0.0, arm.l2),
        )),
    )?;
    Ok(b.build())
}

/// The mobile manipulator (plant name `rover`); see the module docs for the layout.
#[derive(Debug, Clone)]
pub struct Rover {
    core: RoverCore,
    params: RoverParams,
}

impl Rover {
    /// The plant with the parameters of Sec 2.6.2.
    pub fn paper() -> Self {
        Self::new(RoverParams::sec_2_6())
            .expect("the Sec 2.6.2 parameters are valid by construction")
    }

    /// The plant with user parameters.
    pub fn new(params: RoverParams) -> Result<Self, PlantError> {
        non_negative("g", params.g)?;
        let model = rover_arm_model(&params.arm)?;
        let mount = ArmMount {
            model: &model,
            order: ["q1", "q2"].map(String::from).to_vec(),
            prefix: String::new(),
            d_a: 0.0,
        };
        let core = rover_base("rover".to_owned(), &mount, &params.platform, params.g)?;
        Ok(Self { core, params })
    }

    /// The parameters the plant was built with.
    pub fn params(&self) -> &RoverParams {
        &self.params
    }

    /// Coordinate names in plant order: `q1, q2, phi_p, phi_h, x_v, y_v`.
    pub fn coordinates(&self) -> &[String] {
        self.core.coordinates()
    }

    /// The underlying multibody model (tree order x_v, y_v, φ_h, φ_p, q1, q2).
    pub fn model(&self) -> &Model {
        self.core.model()
    }

    /// The state at rest with the arm at `q_arm` = [q1, q2], the platform level, heading φ_h
    /// and at the origin.
    pub fn initial_state(&self, q_arm: [f64; 2], phi_h: f64) -> Vec<f64> {
        let mut x = vec![0.0; 11];
        x[..2].copy_from_slice(&q_arm);
        x[3] = phi_h;
        x
    }

    /// Coordinate rates q̇ = S(q) w (plant order) of a state x = [q | w] (2.98).
    pub fn coordinate_rates(&self, x: &[f64]) -> Result<Vec<f64>, PlantError> {
        self.core.coordinate_rates(x)
    }

    /// The unconstrained Lagrangian (2.97) at (q, q̇) — M(q), h = C q̇ + G (gravity only) and the
    /// energies — in plant coordinate order; `qd` holds the six coordinate rates.
    pub fn inspect(&self, q: &[f64], qd: &[f64]) -> Result<Inspection, PlantError> {
        self.core.inspect(q, qd)
    }

    /// Kinetic, gravitational and suspension-spring energy at state x = [q | w].
    pub fn energy(&self, x: &[f64]) -> Result<Energy, PlantError> {
        self.core.energy(x)
    }
}

crate::mount::plant_via_core!(Rover);
