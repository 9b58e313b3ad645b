//! N three-degree-of-freedom arms of different sizes on one ship (Sec 6.9, Table 6.1, Fig 6.2),
//! and the pieces every ship plant shares: the ship's parameters ([`ShipParams`]) and the arm of
//! SPEC 2.1 ([`ArmParams`], [`arm_model`]).
//!
//! Coordinates, in plant order: `[arm1_q1, arm1_q2, arm1_q3, …, armN_q3, phi_b, x_b, z_b]`;
//! state `[q | q̇]`; inputs: the 3N joint torques in coordinate order. Each arm is the arm of
//! [`crate::ship_arm`] with its own masses, lengths and mount offset d_A along b1.

use lacs_multibody::{BodyInertia, Model, ModelBuilder, Se3, TimeFunction, WORLD};
use nalgebra::Vector3;

use crate::error::{PlantError, check_len, finite, non_negative, positive};
use crate::inspect::{Energy, Inspection};
use crate::mount::{ArmMount, TreeCore, ship_base};

/// The ship and its interaction with the sea (Sec 2.5.1, Sec 6.9): a rigid hull moving in the
/// w1–w3 plane with roll φ_b about w2, surge x_b along w1 and heave z_b along w3, held by linear
/// springs and dampers about its floating equilibrium and driven by the sea forcing D_uu(t).
#[derive(Debug, Clone)]
pub struct ShipParams {
    /// Hull mass m_ship (kg).
    pub mass: f64,
    /// Hull moment of inertia about w2 through its centre of mass, J_ship (kg m²).
    pub roll_inertia: f64,
    /// Roll stiffness K_φ (N m/rad).
    pub k_phi: f64,
    /// Surge stiffness K_x (N/m).
    pub k_x: f64,
    /// Heave stiffness K_z (N/m).
    pub k_z: f64,
    /// Roll damping C_φ (N m s/rad).
    pub c_phi: f64,
    /// Surge damping C_x (N s/m).
    pub c_x: f64,
    /// Heave damping C_z (N s/m).
    pub c_z: f64,
    /// Sea forcing D_uu(t) on [φ_b, x_b, z_b] (N m, N, N), (2.93).
    pub sea: [TimeFunction; 3],
    /// Whether a constant buoyancy equal to the total weight (hull and arms) acts on z_b, so
    /// that z_b = 0 is the floating equilibrium (SPEC 2.1). Without it the ship first sinks by
    /// m g / K_z.
    pub buoyancy: bool,
}

impl ShipParams {
    /// The ship of Sec 2.5.1: m_ship = 1e5, J_ship = 1.25e5, K_φ = 1e7, K_x = K_z = 3e5,
    /// C_φ = 1e8, C_x = C_z = 2e5, D_uu(t) = [3e7 sin 0.5t, 3e5 sin 0.5t, −3e5 cos 0.5t] (2.93).
    pub fn sec_2_5() -> Self {
        Self {
            mass: 1e5,
            roll_inertia: 1.25e5,
            k_phi: 1e7,
            k_x: 3e5,
            k_z: 3e5,
            c_phi: 1e8,
            c_x: 2e5,
            c_z: 2e5,
            sea: [
                TimeFunction::sine(3e7, 0.5, 0.0),
                TimeFunction::sine(3e5, 0.5, 0.0),
                TimeFunction::cosine(-3e5, 0.5),
            ],
            buoyancy: true,
        }
    }

    /// The ship of Sec 6.9: m_ship = 0.9e5, I_ship = 1.2e5, K_φ = 1e7, C_φ = 1e8, K_x = 3.2e5,
    /// C_x = 1.8e5, K_z = 2.8e5, C_z = 2.2e5,
    /// D_pp(t) = [2.5e7 sin 0.5t, 3e5 sin 0.5t, −3e5 cos 0.5t].
    pub fn sec_6_9() -> Self {
        Self {
            mass: 0.9e5,
            roll_inertia: 1.2e5,
            k_phi: 1e7,
            k_x: 3.2e5,
            k_z: 2.8e5,
            c_phi: 1e8,
            c_x: 1.8e5,
            c_z: 2.2e5,
            sea: [
                TimeFunction::sine(2.5e7, 0.5, 0.0),
                TimeFunction::sine(3e5, 0.5, 0.0),
                TimeFunction::cosine(-3e5, 0.5),
            ],
            buoyancy: true,
        }
    }

    /// The same ship without damping and without sea forcing (springs and buoyancy kept): its
    /// motion conserves energy.
    pub fn passive(mut self) -> Self {
        self.c_phi = 0.0;
        self.c_x = 0.0;
        self.c_z = 0.0;
        self.sea = [
            TimeFunction::Constant(0.0),
            TimeFunction::Constant(0.0),
            TimeFunction::Constant(0.0),
        ];
        self
    }

    pub(crate) fn validate(&self) -> Result<(), PlantError> {
        positive("ship.mass", self.mass)?;
        positive("ship.roll_inertia", self.roll_inertia)?;
        for (name, v) in [
            ("ship.k_phi", self.k_phi),
            ("ship.k_x", self.k_x),
            ("ship.k_z", self.k_z),
            ("ship.c_phi", self.c_phi),
            ("ship.c_x", self.c_x),
            ("ship.c_z", self.c_z),
        ] {
            non_negative(name, v)?;
        }
        Ok(())
    }
}

/// One 3-DOF pick-and-place arm of Sec 2.5.1 / Table 6.1.
///
/// Geometry (Fig 2.2): at joint A (at d_A b1 from the ship's centre of mass) triad a is b rotated
/// q3 about b3; link 1's triad is a rotated q1 about a1; link 1 runs L1 along its third axis to
/// the elbow B; link 2's triad is link 1's rotated q2 about its first axis; link 2 runs L2 along
/// its third axis to the payload point mass m_e at E. Links are homogeneous solid cylinders of
/// radius length / 5.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmParams {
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
    /// Offset d_A of joint A from the ship's centre of mass along b1 (m; may be negative).
    pub d_a: f64,
    /// Link 1 radius (m): the link is a homogeneous solid cylinder (the paper's L1/5).
    pub r1: f64,
    /// Link 2 radius (m) (the paper's L2/5).
    pub r2: f64,
}

impl ArmParams {
    /// The arm of Sec 2.5.1: L1 = 0.25, L2 = 0.2, m1 = 6, m2 = 4, m_e = 5, d_A = 3, links of
    /// radius L/5.
    pub fn sec_2_5() -> Self {
        Self::with_slender_links(0.25, 0.2, 6.0, 4.0, 5.0, 3.0)
    }

    /// An arm whose links have the paper's proportions, radius = length / 5.
    pub fn with_slender_links(l1: f64, l2: f64, m1: f64, m2: f64, m_e: f64, d_a: f64) -> Self {
        Self {
            l1,
            l2,
            m1,
            m2,
            m_e,
            d_a,
            r1: l1 / 5.0,
            r2: l2 / 5.0,
        }
    }

    /// Total mass m1 + m2 + m_e (kg).
    pub fn mass(&self) -> f64 {
        self.m1 + self.m2 + self.m_e
    }

    fn validate(&self, prefix: &str) -> Result<(), PlantError> {
        positive(&format!("{prefix}l1"), self.l1)?;
        positive(&format!("{prefix}l2"), self.l2)?;
        non_negative(&format!("{prefix}r1"), self.r1)?;
        non_negative(&format!("{prefix}r2"), self.r2)?;
        non_negative(&format!("{prefix}m1"), self.m1)?;
        non_negative(&format!("{prefix}m2"), self.m2)?;
        non_negative(&format!("{prefix}m_e"), self.m_e)?;
        finite(&format!("{prefix}d_a"), self.d_a)
    }
}

/// The fixed-base model of one [`ArmParams`] arm, its root at the origin with triad b = world:
/// coordinates in tree order [q3, q1, q2] (bodies `q3`, `q1` = link 1, `q2` = link 2 with the
/// payload); gravity is set
/// by whatever it is mounted on. The plants expose the coordinates as [q1, q2, q3].
pub fn arm_model(arm: &ArmParams) -> Result<Model, PlantError> {
    arm.validate("")?;
    let mut b = ModelBuilder::new();
    let a = b.add_revolute(
        "q3",
        WORLD,
        Se3::identity(),
        Vector3::z(),
        BodyInertia::zero(),
    )?;
    let link1 = b.add_revolute(
        "q1",
        a,
        Se3::identity(),
        Vector3::x(),
        BodyInertia::solid_cylinder_z(arm.m1, arm.r1, arm.l1),
    )?;
    // The payload is merged into link 2's body (one body fewer in every tree pass).
    b.add_revolute(
        "q2",
        link1,
        Se3::translation(Vector3::new(0.0, 0.0, arm.l1)),
        Vector3::x(),
        BodyInertia::solid_cylinder_z(arm.m2, arm.r2, arm.l2).combined(&BodyInertia::point_mass(
            arm.m_e,
            Vector3::new(0.0, 0.0, arm.l2),
        )),
    )?;
    Ok(b.build())
}

/// The plant order of an [`arm_model`]'s coordinates.
pub(crate) fn arm_order() -> Vec<String> {
    ["q1", "q2", "q3"].map(String::from).to_vec()
}

/// Parameters of [`ShipArms`]: the arms (joint A of arm i at d_A,i b1), their initial joint
/// angles, the ship and gravity.
#[derive(Debug, Clone)]
pub struct ShipArmsParams {
    /// The arms, in plant order.
    pub arms: Vec<ArmParams>,
    /// Initial joint angles [q1, q2, q3] of each arm (rad), used by [`ShipArms::initial_state`].
    pub q0: Vec<[f64; 3]>,
    /// The ship.
    pub ship: ShipParams,
    /// Gravity g (m/s², along −w3).
    pub g: f64,
}

impl ShipArmsParams {
    /// Table 6.1 with the ship of Sec 6.9: per arm (m1, m2, m_e), (L1, L2), q0, d_A =
    /// (11, 6, 5.5), (0.60, 0.50), [2, −0.2, −2], −3; (12, 8, 5), (0.55, 0.55), [−2, −0.7, 2], 5;
    /// (9, 7.5, 6), (0.65, 0.40), [0.4, 2, −0.6], 6; (10, 7, 6.5), (0.50, 0.45), [−1, −2, 0.9], −4.
    pub fn table_6_1() -> Self {
        let arm =
            |m1, m2, m_e, l1, l2, d_a| ArmParams::with_slender_links(l1, l2, m1, m2, m_e, d_a);
        Self {
            arms: vec![
                arm(11.0, 6.0, 5.5, 0.60, 0.50, -3.0),
                arm(12.0, 8.0, 5.0, 0.55, 0.55, 5.0),
                arm(9.0, 7.5, 6.0, 0.65, 0.40, 6.0),
                arm(10.0, 7.0, 6.5, 0.50, 0.45, -4.0),
            ],
            q0: vec![
                [2.0, -0.2, -2.0],
                [-2.0, -0.7, 2.0],
                [0.4, 2.0, -0.6],
                [-1.0, -2.0, 0.9],
            ],
            ship: ShipParams::sec_6_9(),
            g: 9.81,
        }
    }
}

/// N arms on one ship (Sec 6.9). State `[q | q̇]` with
/// q = `[arm1_q1, arm1_q2, arm1_q3, …, armN_q3, phi_b, x_b, z_b]`; inputs: the 3N joint
/// torques (N m) in that order; measurement: one position channel per joint.
#[derive(Debug, Clone)]
pub struct ShipArms {
    core: TreeCore,
    params: ShipArmsParams,
}

impl ShipArms {
    /// The four arms of Table 6.1 on the Sec 6.9 ship (plant name `ship-4arms`).
    pub fn table_6_1() -> Self {
        Self::new(ShipArmsParams::table_6_1())
            .expect("the Table 6.1 parameters are valid by construction")
    }

    /// Any number (≥ 1) of arms on a ship; named `ship-{N}arms`.
    pub fn new(params: ShipArmsParams) -> Result<Self, PlantError> {
        if params.arms.is_empty() {
            return Err(PlantError::Dimension {
                what: "arms",
                expected: 1,
                got: 0,
            });
        }
        check_len("q0 (one per arm)", params.q0.len(), params.arms.len())?;
        non_negative("g", params.g)?;
        let models = params
            .arms
            .iter()
            .enumerate()
            .map(|(i, a)| {
                a.validate(&format!("arms[{i}]."))?;
                arm_model(a)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mounts: Vec<ArmMount<'_>> = models
            .iter()
            .zip(&params.arms)
            .enumerate()
            .map(|(i, (m, a))| ArmMount {
                model: m,
                order: arm_order(),
                prefix: format!("arm{}_", i + 1),
                d_a: a.d_a,
            })
            .collect();
        let name = format!("ship-{}arms", params.arms.len());
        let core = ship_base(name, &mounts, &params.ship, params.g)?;
        Ok(Self { core, params })
    }

    /// The parameters the plant was built with.
    pub fn params(&self) -> &ShipArmsParams {
        &self.params
    }

    /// Number of arms N.
    pub fn num_arms(&self) -> usize {
        self.params.arms.len()
    }

    /// Coordinate names in plant order (`arm1_q1`, …, `phi_b`, `x_b`, `z_b`).
    pub fn coordinates(&self) -> &[String] {
        self.core.coordinates()
    }

    /// The underlying multibody model (tree order: x_b, z_b, φ_b, then each arm's q3, q1, q2).
    pub fn model(&self) -> &Model {
        self.core.model()
    }

    /// The state with every arm at its q0, the ship at its floating equilibrium, all at rest.
    pub fn initial_state(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.core.state_dim()];
        for (i, q) in self.params.q0.iter().enumerate() {
            x[3 * i..3 * i + 3].copy_from_slice(q);
        }
        x
    }

    /// M(q), h(q, q̇) = C(q, q̇) q̇ + G(q) (gravity only) and the energies, in plant order.
    pub fn inspect(&self, q: &[f64], qd: &[f64]) -> Result<Inspection, PlantError> {
        self.core.inspect(q, qd)
    }

    /// Kinetic, gravitational and platform (springs, buoyancy) energy at state x.
    pub fn energy(&self, x: &[f64]) -> Result<Energy, PlantError> {
        self.core.energy(x)
    }
}

crate::mount::plant_via_core!(ShipArms);
