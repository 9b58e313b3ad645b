//! The optimised CRBA, RNEA and forward dynamics agree with an independent textbook
//! implementation — the recursive Newton–Euler algorithm of Featherstone (2008, Table 5.1) on
//! plain 6×6 Plücker matrices built from the public model description — on random states of
//! the ship-mounted arm (SPEC 2.1), the fixed-base arm and a branched tree with general axes:
//! M(q) from CRBA equals the columns M eⱼ = RNEA(q, 0, eⱼ) without gravity (of both the
//! reference and the crate's own RNEA), h(q, q̇) equals the reference RNEA(q, q̇, 0), and q̈ from
//! the crate's Lᵀ L solve equals M⁻¹(τ − h) solved by nalgebra's LU decomposition.

mod common;

use common::{SHIP_ARM, arm_model, branched_tree, ship_arm_model};
use lacs_multibody::{Data, JointKind, Model, Se3, bias_forces, crba, forward_dynamics, rnea};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Vector3, Vector6};
use proptest::prelude::*;

fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Motion transform from parent to body coordinates for the placement X = (R, p) of the body
/// in its parent: [[Rᵀ, 0], [−Rᵀ[p]ₓ, Rᵀ]] on (ω, v).
fn motion_transform(x: &Se3) -> Matrix6<f64> {
    let rt = x.rot.transpose();
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&rt);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&rt);
    m.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(-rt * skew(&x.trans)));
    m
}

/// Spatial motion cross-product matrix crm(v) on (ω, v).
fn crm(v: &Vector6<f64>) -> Matrix6<f64> {
    let w = skew(&v.fixed_rows::<3>(0).into_owned());
    let l = skew(&v.fixed_rows::<3>(3).into_owned());
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&l);
    m
}

/// Reference RNEA: τ = M q̈ + C q̇ (+ G if `gravity`), Featherstone (2008) Table 5.1.
fn reference_rnea(model: &Model, q: &[f64], qd: &[f64], qdd: &[f64], gravity: bool) -> Vec<f64> {
    let bodies = model.bodies();
    let nb = bodies.len();
    let mut xs = vec![Matrix6::zeros(); nb];
    let mut ss = vec![Vector6::zeros(); nb];
    let mut v = vec![Vector6::zeros(); nb];
    let mut a = vec![Vector6::zeros(); nb];
    let mut f = vec![Vector6::zeros(); nb];
    if gravity {
        a[0].fixed_rows_mut::<3>(3).copy_from(&(-model.gravity()));
    }
    for i in 1..nb {
        let b = &bodies[i];
        let (qi, qdi, qddi) = b
            .coordinate()
            .map_or((0.0, 0.0, 0.0), |j| (q[j], qd[j], qdd[j]));
        let (joint, s) = match b.joint() {
            JointKind::Revolute { axis } => (
                Se3::rotation(axis, qi),
                Vector6::new(axis.x, axis.y, axis.z, 0.0, 0.0, 0.0),
            ),
            JointKind::Prismatic { axis } => (
                Se3::translation(axis.into_inner() * qi),
                Vector6::new(0.0, 0.0, 0.0, axis.x, axis.y, axis.z),
            ),
            JointKind::Fixed => (Se3::identity(), Vector6::zeros()),
        };
        let x = motion_transform(&b.placement().compose(&joint));
        let p = b.parent().index();
        let vj = s * qdi;
        v[i] = x * v[p] + vj;
        a[i] = x * a[p] + s * qddi + crm(&v[i]) * vj;
        let bi = b.inertia();
        let c = skew(&bi.com);
        let mut inertia = Matrix6::zeros();
        inertia
            .fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(bi.inertia - bi.mass * c * c));
        inertia
            .fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(bi.mass * c));
        inertia
            .fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(-bi.mass * c));
        inertia
            .fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(bi.mass * Matrix3::identity()));
        // Forces are (n, f), paired with motions (ω, v); crf(v) = −crm(v)ᵀ.
        f[i] = inertia * a[i] - crm(&v[i]).transpose() * (inertia * v[i]);
        xs[i] = x;
        ss[i] = s;
    }
    let mut tau = vec![0.0; model.nv()];
    for i in (1..nb).rev() {
        if let Some(j) = bodies[i].coordinate() {
            tau[j] = ss[i].dot(&f[i]);
        }
        let p = bodies[i].parent().index();
        if p != 0 {
            let fp = xs[i].transpose() * f[i];
            f[p] += fp;
        }
    }
    tau
}

/// M(q) by columns M eⱼ = `rnea_fn(eⱼ)`.
fn mass_by_columns(n: usize, mut rnea_fn: impl FnMut(&[f64]) -> Vec<f64>) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(n, n);
    for j in 0..n {
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        m.set_column(j, &DVector::from_vec(rnea_fn(&e)));
    }
    m
}

/// Per-row scale max(1, maxⱼ |M_ij|, |h_i|) of the equations of motion: rounding errors in row
/// i are relative to the largest term that enters it.
fn row_scale(m: &DMatrix<f64>, h: &[f64], i: usize) -> f64 {
    (0..m.ncols())
        .map(|j| m[(i, j)].abs())
        .fold(h[i].abs().max(1.0), f64::max)
}

/// Checks CRBA, bias forces and forward dynamics of `model` at (q, q̇, τ) against the
/// reference; returns a description of the first disagreement.
fn check(model: &Model, q: &[f64], qd: &[f64], tau: &[f64]) -> Result<(), String> {
    let n = model.nv();
    let zero = vec![0.0; n];
    let m_ref = mass_by_columns(n, |e| reference_rnea(model, q, &zero, e, false));
    let h_ref = reference_rnea(model, q, qd, &zero, true);

    let mut data = Data::new(model);
    let g = rnea(model, &mut data, q, &zero, &zero).unwrap().to_vec();
    let m_own = mass_by_columns(n, |e| {
        let t = rnea(model, &mut data, q, &zero, e).unwrap();
        t.iter().zip(&g).map(|(a, b)| a - b).collect()
    });
    let m = crba(model, &mut data, q).unwrap().clone();
    let h = bias_forces(model, &mut data, q, qd).unwrap().to_vec();
    for i in 0..n {
        let tol = 1e-10 * row_scale(&m_ref, &h_ref, i);
        for j in 0..n {
            let (a, r, o) = (m[(i, j)], m_ref[(i, j)], m_own[(i, j)]);
            if (a - r).abs() > tol || (a - o).abs() > tol {
                return Err(format!("M[{i},{j}]: crba {a}, reference {r}, own rnea {o}"));
            }
        }
        if (h[i] - h_ref[i]).abs() > tol {
            return Err(format!("h[{i}]: {} vs reference {}", h[i], h_ref[i]));
        }
    }

    let rhs = DVector::from_iterator(n, tau.iter().zip(&h_ref).map(|(t, h)| t - h));
    let qdd_ref = m_ref
        .clone()
        .lu()
        .solve(&rhs)
        .ok_or("reference M is singular")?;
    let qdd = forward_dynamics(model, &mut data, q, qd, tau).unwrap();
    let scale = 1.0 + qdd_ref.amax();
    for i in 0..n {
        // κ(M) of the ship arm is about 1e7 (hull 1e5 kg, arm moments 1e-2 kg m²): rounding
        // differences between the two solvers reach ~1e-9 relative.
        if (qdd[i] - qdd_ref[i]).abs() > 1e-8 * scale {
            return Err(format!("qdd[{i}]: {} vs LU {}", qdd[i], qdd_ref[i]));
        }
    }
    Ok(())
}

fn state(n: usize) -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    (
        prop::collection::vec(-3.2..3.2_f64, n),
        prop::collection::vec(-2.0..2.0_f64, n),
        prop::collection::vec(-5.0..5.0_f64, n),
    )
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn ship_arm_matches_reference((q, qd, tau) in state(6)) {
        let model = ship_arm_model(&SHIP_ARM);
        prop_assert_eq!(check(&model, &q, &qd, &tau), Ok(()));
    }

    #[test]
    fn fixed_arm_matches_reference((q, qd, tau) in state(3)) {
        let model = arm_model(&SHIP_ARM);
        prop_assert_eq!(check(&model, &q, &qd, &tau), Ok(()));
    }

    #[test]
    fn branched_tree_matches_reference(seed in 0..1000_u64, (q, qd, tau) in state(7)) {
        let model = branched_tree(seed);
        prop_assert_eq!(model.nv(), 7);
        prop_assert_eq!(check(&model, &q, &qd, &tau), Ok(()));
    }
}
