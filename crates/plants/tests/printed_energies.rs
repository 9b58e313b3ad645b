//! Cross-checks of the derived models against the printed energies (2.90), (2.91) of the ship arm
//! and (2.94), (2.95) of the rover, term by term where the print is legible; where the print
//! disagrees, the derivation from the kinematic description is asserted and the size of the
//! printed discrepancy is pinned down (see the `ship_arm` and `rover` module docs).
#![allow(clippy::needless_range_loop)] // index loops mirror the matrix notation

mod common;

use common::Rng;
use lacs_plants::rover::Rover;
use lacs_plants::ship_arm::ShipArm;

/// Cylinder moments: transverse J = m(3r² + L²)/12 and polar J_p = m r²/2, r = L/5.
fn cyl(m: f64, l: f64) -> (f64, f64) {
    let r = l / 5.0;
    (m * (3.0 * r * r + l * l) / 12.0, 0.5 * m * r * r)
}

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-10 * a.abs().max(b.abs()).max(1.0),
        "{what}: {a} vs {b}"
    );
}

#[test]
fn ship_arm_matches_2_90_and_2_91_where_legible() {
    let (l1, l2, m1, m2, me, d_a, g) = (0.25, 0.2, 6.0, 4.0, 5.0, 3.0, 9.81);
    let m_arm = m1 + m2 + me;
    let (mh1, mh2, mh3) = (0.5 * m1 + m2 + me, 0.5 * m2 + me, m_arm + 1e5);
    let (mh4, mh5) = (0.25 * m1 + m2 + me, 0.25 * m2 + me);
    let ((j1, j1p), (j2, j2p)) = (cyl(m1, l1), cyl(m2, l2));
    let plant = ShipArm::paper();
    let mut rng = Rng::new(21);
    for _ in 0..20 {
        let q = rng.vec(6, -2.5, 2.5);
        let ins = plant.inspect(&q, &[0.0; 6]).unwrap();
        let m = &ins.m;
        let (s1, c1) = q[0].sin_cos();
        let (s12, c12) = (q[0] + q[1]).sin_cos();
        let c2 = q[1].cos();
        let s3 = q[2].sin();
        let (sb, cb) = q[3].sin_cos();
        // (2.90): the arm block.
        close(
            m[0][0],
            j1 + j2 + l1 * l1 * mh4 + l2 * l2 * mh5 + 2.0 * l1 * l2 * mh2 * c2,
            "M11",
        );
        close(m[1][1], j2 + l2 * l2 * mh5, "M22");
        close(m[0][1], j2 + l2 * l2 * mh5 + l1 * l2 * mh2 * c2, "M12");
        // q̇3²: ½ M33 with M33 = J1 s1² + J1p c1² + J2 s12² + J2p c12² + L1² m̂4 s1²
        // + L2² m̂5 s12² + 2 L1 L2 m̂2 s1 s12 (the legible reading of (2.90)'s first lines).
        let m33 = j1 * s1 * s1
            + j1p * c1 * c1
            + j2 * s12 * s12
            + j2p * c12 * c12
            + l1 * l1 * mh4 * s1 * s1
            + l2 * l2 * mh5 * s12 * s12
            + 2.0 * l1 * l2 * mh2 * s1 * s12;
        close(m[2][2], m33, "M33");
        // ½ m̂3 (ẋ_b² + ż_b²).
        close(m[4][4], mh3, "Mxx");
        close(m[5][5], mh3, "Mzz");
        close(m[4][5], 0.0, "Mxz");
        // ẋ_b φ̇_b and ż_b φ̇_b couplings with d_A (m1 + m2 + m_e) for the printed d_A m̂3.
        let k = d_a * m_arm + l1 * mh1 * s1 * s3 + l2 * mh2 * s12 * s3;
        let x_phi = l1 * mh1 * c1 * cb + l2 * mh2 * c12 * cb - k * sb;
        let z_phi = -(cb * k + (l1 * mh1 * c1 + l2 * mh2 * c12) * sb);
        close(m[4][3], x_phi, "Mx,phi");
        close(m[5][3], z_phi, "Mz,phi");
        // (2.91) without the springs, plus the −g (L1 m̂1 s1 + L2 m̂2 s12) s3 s_b it omits.
        let printed_u =
            g * (l1 * mh1 * c1 * cb + l2 * mh2 * c12 * cb - d_a * m_arm * sb + mh3 * q[5]);
        let missing = -g * (l1 * mh1 * s1 + l2 * mh2 * s12) * s3 * sb;
        close(ins.potential_energy, printed_u + missing, "U");
    }
    // Where s3 s_b = 0 the printed (2.91) is exact.
    let q = [0.7, -0.4, 0.0, 0.3, 0.2, -0.1];
    let ins = plant.inspect(&q, &[0.0; 6]).unwrap();
    let (c1, c12, cb, sb) = (0.7_f64.cos(), 0.3_f64.cos(), 0.3_f64.cos(), 0.3_f64.sin());
    let printed_u = g * (l1 * mh1 * c1 * cb + l2 * mh2 * c12 * cb - d_a * m_arm * sb - mh3 * 0.1);
    close(ins.potential_energy, printed_u, "U at q3 = 0");
}

#[test]
fn rover_matches_2_94_and_2_95_where_legible() {
    let (l1, l2, m1, m2, me, l_ba, mp, g) = (0.25, 0.2, 6.0, 5.0, 5.0, 0.1, 20.0, 9.81);
    let m_arm = m1 + m2 + me;
    let (mh1, mh2) = (0.5 * m1 + m2 + me, 0.5 * m2 + me);
    let (mh4, mh5, mh8) = (0.25 * m1 + m2 + me, 0.25 * m2 + me, m_arm + mp);
    let ((j1, _), (j2, _)) = (cyl(m1, l1), cyl(m2, l2));
    let j_p = 1.75;
    let plant = Rover::paper();
    let mut rng = Rng::new(22);
    for _ in 0..20 {
        // [q1, q2, phi_p, phi_h, x_v, y_v]
        let q = rng.vec(6, -2.5, 2.5);
        let ins = plant.inspect(&q, &[0.0; 6]).unwrap();
        let m = &ins.m;
        let (s1, c2) = (q[0].sin(), q[1].cos());
        let s12 = (q[0] + q[1]).sin();
        let arm11 = j1 + j2 + l2 * l2 * mh5 + l1 * l1 * mh4 + 2.0 * l1 * l2 * mh2 * c2;
        let arm12 = j2 + l2 * l2 * mh5 + l1 * l2 * mh2 * c2;
        // (2.94): the arm block and ½ m̂8 (ẋ² + ẏ²).
        close(m[0][0], arm11, "M11");
        close(m[1][1], j2 + l2 * l2 * mh5, "M22");
        close(m[0][1], arm12, "M12");
        close(m[4][4], mh8, "Mxx");
        close(m[5][5], mh8, "Myy");
        close(m[4][5], 0.0, "Mxy");
        // φ̇_p terms, with the payload in the L_BA terms that (2.94) leaves out
        // (L_BA² m̂6 → L_BA² (m1 + m2 + m_e), m̂7 → m̂1, m2 → m̂2).
        let lever = l1 * mh1 * s1 + l2 * mh2 * s12;
        close(
            m[2][2],
            arm11 + j_p + l_ba * l_ba * m_arm + 2.0 * l_ba * lever,
            "Mpp",
        );
        close(m[2][0], arm11 + l_ba * lever, "Mp1");
        close(m[2][1], arm12 + l_ba * l2 * mh2 * s12, "Mp2");
        // (2.95) corrected: g (L1 m̂1 cos(q1 + φ_p) + L2 m̂2 cos(q1 + q2 + φ_p)
        // − L_BA (m1 + m2 + m_e) sin φ_p).
        let p = q[2];
        let u = g
            * (l1 * mh1 * (q[0] + p).cos() + l2 * mh2 * (q[0] + q[1] + p).cos()
                - l_ba * m_arm * p.sin());
        close(ins.potential_energy, u, "U");
        // At φ_p = 0 the printed (2.95) agrees.
        let mut q0 = q.clone();
        q0[2] = 0.0;
        let ins0 = plant.inspect(&q0, &[0.0; 6]).unwrap();
        let printed = g * (l1 * mh1 * q[0].cos() + l2 * mh2 * (q[0] + q[1]).cos());
        close(ins0.potential_energy, printed, "U at phi_p = 0");
    }
}
