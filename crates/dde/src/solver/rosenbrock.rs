//! The Rosenbrock core shared by RODAS 4(3) and ROS34PW2: one stage loop and one step loop,
//! generic over a [`Scheme`] that says what differs between the two methods (the tableau, how
//! the linear stage equations are formed and solved, where the Jacobian comes from, and the
//! continuous extension). Both share the landing schedule, the dense history, the
//! delayed-argument iteration, output sampling and the stop conditions with the explicit
//! methods.
//!
//! A Rosenbrock method (HNW II, Sec. IV.7) computes per step, with a Jacobian approximation W
//! and stage arguments y_i = x + Σ_{j<i} a_ij k_j at times t + α_i h, linear stages
//! k_1, …, k_s from the factorised matrix I/(hγ) − W; the new state is x + Σ b_j k_j and the
//! error estimate Σ e_j k_j (e = b − b̂, the difference to the embedded solution).

use super::{Leg, PredictiveControl, Run, TrialState, all_finite, non_finite, step_after_accept};
use crate::problem::DdeProblem;
use crate::solution::Outcome;
use crate::tableau::Rosenbrock;

/// What a Rosenbrock method brings to the shared loops: its tableau, its linear algebra and its
/// continuous extension. Implemented by RODAS 4(3) (Hairer & Wanner, HNW II, Sec. IV.7, in the
/// transformed variables of the code `RODAS`, full finite-difference Jacobian) and by the
/// Rosenbrock–W method ROS34PW2 (Rang & Angermann 2005, standard form, W on the problem's
/// declared stiff blocks).
pub(super) trait Scheme {
    /// The tableau: a_ij, α_i, b_j, e_j.
    const TABLEAU: Rosenbrock;

    /// err^{1/(q+1)} for the embedded order q, the root in the step-size controller.
    fn error_root(err: f64) -> f64;

    /// Forms the Jacobian information of the step at the present (`run.t`, `run.x`), with
    /// `w.f0` = f(t_n, x_n); `w.ys` and `w.dy` are free scratch. Counts its evaluations and the
    /// Jacobian in `run.stats`. False if an entry is not finite.
    fn form_jacobian<P: DdeProblem + ?Sized>(
        &mut self,
        run: &mut Run<'_>,
        problem: &mut P,
        w: &mut RosWork,
    ) -> bool;

    /// Factorises I/(hγ) − W for a step of length `hh`. False if it is singular.
    fn factor(&mut self, hh: f64) -> bool;

    /// Solves the linear equation of stage `i` for `k[i]`, with `f` the stage derivative
    /// f(t + α_i h, y_i) (f(t_n, x_n) for the first stage) and `k[..i]` the earlier stages.
    fn solve_stage(&mut self, i: usize, hh: f64, f: &[f64], k: &mut [Vec<f64>]);

    /// Writes the continuous extension of the step from `x` to `ynew` with stages `k` into a
    /// coefficient slot of the dense history.
    fn dense(slot: &mut [f64], x: &[f64], ynew: &[f64], k: &[Vec<f64>]);
}

/// The buffers every Rosenbrock scheme uses, allocated once per solve.
pub(super) struct RosWork {
    /// f(t_n, x_n).
    pub(super) f0: Vec<f64>,
    /// Whether `f0` holds f at the present.
    pub(super) f0_current: bool,
    /// The stages k_1, …, k_s.
    k: Vec<Vec<f64>>,
    /// Stage argument (scratch between stages).
    pub(super) ys: Vec<f64>,
    /// Stage derivative (scratch between stages).
    pub(super) dy: Vec<f64>,
    /// The new state.
    ynew: Vec<f64>,
    /// The new state of the previous fixed-point pass.
    yprev: Vec<f64>,
    /// The error estimate Σ e_j k_j.
    err: Vec<f64>,
}

impl TrialState for RosWork {
    fn keep_previous(&mut self) {
        self.yprev.copy_from_slice(&self.ynew);
    }
    fn previous_and_new(&self) -> (&[f64], &[f64]) {
        (&self.yprev, &self.ynew)
    }
}

impl RosWork {
    /// Buffers for a state of `dim` components and the stages of scheme `S`, with `f0` not yet
    /// evaluated.
    pub(super) fn new<S: Scheme>(dim: usize) -> Self {
        Self {
            f0: vec![0.0; dim],
            f0_current: false,
            k: (0..S::TABLEAU.alpha.len())
                .map(|_| vec![0.0; dim])
                .collect(),
            ys: vec![0.0; dim],
            dy: vec![0.0; dim],
            ynew: vec![0.0; dim],
            yprev: vec![0.0; dim],
            err: vec![0.0; dim],
        }
    }
}

/// Component `q` of Σ_j c_j k_j over the given coefficients, summed left to right from the
/// first term (0 for none).
pub(super) fn combination(coefs: &[f64], k: &[Vec<f64>], q: usize) -> f64 {
    let mut terms = coefs.iter().zip(k).map(|(c, kj)| c * kj[q]);
    let first = terms.next().unwrap_or(0.0);
    terms.fold(first, |s, t| s + t)
}

/// out = x + Σ_j c_j k_j, term by term in order, skipping zero coefficients.
fn add_combination(out: &mut [f64], x: &[f64], coefs: &[f64], k: &[Vec<f64>]) {
    out.copy_from_slice(x);
    for (&c, kj) in coefs.iter().zip(k) {
        if c != 0.0 {
            for (o, kv) in out.iter_mut().zip(kj) {
                *o += c * kv;
            }
        }
    }
}

/// out = Σ_j c_j k_j, from the first nonzero coefficient on, term by term in order, skipping
/// zero coefficients (0 when all are zero).
pub(super) fn combine_into(out: &mut [f64], coefs: &[f64], k: &[Vec<f64>]) {
    let mut terms = coefs.iter().zip(k).filter(|(c, _)| **c != 0.0);
    match terms.next() {
        Some((&c, kj)) => {
            for (o, kv) in out.iter_mut().zip(kj) {
                *o = c * kv;
            }
        }
        None => out.fill(0.0),
    }
    for (&c, kj) in terms {
        for (o, kv) in out.iter_mut().zip(kj) {
            *o += c * kv;
        }
    }
}

impl Run<'_> {
    /// The stages of a step of scheme `S` from the present to `t_new`, with I/(hγ) − W already
    /// factorised in `scheme`; the new state goes to `w.ynew`. Stage 1 uses `w.f0`; stage i > 1
    /// evaluates f at t + α_i h and y_i = x + Σ_j a_ij k_j against the current history.
    fn rosenbrock_stages<S: Scheme, P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        t_new: f64,
        scheme: &mut S,
        w: &mut RosWork,
    ) {
        let t = self.t;
        let hh = t_new - t;
        let RosWork {
            f0,
            k,
            ys,
            dy,
            ynew,
            ..
        } = w;
        for (i, (&alpha, row)) in S::TABLEAU.alpha.iter().zip(S::TABLEAU.a).enumerate() {
            let f: &[f64] = if i == 0 {
                f0
            } else {
                add_combination(ys, &self.x, row, k);
                let at_end = alpha == 1.0;
                let ti = if at_end { t_new } else { t + alpha * hh };
                self.history.set_left_limit(at_end);
                problem.rhs(ti, ys, &self.history, dy);
                self.history.set_left_limit(false);
                dy
            };
            scheme.solve_stage(i, hh, f, k);
        }
        add_combination(ynew, &self.x, S::TABLEAU.b, k);
        self.stats.rhs_evals += S::TABLEAU.alpha.len() - 1;
    }

    /// RMS of the error estimate Σ e_j k_j of scheme `S` over atol + rtol · max(|x_n|, |x_{n+1}|).
    fn rosenbrock_error<S: Scheme>(&self, w: &mut RosWork) -> f64 {
        let dim = self.x.len();
        if dim == 0 {
            return 0.0;
        }
        combine_into(&mut w.err, S::TABLEAU.e, &w.k);
        let mut sum = 0.0;
        for ((e, x), y) in w.err.iter().zip(&self.x).zip(&w.ynew) {
            let sk = self.opts.atol + self.opts.rtol * x.abs().max(y.abs());
            sum += (e / sk).powi(2);
        }
        (sum / dim as f64).sqrt()
    }

    /// f(t_n, x_n) if `w.f0` does not hold it yet, then the scheme's Jacobian information at
    /// the present. False if either is not finite.
    fn present_jacobian<S: Scheme, P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        scheme: &mut S,
        w: &mut RosWork,
    ) -> bool {
        if !w.f0_current {
            let x = std::mem::take(&mut self.x);
            self.eval(problem, self.t, &x, &mut w.f0);
            self.x = x;
            if !all_finite(&w.f0) {
                return false;
            }
            w.f0_current = true;
        }
        scheme.form_jacobian(self, problem, w)
    }

    /// One attempt of a step to `t_new`: factorisation, stages and error. When the stages read
    /// the history after the present they are recomputed with the step's own continuous
    /// extension until the new state moves by at most [`FIXED_POINT_TOL`] in error-norm units.
    /// `Ok(Some(err))` for a step to judge by its error, `Ok(None)` for one to halve (a singular
    /// I/(hγ) − W, or an iteration not settled within [`super::FIXED_POINT_ITERS`] passes), `Err` when
    /// the new state or its error is not finite.
    fn rosenbrock_attempt<S: Scheme, P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        t_new: f64,
        scheme: &mut S,
        w: &mut RosWork,
    ) -> Result<Option<f64>, Outcome> {
        self.stats.decompositions += 1;
        if !scheme.factor(t_new - self.t) {
            return Ok(None);
        }
        self.history.begin_attempt();
        self.rosenbrock_stages(problem, t_new, scheme, w);
        let settled = self.settle_delayed_arguments(
            t_new,
            w,
            |w| all_finite(&w.ynew),
            |slot, x, w| S::dense(slot, x, &w.ynew, &w.k),
            |run, w| run.rosenbrock_stages(problem, t_new, scheme, w),
        );
        // an unsettled iteration is a rejected step even when its passes blew up: the accepted
        // state is finite, and a shorter step iterates less far ahead
        if !settled {
            return Ok(None);
        }
        let err = self.rosenbrock_error::<S>(w);
        if !err.is_finite() || !all_finite(&w.ynew) {
            return Err(non_finite(self.t));
        }
        Ok(Some(err))
    }

    /// Records the accepted step to `t_new` (its continuous extension, then the new state) and
    /// does the bookkeeping of [`Run::accept`]; `w.f0` is stale from then on.
    fn rosenbrock_accept<S: Scheme, P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        t_new: f64,
        landing: bool,
        w: &mut RosWork,
    ) -> Result<(), Outcome> {
        let slot = self.history.push_step(self.t, t_new);
        S::dense(slot, &self.x, &w.ynew, &w.k);
        std::mem::swap(&mut self.x, &mut w.ynew);
        w.f0_current = false;
        self.accept(problem, t_new, landing, None)
    }

    /// Steps of scheme `S` from the present with proposed step `h` (and `w.f0` = f(t, x) if
    /// `w.f0_current`), until the run ends or `hand_back(scheme, h_next)` asks, after an
    /// accepted step, for the other method to take over.
    ///
    /// The Jacobian information and f(t_n, x_n) are formed once per step and kept across its
    /// rejected attempts (only I/(hγ) − W is factorised again); step control as in Hairer's
    /// Rosenbrock codes (h_new = h / clamp(err^{1/(q+1)} / 0.9, 1/6, 5) with Gustafsson's
    /// predictive controller). A singular I/(hγ) − W halves the step, and so does a step whose
    /// delayed-argument iteration does not settle.
    pub(super) fn rosenbrock_leg<S: Scheme, P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        scheme: &mut S,
        w: &mut RosWork,
        mut h: f64,
        mut hand_back: impl FnMut(&S, f64) -> bool,
    ) -> Leg {
        let opts = self.opts;
        let mut jac_current = false;
        let mut last_rejected = false;
        let mut control = PredictiveControl::new(S::error_root);
        loop {
            if self.t >= self.t_end {
                return Leg::Done(Outcome::Completed);
            }
            if self.attempts >= opts.max_steps {
                return Leg::Done(Outcome::MaxStepsReached { t: self.t });
            }
            let t = self.t;
            if !jac_current {
                if !self.present_jacobian(problem, scheme, w) {
                    return Leg::Done(non_finite(t));
                }
                jac_current = true;
            }
            let (t_new, landing) = self.plan(h, opts.h_max);
            let hh = t_new - t;
            if hh.is_nan() || hh <= 0.0 {
                return Leg::Done(Outcome::StepSizeUnderflow { t, h: hh });
            }
            self.attempts += 1;
            let retry = match self.rosenbrock_attempt(problem, t_new, scheme, w) {
                Err(outcome) => return Leg::Done(outcome),
                Ok(None) => 0.5 * hh,
                Ok(Some(err)) => {
                    let fac = control.factor(err, hh);
                    if err > 1.0 {
                        hh / fac
                    } else {
                        h = step_after_accept(hh / fac, hh, h, last_rejected, landing, opts.h_max);
                        last_rejected = false;
                        jac_current = false;
                        if let Err(outcome) =
                            self.rosenbrock_accept::<S, P>(problem, t_new, landing, w)
                        {
                            return Leg::Done(outcome);
                        }
                        if hand_back(scheme, h) {
                            return Leg::Switch { h };
                        }
                        continue;
                    }
                }
            };
            last_rejected = true;
            match self.reject(t, retry) {
                Ok(next) => h = next,
                Err(outcome) => return Leg::Done(outcome),
            }
        }
    }
}
