//! The filtered adaptive controller (2.72)–(2.75) / (4.69)–(4.72).
//!
//! With r the measured sliding variable (len n), r̃ = r̂ − r the prediction error, m the running
//! maximum ‖r_t‖∞ = max over [0, t] of ‖r(τ)‖∞ (kept by the caller), B the n×m input matrix
//! (B = I in Chapter 2) and P the solution of A_spᵀP + PA_sp = −I:
//!
//! ```text
//! r̂' = A_m r + A_sp r̃ + B(u_p + θ̂ m + σ̂),             r̂(0) = r(0)     (2.72)/(4.72)
//! θ̂' = Γ Proj(θ̂, −BᵀP r̃ m; θ_b, ε),                   θ̂(0) = θ̂0      (2.74)/(4.70)
//! σ̂' = Γ Proj(σ̂, −BᵀP r̃;   σ_b, ε),                   σ̂(0) = σ̂0      (2.75)/(4.71)
//! u  = C_j(s)[−(θ̂ m + σ̂ + K_d y_d)_j] per channel j,  u(0) = 0        (2.73)/(4.69)
//! ```
//!
//! u_p is the control seen by the predictor: u(t) normally, u(t − d_p) when the predictor carries a
//! delay d_p (Sec 3.1). The unfiltered model-reference variant of Sec 2.5.5 replaces the filter by
//! u = −θ̂ m − σ̂ − K_d y_d and has no filter states.
//!
//! Note: the dissertation prints A_sp = 0.1√Γ I in Chapter 2, which is not Hurwitz; Chapter 4
//! writes −0.1√Γ, which [`default_a_sp`] implements.

use nalgebra::DMatrix;

use crate::ControlError;
use crate::filter::LowPassFilter;
use crate::lyapunov::{MAX_DIM, checked_lu, is_hurwitz, solve_lyapunov};
use crate::projection::{proj_in_place, proj_jacobian};

/// Which control law turns the adaptive estimates into the plant input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    /// u = C(s)[−(θ̂‖r_t‖∞ + σ̂ + K_d y_d)] per channel, (2.73)/(4.69).
    Filtered,
    /// Unfiltered model-reference form u = −θ̂‖r_t‖∞ − σ̂ − K_d y_d (Sec 2.5.5).
    ModelReference,
}

/// Tuning of the adaptive controller (symbols as in (2.72)–(2.75) and (4.69)–(4.72)).
#[derive(Debug, Clone, PartialEq)]
pub struct AdaptiveParams {
    /// Desired dynamics A_m, n×n Hurwitz.
    pub a_m: DMatrix<f64>,
    /// Predictor loop-shaping matrix A_sp, n×n Hurwitz (−0.1√Γ I in the dissertation).
    pub a_sp: DMatrix<f64>,
    /// Input matrix B, n×m of full column rank (identity in Chapter 2).
    pub b: DMatrix<f64>,
    /// Adaptive gain Γ > 0.
    pub gamma: f64,
    /// Projection bound θ_b > 0 on ‖θ̂‖ (Euclidean).
    pub theta_b: f64,
    /// Projection bound σ_b > 0 on ‖σ̂‖ (Euclidean).
    pub sigma_b: f64,
    /// Projection tolerance ε (ν in Chapter 4), 0 < ε < min(θ_b, σ_b).
    pub eps: f64,
    /// One low-pass filter C_j(s) per input channel (len m); ignored by [`Variant::ModelReference`].
    pub filters: Vec<LowPassFilter>,
    /// Reference gain K_d (m×p) of (4.69); `None` means no reference term.
    pub k_d: Option<DMatrix<f64>>,
    /// Filtered (2.73) or model-reference (Sec 2.5.5) control law.
    pub variant: Variant,
    /// Initial estimate θ̂0 (len m), ‖θ̂0‖ ≤ θ_b.
    pub theta0: Vec<f64>,
    /// Initial estimate σ̂0 (len m), ‖σ̂0‖ ≤ σ_b.
    pub sigma0: Vec<f64>,
}

/// The predictor matrix A_sp = −0.1√Γ I (n×n) used throughout the dissertation (the sign is the
/// Chapter 4 one; the Chapter 2 text drops it, a typo since A_sp must be Hurwitz).
pub fn default_a_sp(n: usize, gamma: f64) -> DMatrix<f64> {
    DMatrix::identity(n, n) * (-0.1 * gamma.sqrt())
}

impl AdaptiveParams {
    /// The Chapter 2 tuning pattern: B = I, A_sp = −0.1√Γ I, first-order filters k/(s + k) on
    /// every channel (k = `bandwidth_rad_s`), no reference term, θ̂0 = σ̂0 = 0, filtered variant.
    ///
    /// # Errors
    /// [`ControlError::NotSquare`] when A_m is not square, [`ControlError::NotPositive`] when Γ or
    /// k is not positive; the rest is checked by [`AdaptiveController::new`].
    pub fn chapter2(
        a_m: DMatrix<f64>,
        gamma: f64,
        bandwidth_rad_s: f64,
        theta_b: f64,
        sigma_b: f64,
        eps: f64,
    ) -> Result<Self, ControlError> {
        let n = a_m.nrows();
        if a_m.ncols() != n {
            return Err(ControlError::NotSquare {
                name: "a_m",
                rows: n,
                cols: a_m.ncols(),
            });
        }
        if !(gamma > 0.0 && gamma.is_finite()) {
            return Err(ControlError::NotPositive {
                name: "gamma",
                value: gamma,
            });
        }
        let filter = LowPassFilter::first_order(bandwidth_rad_s)?;
        Ok(Self {
            a_sp: default_a_sp(n, gamma),
            b: DMatrix::identity(n, n),
            a_m,
            gamma,
            theta_b,
            sigma_b,
            eps,
            filters: vec![filter; n],
            k_d: None,
            variant: Variant::Filtered,
            theta0: vec![0.0; n],
            sigma0: vec![0.0; n],
        })
    }
}

/// K_d = (D A_m⁻¹ B)⁻¹ of (4.5), the reference gain that makes y = D r track a constant y_d.
///
/// Shapes: A_m n×n, B n×m, D p×n with p = m.
///
/// # Errors
/// [`ControlError::NotSquare`] / [`ControlError::DimensionMismatch`] on bad shapes,
/// [`ControlError::NonFinite`], [`ControlError::Singular`] when A_m or D A_m⁻¹ B is singular.
pub fn reference_gain(
    a_m: &DMatrix<f64>,
    b: &DMatrix<f64>,
    d: &DMatrix<f64>,
) -> Result<DMatrix<f64>, ControlError> {
    let n = a_m.nrows();
    if a_m.ncols() != n {
        return Err(ControlError::NotSquare {
            name: "a_m",
            rows: n,
            cols: a_m.ncols(),
        });
    }
    if n == 0 {
        return Err(ControlError::Empty { name: "a_m" });
    }
    if b.nrows() != n || b.ncols() == 0 {
        return Err(ControlError::DimensionMismatch {
            name: "b",
            expected: format!("{n}×m with m ≥ 1"),
            found: format!("{}×{}", b.nrows(), b.ncols()),
        });
    }
    let m = b.ncols();
    if d.ncols() != n || d.nrows() != m {
        return Err(ControlError::DimensionMismatch {
            name: "d",
            expected: format!("{m}×{n} (so that D A_m⁻¹ B is square)"),
            found: format!("{}×{}", d.nrows(), d.ncols()),
        });
    }
    for (name, mat) in [("a_m", a_m), ("b", b), ("d", d)] {
        if !mat.iter().all(|v| v.is_finite()) {
            return Err(ControlError::NonFinite { name });
        }
    }
    let lu = checked_lu(a_m.clone()).ok_or(ControlError::Singular { name: "a_m" })?;
    let a_inv_b = lu.solve(b).ok_or(ControlError::Singular { name: "a_m" })?;
    let dab = d * a_inv_b;
    let lu = checked_lu(dab).ok_or(ControlError::Singular {
        name: "D A_m⁻¹ B"
    })?;
    lu.try_inverse().ok_or(ControlError::Singular {
        name: "D A_m⁻¹ B"
    })
}

/// Row-major copy of a matrix, for allocation-free loops in the hot path.
fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    let mut out = Vec::with_capacity(m.len());
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            out.push(m[(i, j)]);
        }
    }
    out
}

/// Euclidean norm of a slice.
fn norm2(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The adaptive controller (2.72)–(2.75) / (4.69)–(4.72), ready to be evaluated per
/// right-hand-side call without allocation.
///
/// State vector layout (length [`AdaptiveController::state_dim`]):
///
/// | range | content |
/// |---|---|
/// | `0 .. n` | predictor state r̂ |
/// | `n .. n+m` | θ̂ |
/// | `n+m .. n+2m` | σ̂ |
/// | `n+2m ..` | filter states, channel 0 first, each of its filter's order ([`Variant::Filtered`] only) |
#[derive(Debug, Clone)]
pub struct AdaptiveController {
    params: AdaptiveParams,
    n: usize,
    m: usize,
    /// Length of y_d (rows of K_dᵀ), 0 without reference term.
    p: usize,
    /// P of A_spᵀP + PA_sp = −I.
    p_lyap: DMatrix<f64>,
    a_m_rm: Vec<f64>,
    a_sp_rm: Vec<f64>,
    b_rm: Vec<f64>,
    /// BᵀP, m×n row-major.
    btp_rm: Vec<f64>,
    /// K_d, m×p row-major (empty without reference term).
    kd_rm: Vec<f64>,
    /// Start of each channel's filter state in the controller state.
    filter_offsets: Vec<usize>,
    state_dim: usize,
}

/// Checks that a matrix is finite and square n×n (n ≥ 1) and Hurwitz.
fn check_hurwitz(name: &'static str, a: &DMatrix<f64>, n: usize) -> Result<(), ControlError> {
    if a.nrows() != n || a.ncols() != n {
        return Err(ControlError::DimensionMismatch {
            name,
            expected: format!("{n}×{n}"),
            found: format!("{}×{}", a.nrows(), a.ncols()),
        });
    }
    if !a.iter().all(|v| v.is_finite()) {
        return Err(ControlError::NonFinite { name });
    }
    if n > MAX_DIM {
        return Err(ControlError::TooLarge {
            name,
            n,
            max: MAX_DIM,
        });
    }
    if !is_hurwitz(a) {
        return Err(ControlError::NotHurwitz { name });
    }
    Ok(())
}

/// Checks that a scalar is finite and positive.
fn check_positive(name: &'static str, v: f64) -> Result<(), ControlError> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(ControlError::NotPositive { name, value: v })
    }
}

/// Checks an initial estimate's length, finiteness and bound.
fn check_estimate(
    name: &'static str,
    v: &[f64],
    m: usize,
    bound_name: &'static str,
    bound: f64,
) -> Result<(), ControlError> {
    if v.len() != m {
        return Err(ControlError::DimensionMismatch {
            name,
            expected: format!("length {m}"),
            found: format!("length {}", v.len()),
        });
    }
    if !v.iter().all(|x| x.is_finite()) {
        return Err(ControlError::NonFinite { name });
    }
    let norm = norm2(v);
    if norm > bound {
        return Err(ControlError::InitialEstimateOutOfBounds {
            name,
            norm,
            bound_name,
            bound,
        });
    }
    Ok(())
}

impl AdaptiveController {
    /// Validates the tuning and precomputes P (A_spᵀP + PA_sp = −I), BᵀP and the state layout.
    ///
    /// # Errors
    /// - [`ControlError::NotSquare`] / [`ControlError::Empty`] for `a_m`;
    /// - [`ControlError::NotHurwitz`] for `a_m` or `a_sp`, [`ControlError::DimensionMismatch`] when
    ///   `a_sp` is not n×n, `b` not n×m, `k_d` not m×p, `filters` not of length m (filtered
    ///   variant), `theta0`/`sigma0` not of length m;
    /// - [`ControlError::Singular`] when B lacks full column rank (Assumption 4.1);
    /// - [`ControlError::NotPositive`] for Γ, θ_b, σ_b; [`ControlError::ToleranceOutOfRange`] unless
    ///   0 < ε < θ_b and ε < σ_b; [`ControlError::InitialEstimateOutOfBounds`] when ‖θ̂0‖ > θ_b or
    ///   ‖σ̂0‖ > σ_b (the premise of (2.34)); [`ControlError::NonFinite`] for NaN or infinite entries.
    pub fn new(params: AdaptiveParams) -> Result<Self, ControlError> {
        let n = params.a_m.nrows();
        if params.a_m.ncols() != n {
            return Err(ControlError::NotSquare {
                name: "a_m",
                rows: n,
                cols: params.a_m.ncols(),
            });
        }
        if n == 0 {
            return Err(ControlError::Empty { name: "a_m" });
        }
        check_hurwitz("a_m", &params.a_m, n)?;
        check_hurwitz("a_sp", &params.a_sp, n)?;
        let m = params.b.ncols();
        if params.b.nrows() != n || m == 0 || m > n {
            return Err(ControlError::DimensionMismatch {
                name: "b",
                expected: format!("{n}×m with 1 ≤ m ≤ {n}"),
                found: format!("{}×{}", params.b.nrows(), m),
            });
        }
        if !params.b.iter().all(|v| v.is_finite()) {
            return Err(ControlError::NonFinite { name: "b" });
        }
        let btb = params.b.transpose() * &params.b;
        if checked_lu(btb).is_none() {
            return Err(ControlError::Singular { name: "b" });
        }
        check_positive("gamma", params.gamma)?;
        check_positive("theta_b", params.theta_b)?;
        check_positive("sigma_b", params.sigma_b)?;
        for (bound_name, bound) in [("theta_b", params.theta_b), ("sigma_b", params.sigma_b)] {
            if !(params.eps > 0.0 && params.eps < bound) {
                return Err(ControlError::ToleranceOutOfRange {
                    eps: params.eps,
                    bound_name,
                    bound,
                });
            }
        }
        let p = match &params.k_d {
            None => 0,
            Some(k_d) => {
                if k_d.nrows() != m || k_d.ncols() == 0 {
                    return Err(ControlError::DimensionMismatch {
                        name: "k_d",
                        expected: format!("{m}×p with p ≥ 1"),
                        found: format!("{}×{}", k_d.nrows(), k_d.ncols()),
                    });
                }
                if !k_d.iter().all(|v| v.is_finite()) {
                    return Err(ControlError::NonFinite { name: "k_d" });
                }
                k_d.ncols()
            }
        };
        if params.variant == Variant::Filtered && params.filters.len() != m {
            return Err(ControlError::DimensionMismatch {
                name: "filters",
                expected: format!("{m} filters (one per input channel)"),
                found: format!("{}", params.filters.len()),
            });
        }
        check_estimate("theta0", &params.theta0, m, "theta_b", params.theta_b)?;
        check_estimate("sigma0", &params.sigma0, m, "sigma_b", params.sigma_b)?;

        let p_lyap = solve_lyapunov(&params.a_sp, &DMatrix::identity(n, n))?;
        let btp = params.b.transpose() * &p_lyap;
        let mut filter_offsets = Vec::new();
        let mut state_dim = n + 2 * m;
        if params.variant == Variant::Filtered {
            for f in &params.filters {
                filter_offsets.push(state_dim);
                state_dim += f.order();
            }
        }
        Ok(Self {
            n,
            m,
            p,
            a_m_rm: row_major(&params.a_m),
            a_sp_rm: row_major(&params.a_sp),
            b_rm: row_major(&params.b),
            btp_rm: row_major(&btp),
            kd_rm: params.k_d.as_ref().map(row_major).unwrap_or_default(),
            p_lyap,
            filter_offsets,
            state_dim,
            params,
        })
    }

    /// Dimension n of r (and r̂).
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number m of input channels (columns of B).
    pub fn m(&self) -> usize {
        self.m
    }

    /// Length p of y_d expected by the reference term K_d y_d (0 without it).
    pub fn reference_dim(&self) -> usize {
        self.p
    }

    /// Length of the controller state vector (see the layout on the type).
    pub fn state_dim(&self) -> usize {
        self.state_dim
    }

    /// The tuning this controller was built from.
    pub fn params(&self) -> &AdaptiveParams {
        &self.params
    }

    /// P, the solution of A_spᵀP + PA_sp = −I used by the adaptive laws (2.74)–(2.75).
    pub fn lyapunov_p(&self) -> &DMatrix<f64> {
        &self.p_lyap
    }

    /// Initial controller state: r̂(0) = r0, θ̂(0) = θ̂0, σ̂(0) = σ̂0, filter states 0 (u(0) = 0).
    ///
    /// # Panics
    /// If `r0.len() != n` or `out.len() != state_dim` (a programming error of the caller).
    pub fn initial_state(&self, r0: &[f64], out: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        assert_eq!(r0.len(), n, "initial_state: r0 length");
        assert_eq!(out.len(), self.state_dim, "initial_state: state length");
        out[..n].copy_from_slice(r0);
        out[n..n + m].copy_from_slice(&self.params.theta0);
        out[n + m..n + 2 * m].copy_from_slice(&self.params.sigma0);
        out[n + 2 * m..].fill(0.0);
    }

    /// (K_d y_d)_j, or 0 without reference term.
    #[inline]
    fn reference_term(&self, j: usize, y_d: &[f64]) -> f64 {
        if self.p == 0 {
            return 0.0;
        }
        let row = &self.kd_rm[j * self.p..(j + 1) * self.p];
        row.iter().zip(y_d).map(|(k, y)| k * y).sum()
    }

    /// Checks the length of y_d against the reference term.
    #[inline]
    fn check_y_d(&self, y_d: &[f64]) {
        if self.p > 0 {
            assert_eq!(
                y_d.len(),
                self.p,
                "y_d length must match the columns of k_d"
            );
        }
    }

    /// The control u(t) (len m) applied at the plant input, from the controller state `xc`, the
    /// running maximum `r_max` = ‖r_t‖∞ and y_d(t) (len p; ignored without reference term).
    ///
    /// Filtered (2.73)/(4.69): u_j = c_j·x_{f,j}. ModelReference (Sec 2.5.5):
    /// u = −θ̂ r_max − σ̂ − K_d y_d.
    ///
    /// # Panics
    /// If `xc`, `u` or (with a reference term) `y_d` has the wrong length (a programming error of
    /// the caller).
    pub fn control(&self, xc: &[f64], r_max: f64, y_d: &[f64], u: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        assert_eq!(xc.len(), self.state_dim, "control: state length");
        assert_eq!(u.len(), m, "control: u length");
        self.check_y_d(y_d);
        match self.params.variant {
            Variant::Filtered => {
                for (j, (f, uj)) in self.params.filters.iter().zip(u.iter_mut()).enumerate() {
                    let off = self.filter_offsets[j];
                    *uj = f.output(&xc[off..off + f.order()]);
                }
            }
            Variant::ModelReference => {
                for (j, uj) in u.iter_mut().enumerate() {
                    *uj = -xc[n + j] * r_max - xc[n + m + j] - self.reference_term(j, y_d);
                }
            }
        }
    }

    /// d/dt of the controller state: predictor (2.72)/(4.72) driven by `u_pred` (u(t), or
    /// u(t − d_p) with a predictor delay, Sec 3.1), adaptive laws (2.74)–(2.75)/(4.70)–(4.71) with
    /// BᵀP r̃, and the filters (2.73)/(4.69). `r` is the measured r(t) (len n), `r_max` the running
    /// maximum ‖r_t‖∞, `y_d` the reference (len p; ignored without reference term).
    ///
    /// # Panics
    /// If a slice has the wrong length (a programming error of the caller).
    pub fn derivative(
        &self,
        xc: &[f64],
        r: &[f64],
        r_max: f64,
        u_pred: &[f64],
        y_d: &[f64],
        dxc: &mut [f64],
    ) {
        let (n, m) = (self.n, self.m);
        assert_eq!(xc.len(), self.state_dim, "derivative: state length");
        assert_eq!(dxc.len(), self.state_dim, "derivative: derivative length");
        assert_eq!(r.len(), n, "derivative: r length");
        assert_eq!(u_pred.len(), m, "derivative: u_pred length");
        self.check_y_d(y_d);
        let r_hat = &xc[..n];
        let theta = &xc[n..n + m];
        let sigma = &xc[n + m..n + 2 * m];

        // Predictor (2.72)/(4.72).
        for (i, di) in dxc[..n].iter_mut().enumerate() {
            let am = &self.a_m_rm[i * n..(i + 1) * n];
            let asp = &self.a_sp_rm[i * n..(i + 1) * n];
            let b = &self.b_rm[i * m..(i + 1) * m];
            let mut acc = 0.0;
            for (((a, s), rk), rhk) in am.iter().zip(asp).zip(r).zip(r_hat) {
                acc += a * rk + s * (rhk - rk);
            }
            for (((bj, uj), tj), sj) in b.iter().zip(u_pred).zip(theta).zip(sigma) {
                acc += bj * (uj + tj * r_max + sj);
            }
            *di = acc;
        }

        // Adaptive laws (2.74)-(2.75)/(4.70)-(4.71): y_θ = −BᵀP r̃ m, y_σ = −BᵀP r̃.
        let (_, rest) = dxc.split_at_mut(n);
        let (d_theta, rest) = rest.split_at_mut(m);
        let (d_sigma, d_filters) = rest.split_at_mut(m);
        for j in 0..m {
            let row = &self.btp_rm[j * n..(j + 1) * n];
            let g: f64 = row
                .iter()
                .zip(r_hat)
                .zip(r)
                .map(|((p, rh), rk)| p * (rh - rk))
                .sum();
            d_theta[j] = -g * r_max;
            d_sigma[j] = -g;
        }
        let (gamma, eps) = (self.params.gamma, self.params.eps);
        proj_in_place(theta, d_theta, self.params.theta_b, eps);
        proj_in_place(sigma, d_sigma, self.params.sigma_b, eps);
        d_theta.iter_mut().for_each(|v| *v *= gamma);
        d_sigma.iter_mut().for_each(|v| *v *= gamma);

        // Filters (2.73)/(4.69): input −(θ̂ m + σ̂ + K_d y_d) per channel.
        if self.params.variant == Variant::Filtered {
            let base = n + 2 * m;
            for (j, f) in self.params.filters.iter().enumerate() {
                let off = self.filter_offsets[j];
                let order = f.order();
                let e = -(theta[j] * r_max + sigma[j] + self.reference_term(j, y_d));
                f.derivative(
                    &xc[off..off + order],
                    e,
                    &mut d_filters[off - base..off - base + order],
                );
            }
        }
    }

    /// The fastest oscillation of the predictor–adaptation loop, in rad/s: the largest |Im λ| of
    /// the linearisation of (2.72), (2.74) and (2.75) about any state with no projection active,
    /// at a frozen m = ‖r_t‖∞ (`r_max`) and a frozen tracking vector r,
    ///
    /// ```text
    /// d/dt [r̃; θ̂; σ̂] = [ A_sp      m B   B ] [r̃; θ̂; σ̂]
    ///                  [ −Γ m BᵀP   0    0 ]
    ///                  [ −Γ BᵀP     0    0 ]
    /// ```
    ///
    /// With B = I, A_sp = a I and P = −I/(2a) (the Chapter 2 tuning) every channel has
    /// s² − a s + Γ p (m² + 1) = 0, so ω ≈ m √(Γ p) = √5 Γ^{1/4} m for a = −0.1√Γ: the loop rings
    /// at a frequency proportional to the largest tracking error seen so far, with damping a/2
    /// only. An explicit integrator has to resolve that ringing wherever it is excited (the
    /// projection's kinks excite it), which is what sets the step size of near-critical delay runs.
    /// `None` when the eigenvalue computation fails to converge.
    pub fn adaptation_loop_frequency(&self, r_max: f64) -> Option<f64> {
        let (n, m) = (self.n, self.m);
        let dim = n + 2 * m;
        let gamma = self.params.gamma;
        let mut a = DMatrix::zeros(dim, dim);
        a.view_mut((0, 0), (n, n)).copy_from(&self.params.a_sp);
        a.view_mut((0, n), (n, m))
            .copy_from(&(&self.params.b * r_max));
        a.view_mut((0, n + m), (n, m)).copy_from(&self.params.b);
        let btp = DMatrix::from_row_slice(m, n, &self.btp_rm);
        a.view_mut((n, 0), (m, n))
            .copy_from(&(&btp * (-gamma * r_max)));
        a.view_mut((n + m, 0), (m, n)).copy_from(&(&btp * -gamma));
        let schur = nalgebra::linalg::Schur::try_new(a, f64::EPSILON, 10_000)?;
        Some(
            schur
                .complex_eigenvalues()
                .iter()
                .fold(0.0, |w: f64, l| w.max(l.im.abs())),
        )
    }

    /// The stiff part of ∂(controller state)'/∂(controller state): the blocks
    /// ∂θ̂'/∂θ̂ = Γ ∂Proj(θ̂, y_θ)/∂θ̂ and ∂σ̂'/∂σ̂ = Γ ∂Proj(σ̂, y_σ)/∂σ̂ of the adaptive laws
    /// (2.74)–(2.75)/(4.70)–(4.71) at fixed y_θ = −BᵀP r̃ ‖r_t‖∞ and y_σ = −BᵀP r̃, each m × m
    /// row-major. They vanish unless an estimate is inside its projection band with its update
    /// pointing outwards; there their eigenvalue −2Γ yᵀx / (2εx_b − ε²) along the estimate makes
    /// the loop stiff (see [`crate::projection::proj_jacobian`]). A stiff integrator can treat
    /// these blocks implicitly and the rest explicitly.
    ///
    /// # Panics
    /// If a slice has the wrong length (a programming error of the caller).
    pub fn estimate_jacobian(
        &self,
        xc: &[f64],
        r: &[f64],
        r_max: f64,
        d_theta: &mut [f64],
        d_sigma: &mut [f64],
    ) {
        let (n, m) = (self.n, self.m);
        assert_eq!(xc.len(), self.state_dim, "estimate_jacobian: state length");
        assert_eq!(r.len(), n, "estimate_jacobian: r length");
        assert!(m <= MAX_DIM, "estimate_jacobian: m above MAX_DIM");
        let r_hat = &xc[..n];
        let theta = &xc[n..n + m];
        let sigma = &xc[n + m..n + 2 * m];
        let mut y_theta = [0.0; MAX_DIM];
        let mut y_sigma = [0.0; MAX_DIM];
        for j in 0..m {
            let row = &self.btp_rm[j * n..(j + 1) * n];
            let g: f64 = row
                .iter()
                .zip(r_hat)
                .zip(r)
                .map(|((p, rh), rk)| p * (rh - rk))
                .sum();
            y_theta[j] = -g * r_max;
            y_sigma[j] = -g;
        }
        let (gamma, eps) = (self.params.gamma, self.params.eps);
        proj_jacobian(theta, &y_theta[..m], self.params.theta_b, eps, d_theta);
        proj_jacobian(sigma, &y_sigma[..m], self.params.sigma_b, eps, d_sigma);
        d_theta.iter_mut().for_each(|v| *v *= gamma);
        d_sigma.iter_mut().for_each(|v| *v *= gamma);
    }

    /// Prediction error r̃ = r̂ − r, into `out` (len n).
    ///
    /// # Panics
    /// If a slice has the wrong length (a programming error of the caller).
    pub fn prediction_error(&self, xc: &[f64], r: &[f64], out: &mut [f64]) {
        let n = self.n;
        assert_eq!(xc.len(), self.state_dim, "prediction_error: state length");
        assert_eq!(r.len(), n, "prediction_error: r length");
        assert_eq!(out.len(), n, "prediction_error: out length");
        for ((o, rh), ri) in out.iter_mut().zip(&xc[..n]).zip(r) {
            *o = rh - ri;
        }
    }

    /// The predictor state r̂ inside a controller state.
    ///
    /// # Panics
    /// If `xc` is shorter than the layout on the type requires.
    pub fn r_hat<'a>(&self, xc: &'a [f64]) -> &'a [f64] {
        &xc[..self.n]
    }

    /// The estimate θ̂ inside a controller state.
    ///
    /// # Panics
    /// If `xc` is shorter than the layout on the type requires.
    pub fn theta_hat<'a>(&self, xc: &'a [f64]) -> &'a [f64] {
        &xc[self.n..self.n + self.m]
    }

    /// The estimate σ̂ inside a controller state.
    ///
    /// # Panics
    /// If `xc` is shorter than the layout on the type requires.
    pub fn sigma_hat<'a>(&self, xc: &'a [f64]) -> &'a [f64] {
        &xc[self.n + self.m..self.n + 2 * self.m]
    }

    /// The state of channel `j`'s filter inside a controller state (empty for the model-reference
    /// variant or j ≥ m).
    ///
    /// # Panics
    /// If `xc` is shorter than the layout on the type requires.
    pub fn filter_state<'a>(&self, xc: &'a [f64], j: usize) -> &'a [f64] {
        match (self.filter_offsets.get(j), self.params.filters.get(j)) {
            (Some(&off), Some(f)) => &xc[off..off + f.order()],
            _ => &[],
        }
    }
}
