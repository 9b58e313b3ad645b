//! The Rosenbrock–W method ROS34PW2 (Rang & Angermann 2005) as a [`Scheme`] of the shared
//! Rosenbrock loop, with W on the problem's declared stiff blocks (each factorised on its own),
//! and the DOPRI5 ↔ ROS34PW2 switching of [`Method::Auto`].
//!
//! [`Method::Auto`]: crate::Method::Auto

use super::rosenbrock::{RosWork, Scheme, combine_into};
use super::{Leg, Run, Work, all_finite, finished, non_finite};
use std::ops::Range;

use crate::history::{DenseHistory, NCOEF};
use crate::lu::Lu;
use crate::problem::DdeProblem;
use crate::solution::Outcome;
use crate::tableau::Rosenbrock;
use crate::tableau::ros34pw2::{DENSE, G, GAMMA, TABLEAU};

/// DOPRI5 hands over to the W-method once h‖W‖∞ has exceeded this on [`ENTER_STEPS`]
/// consecutive accepted steps: DOPRI5's stability interval on the negative real axis ends near
/// −3.3, so its steps are then held by stability, not accuracy.
const ENTER_RATIO: f64 = 2.0;
/// See [`ENTER_RATIO`].
const ENTER_STEPS: usize = 2;
/// The W-method hands back once h‖W‖∞ has stayed below this on [`EXIT_STEPS`] consecutive
/// accepted steps (the stiff modes have gone, or are slow enough for DOPRI5 at that step). The
/// W-method is only of order 3, so it should not linger: on the ship loop, staying 50 steps
/// instead of 5 costs 40 % more evaluations, while the thresholds themselves (1–3 in, 0.5–1.5 out)
/// change the cost by under 5 %.
const EXIT_RATIO: f64 = 1.0;
/// See [`EXIT_RATIO`].
const EXIT_STEPS: usize = 5;

/// The stiff blocks of an estimate and where each block's entries start in the buffer.
#[derive(Debug, Clone)]
struct Blocks {
    ranges: Vec<Range<usize>>,
    offsets: Vec<usize>,
    len: usize,
}

impl Blocks {
    fn new(ranges: Vec<Range<usize>>) -> Self {
        let mut offsets = Vec::with_capacity(ranges.len());
        let mut len = 0;
        for r in &ranges {
            offsets.push(len);
            len += r.len() * r.len();
        }
        Self {
            ranges,
            offsets,
            len,
        }
    }

    /// ‖W‖∞ (largest absolute row sum) of the block-diagonal estimate in `buf`; NaN if an entry
    /// is not finite.
    fn inf_norm(&self, buf: &[f64]) -> f64 {
        let mut rho: f64 = 0.0;
        for (r, &o) in self.ranges.iter().zip(&self.offsets) {
            let s = r.len();
            for row in buf[o..o + s * s].chunks_exact(s) {
                let sum: f64 = row.iter().map(|v| v.abs()).sum();
                if !sum.is_finite() {
                    return f64::NAN;
                }
                rho = rho.max(sum);
            }
        }
        rho
    }
}

/// The stiffness test of [`crate::Method::Auto`], on the size of the problem's Jacobian
/// estimate times the step, with hysteresis between the two directions.
pub(super) struct Stiffness {
    blocks: Blocks,
    jac: Vec<f64>,
    count: usize,
}

impl Stiffness {
    fn new(blocks: Blocks) -> Self {
        Self {
            jac: vec![0.0; blocks.len],
            blocks,
            count: 0,
        }
    }

    /// After an accepted DOPRI5 step to (t, x) with next step `h`: true once the steps have been
    /// stability-limited for [`ENTER_STEPS`] steps.
    pub(super) fn stiff_for_explicit<P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        history: &DenseHistory,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> bool {
        self.jac.fill(0.0);
        problem.jacobian_estimate(t, x, history, &mut self.jac);
        let rho = self.blocks.inf_norm(&self.jac);
        self.count = if h * rho > ENTER_RATIO {
            self.count + 1
        } else {
            0
        };
        let stiff = self.count >= ENTER_STEPS;
        if stiff {
            self.count = 0;
        }
        stiff
    }

    /// After an accepted W step whose Jacobian estimate had ‖W‖∞ = `rho`, with next step `h`:
    /// true once the stiffness has been gone for [`EXIT_STEPS`] steps.
    fn nonstiff(&mut self, rho: f64, h: f64) -> bool {
        self.count = if h * rho < EXIT_RATIO {
            self.count + 1
        } else {
            0
        };
        let gone = self.count >= EXIT_STEPS;
        if gone {
            self.count = 0;
        }
        gone
    }
}

/// Where W comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    /// The problem's [`DdeProblem::jacobian_estimate`] on its stiff blocks.
    Estimate,
    /// Forward differences of f: one dense block over the whole state.
    Differences,
}

/// The linear algebra of ROS34PW2 on the blocks of W, allocated once per solve.
struct Ros34pw2 {
    source: Source,
    blocks: Blocks,
    /// W at (t_n, x_n) on the blocks, block after block, row-major.
    jac: Vec<f64>,
    /// ‖W‖∞.
    rho: f64,
    /// One factorisation of I/(hγ) − W_b per block.
    lus: Vec<Lu>,
    /// A right-hand side restricted to a block.
    sub: Vec<f64>,
    /// Σ_j γ_ij k_j of the stage.
    g: Vec<f64>,
}

impl Ros34pw2 {
    /// Buffers for the problem's stiff blocks, or for one dense difference block when it
    /// declares none.
    fn new(dim: usize, stiff_blocks: Vec<Range<usize>>) -> Self {
        let (source, ranges) = if stiff_blocks.is_empty() {
            (Source::Differences, std::iter::once(0..dim).collect())
        } else {
            (Source::Estimate, stiff_blocks)
        };
        let blocks = Blocks::new(ranges);
        let widest = blocks.ranges.iter().map(|r| r.len()).max().unwrap_or(0);
        Self {
            source,
            lus: blocks.ranges.iter().map(|r| Lu::new(r.len())).collect(),
            jac: vec![0.0; blocks.len],
            blocks,
            rho: 0.0,
            sub: vec![0.0; widest],
            g: vec![0.0; dim],
        }
    }
}

impl Scheme for Ros34pw2 {
    const TABLEAU: Rosenbrock = TABLEAU;

    /// err^⅓ (embedded order 2).
    fn error_root(err: f64) -> f64 {
        err.cbrt()
    }

    /// W at the present: the problem's estimate on its blocks, or forward differences of f (one
    /// evaluation per column) when it declares none; then ‖W‖∞. No ∂f/∂t: a W-method keeps its
    /// order with any W, which may take the time column as 0.
    fn form_jacobian<P: DdeProblem + ?Sized>(
        &mut self,
        run: &mut Run<'_>,
        problem: &mut P,
        w: &mut RosWork,
    ) -> bool {
        self.jac.fill(0.0);
        match self.source {
            Source::Estimate => {
                problem.jacobian_estimate(run.t, &run.x, &run.history, &mut self.jac);
            }
            Source::Differences => {
                run.difference_jacobian(problem, &w.f0, &mut w.ys, &mut w.dy, &mut self.jac);
            }
        }
        run.stats.jacobians += 1;
        self.rho = self.blocks.inf_norm(&self.jac);
        self.rho.is_finite()
    }

    /// Factorises I/(hγ) − W_b for every block.
    fn factor(&mut self, hh: f64) -> bool {
        let diag = 1.0 / (hh * GAMMA);
        let Self {
            blocks, jac, lus, ..
        } = self;
        blocks
            .ranges
            .iter()
            .zip(&blocks.offsets)
            .zip(lus.iter_mut())
            .all(|((r, &o), lu)| lu.factor_shifted(diag, &jac[o..o + r.len() * r.len()]))
    }

    /// (I − hγW) k_i = h f_i + hW g with g = Σ_j γ_ij k_j (g = 0 for the first stage). Outside
    /// the blocks W vanishes, so there k_i = h f_i; on each block (I/(hγ) − W_b) k = (f + W_b g)/γ
    /// is solved with its factors.
    fn solve_stage(&mut self, i: usize, hh: f64, f: &[f64], k: &mut [Vec<f64>]) {
        let Self {
            blocks,
            jac,
            lus,
            sub,
            g,
            ..
        } = self;
        let (done, rest) = k.split_at_mut(i);
        let ki = &mut rest[0];
        if i > 0 {
            combine_into(g, G[i], done);
        }
        for (kc, fc) in ki.iter_mut().zip(f) {
            *kc = hh * fc;
        }
        for ((range, &o), lu) in blocks.ranges.iter().zip(&blocks.offsets).zip(lus.iter()) {
            let s = range.len();
            let w = &jac[o..o + s * s];
            let (fb, gb) = (&f[range.clone()], &g[range.clone()]);
            for (a, v) in sub[..s].iter_mut().enumerate() {
                let mut acc = fb[a];
                if i > 0 {
                    acc += w[a * s..(a + 1) * s]
                        .iter()
                        .zip(gb)
                        .map(|(wa, gc)| wa * gc)
                        .sum::<f64>();
                }
                *v = acc / GAMMA;
            }
            lu.solve(&mut sub[..s]);
            ki[range.clone()].copy_from_slice(&sub[..s]);
        }
    }

    /// x + Σ_i (P_i1 θ + P_i2 θ² + P_i3 θ³) k_i. With a, b, c the θ, θ², θ³ coefficients, the
    /// quartic form r1 + θ(r2 + (1 − θ)(r3 + θ r4)) has r1 = x, r2 = x_new − x = a + b + c,
    /// r3 = a − r2, r4 = −c.
    fn dense(slot: &mut [f64], x: &[f64], ynew: &[f64], k: &[Vec<f64>]) {
        for (q, c) in slot.chunks_exact_mut(NCOEF).enumerate() {
            let ks = [k[0][q], k[1][q], k[2][q], k[3][q]];
            let a: f64 = DENSE.iter().zip(&ks).map(|(p, k)| p[0] * k).sum();
            let cubic: f64 = DENSE.iter().zip(&ks).map(|(p, k)| p[2] * k).sum();
            c[0] = x[q];
            c[1] = ynew[q] - x[q];
            c[2] = a - c[1];
            c[3] = -cubic;
            c[4] = 0.0;
        }
    }
}

impl Run<'_> {
    /// [`crate::Method::RosenbrockW`] for the whole run.
    pub(super) fn rosenbrock_w<P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        stiff_blocks: Vec<Range<usize>>,
    ) -> Outcome {
        let dim = self.x.len();
        let mut first = Work::new(dim);
        let h = match self.first_stage_and_step(problem, &mut first) {
            Ok(h) => h,
            Err(outcome) => return outcome,
        };
        let mut scheme = Ros34pw2::new(dim, stiff_blocks);
        let mut w = RosWork::new::<Ros34pw2>(dim);
        w.f0.copy_from_slice(&first.k[0]);
        w.f0_current = true;
        finished(self.rosenbrock_leg(problem, &mut scheme, &mut w, h, |_, _| false))
    }

    /// [`crate::Method::Auto`]: DOPRI5 legs and ROS34PW2 legs, alternating at the switches of
    /// the stiffness test; plain DOPRI5 when the problem declares no stiff blocks.
    pub(super) fn auto<P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        stiff_blocks: Vec<Range<usize>>,
    ) -> Outcome {
        if stiff_blocks.is_empty() {
            return self.dormand_prince(problem);
        }
        let dim = self.x.len();
        let mut explicit = Work::new(dim);
        let mut monitor = Stiffness::new(Blocks::new(stiff_blocks.clone()));
        let mut scheme = Ros34pw2::new(dim, stiff_blocks);
        let mut w = RosWork::new::<Ros34pw2>(dim);
        let mut h = match self.first_stage_and_step(problem, &mut explicit) {
            Ok(h) => h,
            Err(outcome) => return outcome,
        };
        loop {
            match self.dormand_prince_leg(problem, &mut explicit, h, Some(&mut monitor)) {
                Leg::Done(outcome) => return outcome,
                Leg::Switch { h: next } => h = next,
            }
            self.stats.switches += 1;
            // The explicit leg ends with f(t, x) in its first-stage slot.
            w.f0.copy_from_slice(&explicit.k[0]);
            w.f0_current = true;
            let gone = |s: &Ros34pw2, h| monitor.nonstiff(s.rho, h);
            match self.rosenbrock_leg(problem, &mut scheme, &mut w, h, gone) {
                Leg::Done(outcome) => return outcome,
                Leg::Switch { h: next } => h = next,
            }
            self.stats.switches += 1;
            let mut k1 = std::mem::take(&mut explicit.k[0]);
            let x = std::mem::take(&mut self.x);
            self.eval(problem, self.t, &x, &mut k1);
            self.x = x;
            explicit.k[0] = k1;
            if !all_finite(&explicit.k[0]) {
                return non_finite(self.t);
            }
        }
    }
}
