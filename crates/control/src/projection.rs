//! The norm-ball projection operator of Sec 2.2.3, equations (2.32)–(2.35).
//!
//! For x, y ∈ ℝⁿ, a bound x_b > 0 and a tolerance ε ∈ (0, x_b), the convex function
//! f(x) = (‖x‖² − (x_b − ε)²) / (2ε x_b − ε²) of (2.32) is 0 on the sphere ‖x‖ = x_b − ε and 1 on
//! ‖x‖ = x_b. The operator Proj(x, y; x_b, ε) of (2.33) returns y, except where f(x) > 0 and y points
//! outwards (yᵀ∇f > 0): there it removes the fraction f(x) of y's component along the outward
//! normal ∇f/‖∇f‖ = x/‖x‖. Consequently ẋ = Γ Proj(x, y) keeps ‖x‖ ≤ x_b (2.34), and
//! (x − x*)ᵀ(Proj(x, y) − y) ≤ 0 for every ‖x*‖ ≤ x_b − ε (2.35).
//!
//! All norms are Euclidean. The functions take slices and allocate nothing: they are called per
//! right-hand-side evaluation of the closed loop. The caller guarantees 0 < ε < x_b (the controller
//! validates this once, at construction).

/// Convex function f of (2.32): f(x) = (‖x‖² − (x_b − ε)²) / (2ε x_b − ε²).
///
/// It is 0 on ‖x‖ = x_b − ε, 1 on ‖x‖ = x_b, negative inside the inner ball.
pub fn convex_bound(x: &[f64], x_b: f64, eps: f64) -> f64 {
    let s2: f64 = x.iter().map(|v| v * v).sum();
    let inner = x_b - eps;
    (s2 - inner * inner) / (2.0 * eps * x_b - eps * eps)
}

/// Proj(x, y; x_b, ε) of (2.33), written into `out`.
///
/// # Panics
/// If `x`, `y` and `out` do not all have the same length (a programming error of the caller).
pub fn proj(x: &[f64], y: &[f64], x_b: f64, eps: f64, out: &mut [f64]) {
    assert_eq!(y.len(), x.len(), "proj: x and y lengths differ");
    out.copy_from_slice(y);
    proj_in_place(x, out, x_b, eps);
}

/// Proj(x, y; x_b, ε) of (2.33), overwriting `y` with the result (no scratch needed).
///
/// With n = x/‖x‖ the outward unit normal (∇f/‖∇f‖, as ∇f = 2x/(2εx_b − ε²)), the projected
/// vector is y − f(x)(yᵀn)n = y − f(x)(yᵀx/‖x‖²)x when f(x) > 0 and yᵀx > 0, and y otherwise.
///
/// # Panics
/// If `x` and `y` have different lengths (a programming error of the caller).
pub fn proj_in_place(x: &[f64], y: &mut [f64], x_b: f64, eps: f64) {
    assert_eq!(y.len(), x.len(), "proj_in_place: x and y lengths differ");
    let mut s2 = 0.0;
    let mut yx = 0.0;
    for (xi, yi) in x.iter().zip(y.iter()) {
        s2 += xi * xi;
        yx += xi * yi;
    }
    let inner = x_b - eps;
    let f = (s2 - inner * inner) / (2.0 * eps * x_b - eps * eps);
    // f > 0 implies ‖x‖ > x_b − ε > 0, so the division by s2 is safe.
    if f > 0.0 && yx > 0.0 {
        let scale = f * yx / s2;
        for (xi, yi) in x.iter().zip(y.iter_mut()) {
            *yi -= scale * xi;
        }
    }
}
