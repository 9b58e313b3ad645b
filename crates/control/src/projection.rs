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

/// ∂Proj(x, y; x_b, ε)/∂x of (2.33) at fixed y, written row-major (n × n) into `out`.
///
/// Where the operator is active (f(x) > 0 and yᵀx > 0), with s = ‖x‖², p = yᵀx and
/// D = 2εx_b − ε², Proj = y − f p/s · x, so
/// ∂Proj/∂x = −[(2p/(sD) − 2fp/s²) x xᵀ + (f/s) x yᵀ + (fp/s) I]; elsewhere it is 0. Its
/// dominant eigenvalue is −2p/D along x: scaled by Γ, it is the fast radial mode that pulls the
/// estimate back into the ball inside the band, and the reason a closed loop riding its bound is
/// stiff.
///
/// # Panics
/// If `y` does not have the length of `x` or `out` is not n × n (a programming error of the
/// caller).
pub fn proj_jacobian(x: &[f64], y: &[f64], x_b: f64, eps: f64, out: &mut [f64]) {
    let n = x.len();
    assert_eq!(y.len(), n, "proj_jacobian: x and y lengths differ");
    assert_eq!(out.len(), n * n, "proj_jacobian: out must be n × n");
    out.fill(0.0);
    let s: f64 = x.iter().map(|v| v * v).sum();
    let p: f64 = x.iter().zip(y).map(|(a, b)| a * b).sum();
    let inner = x_b - eps;
    let d = 2.0 * eps * x_b - eps * eps;
    let f = (s - inner * inner) / d;
    if !(f > 0.0 && p > 0.0) {
        return;
    }
    let c_xx = 2.0 * p / (s * d) - 2.0 * f * p / (s * s);
    let c_xy = f / s;
    let c_i = f * p / s;
    for i in 0..n {
        for j in 0..n {
            let mut v = c_xx * x[i] * x[j] + c_xy * x[i] * y[j];
            if i == j {
                v += c_i;
            }
            out[i * n + j] = -v;
        }
    }
}
