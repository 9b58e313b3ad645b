//! [`StateSpacePlant`]: a plant ẋ = f(t, x, u), y = D x written as expressions (the form of
//! Chapters 4–5, (4.1)). The outputs must be linear in x: ∂y/∂x is checked to simplify to
//! constants, which give D; B = ∂f/∂u at (t, x, u) = 0 is what the adaptive controller needs;
//! the state Jacobian ∂f/∂x is derived symbolically and compiled, for a stiff solver.

use std::sync::{Mutex, MutexGuard};

use lacs_symbolic::{Id, Tape};
use nalgebra::DMatrix;

use super::build::Builder;
use super::error::EquationError;
use super::spec::StateSpaceSpec;
use crate::error::{PlantError, check_len};
use crate::{Measurement, Plant};

/// Per-call workspaces of the two tapes.
#[derive(Debug, Clone)]
struct Scratch {
    dynamics: Vec<f64>,
    jacobian: Vec<f64>,
}

/// A state-space plant from equations (see the module docs): `Measurement::Direct` over the
/// whole state.
#[derive(Debug)]
pub struct StateSpacePlant {
    name: String,
    states: Vec<String>,
    inputs: Vec<String>,
    dynamics: Tape,
    jacobian: Tape,
    output_matrix: DMatrix<f64>,
    input_matrix: DMatrix<f64>,
    scratch: Mutex<Scratch>,
}

impl Clone for StateSpacePlant {
    fn clone(&self) -> Self {
        Self {
            name: self.name.clone(),
            states: self.states.clone(),
            inputs: self.inputs.clone(),
            dynamics: self.dynamics.clone(),
            jacobian: self.jacobian.clone(),
            output_matrix: self.output_matrix.clone(),
            input_matrix: self.input_matrix.clone(),
            scratch: Mutex::new(Scratch {
                dynamics: self.dynamics.workspace(),
                jacobian: self.jacobian.workspace(),
            }),
        }
    }
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The values of `exprs` at the origin (every input variable zero).
fn at_origin(b: &Builder, exprs: &[Id], n_inputs: usize) -> Vec<f64> {
    let tape = Tape::compile(&b.graph, exprs, n_inputs);
    let mut ws = tape.workspace();
    tape.eval(&mut ws);
    (0..exprs.len()).map(|k| tape.output(&ws, k)).collect()
}

impl StateSpacePlant {
    /// Parses and checks the spec, derives D, B and ∂f/∂x, and compiles the plant.
    pub fn new(spec: &StateSpaceSpec) -> Result<Self, EquationError> {
        let (n, m) = (spec.states.len(), spec.inputs.len());
        if n == 0 {
            return Err(EquationError::invalid(
                "states",
                0,
                "at least one state is needed",
            ));
        }
        if spec.dynamics.len() != n {
            return Err(EquationError::invalid(
                "dynamics",
                0,
                format!("{} expressions for {n} states", spec.dynamics.len()),
            ));
        }
        let var = |k: usize| u32::try_from(k).expect("fewer than 2^32 variables");
        let n_inputs = 1 + n + m;
        let mut b = Builder::new();
        b.variable("t", "t", 0)?;
        for (k, x) in spec.states.iter().enumerate() {
            b.variable(&format!("states[{k}]"), x, var(1 + k))?;
        }
        for (k, u) in spec.inputs.iter().enumerate() {
            b.variable(&format!("inputs[{k}]"), u, var(1 + n + k))?;
        }
        b.parameters(&spec.parameters)?;
        b.definitions(&spec.definitions)?;
        let f = spec
            .dynamics
            .iter()
            .enumerate()
            .map(|(k, src)| b.expr(&format!("dynamics[{k}]"), src))
            .collect::<Result<Vec<_>, _>>()?;
        let mut output_matrix = DMatrix::zeros(spec.outputs.len(), n);
        for (k, src) in spec.outputs.iter().enumerate() {
            let field = format!("outputs[{k}]");
            let y = b.expr(&field, src)?;
            let nonlinear = |message: String| EquationError::NonLinearOutput {
                field: field.clone(),
                offset: 0,
                len: src.len(),
                message,
            };
            let vars = b.graph.variables(&[y]);
            if let Some(&v) = vars.iter().find(|&&v| v == 0 || v as usize > n) {
                let name = if v == 0 {
                    "t"
                } else {
                    &spec.inputs[v as usize - n - 1]
                };
                return Err(nonlinear(format!(
                    "the output depends on `{name}`: it must be a function of the state only (y = D x)"
                )));
            }
            for (i, x) in spec.states.iter().enumerate() {
                let d = b.graph.derivative(y, var(1 + i));
                match b.graph.value(d) {
                    Some(c) => output_matrix[(k, i)] = c,
                    None => {
                        let on: Vec<&str> = b
                            .graph
                            .variables(&[d])
                            .into_iter()
                            .map(|v| spec.states[v as usize - 1].as_str())
                            .collect();
                        return Err(nonlinear(format!(
                            "∂y/∂{x} depends on {}: the output must be linear in the state (y = D x)",
                            on.join(", ")
                        )));
                    }
                }
            }
            let offset = at_origin(&b, &[y], n_inputs)[0];
            if offset != 0.0 {
                return Err(nonlinear(format!(
                    "the output is {offset} at x = 0: y = D x allows no constant offset"
                )));
            }
        }
        let mut du = Vec::with_capacity(n * m);
        let mut dx = Vec::with_capacity(n * n);
        for &fi in &f {
            du.extend((0..m).map(|j| b.graph.derivative(fi, var(1 + n + j))));
            dx.extend((0..n).map(|j| b.graph.derivative(fi, var(1 + j))));
        }
        let input_matrix = DMatrix::from_row_slice(n, m, &at_origin(&b, &du, n_inputs));
        let dynamics = Tape::compile(&b.graph, &f, n_inputs);
        let jacobian = Tape::compile(&b.graph, &dx, n_inputs);
        Ok(Self {
            name: spec.name.clone(),
            states: spec.states.clone(),
            inputs: spec.inputs.clone(),
            scratch: Mutex::new(Scratch {
                dynamics: dynamics.workspace(),
                jacobian: jacobian.workspace(),
            }),
            dynamics,
            jacobian,
            output_matrix,
            input_matrix,
        })
    }

    /// The output matrix D of y = D x (outputs × states).
    pub fn output_matrix(&self) -> DMatrix<f64> {
        self.output_matrix.clone()
    }

    /// B = ∂f/∂u at (t, x, u) = 0 (states × inputs), the input matrix the adaptive controller
    /// is designed with.
    pub fn input_matrix_at_origin(&self) -> DMatrix<f64> {
        self.input_matrix.clone()
    }

    /// The input names, in order.
    pub fn inputs(&self) -> &[String] {
        &self.inputs
    }

    /// Writes the state Jacobian ∂f/∂x(t, x, u) into `jac` (states × states); allocates
    /// nothing.
    pub fn state_jacobian(
        &self,
        t: f64,
        x: &[f64],
        u: &[f64],
        jac: &mut DMatrix<f64>,
    ) -> Result<(), PlantError> {
        let n = self.states.len();
        check_len("x", x.len(), n)?;
        check_len("u", u.len(), self.inputs.len())?;
        check_len("jacobian rows", jac.nrows(), n)?;
        check_len("jacobian columns", jac.ncols(), n)?;
        let mut guard = lock(&self.scratch);
        let ws = &mut guard.jacobian;
        ws[0] = t;
        ws[1..=n].copy_from_slice(x);
        ws[n + 1..n + 1 + u.len()].copy_from_slice(u);
        self.jacobian.eval(ws);
        for i in 0..n {
            for j in 0..n {
                jac[(i, j)] = self.jacobian.output(ws, i * n + j);
            }
        }
        Ok(())
    }

    /// Instructions one [`Plant::rhs`] executes.
    pub fn instructions(&self) -> usize {
        self.dynamics.len()
    }
}

impl Plant for StateSpacePlant {
    fn name(&self) -> &str {
        &self.name
    }

    fn state_dim(&self) -> usize {
        self.states.len()
    }

    fn input_dim(&self) -> usize {
        self.inputs.len()
    }

    fn state_names(&self) -> Vec<String> {
        self.states.clone()
    }

    fn measurement(&self) -> Measurement {
        Measurement::Direct {
            dim: self.states.len(),
        }
    }

    /// ẋ = f(t, x, u); NaN on wrong lengths.
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let n = self.states.len();
        if x.len() != n || u.len() != self.inputs.len() || dx.len() != n {
            dx.fill(f64::NAN);
            return;
        }
        let mut guard = lock(&self.scratch);
        let ws = &mut guard.dynamics;
        ws[0] = t;
        ws[1..=n].copy_from_slice(x);
        ws[n + 1..n + 1 + u.len()].copy_from_slice(u);
        self.dynamics.eval(ws);
        for (i, d) in dx.iter_mut().enumerate() {
            *d = self.dynamics.output(ws, i);
        }
    }
}
