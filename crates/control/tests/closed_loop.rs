//! Behavioural closed-loop checks on the scalar plant ṙ = −r + u + 0.5 with our own RK4 loop (no
//! delay): the filtered controller cancels the constant disturbance within the filter bandwidth
//! (u → −0.5, r → 0), and the reference term K_d y_d of (4.69) makes y = r track y_d.

use lacs_control::adaptive::{AdaptiveController, AdaptiveParams, Variant, reference_gain};
use nalgebra::DMatrix;

const DISTURBANCE: f64 = 0.5;

/// Scalar tuning: A_m = −1 (the plant's own pole, so η = 0.5 is the whole uncertainty), Γ = 1e4,
/// A_sp = −0.1√Γ = −10, k = 10, θ_b = σ_b = 100, ε = 0.1.
fn scalar_params(variant: Variant, k_d: Option<f64>) -> AdaptiveParams {
    let mut p = AdaptiveParams::chapter2(
        DMatrix::from_element(1, 1, -1.0),
        1e4,
        10.0,
        100.0,
        100.0,
        0.1,
    )
    .unwrap();
    p.variant = variant;
    p.k_d = k_d.map(|k| DMatrix::from_element(1, 1, k));
    p
}

/// Result of a run: final r, final u, and the largest |r| over the last second.
struct Run {
    r: f64,
    u: f64,
    tail_max_dev: f64,
}

/// RK4 on z = [r, controller state] with step h over [0, t_end]. The running maximum ‖r_t‖∞ is
/// stored at accepted steps and combined with the stage value inside each stage.
fn simulate(c: &AdaptiveController, r0: f64, y_d: f64, h: f64, t_end: f64) -> Run {
    let nc = c.state_dim();
    let mut z = vec![0.0; 1 + nc];
    z[0] = r0;
    c.initial_state(&[r0], &mut z[1..]);
    let mut r_max_stored = r0.abs();
    let yd = [y_d];
    let y_d_slice: &[f64] = if c.reference_dim() > 0 { &yd } else { &[] };
    let rhs = |z: &[f64], r_max_stored: f64, dz: &mut [f64]| {
        let r = z[0];
        let r_max = r_max_stored.max(r.abs());
        let mut u = [0.0];
        c.control(&z[1..], r_max, y_d_slice, &mut u);
        dz[0] = -r + u[0] + DISTURBANCE;
        c.derivative(&z[1..], &[r], r_max, &u, y_d_slice, &mut dz[1..]);
    };
    let steps = (t_end / h).round() as usize;
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
        vec![0.0; 1 + nc],
        vec![0.0; 1 + nc],
        vec![0.0; 1 + nc],
        vec![0.0; 1 + nc],
        vec![0.0; 1 + nc],
    );
    let target = y_d_slice.first().map_or(0.0, |_| y_d);
    let mut tail_max_dev: f64 = 0.0;
    for step in 0..steps {
        rhs(&z, r_max_stored, &mut k1);
        for i in 0..z.len() {
            tmp[i] = z[i] + 0.5 * h * k1[i];
        }
        rhs(&tmp, r_max_stored, &mut k2);
        for i in 0..z.len() {
            tmp[i] = z[i] + 0.5 * h * k2[i];
        }
        rhs(&tmp, r_max_stored, &mut k3);
        for i in 0..z.len() {
            tmp[i] = z[i] + h * k3[i];
        }
        rhs(&tmp, r_max_stored, &mut k4);
        for i in 0..z.len() {
            z[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        r_max_stored = r_max_stored.max(z[0].abs());
        assert!(z.iter().all(|v| v.is_finite()), "diverged at step {step}");
        if (step + 1) as f64 * h > t_end - 1.0 {
            tail_max_dev = tail_max_dev.max((z[0] - target).abs());
        }
    }
    let mut u = [0.0];
    c.control(&z[1..], r_max_stored, y_d_slice, &mut u);
    Run {
        r: z[0],
        u: u[0],
        tail_max_dev,
    }
}

#[test]
fn filtered_controller_cancels_a_constant_disturbance() {
    let c = AdaptiveController::new(scalar_params(Variant::Filtered, None)).unwrap();
    let run = simulate(&c, 1.0, 0.0, 1e-3, 10.0);
    // Equilibrium of plant + (2.72)–(2.75): r̃ = 0, θ̂ m + σ̂ = 0.5, u = −0.5, r = 0. Once the fast
    // adaptation has cancelled η, r follows the desired dynamics ṙ ≈ A_m r = −r, so
    // |r(t)| ≈ e^{−t}: 4.5e-5 at t = 10 and 1.2e-4 at t = 9.
    assert!(run.r.abs() < 1e-4, "r(10) = {}", run.r);
    assert!((run.u + DISTURBANCE).abs() < 1e-6, "u(10) = {}", run.u);
    assert!(
        run.tail_max_dev < 2e-4,
        "max |r| over [9, 10] = {}",
        run.tail_max_dev
    );
}

#[test]
fn model_reference_controller_also_cancels_it_without_delay() {
    let c = AdaptiveController::new(scalar_params(Variant::ModelReference, None)).unwrap();
    let run = simulate(&c, 1.0, 0.0, 1e-3, 10.0);
    assert!(run.r.abs() < 1e-4, "r(10) = {}", run.r);
    assert!((run.u + DISTURBANCE).abs() < 1e-6, "u(10) = {}", run.u);
}

#[test]
fn reference_term_makes_the_output_track_y_d_4_69() {
    // D = 1, A_m = −1, B = 1 ⇒ K_d = (D A_m⁻¹ B)⁻¹ = −1 (4.5). At equilibrium
    // u = −0.5 − K_d y_d = 0.5 and ṙ = −r + u + 0.5 = 0 ⇒ r = y_d = 1.
    let k_d = reference_gain(
        &DMatrix::from_element(1, 1, -1.0),
        &DMatrix::from_element(1, 1, 1.0),
        &DMatrix::from_element(1, 1, 1.0),
    )
    .unwrap()[(0, 0)];
    assert_eq!(k_d, -1.0);
    let c = AdaptiveController::new(scalar_params(Variant::Filtered, Some(k_d))).unwrap();
    let run = simulate(&c, 0.0, 1.0, 1e-3, 10.0);
    // As above, the approach to r = 1 runs at the desired rate A_m = −1 (≈ e^{−t}).
    assert!((run.r - 1.0).abs() < 1e-4, "r(10) = {}", run.r);
    assert!((run.u - 0.5).abs() < 1e-6, "u(10) = {}", run.u);
    assert!(
        run.tail_max_dev < 2e-4,
        "max |r − 1| over [9, 10] = {}",
        run.tail_max_dev
    );
}
