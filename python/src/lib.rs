//! `lacs._lacs`: the native half of the `lacs` Python package (PyO3, abi3).
//!
//! Every numerical call goes into the Rust crates (`lacs`, `lacs-analysis`) with the GIL
//! released; this module only converts arguments and results. The Python half
//! (`python/lacs/*.py`) adds the friendlier classes (run results with NumPy arrays, sweep
//! results, executors). JSON documents are handed over as text, exactly as the CLI's `--json`
//! prints them, so that both front ends report the same fields.

use lacs_analysis::critical_delay::{CriticalDelayOptions, SEARCH_MAX_STEPS};
use lacs_analysis::sweep::{Cell, Metric, MetricSpec, Param, Sweep, SweepSpec, results_files};
use lacs_scenario::ScenarioError as RustScenarioError;
use lacs_scenario::catalog::params::ParamValue;
use numpy::PyArray1;
use pyo3::exceptions::{PyException, PyKeyError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use rayon::prelude::*;
use std::collections::BTreeMap;

mod analyses;
mod network;
mod plant;

pyo3::create_exception!(
    _lacs,
    ScenarioError,
    PyException,
    "A scenario that cannot be read or validated; `file`, `line`, `column` (1-based, 0 when \
     unknown), `key` (dotted path, empty when not about one key) and `message` say where and why."
);

pyo3::create_exception!(
    _lacs,
    AnalysisError,
    PyException,
    "An analysis that could not be carried out (bad options, a loop that cannot be built)."
);

/// The Python exception of a scenario error, with its location as attributes.
fn scenario_err(py: Python<'_>, e: &RustScenarioError) -> PyErr {
    let err = ScenarioError::new_err(e.to_string());
    let v = err.value(py);
    let set = |k: &str, val: Bound<'_, PyAny>| {
        let _ = v.setattr(k, val);
    };
    set("file", PyString::new(py, &e.source_name).into_any());
    set(
        "line",
        e.line.into_pyobject(py).map(|x| x.into_any()).unwrap(),
    );
    set(
        "column",
        e.column.into_pyobject(py).map(|x| x.into_any()).unwrap(),
    );
    set("key", PyString::new(py, &e.key).into_any());
    set("message", PyString::new(py, &e.message).into_any());
    set("excerpt", PyString::new(py, &e.excerpt).into_any());
    err
}

/// The process id at import: a process forked from the importing one (e.g. by a
/// `ProcessPoolExecutor`) inherits a Rust thread pool whose threads did not survive the fork.
static IMPORT_PID: std::sync::OnceLock<u32> = std::sync::OnceLock::new();

/// The thread pool of a forked process, built on first use there.
static FORK_POOL: std::sync::Mutex<Option<(u32, std::sync::Arc<rayon::ThreadPool>)>> =
    std::sync::Mutex::new(None);

/// Runs `f` on the global Rust thread pool, or, in a process forked after import, on a pool
/// of its own (the inherited global pool has no threads left and would wait forever).
fn on_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    let pid = std::process::id();
    if IMPORT_PID.get().is_none_or(|&p| p == pid) {
        return f();
    }
    let pool = {
        let mut slot = FORK_POOL.lock().unwrap_or_else(|e| e.into_inner());
        match &*slot {
            Some((p, pool)) if *p == pid => pool.clone(),
            _ => {
                let pool = std::sync::Arc::new(
                    rayon::ThreadPoolBuilder::new()
                        .build()
                        .expect("a thread pool for a forked process"),
                );
                *slot = Some((pid, pool.clone()));
                pool
            }
        }
    };
    pool.install(f)
}

fn analysis_err(e: impl std::fmt::Display) -> PyErr {
    AnalysisError::new_err(e.to_string())
}

fn to_json_text(v: &impl serde::Serialize) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// A validated scenario: its source (preset or file text), the overrides applied to it and the
/// parsed, validated scenario the runs use.
#[pyclass(module = "lacs._lacs", name = "Scenario", frozen)]
#[derive(Clone)]
struct PyScenario {
    /// `preset:<name>`, a file path, or `<string>`.
    source_name: String,
    /// The source TOML text, before overrides.
    text: String,
    /// `key.path=value` overrides, in the order applied.
    overrides: Vec<String>,
    /// Source text with the overrides applied.
    effective: String,
    /// The validated scenario of its kind.
    parsed: Parsed,
    /// A plant written in Python that replaces the file's plant, with its initial state.
    python_plant: Option<plant::PythonPlant>,
}

/// A validated scenario: single-robot or network.
#[derive(Clone)]
enum Parsed {
    /// One plant, one controller.
    Robot(Box<lacs::Scenario>),
    /// Arms over a communication graph.
    Network(Box<lacs_scenario::NetworkScenario>),
}

impl PyScenario {
    fn build(
        py: Python<'_>,
        source_name: String,
        text: String,
        overrides: Vec<String>,
    ) -> PyResult<Self> {
        let (effective, name) = if overrides.is_empty() {
            (text.clone(), source_name.clone())
        } else {
            let eff = lacs_scenario::apply_overrides(&source_name, &text, &overrides)
                .map_err(|e| scenario_err(py, &e))?;
            (eff, format!("{source_name} (with --set overrides)"))
        };
        let parsed = match lacs_scenario::kind_of_text(&text) {
            lacs_scenario::Kind::Robot => Parsed::Robot(Box::new(
                lacs::parse(&name, &effective).map_err(|e| scenario_err(py, &e))?,
            )),
            lacs_scenario::Kind::Network => Parsed::Network(Box::new(
                lacs_scenario::parse_network(&name, &effective)
                    .map_err(|e| scenario_err(py, &e))?,
            )),
        };
        Ok(Self {
            source_name,
            text,
            overrides,
            effective,
            parsed,
            python_plant: None,
        })
    }

    /// The single-robot scenario (with its Python plant, if any), or an error naming `what`
    /// for a network scenario.
    fn robot(&self, what: &str) -> PyResult<lacs::Scenario> {
        match &self.parsed {
            Parsed::Robot(sc) => {
                let mut sc = sc.as_ref().clone();
                if let Some(p) = &self.python_plant {
                    p.install(&mut sc);
                }
                Ok(sc)
            }
            Parsed::Network(sc) => Err(AnalysisError::new_err(format!(
                "{what} needs a single-robot scenario; `{}` is a network scenario",
                sc.name
            ))),
        }
    }

    /// The network scenario, or an error naming `what` for a single-robot scenario.
    fn network(&self, what: &str) -> PyResult<&lacs_scenario::NetworkScenario> {
        match &self.parsed {
            Parsed::Network(sc) => Ok(sc),
            Parsed::Robot(sc) => Err(AnalysisError::new_err(format!(
                "{what} needs a network scenario; `{}` is a single-robot scenario",
                sc.name
            ))),
        }
    }

    /// The scenario's `name`.
    fn scenario_name(&self) -> &str {
        match &self.parsed {
            Parsed::Robot(sc) => &sc.name,
            Parsed::Network(sc) => &sc.name,
        }
    }

    /// The plant parameters in effect (none for a network scenario or a Python plant).
    fn plant_params(&self) -> Vec<lacs_scenario::catalog::params::Param> {
        match (&self.parsed, &self.python_plant) {
            (Parsed::Robot(sc), None) => sc.plant.parameters(),
            _ => Vec::new(),
        }
    }
}

/// A Python value as the TOML value text of an override (`key.path=TEXT`).
fn toml_text(v: &Bound<'_, PyAny>) -> PyResult<String> {
    if v.is_instance_of::<PyBool>() {
        return Ok(if v.extract::<bool>()? {
            "true"
        } else {
            "false"
        }
        .into());
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(v.extract::<i64>()?.to_string());
    }
    if (v.is_instance_of::<PyFloat>() || v.hasattr("__float__")? && !v.is_instance_of::<PyString>())
        && let Ok(x) = v.extract::<f64>()
    {
        if !x.is_finite() {
            return Err(PyValueError::new_err(format!(
                "{x} cannot be written in a scenario"
            )));
        }
        return Ok(format!("{x:?}"));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(s.to_cow()?.into_owned());
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() || v.hasattr("tolist")? {
        let items: Vec<Bound<'_, PyAny>> = if v.hasattr("tolist")? {
            v.call_method0("tolist")?.extract()?
        } else {
            v.extract()?
        };
        let parts = items
            .iter()
            .map(|x| {
                if let Ok(s) = x.cast::<PyString>() {
                    Ok(format!("{:?}", s.to_cow()?))
                } else {
                    toml_text(x)
                }
            })
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(format!("[{}]", parts.join(", ")));
    }
    Err(PyValueError::new_err(format!(
        "cannot write {} as a scenario value (use a number, bool, str or list)",
        v.get_type().name()?
    )))
}

fn toml_to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => PyString::new(py, s).into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(x) => PyFloat::new(py, *x).into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        toml::Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(toml_to_py(py, x)?)?;
            }
            l.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, toml_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

fn param_to_py<'py>(py: Python<'py>, v: &ParamValue) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        ParamValue::Number(x) => PyFloat::new(py, *x).into_any(),
        ParamValue::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        ParamValue::Numbers(xs) => PyList::new(py, xs)?.into_any(),
        ParamValue::Rows(rows) => PyList::new(py, rows)?.into_any(),
        ParamValue::Sines(s) => PyList::new(py, s.iter().map(|t| t.to_vec()))?.into_any(),
        ParamValue::Text(s) => PyString::new(py, s).into_any(),
    })
}

#[pymethods]
impl PyScenario {
    /// The built-in scenario `name` (see `lacs.presets()`).
    #[staticmethod]
    fn preset(py: Python<'_>, name: &str) -> PyResult<Self> {
        let p = lacs_scenario::presets::find(name).ok_or_else(|| {
            let names: Vec<&str> = lacs_scenario::presets::PRESETS
                .iter()
                .map(|p| p.name)
                .collect();
            scenario_err(
                py,
                &RustScenarioError::at(
                    name,
                    "",
                    None,
                    "",
                    format!("no such preset (presets: {})", names.join(", ")),
                ),
            )
        })?;
        Self::build(
            py,
            format!("preset:{}", p.name),
            p.toml.to_string(),
            Vec::new(),
        )
    }

    /// A scenario from a TOML file path, or from TOML text (anything holding a newline or `=`
    /// that is not an existing file); `name` is the source name used in errors for text.
    #[staticmethod]
    #[pyo3(signature = (path_or_text, name = None))]
    fn from_toml(py: Python<'_>, path_or_text: &str, name: Option<&str>) -> PyResult<Self> {
        let looks_like_text = (path_or_text.contains('\n') || path_or_text.contains('='))
            && !std::path::Path::new(path_or_text).is_file();
        if looks_like_text {
            return Self::build(
                py,
                name.unwrap_or("<string>").to_string(),
                path_or_text.to_string(),
                Vec::new(),
            );
        }
        if lacs_scenario::presets::find(path_or_text).is_some()
            && !std::path::Path::new(path_or_text).exists()
        {
            return Self::preset(py, path_or_text);
        }
        let (source, text) =
            lacs_scenario::source_text(path_or_text).map_err(|e| scenario_err(py, &e))?;
        Self::build(py, source, text, Vec::new())
    }

    /// A copy with `key.path=value` overrides applied after this scenario's own; `overrides`
    /// maps dotted keys to Python values (numbers, bools, str, lists). Validated at once.
    fn with_overrides(&self, py: Python<'_>, overrides: &Bound<'_, PyDict>) -> PyResult<Self> {
        // one entry per key: a later value replaces an earlier one (the reader refuses a key
        // given twice)
        let mut all = self.overrides.clone();
        for (k, v) in overrides.iter() {
            let key: String = k.extract()?;
            all.retain(|o| o.split_once('=').is_none_or(|(k, _)| k.trim() != key));
            all.push(format!("{key}={}", toml_text(&v)?));
        }
        let mut next = Self::build(py, self.source_name.clone(), self.text.clone(), all)?;
        next.python_plant = self.python_plant.clone();
        Ok(next)
    }

    /// A copy whose plant is `plant` (a `Plant` written in Python) started at `initial_state`;
    /// the controller, reference, delays and simulation settings stay this scenario's.
    fn with_plant(&self, plant: &plant::PyPlant, initial_state: Vec<f64>) -> PyResult<Self> {
        let sc = self.robot("a Python plant")?;
        let pp = plant.with_initial_state(initial_state)?;
        pp.check_fits(&sc)?;
        let mut next = self.clone();
        next.python_plant = Some(pp);
        Ok(next)
    }

    /// `"robot"` or `"network"`.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.parsed {
            Parsed::Robot(_) => "robot",
            Parsed::Network(_) => "network",
        }
    }

    /// The Python plant's name when the plant is written in Python, else `None`.
    #[getter]
    fn python_plant(&self) -> Option<String> {
        self.python_plant.as_ref().map(|p| p.name().to_string())
    }

    /// The effective TOML text: the source text with the overrides applied.
    fn to_toml(&self) -> String {
        self.effective.clone()
    }

    /// The value at dotted key `key` of the effective TOML; a plant parameter that the file
    /// leaves at its default (`plant.arm.m_e`) is read from the validated plant.
    fn get(&self, py: Python<'_>, key: &str) -> PyResult<Py<PyAny>> {
        let doc: toml::Table =
            toml::from_str(&self.effective).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        let mut cur: Option<&toml::Value> = None;
        let mut table = Some(&doc);
        for part in key.split('.') {
            cur = table.and_then(|t| t.get(part));
            table = cur.and_then(|v| v.as_table());
        }
        if let Some(v) = cur {
            return Ok(toml_to_py(py, v)?.unbind());
        }
        if let Some(rest) = key.strip_prefix("plant.") {
            for p in self.plant_params() {
                if p.key == rest {
                    return Ok(param_to_py(py, &p.value)?.unbind());
                }
            }
        }
        Err(PyKeyError::new_err(key.to_string()))
    }

    /// Every plant parameter in effect: `{ "plant.<key>": (value, unit, doc) }`.
    fn plant_parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for p in self.plant_params() {
            d.set_item(
                format!("plant.{}", p.key),
                (param_to_py(py, &p.value)?, p.unit, p.doc),
            )?;
        }
        Ok(d)
    }

    /// The scenario's `name`.
    #[getter]
    fn name(&self) -> String {
        self.scenario_name().to_string()
    }

    /// The scenario's `description`.
    #[getter]
    fn description(&self) -> String {
        match &self.parsed {
            Parsed::Robot(sc) => sc.description.clone(),
            Parsed::Network(sc) => sc.description.clone(),
        }
    }

    /// `preset:<name>`, the file path, or the name given to `from_toml` for text.
    #[getter]
    fn source_name(&self) -> String {
        self.source_name.clone()
    }

    /// The source TOML text before overrides.
    #[getter]
    fn source_text(&self) -> String {
        self.text.clone()
    }

    /// The overrides applied (`key.path=value` strings, as `lacs … --set` takes them).
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.overrides.clone()
    }

    /// The input delay (s) in effect (0 for a network scenario, whose delays are its links').
    #[getter]
    fn input_delay_s(&self) -> f64 {
        match &self.parsed {
            Parsed::Robot(sc) => sc.input_delay_s,
            Parsed::Network(_) => 0.0,
        }
    }

    /// Pickling: the source and overrides (re-validated on unpickling).
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let me = slf.get();
        if me.python_plant.is_some() {
            return Err(pyo3::exceptions::PyTypeError::new_err(
                "a scenario with a plant written in Python cannot be pickled (its callable stays \
                 in this process); run it here, or write the plant in the scenario file",
            ));
        }
        let f = py.import("lacs._lacs")?.getattr("_scenario_from_parts")?;
        let args = PyTuple::new(
            py,
            [
                me.source_name.clone().into_pyobject(py)?.into_any(),
                me.text.clone().into_pyobject(py)?.into_any(),
                PyList::new(py, &me.overrides)?.into_any(),
            ],
        )?;
        Ok((f, args))
    }

    fn __repr__(&self) -> String {
        if self.overrides.is_empty() {
            format!(
                "Scenario({:?} from {})",
                self.scenario_name(),
                self.source_name
            )
        } else {
            format!(
                "Scenario({:?} from {} with {})",
                self.scenario_name(),
                self.source_name,
                self.overrides.join(" ")
            )
        }
    }
}

/// Rebuilds a pickled scenario.
#[pyfunction]
fn _scenario_from_parts(
    py: Python<'_>,
    source_name: String,
    text: String,
    overrides: Vec<String>,
) -> PyResult<PyScenario> {
    PyScenario::build(py, source_name, text, overrides)
}

/// `[(name, description)]` of the built-in scenarios.
#[pyfunction]
fn presets() -> Vec<(String, String)> {
    lacs_scenario::presets::all()
        .map(|p| {
            let d = p
                .toml
                .lines()
                .find_map(|l| l.strip_prefix("description = \""))
                .and_then(|d| d.strip_suffix('"'))
                .unwrap_or("");
            (p.name.to_string(), d.to_string())
        })
        .collect()
}

/// The integrator's counters as a dict (`accepted_steps`, `rejected_steps`, …).
fn stats_dict<'py>(py: Python<'py>, s: &lacs_dde::Stats) -> PyResult<Bound<'py, PyDict>> {
    let stats = PyDict::new(py);
    stats.set_item("accepted_steps", s.accepted)?;
    stats.set_item("rejected_steps", s.rejected)?;
    stats.set_item("rhs_evaluations", s.rhs_evals)?;
    stats.set_item("jacobians", s.jacobians)?;
    stats.set_item("decompositions", s.decompositions)?;
    stats.set_item("switches", s.switches)?;
    stats.set_item("peak_history_steps", s.peak_history_steps)?;
    Ok(stats)
}

/// What a run hands to Python: column names, their arrays, the summary JSON, the integrator's
/// counters and the Rust run's wall time (s).
type RunTuple<'py> = (
    Vec<String>,
    Vec<Bound<'py, PyArray1<f64>>>,
    String,
    Bound<'py, PyDict>,
    f64,
);

/// One closed-loop run: `(columns, arrays, summary_json, stats, rust_wall_s)` where `columns`
/// are the `trajectory.csv` column names, `arrays` the matching NumPy arrays, `summary_json` the
/// `metrics.json` document, `stats` the integrator's counters and `rust_wall_s` the wall time
/// of `lacs::run` itself (s), for measuring the overhead of the Python call around it.
#[pyfunction]
fn run<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    horizon_s: Option<f64>,
) -> PyResult<RunTuple<'py>> {
    if let Parsed::Network(net) = &scenario.parsed {
        return network::run(py, net, horizon_s);
    }
    let mut sc = scenario.robot("run")?;
    if let Some(h) = horizon_s {
        sc.simulation.t_end = h;
    }
    let (record, rust_wall_s) = py.detach(|| {
        on_pool(|| {
            let start = std::time::Instant::now();
            let r = lacs::run(&sc);
            (r, start.elapsed().as_secs_f64())
        })
    });
    if let Some(p) = &scenario.python_plant {
        p.take_error()?;
    }
    let record = record.map_err(|e| analysis_err(e.0))?;
    let summary = to_json_text(&record.summary_json(&sc))?;
    let stats = stats_dict(py, &record.result.stats)?;
    let (names, cols): (Vec<String>, Vec<&[f64]>) =
        record.trajectory_columns(&sc).into_iter().unzip();
    let arrays = cols
        .into_iter()
        .map(|c| PyArray1::from_slice(py, c))
        .collect();
    Ok((names, arrays, summary, stats, rust_wall_s))
}

/// The critical input delay (Sec 2.5.5) as the JSON of `lacs delay critical --json`.
#[pyfunction]
#[pyo3(signature = (scenario, max_delay = 0.5, bound = 10.0, scan = 50, tol = 5e-4, horizon = 20.0, max_steps = SEARCH_MAX_STEPS))]
#[allow(clippy::too_many_arguments)]
fn critical_delay(
    py: Python<'_>,
    scenario: &PyScenario,
    max_delay: f64,
    bound: f64,
    scan: usize,
    tol: f64,
    horizon: f64,
    max_steps: usize,
) -> PyResult<String> {
    let opts = CriticalDelayOptions {
        d_max: max_delay,
        scan_intervals: scan,
        tol,
        bound,
        horizon,
        max_steps,
    };
    let sc = &scenario.robot("critical_delay")?;
    let cd = py.detach(|| on_pool(|| lacs::critical_delay(sc, &opts)));
    if let Some(p) = &scenario.python_plant {
        p.take_error()?;
    }
    let cd = cd.map_err(analysis_err)?;
    to_json_text(&lacs::critical_delay_report(&sc.name, &opts, &cd))
}

/// The LTI estimate of the time-delay margin (Sec 3.2) as the JSON of
/// `lacs analyze lti-margin --json` (without `output_dir`).
#[pyfunction]
#[pyo3(signature = (scenario, input_form = None, omega_min = 1e-2, omega_max = 1e4, points = 1200, tau_max = 0.5))]
fn lti_margin(
    py: Python<'_>,
    scenario: &PyScenario,
    input_form: Option<&str>,
    omega_min: f64,
    omega_max: f64,
    points: usize,
    tau_max: f64,
) -> PyResult<String> {
    use lacs_analysis::linearize::{InputForm, linearize_scenario};
    use lacs_analysis::lti_margin::{
        DelayMarginOptions, LtiLoop, MarginOptions, lti_delay_margin, lti_margin, margin_report,
    };
    let sc = &scenario.robot("lti_margin")?;
    let form = match input_form {
        Some("torque") => InputForm::Torque,
        Some("computed-torque") => InputForm::ComputedTorque,
        Some(other) => {
            return Err(AnalysisError::new_err(format!(
                "input_form must be `torque` or `computed-torque`, got `{other}`"
            )));
        }
        None => match sc.input_form {
            lacs_sim::InputForm::Torque => InputForm::Torque,
            lacs_sim::InputForm::InertiaWeighted => InputForm::ComputedTorque,
        },
    };
    let report = py.detach(|| -> Result<serde_json::Value, String> {
        let lin = linearize_scenario(sc, form)
            .map_err(|e| format!("linearising the plant (Sec 3.2): {e}"))?;
        let lp = LtiLoop::from_scenario(sc, form).map_err(|e| e.to_string())?;
        let opts = MarginOptions {
            omega_min_rad_s: omega_min,
            omega_max_rad_s: omega_max,
            n_grid: points,
        };
        let m = lti_margin(&lp, &opts).map_err(|e| e.to_string())?;
        let exact = lti_delay_margin(
            &lp,
            &DelayMarginOptions {
                tau_max_s: tau_max,
                ..DelayMarginOptions::default()
            },
        )
        .map_err(|e| e.to_string())?;
        Ok(margin_report(&sc.name, form, &lin, &m, exact))
    });
    to_json_text(&report.map_err(AnalysisError::new_err)?)
}

/// A sweep definition, as JSON text that any process can evaluate points of.
#[derive(serde::Serialize, serde::Deserialize)]
struct Definition {
    source_name: String,
    text: String,
    spec: SweepSpec,
}

fn definition_sweep(definition: &str) -> PyResult<Sweep> {
    let d: Definition = serde_json::from_str(definition)
        .map_err(|e| PyValueError::new_err(format!("not a sweep definition: {e}")))?;
    let spec = d.spec.clone();
    let sw = Sweep::from_text(
        &d.source_name,
        &d.text,
        &spec.base_overrides,
        spec.params,
        spec.metric,
    )
    .map_err(analysis_err)?;
    if sw.spec() != &d.spec {
        return Err(PyValueError::new_err(
            "the sweep definition does not match this version of lacs",
        ));
    }
    Ok(sw)
}

/// A parameter given from Python: a CLI spec (`gamma=1e3..1e6:log:4`), or a key and its values.
fn param_of(item: &Bound<'_, PyAny>) -> PyResult<Param> {
    if let Ok(s) = item.extract::<String>() {
        return Param::parse(&s).map_err(analysis_err);
    }
    let (key, values): (String, Bound<'_, PyAny>) = item.extract()?;
    if let Ok(s) = values.extract::<String>() {
        return Param::parse(&format!("{key}={s}")).map_err(analysis_err);
    }
    let items: Vec<Bound<'_, PyAny>> = if values.hasattr("tolist")? {
        values.call_method0("tolist")?.extract()?
    } else {
        values.try_iter()?.collect::<PyResult<_>>()?
    };
    let texts = items
        .iter()
        .map(toml_text)
        .collect::<PyResult<Vec<String>>>()?;
    if texts.is_empty() {
        return Err(AnalysisError::new_err(format!("`{key}` has no values")));
    }
    if let Some(t) = texts.iter().find(|t| t.contains(',')) {
        return Err(AnalysisError::new_err(format!(
            "`{key}`: a swept value cannot contain a comma ({t})"
        )));
    }
    Param::parse(&format!("{key}={}", texts.join(","))).map_err(analysis_err)
}

/// Defines a sweep of `scenario` (its overrides become the base overrides, as `--set` would) and
/// returns its definition JSON.
#[pyfunction]
#[pyo3(signature = (scenario, params, metrics, bound = 10.0, horizon = None, tol = 5e-4, max_delay = 0.5, scan = 50, max_steps = SEARCH_MAX_STEPS, continuation = false))]
#[allow(clippy::too_many_arguments)]
fn sweep_define(
    scenario: &PyScenario,
    params: &Bound<'_, PyList>,
    metrics: Vec<String>,
    bound: f64,
    horizon: Option<f64>,
    tol: f64,
    max_delay: f64,
    scan: usize,
    max_steps: usize,
    continuation: bool,
) -> PyResult<String> {
    if scenario.python_plant.is_some() {
        return Err(AnalysisError::new_err(
            "a sweep rebuilds every point from the scenario text, which cannot hold a plant \
             written in Python: loop over lacs.run, or write the plant in the scenario file",
        ));
    }
    scenario.robot("sweep")?;
    let params = params
        .iter()
        .map(|p| param_of(&p))
        .collect::<PyResult<Vec<_>>>()?;
    let metrics = metrics
        .iter()
        .map(|m| m.parse::<Metric>().map_err(analysis_err))
        .collect::<PyResult<Vec<_>>>()?;
    let cd = CriticalDelayOptions {
        d_max: max_delay,
        scan_intervals: scan,
        tol,
        bound,
        horizon: horizon.unwrap_or(CriticalDelayOptions::default().horizon),
        max_steps,
    };
    let metric = MetricSpec::new(&metrics, cd, horizon)
        .and_then(|m| m.with_continuation(continuation))
        .map_err(analysis_err)?;
    let sw = Sweep::from_text(
        &scenario.source_name,
        &scenario.text,
        &scenario.overrides,
        params,
        metric,
    )
    .map_err(analysis_err)?;
    to_json_text(&Definition {
        source_name: scenario.source_name.clone(),
        text: scenario.text.clone(),
        spec: sw.spec().clone(),
    })
}

/// `(point_count, columns)` of a sweep definition.
#[pyfunction]
fn sweep_shape(definition: &str) -> PyResult<(usize, Vec<String>)> {
    let sw = definition_sweep(definition)?;
    Ok((sw.spec().point_count(), sw.spec().columns()))
}

/// The chains of a sweep definition: the grid's point indices grouped by
/// [`SweepSpec::chain_of`] in order (one point per chain without continuation).
#[pyfunction]
fn sweep_chains(definition: &str) -> PyResult<Vec<Vec<usize>>> {
    let sw = definition_sweep(definition)?;
    let spec = sw.spec();
    let mut chains: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for i in 0..spec.point_count() {
        chains.entry(spec.chain_of(i)).or_default().push(i);
    }
    Ok(chains.into_values().collect())
}

/// Evaluates the points `indices` of a sweep definition (in parallel on the Rust thread pool
/// when there are several, GIL released) and returns, per point, its metric cells as JSON text
/// and the number of simulations run. With continuation, the indices of one chain are evaluated
/// in the order given, each continuing from the one before (give whole chains, first point
/// first, to match `lacs sweep --continuation`).
#[pyfunction]
fn sweep_evaluate(
    py: Python<'_>,
    definition: &str,
    indices: Vec<usize>,
) -> PyResult<Vec<(String, usize)>> {
    let sw = definition_sweep(definition)?;
    let n = sw.spec().point_count();
    if let Some(i) = indices.iter().find(|&&i| i >= n) {
        return Err(PyValueError::new_err(format!(
            "point {i} is outside the grid of {n} points"
        )));
    }
    let spec = sw.spec();
    let continuation = spec.metric.continuation;
    // positions in `indices` grouped by chain, in order of appearance
    let mut chains: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for (pos, &i) in indices.iter().enumerate() {
        chains.entry(spec.chain_of(i)).or_default().push(pos);
    }
    let chains: Vec<Vec<usize>> = chains.into_values().collect();
    let evaluated = py
        .detach(|| {
            on_pool(|| {
                chains
                    .par_iter()
                    .map(|chain| {
                        let mut guess = None;
                        chain
                            .iter()
                            .map(|&pos| {
                                let i = indices[pos];
                                let sc = sw.point_scenario(i)?;
                                let (cells, sims) = sw.evaluate_from(i, &sc, guess)?;
                                guess = match cells.first() {
                                    Some(Cell::Num(d)) if continuation => Some(*d),
                                    _ => None,
                                };
                                Ok((pos, serde_json::to_string(&cells).unwrap_or_default(), sims))
                            })
                            .collect::<Result<Vec<_>, lacs_analysis::sweep::SweepError>>()
                    })
                    .collect::<Result<Vec<_>, _>>()
            })
        })
        .map_err(analysis_err)?;
    let mut out = vec![(String::new(), 0); indices.len()];
    for (pos, cells, sims) in evaluated.into_iter().flatten() {
        out[pos] = (cells, sims);
    }
    Ok(out)
}

/// The `results.csv` text and `results.json` text of a sweep from the cells of every point
/// (JSON text per point, in index order), byte-identical to what `lacs sweep` writes.
#[pyfunction]
fn sweep_assemble(definition: &str, cells: Vec<String>) -> PyResult<(String, String)> {
    let sw = definition_sweep(definition)?;
    let n = sw.spec().point_count();
    if cells.len() != n {
        return Err(PyValueError::new_err(format!(
            "{} points given for a grid of {n}",
            cells.len()
        )));
    }
    let mut points = BTreeMap::new();
    for (i, c) in cells.iter().enumerate() {
        let v: Vec<Cell> = serde_json::from_str(c)
            .map_err(|e| PyValueError::new_err(format!("point {i}: {e}")))?;
        points.insert(i, v);
    }
    let (csv, json) = results_files(sw.spec(), &points).map_err(analysis_err)?;
    let json = String::from_utf8(json).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok((csv, json))
}

/// Worker threads of the Rust thread pool.
#[pyfunction]
fn thread_count() -> usize {
    on_pool(rayon::current_num_threads)
}

/// The native module.
#[pymodule]
fn _lacs(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let _ = IMPORT_PID.set(std::process::id());
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("AnalysisError", py.get_type::<AnalysisError>())?;
    m.add_class::<PyScenario>()?;
    m.add_function(wrap_pyfunction!(_scenario_from_parts, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(critical_delay, m)?)?;
    m.add_function(wrap_pyfunction!(lti_margin, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_define, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_chains, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_shape, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_assemble, m)?)?;
    m.add_function(wrap_pyfunction!(thread_count, m)?)?;
    m.add_class::<plant::PyPlant>()?;
    analyses::register(m)?;
    m.add("SEARCH_MAX_STEPS", SEARCH_MAX_STEPS)?;
    Ok(())
}
