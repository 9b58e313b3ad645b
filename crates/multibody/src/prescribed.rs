//! Prescribed coordinates: some coordinates are known functions of time q_p(t) (e.g. a platform
//! whose motion is given), and forward dynamics solves only for the free ones.
//!
//! Partitioning q = (q_f, q_p), the equations of motion M q̈ + h = τ split into
//!
//! ```text
//! M_ff q̈_f + M_fp q̈_p + h_f = τ_f        (solved for q̈_f)
//! M_pf q̈_f + M_pp q̈_p + h_p = τ_p        (gives the force needed to impose q_p(t))
//! ```
//!
//! so q̈_f = M_ff⁻¹ (τ_f − h_f(q, q̇) − M_fp q̈_p(t)), with q_p, q̇_p, q̈_p taken from the given
//! functions at time t. M_ff is a principal sub-matrix of M, hence positive definite.

use crate::algorithms::{check_data, mass_and_bias};
use crate::data::Data;
use crate::error::{Error, Result, check_len};
use crate::forces::TimeFunction;
use crate::linalg::{cholesky_in_place, cholesky_solve_in_place};
use crate::model::Model;

/// Which coordinates follow known functions of time, and those functions.
#[derive(Clone, Debug)]
pub struct PrescribedMotion {
    nv: usize,
    prescribed: Vec<(usize, TimeFunction)>,
    free: Vec<usize>,
}

impl PrescribedMotion {
    /// Prescribes coordinate i to follow q_i(t) for each `(i, q_i)`; indices must be distinct.
    pub fn new(model: &Model, prescribed: Vec<(usize, TimeFunction)>) -> Result<Self> {
        let nv = model.nv();
        let mut is_prescribed = vec![false; nv];
        for (i, _) in &prescribed {
            if *i >= nv || is_prescribed[*i] {
                return Err(Error::BadCoordinate { index: *i, nv });
            }
            is_prescribed[*i] = true;
        }
        let free = (0..nv).filter(|&i| !is_prescribed[i]).collect();
        Ok(Self {
            nv,
            prescribed,
            free,
        })
    }

    /// Indices of the free coordinates, in increasing order.
    pub fn free_coordinates(&self) -> &[usize] {
        &self.free
    }

    /// The prescribed coordinates and their functions of time.
    pub fn prescribed(&self) -> &[(usize, TimeFunction)] {
        &self.prescribed
    }

    /// Overwrites the prescribed entries of full-length q and q̇ with q_p(t) and q̇_p(t).
    pub fn apply(&self, t: f64, q: &mut [f64], qd: &mut [f64]) -> Result<()> {
        check_len("q", q.len(), self.nv)?;
        check_len("qd", qd.len(), self.nv)?;
        for (i, f) in &self.prescribed {
            let [x, xd, _] = f.eval(t);
            q[*i] = x;
            qd[*i] = xd;
        }
        Ok(())
    }
}

/// Forward dynamics with prescribed coordinates: returns the full q̈, whose free entries are
/// q̈_f = M_ff⁻¹ (τ_f − h_f − M_fp q̈_p) and whose prescribed entries are q̈_p(t). The prescribed
/// entries of `q`, `qd` and `tau` are ignored (q_p(t), q̇_p(t) are used). The generalised forces
/// τ_p = M_pf q̈_f + M_pp q̈_p + h_p that impose the motion are left in
/// [`Data::prescribed_forces`].
pub fn forward_dynamics_prescribed<'d>(
    model: &Model,
    data: &'d mut Data,
    prescribed: &PrescribedMotion,
    t: f64,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'d [f64]> {
    check_data(model, data)?;
    check_len("PrescribedMotion", prescribed.nv, model.nv())?;
    check_len("q", q.len(), model.nv())?;
    check_len("qd", qd.len(), model.nv())?;
    check_len("tau", tau.len(), model.nv())?;
    // Full state with the prescribed entries filled in; the buffers are moved out and back so
    // that `data` can be borrowed mutably meanwhile (no allocation).
    let mut qf = std::mem::take(&mut data.q_full);
    let mut qdf = std::mem::take(&mut data.qd_full);
    qf.copy_from_slice(q);
    qdf.copy_from_slice(qd);
    prescribed.apply(t, &mut qf, &mut qdf)?;
    mass_and_bias(model, data, &qf, &qdf);
    data.q_full = qf;
    data.qd_full = qdf;

    for (i, f) in &prescribed.prescribed {
        data.qdd[*i] = f.eval(t)[2];
    }
    let free = &prescribed.free;
    let k = free.len();
    for (a, &fa) in free.iter().enumerate() {
        let mut r = tau[fa] - data.h[fa];
        for (p, _) in &prescribed.prescribed {
            r -= data.m[(fa, *p)] * data.qdd[*p];
        }
        data.rhs[a] = r;
        for (b, &fb) in free.iter().enumerate() {
            data.work[(a, b)] = data.m[(fa, fb)];
        }
    }
    cholesky_in_place(&mut data.work, k, "free-coordinate mass matrix M_ff")?;
    cholesky_solve_in_place(&data.work, k, &mut data.rhs[..k]);
    for (a, &fa) in free.iter().enumerate() {
        data.qdd[fa] = data.rhs[a];
    }
    data.tau_prescribed.iter_mut().for_each(|x| *x = 0.0);
    for (p, _) in &prescribed.prescribed {
        let mut s = data.h[*p];
        for j in 0..model.nv() {
            s += data.m[(*p, j)] * data.qdd[j];
        }
        data.tau_prescribed[*p] = s;
    }
    Ok(&data.qdd)
}
