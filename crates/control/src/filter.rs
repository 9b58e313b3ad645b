//! Strictly proper, stable SISO low-pass filters C(s) in state space.
//!
//! The filtered control law (2.73)/(4.69) passes the adaptive signal through a low-pass filter:
//! k/(s + k) in Chapter 2, and any strictly proper stable C(s), such as (13s + 2)/(s² + 13s + 2) of
//! Sec 3.1, later on. A filter of order n is held in controllable canonical form:
//!
//! ```text
//! C(s) = (b_{n−1} s^{n−1} + … + b_0) / (s^n + a_{n−1} s^{n−1} + … + a_0)
//! x' = A x + b e,   A = companion(a),  b = (0, …, 0, 1)ᵀ
//! y  = c·x,         c = (b_0, …, b_{n−1})
//! ```
//!
//! so A is never stored as a dense matrix: [`LowPassFilter::derivative`] runs the companion
//! structure as a loop, with no allocation. Stability of the denominator is checked exactly by the
//! Routh–Hurwitz criterion on its coefficients (no root finding).

use nalgebra::{DMatrix, DVector};

use crate::ControlError;

/// A strictly proper, stable SISO filter C(s) in controllable canonical form (see the module
/// documentation): x' = A x + b e, y = c·x.
#[derive(Debug, Clone, PartialEq)]
pub struct LowPassFilter {
    /// Monic denominator coefficients a_0, …, a_{n−1} (lowest power first; the s^n coefficient is 1).
    den: Vec<f64>,
    /// Output vector c = (b_0, …, b_{n−1}) (numerator coefficients, lowest power first).
    c: Vec<f64>,
}

/// True when the polynomial p (highest power first, p[0] > 0) has every root in the open left
/// half-plane, by the Routh–Hurwitz criterion: every entry of the first column of the Routh array
/// is positive. A zero entry means a root on the imaginary axis or in the right half-plane.
fn routh_hurwitz(p: &[f64]) -> bool {
    let deg = p.len().saturating_sub(1);
    if p.is_empty() || p[0] <= 0.0 {
        return false;
    }
    // Positive coefficients are necessary; checking them first also settles degrees 1 and 2.
    if p.iter().any(|&v| v <= 0.0) {
        return false;
    }
    let mut prev: Vec<f64> = p.iter().step_by(2).copied().collect();
    let mut cur: Vec<f64> = p.iter().skip(1).step_by(2).copied().collect();
    for row in 1..=deg {
        if cur.first().is_none_or(|&v| v <= 0.0 || !v.is_finite()) {
            return false;
        }
        if row == deg {
            break;
        }
        let len = prev.len().saturating_sub(1).max(1);
        let next: Vec<f64> = (0..len)
            .map(|k| {
                let a = prev.get(k + 1).copied().unwrap_or(0.0);
                let b = cur.get(k + 1).copied().unwrap_or(0.0);
                (cur[0] * a - prev[0] * b) / cur[0]
            })
            .collect();
        prev = std::mem::replace(&mut cur, next);
    }
    true
}

impl LowPassFilter {
    /// The first-order filter k/(s + k) of (2.73), with bandwidth k > 0 in rad/s.
    ///
    /// # Errors
    /// [`ControlError::NotPositive`] when k ≤ 0 or is not finite.
    pub fn first_order(k: f64) -> Result<Self, ControlError> {
        if !(k > 0.0 && k.is_finite()) {
            return Err(ControlError::NotPositive {
                name: "filter bandwidth k",
                value: k,
            });
        }
        Ok(Self {
            den: vec![k],
            c: vec![k],
        })
    }

    /// C(s) = num(s)/den(s) with coefficients highest power first, e.g. `&[13.0, 2.0]`,
    /// `&[1.0, 13.0, 2.0]` for (13s + 2)/(s² + 13s + 2) of Sec 3.1.
    ///
    /// The denominator is normalised to be monic (its leading coefficient must be non-zero);
    /// leading zeros of the numerator are dropped.
    ///
    /// # Errors
    /// [`ControlError::Empty`] for an empty polynomial, [`ControlError::NonFinite`],
    /// [`ControlError::ZeroLeadingCoefficient`] when `den[0] == 0`, [`ControlError::ZeroNumerator`],
    /// [`ControlError::NotStrictlyProper`] unless deg num < deg den, and
    /// [`ControlError::UnstableFilter`] when the denominator fails the Routh–Hurwitz test.
    pub fn from_transfer_function(num: &[f64], den: &[f64]) -> Result<Self, ControlError> {
        if num.is_empty() {
            return Err(ControlError::Empty { name: "num" });
        }
        if den.is_empty() {
            return Err(ControlError::Empty { name: "den" });
        }
        if !num.iter().all(|v| v.is_finite()) {
            return Err(ControlError::NonFinite { name: "num" });
        }
        if !den.iter().all(|v| v.is_finite()) {
            return Err(ControlError::NonFinite { name: "den" });
        }
        if den[0] == 0.0 {
            return Err(ControlError::ZeroLeadingCoefficient { name: "den" });
        }
        let first_nonzero = num
            .iter()
            .position(|&v| v != 0.0)
            .ok_or(ControlError::ZeroNumerator)?;
        let num = &num[first_nonzero..];
        let den_degree = den.len() - 1;
        let num_degree = num.len() - 1;
        if num_degree >= den_degree {
            return Err(ControlError::NotStrictlyProper {
                num_degree,
                den_degree,
            });
        }
        let lead = den[0];
        let monic: Vec<f64> = den.iter().map(|v| v / lead).collect();
        if !routh_hurwitz(&monic) {
            return Err(ControlError::UnstableFilter { den: den.to_vec() });
        }
        let n = den_degree;
        // a_i = coefficient of s^i, i < n.
        let a: Vec<f64> = (0..n).map(|i| monic[n - i]).collect();
        let mut c = vec![0.0; n];
        for (i, ci) in c.iter_mut().enumerate().take(num.len()) {
            *ci = num[num.len() - 1 - i] / lead;
        }
        Ok(Self { den: a, c })
    }

    /// Filter order n (the number of states).
    pub fn order(&self) -> usize {
        self.den.len()
    }

    /// Steady-state gain C(0) = b_0 / a_0.
    pub fn dc_gain(&self) -> f64 {
        self.c[0] / self.den[0]
    }

    /// Output y = c·x.
    ///
    /// # Panics
    /// If `x.len() != self.order()` (a programming error of the caller).
    pub fn output(&self, x: &[f64]) -> f64 {
        assert_eq!(x.len(), self.order(), "LowPassFilter::output: state length");
        self.c.iter().zip(x).map(|(c, x)| c * x).sum()
    }

    /// State derivative x' = A x + b e (companion structure, no allocation).
    ///
    /// # Panics
    /// If `x` or `dx` does not have length `self.order()` (a programming error of the caller).
    pub fn derivative(&self, x: &[f64], e: f64, dx: &mut [f64]) {
        let n = self.order();
        assert_eq!(x.len(), n, "LowPassFilter::derivative: state length");
        assert_eq!(dx.len(), n, "LowPassFilter::derivative: derivative length");
        let mut last = e;
        for (a, xi) in self.den.iter().zip(x) {
            last -= a * xi;
        }
        dx[..n - 1].copy_from_slice(&x[1..]);
        dx[n - 1] = last;
    }

    /// Numerator coefficients of the monic-normalised C(s), highest power first, of length n
    /// (leading entries may be zero).
    pub fn numerator(&self) -> Vec<f64> {
        self.c.iter().rev().copied().collect()
    }

    /// Monic denominator coefficients of C(s), highest power first, of length n + 1.
    pub fn denominator(&self) -> Vec<f64> {
        std::iter::once(1.0)
            .chain(self.den.iter().rev().copied())
            .collect()
    }

    /// The realisation (A, b, c) as dense matrices, for frequency-domain analysis.
    pub fn state_space(&self) -> (DMatrix<f64>, DVector<f64>, DVector<f64>) {
        let n = self.order();
        let mut a = DMatrix::zeros(n, n);
        for i in 0..n - 1 {
            a[(i, i + 1)] = 1.0;
        }
        for (j, aj) in self.den.iter().enumerate() {
            a[(n - 1, j)] = -aj;
        }
        let mut b = DVector::zeros(n);
        b[n - 1] = 1.0;
        (a, b, DVector::from_column_slice(&self.c))
    }
}
