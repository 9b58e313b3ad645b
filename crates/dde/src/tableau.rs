//! Dormand–Prince 5(4) coefficients (Dormand & Prince 1980; HNW I, Table II.5.2) and the
//! continuous-extension weights of Hairer's DOPRI5 (HNW I, Sec. II.6, dense output of order 4).

pub(crate) const C2: f64 = 1.0 / 5.0;
pub(crate) const C3: f64 = 3.0 / 10.0;
pub(crate) const C4: f64 = 4.0 / 5.0;
pub(crate) const C5: f64 = 8.0 / 9.0;

pub(crate) const A21: f64 = 1.0 / 5.0;
pub(crate) const A31: f64 = 3.0 / 40.0;
pub(crate) const A32: f64 = 9.0 / 40.0;
pub(crate) const A41: f64 = 44.0 / 45.0;
pub(crate) const A42: f64 = -56.0 / 15.0;
pub(crate) const A43: f64 = 32.0 / 9.0;
pub(crate) const A51: f64 = 19372.0 / 6561.0;
pub(crate) const A52: f64 = -25360.0 / 2187.0;
pub(crate) const A53: f64 = 64448.0 / 6561.0;
pub(crate) const A54: f64 = -212.0 / 729.0;
pub(crate) const A61: f64 = 9017.0 / 3168.0;
pub(crate) const A62: f64 = -355.0 / 33.0;
pub(crate) const A63: f64 = 46732.0 / 5247.0;
pub(crate) const A64: f64 = 49.0 / 176.0;
pub(crate) const A65: f64 = -5103.0 / 18656.0;
/// 5th-order weights (= the 7th stage's row: first same as last).
pub(crate) const A71: f64 = 35.0 / 384.0;
pub(crate) const A73: f64 = 500.0 / 1113.0;
pub(crate) const A74: f64 = 125.0 / 192.0;
pub(crate) const A75: f64 = -2187.0 / 6784.0;
pub(crate) const A76: f64 = 11.0 / 84.0;

/// Error weights: 5th-order minus 4th-order solution.
pub(crate) const E1: f64 = 71.0 / 57600.0;
pub(crate) const E3: f64 = -71.0 / 16695.0;
pub(crate) const E4: f64 = 71.0 / 1920.0;
pub(crate) const E5: f64 = -17253.0 / 339200.0;
pub(crate) const E6: f64 = 22.0 / 525.0;
pub(crate) const E7: f64 = -1.0 / 40.0;

/// Dense-output weights of the r5 coefficient.
pub(crate) const D1: f64 = -12715105075.0 / 11282082432.0;
pub(crate) const D3: f64 = 87487479700.0 / 32700410799.0;
pub(crate) const D4: f64 = -10690763975.0 / 1880347072.0;
pub(crate) const D5: f64 = 701980252875.0 / 199316789632.0;
pub(crate) const D6: f64 = -1453857185.0 / 822651844.0;
pub(crate) const D7: f64 = 69997945.0 / 29380423.0;

/// Step-control safety factor of DOPRI5.
pub(crate) const SAFE: f64 = 0.9;
/// Lund stabilisation exponent β of DOPRI5's PI controller.
pub(crate) const BETA: f64 = 0.04;
/// Exponent on the current error: 1/5 − 0.75 β.
pub(crate) const EXPO1: f64 = 0.2 - BETA * 0.75;
/// h_new ≥ h / FACC1 = h / 5.
pub(crate) const FACC1: f64 = 5.0;
/// h_new ≤ h / FACC2 = 10 h.
pub(crate) const FACC2: f64 = 0.1;

/// The part of a Rosenbrock tableau (HNW II, Sec. IV.7) that the shared stage loop reads: stage
/// arguments x + Σ_{j<i} a_ij k_j at times t + α_i h, the new state x + Σ b_j k_j and the error
/// estimate Σ e_j k_j with e = b − b̂.
pub(crate) struct Rosenbrock {
    /// Stage-argument rows a_ij (row i has i entries; zero entries are skipped).
    pub(crate) a: &'static [&'static [f64]],
    /// Stage times α_i as fractions of the step; 1 means exactly the step end. One per stage.
    pub(crate) alpha: &'static [f64],
    /// Weights b_j of the new state.
    pub(crate) b: &'static [f64],
    /// Error weights e_j = b_j − b̂_j (zero entries are skipped).
    pub(crate) e: &'static [f64],
}

/// Coefficients of RODAS, the L-stable, stiffly accurate Rosenbrock method of order 4(3) of
/// Hairer & Wanner (HNW II, Sec. IV.7, Table 7.2 and the code `RODAS`, method 1), in the
/// transformed variables of that code: with E = I/(hγ) − J, stage i solves
/// E k_i = f(t + α_i h, x + Σ_j a_ij k_j) + d_i h ∂f/∂t + Σ_j (c_ij / h) k_j, the new state is
/// x + k_1·a_51 + … + k_4·a_54 + k_5 + k_6 and k_6 is the error estimate.
pub(crate) mod rodas {
    pub(crate) const GAMMA: f64 = 0.25;
    /// a_5j, which with a_65 = 1 also make the last stage argument and the new state (stiffly
    /// accurate).
    const A5: [f64; 4] = [
        1.221_224_509_226_641,
        6.019_134_481_288_629,
        12.537_083_329_320_87,
        -0.687_886_036_105_895,
    ];
    /// Stage-argument rows a_ij.
    const A: [&[f64]; 6] = [
        &[],
        &[1.544],
        &[0.946_678_528_081_582_6, 0.255_701_169_898_328_4],
        &[
            3.314_825_187_068_521,
            2.896_124_015_972_201,
            0.998_641_913_997_781_7,
        ],
        &A5,
        &[A5[0], A5[1], A5[2], A5[3], 1.0],
    ];
    /// Stage times α_i (the last two stages sit at the step end).
    const ALPHA: [f64; 6] = [0.0, 0.386, 0.21, 0.63, 1.0, 1.0];
    /// Weights d_i of h ∂f/∂t in the stages (d_1 = γ).
    pub(crate) const D: [f64; 6] = [0.25, -0.1043, 0.1035, -0.036_200_000_000_000_23, 0.0, 0.0];
    /// Coupling rows c_ij of the earlier stages.
    pub(crate) const C: [&[f64]; 6] = [
        &[],
        &[-5.6688],
        &[-2.430_093_356_833_875, -0.206_359_915_709_191_5],
        &[
            -0.107_352_905_815_137_5,
            -9.594_562_251_023_355,
            -20.470_286_148_096_16,
        ],
        &[
            7.496_443_313_967_647,
            -10.246_804_314_643_52,
            -33.999_903_528_199_05,
            11.708_908_932_061_6,
        ],
        &[
            8.083_246_795_921_522,
            -7.981_132_988_064_893,
            -31.521_594_328_743_71,
            16.319_305_431_231_36,
            -6.058_818_238_834_054,
        ],
    ];
    /// Weights of the new state: x + Σ a_5j k_j + k_5 + k_6.
    const B: [f64; 6] = [A5[0], A5[1], A5[2], A5[3], 1.0, 1.0];
    /// The error estimate is k_6.
    const E: [f64; 6] = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
    /// The tableau of the shared stage loop.
    pub(crate) const TABLEAU: super::Rosenbrock = super::Rosenbrock {
        a: &A,
        alpha: &ALPHA,
        b: &B,
        e: &E,
    };
    /// Dense output: p(θ) = x (1 − θ) + θ (x_new + (1 − θ) (q2 + θ q3)) with q2 and q3 the
    /// combinations Σ_j d_j k_j of the two rows (order 3).
    pub(crate) const DENSE: [[f64; 5]; 2] = [
        [
            10.126_235_083_445_86,
            -7.487_995_877_610_167,
            -34.800_918_615_557_47,
            -7.992_771_707_568_823,
            1.025_137_723_295_662,
        ],
        [
            -0.676_280_339_280_125_3,
            6.087_714_651_680_015,
            16.430_843_208_924_78,
            24.767_225_114_183_86,
            -6.594_389_125_716_872,
        ],
    ];
    /// Step-control safety factor of RODAS.
    pub(crate) const SAFE: f64 = 0.9;
    /// h_new ≥ h / FAC1 = h / 5.
    pub(crate) const FAC1: f64 = 5.0;
    /// h_new ≤ h / FAC2 = 6 h.
    pub(crate) const FAC2: f64 = 1.0 / 6.0;
}

/// Coefficients of ROS34PW2, the stiffly accurate, L-stable Rosenbrock–W method of order 3(2)
/// of Rang & Angermann, *BIT* 45 (2005) 761–787, in the standard form (HNW II, Sec. IV.7): with
/// W ≈ ∂f/∂x any approximation, stage i solves
/// (I − hγW) k_i = h f(t + c_i h, x + Σ_j a_ij k_j) + hW Σ_j γ_ij k_j, the new state is
/// x + Σ b_i k_i and the embedded 2nd-order one x + Σ b̂_i k_i. As a W-method it needs no ∂f/∂t:
/// time enters as an autonomous state whose Jacobian column may be taken as 0.
pub(crate) mod ros34pw2 {
    /// γ_ii = γ, the diagonal of the stage matrix.
    pub(crate) const GAMMA: f64 = 0.435866521508459;
    const A21: f64 = 0.871733043016918;
    const A31: f64 = 0.8445706001536942;
    const A32: f64 = -0.11299064236484185;
    /// Stage-argument rows a_ij; a_41 = a_42 = 0, a_43 = 1: the last stage is evaluated at
    /// x + k_3, at the step end.
    const A: [&[f64]; 4] = [&[], &[A21], &[A31, A32], &[0.0, 0.0, 1.0]];
    /// Coupling rows γ_ij (i > j) of hW Σ_j γ_ij k_j.
    pub(crate) const G: [&[f64]; 4] = [
        &[],
        &[-0.871733043016918],
        &[-0.9033805701304408, 0.054180672388095326],
        &[0.24212380706095346, -1.2232505839045147, 0.5452602553351021],
    ];
    /// Stage times α_i = Σ_j a_ij.
    const ALPHA: [f64; 4] = [0.0, A21, A31 + A32, 1.0];
    /// 3rd-order weights (= the last row of a + γ: stiffly accurate).
    const B: [f64; 4] = [
        0.24212380706095346,
        -1.2232505839045147,
        1.545260255335102,
        0.435866521508459,
    ];
    /// Embedded 2nd-order weights.
    const B_HAT: [f64; 4] = [
        0.3781090314581937,
        -0.09604229221242318,
        0.5,
        0.2179332607542295,
    ];
    /// Error weights b_i − b̂_i.
    const E: [f64; 4] = [
        B[0] - B_HAT[0],
        B[1] - B_HAT[1],
        B[2] - B_HAT[2],
        B[3] - B_HAT[3],
    ];
    /// The tableau of the shared stage loop.
    pub(crate) const TABLEAU: super::Rosenbrock = super::Rosenbrock {
        a: &A,
        alpha: &ALPHA,
        b: &B,
        e: &E,
    };
    /// Continuous extension of order 3: x(t + θh) = x + Σ_i (P_i1 θ + P_i2 θ² + P_i3 θ³) k_i,
    /// which equals the new state at θ = 1 (row sums are B).
    pub(crate) const DENSE: [[f64; 3]; 4] = [
        [1.0564298455794094, -1.3864882699759573, 0.5721822314575016],
        [2.296429974281067, -8.262611700275677, 4.742931142090097],
        [-1.307599564525376, 7.250979895056055, -4.398120075195578],
        [-1.045260255335102, 2.398120075195581, -0.9169932983520199],
    ];
}

#[cfg(test)]
mod tests {
    use super::{Rosenbrock, rodas, ros34pw2};

    /// Σ terms = target up to the rounding of the 16-digit coefficients, whose error scales with
    /// Σ |terms| (the rows cancel: DENSE row 2 has terms near 8 summing to −1.22).
    fn sums_to(terms: &[f64], target: f64) -> bool {
        let sum: f64 = terms.iter().sum();
        let scale: f64 = terms.iter().map(|v| v.abs()).sum::<f64>().max(target.abs());
        (sum - target).abs() <= 4.0 * f64::EPSILON * scale
    }

    /// Every tableau has one a-row per stage, row i with i entries, and b, e of the stage count.
    #[test]
    fn tableau_shapes() {
        for t in [rodas::TABLEAU, ros34pw2::TABLEAU] {
            let Rosenbrock { a, alpha, b, e } = t;
            assert_eq!(a.len(), alpha.len());
            assert_eq!(b.len(), alpha.len());
            assert_eq!(e.len(), alpha.len());
            for (i, row) in a.iter().enumerate() {
                assert_eq!(row.len(), i, "row {i}");
            }
        }
    }

    /// RODAS is stiffly accurate (HNW II, Sec. IV.7): the last stage argument plus k_6 is the new
    /// state, both last stages sit at the step end, and the error estimate is k_6.
    #[test]
    fn rodas_stiffly_accurate() {
        let t = rodas::TABLEAU;
        let last = t.a[5];
        assert_eq!(&t.b[..5], last);
        assert_eq!(t.b[5], 1.0);
        assert_eq!(&t.alpha[4..], &[1.0, 1.0]);
        assert_eq!(t.e, &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    }

    /// ROS34PW2 (Rang & Angermann 2005): α_i = Σ_j a_ij; stiffly accurate, b_j = a_4j + γ_4j and
    /// b_4 = γ; both solutions consistent (Σ b = Σ b̂ = 1, so Σ e = 0); the continuous
    /// extension's coefficient rows sum to b.
    #[test]
    fn ros34pw2_conditions() {
        let t = ros34pw2::TABLEAU;
        for (i, row) in t.a.iter().enumerate() {
            assert!(sums_to(row, t.alpha[i]), "alpha {i}");
        }
        for j in 0..3 {
            assert!(sums_to(&[t.a[3][j], ros34pw2::G[3][j]], t.b[j]), "b {j}");
        }
        assert_eq!(t.b[3], ros34pw2::GAMMA);
        assert!(sums_to(t.b, 1.0));
        assert!(sums_to(t.e, 0.0));
        for (p, b) in ros34pw2::DENSE.iter().zip(t.b) {
            assert!(sums_to(p, *b));
        }
    }
}
