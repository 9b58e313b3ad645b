//! SISO transfer functions (numerator and denominator polynomials, highest power first) and
//! transfer matrices made of them.

use crate::error::{LtiError, Result};
use crate::matrix::{CMatrix, Matrix};
use crate::poly;
use crate::ss::Ss;
use faer::c64;

/// A SISO transfer function `num(s) / den(s)`, coefficients highest power first.
#[derive(Clone, Debug, PartialEq)]
pub struct Tf {
    /// Numerator coefficients, highest power first.
    pub num: Vec<f64>,
    /// Denominator coefficients, highest power first.
    pub den: Vec<f64>,
}

impl Tf {
    /// A transfer function; leading zeros are dropped, the denominator must be nonzero and
    /// every coefficient finite.
    pub fn new(num: Vec<f64>, den: Vec<f64>) -> Result<Self> {
        if num.is_empty() || den.is_empty() {
            return Err(LtiError::InvalidArgument(
                "empty numerator or denominator".into(),
            ));
        }
        if num.iter().chain(&den).any(|x| !x.is_finite()) {
            return Err(LtiError::InvalidArgument(
                "non-finite transfer-function coefficient".into(),
            ));
        }
        let den = poly::trim(&den);
        if den == [0.0] {
            return Err(LtiError::InvalidArgument("zero denominator".into()));
        }
        Ok(Self {
            num: poly::trim(&num),
            den,
        })
    }

    /// The constant transfer function `k`.
    pub fn gain(k: f64) -> Result<Self> {
        Self::new(vec![k], vec![1.0])
    }

    /// Value at a complex point `s`.
    pub fn eval(&self, s: c64) -> c64 {
        poly::eval(&self.num, s) / poly::eval(&self.den, s)
    }

    /// Frequency response at `s = jω` (ω in rad/s).
    pub fn freqresp(&self, omega_rad_s: f64) -> c64 {
        self.eval(c64::new(0.0, omega_rad_s))
    }

    /// Series connection `self · next`.
    pub fn series(&self, next: &Tf) -> Result<Tf> {
        Tf::new(
            poly::mul(&self.num, &next.num),
            poly::mul(&self.den, &next.den),
        )
    }

    /// Parallel connection `self + other`.
    pub fn parallel(&self, other: &Tf) -> Result<Tf> {
        Tf::new(
            poly::add(
                &poly::mul(&self.num, &other.den),
                &poly::mul(&other.num, &self.den),
            ),
            poly::mul(&self.den, &other.den),
        )
    }

    /// Feedback `G / (1 − sign · G K)` with `G = self`, `K = back`; `sign = -1.0` is negative
    /// feedback.
    pub fn feedback(&self, back: &Tf, sign: f64) -> Result<Tf> {
        let num = poly::mul(&self.num, &back.den);
        let den = poly::add(
            &poly::mul(&self.den, &back.den),
            &poly::scale(&poly::mul(&self.num, &back.num), -sign),
        );
        Tf::new(num, den)
    }

    /// True when deg num ≤ deg den.
    pub fn is_proper(&self) -> bool {
        poly::degree(&self.num) <= poly::degree(&self.den)
    }

    /// Controllable-canonical state-space realisation (requires a proper transfer function).
    pub fn to_ss(&self) -> Result<Ss> {
        let (dn, dd) = (poly::degree(&self.num), poly::degree(&self.den));
        if dn > dd {
            return Err(LtiError::Improper { num: dn, den: dd });
        }
        let lead = self.den[0];
        let den: Vec<f64> = self.den.iter().map(|x| x / lead).collect();
        let n = dd;
        let mut num = vec![0.0; n + 1 - self.num.len()];
        num.extend(self.num.iter().map(|x| x / lead));
        let d0 = num[0];
        let mut a = Matrix::zeros(n, n);
        for j in 0..n {
            a[(0, j)] = -den[j + 1];
        }
        for i in 1..n {
            a[(i, i - 1)] = 1.0;
        }
        let mut b = Matrix::zeros(n, 1);
        if n > 0 {
            b[(0, 0)] = 1.0;
        }
        let c = Matrix::from_fn(1, n, |_, j| num[j + 1] - d0 * den[j + 1]);
        Ss::new(a, b, c, Matrix::from_fn(1, 1, |_, _| d0))
    }
}

/// A p × m transfer matrix whose entries are SISO transfer functions.
#[derive(Clone, Debug, PartialEq)]
pub struct TfMatrix {
    rows: usize,
    cols: usize,
    entries: Vec<Tf>,
}

impl TfMatrix {
    /// A transfer matrix from its rows of entries.
    pub fn from_rows(rows: Vec<Vec<Tf>>) -> Result<Self> {
        let r = rows.len();
        let c = rows.first().map_or(0, Vec::len);
        if rows.iter().any(|row| row.len() != c) {
            return Err(LtiError::Dimension(
                "transfer-matrix rows of different lengths".into(),
            ));
        }
        Ok(Self {
            rows: r,
            cols: c,
            entries: rows.into_iter().flatten().collect(),
        })
    }

    /// Number of outputs (rows).
    pub fn noutputs(&self) -> usize {
        self.rows
    }

    /// Number of inputs (columns).
    pub fn ninputs(&self) -> usize {
        self.cols
    }

    /// Entry `(i, j)`.
    pub fn entry(&self, i: usize, j: usize) -> Option<&Tf> {
        if i < self.rows && j < self.cols {
            self.entries.get(i * self.cols + j)
        } else {
            None
        }
    }

    /// Value at a complex point `s`.
    pub fn eval(&self, s: c64) -> CMatrix {
        CMatrix::from_fn(self.rows, self.cols, |i, j| {
            self.entries[i * self.cols + j].eval(s)
        })
    }

    /// A state-space realisation: each entry realised on its own and placed block-diagonally
    /// (exact, not minimal: a common pole of several entries appears once per entry).
    pub fn to_ss(&self) -> Result<Ss> {
        let mut a = Matrix::zeros(0, 0);
        let mut b = Matrix::zeros(0, self.cols);
        let mut c = Matrix::zeros(self.rows, 0);
        let mut d = Matrix::zeros(self.rows, self.cols);
        for i in 0..self.rows {
            for j in 0..self.cols {
                let e = self.entries[i * self.cols + j].to_ss()?;
                let k = e.nstates();
                let n0 = a.nrows();
                a = a.block_diag(&e.a);
                let mut bj = Matrix::zeros(k, self.cols);
                let mut ci = Matrix::zeros(self.rows, k);
                for r in 0..k {
                    bj[(r, j)] = e.b[(r, 0)];
                    ci[(i, r)] = e.c[(0, r)];
                }
                b = b.vcat(&bj)?;
                c = c.hcat(&ci)?;
                d[(i, j)] = e.d[(0, 0)];
                debug_assert_eq!(a.nrows(), n0 + k);
            }
        }
        Ss::new(a, b, c, d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn realisation_reproduces_the_transfer_function() {
        // (2s² + 3s + 1)/(s³ + 4s² + 6s + 4) and a biproper (s + 2)/(2s + 1)
        for tf in [
            Tf::new(vec![2.0, 3.0, 1.0], vec![1.0, 4.0, 6.0, 4.0]).unwrap(),
            Tf::new(vec![1.0, 2.0], vec![2.0, 1.0]).unwrap(),
        ] {
            let ss = tf.to_ss().unwrap();
            for w in [0.0, 0.5, 3.0, 40.0] {
                let s = c64::new(0.2, w);
                let z = ss.eval(s).unwrap()[(0, 0)];
                assert!((z - tf.eval(s)).norm() < 1e-13 * (1.0 + z.norm()));
            }
        }
    }

    #[test]
    fn improper_transfer_function_has_no_realisation() {
        let tf = Tf::new(vec![1.0, 0.0, 0.0], vec![1.0, 1.0]).unwrap();
        assert_eq!(tf.to_ss(), Err(LtiError::Improper { num: 2, den: 1 }));
    }

    #[test]
    fn transfer_matrix_realisation_matches_entries() {
        let m = TfMatrix::from_rows(vec![
            vec![
                Tf::new(vec![1.0], vec![1.0, 1.0]).unwrap(),
                Tf::new(vec![1.0, 0.0], vec![1.0, 2.0, 2.0]).unwrap(),
            ],
            vec![
                Tf::gain(3.0).unwrap(),
                Tf::new(vec![1.0, 5.0], vec![1.0, 3.0]).unwrap(),
            ],
        ])
        .unwrap();
        let ss = m.to_ss().unwrap();
        assert_eq!((ss.noutputs(), ss.ninputs(), ss.nstates()), (2, 2, 4));
        let s = c64::new(0.0, 1.7);
        let diff = ss.eval(s).unwrap().sub(&m.eval(s)).unwrap();
        assert!(diff.norm_fro() < 1e-13);
    }
}
