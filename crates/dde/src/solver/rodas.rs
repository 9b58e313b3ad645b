//! RODAS 4(3) (Hairer & Wanner, HNW II, Sec. IV.7) as a [`Scheme`] of the shared Rosenbrock
//! loop: a full finite-difference Jacobian with ∂f/∂t, one dense factorisation of
//! E = I/(hγ) − J per attempt, and the stages in the transformed variables of the code `RODAS`.

use super::rosenbrock::{RosWork, Scheme, combination};
use super::{Run, Work, all_finite, finished, increment};
use crate::history::NCOEF;
use crate::lu::Lu;
use crate::problem::DdeProblem;
use crate::solution::Outcome;
use crate::tableau::Rosenbrock;
use crate::tableau::rodas::{C, D, DENSE, GAMMA, TABLEAU};

/// The linear algebra of RODAS, allocated once per solve.
struct Rodas {
    /// ∂f/∂t at (t_n, x_n).
    ft: Vec<f64>,
    /// ∂f/∂x at (t_n, x_n), row-major.
    jac: Vec<f64>,
    /// The factors of E = I/(hγ) − J.
    lu: Lu,
}

impl Rodas {
    fn new(dim: usize) -> Self {
        Self {
            ft: vec![0.0; dim],
            jac: vec![0.0; dim * dim],
            lu: Lu::new(dim),
        }
    }
}

impl Scheme for Rodas {
    const TABLEAU: Rosenbrock = TABLEAU;

    /// err^¼ (embedded order 3).
    fn error_root(err: f64) -> f64 {
        err.powf(0.25)
    }

    /// ∂f/∂x by forward differences (one right-hand-side evaluation per column) and ∂f/∂t (one
    /// more), both at the present against the current history.
    fn form_jacobian<P: DdeProblem + ?Sized>(
        &mut self,
        run: &mut Run<'_>,
        problem: &mut P,
        w: &mut RosWork,
    ) -> bool {
        let t = run.t;
        run.difference_jacobian(problem, &w.f0, &mut w.ys, &mut w.dy, &mut self.jac);
        let delta = increment(t);
        let t_delta = t + delta;
        problem.rhs(t_delta, &run.x, &run.history, &mut w.dy);
        let delta = t_delta - t;
        for ((ft, dy), f0) in self.ft.iter_mut().zip(&w.dy).zip(&w.f0) {
            *ft = (dy - f0) / delta;
        }
        run.stats.rhs_evals += 1;
        run.stats.jacobians += 1;
        all_finite(&self.jac) && all_finite(&self.ft)
    }

    fn factor(&mut self, hh: f64) -> bool {
        self.lu.factor_shifted(1.0 / (hh * GAMMA), &self.jac)
    }

    /// E k_i = f_i + d_i h ∂f/∂t + Σ_j (c_ij / h) k_j. Stage 2 has one coupling term, formed
    /// as (c_21 / h)·k_1; the later stages form (1/h)·Σ_j c_ij k_j.
    fn solve_stage(&mut self, i: usize, hh: f64, f: &[f64], k: &mut [Vec<f64>]) {
        let inv = 1.0 / hh;
        let d = D[i];
        let row = C[i];
        let (done, rest) = k.split_at_mut(i);
        let ki = &mut rest[0];
        for (q, v) in ki.iter_mut().enumerate() {
            let mut s = f[q];
            if d != 0.0 {
                s += hh * d * self.ft[q];
            }
            match row {
                [] => {}
                [c] => s += inv * c * done[0][q],
                _ => s += inv * combination(row, done, q),
            }
            *v = s;
        }
        self.lu.solve(ki);
    }

    /// x (1 − θ) + θ (x_new + (1 − θ) (q2 + θ q3)) is the quartic form with r1 = x,
    /// r2 = x_new − x, r3 = q2, r4 = q3, r5 = 0.
    fn dense(slot: &mut [f64], x: &[f64], ynew: &[f64], k: &[Vec<f64>]) {
        for (q, c) in slot.chunks_exact_mut(NCOEF).enumerate() {
            c[0] = x[q];
            c[1] = ynew[q] - x[q];
            c[2] = combination(&DENSE[0], k, q);
            c[3] = combination(&DENSE[1], k, q);
            c[4] = 0.0;
        }
    }
}

impl Run<'_> {
    /// [`crate::Method::Rodas4`] for the whole run: adaptive RODAS 4(3) with its Jacobian and
    /// ∂f/∂t formed once per step, step control h / clamp(err^¼ / 0.9, 1/6, 5), and steps
    /// longer than a delay iterated with their own continuous extension as for DOPRI5.
    pub(super) fn rodas<P: DdeProblem + ?Sized>(&mut self, problem: &mut P) -> Outcome {
        let dim = self.x.len();
        let mut w = RosWork::new::<Rodas>(dim);
        let h = match self.opts.h_init {
            Some(h) => h,
            None => {
                let mut first = Work::new(dim);
                match self.first_stage_and_step(problem, &mut first) {
                    Ok(h) => {
                        w.f0.copy_from_slice(&first.k[0]);
                        w.f0_current = true;
                        h
                    }
                    Err(outcome) => return outcome,
                }
            }
        };
        finished(self.rosenbrock_leg(problem, &mut Rodas::new(dim), &mut w, h, |_, _| false))
    }
}
