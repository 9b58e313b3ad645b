//! Velocity constraints A(q) q̇ = 0 reduced to independent velocities, q̇ = S(q) v
//! (dissertation (2.98)–(2.100), Sec. 2.6.1, e.g. a wheel that cannot slip sideways).
//!
//! The columns of S(q) (n×k) span the null space of A(q). Substituting q̇ = S v and
//! q̈ = S v̇ + Ṡ v into M q̈ + h = τ + Aᵀ ℓ and multiplying by Sᵀ (Sᵀ Aᵀ = 0 removes the
//! multiplier ℓ) gives
//!
//! ```text
//! (Sᵀ M S) v̇ = Sᵀ (τ − h(q, S v) − M Ṡ v)
//! ```
//!
//! The printed (2.100) omits the term M Ṡ v, which vanishes only when S is constant along the
//! motion; it is kept here. The state is (q, v) with q̇ = S(q) v.

use nalgebra::DMatrix;

use crate::algorithms::{check_data, mass_and_bias};
use crate::data::Data;
use crate::error::{Result, check_len};
use crate::linalg::{cholesky_in_place, cholesky_solve_in_place};
use crate::model::Model;

/// A user-supplied velocity map q̇ = S(q) v and its time derivative.
pub trait VelocityMap {
    /// Number of independent velocities k (columns of S).
    fn num_velocities(&self) -> usize;

    /// Writes S(q) into `s` (n×k, already sized; every entry must be written).
    fn s_matrix(&self, q: &[f64], s: &mut DMatrix<f64>);

    /// Writes Ṡ(q, q̇) v, with q̇ = S(q) v, into `out` (length n).
    fn s_dot_v(&self, q: &[f64], v: &[f64], out: &mut [f64]);
}

/// Workspace and results of [`constrained_forward_dynamics`] for one model and one map.
#[derive(Clone, Debug)]
pub struct ConstraintData {
    nv: usize,
    k: usize,
    s: DMatrix<f64>,
    ms: DMatrix<f64>,
    mr: DMatrix<f64>,
    chol: DMatrix<f64>,
    sdv: Vec<f64>,
    qd: Vec<f64>,
    tmp: Vec<f64>,
    br: Vec<f64>,
    vd: Vec<f64>,
}

impl ConstraintData {
    /// Allocates the workspace for `model` and `map`.
    pub fn new(model: &Model, map: &impl VelocityMap) -> Self {
        let n = model.nv();
        let k = map.num_velocities();
        Self {
            nv: n,
            k,
            s: DMatrix::zeros(n, k),
            ms: DMatrix::zeros(n, k),
            mr: DMatrix::zeros(k, k),
            chol: DMatrix::zeros(k, k),
            sdv: vec![0.0; n],
            qd: vec![0.0; n],
            tmp: vec![0.0; n],
            br: vec![0.0; k],
            vd: vec![0.0; k],
        }
    }

    /// S(q) of the last call.
    pub fn s(&self) -> &DMatrix<f64> {
        &self.s
    }

    /// Reduced mass matrix Sᵀ M S of the last call ((2.100), left-hand side).
    pub fn reduced_mass_matrix(&self) -> &DMatrix<f64> {
        &self.mr
    }

    /// Reduced bias Sᵀ (h + M Ṡ v) of the last call.
    pub fn reduced_bias(&self) -> &[f64] {
        &self.br
    }

    /// q̇ = S(q) v of the last call (2.98).
    pub fn qd(&self) -> &[f64] {
        &self.qd
    }

    /// v̇ of the last call.
    pub fn vd(&self) -> &[f64] {
        &self.vd
    }
}

/// The rates of the reduced state (q, v).
#[derive(Clone, Copy, Debug)]
pub struct ConstrainedRates<'a> {
    /// q̇ = S(q) v (2.98).
    pub qd: &'a [f64],
    /// v̇ = (Sᵀ M S)⁻¹ Sᵀ (τ − h − M Ṡ v).
    pub vd: &'a [f64],
}

/// Forward dynamics of the constrained system in independent velocities (2.98)–(2.100):
/// q̇ = S v, v̇ = (Sᵀ M S)⁻¹ Sᵀ (τ − h(q, q̇) − M Ṡ v), where τ (length n) holds all applied
/// generalised forces.
pub fn constrained_forward_dynamics<'c>(
    model: &Model,
    data: &mut Data,
    cdata: &'c mut ConstraintData,
    map: &impl VelocityMap,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<ConstrainedRates<'c>> {
    check_data(model, data)?;
    let n = model.nv();
    check_len("ConstraintData (coordinates)", cdata.nv, n)?;
    check_len("ConstraintData (velocities)", cdata.k, map.num_velocities())?;
    check_len("q", q.len(), n)?;
    check_len("v", v.len(), cdata.k)?;
    check_len("tau", tau.len(), n)?;
    let c = cdata;
    map.s_matrix(q, &mut c.s);
    check_len("S(q) rows", c.s.nrows(), n)?;
    check_len("S(q) columns", c.s.ncols(), c.k)?;
    map.s_dot_v(q, v, &mut c.sdv);
    for i in 0..n {
        c.qd[i] = (0..c.k).map(|j| c.s[(i, j)] * v[j]).sum();
    }
    mass_and_bias(model, data, q, &c.qd);
    // tmp = h + M Ṡ v; reduced bias = Sᵀ tmp.
    for i in 0..n {
        c.tmp[i] = data.h[i] + (0..n).map(|j| data.m[(i, j)] * c.sdv[j]).sum::<f64>();
    }
    c.ms.gemm(1.0, &data.m, &c.s, 0.0);
    c.mr.gemm_tr(1.0, &c.s, &c.ms, 0.0);
    for a in 0..c.k {
        c.br[a] = (0..n).map(|i| c.s[(i, a)] * c.tmp[i]).sum();
        c.vd[a] = (0..n).map(|i| c.s[(i, a)] * tau[i]).sum::<f64>() - c.br[a];
    }
    c.chol.copy_from(&c.mr);
    cholesky_in_place(&mut c.chol, c.k, "reduced mass matrix SᵀMS")?;
    cholesky_solve_in_place(&c.chol, c.k, &mut c.vd);
    Ok(ConstrainedRates {
        qd: &c.qd,
        vd: &c.vd,
    })
}
