//! Properties (2.34) and (2.35) of the projection operator (2.32)–(2.33), its identity in the
//! interior, and its continuity across the surfaces f = 0 and yᵀ∇f = 0.

use lacs_control::projection::{convex_bound, proj, proj_in_place, proj_jacobian};
use proptest::prelude::*;

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// A vector of the given length scaled to Euclidean norm `radius` (a zero draw becomes e₁).
fn scaled(dir: &[f64], radius: f64) -> Vec<f64> {
    let n = norm(dir);
    if n < 1e-9 {
        let mut e = vec![0.0; dir.len()];
        e[0] = radius;
        return e;
    }
    dir.iter().map(|v| v * radius / n).collect()
}

/// (dimension, x_b, eps) with 0 < eps < x_b.
fn bounds() -> impl Strategy<Value = (usize, f64, f64)> {
    (1usize..6, 0.5f64..200.0, 0.01f64..0.9).prop_map(|(n, x_b, frac)| (n, x_b, frac * x_b))
}

fn vec_of(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1.0f64..1.0, n)
}

#[test]
fn convex_bound_is_zero_on_inner_sphere_and_one_on_outer_sphere_2_32() {
    let (x_b, eps) = (100.0, 0.1);
    let inner = scaled(&[1.0, -2.0, 0.5], x_b - eps);
    let outer = scaled(&[1.0, -2.0, 0.5], x_b);
    assert!(convex_bound(&inner, x_b, eps).abs() < 1e-10);
    assert!((convex_bound(&outer, x_b, eps) - 1.0).abs() < 1e-10);
    assert!(convex_bound(&[0.0, 0.0, 0.0], x_b, eps) < 0.0);
}

#[test]
fn proj_removes_fraction_f_of_the_outward_normal_component_2_33() {
    // x = (99.95, 0): f = (99.95² − 99.9²)/(2·0.1·100 − 0.1²) = 9.9925/19.99.
    let (x_b, eps) = (100.0, 0.1);
    let x = [99.95, 0.0];
    let y = [2.0, 3.0];
    let f = 9.9925 / 19.99;
    let mut out = [0.0; 2];
    proj(&x, &y, x_b, eps, &mut out);
    assert!((out[0] - 2.0 * (1.0 - f)).abs() < 1e-12, "{out:?}");
    assert_eq!(out[1], 3.0);
    // Inward y is left alone.
    proj(&x, &[-2.0, 3.0], x_b, eps, &mut out);
    assert_eq!(out, [-2.0, 3.0]);
}

proptest! {
    /// Proj = y wherever f(x) ≤ 0, i.e. ‖x‖ ≤ x_b − ε (2.33, "otherwise" branch).
    #[test]
    fn proj_is_identity_in_the_inner_ball((n, x_b, eps) in bounds(), dir in vec_of(5),
                                          frac in 0.0f64..1.0, y in vec_of(5), ys in 0.01f64..1e3) {
        let x = scaled(&dir[..n], frac * (x_b - eps));
        let y: Vec<f64> = y[..n].iter().map(|v| v * ys).collect();
        let mut out = vec![0.0; n];
        proj(&x, &y, x_b, eps, &mut out);
        prop_assert_eq!(out, y);
    }

    /// (2.35): (x − x*)ᵀ(Proj(x, y) − y) ≤ 0 for every ‖x*‖ ≤ x_b − ε and every x with f(x) ≥ 0
    /// (including x outside the outer ball). The only slack is floating-point rounding of the
    /// dot products, 1e-12 relative to ‖x − x*‖‖y‖.
    #[test]
    fn proj_satisfies_inequality_2_35((n, x_b, eps) in bounds(), dir in vec_of(5), shell in 0.0f64..1.0,
                                      sdir in vec_of(5), sfrac in 0.0f64..1.0,
                                      y in vec_of(5), ys in 0.01f64..1e3) {
        // ‖x‖ from x_b − ε (f = 0) to x_b + 0.5 x_b (f > 1).
        let rx = (x_b - eps) + shell * (eps + 0.5 * x_b);
        let x = scaled(&dir[..n], rx);
        prop_assert!(convex_bound(&x, x_b, eps) >= -1e-12);
        let x_star = scaled(&sdir[..n], sfrac * (x_b - eps));
        let y: Vec<f64> = y[..n].iter().map(|v| v * ys).collect();
        let mut p = vec![0.0; n];
        proj(&x, &y, x_b, eps, &mut p);
        let lhs: f64 = (0..n).map(|i| (x[i] - x_star[i]) * (p[i] - y[i])).sum();
        let diff: Vec<f64> = (0..n).map(|i| x[i] - x_star[i]).collect();
        prop_assert!(lhs <= 1e-12 * norm(&diff) * norm(&y), "lhs = {lhs}");
    }

    /// Outside the outer ball the projected field never points outwards: xᵀ Proj(x, y) ≤ 0 when
    /// f(x) ≥ 1, the continuous-time reason for (2.34) (d‖x‖²/dt = 2Γ xᵀ Proj ≤ 0 there).
    #[test]
    fn proj_never_points_outwards_beyond_the_bound((n, x_b, eps) in bounds(), dir in vec_of(5),
                                                   extra in 0.0f64..1.0, y in vec_of(5)) {
        let x = scaled(&dir[..n], x_b * (1.0 + extra));
        let mut p = y[..n].to_vec();
        proj_in_place(&x, &mut p, x_b, eps);
        prop_assert!(dot(&x, &p) <= 1e-12 * norm(&x) * norm(&y[..n]));
    }

    /// Continuity across f = 0: stepping from ‖x‖ = (x_b − ε)(1 − δ) to (x_b − ε)(1 + δ) changes
    /// Proj by at most f(x₊)‖y‖, and f(x₊) ≤ 3δ(x_b − ε)²/(2εx_b − ε²) → 0 with δ.
    #[test]
    fn proj_is_continuous_across_the_inner_sphere((n, x_b, eps) in bounds(), dir in vec_of(5),
                                                  y in vec_of(5), log_delta in -12.0f64..-3.0) {
        let delta = 10f64.powf(log_delta);
        let x_in = scaled(&dir[..n], (x_b - eps) * (1.0 - delta));
        let x_out = scaled(&dir[..n], (x_b - eps) * (1.0 + delta));
        let y = &y[..n];
        let (mut p_in, mut p_out) = (vec![0.0; n], vec![0.0; n]);
        proj(&x_in, y, x_b, eps, &mut p_in);
        proj(&x_out, y, x_b, eps, &mut p_out);
        let jump = norm(&(0..n).map(|i| p_out[i] - p_in[i]).collect::<Vec<_>>());
        let f_bound = 3.0 * delta * (x_b - eps).powi(2) / (2.0 * eps * x_b - eps * eps);
        prop_assert!(jump <= f_bound * norm(y) * (1.0 + 1e-9) + 1e-15, "jump {jump} bound {f_bound}");
    }

    /// Continuity across yᵀ∇f = 0 inside the shell: for y = t + δ n (t tangent, n = x/‖x‖) the
    /// projected and unprojected branches differ by f(x)·δ, which vanishes with δ.
    #[test]
    fn proj_is_continuous_across_the_tangent_plane((n, x_b, eps) in bounds(), dir in vec_of(5),
                                                   tdir in vec_of(5), frac in 0.0f64..1.0,
                                                   log_delta in -12.0f64..-3.0) {
        prop_assume!(n >= 2);
        let delta = 10f64.powf(log_delta);
        let x = scaled(&dir[..n], x_b - eps + frac * eps);
        let nx = scaled(&x, 1.0);
        let proj_t = dot(&tdir[..n], &nx);
        let t: Vec<f64> = (0..n).map(|i| tdir[i] - proj_t * nx[i]).collect();
        let y_out: Vec<f64> = (0..n).map(|i| t[i] + delta * nx[i]).collect();
        let y_in: Vec<f64> = (0..n).map(|i| t[i] - delta * nx[i]).collect();
        let (mut p_out, mut p_in) = (vec![0.0; n], vec![0.0; n]);
        proj(&x, &y_out, x_b, eps, &mut p_out);
        proj(&x, &y_in, x_b, eps, &mut p_in);
        let jump = norm(&(0..n).map(|i| p_out[i] - p_in[i]).collect::<Vec<_>>());
        // Exact difference: 2δ − fδ along n, so |jump| ≤ 2δ (plus rounding of t·n).
        prop_assert!(jump <= 2.0 * delta + 1e-12 * (1.0 + norm(&t)), "jump {jump}");
    }
}

/// One explicit Euler step x ← x + hΓ Proj(x, y); returns the projected direction's norm ‖p‖.
fn euler_step(x: &mut [f64], y: &[f64], gamma: f64, h: f64, x_b: f64, eps: f64) -> f64 {
    let mut p = y.to_vec();
    proj_in_place(x, &mut p, x_b, eps);
    for (xi, pi) in x.iter_mut().zip(&p) {
        *xi += h * gamma * pi;
    }
    norm(&p)
}

/// Step size for which the discrete bound below holds: hΓ‖y‖ ≤ ε(2x_b − ε)/(2x_b), halved.
fn safe_step(gamma: f64, y_max: f64, x_b: f64, eps: f64) -> f64 {
    0.5 * eps * (2.0 * x_b - eps) / (2.0 * x_b) / (gamma * y_max)
}

proptest! {
    /// (2.34) under explicit Euler: ‖x(0)‖ ≤ x_b ⇒ ‖x_k‖ stays ≤ x_b up to the discretisation
    /// excess, with the bound proved step by step:
    ///
    /// With s = ‖x_k‖, p = Proj(x_k, y_k) and hΓ‖y_k‖ ≤ ε(2x_b − ε)/(2x_b),
    /// ‖x_{k+1}‖² = s² + 2hΓ xᵀp + h²Γ²‖p‖², and
    /// - f ≤ 0 (s ≤ x_b − ε): s + hΓ‖y‖ ≤ x_b, so ‖x_{k+1}‖ ≤ x_b;
    /// - 0 < f, projected: xᵀp = (1 − f) xᵀy; for f < 1, 2hΓ(1 − f)s‖y‖ ≤ x_b² − s², and for
    ///   f ≥ 1 the term is ≤ 0;
    /// - 0 < f, not projected: xᵀy ≤ 0.
    ///
    /// Hence ‖x_{k+1}‖² ≤ max(‖x_k‖², x_b²) + h²Γ²‖p_k‖², and over the run
    /// ‖x_k‖² ≤ x_b² + Σ_{i<k} h²Γ²‖p_i‖², an O(h) excess on a fixed horizon. The test asserts
    /// both the per-step inequality and the accumulated bound (with 1e-12 relative rounding slack).
    #[test]
    fn euler_flow_of_proj_stays_in_the_ball_2_34((n, x_b, eps) in bounds(), dir in vec_of(5),
                                                 r0 in 0.0f64..1.0, gamma in 0.1f64..1e3,
                                                 bias in vec_of(5), amp in vec_of(5),
                                                 omega in 0.1f64..10.0, y_max in 0.1f64..1e3) {
        let mut x = scaled(&dir[..n], r0 * x_b);
        // y(t) = a + b sin(ωt), ‖a‖ = y_max/2, ‖b‖ = y_max/4: a constant push plus a wobble, so
        // that along a the push is at least y_max/4 whatever the wobble's phase.
        let a = scaled(&bias[..n], 0.5 * y_max);
        let b = scaled(&amp[..n], 0.25 * y_max);
        let h = safe_step(gamma, y_max, x_b, eps);
        // Long enough for the slowest push to cross the ball's diameter twice over (≤ 1 608 steps
        // since ε ≥ 0.01 x_b).
        let steps = ((8.0 * x_b / (0.25 * gamma * y_max * h)).ceil() as usize).min(20_000);
        let mut excess = 0.0;
        let mut reached_shell = false;
        for k in 0..steps {
            let t = k as f64 * h;
            let y: Vec<f64> = (0..n).map(|i| a[i] + b[i] * (omega * t).sin()).collect();
            let before = dot(&x, &x);
            let p_norm = euler_step(&mut x, &y, gamma, h, x_b, eps);
            let after = dot(&x, &x);
            let step_excess = (h * gamma * p_norm).powi(2);
            prop_assert!(after <= before.max(x_b * x_b) + step_excess + 1e-12 * x_b * x_b,
                         "step {k}: {after} > max({before}, {}) + {step_excess}", x_b * x_b);
            excess += step_excess;
            prop_assert!(after <= x_b * x_b + excess + 1e-12 * x_b * x_b);
            reached_shell |= convex_bound(&x, x_b, eps) > 0.0;
        }
        // Σ h²Γ²‖p‖² ≤ steps · (hΓ y_max)² ≤ steps · ε²/4: the excess over x_b stays below ε.
        prop_assert!(norm(&x) <= x_b + eps);
        // Along a the push is ≥ y_max/4 until the shell is reached, so every run reaches it.
        prop_assert!(reached_shell);
    }
}

/// A constant outward push drives ‖x‖ onto the sphere ‖x‖ = x_b, where f = 1 removes the whole
/// normal component (2.33), and never beyond it (2.34).
#[test]
fn constant_outward_push_settles_on_the_bound_2_34() {
    let (x_b, eps, gamma, y) = (100.0, 0.1, 1e6, [1e-3, 2e-3, -1e-3]);
    let y_norm = norm(&y);
    let h = safe_step(gamma, y_norm, x_b, eps);
    let mut x = vec![0.0; 3];
    let mut max_norm: f64 = 0.0;
    for _ in 0..(3.0 * x_b / (gamma * y_norm * h)) as usize {
        euler_step(&mut x, &y, gamma, h, x_b, eps);
        max_norm = max_norm.max(norm(&x));
    }
    // Per step the excess is at most (hΓ‖y‖)² ≈ (ε/4)² over x_b², i.e. ≈ 3e-6 in ‖x‖; once on the
    // sphere the normal push (1 − f)yᵀn vanishes, so the final state sits on the sphere.
    assert!(
        max_norm <= x_b + (h * gamma * y_norm).powi(2) / x_b,
        "max ‖x‖ = {max_norm}"
    );
    assert!((norm(&x) - x_b).abs() < 1e-6, "final ‖x‖ = {}", norm(&x));
    // The direction is that of y.
    let cos = dot(&x, &y) / (norm(&x) * y_norm);
    assert!((cos - 1.0).abs() < 1e-12);
}

proptest! {
    /// ∂Proj/∂x equals central differences of (2.33) wherever the operator is smooth (inside the
    /// band with y pointing outwards, and in the interior, where it is 0), and its dominant
    /// eigenvalue along x is −2 yᵀx / (2εx_b − ε²).
    #[test]
    fn proj_jacobian_matches_central_differences(
        (n, x_b, eps) in bounds(),
        dir in vec_of(6),
        ydir in vec_of(6),
        depth in 0.05f64..0.95,
        inside in any::<bool>(),
    ) {
        let radius = if inside { 0.5 * (x_b - eps) } else { x_b - eps + depth * eps };
        let x = scaled(&dir[..n], radius);
        let mut y = ydir[..n].to_vec();
        let outward = dot(&y, &x) / norm(&x);
        if outward < 0.1 {
            // Point y outwards (yᵀx/‖x‖ = 0.1) so the operator is active and smooth nearby.
            for (yi, xi) in y.iter_mut().zip(&x) {
                *yi += (0.1 - outward) * xi / norm(&x);
            }
        }
        let mut jac = vec![0.0; n * n];
        proj_jacobian(&x, &y, x_b, eps, &mut jac);
        let h = 1e-6 * x_b;
        let (mut plus, mut minus) = (vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            let mut xp = x.clone();
            xp[j] += h;
            let mut xm = x.clone();
            xm[j] -= h;
            proj(&xp, &y, x_b, eps, &mut plus);
            proj(&xm, &y, x_b, eps, &mut minus);
            for i in 0..n {
                let fd = (plus[i] - minus[i]) / (2.0 * h);
                let scale = 1.0 + jac[i * n + j].abs() + norm(&y) / x_b;
                prop_assert!((fd - jac[i * n + j]).abs() <= 1e-5 * scale,
                    "entry ({i}, {j}): analytic {} vs central difference {fd}", jac[i * n + j]);
            }
        }
        if !inside {
            let d = 2.0 * eps * x_b - eps * eps;
            let p = dot(&y, &x);
            let s = dot(&x, &x);
            // Rayleigh quotient along x: xᵀJx / xᵀx.
            let mut q = 0.0;
            for i in 0..n {
                for j in 0..n {
                    q += x[i] * jac[i * n + j] * x[j];
                }
            }
            // The f-terms cancel along x: xᵀJx / xᵀx = −2p/D exactly.
            let expected = -2.0 * p / d;
            prop_assert!((q / s - expected).abs() <= 1e-9 * expected.abs(),
                "radial eigenvalue {} vs {expected}", q / s);
        }
    }
}
