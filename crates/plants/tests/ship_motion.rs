//! Fig 2.3: the ship's motion under the sea forcing (2.93) — peak-to-peak roll, surge and heave —
//! with the arm uncontrolled (u = 0) and with the arm held by a stiff joint servo; and the Sec 6.9
//! ship (≈ 63° roll peak-to-peak).
#![allow(clippy::needless_range_loop)] // index loops mirror the matrix notation

mod common;

use common::{PlantOde, integrate, peak_to_peak};
use lacs_plants::Plant;
use lacs_plants::ship_arm::{SINUSOID_Q0, ShipArm};
use lacs_plants::ship_arms::{ShipArms, ShipParams};

const PHI: usize = 3;
const X: usize = 4;
const Z: usize = 5;

/// Peak-to-peak of the steady response of m ÿ + c ẏ + k y = F sin ωt.
fn linear_p2p(m: f64, c: f64, k: f64, f: f64, w: f64) -> f64 {
    2.0 * f / ((k - m * w * w).powi(2) + (c * w).powi(2)).sqrt()
}

/// Ship motion (roll °, x m, z m) peak-to-peak over [0, 20] s and over [60, 80] s (steady).
fn ship_motion(held: bool) -> ([f64; 3], [f64; 3], f64) {
    let plant = ShipArm::paper();
    let x0 = plant.initial_state(SINUSOID_Q0);
    let hold = move |_t: f64, x: &[f64], u: &mut [f64]| {
        for i in 0..3 {
            u[i] = if held {
                -4000.0 * (x[i] - SINUSOID_Q0[i]) - 200.0 * x[6 + i]
            } else {
                0.0
            };
        }
    };
    let mut ode = PlantOde::with_control(&plant, x0, hold);
    let sol = integrate(&mut ode, 80.0, 0.005, 1e-9, 1e-9);
    let p20 = [PHI, X, Z].map(|i| peak_to_peak(&sol, i, 0.0, 20.0));
    let steady = [PHI, X, Z].map(|i| peak_to_peak(&sol, i, 60.0, 80.0));
    let z_min = sol.component(Z).fold(f64::INFINITY, f64::min);
    (
        [p20[0].to_degrees(), p20[1], p20[2]],
        [steady[0].to_degrees(), steady[1], steady[2]],
        z_min,
    )
}

#[test]
fn fig_2_3_ship_motion_peak_to_peak_76_deg_and_2_m() {
    for held in [false, true] {
        let (p20, steady, z_min) = ship_motion(held);
        println!(
            "held = {held}: 0–20 s p2p roll {:.2}°, x {:.3} m, z {:.3} m; steady roll {:.2}°, x {:.3} m, z {:.3} m; min z {z_min:.3} m",
            p20[0], p20[1], p20[2], steady[0], steady[1], steady[2]
        );
        // The paper: ≈ 76° roll and ≈ 2 m in x and z over the 20 s run (Sec 2.5.1, Fig 2.3).
        assert!((p20[0] - 76.0).abs() < 1.5, "roll p2p {:.2}°", p20[0]);
        assert!((p20[1] - 2.0).abs() < 0.15, "x p2p {:.3} m", p20[1]);
        assert!((p20[2] - 2.0).abs() < 0.15, "z p2p {:.3} m", p20[2]);
        // The floating equilibrium: the ship oscillates about z = 0 instead of first sinking
        // by m g / K_z ≈ 3.3 m.
        assert!(z_min > -1.2, "min z_b {z_min}");
        // Steady state against the linear sea model (the arm's 15 kg barely matters).
        let s = ShipParams::sec_2_5();
        let m_tot = s.mass + 15.0;
        let roll = linear_p2p(s.roll_inertia, s.c_phi, s.k_phi, 3e7, 0.5).to_degrees();
        let x = linear_p2p(m_tot, s.c_x, s.k_x, 3e5, 0.5);
        let z = linear_p2p(m_tot, s.c_z, s.k_z, 3e5, 0.5);
        assert!(
            (steady[0] / roll - 1.0).abs() < 5e-3,
            "{} vs {roll}",
            steady[0]
        );
        assert!((steady[1] / x - 1.0).abs() < 5e-3, "{} vs {x}", steady[1]);
        assert!((steady[2] / z - 1.0).abs() < 5e-3, "{} vs {z}", steady[2]);
    }
}

#[test]
fn sec_6_9_ship_rolls_63_deg_peak_to_peak_over_20_s() {
    // Table 6.1 arms uncontrolled on the Sec 6.9 ship (D_pp,1 = 2.5e7 sin 0.5t).
    let plant = ShipArms::table_6_1();
    let x0 = plant.initial_state();
    let phi = 12;
    assert_eq!(plant.state_names()[phi], "phi_b_rad");
    let mut ode = PlantOde::passive(&plant, x0);
    let sol = integrate(&mut ode, 20.0, 0.005, 1e-8, 1e-8);
    let roll = peak_to_peak(&sol, phi, 0.0, 20.0).to_degrees();
    let (x, z) = (
        peak_to_peak(&sol, 13, 0.0, 20.0),
        peak_to_peak(&sol, 14, 0.0, 20.0),
    );
    println!("Sec 6.9 ship, 0–20 s: roll {roll:.2}°, x {x:.3} m, z {z:.3} m");
    assert!((roll - 63.0).abs() < 1.5, "roll p2p {roll:.2}°");
    assert!(
        (x - 2.0).abs() < 0.2 && (z - 2.0).abs() < 0.2,
        "x {x}, z {z}"
    );
}
