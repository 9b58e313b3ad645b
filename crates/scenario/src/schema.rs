//! The scenario file as written: every key optional where a default exists, unknown keys
//! rejected, every value carrying its source span for error messages. `docs/scenario.md`
//! documents each key, its unit and its default.

use serde::Deserialize;
use toml::Spanned;

/// A matrix given in full (`[[a, b], [c, d]]`), as its diagonal (`[a, b]`), or as a scalar
/// multiple of the identity (`a`); read by hand (`crate::shape`).
#[derive(Debug, Clone)]
pub enum RawMatrix {
    /// Rows.
    Full(Vec<Vec<f64>>),
    /// The diagonal.
    Diagonal(Vec<f64>),
    /// a·I.
    Scalar(f64),
}

/// A vector given in full (`[a, b, c]`) or as one value for every entry (`a`); read by hand
/// (`crate::shape`).
#[derive(Debug, Clone)]
pub enum RawVector {
    /// One value per entry.
    Full(Vec<f64>),
    /// The same value everywhere.
    Scalar(f64),
}

/// The whole file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawScenario {
    /// Scenario name.
    pub name: Option<Spanned<String>>,
    /// One-line description.
    pub description: Option<Spanned<String>>,
    /// `[plant]`.
    pub plant: Spanned<RawPlant>,
    /// `[controller]`.
    #[serde(default)]
    pub controller: Option<Spanned<RawController>>,
    /// `[delay]`.
    #[serde(default)]
    pub delay: Option<Spanned<RawDelay>>,
    /// `[reference]`.
    pub reference: Spanned<RawReference>,
    /// `[noise]`.
    #[serde(default)]
    pub noise: Option<Spanned<RawNoise>>,
    /// `[simulation]`.
    #[serde(default)]
    pub simulation: Option<Spanned<RawSimulation>>,
}

/// `[plant]`: the keys every model shares. The keys a model owns (its parameter tables) are
/// read by its catalog entry ([`crate::catalog`]).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPlant {
    /// Model name, one of [`crate::catalog::CATALOG`].
    pub model: Spanned<String>,
    /// Initial plant state (the whole state vector).
    pub initial_state: Option<Spanned<Vec<f64>>>,
    /// Initial actuated coordinates, one per channel (robots; the rest starts at rest).
    pub initial_q: Option<Spanned<Vec<f64>>>,
    /// Robots: `torque` (u is the joint torque) or `inertia-weighted` (u_T = M(q)(A_m r + u), (3.3)).
    pub input_form: Option<Spanned<String>>,
}

/// `[controller]` (network files take the adaptive tuning common to both kinds: `gamma`,
/// `a_m`, `bandwidth_rad_s`, `lambda`, `theta_b`, `sigma_b`, `eps`).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawController {
    /// A controller of [`crate::controllers::CONTROLLERS`]: `adaptive` (default), `pd` or
    /// `computed-torque`; the others read their own table `[controller.<kind>]`.
    pub kind: Option<Spanned<String>>,
    /// `filtered` or `model-reference`.
    pub variant: Option<Spanned<String>>,
    /// Γ.
    pub gamma: Option<Spanned<f64>>,
    /// A_m.
    pub a_m: Option<Spanned<RawMatrix>>,
    /// A_sp (default −0.1 √Γ I).
    pub a_sp: Option<Spanned<RawMatrix>>,
    /// θ_b.
    pub theta_b: Option<Spanned<f64>>,
    /// σ_b.
    pub sigma_b: Option<Spanned<f64>>,
    /// Projection tolerance ε (ν in Chapter 4).
    pub eps: Option<Spanned<f64>>,
    /// First-order filter bandwidth k (rad/s).
    pub bandwidth_rad_s: Option<Spanned<f64>>,
    /// A general filter C(s) = num/den, overriding `bandwidth`.
    pub filter: Option<Spanned<RawFilter>>,
    /// λ (or Λ per channel) of the sliding variable (Lagrangian plants).
    pub lambda: Option<Spanned<RawVector>>,
    /// Whether to use the K_d y_d term (4.69).
    pub reference_gain: Option<Spanned<bool>>,
    /// θ̂(0).
    pub theta0: Option<Spanned<Vec<f64>>>,
    /// σ̂(0).
    pub sigma0: Option<Spanned<Vec<f64>>>,
}

/// `[controller.filter]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFilter {
    /// Numerator coefficients, highest power first.
    pub num: Spanned<Vec<f64>>,
    /// Denominator coefficients, highest power first.
    pub den: Spanned<Vec<f64>>,
}

/// `[delay]`: the input and predictor delays of one robot, or the communication delay of a
/// network (each file kind refuses the other's keys).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDelay {
    /// Input delay ε (s).
    pub input_s: Option<Spanned<f64>>,
    /// Predictor delay (s).
    pub predictor_s: Option<Spanned<f64>>,
    /// Networks: the common communication delay T of every edge without its own (s).
    pub communication_s: Option<Spanned<f64>>,
    /// Networks: amplitude a of T(t) = T + a sin(ωt) (s).
    pub amplitude_s: Option<Spanned<f64>>,
    /// Networks: ω of T(t) (rad/s).
    pub freq_rad_s: Option<Spanned<f64>>,
    /// Networks: what a link delivers before t = 0, `initial` or `zero`.
    pub pre_history: Option<Spanned<String>>,
}

/// `[reference]`: either `values` (constant) or `channels` (network files: one `constant`,
/// `sine` or `cosine` channel per joint, no `alpha`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawReference {
    /// A constant desired output.
    pub values: Option<Spanned<Vec<f64>>>,
    /// One signal per channel.
    pub channels: Option<Spanned<Vec<Spanned<RawSignal>>>>,
    /// Scale factor applied to every channel (the step size α of Fig 2.4).
    pub alpha: Option<Spanned<f64>>,
}

/// One channel of `[reference]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSignal {
    /// `constant`, `sine`, `cosine`, `growing-sine`, `ramp`, `sum`.
    pub kind: Spanned<String>,
    /// The summed signals of a `sum`.
    pub terms: Option<Vec<Spanned<RawSignal>>>,
    /// Constant value.
    pub value: Option<Spanned<f64>>,
    /// Amplitude.
    pub amplitude: Option<Spanned<f64>>,
    /// Angular frequency (rad/s).
    pub freq_rad_s: Option<Spanned<f64>>,
    /// Phase (rad).
    pub phase_rad: Option<Spanned<f64>>,
    /// Offset.
    pub offset: Option<Spanned<f64>>,
    /// Growth rate (1/s).
    pub rate_1_s: Option<Spanned<f64>>,
    /// Slope (unit/s).
    pub slope: Option<Spanned<f64>>,
}

/// `[noise]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawNoise {
    /// Half-width of the uniform noise.
    pub amplitude: Option<Spanned<f64>>,
    /// Hold interval (s).
    pub hold_s: Option<Spanned<f64>>,
    /// Seed.
    pub seed: Option<Spanned<i64>>,
}

/// `[simulation]` (network files take all but `h_max_s` and `fixed_step_s`).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSimulation {
    /// Horizon (s).
    pub horizon_s: Option<Spanned<f64>>,
    /// Output interval (s).
    pub dt_out_s: Option<Spanned<f64>>,
    /// Relative tolerance.
    pub rtol: Option<Spanned<f64>>,
    /// Absolute tolerance.
    pub atol: Option<Spanned<f64>>,
    /// Largest step (s).
    pub h_max_s: Option<Spanned<f64>>,
    /// Divergence bound on the monitored norm.
    pub divergence_bound: Option<Spanned<f64>>,
    /// Fixed RK4 step (s) instead of adaptive Dormand–Prince.
    pub fixed_step_s: Option<Spanned<f64>>,
    /// Adaptive solver: `auto`, `dormand-prince`, `rosenbrock-w` or `rodas4`.
    pub solver: Option<Spanned<String>>,
    /// Step budget.
    pub max_steps: Option<Spanned<i64>>,
}
