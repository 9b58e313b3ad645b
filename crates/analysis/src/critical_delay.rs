//! Critical input delay by simulation (Sec 2.5.5): the largest delay d for which the monitored
//! norm of the response stays below a bound over the horizon. A coarse scan over [0, d_max] runs
//! first (in parallel), so that a non-monotone stability region — delays that destabilise, then
//! stabilise again — is seen and reported; bisection then refines the first loss of stability.

use lacs_scenario::Scenario;
use lacs_sim::{Outcome, simulate};
use rayon::prelude::*;
use serde::Serialize;

/// Settings of the critical-delay search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalDelayOptions {
    /// Largest delay scanned (s).
    pub d_max: f64,
    /// Number of coarse scan intervals on [0, d_max].
    pub scan_intervals: usize,
    /// Bisection resolution (s).
    pub tol: f64,
    /// Bound on the monitored norm (‖q_a‖∞ or ‖r‖∞).
    pub bound: f64,
    /// Horizon (s).
    pub horizon: f64,
}

impl Default for CriticalDelayOptions {
    fn default() -> Self {
        Self {
            d_max: 0.5,
            scan_intervals: 50,
            tol: 5e-4,
            bound: 10.0,
            horizon: 20.0,
        }
    }
}

/// The result of a critical-delay search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalDelay {
    /// The largest delay found stable before the first unstable one (s), to within `tol`.
    pub critical_delay_s: f64,
    /// The smallest delay found unstable (s); `None` when every scanned delay was stable.
    pub first_unstable_s: Option<f64>,
    /// True when some delay above the first unstable one was stable again in the scan.
    pub non_monotone: bool,
    /// The coarse scan: (delay, stable).
    pub scan: Vec<(f64, bool)>,
    /// Number of simulations run.
    pub simulations: usize,
}

/// Error of a critical-delay search.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CriticalDelayError {
    /// The scenario could not be built.
    #[error("{0}")]
    Build(String),
    /// Bad options.
    #[error("{0}")]
    Options(String),
}

/// Whether the scenario stays bounded with input delay `d`.
pub fn is_stable(
    base: &Scenario,
    d: f64,
    options: &CriticalDelayOptions,
) -> Result<bool, CriticalDelayError> {
    let mut sc = base.clone();
    sc.input_delay_s = d;
    sc.simulation.t_end = options.horizon;
    sc.simulation.divergence_bound = options.bound;
    // outputs are not needed: sample sparsely
    sc.simulation.dt_out = options.horizon;
    let mut cl = sc
        .build_loop()
        .map_err(|e| CriticalDelayError::Build(e.to_string()))?;
    let res = simulate(&mut cl, &sc.simulation);
    Ok(matches!(res.outcome, Outcome::Completed))
}

/// Searches the critical input delay of a scenario.
pub fn critical_delay(
    base: &Scenario,
    options: &CriticalDelayOptions,
) -> Result<CriticalDelay, CriticalDelayError> {
    if !(options.d_max > 0.0
        && options.tol > 0.0
        && options.scan_intervals > 0
        && options.horizon > 0.0)
    {
        return Err(CriticalDelayError::Options(
            "d_max, tol, horizon and the scan size must be positive".into(),
        ));
    }
    let n = options.scan_intervals;
    let delays: Vec<f64> = (0..=n)
        .map(|k| options.d_max * k as f64 / n as f64)
        .collect();
    let stable: Vec<bool> = delays
        .par_iter()
        .map(|&d| is_stable(base, d, options))
        .collect::<Result<_, _>>()?;
    let mut sims = delays.len();
    let scan: Vec<(f64, bool)> = delays.iter().copied().zip(stable.iter().copied()).collect();
    let Some(k) = stable.iter().position(|s| !s) else {
        return Ok(CriticalDelay {
            critical_delay_s: options.d_max,
            first_unstable_s: None,
            non_monotone: false,
            scan,
            simulations: sims,
        });
    };
    let non_monotone = stable[k..].iter().any(|&s| s);
    if k == 0 {
        return Ok(CriticalDelay {
            critical_delay_s: 0.0,
            first_unstable_s: Some(0.0),
            non_monotone,
            scan,
            simulations: sims,
        });
    }
    let (mut lo, mut hi) = (delays[k - 1], delays[k]);
    while hi - lo > options.tol {
        let mid = 0.5 * (lo + hi);
        sims += 1;
        if is_stable(base, mid, options)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(CriticalDelay {
        critical_delay_s: lo,
        first_unstable_s: Some(hi),
        non_monotone,
        scan,
        simulations: sims,
    })
}
