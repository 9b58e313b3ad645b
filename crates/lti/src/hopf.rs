//! Curves of Hopf points (critical delays) of a parameter-dependent linear DDE, by
//! pseudo-arclength continuation of `det Δ(jΩ; p, τ) = 0` ((3.29) of the dissertation, for a
//! fixed steady state) in the unknowns (p, τ, Ω).
//!
//! Along a curve a pair of characteristic roots sits on the imaginary axis at ±jΩ. Branches
//! are seeded from the spectrum: at a few parameter values the rightmost roots are computed
//! on a grid of delays, and every change in the number of right-half-plane roots (with
//! nonzero imaginary part) gives a crossing, refined by Newton in (τ, Ω). Each seed is then
//! continued in both directions with a tangent predictor and a Newton corrector on the
//! arclength-augmented system, with step control, through folds (the tangent is the null
//! vector of the 2 × 3 Jacobian, so turning points in p need no special treatment), until it
//! leaves the window. This replaces the DDE-BIFTOOL computations of Figs 3.7–3.8.

use crate::dde::{DdeLinear, rightmost_roots};
use crate::error::{LtiError, Result};
use crate::matrix::{CMatrix, Lu};
use faer::c64;

/// Controls of [`hopf_branches`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HopfOptions {
    /// Continue in log10 p (for positive parameter windows spanning decades).
    pub log_param: bool,
    /// Number of parameter values where crossings are searched (log- or linearly spaced).
    pub n_seeds: usize,
    /// Number of delay intervals of the crossing scan on (0, τ_max].
    pub n_tau_scan: usize,
    /// Chebyshev intervals of the collocation used in the scan.
    pub n_collocation: usize,
    /// Rightmost roots tracked in the scan.
    pub n_roots: usize,
    /// Largest arclength step, in coordinates scaled to the window (p-range, τ_max, Ω-scale).
    pub max_step: f64,
    /// Largest number of points on one branch.
    pub max_points: usize,
}

impl Default for HopfOptions {
    fn default() -> Self {
        Self {
            log_param: true,
            n_seeds: 6,
            n_tau_scan: 32,
            n_collocation: 12,
            n_roots: 12,
            max_step: 0.02,
            max_points: 20_000,
        }
    }
}

/// One continued curve of Hopf points.
#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    /// Points `(p, τ, Ω)`: parameter, critical delay (s), crossing frequency (rad/s).
    pub points: Vec<(f64, f64, f64)>,
    /// `dRe λ/dτ` of the critical pair at each point: positive when increasing τ moves the
    /// pair into the right half plane (loss of stability), negative when it returns.
    pub crossing: Vec<f64>,
    /// Indices of the points at which dp/ds changes sign (folds with respect to p).
    pub folds: Vec<usize>,
}

/// A point where a Hopf curve crosses the vertical line p = const.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cut {
    /// Critical delay (s).
    pub tau: f64,
    /// Crossing frequency Ω (rad/s).
    pub omega: f64,
    /// `dRe λ/dτ` there: > 0 means stability is lost as τ increases through `tau`.
    pub crossing: f64,
}

impl Branch {
    /// The points where this branch crosses the line `p = p_line`, by linear interpolation
    /// between consecutive continuation points, sorted by increasing delay.
    pub fn cuts(&self, p_line: f64) -> Vec<Cut> {
        let mut out = Vec::new();
        for i in 1..self.points.len() {
            let (a, c) = (self.points[i - 1], self.points[i]);
            if (a.0 - p_line) * (c.0 - p_line) < 0.0 || (c.0 == p_line) {
                let s = if c.0 != a.0 {
                    (p_line - a.0) / (c.0 - a.0)
                } else {
                    1.0
                };
                out.push(Cut {
                    tau: a.1 + s * (c.1 - a.1),
                    omega: a.2 + s * (c.2 - a.2),
                    crossing: self.crossing[i - 1] + s * (self.crossing[i] - self.crossing[i - 1]),
                });
            }
        }
        out.sort_by(|x, y| x.tau.total_cmp(&y.tau));
        out
    }
}

/// Every crossing of the line `p = p_line` by any branch, sorted by increasing delay: along
/// the line, each cut with `crossing > 0` adds a pair of roots to the right half plane and
/// each with `crossing < 0` removes one, which gives the stable and unstable delay intervals
/// (e.g. points A–D of Fig 3.8).
pub fn cuts_at(branches: &[Branch], p_line: f64) -> Vec<Cut> {
    let mut out: Vec<Cut> = branches.iter().flat_map(|b| b.cuts(p_line)).collect();
    out.sort_by(|x, y| x.tau.total_cmp(&y.tau));
    out
}

struct Problem<'a, F: Fn(f64, f64) -> DdeLinear> {
    system: &'a F,
    log_param: bool,
    scale: [f64; 3],
    lo: [f64; 3],
    hi: [f64; 3],
    m: CMatrix,
    lu: Lu<c64>,
}

impl<F: Fn(f64, f64) -> DdeLinear> Problem<'_, F> {
    fn param(&self, q: f64) -> f64 {
        if self.log_param { 10f64.powf(q) } else { q }
    }

    /// Raw `det Δ(jΩ)` at unscaled (q, τ, Ω).
    fn det(&mut self, u: [f64; 3]) -> c64 {
        let sys = (self.system)(self.param(u[0]), u[1]);
        let n = sys.dim();
        if self.m.nrows() != n {
            self.m = CMatrix::zeros(n, n);
        }
        sys.fill_characteristic(c64::new(0.0, u[2]), &mut self.m, None);
        self.lu.determinant(&self.m)
    }

    /// det Δ divided by its Hadamard bound Π‖row_i‖ (same zero set, scale-free), at scaled y.
    fn f(&mut self, y: [f64; 3]) -> [f64; 2] {
        let u = self.unscale(y);
        let d = self.det(u);
        let n = self.m.nrows();
        let mut h = 1.0;
        for i in 0..n {
            let r: f64 = self
                .m
                .row(i)
                .iter()
                .map(|z| z.norm_sqr())
                .sum::<f64>()
                .sqrt();
            h *= r.max(f64::MIN_POSITIVE);
        }
        [d.re / h, d.im / h]
    }

    fn unscale(&self, y: [f64; 3]) -> [f64; 3] {
        [
            y[0] * self.scale[0],
            y[1] * self.scale[1],
            y[2] * self.scale[2],
        ]
    }

    fn jac(&mut self, y: [f64; 3]) -> [[f64; 3]; 2] {
        let mut j = [[0.0; 3]; 2];
        let h = 1e-7;
        for k in 0..3 {
            let (mut a, mut b) = (y, y);
            a[k] += h;
            b[k] -= h;
            let (fa, fb) = (self.f(a), self.f(b));
            for r in 0..2 {
                j[r][k] = (fa[r] - fb[r]) / (2.0 * h);
            }
        }
        j
    }

    /// dRe λ/dτ = Re(−j f_τ / f_Ω) from the holomorphic determinant.
    fn crossing(&mut self, y: [f64; 3]) -> f64 {
        let u = self.unscale(y);
        let dt = 1e-7 * self.scale[1];
        let dw = 1e-7 * self.scale[2];
        let ft =
            (self.det([u[0], u[1] + dt, u[2]]) - self.det([u[0], u[1] - dt, u[2]])) / (2.0 * dt);
        let fw =
            (self.det([u[0], u[1], u[2] + dw]) - self.det([u[0], u[1], u[2] - dw])) / (2.0 * dw);
        (c64::new(0.0, -1.0) * ft / fw).re
    }

    fn inside(&self, y: [f64; 3]) -> bool {
        let u = self.unscale(y);
        (0..3).all(|k| u[k] >= self.lo[k] && u[k] <= self.hi[k])
    }

    /// Newton on (F = 0, extra(y) = 0) with the extra row `t·(y − y_p)`.
    fn correct(&mut self, mut y: [f64; 3], t: [f64; 3], yp: [f64; 3]) -> Option<([f64; 3], usize)> {
        for it in 0..10 {
            let f = self.f(y);
            let g = [f[0], f[1], dot(t, sub(y, yp))];
            let j = self.jac(y);
            let dy = solve3([j[0], j[1], t], g)?;
            for k in 0..3 {
                y[k] -= dy[k];
            }
            if norm(dy) < 1e-11 {
                let f = self.f(y);
                if f[0].abs() + f[1].abs() < 1e-8 {
                    return Some((y, it + 1));
                }
            }
        }
        None
    }

    /// Newton in (τ, Ω) at fixed q.
    fn correct_fixed_q(&mut self, y: [f64; 3]) -> Option<[f64; 3]> {
        self.correct(y, [1.0, 0.0, 0.0], y).map(|(z, _)| z)
    }

    fn tangent(&mut self, y: [f64; 3]) -> Option<[f64; 3]> {
        let j = self.jac(y);
        let t = cross(j[0], j[1]);
        let n = norm(t);
        (n > 0.0 && n.is_finite()).then(|| [t[0] / n, t[1] / n, t[2] / n])
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Solves a 3 × 3 system by Cramer's rule (None when singular).
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: [[f64; 3]; 3]| dot(m[0], cross(m[1], m[2]));
    let d = det(a);
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut m = a;
        for r in 0..3 {
            m[r][k] = b[r];
        }
        *xk = det(m) / d;
    }
    Some(x)
}

/// Crossings of the imaginary axis at parameter value `p`: `(τ, Ω)` guesses from a scan of
/// the rightmost roots (upper half plane) over τ ∈ [0, τ_max], each root matched to its
/// nearest neighbour at the next delay.
fn scan_crossings(
    system: &impl Fn(f64, f64) -> DdeLinear,
    p: f64,
    tau_max: f64,
    opts: &HopfOptions,
) -> Result<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let upper = |tau: f64| -> Result<Vec<c64>> {
        Ok(
            rightmost_roots(&system(p, tau), opts.n_roots, opts.n_collocation)?
                .into_iter()
                .map(|r| r.value())
                .filter(|z| z.im > 1e-9)
                .collect(),
        )
    };
    let mut prev_tau = 0.0;
    let mut prev = upper(0.0)?;
    for k in 1..=opts.n_tau_scan {
        let tau = tau_max * k as f64 / opts.n_tau_scan as f64;
        let cur = upper(tau)?;
        // follow each root of the previous grid point to its nearest successor; a change of
        // sign of its real part is a crossing (several per interval are all kept)
        for a in &prev {
            let Some(b) = cur
                .iter()
                .copied()
                .min_by(|x, y| (x - a).norm().total_cmp(&(y - a).norm()))
            else {
                continue;
            };
            if (a.re > 0.0) != (b.re > 0.0) {
                let s = (a.re / (a.re - b.re)).clamp(0.0, 1.0);
                out.push((prev_tau + s * (tau - prev_tau), a.im + s * (b.im - a.im)));
            }
        }
        prev = cur;
        prev_tau = tau;
    }
    Ok(out)
}

/// Every curve of Hopf points of `system_fn(p, τ)` in the window `p ∈ [p_range.0,
/// p_range.1]`, `τ ∈ [0, tau_max]`, found from crossings at `opts.n_seeds` parameter values
/// and continued through folds in both directions to the window's edge. A curve that meets
/// none of the seed lines (an isola between two of them) or whose crossing frequency lies
/// beyond the `opts.n_roots` rightmost roots is not found: raise `n_seeds` / `n_roots`. Each branch lists
/// its points in continuation order with the crossing direction `dRe λ/dτ` and the fold
/// indices.
pub fn hopf_branches(
    system_fn: impl Fn(f64, f64) -> DdeLinear,
    p_range: (f64, f64),
    tau_max: f64,
    opts: &HopfOptions,
) -> Result<Vec<Branch>> {
    let (p0, p1) = p_range;
    if !(p0.is_finite() && p1.is_finite() && p1 > p0 && tau_max > 0.0 && tau_max.is_finite()) {
        return Err(LtiError::InvalidArgument(format!(
            "window p ∈ [{p0}, {p1}], τ ∈ [0, {tau_max}]"
        )));
    }
    if opts.log_param && p0 <= 0.0 {
        return Err(LtiError::InvalidArgument(
            "log_param needs a positive parameter window".into(),
        ));
    }
    if opts.n_seeds == 0 || opts.n_tau_scan == 0 || opts.max_points < 2 || opts.max_step <= 0.0 {
        return Err(LtiError::InvalidArgument(
            "empty scan or step settings".into(),
        ));
    }
    let (q0, q1) = if opts.log_param {
        (p0.log10(), p1.log10())
    } else {
        (p0, p1)
    };
    let to_p = |q: f64| if opts.log_param { 10f64.powf(q) } else { q };
    // seeds
    let mut seeds = Vec::new();
    for i in 0..opts.n_seeds {
        let q = if opts.n_seeds == 1 {
            0.5 * (q0 + q1)
        } else {
            q0 + (q1 - q0) * i as f64 / (opts.n_seeds - 1) as f64
        };
        for (tau, om) in scan_crossings(&system_fn, to_p(q), tau_max, opts)? {
            seeds.push((q, tau, om));
        }
    }
    let omega_scale = seeds.iter().map(|s| s.2).fold(1.0, f64::max);
    let mut prob = Problem {
        system: &system_fn,
        log_param: opts.log_param,
        scale: [(q1 - q0).max(1e-12), tau_max, omega_scale],
        lo: [q0, 0.0, 0.0],
        hi: [q1, tau_max, f64::INFINITY],
        m: CMatrix::zeros(0, 0),
        lu: Lu::new(0),
    };
    let mut branches: Vec<Vec<[f64; 3]>> = Vec::new();
    for (q, tau, om) in seeds {
        let y0 = [q / prob.scale[0], tau / prob.scale[1], om / prob.scale[2]];
        let Some(y0) = prob.correct_fixed_q(y0) else {
            continue;
        };
        if !prob.inside(y0) {
            continue;
        }
        let known = branches
            .iter()
            .any(|b| near_polyline(b, y0, 2.0 * opts.max_step));
        if known {
            continue;
        }
        let fwd = continue_one(&mut prob, y0, 1.0, opts);
        let bwd = continue_one(&mut prob, y0, -1.0, opts);
        let mut pts: Vec<[f64; 3]> = bwd.into_iter().rev().collect();
        pts.push(y0);
        pts.extend(fwd);
        branches.push(pts);
    }
    let mut out = Vec::with_capacity(branches.len());
    for b in branches {
        let crossing = b.iter().map(|&y| prob.crossing(y)).collect();
        let mut folds = Vec::new();
        for i in 1..b.len().saturating_sub(1) {
            let (d0, d1) = (b[i][0] - b[i - 1][0], b[i + 1][0] - b[i][0]);
            if d0 * d1 < 0.0 {
                folds.push(i);
            }
        }
        let points = b
            .iter()
            .map(|&y| {
                let u = prob.unscale(y);
                (to_p(u[0]), u[1], u[2])
            })
            .collect();
        out.push(Branch {
            points,
            crossing,
            folds,
        });
    }
    Ok(out)
}

/// True when `y` lies within `tol` of the polyline `b` (scaled coordinates).
fn near_polyline(b: &[[f64; 3]], y: [f64; 3], tol: f64) -> bool {
    if b.len() == 1 {
        return norm(sub(b[0], y)) < tol;
    }
    b.windows(2).any(|w| {
        let d = sub(w[1], w[0]);
        let l2 = dot(d, d);
        let s = if l2 > 0.0 {
            (dot(sub(y, w[0]), d) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let proj = [w[0][0] + s * d[0], w[0][1] + s * d[1], w[0][2] + s * d[2]];
        norm(sub(y, proj)) < tol
    })
}

/// Pseudo-arclength continuation from `y0` in direction `dir` (±1 along the initial
/// tangent) until the branch leaves the window, closes on itself or reaches the point limit.
fn continue_one<F: Fn(f64, f64) -> DdeLinear>(
    prob: &mut Problem<'_, F>,
    y0: [f64; 3],
    dir: f64,
    opts: &HopfOptions,
) -> Vec<[f64; 3]> {
    let mut pts = Vec::new();
    let Some(t0) = prob.tangent(y0) else {
        return pts;
    };
    let mut t = [dir * t0[0], dir * t0[1], dir * t0[2]];
    let mut y = y0;
    let mut h = 0.25 * opts.max_step;
    let h_min = 1e-6 * opts.max_step;
    while pts.len() < opts.max_points {
        let yp = [y[0] + h * t[0], y[1] + h * t[1], y[2] + h * t[2]];
        match prob.correct(yp, t, yp) {
            Some((yn, iters)) => {
                let Some(mut tn) = prob.tangent(yn) else {
                    break;
                };
                if dot(tn, t) < 0.0 {
                    tn = [-tn[0], -tn[1], -tn[2]];
                }
                // reject steps that jump to another part of the curve
                if dot(tn, t) < 0.8 && h > h_min {
                    h *= 0.5;
                    continue;
                }
                if !prob.inside(yn) {
                    break;
                }
                pts.push(yn);
                if pts.len() > 10 && norm(sub(yn, y0)) < 0.5 * h {
                    break; // closed curve
                }
                y = yn;
                t = tn;
                if iters <= 3 {
                    h = (1.5 * h).min(opts.max_step);
                }
            }
            None => {
                h *= 0.5;
                if h < h_min {
                    break;
                }
            }
        }
    }
    pts
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::examples::scalar_l1_example;

    fn fig_3_7(omega: f64) -> Vec<Branch> {
        hopf_branches(
            |g, tau| scalar_l1_example(g, tau, omega),
            (1.0, 5000.0),
            1.0,
            &HopfOptions::default(),
        )
        .unwrap()
    }

    /// The branch reaching the smallest delay (the first loss of stability).
    fn lowest(branches: &[Branch]) -> Branch {
        let m = |z: &Branch| z.points.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        branches
            .iter()
            .min_by(|x, y| m(x).total_cmp(&m(y)))
            .cloned()
            .unwrap()
    }

    #[test]
    fn every_continued_point_is_a_root_on_the_imaginary_axis() {
        for b in fig_3_7(10.0) {
            for &(g, tau, om) in b.points.iter().step_by(7) {
                let d = scalar_l1_example(g, tau, 10.0).characteristic_matrix(c64::new(0.0, om));
                let s = d.singular_values().unwrap();
                assert!(s[3] < 1e-6 * s[0], "Γ {g} τ {tau} Ω {om}: σ = {s:?}");
            }
        }
    }

    #[test]
    fn fig_3_8_omega_10_line_gamma_800_switches_stability_at_points_a_to_d() {
        // ω = 10: the first Hopf curve has two folds in Γ, so the line Γ = 800 cuts it three
        // times: stable (A), unstable (B), stable again (C), unstable (D) as τ grows.
        let lowest = lowest(&fig_3_7(10.0));
        assert_eq!(lowest.folds.len(), 2, "{:?}", lowest.folds);
        let c: Vec<(f64, f64)> = lowest
            .cuts(800.0)
            .iter()
            .map(|c| (c.tau, c.crossing))
            .collect();
        assert_eq!(c.len(), 3, "{c:?}");
        assert!(c[0].1 > 0.0 && c[1].1 < 0.0 && c[2].1 > 0.0, "{c:?}");
        assert!((c[2].0 - 0.08).abs() < 0.005, "Hopf τ ≈ 0.08: {c:?}");
        // the spectrum agrees: sign of the rightmost real part between the cuts
        let re =
            |tau: f64| rightmost_roots(&scalar_l1_example(800.0, tau, 10.0), 2, 16).unwrap()[0].re;
        assert!(re(0.5 * c[0].0) < 0.0);
        assert!(re(0.5 * (c[0].0 + c[1].0)) > 0.0);
        assert!(re(0.5 * (c[1].0 + c[2].0)) < 0.0);
        assert!(re(c[2].0 + 0.01) > 0.0);
    }

    #[test]
    fn fig_3_7_omega_15_has_two_folds_and_omega_5_none() {
        assert_eq!(lowest(&fig_3_7(15.0)).folds.len(), 2);
        let five = lowest(&fig_3_7(5.0));
        assert!(five.folds.is_empty(), "{:?}", five.folds);
        // plateau at large Γ: the critical delay changes by < 5 % between Γ = 2500 and 4500
        let c_hi = five.cuts(4500.0);
        let c_mid = five.cuts(2500.0);
        assert!(
            (c_hi[0].tau - c_mid[0].tau).abs() < 0.05 * c_hi[0].tau,
            "{c_hi:?} {c_mid:?}"
        );
    }

    #[test]
    fn cuts_at_gamma_800_count_right_half_plane_pairs_for_omega_10() {
        // Running count of pairs in the right half plane along Γ = 800 (ω = 10), checked
        // against the spectrum just above each cut.
        let branches = fig_3_7(10.0);
        let cuts = cuts_at(&branches, 800.0);
        assert!(cuts.len() >= 4, "{cuts:?}");
        let mut pairs = 0i32;
        for c in cuts.iter().filter(|c| c.tau < 0.9) {
            pairs += if c.crossing > 0.0 { 1 } else { -1 };
            let roots =
                rightmost_roots(&scalar_l1_example(800.0, c.tau + 2e-3, 10.0), 12, 24).unwrap();
            let unstable = roots.iter().filter(|r| r.re > 0.0 && r.im > 0.0).count() as i32;
            assert_eq!(unstable, pairs, "just above τ = {}: {roots:?}", c.tau);
        }
    }

    #[test]
    fn bad_windows_are_rejected() {
        let f = |g: f64, tau: f64| scalar_l1_example(g, tau, 10.0);
        assert!(hopf_branches(f, (5.0, 1.0), 1.0, &HopfOptions::default()).is_err());
        assert!(hopf_branches(f, (-1.0, 1.0), 1.0, &HopfOptions::default()).is_err());
        assert!(hopf_branches(f, (1.0, 10.0), 0.0, &HopfOptions::default()).is_err());
    }
}
