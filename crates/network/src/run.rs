//! Running a [`NetworkLoop`] and collecting per-robot trajectories.

use lacs_dde::{Method, Options, Outcome, Stats, solve, uniform_grid};

use crate::network_loop::{Mode, NetworkLoop};

/// Integration settings of one network run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// Horizon (s), from t = 0.
    pub horizon_s: f64,
    /// Output sampling interval (s).
    pub dt_s: f64,
    /// Relative tolerance of the integrator.
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    pub atol: f64,
    /// Stop as diverged when some |q_a| exceeds this (rad).
    pub divergence_bound: f64,
    /// Stop after this many attempted steps (bounds the time of a run whose step size
    /// collapses).
    pub max_steps: usize,
    /// The adaptive scheme (default [`Method::Auto`]: Dormand–Prince 5(4), handing over to the
    /// Rosenbrock–W method while the loop's Jacobian estimate — the projection blocks of the
    /// adaptive laws — limits the explicit steps by stability).
    pub method: Method,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            horizon_s: 20.0,
            dt_s: 0.01,
            rtol: 1e-6,
            atol: 1e-8,
            divergence_bound: 10.0,
            max_steps: 400_000,
            method: Method::Auto,
        }
    }
}

/// Sampled trajectories of a network run; series are indexed `[robot][joint][sample]`.
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkRun {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Joint angles q_a (rad).
    pub q: Vec<Vec<Vec<f64>>>,
    /// Desired angles q_d (rad), `[joint][sample]` (zeros in consensus mode).
    pub q_d: Vec<Vec<f64>>,
    /// Tracking / consensus vectors r.
    pub r: Vec<Vec<Vec<f64>>>,
    /// Applied torques u (N m). Delayed neighbour terms in u^sync and in the consensus r are
    /// linearly interpolated from the output samples (the dynamics themselves read the dense
    /// history).
    pub u: Vec<Vec<Vec<f64>>>,
    /// Why the integration stopped.
    pub outcome: Outcome,
    /// Integrator work.
    pub stats: Stats,
    /// Initial joint angles of every robot.
    pub q0: Vec<Vec<f64>>,
}

impl NetworkRun {
    /// The run as named columns, in the order of the network `trajectory.csv`, each name ending
    /// in its unit: `t_s`, `q_d<j>_rad`, then per arm i `arm<i>_q<j>_rad`, `arm<i>_r<j>_rad_s`,
    /// `arm<i>_u<j>_N_m` (1-based).
    pub fn columns(&self) -> Vec<(String, &[f64])> {
        let mut cols: Vec<(String, &[f64])> = vec![("t_s".to_string(), &self.t)];
        for (k, c) in self.q_d.iter().enumerate() {
            cols.push((format!("q_d{}_rad", k + 1), c));
        }
        for i in 0..self.q.len() {
            for (name, unit, data) in [
                ("q", "rad", &self.q[i]),
                ("r", "rad_s", &self.r[i]),
                ("u", "N_m", &self.u[i]),
            ] {
                for (k, c) in data.iter().enumerate() {
                    cols.push((format!("arm{}_{name}{}_{unit}", i + 1, k + 1), c));
                }
            }
        }
        cols
    }
}

/// Linear interpolation of `y` sampled at uniform `t` (clamped at the ends).
fn interp(t: &[f64], y: &[f64], s: f64) -> f64 {
    if t.is_empty() {
        return f64::NAN;
    }
    if s <= t[0] {
        return y[0];
    }
    let last = t.len() - 1;
    if s >= t[last] {
        return y[last];
    }
    let dt = (t[last] - t[0]) / last as f64;
    let k = (((s - t[0]) / dt).floor() as usize).min(last - 1);
    let th = (s - t[k]) / (t[k + 1] - t[k]);
    y[k] + th * (y[k + 1] - y[k])
}

/// Integrates the loop from t = 0 to the horizon and samples every robot.
pub fn simulate(lp: &mut NetworkLoop, opts: &SimOptions) -> NetworkRun {
    let grid = uniform_grid(0.0, opts.horizon_s, opts.dt_s);
    let options = Options {
        rtol: opts.rtol,
        atol: opts.atol,
        divergence_bound: opts.divergence_bound,
        max_steps: opts.max_steps,
        method: opts.method,
        ..Options::default()
    };
    let sol = solve(lp, 0.0, opts.horizon_s, &grid, &options);
    let (big_n, n) = (lp.robots(), lp.joints());
    let samples = sol.t.len();
    let maps = lp.robot_maps().to_vec();
    let config = lp.config().clone();
    let x0: Vec<f64> = {
        let mut x = vec![0.0; lacs_dde::DdeProblem::dim(&*lp)];
        lacs_dde::DdeProblem::initial_state(&*lp, 0.0, &mut x);
        x
    };
    let q0: Vec<Vec<f64>> = maps
        .iter()
        .map(|m| m.q.iter().map(|&k| x0[k]).collect())
        .collect();
    let series = |idx: usize| -> Vec<f64> { (0..samples).map(|s| sol.state(s)[idx]).collect() };
    let q: Vec<Vec<Vec<f64>>> = maps
        .iter()
        .map(|m| m.q.iter().map(|&k| series(k)).collect())
        .collect();
    let qd: Vec<Vec<Vec<f64>>> = maps
        .iter()
        .map(|m| m.qd.iter().map(|&k| series(k)).collect())
        .collect();
    let q_d: Vec<Vec<f64>> = (0..n)
        .map(|k| {
            sol.t
                .iter()
                .map(|&t| {
                    if config.mode == Mode::Consensus {
                        0.0
                    } else {
                        config.reference.joint_value(t, k)
                    }
                })
                .collect()
        })
        .collect();
    // r from the samples.
    let mut r = vec![vec![vec![0.0; samples]; n]; big_n];
    for i in 0..big_n {
        for k in 0..n {
            for (s, &t) in sol.t.iter().enumerate() {
                r[i][k][s] = match config.mode {
                    Mode::Sync | Mode::SyncAlternate => {
                        qd[i][k][s] - config.reference.joint_derivative(t, k)
                            + config.lambda * (q[i][k][s] - q_d[k][s])
                    }
                    Mode::Consensus | Mode::Leader { .. } => {
                        let mut acc = qd[i][k][s];
                        for l in config.links.incoming(i) {
                            let tp = t - l.delay.at(t);
                            let qj = if tp < 0.0 {
                                q0[l.from][k]
                            } else {
                                interp(&sol.t, &q[l.from][k], tp)
                            };
                            acc -= qj - q[i][k][s];
                        }
                        if let Mode::Leader { leader, gain } = config.mode
                            && leader == i
                        {
                            acc -= gain * (q_d[k][s] - q[i][k][s]);
                        }
                        acc
                    }
                };
            }
        }
    }
    // u from the controller states (and the delayed r for u^sync).
    let mut u = vec![vec![vec![0.0; samples]; n]; big_n];
    let mut u_ad = vec![0.0; n];
    for i in 0..big_n {
        let c = &lp.controllers()[i];
        let range = lp.controller_range(i);
        let m_idx = lp.running_max_index(i);
        let a_m = &c.params().a_m;
        for (s, &t) in sol.t.iter().enumerate() {
            let x = sol.state(s);
            let ri: Vec<f64> = (0..n).map(|k| r[i][k][s]).collect();
            let r_max = x[m_idx].max(ri.iter().fold(0.0, |a, v| a.max(v.abs())));
            c.control(&x[range.clone()], r_max, &[], &mut u_ad);
            for k in 0..n {
                let mut uk = u_ad[k];
                if config.mode.is_sync() {
                    for l in config.links.incoming(i) {
                        let tp = t - l.delay.at(t);
                        let rj = if tp < 0.0 {
                            r[l.from][k][0]
                        } else {
                            interp(&sol.t, &r[l.from][k], tp)
                        };
                        uk += rj - ri[k];
                    }
                }
                if config.mode == Mode::SyncAlternate {
                    uk += (0..n).map(|j| a_m[(k, j)] * ri[j]).sum::<f64>();
                }
                u[i][k][s] = uk;
            }
        }
    }
    NetworkRun {
        t: sol.t.clone(),
        q,
        q_d,
        r,
        u,
        outcome: sol.outcome.clone(),
        stats: sol.stats,
        q0,
    }
}
