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

/// Coefficients of RODAS, the L-stable, stiffly accurate Rosenbrock method of order 4(3) of
/// Hairer & Wanner (HNW II, Sec. IV.7, Table 7.2 and the code `RODAS`, method 1), in the
/// transformed variables of that code: with E = I/(hγ) − J, stage i solves
/// E k_i = f(t + c_i h, x + Σ_j a_ij k_j) + d_i h ∂f/∂t + Σ_j (c_ij / h) k_j, the new state is
/// x + k_1·a_51 + … + k_4·a_54 + k_5 + k_6 and k_6 is the error estimate.
pub(crate) mod rodas {
    pub(crate) const GAMMA: f64 = 0.25;
    pub(crate) const C2: f64 = 0.386;
    pub(crate) const C3: f64 = 0.21;
    pub(crate) const C4: f64 = 0.63;
    pub(crate) const D1: f64 = 0.25;
    pub(crate) const D2: f64 = -0.1043;
    pub(crate) const D3: f64 = 0.1035;
    pub(crate) const D4: f64 = -0.036_200_000_000_000_23;
    pub(crate) const A21: f64 = 1.544;
    pub(crate) const A31: f64 = 0.946_678_528_081_582_6;
    pub(crate) const A32: f64 = 0.255_701_169_898_328_4;
    pub(crate) const A41: f64 = 3.314_825_187_068_521;
    pub(crate) const A42: f64 = 2.896_124_015_972_201;
    pub(crate) const A43: f64 = 0.998_641_913_997_781_7;
    pub(crate) const A51: f64 = 1.221_224_509_226_641;
    pub(crate) const A52: f64 = 6.019_134_481_288_629;
    pub(crate) const A53: f64 = 12.537_083_329_320_87;
    pub(crate) const A54: f64 = -0.687_886_036_105_895;
    pub(crate) const C21: f64 = -5.6688;
    pub(crate) const C31: f64 = -2.430_093_356_833_875;
    pub(crate) const C32: f64 = -0.206_359_915_709_191_5;
    pub(crate) const C41: f64 = -0.107_352_905_815_137_5;
    pub(crate) const C42: f64 = -9.594_562_251_023_355;
    pub(crate) const C43: f64 = -20.470_286_148_096_16;
    pub(crate) const C51: f64 = 7.496_443_313_967_647;
    pub(crate) const C52: f64 = -10.246_804_314_643_52;
    pub(crate) const C53: f64 = -33.999_903_528_199_05;
    pub(crate) const C54: f64 = 11.708_908_932_061_6;
    pub(crate) const C61: f64 = 8.083_246_795_921_522;
    pub(crate) const C62: f64 = -7.981_132_988_064_893;
    pub(crate) const C63: f64 = -31.521_594_328_743_71;
    pub(crate) const C64: f64 = 16.319_305_431_231_36;
    pub(crate) const C65: f64 = -6.058_818_238_834_054;
    /// Dense output: p(θ) = x (1 − θ) + θ (x_new + (1 − θ) (q2 + θ q3)) with
    /// q2 = Σ D2j k_j and q3 = Σ D3j k_j (order 3).
    pub(crate) const D21: f64 = 10.126_235_083_445_86;
    pub(crate) const D22: f64 = -7.487_995_877_610_167;
    pub(crate) const D23: f64 = -34.800_918_615_557_47;
    pub(crate) const D24: f64 = -7.992_771_707_568_823;
    pub(crate) const D25: f64 = 1.025_137_723_295_662;
    pub(crate) const D31: f64 = -0.676_280_339_280_125_3;
    pub(crate) const D32: f64 = 6.087_714_651_680_015;
    pub(crate) const D33: f64 = 16.430_843_208_924_78;
    pub(crate) const D34: f64 = 24.767_225_114_183_86;
    pub(crate) const D35: f64 = -6.594_389_125_716_872;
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
    pub(crate) const A21: f64 = 0.871733043016918;
    pub(crate) const A31: f64 = 0.8445706001536942;
    pub(crate) const A32: f64 = -0.11299064236484185;
    /// a_41 = a_42 = 0, a_43 = 1: the last stage is evaluated at x + k_3, at the step end.
    pub(crate) const A43: f64 = 1.0;
    pub(crate) const G21: f64 = -0.871733043016918;
    pub(crate) const G31: f64 = -0.9033805701304408;
    pub(crate) const G32: f64 = 0.054180672388095326;
    pub(crate) const G41: f64 = 0.24212380706095346;
    pub(crate) const G42: f64 = -1.2232505839045147;
    pub(crate) const G43: f64 = 0.5452602553351021;
    /// Stage times c_i = Σ_j a_ij.
    pub(crate) const C2: f64 = A21;
    pub(crate) const C3: f64 = A31 + A32;
    /// 3rd-order weights (= the last row of a + γ: stiffly accurate).
    pub(crate) const B: [f64; 4] = [
        0.24212380706095346,
        -1.2232505839045147,
        1.545260255335102,
        0.435866521508459,
    ];
    /// Embedded 2nd-order weights.
    pub(crate) const B_HAT: [f64; 4] = [
        0.3781090314581937,
        -0.09604229221242318,
        0.5,
        0.2179332607542295,
    ];
    /// Continuous extension of order 3: x(t + θh) = x + Σ_i (P_i1 θ + P_i2 θ² + P_i3 θ³) k_i,
    /// which equals the new state at θ = 1 (row sums are B).
    pub(crate) const DENSE: [[f64; 3]; 4] = [
        [1.0564298455794094, -1.3864882699759573, 0.5721822314575016],
        [2.296429974281067, -8.262611700275677, 4.742931142090097],
        [-1.307599564525376, 7.250979895056055, -4.398120075195578],
        [-1.045260255335102, 2.398120075195581, -0.9169932983520199],
    ];
}
