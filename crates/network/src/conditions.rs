//! Stability conditions of the synchronisation network (Sec 6.3, 6.5.3, 6.5.4, 6.8), each
//! reported as holds / fails and by how much.
//!
//! Notation: N robots with n joints, A_m = a A_0 with A_0 Hurwitz and A_0ᵀP_0 + P_0A_0 = −I
//! (P_0 does not depend on a), κ = λ_max(P_0)/λ_min(P_0), ω(q) = M_a⁻¹ with
//! ω_l I ≤ ω ≤ ω_h. The split A_m = a A_0 used here takes a = −(spectral abscissa of A_m), so
//! A_0 has spectral abscissa −1; the Razumikhin conditions are invariant under that choice (both
//! sides scale with a), the Lyapunov–Krasovskii one is not (its Q carries e^{aT}).
//!
//! - Razumikhin, perfect cancellation (6.16)–(6.18): a > 2b_1 + 2b_2 √(p κ) with
//!   b_1 = ‖P_0(D⊗I)‖∞, b_2 = ‖P_0(A_d⊗I)‖∞.
//! - Razumikhin, adaptive network (6.50)–(6.55): a > 2c_1 + 2c_2 √(p κ) with
//!   c_1 = ‖P_0‖∞ ω_h (Nn√(Nn)/ω_l (ω_h + 1) + 1) ‖D⊗I‖∞ and c_2 the same with A_d.
//!   Both thresholds are delay-independent. The ratio under the square root is
//!   λ_max/λ_min as in (6.53) (Razumikhin's premise V(r(t − τ)) < pV(r(t)) gives
//!   ‖r(t − τ)‖ ≤ √(p λ_max/λ_min) ‖r(t)‖; the inverse ratio printed in (6.17)–(6.18) is a typo).
//!   The conditions need p > 1; a strict inequality at p = 1 implies one for some p > 1, so
//!   p = 1 (the default) reports the least conservative threshold.
//! - Lyapunov–Krasovskii (6.64)–(6.70), delay-dependent: with x = [z; v] of (6.42),
//!   P = diag(P_0, I), Q = diag(e^{aT}k² I, I), the functional (6.65) satisfies V̇ + aV < 0
//!   when the LMI (6.67) holds. The matrix is formed from its derivation: the term from aV is
//!   aP (the text prints a I, which is the same when P = I, as in the alternate design), and the
//!   Schur complements (6.68)–(6.70) carry P: e^{aT} P B Q⁻¹ Bᵀ P (the text drops P). ω(q) is
//!   taken constant, ω = ω_0 I, and the LMI is checked at ω_0 = ω_l and ω_0 = ω_h (the
//!   extremes of a uniform scaling; a necessary check, not a proof for every ω(q)).
//!   The alternate design (6.123) replaces A_m by ω A_m in A_11 and uses P = I (Sec 6.8).

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::NetworkError;
use crate::graph::Digraph;

/// Which controller the conditions are for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Design {
    /// u_i = u_i^ad + u_i^sync (6.19).
    Standard,
    /// u_i = A_m,i r_i + u_i^ad + u_i^sync (6.123).
    Alternate,
}

/// The data the conditions need.
#[derive(Debug, Clone, PartialEq)]
pub struct ConditionInputs {
    /// A_m of every robot (n×n, Hurwitz).
    pub a_m: DMatrix<f64>,
    /// Filter bandwidth k (rad/s).
    pub k: f64,
    /// Communication delay T (s).
    pub delay_s: f64,
    /// Lower bound ω_l of ω(q) = M_a⁻¹ (6.4).
    pub omega_l: f64,
    /// Upper bound ω_h of ω(q) (6.4).
    pub omega_h: f64,
    /// Razumikhin constant p ≥ 1 (see the module docs).
    pub p: f64,
    /// Standard or alternate design.
    pub design: Design,
}

/// One Razumikhin threshold on the scaling a.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Razumikhin {
    /// The scaling a of A_m = a A_0.
    pub a: f64,
    /// The smallest admissible a: 2c_1 + 2c_2 √(pκ) (or with b_1, b_2).
    pub threshold: f64,
    /// a − threshold (> 0 when the condition holds).
    pub margin: f64,
    /// Whether a > threshold.
    pub holds: bool,
    /// c_1 (or b_1).
    pub c1: f64,
    /// c_2 (or b_2).
    pub c2: f64,
    /// κ = λ_max(P_0)/λ_min(P_0).
    pub kappa: f64,
}

/// The Lyapunov–Krasovskii LMI (6.67) and its Schur-complement parts (6.69), (6.70).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Krasovskii {
    /// The scaling a.
    pub a: f64,
    /// Filter bandwidth k (rad/s).
    pub k: f64,
    /// Delay T (s).
    pub delay_s: f64,
    /// The uniform ω_0 values checked.
    pub omega: Vec<f64>,
    /// Largest eigenvalue of the (6.67) matrix, worst over the ω_0 checked (< 0 when it holds).
    pub lmi_max_eigenvalue: f64,
    /// Largest eigenvalue of the (6.69) block, worst over ω_0.
    pub cond_6_69_max_eigenvalue: f64,
    /// Largest eigenvalue of the (6.70) Schur complement (NaN when (6.69) fails, as the
    /// complement then does not decide the LMI), worst over ω_0.
    pub cond_6_70_max_eigenvalue: f64,
    /// −lmi_max_eigenvalue (> 0 when it holds).
    pub margin: f64,
    /// Whether the LMI (6.67) holds at every ω_0 checked.
    pub holds: bool,
}

/// Every condition for one network and tuning.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Conditions {
    /// Which design the conditions are for.
    pub design: Design,
    /// Razumikhin threshold with perfect cancellation (6.18).
    pub razumikhin_ideal: Razumikhin,
    /// Razumikhin threshold of the adaptive network (6.55).
    pub razumikhin: Razumikhin,
    /// Lyapunov–Krasovskii LMI (6.67)–(6.70).
    pub krasovskii: Krasovskii,
}

fn kron(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    a.kronecker(b)
}

fn norm_inf(m: &DMatrix<f64>) -> f64 {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

fn sym_eigs(m: &DMatrix<f64>) -> Result<Vec<f64>, NetworkError> {
    let s = (m + m.transpose()) * 0.5;
    lacs_lti::Matrix::from_fn(s.nrows(), s.ncols(), |i, j| s[(i, j)])
        .symmetric_eigenvalues()
        .map_err(|e| NetworkError::Numerics(e.to_string()))
}

fn max_eig(m: &DMatrix<f64>) -> Result<f64, NetworkError> {
    Ok(sym_eigs(m)?.into_iter().fold(f64::NEG_INFINITY, f64::max))
}

/// The split A_m = a A_0 (a = −spectral abscissa) and P_0 of A_0ᵀP_0 + P_0A_0 = −I.
///
/// # Errors
/// [`NetworkError::Numerics`] when A_m is not square and Hurwitz.
pub fn split_a_m(a_m: &DMatrix<f64>) -> Result<(f64, DMatrix<f64>, DMatrix<f64>), NetworkError> {
    let n = a_m.nrows();
    if a_m.ncols() != n || n == 0 {
        return Err(NetworkError::Dimension("A_m must be square".into()));
    }
    let abscissa = lacs_lti::Matrix::from_fn(n, n, |i, j| a_m[(i, j)])
        .spectral_abscissa()
        .map_err(|e| NetworkError::Numerics(e.to_string()))?;
    if abscissa.is_nan() || abscissa >= 0.0 {
        return Err(NetworkError::Numerics(format!(
            "A_m is not Hurwitz (spectral abscissa {abscissa})"
        )));
    }
    let a = -abscissa;
    let a0 = a_m / a;
    let p0 = lacs_control::solve_lyapunov(&a0, &DMatrix::identity(n, n))
        .map_err(|e| NetworkError::Numerics(e.to_string()))?;
    Ok((a, a0, p0))
}

/// The checks every condition makes of its design constants: k > 0, 0 < ω_l ≤ ω_h, and a
/// finite non-negative delay T (s).
pub(crate) fn check_design(
    k: f64,
    omega_l: f64,
    omega_h: f64,
    delay_s: f64,
) -> Result<(), NetworkError> {
    let ok = |v: f64| v.is_finite() && v > 0.0;
    if !(ok(k) && ok(omega_l) && ok(omega_h) && omega_l <= omega_h) {
        return Err(NetworkError::Numerics(format!(
            "need k > 0 and 0 < ω_l ≤ ω_h (k = {k}, ω_l = {omega_l}, ω_h = {omega_h})"
        )));
    }
    if !(delay_s.is_finite() && delay_s >= 0.0) {
        return Err(NetworkError::Delay(format!(
            "delay {delay_s} s must be finite and non-negative"
        )));
    }
    Ok(())
}

fn check_inputs(inp: &ConditionInputs) -> Result<(), NetworkError> {
    check_design(inp.k, inp.omega_l, inp.omega_h, inp.delay_s)?;
    if !(inp.p.is_finite() && inp.p >= 1.0) {
        return Err(NetworkError::Numerics(format!("p = {} must be ≥ 1", inp.p)));
    }
    Ok(())
}

/// The Razumikhin thresholds (6.18) (perfect cancellation) and (6.55) (adaptive network).
///
/// # Errors
/// [`NetworkError::Numerics`] for a non-Hurwitz A_m or invalid bounds.
pub fn razumikhin(
    graph: &Digraph,
    inp: &ConditionInputs,
) -> Result<(Razumikhin, Razumikhin), NetworkError> {
    check_inputs(inp)?;
    let (a, _, p0) = split_a_m(&inp.a_m)?;
    let n = p0.nrows();
    let big_n = graph.nodes();
    let eye_n = DMatrix::identity(n, n);
    let p_coll = kron(&DMatrix::identity(big_n, big_n), &p0);
    let d = kron(&graph.in_degree_matrix(), &eye_n);
    let ad = kron(&graph.adjacency(), &eye_n);
    let eig = sym_eigs(&p0)?;
    let (lmin, lmax) = (eig[0], eig[eig.len() - 1]);
    let kappa = lmax / lmin;
    let root = (inp.p * kappa).sqrt();
    let report = |c1: f64, c2: f64| {
        let threshold = 2.0 * c1 + 2.0 * c2 * root;
        Razumikhin {
            a,
            threshold,
            margin: a - threshold,
            holds: a > threshold,
            c1,
            c2,
            kappa,
        }
    };
    let ideal = report(norm_inf(&(&p_coll * &d)), norm_inf(&(&p_coll * &ad)));
    let nn = (big_n * n) as f64;
    let (wl, wh) = (inp.omega_l, inp.omega_h);
    let gain = wh * (nn * nn.sqrt() / wl * (wh + 1.0) + 1.0);
    let p_norm = norm_inf(&p0);
    let adaptive = report(p_norm * gain * norm_inf(&d), p_norm * gain * norm_inf(&ad));
    Ok((ideal, adaptive))
}

/// The (6.67) matrix, the (6.68) matrix and the sizes, for a uniform ω = ω_0 I.
fn krasovskii_matrices(
    graph: &Digraph,
    inp: &ConditionInputs,
    omega0: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>, usize), NetworkError> {
    let (a, _, p0) = split_a_m(&inp.a_m)?;
    let n = p0.nrows();
    let big_n = graph.nodes();
    let m = big_n * n;
    let k = inp.k;
    let eye_n = DMatrix::identity(n, n);
    let eye = DMatrix::<f64>::identity(m, m);
    let d = kron(&graph.in_degree_matrix(), &eye_n);
    let ad = kron(&graph.adjacency(), &eye_n);
    let a_m = kron(&DMatrix::identity(big_n, big_n), &inp.a_m);
    let w = omega0;
    let a11 = match inp.design {
        Design::Standard => &a_m - &d * w,
        Design::Alternate => &a_m * w - &d * w,
    };
    let a12 = &eye * w;
    let a21 = &d * (k * (w - 1.0));
    let a22 = &eye * (-k * w);
    let b11 = &ad * w;
    let b21 = &ad * (-k * (w - 1.0));
    let mut big_a = DMatrix::zeros(2 * m, 2 * m);
    big_a.view_mut((0, 0), (m, m)).copy_from(&a11);
    big_a.view_mut((0, m), (m, m)).copy_from(&a12);
    big_a.view_mut((m, 0), (m, m)).copy_from(&a21);
    big_a.view_mut((m, m), (m, m)).copy_from(&a22);
    let mut big_b = DMatrix::zeros(2 * m, 2 * m);
    big_b.view_mut((0, 0), (m, m)).copy_from(&b11);
    big_b.view_mut((m, 0), (m, m)).copy_from(&b21);
    let mut p = DMatrix::identity(2 * m, 2 * m);
    if inp.design == Design::Standard {
        let p_coll = kron(&DMatrix::identity(big_n, big_n), &p0);
        p.view_mut((0, 0), (m, m)).copy_from(&p_coll);
    }
    let e = (a * inp.delay_s).exp();
    let mut q = DMatrix::identity(2 * m, 2 * m);
    q.view_mut((0, 0), (m, m)).copy_from(&(&eye * (e * k * k)));
    let x = big_a.transpose() * &p + &p * &big_a + &q + &p * a;
    let pb = &p * &big_b;
    let mut lmi = DMatrix::zeros(4 * m, 4 * m);
    lmi.view_mut((0, 0), (2 * m, 2 * m)).copy_from(&x);
    lmi.view_mut((0, 2 * m), (2 * m, 2 * m)).copy_from(&pb);
    lmi.view_mut((2 * m, 0), (2 * m, 2 * m))
        .copy_from(&pb.transpose());
    lmi.view_mut((2 * m, 2 * m), (2 * m, 2 * m))
        .copy_from(&(&q * (-1.0 / e)));
    let q_inv = q
        .clone()
        .try_inverse()
        .ok_or_else(|| NetworkError::Numerics("Q is singular".into()))?;
    let x68 = &x + &pb * q_inv * pb.transpose() * e;
    Ok((lmi, x68, m))
}

/// The Lyapunov–Krasovskii LMI (6.67) and its parts (6.69), (6.70).
///
/// # Errors
/// [`NetworkError::Numerics`] for a non-Hurwitz A_m, invalid bounds or a failed eigenvalue
/// iteration.
pub fn krasovskii(graph: &Digraph, inp: &ConditionInputs) -> Result<Krasovskii, NetworkError> {
    check_inputs(inp)?;
    let (a, _, _) = split_a_m(&inp.a_m)?;
    let mut omegas = vec![inp.omega_l];
    if inp.omega_h != inp.omega_l {
        omegas.push(inp.omega_h);
    }
    let (mut lmi_max, mut c69, mut c70) = (f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for &w in &omegas {
        let (lmi, x68, m) = krasovskii_matrices(graph, inp, w)?;
        lmi_max = lmi_max.max(max_eig(&lmi)?);
        let x11 = x68.view((0, 0), (m, m)).into_owned();
        let x12 = x68.view((0, m), (m, m)).into_owned();
        let x22 = x68.view((m, m), (m, m)).into_owned();
        let e69 = max_eig(&x22)?;
        c69 = c69.max(e69);
        let e70 = if e69 < 0.0 {
            let inv = x22
                .try_inverse()
                .ok_or_else(|| NetworkError::Numerics("(6.69) block is singular".into()))?;
            max_eig(&(&x11 - &x12 * inv * x12.transpose()))?
        } else {
            f64::NAN
        };
        c70 = if c70.is_nan() || e70.is_nan() {
            f64::NAN
        } else {
            c70.max(e70)
        };
    }
    Ok(Krasovskii {
        a,
        k: inp.k,
        delay_s: inp.delay_s,
        omega: omegas,
        lmi_max_eigenvalue: lmi_max,
        cond_6_69_max_eigenvalue: c69,
        cond_6_70_max_eigenvalue: c70,
        margin: -lmi_max,
        holds: lmi_max < 0.0,
    })
}

/// Every condition for one network and tuning.
///
/// # Errors
/// As [`razumikhin`] and [`krasovskii`].
pub fn conditions(graph: &Digraph, inp: &ConditionInputs) -> Result<Conditions, NetworkError> {
    let (razumikhin_ideal, razumikhin) = razumikhin(graph, inp)?;
    Ok(Conditions {
        design: inp.design,
        razumikhin_ideal,
        razumikhin,
        krasovskii: krasovskii(graph, inp)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inputs(a_m: DMatrix<f64>, k: f64, t: f64) -> ConditionInputs {
        ConditionInputs {
            a_m,
            k,
            delay_s: t,
            omega_l: 1.0,
            omega_h: 1.0,
            p: 1.0,
            design: Design::Standard,
        }
    }

    fn scalar(v: f64) -> DMatrix<f64> {
        DMatrix::from_element(1, 1, v)
    }

    /// (6.18) by hand: two scalar nodes exchanging measurements (D = A_d ⊗ … with in-degree
    /// 1), A_m = −a: A_0 = −1, P_0 = 1/2, κ = 1, b_1 = b_2 = 1/2, threshold 2 — so a = 3 holds
    /// with margin 1 and a = 1.5 fails by 0.5, whatever the delay.
    #[test]
    fn razumikhin_ideal_threshold_by_hand() {
        let g = Digraph::from_pairs("pair", 2, &[[1, 2], [2, 1]], None).unwrap();
        let (ideal, _) = razumikhin(&g, &inputs(scalar(-3.0), 10.0, 1.0)).unwrap();
        assert!((ideal.threshold - 2.0).abs() < 1e-12);
        assert!(ideal.holds && (ideal.margin - 1.0).abs() < 1e-12);
        let (ideal, _) = razumikhin(&g, &inputs(scalar(-1.5), 10.0, 5.0)).unwrap();
        assert!(!ideal.holds && (ideal.margin + 0.5).abs() < 1e-12);
    }

    /// (6.50)–(6.55) by hand for the same pair with ω = I (ω_l = ω_h = 1), N n = 2:
    /// c_1 = c_2 = ‖P_0‖∞ (2√2 · 2 + 1) · 1 = (4√2 + 1)/2, threshold 2 c_1 (1 + √p) with p = 1.
    /// The thresholds depend on A_0 only (Lemma 6.1: a can be designed independently): scaling
    /// A_m = −diag(15, 20, 10) by 7 scales a by 7 and leaves both thresholds unchanged.
    #[test]
    fn razumikhin_adaptive_threshold_by_hand_and_scaling() {
        let g = Digraph::from_pairs("pair", 2, &[[1, 2], [2, 1]], None).unwrap();
        let (_, ad) = razumikhin(&g, &inputs(scalar(-3.0), 10.0, 1.0)).unwrap();
        let c = (4.0 * 2f64.sqrt() + 1.0) / 2.0;
        assert!((ad.c1 - c).abs() < 1e-12 && (ad.c2 - c).abs() < 1e-12);
        assert!((ad.threshold - 4.0 * c).abs() < 1e-12);
        assert!(!ad.holds);
        let ring = Digraph::preset("fig6-3a").unwrap();
        let a_m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-15.0, -20.0, -10.0]));
        let (i1, a1) = razumikhin(&ring, &inputs(a_m.clone(), 20.0, 1.0)).unwrap();
        let (i7, a7) = razumikhin(&ring, &inputs(a_m * 7.0, 20.0, 1.0)).unwrap();
        assert!((i7.a - 7.0 * i1.a).abs() < 1e-9 && (a7.a - 7.0 * a1.a).abs() < 1e-9);
        assert!((i7.threshold - i1.threshold).abs() < 1e-9 * i1.threshold);
        assert!((a7.threshold - a1.threshold).abs() < 1e-9 * a1.threshold);
        // A_0 = −diag(1.5, 2, 1): P_0 = diag(1/3, 1/4, 1/2), κ = 2, b = 1/2 (in-degree 1):
        // threshold 1 + √2 < a = 10.
        assert!((i1.kappa - 2.0).abs() < 1e-12);
        assert!((i1.threshold - (1.0 + 2f64.sqrt())).abs() < 1e-12);
        assert!(i1.holds);
    }

    /// (6.67) by hand: one robot, one joint, no neighbours, ω = 1, A_m = −2 (a = 2, P_0 = 1/2),
    /// k = 1, T = 0: B = 0 and the LMI is diag(X, −Q) with X = [[−a/2 + k², 1/2], [1/2,
    /// 1 + a − 2k]] = [[0, 1/2], [1/2, 1]], whose largest eigenvalue is (1 + √2)/2 > 0: fails.
    /// (6.69) is X_22 = 1 > 0.
    #[test]
    fn krasovskii_by_hand() {
        let g = Digraph::from_pairs("one", 1, &[], None).unwrap();
        let kr = krasovskii(&g, &inputs(scalar(-2.0), 1.0, 0.0)).unwrap();
        assert!((kr.lmi_max_eigenvalue - (1.0 + 2f64.sqrt()) / 2.0).abs() < 1e-12);
        assert!(!kr.holds && kr.margin < 0.0);
        assert!((kr.cond_6_69_max_eigenvalue - 1.0).abs() < 1e-12);
        assert!(kr.cond_6_70_max_eigenvalue.is_nan());
    }

    /// Schur complements (6.67) ⇔ (6.69) ∧ (6.70): over a sweep of a, k, T and ω the LMI's
    /// verdict always equals the two-part verdict, and the sweep contains cases where (6.69)
    /// holds so that (6.70) is exercised.
    #[test]
    fn krasovskii_lmi_equals_its_schur_complements() {
        let g = Digraph::preset("fig7-1a").unwrap();
        let mut exercised = 0;
        for &a in &[0.5, 2.0, 10.0] {
            for &k in &[0.3, 2.0, 20.0] {
                for &t in &[0.0, 0.1, 1.0] {
                    for &w in &[0.5, 1.0, 3.0] {
                        for design in [Design::Standard, Design::Alternate] {
                            let mut inp = inputs(scalar(-a), k, t);
                            inp.omega_l = w;
                            inp.omega_h = w;
                            inp.design = design;
                            let kr = krasovskii(&g, &inp).unwrap();
                            let parts = kr.cond_6_69_max_eigenvalue < 0.0
                                && kr.cond_6_70_max_eigenvalue < 0.0;
                            assert_eq!(kr.holds, parts, "a {a} k {k} T {t} ω {w} {design:?}");
                            if kr.cond_6_69_max_eigenvalue < 0.0 {
                                exercised += 1;
                            }
                        }
                    }
                }
            }
        }
        assert!(exercised > 0);
    }
}
