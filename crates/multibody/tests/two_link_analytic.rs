//! The planar two-link arm against the textbook closed forms (e.g. Spong, Hutchinson &
//! Vidyasagar, *Robot Modeling and Control*, Sec. 7.4.1), to 1e-12.

mod common;

use common::{Rng, TWO_LINK, two_link_model};
use lacs_multibody::{Data, coriolis_forces, crba, gravity_forces, rnea};

#[test]
fn two_link_mass_gravity_coriolis_match_closed_forms() {
    let p = TWO_LINK;
    let model = two_link_model(&p);
    let mut data = Data::new(&model);
    let mut rng = Rng::new(21);
    for _ in 0..50 {
        let q = rng.vec(2, -3.2, 3.2);
        let qd = rng.vec(2, -2.0, 2.0);
        let qdd = rng.vec(2, -2.0, 2.0);
        let (c1, c2, c12) = (q[0].cos(), q[1].cos(), (q[0] + q[1]).cos());
        let s2 = q[1].sin();
        let m11 = p.m1 * p.lc1 * p.lc1
            + p.m2 * (p.l1 * p.l1 + p.lc2 * p.lc2 + 2.0 * p.l1 * p.lc2 * c2)
            + p.i1
            + p.i2;
        let m12 = p.m2 * (p.lc2 * p.lc2 + p.l1 * p.lc2 * c2) + p.i2;
        let m22 = p.m2 * p.lc2 * p.lc2 + p.i2;
        let hc = -p.m2 * p.l1 * p.lc2 * s2;
        let cq = [
            hc * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]),
            -hc * qd[0] * qd[0],
        ];
        let g = [
            (p.m1 * p.lc1 + p.m2 * p.l1) * p.g * c1 + p.m2 * p.lc2 * p.g * c12,
            p.m2 * p.lc2 * p.g * c12,
        ];

        let m = crba(&model, &mut data, &q).unwrap();
        for (got, want) in [m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]]
            .into_iter()
            .zip([m11, m12, m12, m22])
        {
            assert!((got - want).abs() <= 1e-12, "M entry {got} vs {want}");
        }
        let gg = gravity_forces(&model, &mut data, &q).unwrap().to_vec();
        let cc = coriolis_forces(&model, &mut data, &q, &qd)
            .unwrap()
            .to_vec();
        for i in 0..2 {
            assert!(
                (gg[i] - g[i]).abs() <= 1e-12,
                "G[{i}] {} vs {}",
                gg[i],
                g[i]
            );
            assert!(
                (cc[i] - cq[i]).abs() <= 1e-12,
                "Cq̇[{i}] {} vs {}",
                cc[i],
                cq[i]
            );
        }
        let tau = rnea(&model, &mut data, &q, &qd, &qdd).unwrap();
        let want = [
            m11 * qdd[0] + m12 * qdd[1] + cq[0] + g[0],
            m12 * qdd[0] + m22 * qdd[1] + cq[1] + g[1],
        ];
        for i in 0..2 {
            assert!(
                (tau[i] - want[i]).abs() <= 1e-12,
                "τ[{i}] {} vs {}",
                tau[i],
                want[i]
            );
        }
    }
}
