//! Linear delay systems `z' = A0 z + Σ_k A_k z(t − τ_k)` for `lacs analyze spectrum` and
//! `lacs analyze hopf`: the built-in scalar example of Sec 3.3 and user TOML files, with
//! parameters entering the matrices affinely; the linear DDE as a [`DdeProblem`] to simulate;
//! finite-difference linearisation of a one-delay [`DdeProblem`]; growth rates of simulated
//! responses; and the stable and unstable delay intervals along a line of Hopf cuts.
//!
//! A system file reads
//!
//! ```toml
//! name = "delayed oscillator"          # optional
//! a0 = [[0.0, 1.0], [-1.0, -0.5]]      # n × n
//! [[delayed]]                          # any number of delayed terms
//! tau = 0.3                            # s
//! a = [[0.0, 0.0], [-1.0, 0.0]]
//! [params.k]                           # optional: A0 += k·a0, A_k += k·delayed[k]
//! value = 1.0
//! a0 = [[0.0, 0.0], [-1.0, 0.0]]       # optional (zero)
//! delayed = [[[0.0, 0.0], [0.0, 0.0]]] # optional, one matrix per [[delayed]] term
//! ```

use lacs_dde::{DdeProblem, History};
use lacs_lti::{Cut, DdeLinear, LtiError, Matrix};
use lacs_scenario::ScenarioError;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::ops::Range;
use toml::Spanned;

/// Name of the built-in system: the scalar L1 example of Sec 3.3, (3.26)–(3.27).
pub const SCALAR_L1: &str = "scalar-l1";

/// Why a linear system cannot be loaded or evaluated.
#[derive(Debug, thiserror::Error)]
pub enum SystemError {
    /// The file could not be read.
    #[error("cannot read system file {path}: {source}")]
    Io {
        /// The path given.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is malformed (TOML syntax, shapes, values), with its location.
    #[error("{0}")]
    Invalid(Box<ScenarioError>),
    /// A parameter name the system does not define.
    #[error("system `{system}` has no parameter `{name}` (known: {known})")]
    UnknownParam {
        /// The system's name.
        system: String,
        /// The name asked for.
        name: String,
        /// The parameters it has.
        known: String,
    },
    /// A setting is out of range.
    #[error("{0}")]
    InvalidArgument(String),
    /// The LTI numerics refused the system.
    #[error(transparent)]
    Lti(#[from] LtiError),
}

/// A parameter entering the matrices affinely: `A0 += value·d_a0`, `A_k += value·d_delayed[k]`.
#[derive(Clone, Debug, PartialEq)]
pub struct AffineParam {
    /// Its name (`gamma`, `omega`, …).
    pub name: String,
    /// Its current value.
    pub value: f64,
    /// Coefficient in A0.
    pub d_a0: Matrix,
    /// Coefficient in each delayed matrix, in the order of [`LinearSystem::delayed`].
    pub d_delayed: Vec<Matrix>,
}

/// A linear DDE whose matrices depend affinely on named parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearSystem {
    /// Name shown in outputs.
    pub name: String,
    /// A0 at zero parameter values.
    pub a0: Matrix,
    /// `(τ_k, A_k)` at zero parameter values.
    pub delayed: Vec<(f64, Matrix)>,
    /// The parameters.
    pub params: Vec<AffineParam>,
}

impl LinearSystem {
    /// The scalar L1 example of Sec 3.3 linearised about z_ss = (1, 1, 0.1, 0.9), (3.26)–(3.27),
    /// with parameters `gamma` (Γ = 800) and `omega` (ω = 10 rad/s) and delay τ = 0.4 s: the
    /// matrices of [`lacs_lti::examples::scalar_l1_example`] written as A(Γ, ω) = A_00 + Γ·A_Γ +
    /// ω·A_ω.
    pub fn scalar_l1() -> Self {
        let mut a0 = Matrix::zeros(4, 4);
        a0[(0, 0)] = 1.1;
        a0[(1, 0)] = 0.1;
        a0[(1, 1)] = -1.0;
        a0[(1, 2)] = 1.0;
        a0[(1, 3)] = 1.0;
        let mut a_tau = Matrix::zeros(4, 4);
        a_tau[(0, 0)] = -2.0;
        a_tau[(0, 3)] = 1.0;
        let mut d_gamma = Matrix::zeros(4, 4);
        d_gamma[(2, 0)] = 1.0;
        d_gamma[(2, 1)] = -1.0;
        let mut d_omega = Matrix::zeros(4, 4);
        d_omega[(3, 0)] = -0.1;
        d_omega[(3, 2)] = -1.0;
        d_omega[(3, 3)] = -1.0;
        let param = |name: &str, value: f64, d_a0: Matrix| AffineParam {
            name: name.into(),
            value,
            d_a0,
            d_delayed: vec![Matrix::zeros(4, 4)],
        };
        Self {
            name: SCALAR_L1.into(),
            a0,
            delayed: vec![(0.4, a_tau)],
            params: vec![
                param("gamma", 800.0, d_gamma),
                param("omega", 10.0, d_omega),
            ],
        }
    }

    /// Index of the parameter `name`.
    pub fn param_index(&self, name: &str) -> Result<usize, SystemError> {
        self.params
            .iter()
            .position(|p| p.name == name)
            .ok_or_else(|| SystemError::UnknownParam {
                system: self.name.clone(),
                name: name.into(),
                known: if self.params.is_empty() {
                    "none".into()
                } else {
                    self.params
                        .iter()
                        .map(|p| p.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                },
            })
    }

    /// Sets the parameter `name` to a finite `value`.
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<(), SystemError> {
        let i = self.param_index(name)?;
        if !value.is_finite() {
            return Err(SystemError::InvalidArgument(format!(
                "parameter `{name}` must be finite, got {value}"
            )));
        }
        self.params[i].value = value;
        Ok(())
    }

    /// The single delay of the system (all delayed terms share it), as needed by Hopf
    /// continuation and by `--tau`.
    pub fn single_delay(&self) -> Result<f64, SystemError> {
        let Some(&(tau, _)) = self.delayed.first() else {
            return Err(SystemError::InvalidArgument(format!(
                "system `{}` has no delayed term",
                self.name
            )));
        };
        if self.delayed.iter().any(|(t, _)| *t != tau) {
            return Err(SystemError::InvalidArgument(format!(
                "system `{}` has several distinct delays; one common delay is needed here",
                self.name
            )));
        }
        Ok(tau)
    }

    /// Sets the common delay of every delayed term (s, finite, ≥ 0).
    pub fn set_delay(&mut self, tau: f64) -> Result<(), SystemError> {
        self.single_delay()?;
        if !(tau.is_finite() && tau >= 0.0) {
            return Err(SystemError::InvalidArgument(format!(
                "the delay must be finite and ≥ 0, got {tau}"
            )));
        }
        for (t, _) in &mut self.delayed {
            *t = tau;
        }
        Ok(())
    }

    /// The DDE at the current parameter values.
    pub fn dde(&self) -> Result<DdeLinear, SystemError> {
        let d = self.assemble(None, f64::NAN, None);
        Ok(DdeLinear::new(d.a0, d.delayed)?)
    }

    /// The DDE with parameter `param` (an index from [`Self::param_index`]) set to `p` and every
    /// delay set to `tau`: the function continued by `lacs analyze hopf`.
    pub fn dde_at(&self, param: usize, p: f64, tau: f64) -> DdeLinear {
        self.assemble(Some(param), p, Some(tau))
    }

    fn assemble(&self, param: Option<usize>, p: f64, tau: Option<f64>) -> DdeLinear {
        let mut a0 = self.a0.clone();
        let mut delayed = self.delayed.clone();
        for (i, prm) in self.params.iter().enumerate() {
            let v = if Some(i) == param { p } else { prm.value };
            axpy(&mut a0, v, &prm.d_a0);
            for ((_, a), d) in delayed.iter_mut().zip(&prm.d_delayed) {
                axpy(a, v, d);
            }
        }
        if let Some(tau) = tau {
            for (t, _) in &mut delayed {
                *t = tau.max(0.0);
            }
        }
        DdeLinear { a0, delayed }
    }
}

fn axpy(y: &mut Matrix, a: f64, x: &Matrix) {
    for (yi, xi) in y.as_mut_slice().iter_mut().zip(x.as_slice()) {
        *yi += a * xi;
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSystem {
    name: Option<String>,
    a0: Spanned<Vec<Vec<f64>>>,
    #[serde(default)]
    delayed: Vec<RawDelayed>,
    #[serde(default)]
    params: BTreeMap<String, RawParam>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDelayed {
    tau: Spanned<f64>,
    a: Spanned<Vec<Vec<f64>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawParam {
    value: Spanned<f64>,
    a0: Option<Spanned<Vec<Vec<f64>>>>,
    delayed: Option<Spanned<Vec<Vec<Vec<f64>>>>>,
}

/// Loads `scalar-l1` or a system TOML file (format in the module docs).
pub fn load_system(spec: &str) -> Result<LinearSystem, SystemError> {
    if spec == SCALAR_L1 {
        return Ok(LinearSystem::scalar_l1());
    }
    let text = std::fs::read_to_string(spec).map_err(|source| SystemError::Io {
        path: spec.into(),
        source,
    })?;
    parse_system(spec, &text)
}

/// Parses a system TOML text; `source_name` names it in errors.
pub fn parse_system(source_name: &str, text: &str) -> Result<LinearSystem, SystemError> {
    let err = |span: Option<Range<usize>>, key: &str, msg: String| {
        SystemError::Invalid(Box::new(ScenarioError::at(
            source_name,
            text,
            span,
            key,
            msg,
        )))
    };
    let raw: RawSystem =
        toml::from_str(text).map_err(|e| err(e.span(), "", e.message().trim().to_string()))?;
    let n = raw.a0.get_ref().len();
    let matrix = |m: &Spanned<Vec<Vec<f64>>>, key: &str| -> Result<Matrix, SystemError> {
        let rows = m.get_ref();
        if rows.len() != n || rows.iter().any(|r| r.len() != n) {
            return Err(err(
                Some(m.span()),
                key,
                format!("must be a {n} × {n} matrix (the size of a0)"),
            ));
        }
        if rows.iter().flatten().any(|v| !v.is_finite()) {
            return Err(err(Some(m.span()), key, "entries must be finite".into()));
        }
        Ok(Matrix::from_fn(n, n, |i, j| rows[i][j]))
    };
    if n == 0 {
        return Err(err(Some(raw.a0.span()), "a0", "must not be empty".into()));
    }
    let a0 = matrix(&raw.a0, "a0")?;
    let mut delayed = Vec::with_capacity(raw.delayed.len());
    for (k, d) in raw.delayed.iter().enumerate() {
        let tau = *d.tau.get_ref();
        if !(tau.is_finite() && tau >= 0.0) {
            return Err(err(
                Some(d.tau.span()),
                &format!("delayed[{k}].tau"),
                format!("must be finite and ≥ 0, got {tau}"),
            ));
        }
        delayed.push((tau, matrix(&d.a, &format!("delayed[{k}].a"))?));
    }
    let mut params = Vec::with_capacity(raw.params.len());
    for (name, p) in &raw.params {
        let value = *p.value.get_ref();
        if !value.is_finite() {
            return Err(err(
                Some(p.value.span()),
                &format!("params.{name}.value"),
                format!("must be finite, got {value}"),
            ));
        }
        let d_a0 = match &p.a0 {
            Some(m) => matrix(m, &format!("params.{name}.a0"))?,
            None => Matrix::zeros(n, n),
        };
        let d_delayed = match &p.delayed {
            Some(list) => {
                if list.get_ref().len() != delayed.len() {
                    return Err(err(
                        Some(list.span()),
                        &format!("params.{name}.delayed"),
                        format!(
                            "needs one matrix per [[delayed]] term ({}), got {}",
                            delayed.len(),
                            list.get_ref().len()
                        ),
                    ));
                }
                let mut out = Vec::with_capacity(delayed.len());
                for rows in list.get_ref() {
                    let m = Spanned::new(list.span(), rows.clone());
                    out.push(matrix(&m, &format!("params.{name}.delayed"))?);
                }
                out
            }
            None => vec![Matrix::zeros(n, n); delayed.len()],
        };
        params.push(AffineParam {
            name: name.clone(),
            value,
            d_a0,
            d_delayed,
        });
    }
    Ok(LinearSystem {
        name: raw.name.unwrap_or_else(|| source_name.to_string()),
        a0,
        delayed,
        params,
    })
}

/// The linear DDE `z' = A0 z + Σ_k A_k z(t − τ_k)` as a [`DdeProblem`] with the constant
/// initial history `z0`, to check a characteristic root by simulation.
#[derive(Clone, Debug)]
pub struct LinearDdeProblem {
    sys: DdeLinear,
    z0: Vec<f64>,
    delayed_state: Vec<f64>,
}

impl LinearDdeProblem {
    /// The problem; `z0` must have the system's dimension.
    pub fn new(sys: DdeLinear, z0: Vec<f64>) -> Result<Self, SystemError> {
        if z0.len() != sys.dim() {
            return Err(SystemError::InvalidArgument(format!(
                "initial state has {} entries, the system {}",
                z0.len(),
                sys.dim()
            )));
        }
        let n = sys.dim();
        Ok(Self {
            sys,
            z0,
            delayed_state: vec![0.0; n],
        })
    }
}

impl DdeProblem for LinearDdeProblem {
    fn dim(&self) -> usize {
        self.sys.dim()
    }

    fn delays(&self) -> Vec<f64> {
        self.sys.delayed.iter().map(|(t, _)| *t).collect()
    }

    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.z0);
    }

    fn rhs(&mut self, t: f64, x: &[f64], history: &dyn History, dx: &mut [f64]) {
        let n = self.sys.dim();
        for (i, d) in dx.iter_mut().enumerate() {
            *d = (0..n).map(|j| self.sys.a0[(i, j)] * x[j]).sum();
        }
        for (tau, a) in &self.sys.delayed {
            history.state(t - tau, &mut self.delayed_state);
            for (i, d) in dx.iter_mut().enumerate() {
                *d += (0..n)
                    .map(|j| a[(i, j)] * self.delayed_state[j])
                    .sum::<f64>();
            }
        }
    }
}

/// A history that answers every lookup with one fixed state (the delayed argument of a
/// linearisation).
struct FrozenHistory<'a>(&'a [f64]);

impl History for FrozenHistory<'_> {
    fn state(&self, _t: f64, out: &mut [f64]) {
        let k = out.len().min(self.0.len());
        out[..k].copy_from_slice(&self.0[..k]);
    }

    fn component(&self, _t: f64, i: usize) -> f64 {
        self.0.get(i).copied().unwrap_or(f64::NAN)
    }
}

/// Linearisation of a one-delay problem `z' = h(z(t), z(t − τ))` about `(z, z_delayed)` at
/// time `t` by central differences of step `step`: `(∂h/∂z(t), ∂h/∂z(t − τ))` as the DDE
/// `z' = A z + A_τ z(t − τ)` ((3.26) for the example of Sec 3.3).
pub fn linearise_one_delay(
    problem: &mut dyn DdeProblem,
    t: f64,
    z: &[f64],
    z_delayed: &[f64],
    step: f64,
) -> Result<DdeLinear, SystemError> {
    let n = problem.dim();
    let delays = problem.delays();
    let [tau] = delays[..] else {
        return Err(SystemError::InvalidArgument(format!(
            "linearisation needs exactly one delay, the problem declares {}",
            delays.len()
        )));
    };
    if z.len() != n || z_delayed.len() != n || !(step > 0.0 && step.is_finite()) {
        return Err(SystemError::InvalidArgument(format!(
            "states must have {n} entries and the step be positive"
        )));
    }
    let mut a = Matrix::zeros(n, n);
    let mut a_tau = Matrix::zeros(n, n);
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    let (mut zp, mut zm) = (z.to_vec(), z.to_vec());
    for j in 0..n {
        zp[j] += step;
        zm[j] -= step;
        problem.rhs(t, &zp, &FrozenHistory(z_delayed), &mut fp);
        problem.rhs(t, &zm, &FrozenHistory(z_delayed), &mut fm);
        for i in 0..n {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * step);
        }
        zp[j] = z[j];
        zm[j] = z[j];
    }
    let (mut dp, mut dm) = (z_delayed.to_vec(), z_delayed.to_vec());
    for j in 0..n {
        dp[j] += step;
        dm[j] -= step;
        problem.rhs(t, z, &FrozenHistory(&dp), &mut fp);
        problem.rhs(t, z, &FrozenHistory(&dm), &mut fm);
        for i in 0..n {
            a_tau[(i, j)] = (fp[i] - fm[i]) / (2.0 * step);
        }
        dp[j] = z_delayed[j];
        dm[j] = z_delayed[j];
    }
    Ok(DdeLinear::new(a, vec![(tau, a_tau)])?)
}

/// Largest |y| over the samples with `t` in `[from, to]` (0 when there are none).
pub fn peak_abs(t: &[f64], y: &[f64], from: f64, to: f64) -> f64 {
    t.iter()
        .zip(y)
        .filter(|(ti, _)| **ti >= from && **ti <= to)
        .fold(0.0, |m, (_, v)| m.max(v.abs()))
}

/// Exponential growth rate (1/s) of an oscillation `y(t)` on `[from, to]`: the least-squares
/// slope of ln|y| at the local maxima of |y|. For `y = c e^{σt} cos(Ωt + φ)` those maxima are
/// spaced by π/Ω and all lie the same factor below the envelope, so the slope is σ (the real
/// part of the dominant root) up to the sampling of `t`. `None` with fewer than three maxima.
pub fn peak_growth_rate(t: &[f64], y: &[f64], from: f64, to: f64) -> Option<f64> {
    let (mut n, mut st, mut sl, mut stt, mut stl) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 1..t.len().min(y.len()).saturating_sub(1) {
        let (a, b, c) = (y[k - 1].abs(), y[k].abs(), y[k + 1].abs());
        if t[k] >= from && t[k] <= to && b > a && b >= c && b > 0.0 {
            let l = b.ln();
            n += 1.0;
            st += t[k];
            sl += l;
            stt += t[k] * t[k];
            stl += t[k] * l;
        }
    }
    let den = n * stt - st * st;
    (n >= 3.0 && den > 0.0).then(|| (n * stl - st * sl) / den)
}

/// A delay interval along a line of the parameter plane with its number of characteristic roots
/// in the open right half plane (0: the steady state is linearly stable there).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct DelayInterval {
    /// Start (s).
    pub from_s: f64,
    /// End (s).
    pub to_s: f64,
    /// Roots with positive real part inside the interval.
    pub unstable_roots: i64,
}

impl DelayInterval {
    /// No root in the right half plane.
    pub fn is_stable(&self) -> bool {
        self.unstable_roots == 0
    }
}

/// Splits `[0, tau_max]` at the Hopf `cuts` of one line: starting from `roots_at_zero`
/// right-half-plane roots at τ = 0, each cut with `crossing > 0` adds a conjugate pair and each
/// with `crossing < 0` removes one.
pub fn delay_intervals(cuts: &[Cut], roots_at_zero: i64, tau_max: f64) -> Vec<DelayInterval> {
    let mut out = Vec::with_capacity(cuts.len() + 1);
    let mut from = 0.0;
    let mut count = roots_at_zero;
    for c in cuts.iter().filter(|c| c.tau > 0.0 && c.tau < tau_max) {
        out.push(DelayInterval {
            from_s: from,
            to_s: c.tau,
            unstable_roots: count,
        });
        count += if c.crossing > 0.0 { 2 } else { -2 };
        from = c.tau;
    }
    out.push(DelayInterval {
        from_s: from,
        to_s: tau_max,
        unstable_roots: count,
    });
    out
}

/// Number of characteristic roots with positive real part of the system without delays
/// (τ = 0: eigenvalues of `A0 + Σ A_k`).
pub fn unstable_roots_without_delay(sys: &DdeLinear) -> Result<i64, SystemError> {
    let mut a = sys.a0.clone();
    for (_, ak) in &sys.delayed {
        a = a.add(ak)?;
    }
    Ok(a.eigenvalues()?.iter().filter(|z| z.re > 0.0).count() as i64)
}

/// Number of characteristic roots with positive real part among the `n_roots` rightmost (by
/// collocation with `n_collocation` intervals): the independent check of a delay interval
/// obtained from Hopf cuts.
pub fn unstable_roots(
    sys: &DdeLinear,
    n_roots: usize,
    n_collocation: usize,
) -> Result<i64, SystemError> {
    Ok(lacs_lti::rightmost_roots(sys, n_roots, n_collocation)?
        .iter()
        .filter(|r| r.re > 0.0)
        .count() as i64)
}
