//! The machinery shared by the multibody plants: mounting arm models on a platform (fixed base,
//! ship, rover), the coordinate permutation between the multibody tree order (platform first)
//! and the order the plants expose (arm coordinates first, as in SPEC 2.1), and the two
//! right-hand-side cores — unconstrained ([`TreeCore`]) and with the rover's no-side-slip
//! constraint ([`RoverCore`]).
//!
//! Scratch space: [`crate::Plant::rhs`] takes `&self` and the trait requires `Send + Sync`, so
//! each core keeps its multibody [`Data`] and buffers in a `std::sync::Mutex`. An uncontended
//! lock costs a few tens of nanoseconds (see the crate's benchmark), and clones get their own
//! scratch, so parallel sweeps should clone the plant per worker rather than share one.
//!
//! The rover's reduction Sᵀ M S ẇ = Sᵀ(τ − h − M Ṡ w) is written out here rather than taken
//! from `lacs_multibody::constrained_forward_dynamics`: that general path forms M S and Sᵀ(M S)
//! with dense products, which nalgebra hands to `matrixmultiply` from 7 coordinates on (an arm
//! with three joints), and that allocates a packing buffer per call. The no-side-slip S(q) is
//! the identity except for the one column of s (cos φ_h, sin φ_h in x_v, y_v), so the reduction
//! is a few loops and a k×k Cholesky factorisation in preallocated buffers.

use std::sync::{Mutex, MutexGuard};

use lacs_multibody::{
    BodyInertia, Data, ForceModel, ForceTerm, JointKind, Model, ModelBuilder, Se3, TimeFunction,
    WORLD, bias_forces, crba, forward_dynamics_forced, kinetic_energy, potential_energy,
};
use nalgebra::{Matrix3, Vector3};

use crate::error::{PlantError, check_len};
use crate::inspect::{Energy, Inspection};
use crate::rover::RoverPlatform;
use crate::ship_arms::ShipParams;
use crate::{Channel, Measurement};

/// Locks a scratch mutex; a poisoned lock (a panic elsewhere while it was held) still holds a
/// usable workspace, because every call overwrites what it reads.
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// Per-call workspace in multibody (tree) coordinate order.
#[derive(Clone, Debug)]
struct Scratch {
    data: Data,
    q: Vec<f64>,
    qd: Vec<f64>,
    tau: Vec<f64>,
    /// Computed torque: accelerations of every coordinate (multibody order).
    acc: Vec<f64>,
    /// Computed torque: the unactuated block of M (row-major), then its Cholesky factor.
    muu: Vec<f64>,
    /// Computed torque: right-hand side, then the unactuated accelerations.
    bu: Vec<f64>,
    /// Generated dynamics: τ + Q, then q̈ (plant order).
    force: Vec<f64>,
}

impl Scratch {
    fn new(model: &Model) -> Self {
        let n = model.nv();
        Self {
            data: Data::new(model),
            q: vec![0.0; n],
            qd: vec![0.0; n],
            tau: vec![0.0; n],
            acc: vec![0.0; n],
            muu: vec![0.0; n * n],
            bu: vec![0.0; n],
            force: vec![0.0; n],
        }
    }
}

/// `accelerations(c, t, q, q̇, f)` of [`GeneratedDynamics`].
pub(crate) type Accelerations = fn(&[f64], f64, &[f64], &[f64], &mut [f64]) -> bool;

/// Forward dynamics of a plant of fixed structure from generated straight-line M(q) and
/// h(q, q̇) (see `crate::generated`), in plant coordinate order.
#[derive(Clone, Debug)]
pub(crate) struct GeneratedDynamics {
    /// The values of the generated `hoisted(p)` for the plant's parameters.
    pub hoisted: Vec<f64>,
    /// `accelerations(c, t, q, q̇, f)`: on entry f = τ + Q, on return q̈ = M⁻¹(f − h); false
    /// if M is not positive definite.
    pub accelerations: Accelerations,
}

/// "rad" for revolute coordinates, "m" for prismatic ones.
fn units(model: &Model) -> Vec<&'static str> {
    (0..model.nv())
        .map(|i| {
            let prismatic = model
                .coordinate_body(i)
                .and_then(|b| model.body(b))
                .is_some_and(|b| matches!(b.joint(), JointKind::Prismatic { .. }));
            if prismatic { "m" } else { "rad" }
        })
        .collect()
}

/// Model indices of the named coordinates, in the given order.
fn indices(model: &Model, names: &[String]) -> Result<Vec<usize>, PlantError> {
    names
        .iter()
        .map(|n| model.coordinate_index(n).map_err(PlantError::from))
        .collect()
}

/// Elastic and constant-force potential of the platform forces: Σ ½ k (q − rest)² over the
/// springs, minus Σ F q over the constant forces (the buoyancy). Time-varying forcing and dampers
/// are not conservative and do not enter.
fn platform_potential(forces: &ForceModel, q: &[f64]) -> f64 {
    forces
        .terms()
        .iter()
        .map(|term| match term {
            ForceTerm::Spring {
                coordinate,
                stiffness,
                rest,
            } => 0.5 * stiffness * (q[*coordinate] - rest).powi(2),
            ForceTerm::Time {
                coordinate,
                function: TimeFunction::Constant(f),
            } => -f * q[*coordinate],
            _ => 0.0,
        })
        .sum()
}

/// M(q) and h(q, q̇) with gravity only, permuted to plant order.
fn inspect_model(
    model: &Model,
    to_model: &[usize],
    names: &[String],
    q: &[f64],
    qd: &[f64],
) -> Result<Inspection, PlantError> {
    let n = to_model.len();
    check_len("q", q.len(), n)?;
    check_len("qd", qd.len(), n)?;
    let mut qm = vec![0.0; n];
    let mut qdm = vec![0.0; n];
    for (i, &m) in to_model.iter().enumerate() {
        qm[m] = q[i];
        qdm[m] = qd[i];
    }
    let mut data = Data::new(model);
    let h_m = bias_forces(model, &mut data, &qm, &qdm)?.to_vec();
    let m_m = crba(model, &mut data, &qm)?.clone();
    let kinetic_energy = kinetic_energy(model, &mut data, &qm, &qdm)?;
    let potential_energy = potential_energy(model, &mut data, &qm)?;
    Ok(Inspection {
        coordinates: names.to_vec(),
        m: (0..n)
            .map(|i| (0..n).map(|j| m_m[(to_model[i], to_model[j])]).collect())
            .collect(),
        h: to_model.iter().map(|&m| h_m[m]).collect(),
        kinetic_energy,
        potential_energy,
    })
}

/// An unconstrained multibody plant: state [q | q̇] in plant order, the first `n_act`
/// coordinates actuated (u is added to their generalised forces), platform forces from a
/// [`ForceModel`].
#[derive(Debug)]
pub(crate) struct TreeCore {
    name: String,
    model: Model,
    forces: ForceModel,
    /// `to_model[i]` = multibody index of plant coordinate i.
    to_model: Vec<usize>,
    names: Vec<String>,
    units: Vec<&'static str>,
    n_act: usize,
    /// M and h from generated code instead of the multibody algorithms, if set.
    generated: Option<GeneratedDynamics>,
    scratch: Mutex<Scratch>,
}

impl Clone for TreeCore {
    fn clone(&self) -> Self {
        Self {
            name: self.name.clone(),
            model: self.model.clone(),
            forces: self.forces.clone(),
            to_model: self.to_model.clone(),
            names: self.names.clone(),
            units: self.units.clone(),
            n_act: self.n_act,
            generated: self.generated.clone(),
            scratch: Mutex::new(Scratch::new(&self.model)),
        }
    }
}

impl TreeCore {
    /// `order` lists every coordinate name of `model` in plant order, actuated ones first.
    pub(crate) fn new(
        name: String,
        model: Model,
        forces: ForceModel,
        order: Vec<String>,
        n_act: usize,
    ) -> Result<Self, PlantError> {
        check_len("plant coordinate order", order.len(), model.nv())?;
        let to_model = indices(&model, &order)?;
        let all = units(&model);
        let units = to_model.iter().map(|&m| all[m]).collect();
        Ok(Self {
            name,
            scratch: Mutex::new(Scratch::new(&model)),
            model,
            forces,
            to_model,
            names: order,
            units,
            n_act,
            generated: None,
        })
    }

    /// Evaluates M and h by `generated` from now on in [`TreeCore::rhs`] (the multibody model
    /// stays in use for everything else, and in [`TreeCore::rhs_multibody`]).
    pub(crate) fn set_generated(&mut self, generated: GeneratedDynamics) {
        self.generated = Some(generated);
    }

    pub(crate) fn name(&self) -> &str {
        &self.name
    }

    pub(crate) fn model(&self) -> &Model {
        &self.model
    }

    pub(crate) fn coordinates(&self) -> &[String] {
        &self.names
    }

    pub(crate) fn nq(&self) -> usize {
        self.to_model.len()
    }

    pub(crate) fn state_dim(&self) -> usize {
        2 * self.nq()
    }

    pub(crate) fn input_dim(&self) -> usize {
        self.n_act
    }

    pub(crate) fn state_names(&self) -> Vec<String> {
        let pos = self
            .names
            .iter()
            .zip(&self.units)
            .map(|(n, u)| format!("{n}_{u}"));
        let vel = self
            .names
            .iter()
            .zip(&self.units)
            .map(|(n, u)| format!("{n}_dot_{u}_s"));
        pos.chain(vel).collect()
    }

    pub(crate) fn measurement(&self) -> Measurement {
        let n = self.nq();
        Measurement::Lagrangian {
            channels: (0..self.n_act)
                .map(|i| Channel::Position { q: i, qd: n + i })
                .collect(),
        }
    }

    /// ẋ = [q̇ | M⁻¹(τ + Q_platform(t, q, q̇) − h)]; NaN on wrong lengths or a singular M.
    /// M and h come from the generated code if the plant has it, else from the multibody
    /// algorithms ([`TreeCore::rhs_multibody`]).
    pub(crate) fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        match &self.generated {
            Some(g) => self.rhs_generated(g, t, x, u, dx),
            None => self.rhs_multibody(t, x, u, dx),
        }
    }

    /// The state x = (q, q̇) and the inputs u of the plant's coordinate order in the multibody
    /// model's order: q, q̇, and τ with the actuated joints' entries set from u, the rest zero.
    fn to_model_order(&self, x: &[f64], u: &[f64], q: &mut [f64], qd: &mut [f64], tau: &mut [f64]) {
        let n = self.nq();
        for (i, &m) in self.to_model.iter().enumerate() {
            q[m] = x[i];
            qd[m] = x[n + i];
            tau[m] = 0.0;
        }
        for (k, &uk) in u.iter().enumerate() {
            tau[self.to_model[k]] = uk;
        }
    }

    /// [`TreeCore::rhs`] with M and h from generated code: the platform forces Q from the
    /// force model (multibody order, permuted), then the generated accelerations.
    fn rhs_generated(&self, g: &GeneratedDynamics, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let n = self.nq();
        if x.len() != 2 * n || u.len() != self.n_act || dx.len() != 2 * n {
            dx.fill(f64::NAN);
            return;
        }
        let mut guard = lock(&self.scratch);
        let Scratch {
            q, qd, tau, force, ..
        } = &mut *guard;
        self.to_model_order(x, u, q, qd, tau);
        if self.forces.add_to(t, q, qd, tau).is_err() {
            dx.fill(f64::NAN);
            return;
        }
        for (f, &m) in force.iter_mut().zip(&self.to_model) {
            *f = tau[m];
        }
        if !(g.accelerations)(&g.hoisted, t, &x[..n], &x[n..], force) {
            dx.fill(f64::NAN);
            return;
        }
        dx[..n].copy_from_slice(&x[n..]);
        dx[n..].copy_from_slice(force);
    }

    /// [`TreeCore::rhs`] by the multibody algorithms (CRBA, RNEA and a sparse Lᵀ L solve),
    /// whatever the plant's generated code.
    pub(crate) fn rhs_multibody(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let n = self.nq();
        if x.len() != 2 * n || u.len() != self.n_act || dx.len() != 2 * n {
            dx.fill(f64::NAN);
            return;
        }
        let mut guard = lock(&self.scratch);
        let Scratch {
            data, q, qd, tau, ..
        } = &mut *guard;
        self.to_model_order(x, u, q, qd, tau);
        match forward_dynamics_forced(&self.model, data, &self.forces, t, q, qd, tau) {
            Ok(qdd) => {
                dx[..n].copy_from_slice(&x[n..]);
                for (i, &m) in self.to_model.iter().enumerate() {
                    dx[n + i] = qdd[m];
                }
            }
            Err(_) => dx.fill(f64::NAN),
        }
    }

    /// Computed torque (collocated partial feedback linearisation): with q̈_a = `accel`, the
    /// unactuated rows M_ua q̈_a + M_uu q̈_u = Q_u − h_u give q̈_u, and the actuated rows give
    /// u = M_aa q̈_a + M_au q̈_u + h_a − Q_a, where Q holds the platform forces at (t, q, q̇).
    pub(crate) fn model_torque(
        &self,
        t: f64,
        x: &[f64],
        accel: &[f64],
        u: &mut [f64],
    ) -> Result<(), PlantError> {
        let n = self.nq();
        check_len("x", x.len(), 2 * n)?;
        check_len("accel", accel.len(), self.n_act)?;
        check_len("u", u.len(), self.n_act)?;
        let mut guard = lock(&self.scratch);
        let Scratch {
            data,
            q,
            qd,
            tau,
            acc,
            muu,
            bu,
            ..
        } = &mut *guard;
        for (i, &m) in self.to_model.iter().enumerate() {
            q[m] = x[i];
            qd[m] = x[n + i];
        }
        // tau := Q − h (platform forces minus bias forces), multibody order.
        tau.fill(0.0);
        self.forces.add_to(t, q, qd, tau)?;
        let h = bias_forces(&self.model, data, q, qd)?;
        for (f, hi) in tau.iter_mut().zip(h) {
            *f -= hi;
        }
        let m = crba(&self.model, data, q)?;
        let (act, un) = self.to_model.split_at(self.n_act);
        let nu = un.len();
        for (k, &a) in act.iter().enumerate() {
            acc[a] = accel[k];
        }
        for (r, &ur) in un.iter().enumerate() {
            let coupling: f64 = act.iter().map(|&a| m[(ur, a)] * acc[a]).sum();
            bu[r] = tau[ur] - coupling;
            for (c, &uc) in un.iter().enumerate() {
                muu[r * nu + c] = m[(ur, uc)];
            }
        }
        if nu > 0 {
            if !cholesky(&mut muu[..nu * nu], nu) {
                return Err(PlantError::Singular(
                    "the unactuated block of M is not positive definite",
                ));
            }
            cholesky_solve(&muu[..nu * nu], nu, &mut bu[..nu]);
        }
        for (r, &ur) in un.iter().enumerate() {
            acc[ur] = bu[r];
        }
        for (k, &a) in act.iter().enumerate() {
            let row: f64 = (0..n).map(|j| m[(a, j)] * acc[j]).sum();
            u[k] = row - tau[a];
        }
        if u.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(PlantError::Singular("non-finite torque"))
        }
    }

    pub(crate) fn inspect(&self, q: &[f64], qd: &[f64]) -> Result<Inspection, PlantError> {
        inspect_model(&self.model, &self.to_model, &self.names, q, qd)
    }

    pub(crate) fn energy(&self, x: &[f64]) -> Result<Energy, PlantError> {
        let n = self.nq();
        check_len("x", x.len(), 2 * n)?;
        let mut qm = vec![0.0; n];
        let mut qdm = vec![0.0; n];
        for (i, &m) in self.to_model.iter().enumerate() {
            qm[m] = x[i];
            qdm[m] = x[n + i];
        }
        let mut data = Data::new(&self.model);
        Ok(Energy {
            kinetic: kinetic_energy(&self.model, &mut data, &qm, &qdm)?,
            gravity: potential_energy(&self.model, &mut data, &qm)?,
            platform: platform_potential(&self.forces, &qm),
        })
    }
}

/// The coordinate names of a sub-model, prefixed, in the order `order` (names without prefix).
fn prefixed(prefix: &str, order: &[String]) -> Vec<String> {
    order.iter().map(|n| format!("{prefix}{n}")).collect()
}

/// One arm to mount: its fixed-base model, the order its coordinates appear in the plant, the
/// name prefix, and (on a ship) d_A, the offset of joint A along b1 from the ship's centre of mass.
pub(crate) struct ArmMount<'a> {
    pub model: &'a Model,
    pub order: Vec<String>,
    pub prefix: String,
    pub d_a: f64,
}

/// Fixed base: the arm's root at the world origin, gravity (0, 0, −g).
pub(crate) fn fixed_base(name: String, arm: &ArmMount<'_>, g: f64) -> Result<TreeCore, PlantError> {
    let mut b = ModelBuilder::new().gravity(Vector3::new(0.0, 0.0, -g));
    b.attach(WORLD, Se3::identity(), arm.model, &arm.prefix)?;
    let model = b.build();
    let forces = ForceModel::new(&model);
    let order = prefixed(&arm.prefix, &arm.order);
    let n_act = order.len();
    TreeCore::new(name, model, forces, order, n_act)
}

/// The ship of SPEC 2.1 / Sec 6.9 carrying `arms`: surge x_b along w1 and heave z_b along w3
/// (massless prismatic frames), roll φ_b about w2 carrying the hull (mass m_ship at the origin,
/// moment J_ship about w2; the moments about the other axes never act, since the ship moves in
/// the w1–w3 plane). Each arm's joint A is at d_A b1. Sea forces (2.92)–(2.93):
/// −K q_u − C q̇_u + D_uu(t) on (φ_b, x_b, z_b), springs about 0, plus a constant buoyancy
/// (m_ship + arms) g on z_b so that z_b = 0 is the floating equilibrium.
/// Plant order: [arm 1 …, arm N …, phi_b, x_b, z_b].
pub(crate) fn ship_base(
    name: String,
    arms: &[ArmMount<'_>],
    ship: &ShipParams,
    g: f64,
) -> Result<TreeCore, PlantError> {
    ship.validate()?;
    let mut b = ModelBuilder::new().gravity(Vector3::new(0.0, 0.0, -g));
    let x = b.add_prismatic(
        "x_b",
        WORLD,
        Se3::identity(),
        Vector3::x(),
        BodyInertia::zero(),
    )?;
    let z = b.add_prismatic("z_b", x, Se3::identity(), Vector3::z(), BodyInertia::zero())?;
    let j = ship.roll_inertia;
    let hull = b.add_revolute(
        "phi_b",
        z,
        Se3::identity(),
        Vector3::y(),
        BodyInertia::new(
            ship.mass,
            Vector3::zeros(),
            Matrix3::from_diagonal(&Vector3::new(j, j, j)),
        ),
    )?;
    let mut order = Vec::new();
    for arm in arms {
        b.attach(
            hull,
            Se3::translation(Vector3::new(arm.d_a, 0.0, 0.0)),
            arm.model,
            &arm.prefix,
        )?;
        order.extend(prefixed(&arm.prefix, &arm.order));
    }
    let n_act = order.len();
    order.extend(["phi_b", "x_b", "z_b"].map(String::from));
    let model = b.build();
    let (iphi, ix, iz) = (
        model.coordinate_index("phi_b")?,
        model.coordinate_index("x_b")?,
        model.coordinate_index("z_b")?,
    );
    let mut forces = ForceModel::new(&model);
    let per_dof = [
        (iphi, ship.k_phi, ship.c_phi, &ship.sea[0]),
        (ix, ship.k_x, ship.c_x, &ship.sea[1]),
        (iz, ship.k_z, ship.c_z, &ship.sea[2]),
    ];
    for (i, k, c, d) in per_dof {
        if k != 0.0 {
            forces = forces.spring(i, k, 0.0)?;
        }
        if c != 0.0 {
            forces = forces.damper(i, c)?;
        }
        if !matches!(d, TimeFunction::Constant(v) if *v == 0.0) {
            forces = forces.time_force(i, d.clone())?;
        }
    }
    if ship.buoyancy {
        forces = forces.time_force(iz, TimeFunction::Constant(model.total_mass() * g))?;
    }
    TreeCore::new(name, model, forces, order, n_act)
}

/// The rover's no-side-slip map q̇ = S(q) w (2.98) in multibody order
/// [x_v, y_v, phi_h, phi_p, arm …], with w = [arm rates …, φ̇_p, s, φ̇_h]:
/// ẋ_v = s cos φ_h, ẏ_v = s sin φ_h, the other rates passed through.
#[derive(Clone, Debug)]
struct NoSideSlip {
    /// Multibody index of arm rate k of w.
    arm_to_model: Vec<usize>,
}

const X_V: usize = 0;
const Y_V: usize = 1;
const PHI_H: usize = 2;
const PHI_P: usize = 3;

impl NoSideSlip {
    fn na(&self) -> usize {
        self.arm_to_model.len()
    }

    /// Full multibody rates q̇ = S(q) w.
    fn rates(&self, q: &[f64], w: &[f64], qd: &mut [f64]) {
        let na = self.na();
        for (k, &m) in self.arm_to_model.iter().enumerate() {
            qd[m] = w[k];
        }
        let (sn, cs) = q[PHI_H].sin_cos();
        qd[PHI_P] = w[na];
        qd[X_V] = cs * w[na + 1];
        qd[Y_V] = sn * w[na + 1];
        qd[PHI_H] = w[na + 2];
    }
}

/// Cholesky factorisation A = L Lᵀ in place (row-major k×k, lower triangle used); false if A
/// is not positive definite.
pub(crate) fn cholesky(a: &mut [f64], k: usize) -> bool {
    for j in 0..k {
        let mut d = a[j * k + j];
        for p in 0..j {
            d -= a[j * k + p] * a[j * k + p];
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        a[j * k + j] = d;
        for i in j + 1..k {
            let mut v = a[i * k + j];
            for p in 0..j {
                v -= a[i * k + p] * a[j * k + p];
            }
            a[i * k + j] = v / d;
        }
    }
    true
}

/// Solves L Lᵀ x = b in place with the factor from [`cholesky`].
pub(crate) fn cholesky_solve(l: &[f64], k: usize, b: &mut [f64]) {
    for i in 0..k {
        let mut v = b[i];
        for p in 0..i {
            v -= l[i * k + p] * b[p];
        }
        b[i] = v / l[i * k + i];
    }
    for i in (0..k).rev() {
        let mut v = b[i];
        for p in i + 1..k {
            v -= l[p * k + i] * b[p];
        }
        b[i] = v / l[i * k + i];
    }
}

impl NoSideSlip {
    /// Column `a` of S(q) as up to two (multibody index, coefficient) entries.
    fn column(&self, a: usize, sn: f64, cs: f64) -> ([(usize, f64); 2], usize) {
        let na = self.na();
        if a < na {
            ([(self.arm_to_model[a], 1.0), (0, 0.0)], 1)
        } else if a == na {
            ([(PHI_P, 1.0), (0, 0.0)], 1)
        } else if a == na + 1 {
            ([(X_V, cs), (Y_V, sn)], 2)
        } else {
            ([(PHI_H, 1.0), (0, 0.0)], 1)
        }
    }
}

#[derive(Clone, Debug)]
struct RoverScratch {
    tree: Scratch,
    /// h(q, q̇) (multibody order).
    h: Vec<f64>,
    /// τ − h − M Ṡ w (multibody order).
    f: Vec<f64>,
    /// Sᵀ M S, then its Cholesky factor (k×k row-major).
    mr: Vec<f64>,
    /// Sᵀ f, then ẇ.
    wd: Vec<f64>,
    /// Computed torque: ẇ.
    acc: Vec<f64>,
}

impl RoverScratch {
    fn new(model: &Model, k: usize) -> Self {
        let n = model.nv();
        Self {
            tree: Scratch::new(model),
            h: vec![0.0; n],
            f: vec![0.0; n],
            mr: vec![0.0; k * k],
            wd: vec![0.0; k],
            acc: vec![0.0; k],
        }
    }
}

/// The rover plant core: state [q | w], q = [arm …, phi_p, phi_h, x_v, y_v],
/// w = [arm rates …, φ̇_p, s, φ̇_h]; inputs [arm torques …, u_h, u_s] where u_h is the yaw
/// torque (conjugate to φ̇_h) and u_s the drive force along b1 (conjugate to s).
#[derive(Debug)]
pub(crate) struct RoverCore {
    name: String,
    model: Model,
    forces: ForceModel,
    map: NoSideSlip,
    to_model: Vec<usize>,
    names: Vec<String>,
    units: Vec<&'static str>,
    scratch: Mutex<RoverScratch>,
}

impl Clone for RoverCore {
    fn clone(&self) -> Self {
        Self {
            name: self.name.clone(),
            model: self.model.clone(),
            forces: self.forces.clone(),
            map: self.map.clone(),
            to_model: self.to_model.clone(),
            names: self.names.clone(),
            units: self.units.clone(),
            scratch: Mutex::new(RoverScratch::new(&self.model, self.map.na() + 3)),
        }
    }
}

/// The rover platform (SPEC 2.2) carrying `arm` at L_BA a1: x_v, y_v (massless prismatic
/// frames along w1, w2), heading φ_h about w3 (massless frame b), pitch φ_p about b2 carrying the
/// platform (mass m_p, principal moments about a1, a2, a3 at its centre of mass B). Suspension
/// −K_p φ_p − C_p φ̇_p + D(t) on φ_p.
pub(crate) fn rover_base(
    name: String,
    arm: &ArmMount<'_>,
    platform: &RoverPlatform,
    g: f64,
) -> Result<RoverCore, PlantError> {
    platform.validate()?;
    let mut b = ModelBuilder::new().gravity(Vector3::new(0.0, 0.0, -g));
    let x = b.add_prismatic(
        "x_v",
        WORLD,
        Se3::identity(),
        Vector3::x(),
        BodyInertia::zero(),
    )?;
    let y = b.add_prismatic("y_v", x, Se3::identity(), Vector3::y(), BodyInertia::zero())?;
    let h = b.add_revolute(
        "phi_h",
        y,
        Se3::identity(),
        Vector3::z(),
        BodyInertia::zero(),
    )?;
    let p = b.add_revolute(
        "phi_p",
        h,
        Se3::identity(),
        Vector3::y(),
        BodyInertia::new(
            platform.mass,
            Vector3::zeros(),
            Matrix3::from_diagonal(&Vector3::from(platform.inertia)),
        ),
    )?;
    b.attach(
        p,
        Se3::translation(Vector3::new(platform.l_ba, 0.0, 0.0)),
        arm.model,
        &arm.prefix,
    )?;
    let model = b.build();
    let mut order = prefixed(&arm.prefix, &arm.order);
    let arm_to_model = indices(&model, &order)?;
    order.extend(["phi_p", "phi_h", "x_v", "y_v"].map(String::from));
    let to_model = indices(&model, &order)?;
    let mut forces = ForceModel::new(&model);
    if platform.k_p != 0.0 {
        forces = forces.spring(PHI_P, platform.k_p, 0.0)?;
    }
    if platform.c_p != 0.0 {
        forces = forces.damper(PHI_P, platform.c_p)?;
    }
    if !matches!(platform.pitch_disturbance, TimeFunction::Constant(v) if v == 0.0) {
        forces = forces.time_force(PHI_P, platform.pitch_disturbance.clone())?;
    }
    let map = NoSideSlip { arm_to_model };
    let all = units(&model);
    let units = to_model.iter().map(|&m| all[m]).collect();
    Ok(RoverCore {
        name,
        scratch: Mutex::new(RoverScratch::new(&model, map.na() + 3)),
        model,
        forces,
        map,
        to_model,
        names: order,
        units,
    })
}

impl RoverCore {
    pub(crate) fn name(&self) -> &str {
        &self.name
    }

    pub(crate) fn model(&self) -> &Model {
        &self.model
    }

    pub(crate) fn coordinates(&self) -> &[String] {
        &self.names
    }

    fn na(&self) -> usize {
        self.map.na()
    }

    pub(crate) fn nq(&self) -> usize {
        self.to_model.len()
    }

    pub(crate) fn state_dim(&self) -> usize {
        self.nq() + self.na() + 3
    }

    pub(crate) fn input_dim(&self) -> usize {
        self.na() + 2
    }

    pub(crate) fn state_names(&self) -> Vec<String> {
        let na = self.na();
        let mut out: Vec<String> = self
            .names
            .iter()
            .zip(&self.units)
            .map(|(n, u)| format!("{n}_{u}"))
            .collect();
        for k in 0..na {
            out.push(format!("{}_dot_{}_s", self.names[k], self.units[k]));
        }
        out.extend(["phi_p_dot_rad_s", "s_m_s", "phi_h_dot_rad_s"].map(String::from));
        out
    }

    pub(crate) fn measurement(&self) -> Measurement {
        let (na, nq) = (self.na(), self.nq());
        let mut channels: Vec<Channel> = (0..na)
            .map(|k| Channel::Position { q: k, qd: nq + k })
            .collect();
        channels.push(Channel::Position {
            q: na + 1,
            qd: nq + na + 2,
        });
        channels.push(Channel::Rate { v: nq + na + 1 });
        Measurement::Lagrangian { channels }
    }

    /// Fills the scratch with the reduced equations at (t, x) with inputs `u` (zero when
    /// `None`): `mr` = Sᵀ M S (lower triangle, row-major k×k), `wd` = Sᵀ(τ − h − M Ṡ w) (with the
    /// Ṡ w term that the printed (2.100) drops), `qd` = S w; false if the multibody layer refuses.
    fn reduce(&self, t: f64, x: &[f64], u: Option<&[f64]>, sc: &mut RoverScratch) -> bool {
        let (na, nq) = (self.na(), self.nq());
        let RoverScratch {
            tree, h, f, mr, wd, ..
        } = sc;
        let Scratch {
            data, q, qd, tau, ..
        } = tree;
        for (i, &m) in self.to_model.iter().enumerate() {
            q[m] = x[i];
        }
        let w = &x[nq..];
        self.map.rates(q, w, qd);
        tau.fill(0.0);
        let (sn, cs) = q[PHI_H].sin_cos();
        if let Some(u) = u {
            for k in 0..na {
                tau[self.to_model[k]] = u[k];
            }
            tau[PHI_H] += u[na];
            tau[X_V] += cs * u[na + 1];
            tau[Y_V] += sn * u[na + 1];
        }
        if self.forces.add_to(t, q, qd, tau).is_err() {
            return false;
        }
        match bias_forces(&self.model, data, q, qd) {
            Ok(b) => h.copy_from_slice(b),
            Err(_) => return false,
        }
        let Ok(m) = crba(&self.model, data, q) else {
            return false;
        };
        // Ṡ w is non-zero only in x_v, y_v: (−sin φ_h, cos φ_h) φ̇_h s.
        let (s, phid) = (w[na + 1], w[na + 2]);
        let (sdx, sdy) = (-sn * phid * s, cs * phid * s);
        for i in 0..nq {
            f[i] = tau[i] - h[i] - m[(i, X_V)] * sdx - m[(i, Y_V)] * sdy;
        }
        let k = na + 3;
        for a in 0..k {
            let (ca, la) = self.map.column(a, sn, cs);
            wd[a] = ca[..la].iter().map(|&(i, c)| c * f[i]).sum();
            for b in 0..=a {
                let (cb, lb) = self.map.column(b, sn, cs);
                let mut v = 0.0;
                for &(i, ci) in &ca[..la] {
                    for &(j, cj) in &cb[..lb] {
                        v += ci * cj * m[(i, j)];
                    }
                }
                mr[a * k + b] = v;
            }
        }
        true
    }

    /// ẋ = [q̇ = S(q) w | ẇ] from (2.98)–(2.100): Sᵀ M S ẇ = Sᵀ(τ − h − M Ṡ w) (with the Ṡ w
    /// term that the printed (2.100) drops); NaN on wrong lengths or a singular Sᵀ M S.
    pub(crate) fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let (na, nq, nx) = (self.na(), self.nq(), self.state_dim());
        if x.len() != nx || u.len() != self.input_dim() || dx.len() != nx {
            dx.fill(f64::NAN);
            return;
        }
        let mut guard = lock(&self.scratch);
        if !self.reduce(t, x, Some(u), &mut guard) {
            dx.fill(f64::NAN);
            return;
        }
        let RoverScratch { tree, mr, wd, .. } = &mut *guard;
        let k = na + 3;
        if !cholesky(mr, k) {
            dx.fill(f64::NAN);
            return;
        }
        cholesky_solve(mr, k, wd);
        for (i, &mi) in self.to_model.iter().enumerate() {
            dx[i] = tree.qd[mi];
        }
        dx[nq..].copy_from_slice(wd);
    }

    /// Index in w = [arm rates …, φ̇_p, s, φ̇_h] of the rate driven by input (and channel) j:
    /// the arm joints, then the heading (u_h, conjugate to φ̇_h) and the speed (u_s, to s).
    fn w_index(&self, j: usize) -> usize {
        let na = self.na();
        if j < na {
            j
        } else if j == na {
            na + 2
        } else {
            na + 1
        }
    }

    /// Computed torque on the reduced equations (2.100): with the actuated rates of w
    /// accelerating at `accel` (channel order: q̈ of each arm joint, φ̈_h, ṡ), the pitch row
    /// gives φ̈_p and the actuated rows give u = (Sᵀ M S ẇ − Sᵀ(Q − h − M Ṡ w)) on the actuated
    /// rates (Sᵀ B is the identity on them).
    pub(crate) fn model_torque(
        &self,
        t: f64,
        x: &[f64],
        accel: &[f64],
        u: &mut [f64],
    ) -> Result<(), PlantError> {
        let (na, ni) = (self.na(), self.input_dim());
        check_len("x", x.len(), self.state_dim())?;
        check_len("accel", accel.len(), ni)?;
        check_len("u", u.len(), ni)?;
        let mut guard = lock(&self.scratch);
        if !self.reduce(t, x, None, &mut guard) {
            return Err(PlantError::Singular(
                "the multibody model refused the state",
            ));
        }
        let RoverScratch { mr, wd, acc, .. } = &mut *guard;
        let k = na + 3;
        let at = |a: usize, b: usize| if a >= b { mr[a * k + b] } else { mr[b * k + a] };
        let pitch = na;
        let mut rhs = wd[pitch];
        for (j, &aj) in accel.iter().enumerate() {
            acc[self.w_index(j)] = aj;
            rhs -= at(pitch, self.w_index(j)) * aj;
        }
        let m_pp = at(pitch, pitch);
        if m_pp.is_nan() || m_pp <= 0.0 {
            return Err(PlantError::Singular("the pitch inertia is not positive"));
        }
        acc[pitch] = rhs / m_pp;
        for (j, uj) in u.iter_mut().enumerate() {
            let a = self.w_index(j);
            *uj = (0..k).map(|b| at(a, b) * acc[b]).sum::<f64>() - wd[a];
        }
        if u.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(PlantError::Singular("non-finite torque"))
        }
    }

    /// The unconstrained Lagrangian (2.97) in plant coordinate order: `qd` holds all six (or
    /// na + 4) coordinate rates.
    pub(crate) fn inspect(&self, q: &[f64], qd: &[f64]) -> Result<Inspection, PlantError> {
        inspect_model(&self.model, &self.to_model, &self.names, q, qd)
    }

    /// Coordinate rates q̇ = S(q) w (plant order) of a state x = [q | w].
    pub(crate) fn coordinate_rates(&self, x: &[f64]) -> Result<Vec<f64>, PlantError> {
        check_len("x", x.len(), self.state_dim())?;
        let n = self.nq();
        let mut qm = vec![0.0; n];
        for (i, &m) in self.to_model.iter().enumerate() {
            qm[m] = x[i];
        }
        let mut qdm = vec![0.0; n];
        self.map.rates(&qm, &x[n..], &mut qdm);
        Ok(self.to_model.iter().map(|&m| qdm[m]).collect())
    }

    pub(crate) fn energy(&self, x: &[f64]) -> Result<Energy, PlantError> {
        let qd = self.coordinate_rates(x)?;
        let n = self.nq();
        let mut qm = vec![0.0; n];
        let mut qdm = vec![0.0; n];
        for (i, &m) in self.to_model.iter().enumerate() {
            qm[m] = x[i];
            qdm[m] = qd[i];
        }
        let mut data = Data::new(&self.model);
        Ok(Energy {
            kinetic: kinetic_energy(&self.model, &mut data, &qm, &qdm)?,
            gravity: potential_energy(&self.model, &mut data, &qm)?,
            platform: platform_potential(&self.forces, &qm),
        })
    }
}

/// Implements [`crate::Plant`] for a plant whose `core` field (a [`TreeCore`] or [`RoverCore`])
/// carries the dynamics: every trait method forwards to the core's method of the same name.
macro_rules! plant_via_core {
    ($plant:ty) => {
        impl $crate::Plant for $plant {
            fn name(&self) -> &str {
                self.core.name()
            }
            fn state_dim(&self) -> usize {
                self.core.state_dim()
            }
            fn input_dim(&self) -> usize {
                self.core.input_dim()
            }
            fn state_names(&self) -> Vec<String> {
                self.core.state_names()
            }
            fn measurement(&self) -> $crate::Measurement {
                self.core.measurement()
            }
            fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
                self.core.rhs(t, x, u, dx)
            }
            fn model_torque(
                &self,
                t: f64,
                x: &[f64],
                accel: &[f64],
                u: &mut [f64],
            ) -> Result<(), $crate::error::PlantError> {
                self.core.model_torque(t, x, accel, u)
            }
            fn inspect(
                &self,
                q: &[f64],
                qd: &[f64],
            ) -> Result<$crate::inspect::Inspection, $crate::error::PlantError> {
                <$plant>::inspect(self, q, qd)
            }
        }
    };
}
pub(crate) use plant_via_core;
