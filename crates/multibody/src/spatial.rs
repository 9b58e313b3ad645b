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

    /// Maps a motion vector from the parent frame to the child frame.
    #[inline]
    pub(crate) fn act_inv_motion(&self, m: &Motion) -> Motion {
        let rt = self.rot.transpose();
        Motion {
            w: rt * m.w,
            v: rt * (m.v - self.trans.cross(&m.w)),
        }
    }

    /// Maps a force vector from the child frame to the parent frame.
    #[inline]
    pub(crate) fn act_force(&self, f: &Force) -> Force {
        let lin = self.rot * f.f;
        Force {
            f: lin,
            n: self.rot * f.n + self.trans.cross(&lin),
        }
    }

    /// Maps a spatial inertia from the child frame to the parent frame:
    /// h' = R h + m p, I_o' = R I_o Rᵀ + m (pᵀp 𝟙 − p pᵀ) + 2 (Rh·p) 𝟙 − p (Rh)ᵀ − (Rh) pᵀ
    /// (the parallel-axis terms of −m[p]ₓ² − [Rh]ₓ[p]ₓ − [p]ₓ[Rh]ₓ, written as outer products).
    #[inline]
    pub(crate) fn act_inertia(&self, i: &Inertia) -> Inertia {
        let rh = self.rot * i.h;
        let p = &self.trans;
        let diag = i.mass * p.dot(p) + 2.0 * rh.dot(p);
        let outer = i.mass * p * p.transpose() + p * rh.transpose() + rh * p.transpose();
        Inertia {
            mass: i.mass,
            h: rh + i.mass * p,
            i_o: self.rot * i.i_o * self.rot.transpose() - outer
                + Matrix3::from_diagonal_element(diag),
        }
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
