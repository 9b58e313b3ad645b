//! Runs of network scenarios (Chapters 6–7): the network `trajectory.csv` columns as NumPy
//! arrays and the `metrics.json` document of `lacs run` on a network file.

use crate::{RunTuple, analysis_err, on_pool, stats_dict, to_json_text};
use lacs_scenario::NetworkScenario;
use numpy::PyArray1;
use pyo3::prelude::*;

/// One network run (GIL released): columns named like the network `trajectory.csv` (`t_s`,
/// `q_d<j>`, `arm<i>_q<j>`, `arm<i>_r<j>`, `arm<i>_u<j>`), the run summary, the integrator's
/// counters and the Rust run's wall time.
pub(crate) fn run<'py>(
    py: Python<'py>,
    scenario: &NetworkScenario,
    horizon_s: Option<f64>,
) -> PyResult<RunTuple<'py>> {
    let mut sc = scenario.clone();
    if let Some(h) = horizon_s {
        sc.simulation.horizon_s = h;
    }
    let (res, rust_wall_s) = py.detach(|| {
        on_pool(|| {
            let start = std::time::Instant::now();
            let r = lacs_network::run_network(&sc);
            (r, start.elapsed().as_secs_f64())
        })
    });
    let res = res.map_err(analysis_err)?;
    let summary = to_json_text(&lacs_analysis::network_summary(&res, &sc))?;
    let stats = stats_dict(py, &res.run.stats)?;
    let (names, arrays) = res
        .run
        .columns()
        .into_iter()
        .map(|(name, c)| (name, PyArray1::from_slice(py, c)))
        .unzip();
    Ok((names, arrays, summary, stats, rust_wall_s))
}
