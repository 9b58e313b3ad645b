//! The reusable workspace of the algorithms.

use nalgebra::DMatrix;

use crate::model::{BodyId, Model};
use crate::spatial::{Force, Inertia, Motion, Se3, Xform};

/// Scratch space for one [`Model`]: every algorithm writes its results here, so after
/// `Data::new(&model)` no call allocates. Results are read through the accessor methods.
#[derive(Clone, Debug)]
pub struct Data {
    pub(crate) nv: usize,
    /// Placement of each body frame in its parent body frame.
    pub(crate) li_m_i: Vec<Xform>,
    /// Placement of each body frame in the world frame.
    pub(crate) o_m_i: Vec<Se3>,
    /// Body spatial velocities (body frame).
    pub(crate) v: Vec<Motion>,
    /// Body spatial accelerations (body frame), gravity included as a base acceleration.
    pub(crate) a: Vec<Motion>,
    /// Body spatial forces (body frame).
    pub(crate) f: Vec<Force>,
    /// Composite inertias (body frame).
    pub(crate) ic: Vec<Inertia>,
    /// Joint-space mass matrix M(q) (full, symmetric).
    pub(crate) m: DMatrix<f64>,
    /// Factorisation workspace.
    pub(crate) work: DMatrix<f64>,
    /// Output of the last RNEA call (τ, h or G).
    pub(crate) tau: Vec<f64>,
    /// Bias forces h(q, q̇) of the last forward-dynamics call.
    pub(crate) h: Vec<f64>,
    /// Accelerations q̈ of the last forward-dynamics call.
    pub(crate) qdd: Vec<f64>,
    /// Right-hand-side workspace.
    pub(crate) rhs: Vec<f64>,
    /// Coordinate workspaces (q, q̇ with prescribed entries filled in).
    pub(crate) q_full: Vec<f64>,
    pub(crate) qd_full: Vec<f64>,
    /// Generalised forces required on prescribed coordinates (last prescribed call).
    pub(crate) tau_prescribed: Vec<f64>,
}

impl Data {
    /// Allocates a workspace sized for `model`.
    pub fn new(model: &Model) -> Self {
        let nb = model.num_bodies();
        let nv = model.nv();
        Self {
            nv,
            li_m_i: vec![Xform::identity(); nb],
            o_m_i: vec![Se3::identity(); nb],
            v: vec![Motion::zero(); nb],
            a: vec![Motion::zero(); nb],
            f: vec![Force::zero(); nb],
            ic: vec![Inertia::default(); nb],
            m: DMatrix::zeros(nv, nv),
            work: DMatrix::zeros(nv, nv),
            tau: vec![0.0; nv],
            h: vec![0.0; nv],
            qdd: vec![0.0; nv],
            rhs: vec![0.0; nv],
            q_full: vec![0.0; nv],
            qd_full: vec![0.0; nv],
            tau_prescribed: vec![0.0; nv],
        }
    }

    /// The mass matrix M(q) from the last [`crate::crba`] (or forward-dynamics) call.
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.m
    }

    /// The bias forces h(q, q̇) = C(q, q̇) q̇ + G(q) of the last forward-dynamics call.
    pub fn bias(&self) -> &[f64] {
        &self.h
    }

    /// The accelerations q̈ of the last forward-dynamics call.
    pub fn qdd(&self) -> &[f64] {
        &self.qdd
    }

    /// The generalised forces on the prescribed coordinates that the last
    /// [`crate::forward_dynamics_prescribed`] call needed to impose their motion (zero elsewhere).
    pub fn prescribed_forces(&self) -> &[f64] {
        &self.tau_prescribed
    }

    /// World placement of `body` from the last [`crate::forward_kinematics`], [`crate::point_position`],
    /// [`crate::point_velocity`], [`crate::kinetic_energy`] or [`crate::potential_energy`] call.
    pub fn placement(&self, body: BodyId) -> Option<&Se3> {
        self.o_m_i.get(body.0)
    }

    /// Number of coordinates of the model this workspace was made for.
    pub fn nv(&self) -> usize {
        self.nv
    }
}
