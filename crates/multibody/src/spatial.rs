//! Spatial (6-D) algebra on fixed-size nalgebra types.
//!
//! Conventions (Featherstone, "Rigid Body Dynamics Algorithms", 2008, ch. 2; the same as
//! Pinocchio's): a motion vector is (ω, v) with v the velocity of the frame's origin, a force
//! vector is (f, n) with n the moment about the frame's origin, both expressed in the frame's
//! axes. A placement `Se3 { rot: R, trans: p }` of frame B in frame A maps B-coordinates to
//! A-coordinates, x_A = R x_B + p.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};

/// Skew-symmetric cross-product matrix, `skew(a) b = a × b`.
#[inline]
pub(crate) fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// A rigid placement (rotation + translation) of one frame in another.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3 {
    /// Rotation matrix taking child-frame axes to parent-frame axes.
    pub rot: Matrix3<f64>,
    /// Position of the child frame's origin in the parent frame.
    pub trans: Vector3<f64>,
}

impl Default for Se3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl Se3 {
    /// The identity placement.
    pub fn identity() -> Self {
        Self {
            rot: Matrix3::identity(),
            trans: Vector3::zeros(),
        }
    }

    /// A placement from a rotation matrix and a translation.
    pub fn new(rot: Matrix3<f64>, trans: Vector3<f64>) -> Self {
        Self { rot, trans }
    }

    /// A pure translation.
    pub fn translation(trans: Vector3<f64>) -> Self {
        Self {
            rot: Matrix3::identity(),
            trans,
        }
    }

    /// A pure rotation by `angle` (rad) about the unit `axis`.
    pub fn rotation(axis: &Unit<Vector3<f64>>, angle: f64) -> Self {
        Self {
            rot: rotation_matrix(axis, angle),
            trans: Vector3::zeros(),
        }
    }

    /// The URDF placement: translation `xyz`, then fixed-axis roll–pitch–yaw,
    /// R = R_z(yaw) R_y(pitch) R_x(roll).
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        let rot = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
        Self {
            rot: *rot.matrix(),
            trans: Vector3::from(xyz),
        }
    }

    /// Converts from an nalgebra isometry.
    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        Self {
            rot: *iso.rotation.to_rotation_matrix().matrix(),
            trans: iso.translation.vector,
        }
    }

    /// Converts to an nalgebra isometry.
    pub fn to_isometry(&self) -> Isometry3<f64> {
        let rot = UnitQuaternion::from_matrix(&self.rot);
        Isometry3::from_parts(Translation3::from(self.trans), rot)
    }

    /// Composition `self ∘ other` (other expressed in self's child frame).
    #[inline]
    pub fn compose(&self, other: &Se3) -> Se3 {
        Se3 {
            rot: self.rot * other.rot,
            trans: self.rot * other.trans + self.trans,
        }
    }

    /// Maps a point from the child frame to the parent frame.
    #[inline]
    pub fn act_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rot * p + self.trans
    }
}

/// Rotation matrix about a unit axis (Rodrigues' formula).
#[inline]
pub(crate) fn rotation_matrix(axis: &Unit<Vector3<f64>>, angle: f64) -> Matrix3<f64> {
    let k = skew(axis);
    let (s, c) = angle.sin_cos();
    Matrix3::identity() + s * k + (1.0 - c) * k * k
}

/// A spatial motion vector (angular velocity ω, linear velocity v of the frame origin).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Motion {
    /// Angular part.
    pub w: Vector3<f64>,
    /// Linear part.
    pub v: Vector3<f64>,
}

impl Motion {
    pub(crate) fn zero() -> Self {
        Self::default()
    }

    /// Motion-on-motion cross product `self × m`.
    #[inline]
    pub(crate) fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            w: self.w.cross(&m.w),
            v: self.w.cross(&m.v) + self.v.cross(&m.w),
        }
    }

    /// Motion-on-force cross product `self ×* f`.
    #[inline]
    pub(crate) fn cross_force(&self, f: &Force) -> Force {
        Force {
            f: self.w.cross(&f.f),
            n: self.w.cross(&f.n) + self.v.cross(&f.f),
        }
    }

    /// Pairing ⟨self, f⟩ = ω·n + v·f (power).
    #[inline]
    pub(crate) fn dot_force(&self, f: &Force) -> f64 {
        self.w.dot(&f.n) + self.v.dot(&f.f)
    }
}

impl core::ops::Add for Motion {
    type Output = Motion;
    #[inline]
    fn add(self, o: Motion) -> Motion {
        Motion {
            w: self.w + o.w,
            v: self.v + o.v,
        }
    }
}

impl core::ops::Mul<f64> for Motion {
    type Output = Motion;
    #[inline]
    fn mul(self, s: f64) -> Motion {
        Motion {
            w: self.w * s,
            v: self.v * s,
        }
    }
}

/// A spatial force vector (linear force f, moment n about the frame origin).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Force {
    /// Linear part.
    pub f: Vector3<f64>,
    /// Moment about the frame origin.
    pub n: Vector3<f64>,
}

impl Force {
    pub(crate) fn zero() -> Self {
        Self::default()
    }
}

impl core::ops::Add for Force {
    type Output = Force;
    #[inline]
    fn add(self, o: Force) -> Force {
        Force {
            f: self.f + o.f,
            n: self.n + o.n,
        }
    }
}

impl core::ops::AddAssign for Force {
    #[inline]
    fn add_assign(&mut self, o: Force) {
        self.f += o.f;
        self.n += o.n;
    }
}

/// A spatial inertia about a frame origin: mass m, first moment h = m c, rotational inertia
/// I_o = I_c − m [c]ₓ² about the origin (all in the frame's axes).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Inertia {
    pub mass: f64,
    pub h: Vector3<f64>,
    pub i_o: Matrix3<f64>,
}

impl Inertia {
    /// From mass, centre of mass and inertia tensor about the centre of mass.
    pub(crate) fn from_com(mass: f64, com: &Vector3<f64>, inertia_com: &Matrix3<f64>) -> Self {
        let c = skew(com);
        Self {
            mass,
            h: mass * com,
            i_o: inertia_com - mass * c * c,
        }
    }

    /// Momentum `I m`: f = m v − h × ω, n = I_o ω + h × v.
    #[inline]
    pub(crate) fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            f: self.mass * m.v - self.h.cross(&m.w),
            n: self.i_o * m.w + self.h.cross(&m.v),
        }
    }
}

impl core::ops::AddAssign for Inertia {
    #[inline]
    fn add_assign(&mut self, o: Inertia) {
        self.mass += o.mass;
        self.h += o.h;
        self.i_o += o.i_o;
    }
}

/// The rotation of a parent-to-body placement, kept in the form the joint gives it so that the
/// transforms below cost what the structure needs: nothing for a pure translation, 4
/// multiplications per vector for a rotation about a frame axis (as Pinocchio's
/// `JointRevoluteX/Y/Z` transforms), 9 for a general matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Rot {
    /// No rotation.
    Identity,
    /// Rotation about the first axis by the angle with cosine `c` and sine `s`.
    X { c: f64, s: f64 },
    /// Rotation about the second axis.
    Y { c: f64, s: f64 },
    /// Rotation about the third axis.
    Z { c: f64, s: f64 },
    /// Any rotation matrix.
    General(Matrix3<f64>),
}

/// R v for the rotation about axis K, (a, b) = the next two axes cyclically.
#[inline(always)]
fn axis_rotate<const K: usize>(c: f64, s: f64, v: &Vector3<f64>) -> Vector3<f64> {
    let (a, b) = ((K + 1) % 3, (K + 2) % 3);
    let mut out = *v;
    out[a] = c * v[a] - s * v[b];
    out[b] = s * v[a] + c * v[b];
    out
}

/// R I Rᵀ of a symmetric I for the rotation about axis K: the K-th row turns like a vector and
/// the (a, b) block like a 2×2 tensor.
#[inline(always)]
fn axis_sandwich<const K: usize>(c: f64, s: f64, m: &Matrix3<f64>) -> Matrix3<f64> {
    let (a, b) = ((K + 1) % 3, (K + 2) % 3);
    let (mka, mkb) = (m[(K, a)], m[(K, b)]);
    let (maa, mab, mbb) = (m[(a, a)], m[(a, b)], m[(b, b)]);
    let (uaa, uab) = (c * maa - s * mab, c * mab - s * mbb);
    let (uba, ubb) = (s * maa + c * mab, s * mab + c * mbb);
    let mut out = Matrix3::zeros();
    out[(K, K)] = m[(K, K)];
    out[(K, a)] = c * mka - s * mkb;
    out[(K, b)] = s * mka + c * mkb;
    out[(a, K)] = out[(K, a)];
    out[(b, K)] = out[(K, b)];
    out[(a, a)] = uaa * c - uab * s;
    out[(a, b)] = uaa * s + uab * c;
    out[(b, a)] = out[(a, b)];
    out[(b, b)] = uba * s + ubb * c;
    out
}

/// u × (x e_K): the cross product with a multiple of frame axis K (two products, no sums).
#[inline(always)]
fn cross_axis_k<const K: usize>(u: &Vector3<f64>, x: f64) -> Vector3<f64> {
    let (a, b) = ((K + 1) % 3, (K + 2) % 3);
    let mut out = Vector3::zeros();
    out[a] = u[b] * x;
    out[b] = -u[a] * x;
    out
}

/// u × (x e_axis) for a frame axis `axis` (0, 1 or 2).
#[inline(always)]
pub(crate) fn cross_axis(axis: usize, u: &Vector3<f64>, x: f64) -> Vector3<f64> {
    match axis {
        0 => cross_axis_k::<0>(u, x),
        1 => cross_axis_k::<1>(u, x),
        _ => cross_axis_k::<2>(u, x),
    }
}

impl Rot {
    /// The rotation matrix.
    pub(crate) fn matrix(&self) -> Matrix3<f64> {
        match *self {
            Rot::Identity => Matrix3::identity(),
            Rot::X { c, s } => Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
            Rot::Y { c, s } => Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
            Rot::Z { c, s } => Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
            Rot::General(r) => r,
        }
    }

    /// R v.
    #[inline(always)]
    pub(crate) fn apply(&self, v: &Vector3<f64>) -> Vector3<f64> {
        match *self {
            Rot::Identity => *v,
            Rot::X { c, s } => axis_rotate::<0>(c, s, v),
            Rot::Y { c, s } => axis_rotate::<1>(c, s, v),
            Rot::Z { c, s } => axis_rotate::<2>(c, s, v),
            Rot::General(ref r) => r * v,
        }
    }

    /// Rᵀ v (the rotation by the opposite angle).
    #[inline(always)]
    pub(crate) fn apply_t(&self, v: &Vector3<f64>) -> Vector3<f64> {
        match *self {
            Rot::Identity => *v,
            Rot::X { c, s } => axis_rotate::<0>(c, -s, v),
            Rot::Y { c, s } => axis_rotate::<1>(c, -s, v),
            Rot::Z { c, s } => axis_rotate::<2>(c, -s, v),
            Rot::General(ref r) => r.tr_mul(v),
        }
    }

    /// R I Rᵀ for a symmetric I.
    #[inline(always)]
    fn sandwich(&self, m: &Matrix3<f64>) -> Matrix3<f64> {
        match *self {
            Rot::Identity => *m,
            Rot::X { c, s } => axis_sandwich::<0>(c, s, m),
            Rot::Y { c, s } => axis_sandwich::<1>(c, s, m),
            Rot::Z { c, s } => axis_sandwich::<2>(c, s, m),
            Rot::General(ref r) => r * m * r.transpose(),
        }
    }
}

/// A parent-to-body placement x_parent = R x_body + p with its rotation in structured form
/// ([`Rot`]); the same maps as [`Se3`]'s, at the cost of the structure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Xform {
    /// Rotation taking body axes to parent axes.
    pub rot: Rot,
    /// Position of the body origin in the parent frame.
    pub trans: Vector3<f64>,
}

impl Xform {
    /// The identity placement.
    pub(crate) fn identity() -> Self {
        Self {
            rot: Rot::Identity,
            trans: Vector3::zeros(),
        }
    }

    /// The same placement as an [`Se3`].
    pub(crate) fn to_se3(self) -> Se3 {
        Se3 {
            rot: self.rot.matrix(),
            trans: self.trans,
        }
    }

    /// Maps a motion vector from the parent frame to the body frame (Featherstone (2.24)):
    /// ω' = Rᵀ ω, v' = Rᵀ (v − p × ω).
    #[inline(always)]
    pub(crate) fn act_inv_motion(&self, m: &Motion) -> Motion {
        Motion {
            w: self.rot.apply_t(&m.w),
            v: self.rot.apply_t(&(m.v - self.trans.cross(&m.w))),
        }
    }

    /// Maps a force vector from the body frame to the parent frame: f' = R f, n' = R n + p × f'.
    #[inline(always)]
    pub(crate) fn act_force(&self, f: &Force) -> Force {
        let lin = self.rot.apply(&f.f);
        Force {
            f: lin,
            n: self.rot.apply(&f.n) + self.trans.cross(&lin),
        }
    }

    /// Maps a spatial inertia from the body frame to the parent frame (Featherstone (2.66)):
    /// h' = R h + m p and I_o' = R I_o Rᵀ − (u pᵀ + p uᵀ) + 2 (u·p) 𝟙 with u = R h + (m/2) p:
    /// the parallel-axis terms −m[p]ₓ² − [Rh]ₓ[p]ₓ − [p]ₓ[Rh]ₓ = m (pᵀp 𝟙 − p pᵀ) + 2 (Rh·p) 𝟙
    /// − p (Rh)ᵀ − (Rh) pᵀ written symmetrically (six entries instead of nine).
    #[inline(always)]
    pub(crate) fn act_inertia(&self, i: &Inertia) -> Inertia {
        let rh = self.rot.apply(&i.h);
        let p = &self.trans;
        let u = rh + 0.5 * i.mass * p;
        let d = 2.0 * u.dot(p);
        let mut io = self.rot.sandwich(&i.i_o);
        for c in 0..3 {
            for r in c..3 {
                let mut x = io[(r, c)] - (u[r] * p[c] + p[r] * u[c]);
                if r == c {
                    x += d;
                }
                io[(r, c)] = x;
                io[(c, r)] = x;
            }
        }
        Inertia {
            mass: i.mass,
            h: rh + i.mass * p,
            i_o: io,
        }
    }
}
