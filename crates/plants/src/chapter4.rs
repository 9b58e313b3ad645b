//! The Chapter 4 systems with a constant input gain (Sec 4.1, 4.4, 4.5):
//!
//! `ṙ = A(t) r + B(ω u(t − ε) + η(t, r))` (4.1), written for the closed loop as
//! `ṙ = L(t) r + B(ω u + η(t, r))`, where `u` already carries the input delay ε and the linear
//! part `L(t)` is either the printed open-loop matrix `A(t)` or the design matrix `A_m` of the
//! transformed form (4.4) — see [`LinearPart`].

use crate::{Measurement, Plant};
use nalgebra::{DMatrix, DVector};

/// Which of the Chapter 4 examples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Example {
    /// The 3-D example (4.102) of Sec 4.4.
    ThreeD,
    /// The 2-D example with the bounded nonlinearity (4.104)–(4.105) (unbounded ρ_ref range, Sec 4.5.1).
    Unbounded,
    /// The 2-D example with the nonlinearity (4.106) (finite ρ_ref range, Sec 4.5.2).
    Finite,
}

/// The linear part the plant integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinearPart {
    /// The printed open-loop matrix A(t) of (4.102) / (4.104).
    Printed,
    /// The design matrix A_m of (4.4): the printed η is then taken as the η of (4.4), which is the
    /// reading the Padé analysis of Sec 4.5 uses (its Lipschitz bound d_η = 2 is that of (4.105)).
    Design,
}

impl Example {
    /// The printed A(t) of (4.102) / (4.104), written into `a` (n×n, row-major).
    fn printed_a(self, t: f64, a: &mut [f64]) {
        match self {
            Example::ThreeD => {
                a.fill(0.0);
                a[0] = t.sin();
                a[4] = t.cos();
                a[8] = (2.0 * t).cos();
            }
            Example::Unbounded | Example::Finite => {
                a.copy_from_slice(&[0.0, 1.0, t.sin(), t.cos()]);
            }
        }
    }

    /// The nonlinearity η(t, r): (4.102), (4.105) or (4.106), written into `eta` (len m).
    fn eta(self, t: f64, r: &[f64], eta: &mut [f64]) {
        match self {
            Example::ThreeD => {
                let (r1, r2, r3) = (r[0], r[1], r[2]);
                let rr = r1 * r1 + r2 * r2 + r3 * r3;
                eta[0] = rr + r1.sin() * r1 * r2 + r3;
                eta[1] = r3 * r3 + r1 * r2 + 1.0 - (-3.0 * t).exp();
                eta[2] = r2 * r2 * r2 + 0.1 * r3 * (2.0 * t).cos();
            }
            Example::Unbounded => {
                eta[0] = (0.5 - 0.8 * (-0.3 * t).exp()) * (2.0 * r[0]).cos()
                    + (std::f64::consts::PI * t).cos() * (r[0] + r[1]).sin();
            }
            Example::Finite => {
                eta[0] = 0.3 * r[0] * (0.1 * r[0]).sin() + 0.5 * r[1] * (2.0 * t).cos();
            }
        }
    }

    /// State dimension n.
    pub fn n(self) -> usize {
        match self {
            Example::ThreeD => 3,
            Example::Unbounded | Example::Finite => 2,
        }
    }

    /// Input dimension m.
    pub fn m(self) -> usize {
        match self {
            Example::ThreeD => 3,
            Example::Unbounded | Example::Finite => 1,
        }
    }

    /// The design matrix A_m of Sec 4.4 / (4.104).
    pub fn a_m(self) -> DMatrix<f64> {
        match self {
            Example::ThreeD => DMatrix::from_diagonal_element(3, 3, -2.0),
            Example::Unbounded | Example::Finite => {
                DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, -1.4])
            }
        }
    }

    /// The input matrix B.
    pub fn b(self) -> DMatrix<f64> {
        match self {
            Example::ThreeD => DMatrix::identity(3, 3),
            Example::Unbounded | Example::Finite => DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
        }
    }

    /// The output matrix D (y = D r).
    pub fn d(self) -> DMatrix<f64> {
        match self {
            Example::ThreeD => DMatrix::identity(3, 3),
            Example::Unbounded | Example::Finite => DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        }
    }

    /// The input gain ω.
    pub fn omega(self) -> DMatrix<f64> {
        match self {
            Example::ThreeD => {
                DMatrix::from_row_slice(3, 3, &[1.8, 0.3, 0.5, 0.3, 0.6, 0.2, 0.5, 0.2, 1.2])
            }
            Example::Unbounded | Example::Finite => DMatrix::from_element(1, 1, 1.2),
        }
    }

    /// The initial state r0 the dissertation uses: 0 (4.102), (0.5, −1) (Sec 4.5.1), (−2, 2) (Sec 4.5.2).
    pub fn r0(self) -> DVector<f64> {
        match self {
            Example::ThreeD => DVector::zeros(3),
            Example::Unbounded => DVector::from_column_slice(&[0.5, -1.0]),
            Example::Finite => DVector::from_column_slice(&[-2.0, 2.0]),
        }
    }

    /// Preset identifier.
    pub fn id(self) -> &'static str {
        match self {
            Example::ThreeD => "ch4-3d",
            Example::Unbounded => "ch4-unbounded",
            Example::Finite => "ch4-finite",
        }
    }

    /// Parses a preset identifier.
    pub fn from_id(id: &str) -> Option<Self> {
        [Example::ThreeD, Example::Unbounded, Example::Finite]
            .into_iter()
            .find(|e| e.id() == id)
    }
}

/// A Chapter 4 plant ready for the closed loop.
#[derive(Debug, Clone)]
pub struct Chapter4Plant {
    example: Example,
    linear: LinearPart,
    omega: Vec<f64>,
    b: Vec<f64>,
    a_m: Vec<f64>,
}

impl Chapter4Plant {
    /// The example with its printed ω and the chosen linear part.
    pub fn new(example: Example, linear: LinearPart) -> Self {
        Self::with_omega(example, linear, &example.omega())
    }

    /// The example with a user-given input gain ω (m×m).
    pub fn with_omega(example: Example, linear: LinearPart, omega: &DMatrix<f64>) -> Self {
        let row_major = |m: &DMatrix<f64>| m.transpose().as_slice().to_vec();
        Self {
            example,
            linear,
            omega: row_major(omega),
            b: row_major(&example.b()),
            a_m: row_major(&example.a_m()),
        }
    }

    /// Which example this is.
    pub fn example(&self) -> Example {
        self.example
    }
}

impl Plant for Chapter4Plant {
    fn name(&self) -> &str {
        self.example.id()
    }

    fn state_dim(&self) -> usize {
        self.example.n()
    }

    fn input_dim(&self) -> usize {
        self.example.m()
    }

    fn state_names(&self) -> Vec<String> {
        (1..=self.example.n()).map(|i| format!("r{i}")).collect()
    }

    fn measurement(&self) -> Measurement {
        Measurement::Direct {
            dim: self.example.n(),
        }
    }

    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        const MAX: usize = 3;
        let (n, m) = (self.example.n(), self.example.m());
        let mut a = [0.0; MAX * MAX];
        match self.linear {
            LinearPart::Printed => self.example.printed_a(t, &mut a[..n * n]),
            LinearPart::Design => a[..n * n].copy_from_slice(&self.a_m),
        }
        let mut eta = [0.0; MAX];
        self.example.eta(t, x, &mut eta[..m]);
        // v = ω u + η
        let mut v = [0.0; MAX];
        for i in 0..m {
            v[i] = eta[i] + (0..m).map(|j| self.omega[i * m + j] * u[j]).sum::<f64>();
        }
        for i in 0..n {
            let lin: f64 = (0..n).map(|j| a[i * n + j] * x[j]).sum();
            let inp: f64 = (0..m).map(|j| self.b[i * m + j] * v[j]).sum();
            dx[i] = lin + inp;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_d_rhs_matches_4_102_by_hand() {
        let p = Chapter4Plant::new(Example::ThreeD, LinearPart::Printed);
        let (t, r, u) = (0.3_f64, [0.1, -0.2, 0.4], [1.0, 0.5, -0.25]);
        let mut dx = [0.0; 3];
        p.rhs(t, &r, &u, &mut dx);
        let rr = 0.01 + 0.04 + 0.16;
        let eta = [
            rr + 0.1_f64.sin() * 0.1 * -0.2 + 0.4,
            0.16 + 0.1 * -0.2 + 1.0 - (-0.9_f64).exp(),
            -0.008 + 0.1 * 0.4 * 0.6_f64.cos(),
        ];
        let wu = [
            1.8 + 0.3 * 0.5 - 0.5 * 0.25,
            0.3 + 0.6 * 0.5 - 0.2 * 0.25,
            0.5 + 0.2 * 0.5 - 1.2 * 0.25,
        ];
        let lin = [t.sin() * 0.1, t.cos() * -0.2, (2.0 * t).cos() * 0.4];
        for i in 0..3 {
            assert!((dx[i] - (lin[i] + wu[i] + eta[i])).abs() < 1e-14, "row {i}");
        }
    }

    #[test]
    fn unbounded_design_form_uses_a_m_and_4_105() {
        let p = Chapter4Plant::new(Example::Unbounded, LinearPart::Design);
        let (t, r, u) = (1.0_f64, [0.5, -1.0], [0.2]);
        let mut dx = [0.0; 2];
        p.rhs(t, &r, &u, &mut dx);
        let eta = (0.5 - 0.8 * (-0.3_f64).exp()) * 1.0_f64.cos()
            + (std::f64::consts::PI).cos() * (-0.5_f64).sin();
        assert!((dx[0] - (-1.0)).abs() < 1e-14);
        assert!((dx[1] - (-0.5 + 1.4 + 1.2 * 0.2 + eta)).abs() < 1e-14);
    }
}
