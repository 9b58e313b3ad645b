//! A plant written in Python: ẋ = f(t, x, u) as a callable, run by the Rust closed loop. The
//! GIL is taken only around each call of the callable; everything else (integrator, delays,
//! controller) runs without it. The equation plants of a scenario file stay the fast path.

use lacs::{Channel, DMatrix, Measurement, Plant, PlantModel, PlantSpec};
use lacs_plants::error::PlantError;
use lacs_scenario::catalog::params::{Param, ParamValue};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::sync::{Arc, Mutex};

/// The callable and its shape, shared by every clone of the plant a run makes.
struct Callable {
    /// Name shown in results.
    name: String,
    /// `f(t, x, u) -> dx`.
    f: Py<PyAny>,
    /// State dimension.
    n_states: usize,
    /// Input dimension.
    n_inputs: usize,
    /// What the controller measures.
    measurement: Measurement,
    /// State names (`x_<name>` columns).
    state_names: Vec<String>,
    /// D of y = D r for a plant written in its tracking variable (Chapters 4–5).
    output_matrix: Option<DMatrix<f64>>,
    /// B the controller uses (default: the identity).
    input_matrix: Option<DMatrix<f64>>,
    /// The first error the callable raised (or a wrong result length); later calls return NaN.
    error: Mutex<Option<PyErr>>,
}

impl std::fmt::Debug for Callable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "PythonPlant({}, {} states, {} inputs)",
            self.name, self.n_states, self.n_inputs
        )
    }
}

/// The [`Plant`] the closed loop runs: each right-hand side is one call of the callable.
#[derive(Clone, Debug)]
struct CallablePlant(Arc<Callable>);

impl CallablePlant {
    /// `dx = f(t, x, u)` with the GIL held for the call only.
    fn call(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> PyResult<()> {
        let c = &self.0;
        Python::attach(|py| {
            let xa = PyArray1::from_slice(py, x);
            let ua = PyArray1::from_slice(py, u);
            let out = c.f.bind(py).call1((t, xa, ua))?;
            let n = dx.len();
            if let Ok(a) = out.cast::<PyArray1<f64>>() {
                let r = a.readonly();
                let s = r.as_slice()?;
                if s.len() != n {
                    return Err(PyValueError::new_err(format!(
                        "plant `{}`: f(t, x, u) returned {} values for {n} states",
                        c.name,
                        s.len()
                    )));
                }
                dx.copy_from_slice(s);
                return Ok(());
            }
            let mut k = 0;
            for item in out.try_iter()? {
                let v: f64 = item?.extract()?;
                if k < n {
                    dx[k] = v;
                }
                k += 1;
            }
            if k != n {
                return Err(PyValueError::new_err(format!(
                    "plant `{}`: f(t, x, u) returned {k} values for {n} states",
                    c.name
                )));
            }
            Ok(())
        })
    }
}

impl Plant for CallablePlant {
    fn name(&self) -> &str {
        &self.0.name
    }
    fn state_dim(&self) -> usize {
        self.0.n_states
    }
    fn input_dim(&self) -> usize {
        self.0.n_inputs
    }
    fn state_names(&self) -> Vec<String> {
        self.0.state_names.clone()
    }
    fn measurement(&self) -> Measurement {
        self.0.measurement.clone()
    }
    /// One call of the Python callable; NaN (which stops the run) after the callable failed.
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let failed = self.0.error.lock().map_or(true, |e| e.is_some());
        if failed {
            dx.fill(f64::NAN);
            return;
        }
        if let Err(e) = self.call(t, x, u, dx) {
            dx.fill(f64::NAN);
            if let Ok(mut slot) = self.0.error.lock() {
                slot.get_or_insert(e);
            }
        }
    }
}

/// The scenario's plant model of a Python plant: builds the plant, and gives D and B.
#[derive(Clone, Debug)]
struct PythonModel(CallablePlant);

impl PlantModel for PythonModel {
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(self.0.clone()))
    }
    fn parameters(&self) -> Vec<Param> {
        vec![Param::new(
            "python",
            ParamValue::Text(format!("{:?}", self.0.0)),
            "",
            "a plant written in Python",
        )]
    }
    fn output_matrix(&self) -> Option<DMatrix<f64>> {
        self.0.0.output_matrix.clone()
    }
    fn input_matrix(&self, m: usize) -> DMatrix<f64> {
        self.0
            .0
            .input_matrix
            .clone()
            .unwrap_or_else(|| DMatrix::identity(m, m))
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// A plant written in Python, ẋ = f(t, x, u): build it with `Plant.from_callable`, then
/// `Scenario.with_plant(plant, initial_state)`.
#[pyclass(module = "lacs._lacs", name = "Plant", frozen)]
pub(crate) struct PyPlant {
    /// The callable and its shape.
    callable: Arc<Callable>,
}

/// A scenario's Python plant: the shared callable and the initial state.
#[derive(Clone, Debug)]
pub(crate) struct PythonPlant {
    /// The plant.
    plant: CallablePlant,
    /// x(0).
    initial_state: Vec<f64>,
}

impl PyPlant {
    /// This plant started at `initial_state`.
    pub(crate) fn with_initial_state(&self, initial_state: Vec<f64>) -> PyResult<PythonPlant> {
        let n = self.callable.n_states;
        if initial_state.len() != n {
            return Err(PyValueError::new_err(format!(
                "initial_state has {} values for the {n} states of plant `{}`",
                initial_state.len(),
                self.callable.name
            )));
        }
        if let Some(x) = initial_state.iter().find(|x| !x.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "initial_state: {x} is not a finite number"
            )));
        }
        Ok(PythonPlant {
            plant: CallablePlant(self.callable.clone()),
            initial_state,
        })
    }
}

impl PythonPlant {
    /// The plant's name.
    pub(crate) fn name(&self) -> &str {
        &self.plant.0.name
    }

    /// Refuses a plant whose measured channels do not match the scenario's controller.
    pub(crate) fn check_fits(&self, sc: &lacs::Scenario) -> PyResult<()> {
        let r = self.plant.0.measurement.r_dim();
        let k = sc.controller.a_m.nrows();
        if r != k {
            return Err(PyValueError::new_err(format!(
                "plant `{}` measures {r} channel(s) but the controller of `{}` has {k} \
                 (A_m is {k}×{k}): start from a scenario with {r} channel(s)",
                self.name(),
                sc.name
            )));
        }
        Ok(())
    }

    /// Puts this plant and its initial state into a scenario.
    pub(crate) fn install(&self, sc: &mut lacs::Scenario) {
        sc.plant = PlantSpec::new(self.plant.0.name.clone(), PythonModel(self.plant.clone()));
        sc.initial_state = self.initial_state.clone();
    }

    /// Raises (and clears) the error the callable raised during the last run, if any.
    pub(crate) fn take_error(&self) -> PyResult<()> {
        let e = self.plant.0.error.lock().ok().and_then(|mut e| e.take());
        e.map_or(Ok(()), Err)
    }
}

/// The measurement of `channels` (`(q, qd)` position pairs or `v` rate indices) or `direct`.
fn measurement(
    n_states: usize,
    channels: Option<&Bound<'_, PyAny>>,
    direct: Option<usize>,
) -> PyResult<Measurement> {
    let check = |i: usize| {
        if i < n_states {
            Ok(i)
        } else {
            Err(PyValueError::new_err(format!(
                "channel index {i} is not a state index (0..{n_states})"
            )))
        }
    };
    match (channels, direct) {
        (Some(_), Some(_)) => Err(PyValueError::new_err(
            "give `channels` (a Lagrangian plant) or `direct` (r = x[:direct]), not both",
        )),
        (None, d) => {
            let dim = d.unwrap_or(n_states);
            if dim == 0 || dim > n_states {
                return Err(PyValueError::new_err(format!(
                    "direct = {dim} must be in 1..={n_states}"
                )));
            }
            Ok(Measurement::Direct { dim })
        }
        (Some(list), None) => {
            let mut out = Vec::new();
            for item in list.try_iter()? {
                let item = item?;
                let ch = if let Ok(t) = item.cast::<PyTuple>() {
                    let (q, qd): (usize, usize) = t.extract()?;
                    Channel::Position {
                        q: check(q)?,
                        qd: check(qd)?,
                    }
                } else {
                    Channel::Rate {
                        v: check(item.extract()?)?,
                    }
                };
                out.push(ch);
            }
            if out.is_empty() {
                return Err(PyValueError::new_err("`channels` is empty"));
            }
            Ok(Measurement::Lagrangian { channels: out })
        }
    }
}

/// A matrix from rows, with `rows` rows and `cols` columns where given.
fn matrix(
    what: &str,
    rows: &[Vec<f64>],
    n_rows: Option<usize>,
    n_cols: Option<usize>,
) -> PyResult<DMatrix<f64>> {
    let r = rows.len();
    let c = rows.first().map_or(0, Vec::len);
    let bad = r == 0
        || c == 0
        || rows
            .iter()
            .any(|row| row.len() != c || row.iter().any(|x| !x.is_finite()))
        || n_rows.is_some_and(|n| n != r)
        || n_cols.is_some_and(|n| n != c);
    if bad {
        return Err(PyValueError::new_err(format!(
            "{what} must be a rectangular matrix of finite numbers with {} rows and {} columns",
            n_rows.map_or("any number of".to_string(), |n| n.to_string()),
            n_cols.map_or("any number of".to_string(), |n| n.to_string()),
        )));
    }
    Ok(DMatrix::from_fn(r, c, |i, j| rows[i][j]))
}

#[pymethods]
impl PyPlant {
    /// A plant ẋ = f(t, x, u) from a Python callable (see `lacs.Plant.from_callable`).
    #[staticmethod]
    #[pyo3(signature = (f, n_states, n_inputs, channels = None, direct = None, state_names = None, name = "python", output_matrix = None, input_matrix = None))]
    #[allow(clippy::too_many_arguments)]
    fn from_callable(
        f: Bound<'_, PyAny>,
        n_states: usize,
        n_inputs: usize,
        channels: Option<Bound<'_, PyAny>>,
        direct: Option<usize>,
        state_names: Option<Vec<String>>,
        name: &str,
        output_matrix: Option<Vec<Vec<f64>>>,
        input_matrix: Option<Vec<Vec<f64>>>,
    ) -> PyResult<Self> {
        if !f.is_callable() {
            return Err(PyValueError::new_err("f must be callable as f(t, x, u)"));
        }
        if n_states == 0 || n_inputs == 0 {
            return Err(PyValueError::new_err(
                "n_states and n_inputs must be at least 1",
            ));
        }
        let state_names =
            state_names.unwrap_or_else(|| (1..=n_states).map(|i| format!("x{i}")).collect());
        if state_names.len() != n_states {
            return Err(PyValueError::new_err(format!(
                "state_names has {} names for {n_states} states",
                state_names.len()
            )));
        }
        let measurement = measurement(n_states, channels.as_ref(), direct)?;
        let r_dim = measurement.r_dim();
        Ok(Self {
            callable: Arc::new(Callable {
                name: name.to_string(),
                f: f.unbind(),
                n_states,
                n_inputs,
                measurement,
                state_names,
                output_matrix: output_matrix
                    .map(|d| matrix("output_matrix", &d, None, Some(r_dim)))
                    .transpose()?,
                input_matrix: input_matrix
                    .map(|b| matrix("input_matrix", &b, Some(r_dim), None))
                    .transpose()?,
                error: Mutex::new(None),
            }),
        })
    }

    /// The plant's name.
    #[getter]
    fn name(&self) -> String {
        self.callable.name.clone()
    }

    /// State dimension.
    #[getter]
    fn n_states(&self) -> usize {
        self.callable.n_states
    }

    /// Input dimension.
    #[getter]
    fn n_inputs(&self) -> usize {
        self.callable.n_inputs
    }

    /// Length of the tracking vector r the controller works with.
    #[getter]
    fn channels(&self) -> usize {
        self.callable.measurement.r_dim()
    }

    /// The state names.
    #[getter]
    fn state_names(&self) -> Vec<String> {
        self.callable.state_names.clone()
    }

    /// `dx = f(t, x, u)` through the same path a run takes (for checking a callable).
    fn rhs(&self, py: Python<'_>, t: f64, x: Vec<f64>, u: Vec<f64>) -> PyResult<Vec<f64>> {
        let c = &self.callable;
        if x.len() != c.n_states || u.len() != c.n_inputs {
            return Err(PyValueError::new_err(format!(
                "x needs {} values and u {}",
                c.n_states, c.n_inputs
            )));
        }
        let mut dx = vec![0.0; c.n_states];
        let p = CallablePlant(c.clone());
        py.detach(|| p.call(t, &x, &u, &mut dx))?;
        Ok(dx)
    }

    fn __repr__(&self) -> String {
        format!("{:?}", self.callable)
    }
}
