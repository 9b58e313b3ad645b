//! Parameter sweeps: a grid of scenario overrides, one row of metrics per grid point, computed in
//! parallel, durable across interruptions and shardable over a batch scheduler's array job. The
//! studies it serves are the delay-margin maps of Sec 2.5.5 / Fig 2.7 (critical delay against the
//! filter bandwidth k and the adaptive gain Γ) and the Sec 3.1 runs.
//!
//! # Grid
//! A [`Param`] is a scenario key path and its values, written `name=a..b:log:n`,
//! `name=a..b:lin:n` or `name=v1,v2,…` (see [`Param::parse`]). The grid is the cartesian product
//! of the parameters with the **first parameter varying slowest** (row-major order): with value
//! counts n₀, n₁, …, the point with value indices (k₀, k₁, …) has index
//! `k₀·(n₁·n₂·…) + k₁·(n₂·…) + …`. Each point is the scenario text with the base overrides and then
//! the point's `key=value` overrides applied, re-parsed and re-validated, so any key can be swept
//! and a bad value is reported with its key.
//!
//! # Continuation
//! With [`MetricSpec::with_continuation`] a critical-delay sweep runs along **chains**: the points
//! that differ only in the last (fastest-varying) parameter, in its order. The first point of a
//! chain scans as [`critical_delay`] does; each later point continues from the previous point's
//! critical delay ([`critical_delay_near`]), which costs a few simulations instead of a scan. A
//! chain is computed by one thread, chains in parallel, and a shard holds whole chains
//! ([`SweepSpec::in_shard`]), so results stay independent of threads, shards and interruptions.
//!
//! # Sweep directory
//! - `sweep.json`: the header — format version, the [`SweepSpec`] (hash of the scenario text, base
//!   overrides, parameters, metric options), its hash, and the [`Shard`].
//! - `points.jsonl`: one JSON line `{"index":i,"cells":[…]}` per finished point, appended and
//!   flushed as soon as the point finishes (completion order). With `resume` these lines are read
//!   back and only the missing points are computed; a torn last line (a crash mid-write) is dropped
//!   and its point recomputed.
//! - `results.csv`, `results.json`: every point of the shard in index order, written atomically
//!   (temporary file + rename) once all of them are finished, `results.json` first: a
//!   `results.csv` in place means a finished sweep. They hold no wall-clock or
//!   thread-dependent value, so they are byte-identical whatever the thread count, however often
//!   the sweep was interrupted, and — through [`merge`] — however it was sharded.
//!
//! Hand-written here rather than taken from crates: the spec hash is 64-bit FNV-1a (an identity
//! check against accidental mismatch, not a security property — and the full spec is compared as
//! well), and CSV output is a few cells per row with one quoting rule.

use crate::critical_delay::{
    CriticalDelayError, CriticalDelayOptions, critical_delay, critical_delay_near,
};
use crate::run::run;
use lacs_scenario::{Scenario, ScenarioError};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Version of the sweep directory layout written to `sweep.json`.
pub const FORMAT_VERSION: u32 = 1;

/// Header file of a sweep directory.
pub const HEADER_FILE: &str = "sweep.json";
/// Append-only log of finished points.
pub const POINTS_FILE: &str = "points.jsonl";
/// Final results, CSV.
pub const RESULTS_CSV: &str = "results.csv";
/// Final results, JSON.
pub const RESULTS_JSON: &str = "results.json";

/// Short parameter names and the scenario keys they stand for.
pub const ALIASES: &[(&str, &str)] = &[
    ("gamma", "controller.gamma"),
    ("bandwidth", "controller.bandwidth_rad_s"),
    ("input-delay", "delay.input_s"),
    ("predictor-delay", "delay.predictor_s"),
];

/// Errors of a sweep.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A malformed `--param` specification.
    #[error("parameter `{spec}`: {reason}")]
    ParamSpec {
        /// The specification as given.
        spec: String,
        /// What is wrong.
        reason: String,
    },
    /// A malformed shard specification.
    #[error("shard `{spec}`: {reason}")]
    ShardSpec {
        /// The specification as given.
        spec: String,
        /// What is wrong.
        reason: String,
    },
    /// Inconsistent sweep definition (no parameter, a key swept twice, bad metric options, …).
    #[error("{0}")]
    Definition(String),
    /// The base scenario (without the point's overrides) is invalid.
    #[error("{0}")]
    Scenario(#[source] Box<ScenarioError>),
    /// A grid point's scenario is invalid.
    #[error("sweep point {index} ({overrides}): {source}")]
    Point {
        /// Point index.
        index: usize,
        /// The point's overrides, `key=value` separated by spaces.
        overrides: String,
        /// The validation error, naming the key.
        #[source]
        source: Box<ScenarioError>,
    },
    /// A grid point could not be evaluated.
    #[error("sweep point {index} ({overrides}): {message}")]
    Evaluation {
        /// Point index.
        index: usize,
        /// The point's overrides.
        overrides: String,
        /// What failed.
        message: String,
    },
    /// The directory already holds a sweep and `resume` was not asked for.
    #[error("{0} already holds a sweep: resume it, or use another directory")]
    Exists(PathBuf),
    /// The stored sweep differs from the requested one.
    #[error("{dir}: the stored sweep differs from this one ({what}); use another directory")]
    SpecMismatch {
        /// Directory of the stored sweep.
        dir: PathBuf,
        /// Which parts differ.
        what: String,
    },
    /// A sweep directory's files are unreadable or inconsistent.
    #[error("{path}: {message}")]
    Corrupt {
        /// The offending file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// Merging found points missing or duplicated.
    #[error("merge: {0}")]
    Merge(String),
    /// A file-system error.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The error.
        #[source]
        source: std::io::Error,
    },
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> SweepError + '_ {
    move |source| SweepError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn param_err(spec: &str, reason: impl Into<String>) -> SweepError {
    SweepError::ParamSpec {
        spec: spec.to_string(),
        reason: reason.into(),
    }
}

/// Spacing of a range parameter `a..b:SPACING:n`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spacing {
    /// aᵢ = a + (b − a)·i/(n − 1).
    Lin,
    /// aᵢ = 10^(log₁₀a + (log₁₀b − log₁₀a)·i/(n − 1)); a, b > 0.
    Log,
}

/// `n` values from `a` to `b` (both included exactly), n ≥ 2.
pub fn range_values(a: f64, b: f64, spacing: Spacing, n: usize) -> Vec<f64> {
    let last = n.saturating_sub(1).max(1) as f64;
    (0..n)
        .map(|i| match i {
            0 => a,
            i if i + 1 == n => b,
            i => {
                let s = i as f64 / last;
                match spacing {
                    Spacing::Lin => a + (b - a) * s,
                    Spacing::Log => {
                        let (la, lb) = (a.log10(), b.log10());
                        10f64.powf(la + (lb - la) * s)
                    }
                }
            }
        })
        .collect()
}

/// The scenario key a parameter name stands for: an alias of [`ALIASES`], or the name itself.
pub fn resolve_key(name: &str) -> &str {
    ALIASES
        .iter()
        .find(|(alias, _)| *alias == name)
        .map_or(name, |(_, key)| key)
}

/// The most points one range `a..b:lin:n` may have: its values are held as text, and each
/// point is one or more simulations, so a larger range cannot finish anyway.
pub const MAX_RANGE_POINTS: usize = 10_000_000;

/// One swept scenario key and its values, as the TOML value texts that are applied.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Param {
    /// Dotted scenario key, e.g. `controller.gamma` (aliases already resolved).
    pub key: String,
    /// Values in sweep order, as TOML value text (range values are printed with Rust's shortest
    /// round-trip formatting, e.g. `1000.0`, `1e-5`).
    pub values: Vec<String>,
}

impl Param {
    /// Parses `name=a..b:log:n`, `name=a..b:lin:n` or `name=v1,v2,…`.
    ///
    /// `name` is a scenario key path or an alias (`gamma`, `bandwidth`, `input-delay`,
    /// `predictor-delay`). Ranges need finite numbers, a ≠ b, n ≥ 2, and a, b > 0 for `log`. List
    /// values are applied as written (numbers, `true`/`false`, or bare words such as
    /// `model-reference`), so they cannot themselves contain commas.
    pub fn parse(spec: &str) -> Result<Self, SweepError> {
        let (name, rhs) = spec.split_once('=').ok_or_else(|| {
            param_err(
                spec,
                "expected name=a..b:log:n, name=a..b:lin:n or name=v1,v2,…",
            )
        })?;
        let name = name.trim();
        if name.is_empty() || name.split('.').any(|k| k.trim().is_empty()) {
            return Err(param_err(
                spec,
                format!("malformed parameter name `{name}`"),
            ));
        }
        let key = resolve_key(name).to_string();
        let rhs = rhs.trim();
        let values = if let Some((a, rest)) = rhs.split_once("..") {
            let parts: Vec<&str> = rest.split(':').collect();
            let [b, spacing, n] = parts[..] else {
                return Err(param_err(
                    spec,
                    "a range is a..b:log:n or a..b:lin:n (e.g. 1e2..1e8:log:13)",
                ));
            };
            let num = |s: &str| -> Result<f64, SweepError> {
                let s = s.trim();
                s.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| param_err(spec, format!("`{s}` is not a finite number")))
            };
            let (a, b) = (num(a)?, num(b)?);
            let spacing = match spacing.trim() {
                "lin" => Spacing::Lin,
                "log" => Spacing::Log,
                other => {
                    return Err(param_err(
                        spec,
                        format!("spacing must be `lin` or `log`, got `{other}`"),
                    ));
                }
            };
            let n: usize = n
                .trim()
                .parse()
                .map_err(|_| param_err(spec, format!("`{}` is not a point count", n.trim())))?;
            if n < 2 {
                return Err(param_err(
                    spec,
                    "a range needs at least 2 points (a single value is name=v)",
                ));
            }
            if n > MAX_RANGE_POINTS {
                return Err(param_err(
                    spec,
                    format!(
                        "{n} points: a range takes at most {MAX_RANGE_POINTS} (each point is at least one simulation)"
                    ),
                ));
            }
            if a == b {
                return Err(param_err(spec, "the range is empty (a = b)"));
            }
            if spacing == Spacing::Log && !(a > 0.0 && b > 0.0) {
                return Err(param_err(spec, "a log range needs a > 0 and b > 0"));
            }
            range_values(a, b, spacing, n)
                .into_iter()
                .map(|x| format!("{x:?}"))
                .collect()
        } else {
            let values: Vec<String> = rhs.split(',').map(|v| v.trim().to_string()).collect();
            if let Some(k) = values.iter().position(|v| v.is_empty()) {
                return Err(param_err(spec, format!("value {} is empty", k + 1)));
            }
            values
        };
        Ok(Self { key, values })
    }
}

impl Param {
    /// The number of values `spec` gives, read without building them: the `n` of a range, the
    /// entries of a list. `None` when that part is malformed ([`Param::parse`] then says why).
    /// Lets a caller check the size of a grid before its values are held.
    pub fn count_values(spec: &str) -> Option<usize> {
        let (_, rhs) = spec.split_once('=')?;
        let rhs = rhs.trim();
        match rhs.split_once("..") {
            Some((_, rest)) => rest.rsplit(':').next()?.trim().parse().ok(),
            None => Some(rhs.split(',').count()),
        }
    }
}

impl std::str::FromStr for Param {
    type Err = SweepError;

    /// As [`Param::parse`].
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::parse(s)
    }
}

/// A metric computed at every grid point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Metric {
    /// The critical input delay by simulation (Sec 2.5.5): columns `critical_delay_s`,
    /// `first_unstable_s`, `largest_bounded_delay_s` (the text's reading, above the first loss
    /// when a bounded pocket lies there), `non_monotone`, `simulations`, `rhs_evaluations` (the
    /// search's cost), `budget_exhausted` (runs that ran out of step budget and counted as
    /// unstable).
    CriticalDelay,
    /// RMSD% (Sec 2.5.2), the largest over the outputs that have one: `rmsd_pct`.
    Rmsd,
    /// Overshoot % (Sec 2.5.2), the largest over the outputs that have one: `max_overshoot_pct`.
    MaxOvershoot,
    /// 2 % settling time (Sec 2.5.2), the largest over the outputs: `max_settling_time_s`, empty
    /// when some output never settles or the reference is not constant.
    MaxSettling,
    /// max over outputs of |y_d − y| at the last sample: `max_abs_final_error`.
    FinalError,
    /// max over inputs and time of |u|: `max_abs_u`.
    MaxU,
    /// Divergence time of the run, empty if it did not diverge: `diverged_at_s`.
    DivergedAt,
}

impl Metric {
    /// Every metric, with its command-line name.
    pub const ALL: &[(Metric, &'static str)] = &[
        (Metric::CriticalDelay, "critical-delay"),
        (Metric::Rmsd, "rmsd"),
        (Metric::MaxOvershoot, "max-overshoot"),
        (Metric::MaxSettling, "max-settling"),
        (Metric::FinalError, "final-error"),
        (Metric::MaxU, "max-u"),
        (Metric::DivergedAt, "diverged-at"),
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(m, _)| *m == self)
            .map_or("", |(_, n)| n)
    }

    /// Whether the metric comes from one run of the scenario ([`run`]).
    pub fn is_run_metric(self) -> bool {
        self != Metric::CriticalDelay
    }

    fn columns(self) -> &'static [&'static str] {
        match self {
            Metric::CriticalDelay => &[
                "critical_delay_s",
                "first_unstable_s",
                "largest_bounded_delay_s",
                "non_monotone",
                "simulations",
                "rhs_evaluations",
                "budget_exhausted",
            ],
            Metric::Rmsd => &["rmsd_pct"],
            Metric::MaxOvershoot => &["max_overshoot_pct"],
            Metric::MaxSettling => &["max_settling_time_s"],
            Metric::FinalError => &["max_abs_final_error"],
            Metric::MaxU => &["max_abs_u"],
            Metric::DivergedAt => &["diverged_at_s"],
        }
    }
}

impl std::str::FromStr for Metric {
    type Err = SweepError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .iter()
            .find(|(_, n)| *n == s)
            .map(|(m, _)| *m)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(|(_, n)| *n).collect();
                SweepError::Definition(format!(
                    "unknown metric `{s}` (metrics: {})",
                    names.join(", ")
                ))
            })
    }
}

/// Serde form of [`CriticalDelayOptions`] inside a [`MetricSpec`].
#[derive(Serialize, Deserialize)]
struct CriticalDelayRepr {
    d_max: f64,
    scan_intervals: usize,
    tol: f64,
    bound: f64,
    horizon: f64,
    max_steps: usize,
}

mod opt_critical_delay {
    use super::{CriticalDelayOptions, CriticalDelayRepr};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(
        v: &Option<CriticalDelayOptions>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        v.as_ref()
            .map(|o| CriticalDelayRepr {
                d_max: o.d_max,
                scan_intervals: o.scan_intervals,
                tol: o.tol,
                bound: o.bound,
                horizon: o.horizon,
                max_steps: o.max_steps,
            })
            .serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Option<CriticalDelayOptions>, D::Error> {
        Ok(
            Option::<CriticalDelayRepr>::deserialize(d)?.map(|r| CriticalDelayOptions {
                d_max: r.d_max,
                scan_intervals: r.scan_intervals,
                tol: r.tol,
                bound: r.bound,
                horizon: r.horizon,
                max_steps: r.max_steps,
            }),
        )
    }
}

/// What is computed at each point, with only the options that matter for it (so that two sweeps
/// computing the same thing have equal specs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricSpec {
    /// The metrics, in canonical ([`Metric`] declaration) order, without repeats.
    pub metrics: Vec<Metric>,
    /// Options of the critical-delay search; present exactly when it is among the metrics.
    #[serde(with = "opt_critical_delay")]
    pub critical_delay: Option<CriticalDelayOptions>,
    /// Horizon (s) of the run behind the run metrics; `None` keeps the scenario's. Present only
    /// when a run metric is asked for.
    pub run_horizon_s: Option<f64>,
    /// Continue each critical-delay search from the previous point of its chain (see the module
    /// documentation); absent from the stored spec when off, so older sweep directories resume.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub continuation: bool,
}

impl MetricSpec {
    /// The metric spec for `metrics` (order and repeats ignored); `critical_delay` is kept only
    /// when [`Metric::CriticalDelay`] is asked for, `run_horizon_s` only with a run metric.
    pub fn new(
        metrics: &[Metric],
        critical_delay: CriticalDelayOptions,
        run_horizon_s: Option<f64>,
    ) -> Result<Self, SweepError> {
        let mut metrics = metrics.to_vec();
        metrics.sort();
        metrics.dedup();
        if metrics.is_empty() {
            return Err(SweepError::Definition("no metric asked for".into()));
        }
        let wants_cd = metrics.contains(&Metric::CriticalDelay);
        let wants_run = metrics.iter().any(|m| m.is_run_metric());
        if wants_cd {
            critical_delay
                .check()
                .map_err(|e| SweepError::Definition(format!("critical delay: {e}")))?;
        }
        let run_horizon_s = if wants_run { run_horizon_s } else { None };
        if let Some(h) = run_horizon_s
            && !(h > 0.0 && h.is_finite())
        {
            return Err(SweepError::Definition(format!(
                "the horizon must be positive, got {h}"
            )));
        }
        Ok(Self {
            metrics,
            critical_delay: wants_cd.then_some(critical_delay),
            run_horizon_s,
            continuation: false,
        })
    }

    /// The spec with continuation along the last parameter switched on or off.
    ///
    /// # Errors
    /// Continuation asked for without the critical-delay metric.
    pub fn with_continuation(mut self, on: bool) -> Result<Self, SweepError> {
        if on && self.critical_delay.is_none() {
            return Err(SweepError::Definition(
                "continuation applies to the critical-delay metric, which is not asked for".into(),
            ));
        }
        self.continuation = on;
        Ok(self)
    }
}

/// Everything that defines a sweep's results; two runs with equal specs produce equal results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSpec {
    /// The scenario's `name` (with the base overrides applied).
    pub scenario_name: String,
    /// FNV-1a 64 hash (hex) of the scenario's source text.
    pub scenario_text_hash: String,
    /// Overrides applied to every point before the point's own (`key.path=value`).
    pub base_overrides: Vec<String>,
    /// The swept parameters, first varying slowest.
    pub params: Vec<Param>,
    /// What is computed.
    pub metric: MetricSpec,
}

impl SweepSpec {
    /// Number of grid points (the product of the value counts).
    ///
    /// Saturates at `usize::MAX` instead of wrapping.
    pub fn point_count(&self) -> usize {
        self.params
            .iter()
            .try_fold(1usize, |n, p| n.checked_mul(p.values.len()))
            .unwrap_or(usize::MAX)
    }

    /// Value index of each parameter at grid point `index` (first parameter slowest).
    pub fn point_indices(&self, index: usize) -> Vec<usize> {
        let mut rest = index;
        let mut ks = vec![0; self.params.len()];
        for (k, p) in ks.iter_mut().zip(&self.params).rev() {
            let n = p.values.len().max(1);
            *k = rest % n;
            rest /= n;
        }
        ks
    }

    /// The chain of grid point `index`: with continuation, the points that differ only in the
    /// last parameter share one (`index / n_last`); without it every point is its own.
    pub fn chain_of(&self, index: usize) -> usize {
        match self.params.last() {
            Some(p) if self.metric.continuation => index / p.values.len().max(1),
            _ => index,
        }
    }

    /// Whether grid point `index` belongs to `shard`: its chain's index modulo the shard count
    /// ([`SweepSpec::chain_of`]; the point's own index without continuation).
    pub fn in_shard(&self, shard: Shard, index: usize) -> bool {
        shard.contains(self.chain_of(index))
    }

    /// The `key=value` overrides of grid point `index` (without the base overrides).
    pub fn point_overrides(&self, index: usize) -> Vec<String> {
        self.point_indices(index)
            .iter()
            .zip(&self.params)
            .map(|(&k, p)| format!("{}={}", p.key, p.values[k]))
            .collect()
    }

    /// Result columns: `index`, one per parameter key, then the metric columns (a `status`
    /// column of the run precedes the run metrics).
    pub fn columns(&self) -> Vec<String> {
        let mut cols = vec!["index".to_string()];
        cols.extend(self.params.iter().map(|p| p.key.clone()));
        cols.extend(self.metric_columns().iter().map(|c| c.to_string()));
        cols
    }

    fn metric_columns(&self) -> Vec<&'static str> {
        let mut cols = Vec::new();
        let mut status = false;
        for m in &self.metric.metrics {
            if m.is_run_metric() && !status {
                cols.push("status");
                status = true;
            }
            cols.extend_from_slice(m.columns());
        }
        cols
    }

    /// FNV-1a 64 hash (hex) of the spec's canonical JSON.
    pub fn hash(&self) -> String {
        fnv1a64_hex(serde_json::to_string(self).unwrap_or_default().as_bytes())
    }

    fn differences(&self, other: &SweepSpec) -> String {
        let mut what = Vec::new();
        if self.scenario_text_hash != other.scenario_text_hash {
            what.push("scenario text");
        }
        if self.scenario_name != other.scenario_name {
            what.push("scenario name");
        }
        if self.base_overrides != other.base_overrides {
            what.push("base overrides");
        }
        if self.params != other.params {
            what.push("parameters");
        }
        if self.metric != other.metric {
            what.push("metrics or their options");
        }
        what.join(", ")
    }
}

/// 64-bit FNV-1a of `bytes`, as 16 hex digits.
pub fn fnv1a64_hex(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Which part of the grid a run computes: the points with `index % count == index_in`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, 0-based.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Default for Shard {
    fn default() -> Self {
        Self { index: 0, count: 1 }
    }
}

impl Shard {
    /// Whether grid point `i` belongs to this shard.
    pub fn contains(&self, i: usize) -> bool {
        i % self.count == self.index
    }
}

impl std::str::FromStr for Shard {
    type Err = SweepError;

    /// Parses `i/n` with 0 ≤ i < n.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = |reason: &str| SweepError::ShardSpec {
            spec: s.to_string(),
            reason: reason.to_string(),
        };
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| bad("expected i/n, e.g. 0/3"))?;
        let i: usize = i.trim().parse().map_err(|_| bad("i is not a number"))?;
        let n: usize = n.trim().parse().map_err(|_| bad("n is not a number"))?;
        if n == 0 {
            return Err(bad("n must be at least 1"));
        }
        if i >= n {
            return Err(bad("i must be below n (shards are numbered from 0)"));
        }
        Ok(Self { index: i, count: n })
    }
}

/// One cell of a results row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Cell {
    /// No value (a metric that does not apply, or a non-finite number).
    Null,
    /// A flag.
    Bool(bool),
    /// A count.
    Int(u64),
    /// A number (always finite).
    Num(f64),
    /// A word (e.g. the run status).
    Text(String),
}

impl Cell {
    /// A number cell; non-finite values become [`Cell::Null`] so that every cell survives the
    /// JSON round trip of `points.jsonl` unchanged.
    pub fn num(x: f64) -> Self {
        if x.is_finite() {
            Cell::Num(x)
        } else {
            Cell::Null
        }
    }

    fn opt(x: Option<f64>) -> Self {
        x.map_or(Cell::Null, Cell::num)
    }

    /// A parameter value as a cell: a number, a flag, or the text.
    fn of_value(text: &str) -> Self {
        match text {
            "true" => Cell::Bool(true),
            "false" => Cell::Bool(false),
            _ => match text.parse::<f64>() {
                Ok(x) if x.is_finite() => Cell::Num(x),
                _ => Cell::Text(text.to_string()),
            },
        }
    }

    fn write_csv(&self, out: &mut String) {
        match self {
            Cell::Null => {}
            Cell::Bool(b) => {
                let _ = write!(out, "{b}");
            }
            Cell::Int(i) => {
                let _ = write!(out, "{i}");
            }
            Cell::Num(x) => {
                let _ = write!(out, "{x:?}");
            }
            Cell::Text(s) => csv_field(out, s),
        }
    }
}

fn csv_field(out: &mut String, s: &str) {
    if s.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&s.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(s);
    }
}

fn max_of(values: impl Iterator<Item = f64>) -> Option<f64> {
    values.fold(None, |acc: Option<f64>, x| {
        Some(acc.map_or(x, |a| a.max(x)))
    })
}

/// Controls of one [`Sweep::run`] call.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions<'a> {
    /// The part of the grid to compute.
    pub shard: Shard,
    /// Continue the sweep stored in the directory (refused if its spec or shard differ); without
    /// it the directory must not hold a sweep yet.
    pub resume: bool,
    /// Stop after computing this many points (an interruption on purpose, e.g. a time budget).
    pub max_points: Option<usize>,
    /// Set to stop starting new points; finished points are kept.
    pub cancel: Option<&'a AtomicBool>,
}

/// Progress events of [`Sweep::run`], for a progress bar.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// Every point was validated and computing starts.
    Start {
        /// Points read back from `points.jsonl`.
        reused: usize,
        /// Points left to compute (before `max_points`).
        to_compute: usize,
    },
    /// A point finished and was logged.
    Point {
        /// Its index.
        index: usize,
    },
}

/// What a [`Sweep::run`] call did.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepReport {
    /// Grid points in the whole sweep.
    pub total_points: usize,
    /// Grid points in this shard.
    pub shard_points: usize,
    /// Points read back from `points.jsonl`.
    pub reused: usize,
    /// Points computed by this call.
    pub computed: usize,
    /// Simulations run by this call.
    pub simulations: usize,
    /// Whether a torn last line of `points.jsonl` was dropped.
    pub dropped_torn_line: bool,
    /// Whether every point of the shard is finished (and the results files written).
    pub complete: bool,
    /// Worker threads of the pool the call ran in.
    pub threads: usize,
    /// When and where each point computed by this call ran, in start order: the sweep's
    /// schedule (wall-clock values, so they stay out of the results files). A critical-delay
    /// point's scan is itself parallel, so its simulations may run on other workers too.
    pub timeline: Vec<PointTiming>,
}

/// One computed point in a [`SweepReport::timeline`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PointTiming {
    /// The grid point.
    pub index: usize,
    /// The rayon worker that computed it (0-based; 0 outside a pool).
    pub thread: usize,
    /// Start and end, seconds since the computing started.
    pub start_s: f64,
    /// See `start_s`.
    pub end_s: f64,
}

/// A sweep ready to run: the spec plus the scenario text it applies to.
#[derive(Debug, Clone)]
pub struct Sweep {
    spec: SweepSpec,
    source_name: String,
    text: String,
}

#[derive(Serialize, Deserialize)]
struct Header {
    format: u32,
    spec_hash: String,
    spec: SweepSpec,
    shard: Shard,
}

#[derive(Serialize, Deserialize)]
struct PointLine {
    index: usize,
    cells: Vec<Cell>,
}

impl Sweep {
    /// Prepares a sweep of `scenario` (a preset name or a file path, read once here) with
    /// `base_overrides` applied to every point. The base scenario is validated now; each point is
    /// validated before any point is computed.
    pub fn new(
        scenario: &str,
        base_overrides: &[String],
        params: Vec<Param>,
        metric: MetricSpec,
    ) -> Result<Self, SweepError> {
        if lacs_scenario::kind_of(scenario) == lacs_scenario::Kind::Network {
            return Err(SweepError::Definition(format!(
                "`{scenario}` is a network scenario; sweeps take single-robot scenarios"
            )));
        }
        let (source_name, text) =
            lacs_scenario::source_text(scenario).map_err(|e| SweepError::Scenario(Box::new(e)))?;
        Self::from_text(&source_name, &text, base_overrides, params, metric)
    }

    /// Prepares a sweep of the scenario TOML `text` (named `source_name` in errors, e.g.
    /// `preset:ship-sine` or a file path) with `base_overrides` applied to every point; as
    /// [`Sweep::new`] without reading a preset or file. Used by front ends that hold the text
    /// already (the Python package ships it to the processes of a cluster).
    pub fn from_text(
        source_name: &str,
        text: &str,
        base_overrides: &[String],
        params: Vec<Param>,
        metric: MetricSpec,
    ) -> Result<Self, SweepError> {
        if params.is_empty() {
            return Err(SweepError::Definition(
                "a sweep needs at least one parameter".into(),
            ));
        }
        for (i, p) in params.iter().enumerate() {
            if params[..i].iter().any(|q| q.key == p.key) {
                return Err(SweepError::Definition(format!(
                    "`{}` is swept twice",
                    p.key
                )));
            }
            if base_overrides
                .iter()
                .any(|o| o.split_once('=').is_some_and(|(k, _)| k.trim() == p.key))
            {
                return Err(SweepError::Definition(format!(
                    "`{}` is both set and swept",
                    p.key
                )));
            }
        }
        let (source_name, text) = (source_name.to_string(), text.to_string());
        let base = if base_overrides.is_empty() {
            lacs_scenario::parse(&source_name, &text)
        } else {
            lacs_scenario::apply_overrides(&source_name, &text, base_overrides).and_then(|t| {
                lacs_scenario::parse(&format!("{source_name} (with --set overrides)"), &t)
            })
        }
        .map_err(|e| SweepError::Scenario(Box::new(e)))?;
        let spec = SweepSpec {
            scenario_name: base.name,
            scenario_text_hash: fnv1a64_hex(text.as_bytes()),
            base_overrides: base_overrides.to_vec(),
            params,
            metric,
        };
        Ok(Self {
            spec,
            source_name,
            text,
        })
    }

    /// The spec.
    pub fn spec(&self) -> &SweepSpec {
        &self.spec
    }

    /// The scenario's source name and TOML text (before any override), as given to
    /// [`Sweep::from_text`].
    pub fn source(&self) -> (&str, &str) {
        (&self.source_name, &self.text)
    }

    /// The validated scenario of grid point `index`.
    pub fn point_scenario(&self, index: usize) -> Result<Scenario, SweepError> {
        let own = self.spec.point_overrides(index);
        let mut all = self.spec.base_overrides.clone();
        all.extend(own.iter().cloned());
        lacs_scenario::apply_overrides(&self.source_name, &self.text, &all)
            .and_then(|t| {
                lacs_scenario::parse(&format!("{} (sweep point {index})", self.source_name), &t)
            })
            .map_err(|source| SweepError::Point {
                index,
                overrides: own.join(" "),
                source: Box::new(source),
            })
    }

    /// The metric cells of one point (in [`SweepSpec::columns`] order, after the parameters) and
    /// the number of simulations run; the critical delay scans ([`critical_delay`]).
    pub fn evaluate(&self, index: usize, sc: &Scenario) -> Result<(Vec<Cell>, usize), SweepError> {
        self.evaluate_from(index, sc, None)
    }

    /// As [`Sweep::evaluate`], the critical-delay search continuing from `guess` (s) when given
    /// ([`critical_delay_near`]): its `largest_bounded_delay_s` and `non_monotone` cells are then
    /// empty, since a continued search does not scan.
    pub fn evaluate_from(
        &self,
        index: usize,
        sc: &Scenario,
        guess: Option<f64>,
    ) -> Result<(Vec<Cell>, usize), SweepError> {
        let fail = |message: String| SweepError::Evaluation {
            index,
            overrides: self.spec.point_overrides(index).join(" "),
            message,
        };
        let ms = &self.spec.metric;
        let mut cells = Vec::new();
        let mut sims = 0;
        if let Some(opts) = &ms.critical_delay {
            let cd = match guess {
                Some(g) => critical_delay_near(sc, opts, g),
                None => critical_delay(sc, opts),
            }
            .map_err(|e| match e {
                CriticalDelayError::Build(m) | CriticalDelayError::Options(m) => fail(m),
            })?;
            sims += cd.simulations;
            cells.push(Cell::num(cd.critical_delay_s));
            cells.push(Cell::opt(cd.first_unstable_s));
            if cd.continued_from_s.is_some() {
                cells.extend([Cell::Null, Cell::Null]);
            } else {
                cells.push(Cell::num(cd.largest_bounded_delay_s));
                cells.push(Cell::Bool(cd.non_monotone));
            }
            cells.push(Cell::Int(cd.simulations as u64));
            cells.push(Cell::Int(cd.rhs_evaluations() as u64));
            cells.push(Cell::Int(cd.budget_exhausted() as u64));
        }
        if ms.metrics.iter().any(|m| m.is_run_metric()) {
            let mut sc = sc.clone();
            if let Some(h) = ms.run_horizon_s {
                sc.simulation.t_end = h;
            }
            let record = run(&sc).map_err(|e| fail(e.to_string()))?;
            sims += 1;
            let m = &record.metrics;
            cells.push(Cell::Text(record.outcome().status().to_string()));
            for metric in ms.metrics.iter().filter(|m| m.is_run_metric()) {
                cells.push(match metric {
                    Metric::Rmsd => Cell::opt(max_of(m.rmsd_pct.iter().flatten().copied())),
                    Metric::MaxOvershoot => {
                        Cell::opt(max_of(m.overshoot_pct.iter().flatten().copied()))
                    }
                    Metric::MaxSettling => Cell::opt(
                        m.settling_time_s
                            .iter()
                            .copied()
                            .collect::<Option<Vec<f64>>>()
                            .and_then(|v| max_of(v.into_iter())),
                    ),
                    Metric::FinalError => Cell::opt(max_of(m.final_error.iter().map(|e| e.abs()))),
                    Metric::MaxU => Cell::opt(max_of(m.max_abs_u.iter().copied())),
                    Metric::DivergedAt => Cell::opt(m.diverged_at_s),
                    Metric::CriticalDelay => Cell::Null,
                });
            }
        }
        Ok((cells, sims))
    }

    /// Runs (or resumes) the sweep into `dir`, in parallel on the current rayon pool.
    ///
    /// Each finished point is appended to `dir/points.jsonl` and flushed; `progress` hears of the
    /// start and of each finished point. When every point of the shard is finished, `results.csv` and `results.json`
    /// are written atomically. With `max_points` or `cancel` the call may return early with
    /// `complete == false`; a later call with `resume` computes only the missing points.
    pub fn run(
        &self,
        dir: &Path,
        options: &RunOptions<'_>,
        progress: &(dyn Fn(Progress) + Sync),
    ) -> Result<SweepReport, SweepError> {
        let shard = options.shard;
        if shard.count == 0 || shard.index >= shard.count {
            return Err(SweepError::Definition(format!(
                "bad shard {}/{}",
                shard.index, shard.count
            )));
        }
        let header_path = dir.join(HEADER_FILE);
        let points_path = dir.join(POINTS_FILE);
        let mut dropped_torn_line = false;
        let mut done: BTreeMap<usize, Vec<Cell>> = BTreeMap::new();
        let header = Header {
            format: FORMAT_VERSION,
            spec_hash: self.spec.hash(),
            spec: self.spec.clone(),
            shard,
        };
        let fresh = !(header_path.exists() || points_path.exists());
        if !fresh {
            if !options.resume {
                return Err(SweepError::Exists(dir.to_path_buf()));
            }
            let stored = read_header(&header_path)?;
            if stored.spec != self.spec {
                return Err(SweepError::SpecMismatch {
                    dir: dir.to_path_buf(),
                    what: self.spec.differences(&stored.spec),
                });
            }
            if stored.shard != shard {
                return Err(SweepError::SpecMismatch {
                    dir: dir.to_path_buf(),
                    what: format!(
                        "shard {}/{} stored, {}/{} asked for",
                        stored.shard.index, stored.shard.count, shard.index, shard.count
                    ),
                });
            }
            let log = read_points(&points_path, &self.spec, shard, true)?;
            dropped_torn_line = log.torn_at.is_some();
            if let Some(len) = log.torn_at {
                let f = OpenOptions::new()
                    .write(true)
                    .open(&points_path)
                    .map_err(io_err(&points_path))?;
                f.set_len(len).map_err(io_err(&points_path))?;
            }
            done = log.points;
        }
        let total = self.spec.point_count();
        let shard_indices: Vec<usize> = (0..total)
            .filter(|&i| self.spec.in_shard(shard, i))
            .collect();
        let reused = done.len();
        // validate every missing point before computing any
        let todo: BTreeMap<usize, Scenario> = shard_indices
            .iter()
            .filter(|i| !done.contains_key(i))
            .map(|&i| self.point_scenario(i).map(|sc| (i, sc)))
            .collect::<Result<_, _>>()?;
        // units of sequential work: whole chains with continuation, single points without
        let mut chains: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
        for &i in &shard_indices {
            chains.entry(self.spec.chain_of(i)).or_default().push(i);
        }
        let chains: Vec<Vec<usize>> = chains
            .into_values()
            .filter(|chain| chain.iter().any(|i| todo.contains_key(i)))
            .collect();
        if fresh {
            std::fs::create_dir_all(dir).map_err(io_err(dir))?;
            write_atomic(dir, HEADER_FILE, &to_pretty_json(&header)?)?;
        }
        progress(Progress::Start {
            reused,
            to_compute: todo.len(),
        });
        let log = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&points_path)
            .map_err(io_err(&points_path))?;
        let log = Mutex::new(log);
        let started = AtomicUsize::new(0);
        let simulations = AtomicUsize::new(0);
        let finished: Mutex<Vec<(usize, Vec<Cell>)>> = Mutex::new(Vec::with_capacity(todo.len()));
        let clock = std::time::Instant::now();
        let timeline: Mutex<Vec<PointTiming>> = Mutex::new(Vec::new());
        let compute = |index: usize, guess: Option<f64>| -> Result<Option<Vec<Cell>>, SweepError> {
            if options.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                return Ok(None);
            }
            if let Some(max) = options.max_points
                && started.fetch_add(1, Ordering::SeqCst) >= max
            {
                return Ok(None);
            }
            let start_s = clock.elapsed().as_secs_f64();
            let (cells, sims) = self.evaluate_from(index, &todo[&index], guess)?;
            let timing = PointTiming {
                index,
                thread: rayon::current_thread_index().unwrap_or(0),
                start_s,
                end_s: clock.elapsed().as_secs_f64(),
            };
            let mut line = serde_json::to_string(&PointLine { index, cells }).map_err(|e| {
                SweepError::Corrupt {
                    path: points_path.clone(),
                    message: e.to_string(),
                }
            })?;
            line.push('\n');
            {
                let mut f = log.lock().unwrap_or_else(|e| e.into_inner());
                f.write_all(line.as_bytes())
                    .and_then(|()| f.flush())
                    .map_err(io_err(&points_path))?;
            }
            line.pop();
            let PointLine { index, cells } =
                serde_json::from_str(&line).map_err(|e| SweepError::Corrupt {
                    path: points_path.clone(),
                    message: e.to_string(),
                })?;
            simulations.fetch_add(sims, Ordering::Relaxed);
            finished
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .push((index, cells.clone()));
            timeline
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .push(timing);
            progress(Progress::Point { index });
            Ok(Some(cells))
        };
        let continuation = self.spec.metric.continuation;
        let run_chain = |chain: &Vec<usize>| -> Result<(), SweepError> {
            // the critical delay of the chain's previous point: the next search's guess
            let mut guess: Option<f64> = None;
            for &index in chain {
                let cells = match done.get(&index) {
                    Some(cells) => cells.clone(),
                    None => match compute(index, guess)? {
                        Some(cells) => cells,
                        None => return Ok(()),
                    },
                };
                guess = match cells.first() {
                    Some(Cell::Num(d)) if continuation => Some(*d),
                    _ => None,
                };
            }
            Ok(())
        };
        // One queue in grid order, each worker taking the next chain when it is free, rather
        // than splitting the list in halves: the last chains to start are then the last in the
        // grid, and no worker waits while another still has a backlog of them.
        let next = AtomicUsize::new(0);
        let workers = rayon::current_num_threads().clamp(1, chains.len().max(1));
        (0..workers).into_par_iter().try_for_each(|_| {
            while let Some(chain) = chains.get(next.fetch_add(1, Ordering::SeqCst)) {
                run_chain(chain)?;
            }
            Ok::<(), SweepError>(())
        })?;
        log.into_inner()
            .unwrap_or_else(|e| e.into_inner())
            .sync_all()
            .map_err(io_err(&points_path))?;
        let finished = finished.into_inner().unwrap_or_else(|e| e.into_inner());
        let computed = finished.len();
        done.extend(finished);
        let complete = done.len() == shard_indices.len();
        if complete {
            write_results(dir, &self.spec, &done)?;
        }
        Ok(SweepReport {
            total_points: total,
            shard_points: shard_indices.len(),
            reused,
            computed,
            simulations: simulations.into_inner(),
            dropped_torn_line,
            complete,
            threads: rayon::current_num_threads(),
            timeline: {
                let mut t = timeline.into_inner().unwrap_or_else(|e| e.into_inner());
                t.sort_by(|a, b| a.start_s.total_cmp(&b.start_s));
                t
            },
        })
    }
}

fn to_pretty_json<T: Serialize>(v: &T) -> Result<Vec<u8>, SweepError> {
    let mut s =
        serde_json::to_string_pretty(v).map_err(|e| SweepError::Definition(e.to_string()))?;
    s.push('\n');
    Ok(s.into_bytes())
}

/// The temporary file through which [`write_atomic`] writes `dir/name`: `dir/.name.tmp`.
pub fn atomic_temporary(dir: &Path, name: &str) -> PathBuf {
    dir.join(format!(".{name}.tmp"))
}

/// Writes `dir/name` atomically: a temporary file in `dir`, synced, then renamed over the target.
pub fn write_atomic(dir: &Path, name: &str, bytes: &[u8]) -> Result<PathBuf, SweepError> {
    let tmp = atomic_temporary(dir, name);
    let target = dir.join(name);
    let mut f = File::create(&tmp).map_err(io_err(&tmp))?;
    f.write_all(bytes)
        .and_then(|()| f.sync_all())
        .map_err(io_err(&tmp))?;
    std::fs::rename(&tmp, &target).map_err(io_err(&target))?;
    Ok(target)
}

fn read_header(path: &Path) -> Result<Header, SweepError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    let header: Header = serde_json::from_str(&text).map_err(|e| SweepError::Corrupt {
        path: path.to_path_buf(),
        message: format!("not a sweep header: {e}"),
    })?;
    if header.format != FORMAT_VERSION {
        return Err(SweepError::Corrupt {
            path: path.to_path_buf(),
            message: format!(
                "sweep format {} (this version reads {FORMAT_VERSION})",
                header.format
            ),
        });
    }
    Ok(header)
}

struct PointLog {
    points: BTreeMap<usize, Vec<Cell>>,
    /// Byte length of the good prefix when the last line was torn.
    torn_at: Option<u64>,
}

/// Reads `points.jsonl`: each line must be a point of `shard` with the spec's cell count, each
/// index at most once. A last line without its newline that does not parse (a torn write) is
/// dropped when `allow_torn`.
fn read_points(
    path: &Path,
    spec: &SweepSpec,
    shard: Shard,
    allow_torn: bool,
) -> Result<PointLog, SweepError> {
    let mut points = BTreeMap::new();
    let mut bytes = Vec::new();
    match File::open(path) {
        Ok(mut f) => {
            f.seek(SeekFrom::Start(0)).map_err(io_err(path))?;
            f.read_to_end(&mut bytes).map_err(io_err(path))?;
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Ok(PointLog {
                points,
                torn_at: None,
            });
        }
        Err(e) => return Err(io_err(path)(e)),
    }
    let corrupt = |line: usize, message: String| SweepError::Corrupt {
        path: path.to_path_buf(),
        message: format!("line {line}: {message}"),
    };
    let n_cells = spec.metric_columns().len();
    let total = spec.point_count();
    let mut offset = 0usize;
    let mut torn_at = None;
    for (k, chunk) in bytes.split_inclusive(|&b| b == b'\n').enumerate() {
        let terminated = chunk.ends_with(b"\n");
        let parsed = std::str::from_utf8(chunk)
            .ok()
            .and_then(|s| serde_json::from_str::<PointLine>(s.trim_end()).ok());
        let Some(p) = parsed else {
            if !terminated && allow_torn {
                torn_at = Some(offset as u64);
                break;
            }
            return Err(corrupt(k + 1, "not a point record".into()));
        };
        if p.index >= total || !spec.in_shard(shard, p.index) {
            return Err(corrupt(
                k + 1,
                format!(
                    "point {} is not in shard {}/{} of {total} points",
                    p.index, shard.index, shard.count
                ),
            ));
        }
        if p.cells.len() != n_cells {
            return Err(corrupt(
                k + 1,
                format!("{} cells, expected {n_cells}", p.cells.len()),
            ));
        }
        if points.insert(p.index, p.cells).is_some() {
            return Err(corrupt(k + 1, format!("point {} appears twice", p.index)));
        }
        offset += chunk.len();
    }
    Ok(PointLog { points, torn_at })
}

/// A results row as an ordered JSON object.
struct Row<'a> {
    columns: &'a [String],
    cells: Vec<Cell>,
}

impl Serialize for Row<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.columns.len()))?;
        for (k, v) in self.columns.iter().zip(&self.cells) {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

#[derive(Serialize)]
struct ResultsJson<'a> {
    format: u32,
    spec_hash: String,
    spec: &'a SweepSpec,
    columns: &'a [String],
    rows: Vec<Row<'a>>,
}

/// Writes `results.json` and then `results.csv` of the given points, in index order: each file
/// atomically, and `results.csv` last, so that a sweep stopped in between never shows a
/// `results.csv` without its `results.json` (`results.csv` marks a finished sweep).
fn write_results(
    dir: &Path,
    spec: &SweepSpec,
    points: &BTreeMap<usize, Vec<Cell>>,
) -> Result<(), SweepError> {
    let (csv, json) = results_files(spec, points)?;
    write_atomic(dir, RESULTS_JSON, &json)?;
    write_atomic(dir, RESULTS_CSV, csv.as_bytes())?;
    Ok(())
}

/// The bytes of `results.csv` and `results.json` for the metric cells of the given points
/// (as [`Sweep::evaluate`] returns them), rows in index order: what [`Sweep::run`] and [`merge`]
/// write, for front ends that compute the points elsewhere (e.g. on a cluster engine).
pub fn results_files(
    spec: &SweepSpec,
    points: &BTreeMap<usize, Vec<Cell>>,
) -> Result<(String, Vec<u8>), SweepError> {
    let columns = spec.columns();
    let mut csv = String::new();
    for (j, c) in columns.iter().enumerate() {
        if j > 0 {
            csv.push(',');
        }
        csv_field(&mut csv, c);
    }
    csv.push('\n');
    let mut rows = Vec::with_capacity(points.len());
    for (&index, metric_cells) in points {
        let ks = spec.point_indices(index);
        let _ = write!(csv, "{index}");
        let mut cells = Vec::with_capacity(columns.len());
        cells.push(Cell::Int(index as u64));
        for (&k, p) in ks.iter().zip(&spec.params) {
            csv.push(',');
            csv_field(&mut csv, &p.values[k]);
            cells.push(Cell::of_value(&p.values[k]));
        }
        for c in metric_cells {
            csv.push(',');
            c.write_csv(&mut csv);
            cells.push(c.clone());
        }
        csv.push('\n');
        rows.push(Row {
            columns: &columns,
            cells,
        });
    }
    let json = ResultsJson {
        format: FORMAT_VERSION,
        spec_hash: spec.hash(),
        spec,
        columns: &columns,
        rows,
    };
    Ok((csv, to_pretty_json(&json)?))
}

/// What [`merge`] did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MergeReport {
    /// Grid points merged (the whole grid).
    pub points: usize,
    /// Points taken from each input directory, in argument order.
    pub per_dir: Vec<usize>,
}

/// Merges the sweep directories `dirs` (typically the shards of one sweep) into `out`.
///
/// Every directory must hold the same spec, and every grid point must be present in exactly one
/// of them. `out` receives an unsharded sweep directory: `sweep.json` (shard 0/1),
/// `points.jsonl` in index order, and `results.csv` / `results.json` byte-identical to those of
/// an unsharded run. `out` must not hold a sweep already.
pub fn merge(out: &Path, dirs: &[PathBuf]) -> Result<MergeReport, SweepError> {
    let Some(first) = dirs.first() else {
        return Err(SweepError::Merge("no directory to merge".into()));
    };
    let first_header = read_header(&first.join(HEADER_FILE))?;
    let spec = first_header.spec;
    let mut all: BTreeMap<usize, Vec<Cell>> = BTreeMap::new();
    let mut per_dir = Vec::with_capacity(dirs.len());
    for d in dirs {
        let h = read_header(&d.join(HEADER_FILE))?;
        if h.spec != spec {
            return Err(SweepError::SpecMismatch {
                dir: d.clone(),
                what: format!(
                    "{} differ from {}",
                    spec.differences(&h.spec),
                    first.display()
                ),
            });
        }
        let log = read_points(&d.join(POINTS_FILE), &spec, h.shard, true)?;
        per_dir.push(log.points.len());
        for (i, cells) in log.points {
            if all.insert(i, cells).is_some() {
                return Err(SweepError::Merge(format!(
                    "point {i} appears in more than one directory (again in {})",
                    d.display()
                )));
            }
        }
    }
    let total = spec.point_count();
    let missing: Vec<usize> = (0..total).filter(|i| !all.contains_key(i)).collect();
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(10).map(|i| i.to_string()).collect();
        return Err(SweepError::Merge(format!(
            "{} of {total} points missing (first: {}); resume the shards that hold them",
            missing.len(),
            shown.join(", ")
        )));
    }
    if out.join(HEADER_FILE).exists() || out.join(POINTS_FILE).exists() {
        return Err(SweepError::Exists(out.to_path_buf()));
    }
    std::fs::create_dir_all(out).map_err(io_err(out))?;
    let header = Header {
        format: FORMAT_VERSION,
        spec_hash: spec.hash(),
        spec: spec.clone(),
        shard: Shard::default(),
    };
    let mut lines = String::new();
    for (&index, cells) in &all {
        let line = serde_json::to_string(&PointLine {
            index,
            cells: cells.clone(),
        })
        .map_err(|e| SweepError::Merge(e.to_string()))?;
        lines.push_str(&line);
        lines.push('\n');
    }
    write_atomic(out, POINTS_FILE, lines.as_bytes())?;
    write_results(out, &spec, &all)?;
    write_atomic(out, HEADER_FILE, &to_pretty_json(&header)?)?;
    Ok(MergeReport {
        points: total,
        per_dir,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_range_hits_decades_and_endpoints_exactly() {
        let v = range_values(1e3, 1e6, Spacing::Log, 4);
        assert_eq!(v, vec![1e3, 1e4, 1e5, 1e6]);
        let v = range_values(0.0, 1.0, Spacing::Lin, 5);
        assert_eq!(v, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
    }

    #[test]
    fn value_counts_are_read_without_building_the_values() {
        for spec in [
            "gamma=1..2:lin:7",
            "gamma=1e2..1e8:log:13",
            "gamma=1,2,3",
            "x.y=true",
        ] {
            assert_eq!(
                Param::count_values(spec),
                Some(Param::parse(spec).unwrap().values.len()),
                "{spec}"
            );
        }
        assert_eq!(
            Param::count_values("gamma=1..2:lin:1000000000000"),
            Some(1_000_000_000_000)
        );
        assert_eq!(Param::count_values("gamma"), None);
        assert_eq!(Param::count_values("gamma=1..2:lin:x"), None);
    }

    #[test]
    fn first_parameter_varies_slowest() {
        let spec = SweepSpec {
            scenario_name: "x".into(),
            scenario_text_hash: String::new(),
            base_overrides: vec![],
            params: vec![
                Param::parse("gamma=1,2,3").unwrap(),
                Param::parse("bandwidth=10,20").unwrap(),
            ],
            metric: MetricSpec::new(&[Metric::Rmsd], CriticalDelayOptions::default(), None)
                .unwrap(),
        };
        assert_eq!(spec.point_count(), 6);
        let order: Vec<Vec<usize>> = (0..6).map(|i| spec.point_indices(i)).collect();
        assert_eq!(
            order,
            vec![
                vec![0, 0],
                vec![0, 1],
                vec![1, 0],
                vec![1, 1],
                vec![2, 0],
                vec![2, 1]
            ]
        );
        assert_eq!(
            spec.point_overrides(3),
            vec!["controller.gamma=2", "controller.bandwidth_rad_s=20"]
        );
    }

    #[test]
    fn fnv1a64_matches_reference_vectors() {
        // published FNV-1a 64 test vectors
        assert_eq!(fnv1a64_hex(b""), "cbf29ce484222325");
        assert_eq!(fnv1a64_hex(b"a"), "af63dc4c8601ec8c");
        assert_eq!(fnv1a64_hex(b"foobar"), "85944171f73967e8");
    }
}
