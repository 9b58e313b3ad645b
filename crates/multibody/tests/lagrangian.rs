//! M(q), G(q) and C(q, q̇) q̇ against the Lagrangian definitions, by finite differences, on a
//! 2-link planar arm, the SPEC 2.1 arm on a 3-DOF (surge, heave, roll) ship and a branched tree:
//! M = ∂²T/∂q̇², G = ∂U/∂q, (C q̇)_i = Σ_jk (∂M_ij/∂q_k − ½ ∂M_jk/∂q_i) q̇_j q̇_k.

mod common;

use common::{
    Rng, SHIP_ARM, TWO_LINK, branched_tree, rel_diff, richardson, ship_arm_model, two_link_model,
};
use lacs_multibody::{
    Data, Model, coriolis_forces, crba, gravity_forces, kinetic_energy, potential_energy,
};

fn models() -> Vec<(&'static str, Model)> {
    vec![
        ("two_link", two_link_model(&TWO_LINK)),
        ("ship_arm", ship_arm_model(&SHIP_ARM)),
        ("branched_tree_1", branched_tree(1)),
        ("branched_tree_2", branched_tree(2)),
    ]
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_at_random_states() {
    for (name, model) in models() {
        let mut data = Data::new(&model);
        let mut rng = Rng::new(11);
        for _ in 0..20 {
            let q = rng.vec(model.nv(), -3.0, 3.0);
            let m = crba(&model, &mut data, &q).unwrap().clone();
            let asym = (&m - m.transpose()).amax() / m.amax();
            assert!(asym <= 1e-15, "{name}: asymmetry {asym}");
            let eig = m.symmetric_eigenvalues();
            assert!(eig.min() > 0.0, "{name}: eigenvalues {eig}");
        }
    }
}

#[test]
fn mass_matrix_is_hessian_of_kinetic_energy() {
    // T is exactly quadratic in q̇, so the 4-point mixed central difference is exact up to
    // rounding for any step; T comes from body velocities, independently of CRBA.
    for (name, model) in models() {
        let n = model.nv();
        let mut data = Data::new(&model);
        let mut rng = Rng::new(12);
        for _ in 0..5 {
            let q = rng.vec(n, -3.0, 3.0);
            let qd = rng.vec(n, -1.0, 1.0);
            let m = crba(&model, &mut data, &q).unwrap().clone();
            let h = 0.5;
            let mut t = |i: usize, si: f64, j: usize, sj: f64| {
                let mut v = qd.clone();
                v[i] += si * h;
                v[j] += sj * h;
                kinetic_energy(&model, &mut data, &q, &v).unwrap()
            };
            let mut fd = vec![0.0; n * n];
            for i in 0..n {
                for j in 0..n {
                    fd[i * n + j] = (t(i, 1.0, j, 1.0) - t(i, 1.0, j, -1.0) - t(i, -1.0, j, 1.0)
                        + t(i, -1.0, j, -1.0))
                        / (4.0 * h * h);
                }
            }
            let mv: Vec<f64> = (0..n * n).map(|k| m[(k / n, k % n)]).collect();
            let e = rel_diff(&fd, &mv);
            assert!(e <= 1e-11, "{name}: M vs Hessian of T, relative error {e}");
            // And T = ½ q̇ᵀ M q̇ itself.
            let t0 = kinetic_energy(&model, &mut data, &q, &qd).unwrap();
            let qmq = 0.5
                * (0..n)
                    .map(|i| (0..n).map(|j| qd[i] * m[(i, j)] * qd[j]).sum::<f64>())
                    .sum::<f64>();
            assert!(
                (t0 - qmq).abs() <= 1e-12 * t0.abs().max(1.0),
                "{name}: T {t0} vs {qmq}"
            );
        }
    }
}

#[test]
fn gravity_forces_are_gradient_of_potential() {
    for (name, model) in models() {
        let n = model.nv();
        let mut data = Data::new(&model);
        let mut rng = Rng::new(13);
        for _ in 0..5 {
            let q = rng.vec(n, -3.0, 3.0);
            let g = gravity_forces(&model, &mut data, &q).unwrap().to_vec();
            let mut fd = vec![0.0; n];
            for (i, fdi) in fd.iter_mut().enumerate() {
                *fdi = richardson(
                    &mut |h| {
                        let mut x = q.clone();
                        x[i] += h;
                        potential_energy(&model, &mut data, &x).unwrap()
                    },
                    1e-3,
                );
            }
            let e = rel_diff(&fd, &g);
            assert!(
                e <= 1e-9,
                "{name}: G vs ∂U/∂q, relative error {e}\n{fd:?}\n{g:?}"
            );
        }
    }
}

#[test]
fn coriolis_matches_christoffel_formula() {
    for (name, model) in models() {
        let n = model.nv();
        let mut data = Data::new(&model);
        let mut rng = Rng::new(14);
        for _ in 0..3 {
            let q = rng.vec(n, -3.0, 3.0);
            let qd = rng.vec(n, -1.0, 1.0);
            // dm[k][(i, j)] = ∂M_ij/∂q_k
            let dm: Vec<nalgebra::DMatrix<f64>> = (0..n)
                .map(|k| {
                    nalgebra::DMatrix::from_fn(n, n, |i, j| {
                        richardson(
                            &mut |h| {
                                let mut x = q.clone();
                                x[k] += h;
                                crba(&model, &mut data, &x).unwrap()[(i, j)]
                            },
                            1e-3,
                        )
                    })
                })
                .collect();
            let mut expected = vec![0.0; n];
            for (i, e) in expected.iter_mut().enumerate() {
                for j in 0..n {
                    for k in 0..n {
                        *e += (dm[k][(i, j)] - 0.5 * dm[i][(j, k)]) * qd[j] * qd[k];
                    }
                }
            }
            let c = coriolis_forces(&model, &mut data, &q, &qd).unwrap();
            let e = rel_diff(c, &expected);
            assert!(e <= 1e-9, "{name}: C q̇ vs Christoffel, relative error {e}");
        }
    }
}
