//! Dense LU factorisation with partial pivoting, in place on preallocated storage, for the
//! linear systems of the Rosenbrock method (the systems are small and dense: a closed loop has a
//! few dozen states, where a library's dispatch and allocation would cost more than the
//! arithmetic).

/// A square matrix and its LU factors with the row pivots, row-major.
#[derive(Debug, Clone)]
pub(crate) struct Lu {
    n: usize,
    a: Vec<f64>,
    piv: Vec<usize>,
}

impl Lu {
    /// Storage for n × n systems.
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            a: vec![0.0; n * n],
            piv: vec![0; n],
        }
    }

    /// Factorises `diag · I − m` (`m` row-major n × n). False if a pivot is zero or not finite
    /// (the matrix is singular to working precision).
    pub(crate) fn factor_shifted(&mut self, diag: f64, m: &[f64]) -> bool {
        let n = self.n;
        for (dst, src) in self.a.iter_mut().zip(m) {
            *dst = -src;
        }
        for i in 0..n {
            self.a[i * n + i] += diag;
        }
        for k in 0..n {
            let mut p = k;
            let mut best = self.a[k * n + k].abs();
            for i in k + 1..n {
                let v = self.a[i * n + k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                return false;
            }
            self.piv[k] = p;
            if p != k {
                for j in 0..n {
                    self.a.swap(k * n + j, p * n + j);
                }
            }
            let pivot = self.a[k * n + k];
            for i in k + 1..n {
                let l = self.a[i * n + k] / pivot;
                self.a[i * n + k] = l;
                if l != 0.0 {
                    let (upper, lower) = self.a.split_at_mut(i * n);
                    let row_k = &upper[k * n + k + 1..k * n + n];
                    for (x, u) in lower[k + 1..n].iter_mut().zip(row_k) {
                        *x -= l * u;
                    }
                }
            }
        }
        true
    }

    /// Solves the factorised system in place: `b` becomes the solution.
    pub(crate) fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            b.swap(k, self.piv[k]);
        }
        for i in 1..n {
            let row = &self.a[i * n..i * n + i];
            let s: f64 = row.iter().zip(&b[..i]).map(|(l, x)| l * x).sum();
            b[i] -= s;
        }
        for i in (0..n).rev() {
            let row = &self.a[i * n + i + 1..i * n + n];
            let s: f64 = row.iter().zip(&b[i + 1..]).map(|(u, x)| u * x).sum();
            b[i] = (b[i] - s) / self.a[i * n + i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (2I − M) x = b on a matrix that needs row exchanges, checked by multiplying back.
    #[test]
    fn solves_shifted_system_with_pivoting() {
        let m = [2.0, 1.0, 3.0, -4.0, 2.0, 0.5, 1.0, 7.0, 2.0];
        let mut lu = Lu::new(3);
        assert!(lu.factor_shifted(2.0, &m));
        let b = [1.0, -2.0, 0.25];
        let mut x = b;
        lu.solve(&mut x);
        for i in 0..3 {
            let row: f64 = (0..3)
                .map(|j| ((if i == j { 2.0 } else { 0.0 }) - m[i * 3 + j]) * x[j])
                .sum();
            assert!((row - b[i]).abs() < 1e-13, "row {i}: {row} vs {}", b[i]);
        }
    }

    /// A singular shifted matrix is reported, not divided by.
    #[test]
    fn reports_singular() {
        let m = [1.0, 0.0, 0.0, 1.0];
        let mut lu = Lu::new(2);
        assert!(!lu.factor_shifted(1.0, &m));
    }
}
