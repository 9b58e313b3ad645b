//! Simulating a closed loop over a horizon and collecting its signals on an output grid.

use crate::closed_loop::ClosedLoop;
use crate::closed_loop::Signals;
use lacs_dde::{
    DdeProblem, History, Method, Options, Outcome, Stats, UniformGrid, solve, solve_streaming,
    uniform_grid,
};

/// How to integrate a closed loop.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// Horizon (s), > 0.
    pub t_end: f64,
    /// Output sampling interval (s).
    pub dt_out: f64,
    /// Relative tolerance of the Dormand–Prince step control.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step (s).
    pub h_max: f64,
    /// Bound on the monitored norm (‖r‖∞ for direct plants, ‖q_a‖∞ for Lagrangian ones) above which
    /// the run counts as diverged.
    pub divergence_bound: f64,
    /// Fixed-step RK4 with this step instead of the adaptive solver, for comparisons.
    pub fixed_step: Option<f64>,
    /// The adaptive solver.
    pub solver: Solver,
    /// Step budget (accepted and rejected): a run that exhausts it ends with
    /// `Outcome::MaxStepsReached` (a stiff runaway, typically) instead of running for hours. (The
    /// delay history has a limit of its own, [`history_limit`].)
    pub max_steps: usize,
}

/// The adaptive integration method of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Solver {
    /// Explicit Dormand–Prince 5(4), cheapest per step while nothing is stiff.
    DormandPrince45,
    /// Linearly implicit, L-stable Rodas 4(3) with finite-difference Jacobians: for loops whose
    /// projection band or platform damping make explicit steps stability-limited.
    Rodas4,
    /// The Rosenbrock–W method ROS34PW2 on the loop's stiff block (the projection Jacobians of
    /// the adaptive laws), explicit elsewhere.
    RosenbrockW,
    /// The default: Dormand–Prince 5(4), handing over to ROS34PW2 while an estimate rides its
    /// projection band and the explicit steps are held by its stiffness (plain Dormand–Prince
    /// for a controller that offers no stiff block, such as PD).
    #[default]
    Auto,
}

impl Solver {
    /// The method's name in scenario files (`simulation.solver`).
    pub fn name(self) -> &'static str {
        match self {
            Solver::DormandPrince45 => "dormand-prince",
            Solver::Rodas4 => "rodas4",
            Solver::RosenbrockW => "rosenbrock-w",
            Solver::Auto => "auto",
        }
    }
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            t_end: 20.0,
            dt_out: 0.01,
            rtol: 1e-6,
            atol: 1e-8,
            h_max: 0.01,
            divergence_bound: 1e3,
            fixed_step: None,
            solver: Solver::Auto,
            max_steps: 2_000_000,
        }
    }
}

/// Signals of a run on the output grid, channel-major (`y[i][k]` is output i at `t[k]`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    /// Output times (s).
    pub t: Vec<f64>,
    /// Plant state components.
    pub plant: Vec<Vec<f64>>,
    /// Tracking vector r (as measured, with noise).
    pub r: Vec<Vec<f64>>,
    /// Outputs y.
    pub y: Vec<Vec<f64>>,
    /// Desired outputs y_d.
    pub y_d: Vec<Vec<f64>>,
    /// Commanded control u.
    pub u: Vec<Vec<f64>>,
    /// The controller's signals ([`crate::Controller::signals`]: r̃, θ̂ and σ̂ of the adaptive
    /// controller), in its order.
    pub controller: Vec<SignalSeries>,
    /// Running maximum ‖r_t‖∞.
    pub r_max: Vec<f64>,
}

impl Trajectory {
    /// The controller signal `name` (e.g. [`crate::controllers::adaptive::THETA_HAT`]), if the
    /// controller has one.
    pub fn controller_signal(&self, name: &str) -> Option<&SignalSeries> {
        self.controller.iter().find(|s| s.name == name)
    }
}

/// One controller signal of a run on the output grid ([`crate::SignalSpec`] with its samples).
#[derive(Debug, Clone, PartialEq)]
pub struct SignalSeries {
    /// Column prefix in `trajectory.csv` (`theta_hat`).
    pub name: &'static str,
    /// Plot symbol (`θ̂`).
    pub symbol: &'static str,
    /// Samples per component, channel-major like the other signals.
    pub columns: Vec<Vec<f64>>,
}

/// The result of one simulation.
#[derive(Debug, Clone)]
pub struct SimResult {
    /// The sampled signals (up to the divergence time, if any).
    pub trajectory: Trajectory,
    /// How the integration ended.
    pub outcome: Outcome,
    /// Integrator work.
    pub stats: Stats,
}

impl SimResult {
    /// The divergence time, if the run diverged.
    pub fn diverged_at_s(&self) -> Option<f64> {
        match self.outcome {
            Outcome::Diverged { t, .. } => Some(t),
            _ => None,
        }
    }
}

/// The memory the dense delay history of a run may take (bytes): 128 MB. A run whose steps
/// shrink so far that the history over its longest delay would need more stops
/// ([`Outcome::HistoryLimitReached`]) instead of growing without bound; no built-in
/// preset comes near it (the rover's collapse at t = 0.43 s peaks at 53 517 steps, 61 MB).
pub const MAX_HISTORY_BYTES: f64 = 128e6;

/// The most steps the delay history of a loop with state dimension `dim` holds
/// ([`lacs_dde::Options::max_history_steps`]): the largest power of two whose history fits
/// [`MAX_HISTORY_BYTES`] ([`lacs_dde::history_bytes`]), at least 64.
pub fn history_limit(dim: usize) -> usize {
    let mut steps = 64usize;
    while steps < 1 << 40 && lacs_dde::history_bytes(dim, 2 * steps) <= MAX_HISTORY_BYTES {
        steps *= 2;
    }
    steps
}

/// The solver options of a run of `cl` under `options`.
fn solver_options(cl: &ClosedLoop, options: &SimOptions) -> Options {
    let method = match (options.fixed_step, options.solver) {
        (Some(h), _) => Method::Rk4 { h },
        (None, Solver::DormandPrince45) => Method::DormandPrince45,
        (None, Solver::Rodas4) => Method::Rodas4,
        (None, Solver::RosenbrockW) => Method::RosenbrockW,
        (None, Solver::Auto) => Method::Auto,
    };
    Options {
        method,
        rtol: options.rtol,
        atol: options.atol,
        h_max: options.h_max,
        breakpoints: cl.breakpoints(0.0, options.t_end),
        divergence_bound: options.divergence_bound,
        max_steps: options.max_steps,
        max_history_steps: history_limit(cl.dim()),
        ..Options::default()
    }
}

/// Integrates the loop from t = 0 to `options.t_end`.
pub fn simulate(cl: &mut ClosedLoop, options: &SimOptions) -> SimResult {
    let grid = uniform_grid(0.0, options.t_end, options.dt_out);
    let opts = solver_options(cl, options);
    let sol = solve(cl, 0.0, options.t_end, &grid, &opts);
    let mut tr = Trajectory {
        t: sol.t.clone(),
        ..Trajectory::default()
    };
    let cols = |n: usize| vec![Vec::with_capacity(sol.t.len()); n];
    tr.plant = cols(cl.plant_range().len());
    tr.r = cols(cl.r_dim());
    tr.y = cols(cl.output_dim());
    tr.y_d = cols(cl.output_dim());
    tr.u = cols(cl.input_dim());
    tr.controller = cl
        .controller()
        .signals()
        .into_iter()
        .map(|s| SignalSeries {
            name: s.name,
            symbol: s.symbol,
            columns: cols(s.len),
        })
        .collect();
    for (k, &t) in sol.t.iter().enumerate() {
        let x = sol.state(k);
        for (col, &v) in tr.plant.iter_mut().zip(&x[cl.plant_range()]) {
            col.push(v);
        }
        let s = cl.signals(t, x);
        push_all(&mut tr.r, &s.r);
        push_all(&mut tr.y, &s.y);
        push_all(&mut tr.y_d, &s.y_d);
        push_all(&mut tr.u, &s.u);
        let mut rest = s.controller.as_slice();
        for series in &mut tr.controller {
            let (values, tail) = rest.split_at(series.columns.len());
            push_all(&mut series.columns, values);
            rest = tail;
        }
        tr.r_max.push(s.r_max);
    }
    SimResult {
        trajectory: tr,
        outcome: sol.outcome,
        stats: sol.stats,
    }
}

/// One output row of a streamed run ([`simulate_streaming`]).
#[derive(Debug, Clone, Copy)]
pub struct Row<'a> {
    /// Output time (s).
    pub t: f64,
    /// The plant state at `t`.
    pub plant: &'a [f64],
    /// The loop's signals at `t` ([`ClosedLoop::signals`]).
    pub signals: &'a Signals,
}

/// How a streamed run ([`simulate_streaming`]) ended: [`SimResult`] without the trajectory.
#[derive(Debug, Clone)]
pub struct StreamedRun {
    /// How the integration ended.
    pub outcome: Outcome,
    /// Integrator work.
    pub stats: Stats,
    /// Rows handed to the sink.
    pub rows: usize,
}

/// Integrates the loop like [`simulate`], handing each output row to `sink` as the integration
/// reaches it instead of collecting a [`Trajectory`]: the same rows, in order, with the same
/// values (the sink sees what `simulate` would have stored), while memory does not grow with the
/// horizon.
pub fn simulate_streaming(
    cl: &mut ClosedLoop,
    options: &SimOptions,
    sink: &mut dyn FnMut(Row<'_>),
) -> StreamedRun {
    let grid = UniformGrid::new(0.0, options.t_end, options.dt_out);
    let opts = solver_options(cl, options);
    let mut problem = Streaming { cl, sink };
    let end = solve_streaming(&mut problem, 0.0, options.t_end, grid, &opts);
    StreamedRun {
        outcome: end.outcome,
        stats: end.stats,
        rows: end.samples,
    }
}

/// The closed loop with an output sink: a [`DdeProblem`] that is the loop's own, except that
/// each output sample becomes a [`Row`] for the sink.
struct Streaming<'a, 'b> {
    cl: &'a mut ClosedLoop,
    sink: &'b mut dyn FnMut(Row<'_>),
}

impl DdeProblem for Streaming<'_, '_> {
    fn dim(&self) -> usize {
        self.cl.dim()
    }
    fn delays(&self) -> Vec<f64> {
        self.cl.delays()
    }
    fn initial_history(&self, t: f64, out: &mut [f64]) {
        self.cl.initial_history(t, out);
    }
    fn initial_state(&self, t0: f64, out: &mut [f64]) {
        self.cl.initial_state(t0, out);
    }
    fn rhs(&mut self, t: f64, x: &[f64], history: &dyn History, dx: &mut [f64]) {
        self.cl.rhs(t, x, history, dx);
    }
    fn stiff_blocks(&self) -> Vec<std::ops::Range<usize>> {
        self.cl.stiff_blocks()
    }
    fn jacobian_estimate(&mut self, t: f64, x: &[f64], history: &dyn History, blocks: &mut [f64]) {
        self.cl.jacobian_estimate(t, x, history, blocks);
    }
    fn after_step(&mut self, t: f64, x: &mut [f64]) -> bool {
        self.cl.after_step(t, x)
    }
    fn monitor_norm(&self, t: f64, x: &[f64]) -> f64 {
        self.cl.monitor_norm(t, x)
    }
    fn output(&mut self, t: f64, x: &[f64]) {
        let signals = self.cl.signals(t, x);
        let plant = &x[self.cl.plant_range()];
        (self.sink)(Row {
            t,
            plant,
            signals: &signals,
        });
    }
}

fn push_all(cols: &mut [Vec<f64>], values: &[f64]) {
    for (c, &v) in cols.iter_mut().zip(values) {
        c.push(v);
    }
}
