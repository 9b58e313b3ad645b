//! The integration loops: adaptive Dormand–Prince 5(4) and fixed-step RK4 here, the Rosenbrock
//! methods RODAS 4(3) and ROS34PW2 on one shared core (`rosenbrock`), all sharing the landing
//! schedule, the dense history, output sampling and the stop conditions.

use crate::breakpoints::landing_schedule;
use crate::history::{DenseHistory, NCOEF, tabulate_initial};
use crate::options::{Method, Options, validate_run};
use crate::problem::DdeProblem;
use crate::solution::{DivergenceCause, Outcome, Solution, Stats};
use crate::tableau::*;

mod rodas;
mod rosenbrock;
mod rosw;

use rosw::Stiffness;

/// How a run of steps of one method ended: the solve is over, or (under [`Method::Auto`]) the
/// other method should take over from the present with the proposed step `h`.
enum Leg {
    Done(Outcome),
    Switch { h: f64 },
}

/// The outcome of a leg run without a stiffness test, which never hands over.
fn finished(leg: Leg) -> Outcome {
    match leg {
        Leg::Done(outcome) => outcome,
        Leg::Switch { .. } => unreachable!("no stiffness test, no switch"),
    }
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn non_finite(t: f64) -> Outcome {
    Outcome::Diverged {
        t,
        cause: DivergenceCause::NonFinite,
    }
}

/// Finite-difference increment of RODAS for a value `v`: √(u · max(10⁻⁵, |v|)).
fn increment(v: f64) -> f64 {
    (f64::EPSILON * v.abs().max(1e-5)).sqrt()
}

impl Run<'_> {
    /// ∂f/∂x at the present by forward differences, one right-hand-side evaluation per column
    /// against the current history, with `f0` = f(t_n, x_n), into `jac` (row-major); `ys` and
    /// `dy` are scratch of the state's length.
    fn difference_jacobian<P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        f0: &[f64],
        ys: &mut [f64],
        dy: &mut [f64],
        jac: &mut [f64],
    ) {
        let dim = self.x.len();
        ys.copy_from_slice(&self.x);
        for j in 0..dim {
            let saved = ys[j];
            ys[j] = saved + increment(saved);
            let delta = ys[j] - saved;
            problem.rhs(self.t, ys, &self.history, dy);
            ys[j] = saved;
            for i in 0..dim {
                jac[i * dim + j] = (dy[i] - f0[i]) / delta;
            }
        }
        self.stats.rhs_evals += dim;
    }
}

/// The step after an accepted step of length `hh` whose controller proposes `h_next`: no growth
/// right after a rejection, at least the planned `h` after a step shortened to land on a
/// breakpoint, and at most `h_max`.
fn step_after_accept(
    h_next: f64,
    hh: f64,
    h: f64,
    last_rejected: bool,
    landing: bool,
    h_max: f64,
) -> f64 {
    let mut h_next = h_next;
    if last_rejected {
        h_next = h_next.min(hh);
    }
    if landing && hh < h {
        h_next = h_next.max(h);
    }
    h_next.min(h_max)
}

/// The step-size controller of Hairer's Rosenbrock codes: h_new = h / fac with
/// fac = clamp(root(err) / 0.9, 1/6, 5), where `root` is err^{1/(q+1)} for an embedded method of
/// order q, and after an accepted step at least Gustafsson's predictive factor.
struct PredictiveControl {
    root: fn(f64) -> f64,
    /// Step and error of the last accepted step.
    previous: Option<(f64, f64)>,
}

impl PredictiveControl {
    fn new(root: fn(f64) -> f64) -> Self {
        Self {
            root,
            previous: None,
        }
    }

    /// The factor fac of a step of length `hh` with error `err` (accepted when err ≤ 1).
    fn factor(&mut self, err: f64, hh: f64) -> f64 {
        use crate::tableau::rodas::{FAC1, FAC2, SAFE};
        let mut fac = ((self.root)(err) / SAFE).clamp(FAC2, FAC1);
        if err <= 1.0 {
            if let Some((h_acc, err_acc)) = self.previous {
                let gus = (h_acc / hh * (self.root)(err * err / err_acc) / SAFE).clamp(FAC2, FAC1);
                fac = fac.max(gus);
            }
            self.previous = Some((hh, err.max(1e-2)));
        }
        fac
    }
}

/// The output times of a solve: a list, or a uniform grid computed point by point.
#[derive(Clone, Copy)]
enum Times<'a> {
    Listed(&'a [f64]),
    Uniform(crate::UniformGrid),
}

impl Times<'_> {
    fn len(&self) -> usize {
        match self {
            Times::Listed(t) => t.len(),
            Times::Uniform(g) => g.len(),
        }
    }

    fn get(&self, k: usize) -> f64 {
        match self {
            Times::Listed(t) => t[k],
            Times::Uniform(g) => g.get(k),
        }
    }
}

/// Samples the output times as steps are accepted: hands each sample to
/// [`DdeProblem::output`] and, unless streaming, stores it.
struct Sampler<'a> {
    times: Times<'a>,
    next: usize,
    dim: usize,
    /// Whether samples are stored in `t` and `x` (not when streaming).
    keep: bool,
    t: Vec<f64>,
    x: Vec<f64>,
    /// One sample, when they are not stored.
    scratch: Vec<f64>,
}

impl<'a> Sampler<'a> {
    fn new(times: Times<'a>, dim: usize, keep: bool) -> Self {
        let stored = if keep { times.len() } else { 0 };
        Self {
            times,
            next: 0,
            dim,
            keep,
            t: Vec::with_capacity(stored),
            x: Vec::with_capacity(stored * dim),
            scratch: vec![0.0; dim],
        }
    }

    /// Records every output time equal to `t` with state `x`.
    fn at_point<P: DdeProblem + ?Sized>(&mut self, problem: &mut P, t: f64, x: &[f64]) {
        while self.next < self.times.len() && self.times.get(self.next) <= t {
            let s = self.times.get(self.next);
            if self.keep {
                self.t.push(s);
                self.x.extend_from_slice(x);
            }
            problem.output(s, x);
            self.next += 1;
        }
    }

    /// Records the output times in (t_a, t_b) from the last step's continuous extension and
    /// those equal to `t_b` with the accepted (post-update) state `x_b`.
    fn over_step<P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        history: &DenseHistory,
        t_b: f64,
        x_b: &[f64],
    ) {
        while self.next < self.times.len() && self.times.get(self.next) < t_b {
            let s = self.times.get(self.next);
            if self.keep {
                let len = self.x.len();
                self.x.resize(len + self.dim, 0.0);
                history.eval_last(s, &mut self.x[len..]);
                self.t.push(s);
                problem.output(s, &self.x[len..]);
            } else {
                history.eval_last(s, &mut self.scratch);
                problem.output(s, &self.scratch);
            }
            self.next += 1;
        }
        self.at_point(problem, t_b, x_b);
    }
}

/// Stage buffers, allocated once per solve.
struct Work {
    k: [Vec<f64>; 7],
    ys: Vec<f64>,
    ynew: Vec<f64>,
    yprev: Vec<f64>,
}

/// The new state of a step and that of the previous pass of its delayed-argument iteration
/// ([`Run::settle_delayed_arguments`]).
trait TrialState {
    /// Copies the new state into the previous one, before the stages are re-run.
    fn keep_previous(&mut self);
    /// (previous, new).
    fn previous_and_new(&self) -> (&[f64], &[f64]);
}

impl TrialState for Work {
    fn keep_previous(&mut self) {
        self.yprev.copy_from_slice(&self.ynew);
    }
    fn previous_and_new(&self) -> (&[f64], &[f64]) {
        (&self.yprev, &self.ynew)
    }
}

impl Work {
    fn new(dim: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; dim]),
            ys: vec![0.0; dim],
            ynew: vec![0.0; dim],
            yprev: vec![0.0; dim],
        }
    }
}

/// State of one solve.
struct Run<'a> {
    t_end: f64,
    opts: &'a Options,
    history: DenseHistory,
    out: Sampler<'a>,
    stats: Stats,
    schedule: Vec<f64>,
    next_landing: usize,
    min_delay: f64,
    /// Attempted (accepted + rejected) steps so far, across methods, for `max_steps`.
    attempts: usize,
    t: f64,
    x: Vec<f64>,
}

impl Run<'_> {
    /// Counts a rejected attempt at `t` and returns the retry step `h`, or the step-size
    /// underflow when `h` is below `h_min · max(1, |t|)`.
    fn reject(&mut self, t: f64, h: f64) -> Result<f64, Outcome> {
        self.stats.rejected += 1;
        if h < self.opts.h_min * t.abs().max(1.0) {
            Err(Outcome::StepSizeUnderflow { t, h })
        } else {
            Ok(h)
        }
    }

    /// One right-hand-side evaluation against the current history.
    fn eval<P: DdeProblem + ?Sized>(&mut self, problem: &mut P, t: f64, y: &[f64], dy: &mut [f64]) {
        problem.rhs(t, y, &self.history, dy);
        self.stats.rhs_evals += 1;
    }

    /// The end of the next step for a proposed step `h`: the next landing point if the step
    /// would reach (or come within 1 % of) it, else t + h. The first step never exceeds the
    /// smallest delay, so its delayed arguments all fall in the initial history.
    fn plan(&self, h: f64, h_max: f64) -> (f64, bool) {
        let target = self.schedule[self.next_landing];
        let cap = if self.stats.accepted == 0 {
            h_max.min(self.min_delay)
        } else {
            h_max
        };
        let h = h.min(cap);
        // `self.t + h >= target` catches a step of exactly h_max whose end rounds onto the target
        // although `target − t` exceeds h_max by an ulp: it must count as landing, or the next
        // step would start on the target with zero length.
        if (self.t + 1.01 * h >= target && target - self.t <= cap) || self.t + h >= target {
            (target, true)
        } else {
            (self.t + h, false)
        }
    }

    /// Bookkeeping after a step to `t_new` was accepted and recorded, with `self.x` holding the
    /// new state: discrete update, output sampling, history pruning, the next first stage
    /// (stage `fsal` of `first_stage` reused unless the state jumped, a breakpoint was reached,
    /// or the end-of-step stages read the left limit of a jump; `None` for a method that
    /// evaluates its own first stage) and the stop checks.
    fn accept<P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        t_new: f64,
        landing: bool,
        first_stage: Option<(&mut Work, usize)>,
    ) -> Result<(), Outcome> {
        let stale_fsal = self.history.hit_jump();
        self.t = t_new;
        self.history.set_now(t_new, &self.x);
        let changed = problem.after_step(t_new, &mut self.x);
        if changed {
            self.history.record_jump(&self.x);
        }
        self.out.over_step(problem, &self.history, t_new, &self.x);
        self.stats.accepted += 1;
        if landing {
            self.next_landing += 1;
        }
        self.history.discard_old();
        if self.history.len() >= self.opts.max_history_steps {
            // The next step would exceed the history's limit: the steps are too small for the
            // longest delay.
            return Err(Outcome::HistoryLimitReached {
                t: t_new,
                steps: self.history.len(),
            });
        }
        if changed && !all_finite(&self.x) {
            return Err(non_finite(t_new));
        }
        let Some((work, fsal)) = first_stage else {
            return self.check_norm(problem, t_new);
        };
        if changed || landing || stale_fsal {
            if t_new < self.t_end {
                let mut k1 = std::mem::take(&mut work.k[0]);
                let x = std::mem::take(&mut self.x);
                self.eval(problem, t_new, &x, &mut k1);
                self.x = x;
                let finite = all_finite(&k1);
                work.k[0] = k1;
                if !finite {
                    return Err(non_finite(t_new));
                }
            }
        } else {
            work.k.swap(0, fsal);
        }
        self.check_norm(problem, t_new)
    }

    /// The divergence checks on the accepted state at `t_new`.
    fn check_norm<P: DdeProblem + ?Sized>(&self, problem: &P, t_new: f64) -> Result<(), Outcome> {
        let norm = problem.monitor_norm(t_new, &self.x);
        if norm.is_nan() {
            return Err(non_finite(t_new));
        }
        if norm > self.opts.divergence_bound {
            return Err(Outcome::Diverged {
                t: t_new,
                cause: DivergenceCause::NormExceeded { norm },
            });
        }
        Ok(())
    }

    /// Hairer's automatic starting step (HNW I, Sec. II.4, `HINIT`) for an order-5 method.
    fn initial_step<P: DdeProblem + ?Sized>(&mut self, problem: &mut P, work: &mut Work) -> f64 {
        let (rtol, atol) = (self.opts.rtol, self.opts.atol);
        let (mut dnf, mut dny) = (0.0, 0.0);
        for (x, f) in self.x.iter().zip(&work.k[0]) {
            let sk = atol + rtol * x.abs();
            dnf += (f / sk).powi(2);
            dny += (x / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(self.opts.h_max).min(self.min_delay);
        for ((y, x), f) in work.ys.iter_mut().zip(&self.x).zip(&work.k[0]) {
            *y = x + h * f;
        }
        let ys = std::mem::take(&mut work.ys);
        let mut f1 = std::mem::take(&mut work.k[1]);
        self.eval(problem, self.t + h, &ys, &mut f1);
        let mut der2 = 0.0;
        for ((x, f0), f1) in self.x.iter().zip(&work.k[0]).zip(&f1) {
            let sk = atol + rtol * x.abs();
            der2 += ((f1 - f0) / sk).powi(2);
        }
        work.ys = ys;
        work.k[1] = f1;
        let der12 = (der2.sqrt() / h).max(dnf.sqrt());
        let h1 = if der12 > 1e-15 {
            (0.01 / der12).powf(0.2)
        } else {
            (h * 1e-3).max(1e-6)
        };
        (100.0 * h).min(h1).min(self.opts.h_max)
    }

    /// Adaptive Dormand–Prince 5(4) with FSAL and Hairer's PI step-size control. A step whose
    /// stages read the history after the present (a delay shorter than the step) is iterated:
    /// the stages are recomputed with the step's own continuous extension until the new state
    /// changes by less than [`FIXED_POINT_TOL`] in error-norm units; a step whose iteration does
    /// not settle within [`FIXED_POINT_ITERS`] passes is rejected and halved.
    fn dormand_prince<P: DdeProblem + ?Sized>(&mut self, problem: &mut P) -> Outcome {
        let mut w = Work::new(self.x.len());
        match self.first_stage_and_step(problem, &mut w) {
            Ok(h) => finished(self.dormand_prince_leg(problem, &mut w, h, None)),
            Err(outcome) => outcome,
        }
    }

    /// f(t0, x0) into `w.k[0]` and the first step (the user's, or Hairer's automatic one).
    fn first_stage_and_step<P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        w: &mut Work,
    ) -> Result<f64, Outcome> {
        let mut k1 = std::mem::take(&mut w.k[0]);
        let x = std::mem::take(&mut self.x);
        self.eval(problem, self.t, &x, &mut k1);
        self.x = x;
        w.k[0] = k1;
        if !all_finite(&w.k[0]) {
            return Err(non_finite(self.t));
        }
        Ok(match self.opts.h_init {
            Some(h) => h,
            None => self.initial_step(problem, w),
        })
    }

    /// DOPRI5 steps from the present with `w.k[0]` = f(t, x) and proposed step `h`, until the
    /// run ends or, with a stiffness monitor, until the steps become stability-limited.
    fn dormand_prince_leg<P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        w: &mut Work,
        mut h: f64,
        mut monitor: Option<&mut Stiffness>,
    ) -> Leg {
        let opts = self.opts;
        let mut facold: f64 = 1e-4;
        let mut last_rejected = false;
        loop {
            if self.t >= self.t_end {
                return Leg::Done(Outcome::Completed);
            }
            if self.attempts >= opts.max_steps {
                return Leg::Done(Outcome::MaxStepsReached { t: self.t });
            }
            let (t_new, landing) = self.plan(h, opts.h_max);
            let t = self.t;
            let hh = t_new - t;
            if hh.is_nan() || hh <= 0.0 {
                return Leg::Done(Outcome::StepSizeUnderflow { t, h: hh });
            }
            self.attempts += 1;
            self.history.begin_attempt();
            self.dp5_stages(problem, t_new, w);
            let settled = self.settle_delayed_arguments(
                t_new,
                w,
                |w| all_finite(&w.ynew),
                |slot, x, w| dp5_dense(slot, x, w, hh),
                |run, w| run.dp5_stages(problem, t_new, w),
            );
            // an unsettled iteration is a rejected step even when its passes blew up: the
            // accepted state is finite, and a shorter step iterates less far ahead
            if !settled {
                last_rejected = true;
                match self.reject(t, 0.5 * hh) {
                    Ok(next) => h = next,
                    Err(outcome) => return Leg::Done(outcome),
                }
                continue;
            }
            let err = self.dp5_error(w, hh);
            if !err.is_finite() || !all_finite(&w.ynew) {
                return Leg::Done(non_finite(t));
            }
            let fac11 = err.powf(EXPO1);
            if err <= 1.0 {
                let fac = (fac11 / facold.powf(BETA) / SAFE).clamp(FACC2, FACC1);
                facold = err.max(1e-4);
                h = step_after_accept(hh / fac, hh, h, last_rejected, landing, opts.h_max);
                last_rejected = false;
                let slot = self.history.push_step(t, t_new);
                dp5_dense(slot, &self.x, w, hh);
                std::mem::swap(&mut self.x, &mut w.ynew);
                if let Err(outcome) = self.accept(problem, t_new, landing, Some((&mut *w, 6))) {
                    return Leg::Done(outcome);
                }
                if let Some(m) = monitor.as_deref_mut()
                    && m.stiff_for_explicit(problem, &self.history, t_new, &self.x, h)
                {
                    return Leg::Switch { h };
                }
            } else {
                last_rejected = true;
                match self.reject(t, hh / FACC1.min(fac11 / SAFE)) {
                    Ok(next) => h = next,
                    Err(outcome) => return Leg::Done(outcome),
                }
            }
        }
    }

    /// The delayed-argument iteration (see the crate docs): while the stages of the step to
    /// `t_new` read the history inside the step itself, serve those reads from the step's own
    /// continuous extension (`dense`) and re-run the stages (`stages`), until two passes agree to
    /// [`FIXED_POINT_TOL`]. It stops early when `finite` says the extension would not be. True
    /// when the step needed no iteration or settled within [`FIXED_POINT_ITERS`] passes.
    fn settle_delayed_arguments<W: TrialState>(
        &mut self,
        t_new: f64,
        w: &mut W,
        finite: impl Fn(&W) -> bool,
        dense: impl Fn(&mut [f64], &[f64], &W),
        mut stages: impl FnMut(&mut Self, &mut W),
    ) -> bool {
        if !self.history.overlapped() {
            return true;
        }
        for _ in 0..FIXED_POINT_ITERS {
            if !finite(w) {
                break;
            }
            let slot = self.history.set_trial(t_new);
            dense(slot, &self.x, w);
            w.keep_previous();
            stages(self, w);
            let (previous, new) = w.previous_and_new();
            if self.scaled_rms(previous, new) <= FIXED_POINT_TOL {
                return true;
            }
        }
        false
    }

    /// RMS over components of (a − b) / (atol + rtol · max(|x|, |b|)).
    fn scaled_rms(&self, a: &[f64], b: &[f64]) -> f64 {
        let dim = self.x.len();
        if dim == 0 {
            return 0.0;
        }
        let mut sum = 0.0;
        for ((a, b), x) in a.iter().zip(b).zip(&self.x) {
            let sk = self.opts.atol + self.opts.rtol * x.abs().max(b.abs());
            sum += ((a - b) / sk).powi(2);
        }
        (sum / dim as f64).sqrt()
    }

    /// The DOPRI5 error estimate of the step in `w`: RMS of (y5 − y4) / sk.
    fn dp5_error(&self, w: &Work, hh: f64) -> f64 {
        let dim = self.x.len();
        if dim == 0 {
            return 0.0;
        }
        let [k1, _, k3, k4, k5, k6, k7] = &w.k;
        let mut sum = 0.0;
        for i in 0..dim {
            let sk = self.opts.atol + self.opts.rtol * self.x[i].abs().max(w.ynew[i].abs());
            let e =
                hh * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            sum += (e / sk).powi(2);
        }
        (sum / dim as f64).sqrt()
    }

    /// Stages 2–7 and the 5th-order state of a DOPRI5 step from the present to `t_new`
    /// (stage 1 is `w.k[0]`).
    fn dp5_stages<P: DdeProblem + ?Sized>(&mut self, problem: &mut P, t_new: f64, w: &mut Work) {
        let t = self.t;
        let hh = t_new - t;
        let Work { k, ys, ynew, .. } = w;
        let [k1, k2, k3, k4, k5, k6, k7] = k;
        let x = &self.x;
        let history = &self.history;
        for i in 0..x.len() {
            ys[i] = x[i] + hh * A21 * k1[i];
        }
        problem.rhs(t + C2 * hh, ys, history, k2);
        for i in 0..x.len() {
            ys[i] = x[i] + hh * (A31 * k1[i] + A32 * k2[i]);
        }
        problem.rhs(t + C3 * hh, ys, history, k3);
        for i in 0..x.len() {
            ys[i] = x[i] + hh * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        problem.rhs(t + C4 * hh, ys, history, k4);
        for i in 0..x.len() {
            ys[i] = x[i] + hh * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        problem.rhs(t + C5 * hh, ys, history, k5);
        for i in 0..x.len() {
            ys[i] =
                x[i] + hh * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        history.set_left_limit(true);
        problem.rhs(t_new, ys, history, k6);
        for i in 0..x.len() {
            ynew[i] =
                x[i] + hh * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        problem.rhs(t_new, ynew, history, k7);
        history.set_left_limit(false);
        self.stats.rhs_evals += 6;
    }

    /// Stages 2–4, the new state and the derivative there (`w.k[4]`) of an RK4 step.
    fn rk4_stages<P: DdeProblem + ?Sized>(&mut self, problem: &mut P, t_new: f64, w: &mut Work) {
        let t = self.t;
        let hh = t_new - t;
        let half = 0.5 * hh;
        let Work { k, ys, ynew, .. } = w;
        let [k1, k2, k3, k4, f1, _, _] = k;
        let x = &self.x;
        let history = &self.history;
        for i in 0..x.len() {
            ys[i] = x[i] + half * k1[i];
        }
        problem.rhs(t + half, ys, history, k2);
        for i in 0..x.len() {
            ys[i] = x[i] + half * k2[i];
        }
        problem.rhs(t + half, ys, history, k3);
        for i in 0..x.len() {
            ys[i] = x[i] + hh * k3[i];
        }
        history.set_left_limit(true);
        problem.rhs(t_new, ys, history, k4);
        for i in 0..x.len() {
            ynew[i] = x[i] + hh / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        problem.rhs(t_new, ynew, history, f1);
        history.set_left_limit(false);
        self.stats.rhs_evals += 4;
    }

    /// Classic fixed-step RK4 with a cubic Hermite continuous extension. A step that reads the
    /// history after the present is iterated with its own Hermite interpolant as for DOPRI5; as
    /// the step is fixed, the last iterate is taken if it has not settled after
    /// [`FIXED_POINT_ITERS`] passes.
    fn rk4<P: DdeProblem + ?Sized>(&mut self, problem: &mut P, h: f64) -> Outcome {
        let dim = self.x.len();
        let mut w = Work::new(dim);
        let mut k1 = std::mem::take(&mut w.k[0]);
        let x = std::mem::take(&mut self.x);
        self.eval(problem, self.t, &x, &mut k1);
        self.x = x;
        w.k[0] = k1;
        if !all_finite(&w.k[0]) {
            return non_finite(self.t);
        }
        let mut attempts = 0usize;
        loop {
            if self.t >= self.t_end {
                return Outcome::Completed;
            }
            if attempts >= self.opts.max_steps {
                return Outcome::MaxStepsReached { t: self.t };
            }
            let (t_new, landing) = self.plan(h, f64::INFINITY);
            let t = self.t;
            let hh = t_new - t;
            if hh.is_nan() || hh <= 0.0 {
                return Outcome::StepSizeUnderflow { t, h: hh };
            }
            attempts += 1;
            self.history.begin_attempt();
            self.rk4_stages(problem, t_new, &mut w);
            // A fixed step is taken whether or not the iteration settled.
            self.settle_delayed_arguments(
                t_new,
                &mut w,
                |w| all_finite(&w.ynew) && all_finite(&w.k[4]),
                |slot, x, w| hermite(slot, x, &w.ynew, &w.k[0], &w.k[4], hh),
                |run, w| run.rk4_stages(problem, t_new, w),
            );
            if !all_finite(&w.ynew) || !all_finite(&w.k[4]) {
                return non_finite(t);
            }
            let slot = self.history.push_step(t, t_new);
            hermite(slot, &self.x, &w.ynew, &w.k[0], &w.k[4], hh);
            std::mem::swap(&mut self.x, &mut w.ynew);
            if let Err(outcome) = self.accept(problem, t_new, landing, Some((&mut w, 4))) {
                return outcome;
            }
        }
    }
}

/// Most fixed-point passes for a step that overlaps its own delayed arguments.
const FIXED_POINT_ITERS: usize = 8;
/// A fixed-point pass has settled when the new state moved by at most this, in the units of the
/// error norm (where 1 is the tolerance).
const FIXED_POINT_TOL: f64 = 1e-3;

/// Writes the DOPRI5 continuous extension (HNW I, Sec. II.6) of the step from `x` in `w` (state
/// `w.ynew`, stages `w.k`) into a coefficient slot.
fn dp5_dense(slot: &mut [f64], x: &[f64], w: &Work, hh: f64) {
    let [k1, _, k3, k4, k5, k6, k7] = &w.k;
    for (i, c) in slot.chunks_exact_mut(NCOEF).enumerate() {
        let dy = w.ynew[i] - x[i];
        let bspl = hh * k1[i] - dy;
        c[0] = x[i];
        c[1] = dy;
        c[2] = bspl;
        c[3] = dy - hh * k7[i] - bspl;
        c[4] = hh * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
    }
}

/// Writes the cubic Hermite interpolant through (x, f0) and (y, f1) over a step `hh` into a
/// coefficient slot (the quartic form with r5 = 0).
fn hermite(slot: &mut [f64], x: &[f64], y: &[f64], f0: &[f64], f1: &[f64], hh: f64) {
    for (i, c) in slot.chunks_exact_mut(NCOEF).enumerate() {
        let dy = y[i] - x[i];
        let a = hh * f0[i] - dy;
        c[0] = x[i];
        c[1] = dy;
        c[2] = a;
        c[3] = dy - hh * f1[i] - a;
        c[4] = 0.0;
    }
}

/// Integrate from t0 to t_end, sampling the dense solution at `output_times` (sorted, within
/// [t0, t_end]; points after a divergence are not produced). Never panics on numerical failure:
/// every stop is an [`Outcome`], and inputs that cannot be integrated give
/// [`Outcome::InvalidInput`] with no output.
///
/// Output times inside a step are read from that step's continuous extension; an output time
/// equal to a step end gives the state after [`DdeProblem::after_step`]. Each sample is also
/// handed to [`DdeProblem::output`] as it is reached.
pub fn solve<P: DdeProblem + ?Sized>(
    problem: &mut P,
    t0: f64,
    t_end: f64,
    output_times: &[f64],
    options: &Options,
) -> Solution {
    let (out, end) = solve_on(
        problem,
        t0,
        t_end,
        Times::Listed(output_times),
        true,
        options,
    );
    Solution {
        dim: out.dim,
        t: out.t,
        x: out.x,
        outcome: end.outcome,
        stats: end.stats,
        t_final: end.t_final,
    }
}

/// How a streamed solve ([`solve_streaming`]) ended: everything [`Solution`] holds but the
/// samples, which went to [`DdeProblem::output`].
#[derive(Debug, Clone, PartialEq)]
pub struct Streamed {
    /// Why the integration stopped.
    pub outcome: Outcome,
    /// Work counters.
    pub stats: Stats,
    /// Time the integration stopped (seconds): `t_end` when completed, else the last accepted
    /// time.
    pub t_final: f64,
    /// Output times reached (samples handed to [`DdeProblem::output`]).
    pub samples: usize,
}

/// [`solve`] on a uniform output grid whose samples go only to [`DdeProblem::output`], in
/// order, as the integration reaches them: nothing is stored per output time, so memory does
/// not grow with the number of samples. The same steps, samples and outcome as [`solve`] on
/// the grid's points.
pub fn solve_streaming<P: DdeProblem + ?Sized>(
    problem: &mut P,
    t0: f64,
    t_end: f64,
    output_times: crate::UniformGrid,
    options: &Options,
) -> Streamed {
    let (out, end) = solve_on(
        problem,
        t0,
        t_end,
        Times::Uniform(output_times),
        false,
        options,
    );
    Streamed {
        samples: out.next,
        ..end
    }
}

/// The solve of [`solve`] and [`solve_streaming`]; `keep` stores the samples.
fn solve_on<'a, P: DdeProblem + ?Sized>(
    problem: &mut P,
    t0: f64,
    t_end: f64,
    output_times: Times<'a>,
    keep: bool,
    options: &'a Options,
) -> (Sampler<'a>, Streamed) {
    let dim = problem.dim();
    let delays = problem.delays();
    let stiff_blocks = problem.stiff_blocks();
    let times = (0..output_times.len()).map(|k| output_times.get(k));
    if let Err(e) = options
        .validate()
        .and_then(|()| validate_run(t0, t_end, &delays, times, &stiff_blocks, dim))
    {
        return (
            Sampler::new(Times::Listed(&[]), dim, keep),
            Streamed {
                outcome: Outcome::InvalidInput(e),
                stats: Stats::default(),
                t_final: t0,
                samples: 0,
            },
        );
    }
    let positive = delays.iter().copied().filter(|d| *d > 0.0);
    let max_delay = positive.clone().fold(0.0, f64::max);
    let min_delay = positive.fold(f64::INFINITY, f64::min);
    let schedule = landing_schedule(
        t0,
        t_end,
        &delays,
        options.discontinuity_order,
        &options.breakpoints,
        options.h_min,
    );
    let initial = tabulate_initial(&*problem, dim, t0, max_delay, options.rtol, options.atol);
    let mut x0 = vec![0.0; dim];
    problem.initial_state(t0, &mut x0);
    let mut run = Run {
        t_end,
        opts: options,
        history: DenseHistory::new(initial, t0, &x0, max_delay),
        out: Sampler::new(output_times, dim, keep),
        stats: Stats::default(),
        schedule,
        next_landing: 0,
        min_delay,
        attempts: 0,
        t: t0,
        x: x0,
    };
    let x = std::mem::take(&mut run.x);
    run.out.at_point(problem, t0, &x);
    run.x = x;
    let norm0 = problem.monitor_norm(t0, &run.x);
    let outcome = if !all_finite(&run.x) || norm0.is_nan() {
        non_finite(t0)
    } else if norm0 > options.divergence_bound {
        Outcome::Diverged {
            t: t0,
            cause: DivergenceCause::NormExceeded { norm: norm0 },
        }
    } else if t0 >= t_end {
        Outcome::Completed
    } else {
        match options.method {
            Method::DormandPrince45 => run.dormand_prince(problem),
            Method::Rk4 { h } => run.rk4(problem, h),
            Method::Rodas4 => run.rodas(problem),
            Method::RosenbrockW => run.rosenbrock_w(problem, stiff_blocks),
            Method::Auto => run.auto(problem, stiff_blocks),
        }
    };
    run.stats.peak_history_steps = run.history.peak();
    (
        run.out,
        Streamed {
            outcome,
            stats: run.stats,
            t_final: run.t,
            samples: 0,
        },
    )
}
