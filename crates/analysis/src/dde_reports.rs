//! The studies behind `lacs analyze spectrum` and `lacs analyze hopf` of a [`LinearSystem`],
//! and their JSON documents: one builder for every front end (the command line prints it with
//! `--json`, the Python package returns it).

use crate::dde_spectrum::{
    DelayInterval, LinearSystem, SystemError, delay_intervals, unstable_roots,
    unstable_roots_without_delay,
};
use lacs_lti::{Branch, Cut, HopfOptions, Root, cuts_at, hopf_branches, rightmost_roots};
use serde_json::{Value, json};

/// Largest number of Chebyshev collocation intervals accepted.
pub const MAX_COLLOCATION: usize = 200;

/// The `count` rightmost characteristic roots of `sys`, by Chebyshev collocation with
/// `collocation` intervals refined by Newton, each with its residual σ_min(Δ(λ)).
///
/// # Errors
/// [`SystemError::InvalidArgument`] for `count == 0` or `collocation` outside 2..=200;
/// [`SystemError::Lti`] when the eigenvalue computation fails.
pub fn spectrum(
    sys: &LinearSystem,
    count: usize,
    collocation: usize,
) -> Result<Vec<Root>, SystemError> {
    if count == 0 || !(2..=MAX_COLLOCATION).contains(&collocation) {
        return Err(SystemError::InvalidArgument(format!(
            "count must be ≥ 1 and collocation in 2..={MAX_COLLOCATION} (got {count}, {collocation})"
        )));
    }
    Ok(rightmost_roots(&sys.dde()?, count, collocation)?)
}

/// The document of `lacs analyze spectrum --json`: `{"roots": [{"re", "im", "residual"}]}`.
pub fn spectrum_report(roots: &[Root]) -> Value {
    let list: Vec<Value> = roots
        .iter()
        .map(|r| json!({"re": r.re, "im": r.im, "residual": r.residual}))
        .collect();
    json!({ "roots": list })
}

/// Settings of a Hopf study (`lacs analyze hopf`).
#[derive(Clone, Debug, PartialEq)]
pub struct HopfSettings {
    /// The continued parameter (a parameter name of the system).
    pub param: String,
    /// Parameter window `(a, b)`, a < b.
    pub range: (f64, f64),
    /// Largest delay (s).
    pub tau_max_s: f64,
    /// Parameter values where crossings are searched before continuing.
    pub seeds: usize,
    /// Rightmost roots tracked when searching crossings.
    pub roots: usize,
    /// A parameter value along which the stable and unstable delay intervals are listed.
    pub at: Option<f64>,
}

/// The delay intervals along one parameter value, from the Hopf cuts, with the independent
/// count of right-half-plane roots of the spectrum at each interval's midpoint.
#[derive(Clone, Debug, PartialEq)]
pub struct HopfLine {
    /// The parameter value.
    pub at: f64,
    /// Where the Hopf curves cross the line, by increasing delay.
    pub cuts: Vec<Cut>,
    /// The delay intervals of [0, τ_max] the cuts delimit.
    pub intervals: Vec<DelayInterval>,
    /// Right-half-plane roots of the spectrum at each interval's midpoint.
    pub spectrum_unstable_roots: Vec<i64>,
}

/// A Hopf study: the curves of critical delay versus a parameter, their folds, and optionally
/// the delay intervals along one parameter value.
#[derive(Clone, Debug, PartialEq)]
pub struct HopfStudy {
    /// The continued parameter's name.
    pub param: String,
    /// True when the continuation ran in log10 of the parameter.
    pub log_param: bool,
    /// The continued curves (p, τ, Ω).
    pub branches: Vec<Branch>,
    /// `(p, τ)` of every fold with respect to p.
    pub folds: Vec<(f64, f64)>,
    /// The intervals along [`HopfSettings::at`], when asked for.
    pub line: Option<HopfLine>,
}

/// Continues the Hopf curves det Δ(jΩ) = 0 of `sys` (one delay) in `settings.param` over
/// `settings.range` and τ ≤ `settings.tau_max_s` by pseudo-arclength continuation; in log10 p
/// when the window is positive and spans a decade or more.
///
/// # Errors
/// [`SystemError::UnknownParam`], [`SystemError::InvalidArgument`] for a bad window, delay,
/// seed or root count, or an `at` outside the window; [`SystemError::Lti`] when the numerics
/// fail.
pub fn hopf_study(sys: &LinearSystem, settings: &HopfSettings) -> Result<HopfStudy, SystemError> {
    let param = sys.param_index(&settings.param)?;
    sys.single_delay()?;
    let (a, b) = settings.range;
    if !(a.is_finite() && b.is_finite() && a < b) {
        return Err(SystemError::InvalidArgument(format!(
            "the parameter range {a}..{b} needs finite a < b"
        )));
    }
    let tau_max = settings.tau_max_s;
    if !(tau_max > 0.0 && tau_max.is_finite()) {
        return Err(SystemError::InvalidArgument(format!(
            "the largest delay must be positive, got {tau_max}"
        )));
    }
    if settings.seeds == 0 || settings.roots == 0 {
        return Err(SystemError::InvalidArgument(
            "the seed and root counts must be ≥ 1".into(),
        ));
    }
    if let Some(at) = settings.at
        && !(at >= a && at <= b)
    {
        return Err(SystemError::InvalidArgument(format!(
            "the line {at} lies outside the parameter range {a}..{b}"
        )));
    }
    let log_param = a > 0.0 && b / a >= 10.0;
    let opts = HopfOptions {
        log_param,
        n_seeds: settings.seeds,
        n_roots: settings.roots,
        ..HopfOptions::default()
    };
    let branches = hopf_branches(|p, tau| sys.dde_at(param, p, tau), (a, b), tau_max, &opts)?;
    let folds = branches
        .iter()
        .flat_map(|br| br.folds.iter().map(|&k| (br.points[k].0, br.points[k].1)))
        .collect();
    let line = match settings.at {
        Some(at) => {
            let cuts = cuts_at(&branches, at);
            let at_zero = unstable_roots_without_delay(&sys.dde_at(param, at, 0.0))?;
            let intervals = delay_intervals(&cuts, at_zero, tau_max);
            let spectrum_unstable_roots = intervals
                .iter()
                .map(|iv| {
                    let mid = 0.5 * (iv.from_s + iv.to_s);
                    unstable_roots(&sys.dde_at(param, at, mid), 2 * settings.roots, 24)
                })
                .collect::<Result<Vec<_>, _>>()?;
            Some(HopfLine {
                at,
                cuts,
                intervals,
                spectrum_unstable_roots,
            })
        }
        None => None,
    };
    Ok(HopfStudy {
        param: settings.param.clone(),
        log_param,
        branches,
        folds,
        line,
    })
}

impl HopfStudy {
    /// The intervals whose count from the cuts disagrees with the spectrum's (a missed Hopf
    /// curve), in words; empty when all agree or no line was asked for.
    pub fn missed(&self) -> Vec<String> {
        let Some(line) = &self.line else {
            return Vec::new();
        };
        line.intervals
            .iter()
            .zip(&line.spectrum_unstable_roots)
            .filter(|(iv, n)| iv.unstable_roots != **n)
            .map(|(iv, n)| {
                format!(
                    "τ ∈ [{:.4}, {:.4}]: cuts give {}, the spectrum {n}",
                    iv.from_s, iv.to_s, iv.unstable_roots
                )
            })
            .collect()
    }

    /// The document of `lacs analyze hopf --json` (also written as `hopf.json`): `folds`
    /// (`{<param>, tau}`), `branches` (their count) and, along a line, `at`, `cuts`
    /// (`{tau, omega_hopf, crossing}`), `intervals` and `spectrum_unstable_roots`.
    pub fn report(&self) -> Value {
        let folds: Vec<Value> = self
            .folds
            .iter()
            .map(|(p, tau)| json!({ self.param.as_str(): p, "tau": tau }))
            .collect();
        let mut doc = json!({ "folds": folds, "branches": self.branches.len() });
        if let Some(line) = &self.line {
            doc["at"] = json!(line.at);
            doc["cuts"] = line
                .cuts
                .iter()
                .map(|c| json!({"tau": c.tau, "omega_hopf": c.omega, "crossing": c.crossing}))
                .collect();
            doc["intervals"] = json!(line.intervals);
            doc["spectrum_unstable_roots"] = json!(line.spectrum_unstable_roots);
        }
        doc
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spectrum_refuses_zero_count_and_reports_every_root() {
        let sys = LinearSystem::scalar_l1();
        assert!(matches!(
            spectrum(&sys, 0, 24),
            Err(SystemError::InvalidArgument(_))
        ));
        let roots = spectrum(&sys, 4, 24).unwrap();
        let doc = spectrum_report(&roots);
        assert_eq!(doc["roots"].as_array().unwrap().len(), roots.len());
        assert_eq!(doc["roots"][0]["re"], json!(roots[0].re));
    }

    #[test]
    fn hopf_line_intervals_agree_with_the_spectrum_on_scalar_l1() {
        let sys = LinearSystem::scalar_l1();
        let study = hopf_study(
            &sys,
            &HopfSettings {
                param: "gamma".into(),
                range: (100.0, 2000.0),
                tau_max_s: 0.5,
                seeds: 6,
                roots: 12,
                at: Some(800.0),
            },
        )
        .unwrap();
        assert!(study.missed().is_empty(), "{:?}", study.missed());
        let doc = study.report();
        assert_eq!(doc["branches"], json!(study.branches.len()));
        let line = study.line.as_ref().unwrap();
        assert_eq!(
            doc["intervals"].as_array().unwrap().len(),
            line.intervals.len()
        );
        assert!(
            hopf_study(
                &sys,
                &HopfSettings {
                    at: Some(5000.0),
                    ..HopfSettings {
                        param: "gamma".into(),
                        range: (100.0, 2000.0),
                        tau_max_s: 0.5,
                        seeds: 6,
                        roots: 12,
                        at: None,
                    }
                }
            )
            .is_err()
        );
    }
}
