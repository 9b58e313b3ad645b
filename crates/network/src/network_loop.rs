//! The networked closed loop as one DDE: one plant holding every robot (and the platform), one
//! adaptive controller per robot (own predictor (6.24), projection laws (6.22)–(6.23) and filter
//! (6.20)), per-robot running maxima ‖r_i,t‖∞, and delayed links read from the dense history.
//!
//! State layout: `[plant | controller 1 | … | controller N | m_1 … m_N]`. Each m_i is raised
//! only after accepted steps and every stage uses max(m_i, ‖r_i(stage)‖∞) (SPEC 1).
//!
//! Modes (robot i, S_i its in-neighbours, T_ij(t) the delay of link j → i):
//!
//! - [`Mode::Sync`]: r_i = (q̇_ai − q̇_d) + λ(q_ai − q_d) (6.2),
//!   u_i = u_i^ad + u_i^sync (6.19), u_i^sync = Σ_{j∈S_i}(r_j(t − T_ij) − r_i(t)) (6.13), with
//!   r_j(s) = r_j(0) for s < 0.
//! - [`Mode::SyncAlternate`]: as Sync with u_i = A_m,i r_i + u_i^ad + u_i^sync (6.123).
//! - [`Mode::Consensus`]: r_i = q̇_ai − Σ_{j∈S_i}(q_aj(t − T_ij) − q_ai(t)) (7.1), u_i = u_i^ad.
//! - [`Mode::Leader`]: as Consensus, and the leader adds −c(q_d − q_a,leader) to its r (7.35).
//!
//! The predictor of robot i is driven by u_i^ad + u_i^sync (6.24) — in the alternate design
//! without the A_m,i r_i term, which the predictor's own A_m r already models.
//!
//! A consensus r_i(t) needs delayed neighbour angles, which the after-step hook cannot read:
//! the loop keeps the delayed angles q_j(t − T_ij(t)) its most recent right-hand-side call read
//! from the history, and when that call was at the accepted time (every method evaluates at the
//! end of its step) the hook recomputes r_i from the accepted state with them and raises m_i.
//! The last call itself may be at another state — RODAS evaluates the end of the step at its
//! embedded solution — so its own ‖r_i‖∞ is not used.
//!
//! Stiffness: while an estimate θ̂_i or σ̂_i is inside its projection band with its update
//! pointing outwards, Proj (2.33) pulls it back with a radial mode of rate about
//! Γ·2yᵀθ̂/(2εθ_b − ε²), far faster than anything else in the loop. The loop hands exactly
//! these blocks to the integrator ([`DdeProblem::jacobian_estimate`]), so `lacs_dde`'s
//! Rosenbrock–W method treats them implicitly and integrates the rest explicitly.

use lacs_control::AdaptiveController;
use lacs_dde::{DdeProblem, History};
use lacs_plants::{Channel, Measurement, Plant};
use nalgebra::DMatrix;

use crate::error::NetworkError;
use crate::links::{Links, PreHistory};
use crate::reference::Trajectory;

/// Which networked controller runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// Tracking synchronisation (6.2), (6.13), (6.19)–(6.24).
    Sync,
    /// The alternate synchronisation design (6.123).
    SyncAlternate,
    /// Consensus without a desired trajectory (7.1).
    Consensus,
    /// Leader–follower consensus (7.35).
    Leader {
        /// The leader (0-based).
        leader: usize,
        /// Its tracking gain c.
        gain: f64,
    },
}

impl Mode {
    /// The mode's name in scenario files (`mode = …`).
    pub fn name(&self) -> &'static str {
        match self {
            Mode::Sync => "sync",
            Mode::SyncAlternate => "sync-alternate",
            Mode::Consensus => "consensus",
            Mode::Leader { .. } => "leader",
        }
    }

    /// True for the two synchronisation designs (which use q_d and λ in every r_i).
    pub fn is_sync(&self) -> bool {
        matches!(self, Mode::Sync | Mode::SyncAlternate)
    }
}

/// Where robot i lives inside the plant: its n actuated positions and velocities (state
/// indices) and its n inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotMap {
    /// State indices of q_a,i.
    pub q: Vec<usize>,
    /// State indices of q̇_a,i.
    pub qd: Vec<usize>,
    /// Input indices of u_i.
    pub inputs: Vec<usize>,
}

impl RobotMap {
    /// Splits a Lagrangian plant's position channels evenly into `robots` robots (robot i gets
    /// channels i·n .. (i+1)·n, n = channels / robots), inputs in channel order.
    ///
    /// # Errors
    /// [`NetworkError::Dimension`] when the plant is not Lagrangian with position channels
    /// only, or the channels do not split evenly, or inputs and channels differ in number.
    pub fn split(plant: &dyn Plant, robots: usize) -> Result<Vec<RobotMap>, NetworkError> {
        let Measurement::Lagrangian { channels } = plant.measurement() else {
            return Err(NetworkError::Dimension(format!(
                "plant {} is not Lagrangian",
                plant.name()
            )));
        };
        if robots == 0 || channels.len() % robots != 0 || channels.len() != plant.input_dim() {
            return Err(NetworkError::Dimension(format!(
                "plant {} has {} channels and {} inputs: cannot split into {robots} robots",
                plant.name(),
                channels.len(),
                plant.input_dim()
            )));
        }
        let n = channels.len() / robots;
        let mut maps = Vec::with_capacity(robots);
        for i in 0..robots {
            let mut m = RobotMap {
                q: Vec::with_capacity(n),
                qd: Vec::with_capacity(n),
                inputs: (i * n..(i + 1) * n).collect(),
            };
            for ch in &channels[i * n..(i + 1) * n] {
                match *ch {
                    Channel::Position { q, qd } => {
                        m.q.push(q);
                        m.qd.push(qd);
                    }
                    Channel::Rate { .. } => {
                        return Err(NetworkError::Dimension(format!(
                            "plant {} has a rate channel; networks need position channels",
                            plant.name()
                        )));
                    }
                }
            }
            maps.push(m);
        }
        Ok(maps)
    }
}

/// The loop's configuration besides plant and controllers.
#[derive(Debug, Clone)]
pub struct NetworkConfig {
    /// The controller.
    pub mode: Mode,
    /// λ of (6.2) (sync modes).
    pub lambda: f64,
    /// q_d(t) (sync and leader modes; ignored by consensus).
    pub reference: Trajectory,
    /// The delayed links.
    pub links: Links,
    /// What the links deliver before t = 0.
    pub pre_history: PreHistory,
}

/// The networked closed-loop DDE.
pub struct NetworkLoop {
    plant: Box<dyn Plant>,
    x0: Vec<f64>,
    robots: Vec<RobotMap>,
    controllers: Vec<AdaptiveController>,
    /// A_m,i row-major (alternate design).
    a_m: Vec<Vec<f64>>,
    config: NetworkConfig,
    n: usize,
    np: usize,
    /// Start of each controller's state.
    offsets: Vec<usize>,
    m_index: usize,
    /// r_i(0) of every robot (history of transmitted r for t < 0 (6.13)).
    r0: Vec<f64>,
    // scratch
    r: Vec<f64>,
    u_ad: Vec<f64>,
    u_pred: Vec<f64>,
    u_plant: Vec<f64>,
    yd: Vec<f64>,
    yd_dot: Vec<f64>,
    /// ‖r_i‖∞ per robot of the current right-hand-side call.
    last_norms: Vec<f64>,
    /// Time of the most recent right-hand-side call and the delayed neighbour angles it read,
    /// link by link in [`Links::incoming`] order, n per link (consensus modes).
    delayed_t: f64,
    delayed_q: Vec<f64>,
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

impl NetworkLoop {
    /// Wires a plant with its initial state, one controller per robot and the configuration.
    ///
    /// # Errors
    /// [`NetworkError::Dimension`] when robots, controllers, links, reference and plant sizes
    /// disagree or an index is out of range; [`NetworkError::Graph`] for a leader out of range.
    pub fn new(
        plant: Box<dyn Plant>,
        x0: Vec<f64>,
        robots: Vec<RobotMap>,
        controllers: Vec<AdaptiveController>,
        config: NetworkConfig,
    ) -> Result<Self, NetworkError> {
        let dim = |m: String| Err(NetworkError::Dimension(m));
        let big_n = robots.len();
        let np = plant.state_dim();
        if x0.len() != np {
            return dim(format!(
                "initial state has {} entries, the plant {np}",
                x0.len()
            ));
        }
        if big_n == 0 || controllers.len() != big_n || config.links.nodes() != big_n {
            return dim(format!(
                "{big_n} robots, {} controllers, {} graph nodes",
                controllers.len(),
                config.links.nodes()
            ));
        }
        let n = robots[0].q.len();
        for (i, (r, c)) in robots.iter().zip(&controllers).enumerate() {
            if r.q.len() != n || r.qd.len() != n || r.inputs.len() != n {
                return dim(format!(
                    "robot {} does not have {n} joints and inputs",
                    i + 1
                ));
            }
            if r.q.iter().chain(&r.qd).any(|&k| k >= np)
                || r.inputs.iter().any(|&k| k >= plant.input_dim())
            {
                return dim(format!("robot {} has an index outside the plant", i + 1));
            }
            if c.n() != n || c.m() != n || c.reference_dim() != 0 {
                return dim(format!(
                    "controller {} must have n = m = {n} and no reference term",
                    i + 1
                ));
            }
        }
        if !matches!(config.mode, Mode::Consensus) && config.reference.dim() != n {
            return dim(format!(
                "q_d has {} joints, the robots {n}",
                config.reference.dim()
            ));
        }
        if let Mode::Leader { leader, .. } = config.mode
            && leader >= big_n
        {
            return Err(NetworkError::Graph(format!(
                "leader {} is outside 1..={big_n}",
                leader + 1
            )));
        }
        let a_m = controllers
            .iter()
            .map(|c| {
                let a: &DMatrix<f64> = &c.params().a_m;
                (0..n)
                    .flat_map(|i| (0..n).map(move |j| a[(i, j)]))
                    .collect()
            })
            .collect();
        let mut offsets = Vec::with_capacity(big_n);
        let mut at = np;
        for c in &controllers {
            offsets.push(at);
            at += c.state_dim();
        }
        let mut lp = Self {
            u_plant: vec![0.0; plant.input_dim()],
            plant,
            x0,
            robots,
            controllers,
            a_m,
            config,
            n,
            np,
            offsets,
            m_index: at,
            r0: vec![0.0; big_n * n],
            r: vec![0.0; big_n * n],
            u_ad: vec![0.0; big_n * n],
            u_pred: vec![0.0; big_n * n],
            yd: vec![0.0; n],
            yd_dot: vec![0.0; n],
            last_norms: vec![0.0; big_n],
            delayed_t: f64::NAN,
            delayed_q: Vec::new(),
        };
        let links = (0..big_n)
            .map(|i| lp.config.links.incoming(i).len())
            .sum::<usize>();
        lp.delayed_q = vec![0.0; links * n];
        let x0 = lp.x0.clone();
        let mut r0 = vec![0.0; big_n * n];
        lp.tracking_initial(&x0, &mut r0);
        lp.r0 = r0;
        Ok(lp)
    }

    /// Number of robots N.
    pub fn robots(&self) -> usize {
        self.robots.len()
    }

    /// Joints per robot n.
    pub fn joints(&self) -> usize {
        self.n
    }

    /// The robot maps.
    pub fn robot_maps(&self) -> &[RobotMap] {
        &self.robots
    }

    /// The controllers.
    pub fn controllers(&self) -> &[AdaptiveController] {
        &self.controllers
    }

    /// The configuration.
    pub fn config(&self) -> &NetworkConfig {
        &self.config
    }

    /// The plant.
    pub fn plant(&self) -> &dyn Plant {
        self.plant.as_ref()
    }

    /// Range of robot i's controller state in the loop state.
    pub fn controller_range(&self, i: usize) -> std::ops::Range<usize> {
        self.offsets[i]..self.offsets[i] + self.controllers[i].state_dim()
    }

    /// Index of robot i's running maximum ‖r_i,t‖∞ in the loop state.
    pub fn running_max_index(&self, i: usize) -> usize {
        self.m_index + i
    }

    /// r of every robot at t = 0 from the plant state x0 (delayed angles = x0, the constant
    /// initial history).
    fn tracking_initial(&self, x0: &[f64], r: &mut [f64]) {
        let n = self.n;
        let mut yd = vec![0.0; n];
        let mut yd_dot = vec![0.0; n];
        self.config.reference.value(0.0, &mut yd);
        self.config.reference.derivative(0.0, &mut yd_dot);
        for (i, map) in self.robots.iter().enumerate() {
            for k in 0..n {
                let (q, v) = (x0[map.q[k]], x0[map.qd[k]]);
                r[i * n + k] = match self.config.mode {
                    Mode::Sync | Mode::SyncAlternate => {
                        v - yd_dot[k] + self.config.lambda * (q - yd[k])
                    }
                    Mode::Consensus | Mode::Leader { .. } => {
                        let mut acc = v;
                        for l in self.config.links.incoming(i) {
                            acc -= x0[self.robots[l.from].q[k]] - q;
                        }
                        if let Mode::Leader { leader, gain } = self.config.mode
                            && leader == i
                        {
                            acc -= gain * (yd[k] - q);
                        }
                        acc
                    }
                };
            }
        }
    }

    /// Robot i's sync tracking vector (6.2) at time t from state components read by `get`.
    #[inline]
    fn sync_r(
        map: &RobotMap,
        lambda: f64,
        yd: &[f64],
        yd_dot: &[f64],
        get: impl Fn(usize) -> f64,
        out: &mut [f64],
    ) {
        for (k, o) in out.iter_mut().enumerate() {
            *o = get(map.qd[k]) - yd_dot[k] + lambda * (get(map.q[k]) - yd[k]);
        }
    }

    /// Fills `self.r` with every robot's r at (t, x); with `record`, also keeps the delayed
    /// neighbour angles it read (consensus modes) for [`DdeProblem::after_step`].
    fn tracking(&mut self, t: f64, x: &[f64], history: &dyn History, record: bool) {
        let n = self.n;
        match self.config.mode {
            Mode::Sync | Mode::SyncAlternate => {
                self.config.reference.value(t, &mut self.yd);
                self.config.reference.derivative(t, &mut self.yd_dot);
                for (i, map) in self.robots.iter().enumerate() {
                    Self::sync_r(
                        map,
                        self.config.lambda,
                        &self.yd,
                        &self.yd_dot,
                        |c| x[c],
                        &mut self.r[i * n..(i + 1) * n],
                    );
                }
            }
            Mode::Consensus | Mode::Leader { .. } => {
                if matches!(self.config.mode, Mode::Leader { .. }) {
                    self.config.reference.value(t, &mut self.yd);
                }
                let mut slot = 0;
                for (i, map) in self.robots.iter().enumerate() {
                    let ri = &mut self.r[i * n..(i + 1) * n];
                    for k in 0..n {
                        ri[k] = x[map.qd[k]];
                    }
                    for l in self.config.links.incoming(i) {
                        let d = l.delay.at(t);
                        let from = &self.robots[l.from];
                        let zero =
                            d > 0.0 && t - d < 0.0 && self.config.pre_history == PreHistory::Zero;
                        for k in 0..n {
                            let qj = if zero {
                                0.0
                            } else if d > 0.0 {
                                history.component(t - d, from.q[k])
                            } else {
                                x[from.q[k]]
                            };
                            if record {
                                self.delayed_q[slot] = qj;
                            }
                            slot += 1;
                            ri[k] -= qj - x[map.q[k]];
                        }
                    }
                    if let Mode::Leader { leader, gain } = self.config.mode
                        && leader == i
                    {
                        for k in 0..n {
                            ri[k] -= gain * (self.yd[k] - x[map.q[k]]);
                        }
                    }
                }
            }
        }
    }
}

impl DdeProblem for NetworkLoop {
    fn dim(&self) -> usize {
        self.m_index + self.robots.len()
    }

    fn delays(&self) -> Vec<f64> {
        self.config.links.declared_delays()
    }

    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out[..self.np].copy_from_slice(&self.x0);
        let n = self.n;
        for (i, c) in self.controllers.iter().enumerate() {
            let ri = &self.r0[i * n..(i + 1) * n];
            c.initial_state(
                ri,
                &mut out[self.offsets[i]..self.offsets[i] + c.state_dim()],
            );
            out[self.m_index + i] = inf_norm(ri);
        }
    }

    fn rhs(&mut self, t: f64, x: &[f64], history: &dyn History, dx: &mut [f64]) {
        let n = self.n;
        self.tracking(t, x, history, true);
        // Adaptive parts u_i^ad from the filters.
        for (i, c) in self.controllers.iter().enumerate() {
            let xc = &x[self.offsets[i]..self.offsets[i] + c.state_dim()];
            let ri = &self.r[i * n..(i + 1) * n];
            let norm = inf_norm(ri);
            self.last_norms[i] = norm;
            let r_max = x[self.m_index + i].max(norm);
            c.control(xc, r_max, &[], &mut self.u_ad[i * n..(i + 1) * n]);
        }
        self.delayed_t = t;
        self.u_pred.copy_from_slice(&self.u_ad);
        // Synchronisation term (6.13) from delayed neighbour r_j.
        if self.config.mode.is_sync() {
            let lambda = self.config.lambda;
            for i in 0..self.robots.len() {
                for l in self.config.links.incoming(i) {
                    let d = l.delay.at(t);
                    let s = t - d;
                    let from = &self.robots[l.from];
                    for k in 0..n {
                        let rj = if d <= 0.0 {
                            self.r[l.from * n + k]
                        } else if s < 0.0 {
                            match self.config.pre_history {
                                PreHistory::Initial => self.r0[l.from * n + k],
                                PreHistory::Zero => 0.0,
                            }
                        } else {
                            let reference = &self.config.reference;
                            history.component(s, from.qd[k]) - reference.joint_derivative(s, k)
                                + lambda
                                    * (history.component(s, from.q[k])
                                        - reference.joint_value(s, k))
                        };
                        self.u_pred[i * n + k] += rj - self.r[i * n + k];
                    }
                }
            }
        }
        // Plant input.
        for (i, map) in self.robots.iter().enumerate() {
            for k in 0..n {
                let mut u = self.u_pred[i * n + k];
                if self.config.mode == Mode::SyncAlternate {
                    let row = &self.a_m[i][k * n..(k + 1) * n];
                    u += row
                        .iter()
                        .zip(&self.r[i * n..(i + 1) * n])
                        .map(|(a, r)| a * r)
                        .sum::<f64>();
                }
                self.u_plant[map.inputs[k]] = u;
            }
        }
        self.plant
            .rhs(t, &x[..self.np], &self.u_plant, &mut dx[..self.np]);
        for (i, c) in self.controllers.iter().enumerate() {
            let range = self.offsets[i]..self.offsets[i] + c.state_dim();
            let ri = &self.r[i * n..(i + 1) * n];
            let r_max = x[self.m_index + i].max(self.last_norms[i]);
            c.derivative(
                &x[range.clone()],
                ri,
                r_max,
                &self.u_pred[i * n..(i + 1) * n],
                &[],
                &mut dx[range],
            );
        }
        dx[self.m_index..].fill(0.0);
    }

    /// Two stiff blocks per robot: its θ̂_i and its σ̂_i (see [`DdeProblem::jacobian_estimate`]).
    fn stiff_blocks(&self) -> Vec<std::ops::Range<usize>> {
        let n = self.n;
        self.offsets
            .iter()
            .flat_map(|&off| [off + n..off + 2 * n, off + 2 * n..off + 3 * n])
            .collect()
    }

    /// For every robot i, the blocks ∂θ̂_i'/∂θ̂_i = Γ ∂Proj(θ̂_i, y_θ,i)/∂θ̂_i and
    /// ∂σ̂_i'/∂σ̂_i = Γ ∂Proj(σ̂_i, y_σ,i)/∂σ̂_i of its laws (6.22)–(6.23) at the prediction error
    /// r̂_i − r_i(t) and the running maximum max(m_i, ‖r_i(t)‖∞) that [`DdeProblem::rhs`] uses
    /// (from `lacs_control::AdaptiveController::estimate_jacobian`). Nonzero only for an
    /// estimate inside its band with an outward update. Delayed neighbour values are read as in
    /// the right-hand side but not kept, so the running-maximum update is unaffected.
    fn jacobian_estimate(&mut self, t: f64, x: &[f64], history: &dyn History, blocks: &mut [f64]) {
        let n = self.n;
        self.tracking(t, x, history, false);
        // Controller state [r̂ | θ̂ | σ̂ | filters] with m = n inputs: robot i's blocks θ̂_i, σ̂_i
        // are the (2i)-th and (2i+1)-th stiff blocks, n × n each.
        for ((i, c), pair) in self
            .controllers
            .iter()
            .enumerate()
            .zip(blocks.chunks_exact_mut(2 * n * n))
        {
            let off = self.offsets[i];
            let ri = &self.r[i * n..(i + 1) * n];
            let r_max = x[self.m_index + i].max(inf_norm(ri));
            let (d_theta, d_sigma) = pair.split_at_mut(n * n);
            c.estimate_jacobian(&x[off..off + c.state_dim()], ri, r_max, d_theta, d_sigma);
        }
    }

    fn after_step(&mut self, t: f64, x: &mut [f64]) -> bool {
        let n = self.n;
        let mut changed = false;
        if self.config.mode.is_sync() {
            self.config.reference.value(t, &mut self.yd);
            self.config.reference.derivative(t, &mut self.yd_dot);
            for (i, map) in self.robots.iter().enumerate() {
                let ri = &mut self.r[i * n..(i + 1) * n];
                Self::sync_r(
                    map,
                    self.config.lambda,
                    &self.yd,
                    &self.yd_dot,
                    |c| x[c],
                    ri,
                );
                let norm = inf_norm(ri);
                if norm > x[self.m_index + i] {
                    x[self.m_index + i] = norm;
                    changed = true;
                }
            }
        } else if self.delayed_t == t {
            if matches!(self.config.mode, Mode::Leader { .. }) {
                self.config.reference.value(t, &mut self.yd);
            }
            let mut slot = 0;
            for (i, map) in self.robots.iter().enumerate() {
                let mut norm: f64 = 0.0;
                let links = self.config.links.incoming(i);
                for k in 0..n {
                    let qi = x[map.q[k]];
                    let mut rk = x[map.qd[k]];
                    for (li, l) in links.iter().enumerate() {
                        let qj = if l.delay.at(t) > 0.0 {
                            self.delayed_q[slot + li * n + k]
                        } else {
                            x[self.robots[l.from].q[k]]
                        };
                        rk -= qj - qi;
                    }
                    if let Mode::Leader { leader, gain } = self.config.mode
                        && leader == i
                    {
                        rk -= gain * (self.yd[k] - qi);
                    }
                    norm = norm.max(rk.abs());
                }
                slot += links.len() * n;
                if norm > x[self.m_index + i] {
                    x[self.m_index + i] = norm;
                    changed = true;
                }
            }
        }
        changed
    }

    fn monitor_norm(&self, _t: f64, x: &[f64]) -> f64 {
        self.robots
            .iter()
            .flat_map(|m| m.q.iter())
            .fold(0.0, |acc, &k| acc.max(x[k].abs()))
    }
}
