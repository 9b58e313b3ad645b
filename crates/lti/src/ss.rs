//! Real state-space systems `x' = A x + B u`, `y = C x + D u`, their interconnections and
//! their evaluation at complex frequencies.

use crate::error::{LtiError, Result};
use crate::matrix::{CMatrix, Lu, Matrix};
use faer::c64;

/// A continuous-time real state-space system `x' = A x + B u`, `y = C x + D u`.
#[derive(Clone, Debug, PartialEq)]
pub struct Ss {
    /// State matrix, n × n.
    pub a: Matrix,
    /// Input matrix, n × m.
    pub b: Matrix,
    /// Output matrix, p × n.
    pub c: Matrix,
    /// Feedthrough matrix, p × m.
    pub d: Matrix,
}

impl Ss {
    /// A system from its four matrices, checking that their shapes fit and entries are finite.
    pub fn new(a: Matrix, b: Matrix, c: Matrix, d: Matrix) -> Result<Self> {
        let n = a.nrows();
        if a.ncols() != n {
            return Err(LtiError::Dimension(format!(
                "A is {}×{}, not square",
                n,
                a.ncols()
            )));
        }
        if b.nrows() != n || c.ncols() != n {
            return Err(LtiError::Dimension(format!(
                "A is {n}×{n}, B is {}×{}, C is {}×{}",
                b.nrows(),
                b.ncols(),
                c.nrows(),
                c.ncols()
            )));
        }
        if d.nrows() != c.nrows() || d.ncols() != b.ncols() {
            return Err(LtiError::Dimension(format!(
                "D is {}×{}, expected {}×{}",
                d.nrows(),
                d.ncols(),
                c.nrows(),
                b.ncols()
            )));
        }
        if !(a.is_finite() && b.is_finite() && c.is_finite() && d.is_finite()) {
            return Err(LtiError::InvalidArgument(
                "state-space matrices have non-finite entries".into(),
            ));
        }
        Ok(Self { a, b, c, d })
    }

    /// A static gain `y = D u` (no states).
    pub fn gain(d: Matrix) -> Self {
        let (p, m) = (d.nrows(), d.ncols());
        Self {
            a: Matrix::zeros(0, 0),
            b: Matrix::zeros(0, m),
            c: Matrix::zeros(p, 0),
            d,
        }
    }

    /// Number of states n.
    pub fn nstates(&self) -> usize {
        self.a.nrows()
    }

    /// Number of inputs m.
    pub fn ninputs(&self) -> usize {
        self.b.ncols()
    }

    /// Number of outputs p.
    pub fn noutputs(&self) -> usize {
        self.c.nrows()
    }

    /// Transfer matrix `G(s) = C (sI − A)⁻¹ B + D` at a complex point `s`.
    pub fn eval(&self, s: c64) -> Result<CMatrix> {
        let n = self.nstates();
        let mut m = self.a.to_complex().scale(c64::new(-1.0, 0.0));
        for i in 0..n {
            m[(i, i)] += s;
        }
        let mut lu = Lu::new(n);
        lu.factor(&m)
            .map_err(|_| LtiError::Singular(format!("s = {s} is an eigenvalue of A")))?;
        let mut x = self.b.to_complex();
        lu.solve_in_place(&mut x)?;
        self.c.to_complex().matmul(&x)?.add(&self.d.to_complex())
    }

    /// Frequency response `G(jω)` (ω in rad/s).
    pub fn freqresp(&self, omega_rad_s: f64) -> Result<CMatrix> {
        self.eval(c64::new(0.0, omega_rad_s))
    }

    /// Poles: the eigenvalues of A.
    pub fn poles(&self) -> Result<Vec<c64>> {
        self.a.eigenvalues()
    }

    /// True when every eigenvalue of A has a negative real part.
    pub fn is_stable(&self) -> Result<bool> {
        Ok(self.a.spectral_abscissa()? < 0.0)
    }

    /// Series connection: `u → self → next → y`, i.e. the transfer matrix `next(s) · self(s)`
    /// (python-control's `series(self, next)`).
    pub fn series(&self, next: &Ss) -> Result<Ss> {
        if next.ninputs() != self.noutputs() {
            return Err(LtiError::Dimension(format!(
                "series: {} outputs into {} inputs",
                self.noutputs(),
                next.ninputs()
            )));
        }
        let (n1, n2) = (self.nstates(), next.nstates());
        let mut a = self.a.block_diag(&next.a);
        a.set_block(n1, 0, &next.b.matmul(&self.c)?);
        let b = self.b.vcat(&next.b.matmul(&self.d)?)?;
        let c = next.d.matmul(&self.c)?.hcat(&next.c)?;
        let d = next.d.matmul(&self.d)?;
        debug_assert_eq!(a.nrows(), n1 + n2);
        Ss::new(a, b, c, d)
    }

    /// Parallel connection: the transfer matrix `self(s) + other(s)`.
    pub fn parallel(&self, other: &Ss) -> Result<Ss> {
        if other.ninputs() != self.ninputs() || other.noutputs() != self.noutputs() {
            return Err(LtiError::Dimension(format!(
                "parallel: {}×{} and {}×{} systems",
                self.noutputs(),
                self.ninputs(),
                other.noutputs(),
                other.ninputs()
            )));
        }
        let a = self.a.block_diag(&other.a);
        let b = self.b.vcat(&other.b)?;
        let c = self.c.hcat(&other.c)?;
        let d = self.d.add(&other.d)?;
        Ss::new(a, b, c, d)
    }

    /// Feedback connection `y = G (r + sign · K y)` with `G = self` in the forward path and
    /// `K = back` in the return path; `sign = -1.0` is negative feedback, giving
    /// `(I + G K)⁻¹ G` (python-control's `feedback(self, back, sign)`).
    pub fn feedback(&self, back: &Ss, sign: f64) -> Result<Ss> {
        let (p, m) = (self.noutputs(), self.ninputs());
        if back.ninputs() != p || back.noutputs() != m {
            return Err(LtiError::Dimension(format!(
                "feedback: forward path {p}×{m}, return path {}×{}",
                back.noutputs(),
                back.ninputs()
            )));
        }
        let (n1, n2) = (self.nstates(), back.nstates());
        // (I − sign D1 D2) y = C1 x1 + sign D1 C2 x2 + D1 r
        let mut e = Matrix::identity(p).sub(&self.d.matmul(&back.d)?.scale(sign))?;
        e = e
            .inverse()
            .map_err(|_| LtiError::Singular("feedback loop is algebraically singular".into()))?;
        let cy = e.matmul(&self.c.hcat(&self.d.matmul(&back.c)?.scale(sign))?)?;
        let dy = e.matmul(&self.d)?;
        // e_in = r + sign (C2 x2 + D2 y)
        let mut ce = Matrix::zeros(m, n1 + n2);
        ce.set_block(0, n1, &back.c.scale(sign));
        let ce = ce.add(&back.d.matmul(&cy)?.scale(sign))?;
        let de = Matrix::identity(m).add(&back.d.matmul(&dy)?.scale(sign))?;
        // x1' = A1 x1 + B1 e_in, x2' = A2 x2 + B2 y
        let mut a = self.a.block_diag(&back.a);
        let b1e = self.b.matmul(&ce)?;
        let b2y = back.b.matmul(&cy)?;
        let mut top = Matrix::zeros(n1 + n2, n1 + n2);
        top.set_block(0, 0, &b1e);
        top.set_block(n1, 0, &b2y);
        a = a.add(&top)?;
        let b = self.b.matmul(&de)?.vcat(&back.b.matmul(&dy)?)?;
        Ss::new(a, b, cy, dy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tf::Tf;

    fn close(a: c64, b: c64, tol: f64) -> bool {
        (a - b).norm() <= tol * (1.0 + b.norm())
    }

    #[test]
    fn interconnections_agree_with_transfer_function_algebra() {
        let g = Tf::new(vec![1.0, 3.0], vec![1.0, 2.0, 5.0]).unwrap();
        let k = Tf::new(vec![2.0, 1.0], vec![1.0, 4.0]).unwrap();
        let (gs, ks) = (g.to_ss().unwrap(), k.to_ss().unwrap());
        let ser = gs.series(&ks).unwrap();
        let par = gs.parallel(&ks).unwrap();
        let fb = gs.feedback(&ks, -1.0).unwrap();
        let pfb = gs.feedback(&ks, 1.0).unwrap();
        for w in [0.0, 0.3, 1.0, 7.0, 100.0] {
            let s = c64::new(0.1, w);
            let (gv, kv) = (g.eval(s), k.eval(s));
            assert!(close(ser.eval(s).unwrap()[(0, 0)], gv * kv, 1e-12));
            assert!(close(par.eval(s).unwrap()[(0, 0)], gv + kv, 1e-12));
            assert!(close(
                fb.eval(s).unwrap()[(0, 0)],
                gv / (1.0 + gv * kv),
                1e-12
            ));
            assert!(close(
                pfb.eval(s).unwrap()[(0, 0)],
                gv / (1.0 - gv * kv),
                1e-12
            ));
        }
    }

    #[test]
    fn mimo_feedback_with_direct_terms_matches_matrix_formula() {
        // G = [[1/(s+1), 0.5], [0, 2/(s+3)]] (D ≠ 0), K = static 2×2 gain
        let g = Ss::new(
            Matrix::diag(&[-1.0, -3.0]),
            Matrix::diag(&[1.0, 2.0]),
            Matrix::identity(2),
            Matrix::from_rows(&[[0.0, 0.5], [0.0, 0.0]]).unwrap(),
        )
        .unwrap();
        let kd = Matrix::from_rows(&[[0.3, -0.2], [0.1, 0.4]]).unwrap();
        let k = Ss::gain(kd.clone());
        let fb = g.feedback(&k, -1.0).unwrap();
        let s = c64::new(0.0, 2.0);
        let gv = g.eval(s).unwrap();
        let kv = kd.to_complex();
        let expect = CMatrix::identity(2)
            .add(&gv.matmul(&kv).unwrap())
            .unwrap()
            .solve(&gv)
            .unwrap();
        let got = fb.eval(s).unwrap();
        assert!(got.sub(&expect).unwrap().norm_fro() < 1e-13);
    }

    #[test]
    fn bad_shapes_and_poles_are_errors() {
        let r = Ss::new(
            Matrix::identity(2),
            Matrix::zeros(3, 1),
            Matrix::zeros(1, 2),
            Matrix::zeros(1, 1),
        );
        assert!(matches!(r, Err(LtiError::Dimension(_))));
        let g = Tf::new(vec![1.0], vec![1.0, 0.0]).unwrap().to_ss().unwrap();
        assert!(matches!(
            g.eval(c64::new(0.0, 0.0)),
            Err(LtiError::Singular(_))
        ));
    }
}
