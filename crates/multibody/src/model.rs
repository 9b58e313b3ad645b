//! The constant kinematic tree: bodies, joints, inertias, gravity, and a builder for it.

use nalgebra::{Matrix3, Unit, Vector3};

use crate::error::{Error, Result};
use crate::spatial::{Force, Inertia, Rot, Se3, Xform, cross_axis};

/// Identifies a body of a [`Model`]; [`WORLD`] is the fixed inertial frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BodyId(pub(crate) usize);

/// The fixed inertial (world) frame, the root of every tree.
pub const WORLD: BodyId = BodyId(0);

impl BodyId {
    /// Index of the body in the model's body list (0 is the world).
    pub fn index(self) -> usize {
        self.0
    }

    /// The id with body-list index `index`; whether it exists is checked where it is used.
    pub fn from_index(index: usize) -> Self {
        BodyId(index)
    }
}

/// How a body moves relative to its parent. The axis is expressed in the joint frame, which is
/// the parent frame moved by the joint's fixed placement; the body frame is the joint frame moved
/// by the joint coordinate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// Rotation by the coordinate (rad) about a unit axis.
    Revolute {
        /// Unit rotation axis in the joint frame.
        axis: Unit<Vector3<f64>>,
    },
    /// Translation by the coordinate (m) along a unit axis.
    Prismatic {
        /// Unit translation axis in the joint frame.
        axis: Unit<Vector3<f64>>,
    },
    /// No relative motion, no coordinate.
    Fixed,
}

impl JointKind {
    /// Number of coordinates the joint contributes (1 or 0).
    pub fn dof(&self) -> usize {
        match self {
            JointKind::Fixed => 0,
            _ => 1,
        }
    }

    /// The joint's motion subspace S (angular, linear), the same in the joint and body frames.
    #[inline]
    pub(crate) fn subspace(&self) -> crate::spatial::Motion {
        use crate::spatial::Motion;
        match self {
            JointKind::Revolute { axis } => Motion {
                w: axis.into_inner(),
                v: Vector3::zeros(),
            },
            JointKind::Prismatic { axis } => Motion {
                w: Vector3::zeros(),
                v: axis.into_inner(),
            },
            JointKind::Fixed => Motion::zero(),
        }
    }
}

/// Mass properties of a rigid body, in its body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyInertia {
    /// Mass (kg), ≥ 0.
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, body axes (kg m²); symmetric positive semi-definite.
    pub inertia: Matrix3<f64>,
}

impl BodyInertia {
    /// A body with mass `mass`, centre of mass `com` and inertia tensor `inertia` about the COM.
    pub fn new(mass: f64, com: Vector3<f64>, inertia: Matrix3<f64>) -> Self {
        Self { mass, com, inertia }
    }

    /// A massless body (a pure frame).
    pub fn zero() -> Self {
        Self::new(0.0, Vector3::zeros(), Matrix3::zeros())
    }

    /// A point mass `mass` at `com` (zero rotational inertia about its centre).
    pub fn point_mass(mass: f64, com: Vector3<f64>) -> Self {
        Self::new(mass, com, Matrix3::zeros())
    }

    /// A homogeneous solid cylinder of `mass`, `radius` and `length` whose axis runs along the
    /// body's third axis from the origin to (0, 0, length): COM at length/2, moments
    /// m(3r² + L²)/12 about the transverse axes and m r²/2 about the axis.
    pub fn solid_cylinder_z(mass: f64, radius: f64, length: f64) -> Self {
        let it = mass * (3.0 * radius * radius + length * length) / 12.0;
        let ia = 0.5 * mass * radius * radius;
        Self::new(
            mass,
            Vector3::new(0.0, 0.0, 0.5 * length),
            Matrix3::from_diagonal(&Vector3::new(it, it, ia)),
        )
    }

    /// The sum of two bodies' mass properties, both given in the same frame.
    pub fn combined(&self, other: &BodyInertia) -> BodyInertia {
        let mut a = self.to_spatial();
        a += other.to_spatial();
        BodyInertia::from_spatial(&a)
    }

    pub(crate) fn to_spatial(self) -> Inertia {
        Inertia::from_com(self.mass, &self.com, &self.inertia)
    }

    pub(crate) fn from_spatial(i: &Inertia) -> BodyInertia {
        if i.mass > 0.0 {
            let com = i.h / i.mass;
            let c = crate::spatial::skew(&com);
            BodyInertia::new(i.mass, com, i.i_o + i.mass * c * c)
        } else {
            BodyInertia::new(0.0, Vector3::zeros(), i.i_o)
        }
    }

    fn validate(&self, name: &str) -> Result<()> {
        let bad = |reason| Error::BadInertia {
            name: name.to_owned(),
            reason,
        };
        if !(self.mass.is_finite() && self.com.iter().all(|x| x.is_finite())) {
            return Err(bad("mass and centre of mass must be finite"));
        }
        if self.mass < 0.0 {
            return Err(bad("mass must be non-negative"));
        }
        if !self.inertia.iter().all(|x| x.is_finite()) {
            return Err(bad("inertia tensor must be finite"));
        }
        let scale = self.inertia.amax().max(f64::MIN_POSITIVE);
        if (self.inertia - self.inertia.transpose()).amax() > 1e-12 * scale {
            return Err(bad("inertia tensor must be symmetric"));
        }
        let eig = self.inertia.symmetric_eigenvalues();
        if eig.iter().any(|&e| e < -1e-12 * scale) {
            return Err(bad("inertia tensor must be positive semi-definite"));
        }
        Ok(())
    }
}

/// One body of the tree together with the joint that connects it to its parent.
#[derive(Clone, Debug)]
pub struct Body {
    /// Body (link) name.
    pub(crate) name: String,
    /// Joint name (equal to the body name for bodies built in code).
    pub(crate) joint_name: String,
    /// Parent body.
    pub(crate) parent: BodyId,
    /// Fixed placement of the joint frame in the parent body frame.
    pub(crate) placement: Se3,
    /// Joint type and axis.
    pub(crate) joint: JointKind,
    /// Index of the joint coordinate in q, if the joint moves.
    pub(crate) coordinate: Option<usize>,
    /// Mass properties as given.
    pub(crate) body_inertia: BodyInertia,
    /// Spatial inertia about the body frame origin.
    pub(crate) inertia: Inertia,
    /// Cached factors of the parent-to-body placement, see [`Body::joint_xform`].
    pub(crate) cache: PlacementCache,
    /// Structure of the parent-to-body placement, see [`Body::joint_xform`].
    pub(crate) shape: Shape,
    /// Whether the body has no mass at all (its own inertial forces vanish).
    pub(crate) massless: bool,
}

/// Which structured form [`Body::joint_xform`] gives the parent-to-body rotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Shape {
    /// Revolute, the fixed placement a pure translation, the axis `sign` times frame axis
    /// `axis`: the rotation is about that axis by `sign` q.
    AxisRevolute { axis: usize, sign: f64 },
    /// Prismatic or fixed, the fixed placement a pure translation: no rotation.
    Unrotated,
    /// Anything else: a general rotation matrix.
    General,
}

impl Shape {
    fn new(placement: &Se3, joint: &JointKind) -> Self {
        if placement.rot != Matrix3::identity() {
            return Shape::General;
        }
        match joint {
            JointKind::Revolute { axis } => {
                let k = axis.into_inner();
                (0..3)
                    .find(|&i| k[i].abs() == 1.0 && (0..3).all(|j| j == i || k[j] == 0.0))
                    .map_or(Shape::General, |i| Shape::AxisRevolute {
                        axis: i,
                        sign: k[i],
                    })
            }
            JointKind::Prismatic { .. } | JointKind::Fixed => Shape::Unrotated,
        }
    }
}

/// Precomputed factors of X(q) = placement ∘ joint(q). Revolute about k (Rodrigues,
/// R_j = c I + s [k]ₓ + (1 − c) k kᵀ): R = c R_p + s R_p[k]ₓ + (1 − c) R_p k kᵀ, p = p_p.
/// Prismatic along k: R = R_p, p = p_p + (R_p k) q.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PlacementCache {
    rp_k: Matrix3<f64>,
    rp_kk: Matrix3<f64>,
    rp_axis: Vector3<f64>,
}

impl PlacementCache {
    fn new(placement: &Se3, joint: &JointKind) -> Self {
        match joint {
            JointKind::Revolute { axis } | JointKind::Prismatic { axis } => {
                let k = axis.into_inner();
                Self {
                    rp_k: placement.rot * crate::spatial::skew(&k),
                    rp_kk: placement.rot * (k * k.transpose()),
                    rp_axis: placement.rot * k,
                }
            }
            JointKind::Fixed => Self {
                rp_k: Matrix3::zeros(),
                rp_kk: Matrix3::zeros(),
                rp_axis: Vector3::zeros(),
            },
        }
    }
}

impl Body {
    /// Placement of the body frame in the parent body frame at joint coordinate `q`, with the
    /// rotation in the structured form of [`Shape`].
    #[inline]
    pub(crate) fn joint_xform(&self, q: f64) -> Xform {
        let c = &self.cache;
        match (self.shape, self.joint) {
            (Shape::AxisRevolute { axis, sign }, _) => {
                let (sn, cs) = q.sin_cos();
                let s = sign * sn;
                let rot = match axis {
                    0 => Rot::X { c: cs, s },
                    1 => Rot::Y { c: cs, s },
                    _ => Rot::Z { c: cs, s },
                };
                Xform {
                    rot,
                    trans: self.placement.trans,
                }
            }
            (Shape::Unrotated, JointKind::Prismatic { .. }) => Xform {
                rot: Rot::Identity,
                trans: self.placement.trans + c.rp_axis * q,
            },
            (Shape::Unrotated, _) => Xform {
                rot: Rot::Identity,
                trans: self.placement.trans,
            },
            (Shape::General, JointKind::Revolute { .. }) => {
                let (sn, cs) = q.sin_cos();
                Xform {
                    rot: Rot::General(self.placement.rot * cs + c.rp_k * sn + c.rp_kk * (1.0 - cs)),
                    trans: self.placement.trans,
                }
            }
            (Shape::General, JointKind::Prismatic { .. }) => Xform {
                rot: Rot::General(self.placement.rot),
                trans: self.placement.trans + c.rp_axis * q,
            },
            (Shape::General, JointKind::Fixed) => Xform {
                rot: Rot::General(self.placement.rot),
                trans: self.placement.trans,
            },
        }
    }

    /// The pairing Sᵀ f of the joint's motion subspace with a body-frame force (for a revolute
    /// joint about ±e_k just ±n_k).
    #[inline(always)]
    pub(crate) fn subspace_dot(&self, f: &Force) -> f64 {
        match self.shape {
            Shape::AxisRevolute { axis, sign } => sign * f.n[axis],
            _ => self.joint.subspace().dot_force(f),
        }
    }

    /// The force I S of a body-frame spatial inertia on the joint's motion subspace (for a
    /// revolute joint about σ e_k: f = σ e_k × h, n = σ I_o e_k, no products but the sign).
    #[inline(always)]
    pub(crate) fn inertia_times_subspace(&self, i: &Inertia) -> Force {
        match self.shape {
            Shape::AxisRevolute { axis, sign } => Force {
                f: -cross_axis(axis, &i.h, sign),
                n: i.i_o.column(axis) * sign,
            },
            _ => i.mul_motion(&self.joint.subspace()),
        }
    }

    /// Body (link) name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Name of the joint connecting the body to its parent.
    pub fn joint_name(&self) -> &str {
        &self.joint_name
    }
    /// Parent body.
    pub fn parent(&self) -> BodyId {
        self.parent
    }
    /// Fixed placement of the joint frame in the parent body frame.
    pub fn placement(&self) -> &Se3 {
        &self.placement
    }
    /// Joint type and axis.
    pub fn joint(&self) -> &JointKind {
        &self.joint
    }
    /// Index of the joint coordinate in q, if the joint moves.
    pub fn coordinate(&self) -> Option<usize> {
        self.coordinate
    }
    /// Mass properties (body frame, inertia about the COM).
    pub fn inertia(&self) -> &BodyInertia {
        &self.body_inertia
    }
}

/// A constant kinematic tree with gravity. Build it with [`ModelBuilder`]; evaluate it with the
/// free functions of this crate and a [`crate::Data`] workspace.
#[derive(Clone, Debug)]
pub struct Model {
    /// Bodies in topological order; index 0 is the world.
    pub(crate) bodies: Vec<Body>,
    /// Gravity acceleration in the world frame (m/s²).
    pub(crate) gravity: Vector3<f64>,
    /// Coordinate names, indexed like q.
    pub(crate) coordinate_names: Vec<String>,
    /// Body carrying each coordinate.
    pub(crate) coordinate_body: Vec<BodyId>,
    /// The ancestor coordinates of every coordinate i — λ(i), λ(λ(i)), … down to the root, with
    /// λ(i) < i the coordinate of the nearest moving ancestor of the body that carries i
    /// (Featherstone 2008, §6.5) — concatenated; coordinate i's list is
    /// `coordinate_ancestors[ancestor_ranges[i].clone()]`.
    pub(crate) coordinate_ancestors: Vec<usize>,
    /// Where each coordinate's list starts and ends in `coordinate_ancestors`.
    pub(crate) ancestor_ranges: Vec<std::ops::Range<usize>>,
}

impl Model {
    /// Number of generalised coordinates (= number of velocities).
    pub fn nv(&self) -> usize {
        self.coordinate_names.len()
    }

    /// Number of bodies, the world included.
    pub fn num_bodies(&self) -> usize {
        self.bodies.len()
    }

    /// The coordinate names, in the order of q.
    pub fn coordinate_names(&self) -> &[String] {
        &self.coordinate_names
    }

    /// Index in q of the coordinate called `name`.
    pub fn coordinate_index(&self, name: &str) -> Result<usize> {
        self.coordinate_names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| Error::UnknownName(name.to_owned()))
    }

    /// The body called `name` (link names for URDF models, joint names for bodies built in code).
    pub fn body_id(&self, name: &str) -> Result<BodyId> {
        self.bodies
            .iter()
            .position(|b| b.name == name)
            .map(BodyId)
            .ok_or_else(|| Error::UnknownName(name.to_owned()))
    }

    /// The body `id`, if it exists.
    pub fn body(&self, id: BodyId) -> Option<&Body> {
        self.bodies.get(id.0)
    }

    /// All bodies, the world (index 0) included.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The body that carries coordinate `index`.
    pub fn coordinate_body(&self, index: usize) -> Option<BodyId> {
        self.coordinate_body.get(index).copied()
    }

    /// Gravity acceleration in the world frame (m/s²).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// Total mass of all bodies (kg).
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.body_inertia.mass).sum()
    }
}

/// Builds a [`Model`] body by body; each new body hangs from a body already added (or [`WORLD`]).
#[derive(Clone, Debug)]
pub struct ModelBuilder {
    model: Model,
}

impl Default for ModelBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl ModelBuilder {
    /// An empty tree with gravity (0, 0, −9.81) m/s² (along −w3).
    pub fn new() -> Self {
        let world = Body {
            name: "world".to_owned(),
            joint_name: "world".to_owned(),
            parent: WORLD,
            placement: Se3::identity(),
            joint: JointKind::Fixed,
            coordinate: None,
            body_inertia: BodyInertia::zero(),
            inertia: Inertia::default(),
            cache: PlacementCache::new(&Se3::identity(), &JointKind::Fixed),
            shape: Shape::Unrotated,
            massless: true,
        };
        Self {
            model: Model {
                bodies: vec![world],
                gravity: Vector3::new(0.0, 0.0, -9.81),
                coordinate_names: Vec::new(),
                coordinate_body: Vec::new(),
                coordinate_ancestors: Vec::new(),
                ancestor_ranges: Vec::new(),
            },
        }
    }

    /// Sets the gravity acceleration vector in the world frame (m/s²).
    pub fn gravity(mut self, g: Vector3<f64>) -> Self {
        self.model.gravity = g;
        self
    }

    /// Sets the gravity acceleration vector in the world frame (m/s²), in place.
    pub fn set_gravity(&mut self, g: Vector3<f64>) {
        self.model.gravity = g;
    }

    /// Adds a body on a revolute joint about `axis` (joint frame); the coordinate and the body
    /// are both called `name`.
    pub fn add_revolute(
        &mut self,
        name: &str,
        parent: BodyId,
        placement: Se3,
        axis: Vector3<f64>,
        inertia: BodyInertia,
    ) -> Result<BodyId> {
        let axis = unit_axis(name, axis)?;
        self.add_joint(
            name,
            parent,
            placement,
            JointKind::Revolute { axis },
            inertia,
        )
    }

    /// Adds a body on a prismatic joint along `axis` (joint frame); the coordinate and the body
    /// are both called `name`.
    pub fn add_prismatic(
        &mut self,
        name: &str,
        parent: BodyId,
        placement: Se3,
        axis: Vector3<f64>,
        inertia: BodyInertia,
    ) -> Result<BodyId> {
        let axis = unit_axis(name, axis)?;
        self.add_joint(
            name,
            parent,
            placement,
            JointKind::Prismatic { axis },
            inertia,
        )
    }

    /// Adds a body rigidly fixed to `parent` at `placement`.
    pub fn add_fixed(
        &mut self,
        name: &str,
        parent: BodyId,
        placement: Se3,
        inertia: BodyInertia,
    ) -> Result<BodyId> {
        self.add_joint(name, parent, placement, JointKind::Fixed, inertia)
    }

    /// Adds a body on a joint of any kind; the joint and the body are both called `name`.
    pub fn add_joint(
        &mut self,
        name: &str,
        parent: BodyId,
        placement: Se3,
        joint: JointKind,
        inertia: BodyInertia,
    ) -> Result<BodyId> {
        self.push(name, name, parent, placement, joint, inertia)
    }

    /// Adds a body whose link name differs from its joint name (as in URDF).
    pub(crate) fn push(
        &mut self,
        body_name: &str,
        joint_name: &str,
        parent: BodyId,
        placement: Se3,
        joint: JointKind,
        inertia: BodyInertia,
    ) -> Result<BodyId> {
        if parent.0 >= self.model.bodies.len() {
            return Err(Error::UnknownBody(parent.0));
        }
        if self.model.bodies.iter().any(|b| b.name == body_name) {
            return Err(Error::DuplicateName(body_name.to_owned()));
        }
        if joint.dof() > 0 && self.model.coordinate_names.iter().any(|n| n == joint_name) {
            return Err(Error::DuplicateName(joint_name.to_owned()));
        }
        validate_placement(joint_name, &placement)?;
        if let JointKind::Revolute { axis } | JointKind::Prismatic { axis } = &joint {
            let n = axis.norm();
            if !n.is_finite() || (n - 1.0).abs() > 1e-9 {
                return Err(Error::BadAxis {
                    name: joint_name.to_owned(),
                });
            }
        }
        inertia.validate(body_name)?;
        let id = BodyId(self.model.bodies.len());
        let coordinate = if joint.dof() > 0 {
            let mut a = parent;
            while a != WORLD && self.model.bodies[a.0].coordinate.is_none() {
                a = self.model.bodies[a.0].parent;
            }
            let start = self.model.coordinate_ancestors.len();
            if let Some(lambda) = self.model.bodies[a.0].coordinate {
                let up = self.model.ancestor_ranges[lambda].clone();
                self.model.coordinate_ancestors.push(lambda);
                self.model.coordinate_ancestors.extend_from_within(up);
            }
            let end = self.model.coordinate_ancestors.len();
            self.model.ancestor_ranges.push(start..end);
            self.model.coordinate_names.push(joint_name.to_owned());
            self.model.coordinate_body.push(id);
            Some(self.model.coordinate_names.len() - 1)
        } else {
            None
        };
        self.model.bodies.push(Body {
            name: body_name.to_owned(),
            joint_name: joint_name.to_owned(),
            parent,
            placement,
            joint,
            coordinate,
            body_inertia: inertia,
            inertia: inertia.to_spatial(),
            cache: PlacementCache::new(&placement, &joint),
            shape: Shape::new(&placement, &joint),
            massless: inertia == BodyInertia::zero(),
        });
        Ok(id)
    }

    /// Copies every body of `sub` (except its world) into this tree: bodies that hang from
    /// `sub`'s world hang from `parent` here, their placements pre-multiplied by `placement`.
    /// Every body, joint and coordinate name gets `prefix` prepended. Returns the id here of each
    /// body of `sub`, indexed like `sub.bodies()` (entry 0 maps `sub`'s world to `parent`).
    /// `sub`'s gravity is ignored.
    pub fn attach(
        &mut self,
        parent: BodyId,
        placement: Se3,
        sub: &Model,
        prefix: &str,
    ) -> Result<Vec<BodyId>> {
        if parent.0 >= self.model.bodies.len() {
            return Err(Error::UnknownBody(parent.0));
        }
        let mut map = Vec::with_capacity(sub.bodies.len());
        map.push(parent);
        for b in &sub.bodies[1..] {
            let (new_parent, new_placement) = if b.parent == WORLD {
                (parent, placement.compose(&b.placement))
            } else {
                (map[b.parent.0], b.placement)
            };
            let id = self.push(
                &format!("{prefix}{}", b.name),
                &format!("{prefix}{}", b.joint_name),
                new_parent,
                new_placement,
                b.joint,
                b.body_inertia,
            )?;
            map.push(id);
        }
        Ok(map)
    }

    /// Number of coordinates added so far.
    pub fn nv(&self) -> usize {
        self.model.nv()
    }

    /// The body called `name`, if already added.
    pub fn body_id(&self, name: &str) -> Result<BodyId> {
        self.model.body_id(name)
    }

    /// Finishes the model.
    pub fn build(self) -> Model {
        self.model
    }
}

fn unit_axis(name: &str, axis: Vector3<f64>) -> Result<Unit<Vector3<f64>>> {
    let n = axis.norm();
    if n.is_finite() && n > 1e-12 {
        Ok(Unit::new_unchecked(axis / n))
    } else {
        Err(Error::BadAxis {
            name: name.to_owned(),
        })
    }
}

fn validate_placement(name: &str, x: &Se3) -> Result<()> {
    let finite = x.rot.iter().chain(x.trans.iter()).all(|v| v.is_finite());
    let ortho = (x.rot.transpose() * x.rot - Matrix3::identity()).amax() < 1e-9;
    if finite && ortho && x.rot.determinant() > 0.0 {
        Ok(())
    } else {
        Err(Error::BadPlacement {
            name: name.to_owned(),
        })
    }
}
