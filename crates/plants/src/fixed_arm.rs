//! The fixed-base 3-DOF manipulator of Sec 3.1 (SPEC 2.3): a 2-DOF shoulder and a 1-DOF elbow
//! on a static base, L1 = 1, L2 = 0.8, L3 = 0.2, m1 = 10, m2 = 10, m3 = 5, m_e = 5, g = 9.81.
//!
//! The dissertation prints no geometry for this arm. The one chosen here is the arm of Sec 2.5.1
//! (see [`crate::ship_arms::ArmParams`]) on a fixed base, with a third rigid link:
//! - shoulder A at the origin: triad a is the world triad rotated q3 about the vertical w3
//!   (yaw), link 1's triad is a rotated q1 about a1 (pitch); link 1 runs L1 along its third axis
//!   to the elbow B;
//! - elbow B: link 2's triad is link 1's rotated q2 about its first axis (pitch); link 2 runs L2
//!   along its third axis to the wrist W;
//! - link 3 is a wrist/tool link of length L3 and mass m3 rigidly continuing link 2 from W, with
//!   the payload point mass m_e at its end E;
//! - every link is a homogeneous solid cylinder of radius length / 5; gravity along −w3.
//!
//! At q = 0 the arm stands straight up. Coordinates in plant order q = `[q1, q2, q3]` (as in
//! Sec 2.5.1: shoulder pitch, elbow, shoulder yaw); state `[q | q̇]`; inputs: the three joint
//! torques (N m); measurement: a position channel per joint.

use lacs_multibody::{BodyInertia, Model, ModelBuilder, Se3, WORLD};
use nalgebra::Vector3;

use crate::error::{PlantError, non_negative, positive};
use crate::inspect::{Energy, Inspection};
use crate::mount::{ArmMount, TreeCore, fixed_base};

/// Parameters of [`FixedArm`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedArmParams {
    /// Link 1 (shoulder to elbow) length L1 (m).
    pub l1: f64,
    /// Link 2 (elbow to wrist) length L2 (m).
    pub l2: f64,
    /// Link 3 (wrist/tool) length L3 (m).
    pub l3: f64,
    /// Link 1 mass m1 (kg).
    pub m1: f64,
    /// Link 2 mass m2 (kg).
    pub m2: f64,
    /// Link 3 mass m3 (kg).
    pub m3: f64,
    /// Payload mass m_e (kg).
    pub m_e: f64,
    /// Gravity g (m/s², along −w3).
    pub g: f64,
    /// Link radii r1, r2, r3 (m): each link is a homogeneous solid cylinder (length / 5).
    pub radii: [f64; 3],
}

impl FixedArmParams {
    /// The parameters of Sec 3.1.
    pub fn sec_3_1() -> Self {
        let (l1, l2, l3) = (1.0, 0.8, 0.2);
        Self {
            l1,
            l2,
            l3,
            m1: 10.0,
            m2: 10.0,
            m3: 5.0,
            m_e: 5.0,
            g: 9.81,
            radii: [l1 / 5.0, l2 / 5.0, l3 / 5.0],
        }
    }

    fn validate(&self) -> Result<(), PlantError> {
        positive("l1", self.l1)?;
        positive("l2", self.l2)?;
        positive("l3", self.l3)?;
        for (n, v) in [
            ("m1", self.m1),
            ("m2", self.m2),
            ("m3", self.m3),
            ("m_e", self.m_e),
            ("g", self.g),
            ("r1", self.radii[0]),
            ("r2", self.radii[1]),
            ("r3", self.radii[2]),
        ] {
            non_negative(n, v)?;
        }
        Ok(())
    }
}

impl Default for FixedArmParams {
    fn default() -> Self {
        Self::sec_3_1()
    }
}

/// The fixed-base model of the arm (tree order [q3, q1, q2]; bodies `q3`, `q1` = link 1 and
/// `q2` = link 2 carrying link 3 and the payload).
pub fn fixed_arm_model(p: &FixedArmParams) -> Result<Model, PlantError> {
    p.validate()?;
    let mut b = ModelBuilder::new().gravity(Vector3::new(0.0, 0.0, -p.g));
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
        BodyInertia::solid_cylinder_z(p.m1, p.radii[0], p.l1),
    )?;
    // Link 3 and the payload are rigidly fixed to link 2: merged into its body (one tree body).
    let link3 = BodyInertia::solid_cylinder_z(p.m3, p.radii[2], p.l3);
    let link3 = BodyInertia::new(
        link3.mass,
        link3.com + Vector3::new(0.0, 0.0, p.l2),
        link3.inertia,
    );
    let tip = BodyInertia::point_mass(p.m_e, Vector3::new(0.0, 0.0, p.l2 + p.l3));
    b.add_revolute(
        "q2",
        link1,
        Se3::translation(Vector3::new(0.0, 0.0, p.l1)),
        Vector3::x(),
        BodyInertia::solid_cylinder_z(p.m2, p.radii[1], p.l2)
            .combined(&link3)
            .combined(&tip),
    )?;
    Ok(b.build())
}

/// The fixed-base arm of Sec 3.1 (plant name `fixed-arm`); see the module docs.
#[derive(Debug, Clone)]
pub struct FixedArm {
    core: TreeCore,
    params: FixedArmParams,
}

impl FixedArm {
    /// The plant with the parameters of Sec 3.1.
    pub fn paper() -> Self {
        Self::new(FixedArmParams::sec_3_1())
            .expect("the Sec 3.1 parameters are valid by construction")
    }

    /// The plant with user parameters.
    pub fn new(params: FixedArmParams) -> Result<Self, PlantError> {
        let model = fixed_arm_model(&params)?;
        let mount = ArmMount {
            model: &model,
            order: ["q1", "q2", "q3"].map(String::from).to_vec(),
            prefix: String::new(),
            d_a: 0.0,
        };
        let core = fixed_base("fixed-arm".to_owned(), &mount, params.g)?;
        Ok(Self { core, params })
    }

    /// The parameters the plant was built with.
    pub fn params(&self) -> &FixedArmParams {
        &self.params
    }

    /// Coordinate names in plant order: `q1, q2, q3`.
    pub fn coordinates(&self) -> &[String] {
        self.core.coordinates()
    }

    /// The underlying multibody model (tree order q3, q1, q2).
    pub fn model(&self) -> &Model {
        self.core.model()
    }

    /// The state at rest at joint angles `q` (Sec 3.1 starts from rest at q = 0).
    pub fn initial_state(&self, q: [f64; 3]) -> Vec<f64> {
        let mut x = vec![0.0; 6];
        x[..3].copy_from_slice(&q);
        x
    }

    /// M(q), h(q, q̇) = C(q, q̇) q̇ + G(q) and the energies, in plant order.
    pub fn inspect(&self, q: &[f64], qd: &[f64]) -> Result<Inspection, PlantError> {
        self.core.inspect(q, qd)
    }

    /// Kinetic and gravitational energy at state x.
    pub fn energy(&self, x: &[f64]) -> Result<Energy, PlantError> {
        self.core.energy(x)
    }
}

crate::mount::plant_via_core!(FixedArm);
