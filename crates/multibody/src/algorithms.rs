//! Rigid-body algorithms on a [`Model`] with a [`Data`] workspace: kinematics, CRBA, RNEA,
//! forward dynamics and energies. None of them allocates.
//!
//! The equations of motion are M(q) q̈ + h(q, q̇) = τ with h(q, q̇) = C(q, q̇) q̇ + G(q), the form
//! of the dissertation's Lagrangian models (e.g. (2.92) and (2.97)).

use nalgebra::{DMatrix, Vector3};

use crate::data::Data;
use crate::error::{Error, Result, check_len};
use crate::forces::ForceModel;
use crate::linalg::{Ancestors, ltl_in_place, ltl_solve_in_place};
use crate::model::{BodyId, Model, Shape};
use crate::spatial::{Force, Motion, cross_axis};

/// Checks that `data` was made for `model`.
#[inline]
pub(crate) fn check_data(model: &Model, data: &Data) -> Result<()> {
    check_len("Data (bodies)", data.li_m_i.len(), model.num_bodies())?;
    check_len("Data (coordinates)", data.nv, model.nv())
}

/// Position pass: body placements in the parent and world frames.
fn kinematics_positions(model: &Model, data: &mut Data, q: &[f64]) {
    for i in 1..model.bodies.len() {
        let b = &model.bodies[i];
        let qi = b.coordinate.map_or(0.0, |j| q[j]);
        let li = b.joint_xform(qi);
        data.li_m_i[i] = li;
        data.o_m_i[i] = data.o_m_i[b.parent.0].compose(&li.to_se3());
    }
}

/// Recursive Newton–Euler core: τ = M q̈ + C q̇ + (G if `gravity`), written to `data.tau`.
fn rnea_core(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: Option<&[f64]>,
    gravity: bool,
) {
    data.v[0] = Motion::zero();
    data.a[0] = Motion {
        w: Vector3::zeros(),
        v: if gravity {
            -model.gravity
        } else {
            Vector3::zeros()
        },
    };
    for i in 1..model.bodies.len() {
        let b = &model.bodies[i];
        let p = b.parent.0;
        let (qi, qdi, qddi) = match b.coordinate {
            Some(j) => (q[j], qd[j], qdd.map_or(0.0, |x| x[j])),
            None => (0.0, 0.0, 0.0),
        };
        let li = b.joint_xform(qi);
        data.li_m_i[i] = li;
        let mut v = li.act_inv_motion(&data.v[p]);
        let mut a = li.act_inv_motion(&data.a[p]);
        if let Shape::AxisRevolute { axis, sign } = b.shape {
            // S = σ e_k (angular): v += σ q̇ e_k, a += σ q̈ e_k + v × (σ q̇ e_k).
            let wq = sign * qdi;
            v.w[axis] += wq;
            a.w += cross_axis(axis, &v.w, wq);
            a.v += cross_axis(axis, &v.v, wq);
            a.w[axis] += sign * qddi;
        } else {
            let s = b.joint.subspace();
            let vj = s * qdi;
            v = v + vj;
            a = a + s * qddi + v.cross_motion(&vj);
        }
        data.f[i] = if b.massless {
            Force::zero()
        } else {
            let iv = b.inertia.mul_motion(&v);
            b.inertia.mul_motion(&a) + v.cross_force(&iv)
        };
        data.v[i] = v;
        data.a[i] = a;
    }
    for i in (1..model.bodies.len()).rev() {
        let b = &model.bodies[i];
        if let Some(j) = b.coordinate {
            data.tau[j] = b.subspace_dot(&data.f[i]);
        }
        let p = b.parent.0;
        if p != 0 {
            let fp = data.li_m_i[i].act_force(&data.f[i]);
            data.f[p] += fp;
        }
    }
}

/// Composite-rigid-body pass on placements already in `data.li_m_i`: fills `data.m`.
fn crba_core(model: &Model, data: &mut Data) {
    let nb = model.bodies.len();
    for i in 0..nb {
        data.ic[i] = model.bodies[i].inertia;
    }
    for i in (1..nb).rev() {
        let p = model.bodies[i].parent.0;
        if p != 0 {
            let x = data.li_m_i[i].act_inertia(&data.ic[i]);
            data.ic[p] += x;
        }
    }
    for i in 1..nb {
        let b = &model.bodies[i];
        let Some(ci) = b.coordinate else { continue };
        let mut f = b.inertia_times_subspace(&data.ic[i]);
        data.m[(ci, ci)] = b.subspace_dot(&f);
        let mut j = i;
        while model.bodies[j].parent.0 != 0 {
            f = data.li_m_i[j].act_force(&f);
            j = model.bodies[j].parent.0;
            let bj = &model.bodies[j];
            if let Some(cj) = bj.coordinate {
                let mij = bj.subspace_dot(&f);
                data.m[(ci, cj)] = mij;
                data.m[(cj, ci)] = mij;
            }
        }
    }
}

/// Body placements in the world frame at configuration q; read them with [`Data::placement`].
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    check_data(model, data)?;
    check_len("q", q.len(), model.nv())?;
    kinematics_positions(model, data, q);
    Ok(())
}

/// Parent-relative placements only (all that CRBA needs); lengths checked by the caller.
fn kinematics_local(model: &Model, data: &mut Data, q: &[f64]) {
    for i in 1..model.bodies.len() {
        let b = &model.bodies[i];
        data.li_m_i[i] = b.joint_xform(b.coordinate.map_or(0.0, |j| q[j]));
    }
}

/// World position of the point `point` (body frame of `body`) at configuration q.
pub fn point_position(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    body: BodyId,
    point: &Vector3<f64>,
) -> Result<Vector3<f64>> {
    forward_kinematics(model, data, q)?;
    let x = data.o_m_i.get(body.0).ok_or(Error::UnknownBody(body.0))?;
    Ok(x.act_point(point))
}

/// World-frame velocity of the point `point` (body frame of `body`) at state (q, q̇).
pub fn point_velocity(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    body: BodyId,
    point: &Vector3<f64>,
) -> Result<Vector3<f64>> {
    velocity_pass(model, data, q, qd)?;
    let x = data.o_m_i.get(body.0).ok_or(Error::UnknownBody(body.0))?;
    let v = &data.v[body.0];
    Ok(x.rot * (v.v + v.w.cross(point)))
}

fn velocity_pass(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> Result<()> {
    check_data(model, data)?;
    check_len("q", q.len(), model.nv())?;
    check_len("qd", qd.len(), model.nv())?;
    data.v[0] = Motion::zero();
    for i in 1..model.bodies.len() {
        let b = &model.bodies[i];
        let p = b.parent.0;
        let (qi, qdi) = b.coordinate.map_or((0.0, 0.0), |j| (q[j], qd[j]));
        let li = b.joint_xform(qi);
        data.li_m_i[i] = li;
        data.o_m_i[i] = data.o_m_i[p].compose(&li.to_se3());
        data.v[i] = li.act_inv_motion(&data.v[p]) + b.joint.subspace() * qdi;
    }
    Ok(())
}

/// Joint-space mass matrix M(q) by the composite-rigid-body algorithm (Featherstone 2008,
/// Table 6.2); the full symmetric matrix is returned (and kept in [`Data::mass_matrix`]).
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> Result<&'d DMatrix<f64>> {
    check_data(model, data)?;
    check_len("q", q.len(), model.nv())?;
    kinematics_local(model, data, q);
    crba_core(model, data);
    Ok(&data.m)
}

/// Inverse dynamics τ = M(q) q̈ + C(q, q̇) q̇ + G(q) by the recursive Newton–Euler algorithm.
pub fn rnea<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<&'d [f64]> {
    check_data(model, data)?;
    check_len("q", q.len(), model.nv())?;
    check_len("qd", qd.len(), model.nv())?;
    check_len("qdd", qdd.len(), model.nv())?;
    rnea_core(model, data, q, qd, Some(qdd), true);
    Ok(&data.tau)
}

/// Bias forces h(q, q̇) = C(q, q̇) q̇ + G(q) (RNEA with q̈ = 0).
pub fn bias_forces<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<&'d [f64]> {
    check_data(model, data)?;
    check_len("q", q.len(), model.nv())?;
    check_len("qd", qd.len(), model.nv())?;
    rnea_core(model, data, q, qd, None, true);
    Ok(&data.tau)
}

/// Velocity-product forces C(q, q̇) q̇ alone (RNEA with q̈ = 0 and no gravity).
pub fn coriolis_forces<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<&'d [f64]> {
    check_data(model, data)?;
    check_len("q", q.len(), model.nv())?;
    check_len("qd", qd.len(), model.nv())?;
    rnea_core(model, data, q, qd, None, false);
    Ok(&data.tau)
}

/// Gravity forces G(q) = ∂U/∂q (RNEA with q̇ = q̈ = 0).
pub fn gravity_forces<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> Result<&'d [f64]> {
    check_data(model, data)?;
    check_len("q", q.len(), model.nv())?;
    // q̇ = 0, taken from a zeroed workspace vector (moved out and back: no allocation).
    data.qd_full.iter_mut().for_each(|x| *x = 0.0);
    let qd = std::mem::take(&mut data.qd_full);
    rnea_core(model, data, q, &qd, None, true);
    data.qd_full = qd;
    Ok(&data.tau)
}

/// Computes M (in `data.m`) and h (in `data.h`) at (q, q̇); lengths checked by the caller.
pub(crate) fn mass_and_bias(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) {
    rnea_core(model, data, q, qd, None, true);
    data.h.copy_from_slice(&data.tau);
    crba_core(model, data);
}

/// Forward dynamics q̈ = M(q)⁻¹ (τ − h(q, q̇)), solved by an in-place Lᵀ L factorisation of M
/// that follows the tree's branches (Featherstone 2008, §6.5).
/// The result is also kept in [`Data::qdd`], with M and h in [`Data::mass_matrix`] and
/// [`Data::bias`].
pub fn forward_dynamics<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'d [f64]> {
    check_data(model, data)?;
    check_len("q", q.len(), model.nv())?;
    check_len("qd", qd.len(), model.nv())?;
    check_len("tau", tau.len(), model.nv())?;
    data.rhs.copy_from_slice(tau);
    solve_accelerations(model, data, q, qd)?;
    Ok(&data.qdd)
}

/// Forward dynamics with generalised forces: q̈ = M(q)⁻¹ (τ + Q(t, q, q̇) − h(q, q̇)).
pub fn forward_dynamics_forced<'d>(
    model: &Model,
    data: &'d mut Data,
    forces: &ForceModel,
    t: f64,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'d [f64]> {
    check_data(model, data)?;
    check_len("q", q.len(), model.nv())?;
    check_len("qd", qd.len(), model.nv())?;
    check_len("tau", tau.len(), model.nv())?;
    data.rhs.copy_from_slice(tau);
    forces.add_to(t, q, qd, &mut data.rhs)?;
    solve_accelerations(model, data, q, qd)?;
    Ok(&data.qdd)
}

/// q̈ = M⁻¹ (data.rhs − h) into `data.qdd`; lengths checked by the caller.
fn solve_accelerations(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> Result<()> {
    mass_and_bias(model, data, q, qd);
    let n = model.nv();
    for i in 0..n {
        data.qdd[i] = data.rhs[i] - data.h[i];
    }
    let work = data.work.as_mut_slice();
    work.copy_from_slice(data.m.as_slice());
    let anc = Ancestors {
        list: &model.coordinate_ancestors,
        ranges: &model.ancestor_ranges,
    };
    ltl_in_place(work, n, anc, "mass matrix")?;
    ltl_solve_in_place(work, n, anc, &mut data.qdd);
    Ok(())
}

/// Kinetic energy T = ½ Σ vᵢᵀ Iᵢ vᵢ = ½ q̇ᵀ M(q) q̇, summed over bodies.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> Result<f64> {
    velocity_pass(model, data, q, qd)?;
    let mut t = 0.0;
    for i in 1..model.bodies.len() {
        let v = &data.v[i];
        t += 0.5 * v.dot_force(&model.bodies[i].inertia.mul_motion(v));
    }
    Ok(t)
}

/// Gravitational potential energy U = −Σ mᵢ g · cᵢ (cᵢ the world COM of body i; zero at the
/// world origin).
pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> Result<f64> {
    forward_kinematics(model, data, q)?;
    let mut first_moment = Vector3::zeros();
    for i in 1..model.bodies.len() {
        let x = &data.o_m_i[i];
        let inertia = &model.bodies[i].inertia;
        first_moment += x.rot * inertia.h + inertia.mass * x.trans;
    }
    Ok(-model.gravity.dot(&first_moment))
}
