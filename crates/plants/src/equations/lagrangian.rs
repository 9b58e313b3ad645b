//! [`LagrangianPlant`]: a plant from its kinetic and potential energies.
//!
//! From T(q, q̇), U(q) and the generalised forces Q(t, q, q̇) of a [`LagrangianSpec`], the
//! Euler–Lagrange equations (2.92) M(q) q̈ + h(q, q̇) = Q + B u are derived symbolically once:
//! p = ∂T/∂q̇, M = ∂p/∂q̇ = ∂²T/∂q̇² (which must not depend on q̇), and
//! h = (∂p/∂q) q̇ + ∂p/∂t − ∂T/∂q + ∂U/∂q (the ∂p/∂t term vanishes unless T depends on t
//! explicitly). M (lower triangle), h and Q are compiled into one instruction tape; T and U
//! into another. B puts u_i on the i-th actuated coordinate.

use std::sync::{Mutex, MutexGuard};

use lacs_symbolic::{Id, Tape, TimeDerivative};

use super::build::Builder;
use super::error::EquationError;
use super::spec::LagrangianSpec;
use crate::error::{PlantError, check_len};
use crate::inspect::{Energy, Inspection};
use crate::mount::{cholesky, cholesky_solve};
use crate::{Channel, Measurement, Plant};

/// Per-call workspace (preallocated; every call overwrites what it reads).
#[derive(Debug, Clone)]
struct Scratch {
    /// Workspace of the dynamics tape (inputs t, q, q̇ first).
    ws: Vec<f64>,
    /// M (n×n row-major, lower triangle), then its Cholesky factor.
    m: Vec<f64>,
    /// Q + B u − h, then q̈.
    f: Vec<f64>,
    /// Computed torque: accelerations of every coordinate.
    acc: Vec<f64>,
    /// Computed torque: the unactuated block of M, then its factor.
    muu: Vec<f64>,
    /// Computed torque: right-hand side, then the unactuated accelerations.
    bu: Vec<f64>,
}

/// A Lagrangian plant from equations (see the module docs): state `[q | q̇]`, one input per
/// actuated coordinate, one position channel per actuated coordinate.
#[derive(Debug)]
pub struct LagrangianPlant {
    name: String,
    coordinates: Vec<String>,
    actuated: Vec<usize>,
    unactuated: Vec<usize>,
    dynamics: Tape,
    energies: Tape,
    scratch: Mutex<Scratch>,
}

impl Clone for LagrangianPlant {
    fn clone(&self) -> Self {
        Self {
            name: self.name.clone(),
            coordinates: self.coordinates.clone(),
            actuated: self.actuated.clone(),
            unactuated: self.unactuated.clone(),
            dynamics: self.dynamics.clone(),
            energies: self.energies.clone(),
            scratch: Mutex::new(Self::new_scratch(&self.dynamics, self.coordinates.len())),
        }
    }
}

/// Index of the entry (i, j), j ≤ i, in the packed lower triangle.
fn packed(i: usize, j: usize) -> usize {
    i * (i + 1) / 2 + j
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// How [`derive`] treats the spec's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Parameters {
    /// Folded in as constants (a plant for these values).
    Constants,
    /// Input variables 1 + 2n + k, in the spec's order (code for any values).
    Variables,
}

/// The Euler–Lagrange equations of a spec as nodes of one expression DAG (see the module docs).
pub(crate) struct Derived {
    /// The DAG; variable 0 is t, 1..=n the coordinates, n+1..=2n their rates, then (with
    /// [`Parameters::Variables`]) the parameters.
    pub graph: lacs_symbolic::Graph,
    /// M, lower triangle row by row (entry (i, j), j ≤ i, at i(i+1)/2 + j).
    pub mass: Vec<Id>,
    /// h(q, q̇), per coordinate.
    pub bias: Vec<Id>,
    /// Q(t, q, q̇), per coordinate (the constant 0 where the spec gives none).
    pub forces: Vec<Id>,
    /// T.
    pub kinetic: Id,
    /// U.
    pub potential: Id,
    /// State indices of the actuated coordinates, in control-input order.
    pub actuated: Vec<usize>,
    /// The other coordinates, ascending.
    pub unactuated: Vec<usize>,
}

/// Parses and checks the spec and derives M, h and Q symbolically.
pub(crate) fn derive(spec: &LagrangianSpec, params: Parameters) -> Result<Derived, EquationError> {
    let n = spec.coordinates.len();
    if n == 0 {
        return Err(EquationError::invalid(
            "coordinates",
            0,
            "at least one coordinate is needed",
        ));
    }
    let var = |k: usize| u32::try_from(k).expect("fewer than 2^32 variables");
    let mut b = Builder::new();
    b.variable("t", "t", 0)?;
    let mut seeds = vec![(0, b.graph.constant(1.0))];
    let mut rates = Vec::with_capacity(n);
    for (k, q) in spec.coordinates.iter().enumerate() {
        let field = format!("coordinates[{k}]");
        b.variable(&field, q, var(1 + k))?;
        let rate = format!("{q}_dot");
        let qd = b.variable(&field, &rate, var(1 + n + k))?;
        seeds.push((var(1 + k), qd));
        rates.push((var(1 + n + k), rate));
    }
    let index_of = |name: &str| spec.coordinates.iter().position(|c| c == name);
    let mut actuated = Vec::with_capacity(spec.actuated.len());
    for (k, a) in spec.actuated.iter().enumerate() {
        let field = format!("actuated[{k}]");
        let Some(i) = index_of(a) else {
            return Err(EquationError::invalid(
                field,
                a.len(),
                format!(
                    "`{a}` is not a coordinate ({})",
                    spec.coordinates.join(", ")
                ),
            ));
        };
        if actuated.contains(&i) {
            return Err(EquationError::invalid(
                field,
                a.len(),
                format!("`{a}` is listed twice"),
            ));
        }
        actuated.push(i);
    }
    let unactuated: Vec<usize> = (0..n).filter(|i| !actuated.contains(i)).collect();
    match params {
        Parameters::Constants => b.parameters(&spec.parameters)?,
        Parameters::Variables => {
            for (k, (name, _)) in spec.parameters.iter().enumerate() {
                b.variable(&format!("parameters.{name}"), name, var(1 + 2 * n + k))?;
            }
        }
    }
    b.time_derivative(TimeDerivative { seeds, rates });
    b.definitions(&spec.definitions)?;
    let t_kin = b.expr("kinetic", &spec.kinetic)?;
    let u_pot = b.expr("potential", &spec.potential)?;
    let velocity = |v: u32| {
        (v as usize > n && v as usize <= 2 * n)
            .then(|| format!("{}_dot", spec.coordinates[v as usize - n - 1]))
    };
    if let Some(v) = b.graph.variables(&[u_pot]).into_iter().find_map(velocity) {
        return Err(EquationError::invalid(
            "potential",
            spec.potential.len(),
            format!("the potential energy depends on the velocity `{v}`"),
        ));
    }
    let zero = b.graph.constant(0.0);
    let mut q_force = vec![zero; n];
    for (name, src) in &spec.forces {
        let field = format!("forces.{name}");
        let Some(i) = index_of(name) else {
            return Err(EquationError::invalid(
                field,
                src.len(),
                format!(
                    "`{name}` is not a coordinate ({})",
                    spec.coordinates.join(", ")
                ),
            ));
        };
        if q_force[i] != zero {
            return Err(EquationError::invalid(
                field,
                src.len(),
                format!("a second force on `{name}`"),
            ));
        }
        q_force[i] = b.expr(&field, src)?;
    }
    let time_derivative = {
        let one = b.graph.constant(1.0);
        let mut s = vec![(0, one)];
        s.extend((0..n).map(|k| (var(1 + k), b.graph.var(var(1 + n + k)))));
        s
    };
    let g = &mut b.graph;
    let p: Vec<Id> = (0..n)
        .map(|j| g.derivative(t_kin, var(1 + n + j)))
        .collect();
    let mut mass = Vec::with_capacity(n * (n + 1) / 2);
    for i in 0..n {
        for (j, &pj) in p.iter().enumerate().take(i + 1) {
            let mij = g.derivative(pj, var(1 + n + i));
            if let Some(v) = g.variables(&[mij]).into_iter().find_map(velocity) {
                let (qi, qj) = (&spec.coordinates[i], &spec.coordinates[j]);
                return Err(EquationError::NotQuadratic {
                    field: "kinetic".into(),
                    offset: 0,
                    len: spec.kinetic.len(),
                    message: format!(
                        "M[{i}][{j}] = ∂²T/∂{qi}_dot∂{qj}_dot depends on `{v}`: the kinetic \
                         energy must be quadratic in the velocities"
                    ),
                });
            }
            mass.push(mij);
        }
    }
    let mut bias = Vec::with_capacity(n);
    for (j, &pj) in p.iter().enumerate() {
        // h_j = d/dt(∂T/∂q̇_j) without the q̈ terms, − ∂T/∂q_j + ∂U/∂q_j
        let dp = g.directional(pj, &time_derivative);
        let dt_q = g.derivative(t_kin, var(1 + j));
        let du_q = g.derivative(u_pot, var(1 + j));
        let a = g.sub(dp, dt_q);
        bias.push(g.add(a, du_q));
    }
    Ok(Derived {
        graph: b.graph,
        mass,
        bias,
        forces: q_force,
        kinetic: t_kin,
        potential: u_pot,
        actuated,
        unactuated,
    })
}

impl LagrangianPlant {
    /// Parses, checks and differentiates the spec, and compiles the plant.
    pub fn new(spec: &LagrangianSpec) -> Result<Self, EquationError> {
        let d = derive(spec, Parameters::Constants)?;
        let n = spec.coordinates.len();
        let mut outputs = d.mass.clone();
        outputs.extend_from_slice(&d.bias);
        outputs.extend_from_slice(&d.forces);
        let dynamics = Tape::compile(&d.graph, &outputs, 1 + 2 * n);
        let energies = Tape::compile(&d.graph, &[d.kinetic, d.potential], 1 + 2 * n);
        Ok(Self {
            name: spec.name.clone(),
            coordinates: spec.coordinates.clone(),
            actuated: d.actuated,
            unactuated: d.unactuated,
            scratch: Mutex::new(Self::new_scratch(&dynamics, n)),
            dynamics,
            energies,
        })
    }

    fn new_scratch(dynamics: &Tape, n: usize) -> Scratch {
        Scratch {
            ws: dynamics.workspace(),
            m: vec![0.0; n * n],
            f: vec![0.0; n],
            acc: vec![0.0; n],
            muu: vec![0.0; n * n],
            bu: vec![0.0; n],
        }
    }

    /// The coordinate names q, in state order.
    pub fn coordinates(&self) -> &[String] {
        &self.coordinates
    }

    /// State indices of the actuated coordinates, in control-input order.
    pub fn actuated(&self) -> &[usize] {
        &self.actuated
    }

    /// Instructions one evaluation of M, h and Q executes (the cost of one [`Plant::rhs`]
    /// besides the n×n Cholesky solve).
    pub fn instructions(&self) -> usize {
        self.dynamics.len()
    }

    fn nq(&self) -> usize {
        self.coordinates.len()
    }

    /// Evaluates M (lower triangle into `m`) and Q − h (into `f`) at (t, x).
    fn evaluate(&self, t: f64, x: &[f64], sc: &mut Scratch) {
        let n = self.nq();
        sc.ws[0] = t;
        sc.ws[1..=2 * n].copy_from_slice(x);
        self.dynamics.eval(&mut sc.ws);
        for i in 0..n {
            for j in 0..=i {
                sc.m[i * n + j] = self.dynamics.output(&sc.ws, packed(i, j));
            }
        }
        let off = n * (n + 1) / 2;
        for j in 0..n {
            let h = self.dynamics.output(&sc.ws, off + j);
            let q = self.dynamics.output(&sc.ws, off + n + j);
            sc.f[j] = q - h;
        }
    }

    /// M(q), h(q, q̇) (without the forces Q) and the energies T, U at (q, q̇), for
    /// `lacs model inspect` ([`Inspection`]; `h` excludes Q, evaluated at t = 0).
    pub fn inspect(&self, q: &[f64], qd: &[f64]) -> Result<Inspection, PlantError> {
        let n = self.nq();
        check_len("q", q.len(), n)?;
        check_len("qd", qd.len(), n)?;
        let mut ws = self.dynamics.workspace();
        ws[1..=n].copy_from_slice(q);
        ws[n + 1..=2 * n].copy_from_slice(qd);
        self.dynamics.eval(&mut ws);
        let m = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| self.dynamics.output(&ws, packed(i.max(j), i.min(j))))
                    .collect()
            })
            .collect();
        let off = n * (n + 1) / 2;
        let h = (0..n).map(|j| self.dynamics.output(&ws, off + j)).collect();
        let e = self.energy_at(&ws[..=2 * n]);
        Ok(Inspection {
            coordinates: self.coordinates.clone(),
            m,
            h,
            kinetic_energy: e.kinetic,
            potential_energy: e.gravity,
        })
    }

    /// T and U at the inputs [t, q, q̇].
    fn energy_at(&self, inputs: &[f64]) -> Energy {
        let mut ws = self.energies.workspace();
        ws[..inputs.len()].copy_from_slice(inputs);
        self.energies.eval(&mut ws);
        Energy {
            kinetic: self.energies.output(&ws, 0),
            gravity: self.energies.output(&ws, 1),
            platform: 0.0,
        }
    }

    /// The energies at state x = [q | q̇] (time 0): `kinetic` = T, `gravity` = the whole
    /// potential U of the spec (whatever it contains), `platform` = 0 (the forces Q have no
    /// potential here).
    pub fn energy(&self, x: &[f64]) -> Result<Energy, PlantError> {
        let n = self.nq();
        check_len("x", x.len(), 2 * n)?;
        let mut inputs = vec![0.0; 1 + 2 * n];
        inputs[1..].copy_from_slice(x);
        Ok(self.energy_at(&inputs))
    }
}

impl Plant for LagrangianPlant {
    fn name(&self) -> &str {
        &self.name
    }

    fn state_dim(&self) -> usize {
        2 * self.nq()
    }

    fn input_dim(&self) -> usize {
        self.actuated.len()
    }

    /// The coordinate names, then the same with `_dot` (no units are known).
    fn state_names(&self) -> Vec<String> {
        let vel = self.coordinates.iter().map(|c| format!("{c}_dot"));
        self.coordinates.iter().cloned().chain(vel).collect()
    }

    fn measurement(&self) -> Measurement {
        let n = self.nq();
        Measurement::Lagrangian {
            channels: self
                .actuated
                .iter()
                .map(|&i| Channel::Position { q: i, qd: n + i })
                .collect(),
        }
    }

    /// ẋ = [q̇ | M⁻¹(Q + B u − h)] (2.92); NaN on wrong lengths or a matrix M that is not
    /// positive definite.
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let n = self.nq();
        if x.len() != 2 * n || u.len() != self.actuated.len() || dx.len() != 2 * n {
            dx.fill(f64::NAN);
            return;
        }
        let mut guard = lock(&self.scratch);
        let sc = &mut *guard;
        self.evaluate(t, x, sc);
        for (&i, &ui) in self.actuated.iter().zip(u) {
            sc.f[i] += ui;
        }
        if !cholesky(&mut sc.m, n) {
            dx.fill(f64::NAN);
            return;
        }
        cholesky_solve(&sc.m, n, &mut sc.f);
        dx[..n].copy_from_slice(&x[n..]);
        dx[n..].copy_from_slice(&sc.f);
    }

    /// Collocated partial feedback linearisation, as for the built-in arms: with q̈_a =
    /// `accel`, the unactuated rows M_ua q̈_a + M_uu q̈_u = (Q − h)_u give q̈_u, and the
    /// actuated rows give u = M_a· q̈ − (Q − h)_a.
    fn model_torque(
        &self,
        t: f64,
        x: &[f64],
        accel: &[f64],
        u: &mut [f64],
    ) -> Result<(), PlantError> {
        let n = self.nq();
        check_len("x", x.len(), 2 * n)?;
        check_len("accel", accel.len(), self.actuated.len())?;
        check_len("u", u.len(), self.actuated.len())?;
        let mut guard = lock(&self.scratch);
        let sc = &mut *guard;
        self.evaluate(t, x, sc);
        let at = |m: &[f64], i: usize, j: usize| m[i.max(j) * n + i.min(j)];
        for (k, &a) in self.actuated.iter().enumerate() {
            sc.acc[a] = accel[k];
        }
        let nu = self.unactuated.len();
        for (r, &ur) in self.unactuated.iter().enumerate() {
            let coupling: f64 = self
                .actuated
                .iter()
                .map(|&a| at(&sc.m, ur, a) * sc.acc[a])
                .sum();
            sc.bu[r] = sc.f[ur] - coupling;
            for (c, &uc) in self.unactuated.iter().enumerate() {
                sc.muu[r * nu + c] = at(&sc.m, ur, uc);
            }
        }
        if nu > 0 {
            if !cholesky(&mut sc.muu[..nu * nu], nu) {
                return Err(PlantError::Singular(
                    "the unactuated block of M is not positive definite",
                ));
            }
            cholesky_solve(&sc.muu[..nu * nu], nu, &mut sc.bu[..nu]);
        }
        for (r, &ur) in self.unactuated.iter().enumerate() {
            sc.acc[ur] = sc.bu[r];
        }
        for (k, &a) in self.actuated.iter().enumerate() {
            let row: f64 = (0..n).map(|j| at(&sc.m, a, j) * sc.acc[j]).sum();
            u[k] = row - sc.f[a];
        }
        if u.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(PlantError::Singular("non-finite torque"))
        }
    }
    fn inspect(&self, q: &[f64], qd: &[f64]) -> Result<Inspection, PlantError> {
        LagrangianPlant::inspect(self, q, qd)
    }
}
