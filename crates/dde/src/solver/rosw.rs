//! The Rosenbrock–W loop (ROS34PW2) and the DOPRI5 ↔ ROS34PW2 switching of [`Method::Auto`],
//! sharing the landing schedule, the dense history, the delayed-argument iteration, output
//! sampling and the stop conditions with the other methods.
//!
//! [`Method::Auto`]: crate::Method::Auto

use super::{
    FIXED_POINT_ITERS, FIXED_POINT_TOL, Leg, PredictiveControl, Run, Work, all_finite, non_finite,
    step_after_accept,
};
use std::ops::Range;

use crate::history::{DenseHistory, NCOEF};
use crate::lu::Lu;
use crate::problem::DdeProblem;
use crate::solution::Outcome;
use crate::tableau::ros34pw2::*;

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

/// Buffers of the W-method, allocated once per solve.
struct WWork {
    source: Source,
    blocks: Blocks,
    /// f(t_n, x_n).
    f0: Vec<f64>,
    /// W at (t_n, x_n) on the blocks, block after block, row-major.
    jac: Vec<f64>,
    /// ‖W‖∞.
    rho: f64,
    /// One factorisation of I/(hγ) − W_b per block.
    lus: Vec<Lu>,
    /// A right-hand side restricted to a block.
    sub: Vec<f64>,
    k: [Vec<f64>; 4],
    /// Stage argument.
    ys: Vec<f64>,
    /// Stage derivative.
    dy: Vec<f64>,
    /// Σ_j γ_ij k_j of the stage.
    g: Vec<f64>,
    ynew: Vec<f64>,
    yprev: Vec<f64>,
}

impl WWork {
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
            f0: vec![0.0; dim],
            rho: 0.0,
            sub: vec![0.0; widest],
            k: std::array::from_fn(|_| vec![0.0; dim]),
            ys: vec![0.0; dim],
            dy: vec![0.0; dim],
            g: vec![0.0; dim],
            ynew: vec![0.0; dim],
            yprev: vec![0.0; dim],
        }
    }

    /// Factorises I/(hγ) − W_b for every block. False if one is singular.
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
}

/// Stage `i` of ROS34PW2: k_i = (I − hγW)⁻¹ h (f + W g) with `f` = `r.dy` (or `r.f0` for the
/// first stage, which has g = 0). Outside the blocks W vanishes, so there k_i = h f; on each
/// block (I/(hγ) − W_b) k = (f + W_b g)/γ is solved with its factors.
fn stage(r: &mut WWork, i: usize, hh: f64) {
    let WWork {
        blocks,
        f0,
        jac,
        lus,
        sub,
        k,
        dy,
        g,
        ..
    } = r;
    let f: &[f64] = if i == 0 { f0 } else { dy };
    let ki = &mut k[i];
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

/// Writes the continuous extension x + Σ_i (P_i1 θ + P_i2 θ² + P_i3 θ³) k_i of the step from `x`
/// in `r` into a coefficient slot. With a, b, c the θ, θ², θ³ coefficients, the quartic form
/// r1 + θ(r2 + (1 − θ)(r3 + θ r4)) has r1 = x, r2 = x_new − x = a + b + c, r3 = a − r2, r4 = −c.
fn w_dense(slot: &mut [f64], x: &[f64], r: &WWork) {
    let [k1, k2, k3, k4] = &r.k;
    for (i, c) in slot.chunks_exact_mut(NCOEF).enumerate() {
        let ks = [k1[i], k2[i], k3[i], k4[i]];
        let a: f64 = DENSE.iter().zip(&ks).map(|(p, k)| p[0] * k).sum();
        let cubic: f64 = DENSE.iter().zip(&ks).map(|(p, k)| p[2] * k).sum();
        c[0] = x[i];
        c[1] = r.ynew[i] - x[i];
        c[2] = a - c[1];
        c[3] = -cubic;
        c[4] = 0.0;
    }
}

impl Run<'_> {
    /// W at the present: the problem's estimate on its blocks, or forward differences of f (one
    /// evaluation per column) when it declares none; then ‖W‖∞. False if an entry is not finite.
    fn w_jacobian<P: DdeProblem + ?Sized>(&mut self, problem: &mut P, r: &mut WWork) -> bool {
        r.jac.fill(0.0);
        match r.source {
            Source::Estimate => {
                problem.jacobian_estimate(self.t, &self.x, &self.history, &mut r.jac);
            }
            Source::Differences => {
                self.difference_jacobian(problem, &r.f0, &mut r.ys, &mut r.dy, &mut r.jac);
            }
        }
        self.stats.jacobians += 1;
        r.rho = r.blocks.inf_norm(&r.jac);
        r.rho.is_finite()
    }

    /// The four stages of a ROS34PW2 step from the present to `t_new` with I/(hγ) − W factorised;
    /// the new state goes to `r.ynew`. The last stage, at `t_new`, reads the left limits of
    /// delayed terms, as for DOPRI5.
    fn w_stages<P: DdeProblem + ?Sized>(&mut self, problem: &mut P, t_new: f64, r: &mut WWork) {
        let t = self.t;
        let hh = t_new - t;
        let x = &self.x;
        let history = &self.history;
        stage(r, 0, hh);
        {
            let [k1, ..] = &r.k;
            for (((y, g), xi), a) in r.ys.iter_mut().zip(&mut r.g).zip(x).zip(k1) {
                *y = xi + A21 * a;
                *g = G21 * a;
            }
        }
        problem.rhs(t + C2 * hh, &r.ys, history, &mut r.dy);
        stage(r, 1, hh);
        {
            let [k1, k2, ..] = &r.k;
            let stages = k1.iter().zip(k2);
            for (((y, g), xi), (a, b)) in r.ys.iter_mut().zip(&mut r.g).zip(x).zip(stages) {
                *y = xi + A31 * a + A32 * b;
                *g = G31 * a + G32 * b;
            }
        }
        problem.rhs(t + C3 * hh, &r.ys, history, &mut r.dy);
        stage(r, 2, hh);
        {
            let [k1, k2, k3, _] = &r.k;
            let stages = k1.iter().zip(k2).zip(k3);
            for (((y, g), xi), ((a, b), c)) in r.ys.iter_mut().zip(&mut r.g).zip(x).zip(stages) {
                *y = xi + A43 * c;
                *g = G41 * a + G42 * b + G43 * c;
            }
        }
        history.set_left_limit(true);
        problem.rhs(t_new, &r.ys, history, &mut r.dy);
        history.set_left_limit(false);
        stage(r, 3, hh);
        let [k1, k2, k3, k4] = &r.k;
        let stages = k1.iter().zip(k2).zip(k3).zip(k4);
        for ((y, xi), (((a, b), c), d)) in r.ynew.iter_mut().zip(x).zip(stages) {
            *y = xi + B[0] * a + B[1] * b + B[2] * c + B[3] * d;
        }
        self.stats.rhs_evals += 3;
    }

    /// RMS of the embedded error Σ (b_i − b̂_i) k_i over atol + rtol · max(|x_n|, |x_{n+1}|).
    fn w_error(&self, r: &WWork) -> f64 {
        let dim = self.x.len();
        if dim == 0 {
            return 0.0;
        }
        let mut sum = 0.0;
        for i in 0..dim {
            let e: f64 = (0..4).map(|j| (B[j] - B_HAT[j]) * r.k[j][i]).sum();
            let sk = self.opts.atol + self.opts.rtol * self.x[i].abs().max(r.ynew[i].abs());
            sum += (e / sk).powi(2);
        }
        (sum / dim as f64).sqrt()
    }

    /// [`crate::Method::RosenbrockW`] for the whole run.
    pub(super) fn rosenbrock_w<P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        stiff_blocks: Vec<Range<usize>>,
    ) -> Outcome {
        let dim = self.x.len();
        let mut w = Work::new(dim);
        let h = match self.first_stage_and_step(problem, &mut w) {
            Ok(h) => h,
            Err(outcome) => return outcome,
        };
        let mut r = WWork::new(dim, stiff_blocks);
        r.f0.copy_from_slice(&w.k[0]);
        match self.rosenbrock_w_leg(problem, &mut r, h, None) {
            Leg::Done(outcome) => outcome,
            Leg::Switch { .. } => unreachable!("no stiffness monitor, no switch"),
        }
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
        let mut w = Work::new(dim);
        let mut monitor = Stiffness::new(Blocks::new(stiff_blocks.clone()));
        let mut r = WWork::new(dim, stiff_blocks);
        let mut h = match self.first_stage_and_step(problem, &mut w) {
            Ok(h) => h,
            Err(outcome) => return outcome,
        };
        loop {
            match self.dormand_prince_leg(problem, &mut w, h, Some(&mut monitor)) {
                Leg::Done(outcome) => return outcome,
                Leg::Switch { h: next } => h = next,
            }
            self.stats.switches += 1;
            // The explicit leg ends with f(t, x) in its first-stage slot.
            r.f0.copy_from_slice(&w.k[0]);
            match self.rosenbrock_w_leg(problem, &mut r, h, Some(&mut monitor)) {
                Leg::Done(outcome) => return outcome,
                Leg::Switch { h: next } => h = next,
            }
            self.stats.switches += 1;
            let mut k1 = std::mem::take(&mut w.k[0]);
            let x = std::mem::take(&mut self.x);
            self.eval(problem, self.t, &x, &mut k1);
            self.x = x;
            w.k[0] = k1;
            if !all_finite(&w.k[0]) {
                return non_finite(self.t);
            }
        }
    }

    /// ROS34PW2 steps from the present with `r.f0` = f(t, x) and proposed step `h`, until the run
    /// ends or, with a stiffness monitor, until the stiffness has gone. W and f(t_n, x_n) are
    /// formed once per step and kept across its rejected attempts; step control as for RODAS
    /// with the exponent 1/3 of the embedded 2nd-order solution. A singular I/(hγ) − W halves the
    /// step; a step whose stages read the history after the present is iterated with its own
    /// continuous extension exactly as for DOPRI5.
    fn rosenbrock_w_leg<P: DdeProblem + ?Sized>(
        &mut self,
        problem: &mut P,
        r: &mut WWork,
        mut h: f64,
        mut monitor: Option<&mut Stiffness>,
    ) -> Leg {
        let opts = self.opts;
        let mut f0_current = true;
        let mut jac_current = false;
        let mut last_rejected = false;
        let mut control = PredictiveControl::new(f64::cbrt);
        loop {
            if self.t >= self.t_end {
                return Leg::Done(Outcome::Completed);
            }
            if self.attempts >= opts.max_steps {
                return Leg::Done(Outcome::MaxStepsReached { t: self.t });
            }
            let t = self.t;
            if !jac_current {
                if !f0_current {
                    let x = std::mem::take(&mut self.x);
                    self.eval(problem, t, &x, &mut r.f0);
                    self.x = x;
                    if !all_finite(&r.f0) {
                        return Leg::Done(non_finite(t));
                    }
                    f0_current = true;
                }
                if !self.w_jacobian(problem, r) {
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
            self.stats.decompositions += 1;
            if !r.factor(hh) {
                last_rejected = true;
                match self.reject(t, 0.5 * hh) {
                    Ok(next) => h = next,
                    Err(outcome) => return Leg::Done(outcome),
                }
                continue;
            }
            self.history.begin_attempt();
            self.w_stages(problem, t_new, r);
            let mut settled = true;
            if self.history.overlapped() {
                settled = false;
                for _ in 0..FIXED_POINT_ITERS {
                    if !all_finite(&r.ynew) {
                        break;
                    }
                    let slot = self.history.set_trial(t_new);
                    w_dense(slot, &self.x, r);
                    r.yprev.copy_from_slice(&r.ynew);
                    self.w_stages(problem, t_new, r);
                    if self.scaled_rms(&r.yprev, &r.ynew) <= FIXED_POINT_TOL {
                        settled = true;
                        break;
                    }
                }
            }
            let err = self.w_error(r);
            if !err.is_finite() || !all_finite(&r.ynew) {
                return Leg::Done(non_finite(t));
            }
            if !settled {
                last_rejected = true;
                match self.reject(t, 0.5 * hh) {
                    Ok(next) => h = next,
                    Err(outcome) => return Leg::Done(outcome),
                }
                continue;
            }
            let fac = control.factor(err, hh);
            if err <= 1.0 {
                h = step_after_accept(hh / fac, hh, h, last_rejected, landing, opts.h_max);
                last_rejected = false;
                let slot = self.history.push_step(t, t_new);
                w_dense(slot, &self.x, r);
                std::mem::swap(&mut self.x, &mut r.ynew);
                if let Err(outcome) = self.accept(problem, t_new, landing, None) {
                    return Leg::Done(outcome);
                }
                f0_current = false;
                jac_current = false;
                if let Some(m) = monitor.as_deref_mut()
                    && m.nonstiff(r.rho, h)
                {
                    return Leg::Switch { h };
                }
            } else {
                last_rejected = true;
                match self.reject(t, hh / fac) {
                    Ok(next) => h = next,
                    Err(outcome) => return Leg::Done(outcome),
                }
            }
        }
    }
}
