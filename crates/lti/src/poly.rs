//! Real polynomials stored with the highest power first (python-control's convention).

use faer::c64;

/// Product of two polynomials.
pub fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    if a.is_empty() || b.is_empty() {
        return Vec::new();
    }
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, &x) in a.iter().enumerate() {
        for (j, &y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// Sum of two polynomials (aligned at the constant term).
pub fn add(a: &[f64], b: &[f64]) -> Vec<f64> {
    let n = a.len().max(b.len());
    let mut out = vec![0.0; n];
    for (k, &x) in a.iter().rev().enumerate() {
        out[n - 1 - k] += x;
    }
    for (k, &x) in b.iter().rev().enumerate() {
        out[n - 1 - k] += x;
    }
    out
}

/// `a` multiplied by the scalar `k`.
pub fn scale(a: &[f64], k: f64) -> Vec<f64> {
    a.iter().map(|x| x * k).collect()
}

/// Drops leading zero coefficients (keeps at least one coefficient).
pub fn trim(a: &[f64]) -> Vec<f64> {
    let first = a
        .iter()
        .position(|&x| x != 0.0)
        .unwrap_or(a.len().saturating_sub(1));
    if a.is_empty() {
        vec![0.0]
    } else {
        a[first..].to_vec()
    }
}

/// Value at a complex point by Horner's rule.
pub fn eval(a: &[f64], s: c64) -> c64 {
    a.iter().fold(c64::new(0.0, 0.0), |acc, &x| acc * s + x)
}

/// Degree (of the trimmed polynomial; the zero polynomial has degree 0).
pub fn degree(a: &[f64]) -> usize {
    trim(a).len() - 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_and_sum_of_simple_polynomials() {
        // (s + 1)(s + 2) = s² + 3s + 2; + (s + 1) = s² + 4s + 3
        let p = mul(&[1.0, 1.0], &[1.0, 2.0]);
        assert_eq!(p, vec![1.0, 3.0, 2.0]);
        assert_eq!(add(&p, &[1.0, 1.0]), vec![1.0, 4.0, 3.0]);
        assert_eq!(trim(&[0.0, 0.0, 2.0, 1.0]), vec![2.0, 1.0]);
        let v = eval(&p, c64::new(0.0, 1.0)); // -1 + 3i + 2
        assert!((v - c64::new(1.0, 3.0)).norm() < 1e-15);
    }
}
