//! The analyses of linear delay systems and networks: `spectrum`, `hopf`, `pade_bound`,
//! `graph_info` and `network_conditions`. Each returns the JSON text the CLI prints with
//! `--json`, built by the same library function, computed with the GIL released.

use crate::{PyScenario, analysis_err, on_pool, scenario_err, to_json_text};
use lacs_analysis::dde_reports::{HopfSettings, hopf_study, spectrum_report};
use lacs_analysis::dde_spectrum::{LinearSystem, SystemError, load_system, parse_system};
use lacs_analysis::pade_report::{PadeBoundSettings, pade_bound_study};
use pyo3::prelude::*;

/// A system error as a Python exception: a located `ScenarioError` for a bad file, an
/// `AnalysisError` otherwise.
fn system_err(py: Python<'_>, e: SystemError) -> PyErr {
    match e {
        SystemError::Invalid(se) => scenario_err(py, &se),
        other => analysis_err(other),
    }
}

/// `scalar-l1`, a system file path, or system TOML text (holding a newline), with the
/// parameters `params` set (`name=value`, in order) and the single delay set to `tau`.
fn system(
    py: Python<'_>,
    spec: &str,
    params: &[(String, f64)],
    tau: Option<f64>,
) -> PyResult<LinearSystem> {
    let mut sys = if spec.contains('\n') && !std::path::Path::new(spec).is_file() {
        parse_system("<string>", spec)
    } else {
        load_system(spec)
    }
    .map_err(|e| system_err(py, e))?;
    for (k, v) in params {
        sys.set_param(k, *v).map_err(|e| system_err(py, e))?;
    }
    if let Some(t) = tau {
        sys.set_delay(t).map_err(|e| system_err(py, e))?;
    }
    Ok(sys)
}

/// The rightmost characteristic roots of a linear DDE as the JSON of
/// `lacs analyze spectrum --json`.
#[pyfunction]
#[pyo3(signature = (system, params, tau = None, count = 8, collocation = 24))]
fn spectrum(
    py: Python<'_>,
    system: &str,
    params: Vec<(String, f64)>,
    tau: Option<f64>,
    count: usize,
    collocation: usize,
) -> PyResult<String> {
    let sys = self::system(py, system, &params, tau)?;
    let roots = py
        .detach(|| on_pool(|| lacs_analysis::dde_reports::spectrum(&sys, count, collocation)))
        .map_err(|e| system_err(py, e))?;
    to_json_text(&spectrum_report(&roots))
}

/// A point of a Hopf branch: (branch index, parameter, τ (s), ω at the crossing (rad/s)).
type BranchPoint = (usize, f64, f64, f64);

/// The Hopf curves of a one-delay linear DDE as the JSON of `lacs analyze hopf --json`, with
/// the branch points `(branch, p, tau, omega_hopf)` of `branches.csv` beside it.
#[pyfunction]
#[pyo3(signature = (system, params, param = "gamma", range = (1.0, 5000.0), tau_max = 1.0, seeds = 6, roots = 12, at = None))]
#[allow(clippy::too_many_arguments)]
fn hopf(
    py: Python<'_>,
    system: &str,
    params: Vec<(String, f64)>,
    param: &str,
    range: (f64, f64),
    tau_max: f64,
    seeds: usize,
    roots: usize,
    at: Option<f64>,
) -> PyResult<(String, Vec<BranchPoint>)> {
    let sys = self::system(py, system, &params, None)?;
    let settings = HopfSettings {
        param: param.to_string(),
        range,
        tau_max_s: tau_max,
        seeds,
        roots,
        at,
    };
    let study = py
        .detach(|| on_pool(|| hopf_study(&sys, &settings)))
        .map_err(|e| system_err(py, e))?;
    let points = study
        .branches
        .iter()
        .enumerate()
        .flat_map(|(i, b)| b.points.iter().map(move |&(p, t, w)| (i, p, t, w)))
        .collect();
    Ok((to_json_text(&study.report())?, points))
}

/// The Padé lower bound ε_l (Sec 4.5) as the JSON of `lacs analyze pade-bound --json`.
#[pyfunction]
#[pyo3(signature = (example, k = Vec::new(), rho = None, order = 4, exact = false, l1_tol = 1e-3))]
fn pade_bound(
    py: Python<'_>,
    example: &str,
    k: Vec<f64>,
    rho: Option<f64>,
    order: usize,
    exact: bool,
    l1_tol: f64,
) -> PyResult<String> {
    let settings = PadeBoundSettings {
        example: example.to_string(),
        k,
        rho,
        order,
        exact,
        l1_tol,
    };
    let study = py
        .detach(|| on_pool(|| pade_bound_study(&settings)))
        .map_err(analysis_err)?;
    to_json_text(&study.report())
}

/// The facts of a graph (a preset, a graph file, a network scenario file, or the graph of a
/// network `Scenario`) as the JSON of `lacs graph info --json`.
#[pyfunction]
fn graph_info(py: Python<'_>, graph: &Bound<'_, PyAny>) -> PyResult<String> {
    let g = if let Ok(sc) = graph.extract::<PyRef<'_, PyScenario>>() {
        sc.network("graph_info")?.graph.clone()
    } else {
        let name: String = graph.extract()?;
        lacs_scenario::network::load_graph(&name).map_err(|e| scenario_err(py, &e))?
    };
    let info = py.detach(|| g.info()).map_err(analysis_err)?;
    to_json_text(&info)
}

/// The Razumikhin and Lyapunov–Krasovskii conditions (6.18), (6.55), (6.67)–(6.70), the
/// condition on k (6.80) or (7.11) and, for synchronisation, the Remark 6.3 k scan, of a
/// network scenario as the JSON of `lacs network conditions --json`.
#[pyfunction]
fn network_conditions(py: Python<'_>, scenario: &PyScenario) -> PyResult<String> {
    let sc = scenario.network("network_conditions")?;
    let report = py
        .detach(|| on_pool(|| lacs_network::conditions_report(sc)))
        .map_err(analysis_err)?;
    to_json_text(&report)
}

/// Adds the analyses to the native module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(hopf, m)?)?;
    m.add_function(wrap_pyfunction!(pade_bound, m)?)?;
    m.add_function(wrap_pyfunction!(graph_info, m)?)?;
    m.add_function(wrap_pyfunction!(network_conditions, m)?)?;
    Ok(())
}
