//! The Rosenbrock loop: RODAS 4(3) (Hairer & Wanner) with a finite-difference Jacobian, sharing
//! the landing schedule, the dense history, the delayed-argument iteration, output sampling and
//! the stop conditions with the explicit methods.

use super::{
    FIXED_POINT_ITERS, FIXED_POINT_TOL, PredictiveControl, Run, Work, all_finite, increment,
    non_finite, step_after_accept,
};
use crate::history::NCOEF;
use crate::lu::Lu;
use crate::problem::DdeProblem;
use crate::solution::Outcome;
use crate::tableau::rodas::*;

/// Buffers of the Rosenbrock method, allocated once per solve.
struct RosWork {
    /// f(t_n, x_n).
    f0: Vec<f64>,
    /// ∂f/∂t at (t_n, x_n).
    ft: Vec<f64>,
    /// ∂f/∂x at (t_n, x_n), row-major.
    jac: Vec<f64>,
    lu: Lu,
    k: [Vec<f64>; 6],
    /// Stage argument, and finally the new state.
    ys: Vec<f64>,
    /// Stage derivative.
    dy: Vec<f64>,
    ynew: Vec<f64>,
    yprev: Vec<f64>,
}

impl RosWork {
    fn new(dim: usize) -> Self {
        Self {
            f0: vec![0.0; dim],
            ft: vec![0.0; dim],
            jac: vec![0.0; dim * dim],
            lu: Lu::new(dim),
            k: std::array::from_fn(|_| vec![0.0; dim]),
            ys: vec![0.0; dim],
            dy: vec![0.0; dim],
            ynew: vec![0.0; dim],
            yprev: vec![0.0; dim],
        }
    }
}

impl Run<'_> {
    /// ∂f/∂x by forward differences (one right-hand-side evaluation per column) and ∂f/∂t (one
    /// more), both at the present against the current history, with `r.f0` = f(t_n, x_n).
    /// False if an entry is not finite.
    fn jacobian<P: DdeProblem + ?Sized>(&mut self, problem: &mut P, r: &mut RosWork) -> bool {
        let t = self.t;
        self.difference_jacobian(problem, &r.f0, &mut r.ys, &mut r.dy, &mut r.jac);
        let delta = increment(t);
        let t_delta = t + delta;
        problem.rhs(t_delta, &self.x, &self.history, &mut r.dy);
        let delta = t_delta - t;
        for ((ft, dy), f0) in r.ft.iter_mut().zip(&r.dy).zip(&r.f0) {
            *ft = (dy - f0) / delta;
        }
        self.stats.rhs_evals += 1;
        self.stats.jacobians += 1;
        all_finite(&r.jac) && all_finite(&r.ft)
    }

    /// The six stages of a RODAS step from the present to `t_new` with E = I/(hγ) − J already
    /// factorised in `r.lu`; the new state goes to `r.ynew`, the error estimate is `r.k[5]`.
    /// The two stages at `t_new` read the left limits of delayed terms, as for DOPRI5.
    fn rodas_stages<P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        t_new: f64,
        r: &mut RosWork,
    ) {
        let t = self.t;
        let hh = t_new - t;
        let inv = 1.0 / hh;
        let RosWork {
            f0,
            ft,
            lu,
            k,
            ys,
            dy,
            ynew,
            ..
        } = r;
        let [k1, k2, k3, k4, k5, k6] = k;
        let x = &self.x;
        let history = &self.history;
        let n = x.len();
        for i in 0..n {
            k1[i] = f0[i] + hh * D1 * ft[i];
        }
        lu.solve(k1);
        for i in 0..n {
            ys[i] = x[i] + A21 * k1[i];
        }
        problem.rhs(t + C2 * hh, ys, history, dy);
        for i in 0..n {
            k2[i] = dy[i] + hh * D2 * ft[i] + inv * C21 * k1[i];
        }
        lu.solve(k2);
        for i in 0..n {
            ys[i] = x[i] + A31 * k1[i] + A32 * k2[i];
        }
        problem.rhs(t + C3 * hh, ys, history, dy);
        for i in 0..n {
            k3[i] = dy[i] + hh * D3 * ft[i] + inv * (C31 * k1[i] + C32 * k2[i]);
        }
        lu.solve(k3);
        for i in 0..n {
            ys[i] = x[i] + A41 * k1[i] + A42 * k2[i] + A43 * k3[i];
        }
        problem.rhs(t + C4 * hh, ys, history, dy);
        for i in 0..n {
            k4[i] = dy[i] + hh * D4 * ft[i] + inv * (C41 * k1[i] + C42 * k2[i] + C43 * k3[i]);
        }
        lu.solve(k4);
        for i in 0..n {
            ys[i] = x[i] + A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i];
        }
        history.set_left_limit(true);
        problem.rhs(t_new, ys, history, dy);
        for i in 0..n {
            k5[i] = dy[i] + inv * (C51 * k1[i] + C52 * k2[i] + C53 * k3[i] + C54 * k4[i]);
        }
        lu.solve(k5);
        for i in 0..n {
            ys[i] += k5[i];
        }
        problem.rhs(t_new, ys, history, dy);
        history.set_left_limit(false);
        for i in 0..n {
            k6[i] =
                dy[i] + inv * (C61 * k1[i] + C62 * k2[i] + C63 * k3[i] + C64 * k4[i] + C65 * k5[i]);
        }
        lu.solve(k6);
        for i in 0..n {
            ynew[i] = ys[i] + k6[i];
        }
        self.stats.rhs_evals += 5;
    }

    /// RMS of the RODAS error estimate `r.k[5]` over atol + rtol · max(|x_n|, |x_{n+1}|).
    fn rodas_error(&self, r: &RosWork) -> f64 {
        let dim = self.x.len();
        if dim == 0 {
            return 0.0;
        }
        let mut sum = 0.0;
        for ((e, x), y) in r.k[5].iter().zip(&self.x).zip(&r.ynew) {
            let sk = self.opts.atol + self.opts.rtol * x.abs().max(y.abs());
            sum += (e / sk).powi(2);
        }
        (sum / dim as f64).sqrt()
    }

    /// Adaptive RODAS 4(3): the Jacobian and ∂f/∂t are formed once per step at (t_n, x_n) and
    /// kept across its rejected attempts (only E = I/(hγ) − J is factorised again); step control
    /// as in Hairer's code (h_new = h / clamp(err^¼ / 0.9, 1/6, 5) with Gustafsson's predictive
    /// controller). A singular E halves the step. A step whose stages read the history after the
    /// present is iterated with its own continuous extension exactly as for DOPRI5.
    pub(super) fn rodas<P: DdeProblem + ?Sized>(&mut self, problem: &mut P) -> Outcome {
        let dim = self.x.len();
        let mut r = RosWork::new(dim);
        let opts = self.opts;
        let mut h = match opts.h_init {
            Some(h) => h,
            None => {
                let mut w = Work::new(dim);
                let mut k1 = std::mem::take(&mut w.k[0]);
                let x = std::mem::take(&mut self.x);
                self.eval(problem, self.t, &x, &mut k1);
                self.x = x;
                w.k[0] = k1;
                if !all_finite(&w.k[0]) {
                    return non_finite(self.t);
                }
                r.f0.copy_from_slice(&w.k[0]);
                self.initial_step(problem, &mut w)
            }
        };
        let mut f0_current = opts.h_init.is_none();
        let mut jac_current = false;
        let mut last_rejected = false;
        let mut attempts = 0usize;
        let mut control = PredictiveControl::new(|e| e.powf(0.25));
        loop {
            if self.t >= self.t_end {
                return Outcome::Completed;
            }
            if attempts >= opts.max_steps {
                return Outcome::MaxStepsReached { t: self.t };
            }
            let t = self.t;
            if !jac_current {
                if !f0_current {
                    let x = std::mem::take(&mut self.x);
                    self.eval(problem, t, &x, &mut r.f0);
                    self.x = x;
                    if !all_finite(&r.f0) {
                        return non_finite(t);
                    }
                }
                if !self.jacobian(problem, &mut r) {
                    return non_finite(t);
                }
                jac_current = true;
            }
            let (t_new, landing) = self.plan(h, opts.h_max);
            let hh = t_new - t;
            if hh.is_nan() || hh <= 0.0 {
                return Outcome::StepSizeUnderflow { t, h: hh };
            }
            attempts += 1;
            self.stats.decompositions += 1;
            if !r.lu.factor_shifted(1.0 / (hh * GAMMA), &r.jac) {
                last_rejected = true;
                match self.reject(t, 0.5 * hh) {
                    Ok(next) => h = next,
                    Err(outcome) => return outcome,
                }
                continue;
            }
            self.history.begin_attempt();
            self.rodas_stages(problem, t_new, &mut r);
            let mut settled = true;
            if self.history.overlapped() {
                settled = false;
                for _ in 0..FIXED_POINT_ITERS {
                    if !all_finite(&r.ynew) {
                        break;
                    }
                    let slot = self.history.set_trial(t_new);
                    rodas_dense(slot, &self.x, &r);
                    r.yprev.copy_from_slice(&r.ynew);
                    self.rodas_stages(problem, t_new, &mut r);
                    if self.scaled_rms(&r.yprev, &r.ynew) <= FIXED_POINT_TOL {
                        settled = true;
                        break;
                    }
                }
            }
            let err = self.rodas_error(&r);
            if !err.is_finite() || !all_finite(&r.ynew) {
                return non_finite(t);
            }
            if !settled {
                last_rejected = true;
                match self.reject(t, 0.5 * hh) {
                    Ok(next) => h = next,
                    Err(outcome) => return outcome,
                }
                continue;
            }
            let fac = control.factor(err, hh);
            if err <= 1.0 {
                h = step_after_accept(hh / fac, hh, h, last_rejected, landing, opts.h_max);
                last_rejected = false;
                let slot = self.history.push_step(t, t_new);
                rodas_dense(slot, &self.x, &r);
                std::mem::swap(&mut self.x, &mut r.ynew);
                if let Err(outcome) = self.accept(problem, t_new, landing, None) {
                    return outcome;
                }
                f0_current = false;
                jac_current = false;
            } else {
                last_rejected = true;
                match self.reject(t, hh / fac) {
                    Ok(next) => h = next,
                    Err(outcome) => return outcome,
                }
            }
        }
    }
}

/// Writes the RODAS continuous extension of the step from `x` in `r` (state `r.ynew`, stages
/// `r.k`) into a coefficient slot: x (1 − θ) + θ (x_new + (1 − θ) (q2 + θ q3)) is the quartic
/// form with r1 = x, r2 = x_new − x, r3 = q2, r4 = q3, r5 = 0.
fn rodas_dense(slot: &mut [f64], x: &[f64], r: &RosWork) {
    let [k1, k2, k3, k4, k5, _] = &r.k;
    for (i, c) in slot.chunks_exact_mut(NCOEF).enumerate() {
        c[0] = x[i];
        c[1] = r.ynew[i] - x[i];
        c[2] = D21 * k1[i] + D22 * k2[i] + D23 * k3[i] + D24 * k4[i] + D25 * k5[i];
        c[3] = D31 * k1[i] + D32 * k2[i] + D33 * k3[i] + D34 * k4[i] + D35 * k5[i];
        c[4] = 0.0;
    }
}
