//! The ship-mounted 3-DOF manipulator of Sec 2.5.1 (Fig 2.2, SPEC 2.1).
//!
//! Coordinates, in plant order: q = `[q1, q2, q3, phi_b, x_b, z_b]` — the actuated joint angles
//! q_a = [q1, q2, q3] (rad) and the unactuated ship roll φ_b (rad, about w2) and displacements
//! x_b, z_b (m, along w1, w3) of its centre of mass. State `[q | q̇]` (12); inputs: the joint
//! torques u = [u1, u2, u3] (N m) of (2.92) with D_aa = 0; measurement: a position channel per
//! joint. The sea acts through −K q_u − C q̇_u + D_uu(t) (2.92)–(2.93) with the springs about the
//! floating equilibrium (a constant buoyancy carries the total weight, see [`ShipParams`]).
//!
//! The dynamics are derived from the kinematic description of Sec 2.5.1 by the multibody
//! crate (the arm geometry is documented on [`ArmParams`]); the roll is a right-handed rotation
//! about w2 (the text's "about w3" is a typo: (2.91) has the arm's weight moment
//! −g d_A (m1 + m2 + m_e) sin φ_b, which needs b1 to tilt out of the horizontal plane).
//!
//! # Cross-check with the printed energies (2.90), (2.91)
//!
//! With m̂1 = 0.5 m1 + m2 + m_e, m̂2 = 0.5 m2 + m_e, m̂4 = 0.25 m1 + m2 + m_e,
//! m̂5 = 0.25 m2 + m_e, J_i = m_i (3 r_i² + L_i²)/12 (transverse) and J_ip = m_i r_i²/2 (polar),
//! the model here reproduces, term by term (checked in `tests/printed_energies.rs`):
//! - the arm block: ½(J1 + J2 + L1² m̂4 + L2² m̂5 + 2 L1 L2 m̂2 c2) q̇1², ½(J2 + L2² m̂5) q̇2²,
//!   (J2 + L2² m̂5 + L1 L2 m̂2 c2) q̇1 q̇2;
//! - the q̇3² term in the J's: ¼(J1 + J1p − (J1 − J1p) cos 2q1 + …);
//! - ½ m̂3 (ẋ_b² + ż_b²) with m̂3 = m1 + m2 + m_e + m_ship;
//! - the ẋ_b φ̇_b and ż_b φ̇_b couplings **with d_A (m1 + m2 + m_e) in place of the printed
//!   d_A m̂3**;
//! - the potential's g (L1 m̂1 c1 c_b + L2 m̂2 c12 c_b − d_A (m1 + m2 + m_e) s_b + m̂3 z_b) and
//!   ½ K q_u², **plus the terms −g (L1 m̂1 s1 + L2 m̂2 s12) s3 s_b missing from (2.91)** (the
//!   height of a point on link 1 is ℓ (c1 c_b − s1 s3 s_b); the printed (2.90) does carry the
//!   matching s1 s3 products in its ẋ_b φ̇_b and ż_b φ̇_b terms).
//!
//! Where they disagree: (i) (2.90) uses d_A m̂3 — the hull mass included — in the ẋ_b φ̇_b,
//! ż_b φ̇_b and ½ d_A² m̂3 φ̇_b² terms, as if the hull's centre of mass sat at A; the hull's
//! centre of mass is the roll centre C_ship (r^{C_ship A} = d_A b1), so only the arm's mass
//! enters (the printed form would add m_ship d_A² = 9e5 kg m² to J_ship = 1.25e5); (ii) (2.91)
//! omits the s3 s_b terms above; (iii) the q̇3² coefficient prints (J2 + J2p − L2² m̂5) c_{1₂2₂}
//! where the derivation gives −(J2 − J2p + L2² m̂5) cos(2q1 + 2q2), and its last term
//! −2 L1 L2 m̂2 c²_{1₂2₂} should be −2 L1 L2 m̂2 cos(2q1 + q2); the remaining φ̇_b² and q̇3
//! cross terms are too garbled to compare entry by entry and are checked only through the
//! Lagrangian identities (M = ∂²T/∂q̇², G = ∂U/∂q) of the multibody crate.
//!
//! # Ship motion (Fig 2.3)
//!
//! With the arm uncontrolled (u = 0) or held, the ship's motion over the 20 s run from rest at
//! equilibrium is: roll 76.3° peak-to-peak including the start-up (the paper's ≈ 76°), tending
//! to 67.4° once the 10 s roll transient (time constant C_φ / K_φ) has died out, and 2.06 m
//! (surge) and 2.05 m (heave) peak-to-peak (the paper's ≈ 2 m) — see `tests/ship_motion.rs`.
//! The "≈ 63°" of Sec 6.9 is the 20 s value of the Sec 6.9 ship (D = 2.5e7; 63.5° here), not the
//! steady roll of this one.

use lacs_multibody::Model;

use crate::error::{PlantError, non_negative};
use crate::generated::ship_arm as generated;
use crate::inspect::{Energy, Inspection};
use crate::mount::{ArmMount, GeneratedDynamics, TreeCore, ship_base};
pub use crate::ship_arms::{ArmParams, ShipParams};
use crate::ship_arms::{arm_model, arm_order};

/// The initial joint angles of the sinusoid runs of Sec 2.5.2, q0 = (0.5, 0.5, 0.5) rad.
pub const SINUSOID_Q0: [f64; 3] = [0.5, 0.5, 0.5];

/// Parameters of [`ShipArm`].
#[derive(Debug, Clone)]
pub struct ShipArmParams {
    /// The arm (lengths, masses, mount offset d_A).
    pub arm: ArmParams,
    /// The ship and the sea.
    pub ship: ShipParams,
    /// Gravity g (m/s², along −w3).
    pub g: f64,
}

impl ShipArmParams {
    /// The parameters of Sec 2.5.1 (SPEC 2.1).
    pub fn sec_2_5() -> Self {
        Self {
            arm: ArmParams::sec_2_5(),
            ship: ShipParams::sec_2_5(),
            g: 9.81,
        }
    }
}

impl Default for ShipArmParams {
    fn default() -> Self {
        Self::sec_2_5()
    }
}

/// The ship-mounted manipulator (plant name `ship-arm`); see the module docs for the layout.
#[derive(Debug, Clone)]
pub struct ShipArm {
    core: TreeCore,
    params: ShipArmParams,
}

impl ShipArm {
    /// The plant with the paper's parameters (Sec 2.5.1).
    pub fn paper() -> Self {
        Self::new(ShipArmParams::sec_2_5())
            .expect("the Sec 2.5.1 parameters are valid by construction")
    }

    /// The plant with user parameters.
    pub fn new(params: ShipArmParams) -> Result<Self, PlantError> {
        non_negative("g", params.g)?;
        let model = arm_model(&params.arm)?;
        let mount = ArmMount {
            model: &model,
            order: arm_order(),
            prefix: String::new(),
            d_a: params.arm.d_a,
        };
        let mut core = ship_base("ship-arm".to_owned(), &[mount], &params.ship, params.g)?;
        core.set_generated(GeneratedDynamics {
            hoisted: generated::hoisted(&generated_parameters(&params)).to_vec(),
            accelerations: |c, t, q, qd, f| {
                let (mut m, mut h) = ([0.0; 21], [0.0; generated::N]);
                generated::mass_bias(
                    c.try_into()
                        .expect("the hoisted values of the generated code"),
                    t,
                    q.try_into().expect("six coordinates"),
                    qd.try_into().expect("six rates"),
                    &mut m,
                    &mut h,
                );
                let f: &mut [f64; generated::N] = f.try_into().expect("six forces");
                for (fi, hi) in f.iter_mut().zip(h) {
                    *fi -= hi;
                }
                generated::solve(&m, f)
            },
        });
        Ok(Self { core, params })
    }

    /// The right-hand side by the multibody algorithms (CRBA, RNEA and a sparse Lᵀ L solve)
    /// instead of the generated M(q), h(q, q̇) that [`Plant::rhs`](crate::Plant::rhs) uses: the
    /// reference the generated code is tested and benchmarked against.
    pub fn rhs_multibody(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.core.rhs_multibody(t, x, u, dx);
    }

    /// The parameters the plant was built with.
    pub fn params(&self) -> &ShipArmParams {
        &self.params
    }

    /// Coordinate names in plant order: `q1, q2, q3, phi_b, x_b, z_b`.
    pub fn coordinates(&self) -> &[String] {
        self.core.coordinates()
    }

    /// The underlying multibody model (tree order: x_b, z_b, φ_b, q3, q1, q2).
    pub fn model(&self) -> &Model {
        self.core.model()
    }

    /// The state with the arm at rest at `q_arm` and the ship at rest at its floating
    /// equilibrium (φ_b = x_b = z_b = 0): the start of the step runs (q_arm = 0) and of the
    /// sinusoid runs ([`SINUSOID_Q0`]).
    pub fn initial_state(&self, q_arm: [f64; 3]) -> Vec<f64> {
        let mut x = vec![0.0; 12];
        x[..3].copy_from_slice(&q_arm);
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

/// The generated code's parameters `p` (in the order of its `PARAMETERS`) from the plant's.
fn generated_parameters(params: &ShipArmParams) -> [f64; generated::PARAMETERS.len()] {
    let (a, s) = (&params.arm, &params.ship);
    generated::PARAMETERS.map(|name| match name {
        "l1" => a.l1,
        "l2" => a.l2,
        "r1" => a.r1,
        "r2" => a.r2,
        "m1" => a.m1,
        "m2" => a.m2,
        "m_e" => a.m_e,
        "d_a" => a.d_a,
        "m_ship" => s.mass,
        "j_ship" => s.roll_inertia,
        "g" => params.g,
        other => unreachable!("the generated ship arm has no parameter `{other}`"),
    })
}

crate::mount::plant_via_core!(ShipArm);
