//! A user-supplied serial (or tree) arm from a URDF file, mounted on any of the dissertation's
//! platforms — a fixed base, the ship of Sec 2.5.1, or the rover of Sec 2.6 — so that the same
//! closed loop drives it.
//!
//! The arm's moving joints become its actuated coordinates, named after the URDF joints, in the
//! depth-first order of [`lacs_multibody::urdf`]; they come first in plant order, followed by the
//! platform's coordinates exactly as in [`crate::ship_arm`] (`phi_b, x_b, z_b`) or
//! [`crate::rover`] (`phi_p, phi_h, x_v, y_v`, with the rover's reduced velocities). The URDF
//! root link is fixed at the mount point (the world origin; d_A b1 on the ship; L_BA a1 on the
//! rover) and its mass counts. Platform forces are those of the chosen platform's parameters.

use std::path::Path;

use lacs_multibody::{Model, model_from_urdf_file, model_from_urdf_str};

use crate::error::{PlantError, non_negative};
use crate::inspect::{Energy, Inspection};
use crate::mount::{ArmMount, RoverCore, TreeCore, fixed_base, rover_base, ship_base};
use crate::rover::RoverPlatform;
use crate::ship_arms::ShipParams;
use crate::{Measurement, Plant};

/// What a URDF arm is mounted on.
#[derive(Debug, Clone)]
pub enum Platform {
    /// A static base: the arm's root at the world origin.
    Fixed,
    /// A ship, the arm's root at d_A b1 from the ship's centre of mass.
    Ship {
        /// The ship and the sea.
        ship: ShipParams,
        /// Offset d_A of the mount along b1 (m).
        d_a: f64,
    },
    /// The rover's suspended platform, the arm's root at L_BA a1.
    Rover(RoverPlatform),
}

impl Platform {
    /// The ship of Sec 2.5.1 with d_A = 3.
    pub fn paper_ship() -> Self {
        Platform::Ship {
            ship: ShipParams::sec_2_5(),
            d_a: 3.0,
        }
    }

    /// The rover platform of Sec 2.6.2.
    pub fn paper_rover() -> Self {
        Platform::Rover(RoverPlatform::sec_2_6())
    }

    /// The paper's platform called `fixed`, `ship` or `rover`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "fixed" => Some(Platform::Fixed),
            "ship" => Some(Self::paper_ship()),
            "rover" => Some(Self::paper_rover()),
            _ => None,
        }
    }

    /// `fixed`, `ship` or `rover`.
    pub fn kind(&self) -> &'static str {
        match self {
            Platform::Fixed => "fixed",
            Platform::Ship { .. } => "ship",
            Platform::Rover(_) => "rover",
        }
    }
}

#[derive(Debug, Clone)]
enum Core {
    Tree(TreeCore),
    Rover(RoverCore),
}

/// A URDF arm on a platform (plant name `urdf-<robot file stem>-<platform>`).
///
/// State: `[q | q̇]` on a fixed base or a ship; `[q | w]` on the rover (see [`crate::rover`]).
/// Inputs: one generalised force per arm joint (N m or N), then on the rover [u_h, u_s].
#[derive(Debug, Clone)]
pub struct UrdfArm {
    core: Core,
    arm: Model,
}

impl UrdfArm {
    /// Reads the arm from a URDF file and mounts it; gravity g (m/s²) along −w3.
    pub fn from_file(
        path: impl AsRef<Path>,
        platform: &Platform,
        g: f64,
    ) -> Result<Self, PlantError> {
        let path = path.as_ref();
        let arm = model_from_urdf_file(path)?;
        let stem = path
            .file_stem()
            .map_or_else(|| "arm".to_owned(), |s| s.to_string_lossy().into_owned());
        Self::mount(arm, &stem, platform, g)
    }

    /// Parses URDF text (`source` names it in errors and in the plant name) and mounts it.
    pub fn from_urdf_str(
        text: &str,
        source: &str,
        platform: &Platform,
        g: f64,
    ) -> Result<Self, PlantError> {
        let arm = model_from_urdf_str(text, source)?;
        Self::mount(arm, source, platform, g)
    }

    fn mount(arm: Model, source: &str, platform: &Platform, g: f64) -> Result<Self, PlantError> {
        non_negative("g", g)?;
        if arm.nv() == 0 {
            return Err(PlantError::NoActuatedJoint {
                source_name: source.to_owned(),
            });
        }
        let name = format!("urdf-{source}-{}", platform.kind());
        let mount = |d_a| ArmMount {
            model: &arm,
            order: arm.coordinate_names().to_vec(),
            prefix: String::new(),
            d_a,
        };
        let core = match platform {
            Platform::Fixed => Core::Tree(fixed_base(name, &mount(0.0), g)?),
            Platform::Ship { ship, d_a } => Core::Tree(ship_base(name, &[mount(*d_a)], ship, g)?),
            Platform::Rover(p) => Core::Rover(rover_base(name, &mount(0.0), p, g)?),
        };
        Ok(Self { core, arm })
    }

    /// The arm as imported (fixed base, URDF joint order).
    pub fn arm_model(&self) -> &Model {
        &self.arm
    }

    /// The mounted multibody model (platform coordinates first).
    pub fn model(&self) -> &Model {
        match &self.core {
            Core::Tree(c) => c.model(),
            Core::Rover(c) => c.model(),
        }
    }

    /// Coordinate names in plant order (arm joints, then the platform's).
    pub fn coordinates(&self) -> &[String] {
        match &self.core {
            Core::Tree(c) => c.coordinates(),
            Core::Rover(c) => c.coordinates(),
        }
    }

    /// M(q), h(q, q̇) = C(q, q̇) q̇ + G(q) (gravity only; on the rover the unconstrained (2.97)
    /// with all coordinate rates) and the energies, in plant order.
    pub fn inspect(&self, q: &[f64], qd: &[f64]) -> Result<Inspection, PlantError> {
        match &self.core {
            Core::Tree(c) => c.inspect(q, qd),
            Core::Rover(c) => c.inspect(q, qd),
        }
    }

    /// Kinetic, gravitational and platform energy at state x.
    pub fn energy(&self, x: &[f64]) -> Result<Energy, PlantError> {
        match &self.core {
            Core::Tree(c) => c.energy(x),
            Core::Rover(c) => c.energy(x),
        }
    }
}

impl Plant for UrdfArm {
    fn name(&self) -> &str {
        match &self.core {
            Core::Tree(c) => c.name(),
            Core::Rover(c) => c.name(),
        }
    }
    fn state_dim(&self) -> usize {
        match &self.core {
            Core::Tree(c) => c.state_dim(),
            Core::Rover(c) => c.state_dim(),
        }
    }
    fn input_dim(&self) -> usize {
        match &self.core {
            Core::Tree(c) => c.input_dim(),
            Core::Rover(c) => c.input_dim(),
        }
    }
    fn state_names(&self) -> Vec<String> {
        match &self.core {
            Core::Tree(c) => c.state_names(),
            Core::Rover(c) => c.state_names(),
        }
    }
    fn measurement(&self) -> Measurement {
        match &self.core {
            Core::Tree(c) => c.measurement(),
            Core::Rover(c) => c.measurement(),
        }
    }
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        match &self.core {
            Core::Tree(c) => c.rhs(t, x, u, dx),
            Core::Rover(c) => c.rhs(t, x, u, dx),
        }
    }
    fn model_torque(
        &self,
        t: f64,
        x: &[f64],
        accel: &[f64],
        u: &mut [f64],
    ) -> Result<(), crate::error::PlantError> {
        match &self.core {
            Core::Tree(c) => c.model_torque(t, x, accel, u),
            Core::Rover(c) => c.model_torque(t, x, accel, u),
        }
    }
    fn inspect(&self, q: &[f64], qd: &[f64]) -> Result<Inspection, crate::error::PlantError> {
        UrdfArm::inspect(self, q, qd)
    }
}
