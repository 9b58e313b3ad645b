//! The dense history: a ring of accepted steps, each with its continuous extension, plus the
//! tabulated initial history.
//!
//! Every step (and every piece of the tabulated initial history) stores five coefficient vectors
//! r1..r5 of the quartic
//! `p(θ) = r1 + θ (r2 + (1 − θ) (r3 + θ (r4 + (1 − θ) r5)))`, θ = (t − t_start)/(t_end − t_start),
//! which is Hairer's form of the Dormand–Prince continuous extension (HNW I, Sec. II.6, the
//! `CONTD5` layout) and, with r5 = 0, the cubic Hermite interpolant used for RK4. Coefficients are
//! interleaved per component (`coef[5 i + k]`) so one component's lookup touches one cache line.

use std::cell::Cell;

use crate::problem::{DdeProblem, History};

/// Coefficients per component and step.
pub(crate) const NCOEF: usize = 5;

/// Evaluates the quartic continuous extension at θ.
#[inline]
pub(crate) fn quartic(c: &[f64], theta: f64) -> f64 {
    let s1 = 1.0 - theta;
    c[0] + theta * (c[1] + s1 * (c[2] + theta * (c[3] + s1 * c[4])))
}

/// A growable ring buffer of time segments with their coefficients. Pushing reuses the slots of
/// popped segments; memory is only allocated while the ring grows to its steady size.
#[derive(Debug, Clone)]
pub(crate) struct Segments {
    dim: usize,
    cap: usize,
    head: usize,
    len: usize,
    start: Vec<f64>,
    end: Vec<f64>,
    /// Whether the state jumped (a discrete update) at the segment's start.
    jump: Vec<bool>,
    coef: Vec<f64>,
}

impl Segments {
    /// An empty ring for states of dimension `dim`.
    pub(crate) fn new(dim: usize, capacity: usize) -> Self {
        let cap = capacity.max(1).next_power_of_two();
        Self {
            dim,
            cap,
            head: 0,
            len: 0,
            start: vec![0.0; cap],
            end: vec![0.0; cap],
            jump: vec![false; cap],
            coef: vec![0.0; cap * NCOEF * dim],
        }
    }

    /// Number of stored segments.
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    #[inline]
    fn phys(&self, i: usize) -> usize {
        (self.head + i) & (self.cap - 1)
    }

    /// Start time of segment `i` (oldest is 0).
    #[inline]
    pub(crate) fn start(&self, i: usize) -> f64 {
        self.start[self.phys(i)]
    }

    /// End time of segment `i`.
    #[inline]
    pub(crate) fn end(&self, i: usize) -> f64 {
        self.end[self.phys(i)]
    }

    /// True if the state jumped at the start of segment `i`.
    #[inline]
    pub(crate) fn jumps_at_start(&self, i: usize) -> bool {
        self.jump[self.phys(i)]
    }

    /// Appends a segment over [start, end] (`jump`: the state jumped at `start`) and returns its
    /// coefficient slot to fill.
    pub(crate) fn push(&mut self, start: f64, end: f64, jump: bool) -> &mut [f64] {
        if self.len == self.cap {
            self.grow();
        }
        let p = self.phys(self.len);
        self.len += 1;
        self.start[p] = start;
        self.end[p] = end;
        self.jump[p] = jump;
        let stride = NCOEF * self.dim;
        &mut self.coef[p * stride..(p + 1) * stride]
    }

    fn grow(&mut self) {
        let stride = NCOEF * self.dim;
        let new_cap = self.cap * 2;
        let mut start = Vec::with_capacity(new_cap);
        let mut end = Vec::with_capacity(new_cap);
        let mut jump = Vec::with_capacity(new_cap);
        let mut coef = Vec::with_capacity(new_cap * stride);
        for i in 0..self.len {
            let p = self.phys(i);
            start.push(self.start[p]);
            end.push(self.end[p]);
            jump.push(self.jump[p]);
            coef.extend_from_slice(&self.coef[p * stride..(p + 1) * stride]);
        }
        start.resize(new_cap, 0.0);
        end.resize(new_cap, 0.0);
        jump.resize(new_cap, false);
        coef.resize(new_cap * stride, 0.0);
        self.start = start;
        self.end = end;
        self.jump = jump;
        self.coef = coef;
        self.cap = new_cap;
        self.head = 0;
    }

    /// Drops the oldest segment.
    pub(crate) fn pop_front(&mut self) {
        if self.len > 0 {
            self.head = (self.head + 1) & (self.cap - 1);
            self.len -= 1;
        }
    }

    /// Index of the last segment starting at or before `t` (0 if `t` precedes them all).
    /// Tries the cached index and its successor first, then binary search. Requires `len ≥ 1`.
    #[inline]
    pub(crate) fn locate(&self, t: f64, hint: &Cell<usize>) -> usize {
        let n = self.len;
        let fits = |j: usize| self.start(j) <= t && (j + 1 == n || t < self.start(j + 1));
        let j = hint.get();
        if j < n && fits(j) {
            return j;
        }
        if j + 1 < n && fits(j + 1) {
            hint.set(j + 1);
            return j + 1;
        }
        let (mut lo, mut hi) = (0, n);
        while lo < hi {
            let mid = (lo + hi) / 2;
            if self.start(mid) <= t {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        let j = lo.saturating_sub(1);
        hint.set(j);
        j
    }

    #[inline]
    fn theta(&self, p: usize, t: f64) -> f64 {
        (t - self.start[p]) / (self.end[p] - self.start[p])
    }

    /// Writes segment `i`'s interpolant at `t` into `out` (leading components only if shorter).
    #[inline]
    pub(crate) fn eval(&self, i: usize, t: f64, out: &mut [f64]) {
        let p = self.phys(i);
        let theta = self.theta(p, t);
        let base = p * NCOEF * self.dim;
        let coef = &self.coef[base..base + NCOEF * self.dim];
        for (o, c) in out.iter_mut().zip(coef.chunks_exact(NCOEF)) {
            *o = quartic(c, theta);
        }
    }

    /// Component `c` of segment `i`'s interpolant at `t` (`c < dim`).
    #[inline]
    pub(crate) fn eval_component(&self, i: usize, t: f64, c: usize) -> f64 {
        let p = self.phys(i);
        let base = (p * self.dim + c) * NCOEF;
        quartic(&self.coef[base..base + NCOEF], self.theta(p, t))
    }
}

/// Fits the quartic (in the [`quartic`] basis) through values at θ = 0, 1/4, 1/2, 3/4, 1.
pub(crate) fn fit_quartic(v: [f64; 5]) -> [f64; 5] {
    let r1 = v[0];
    let r2 = v[4] - v[0];
    let w1 = v[1] - r1 - 0.25 * r2;
    let w2 = v[2] - r1 - 0.5 * r2;
    let w3 = v[3] - r1 - 0.75 * r2;
    let r4 = 32.0 / 3.0 * (w3 - w1);
    let r5 = 128.0 / 3.0 * (1.5 * w2 - w1 - w3);
    let r3 = 4.0 * (w2 - r4 / 8.0 - r5 / 16.0);
    [r1, r2, r3, r4, r5]
}

/// Deepest bisection of the initial-history window.
const MAX_TABULATION_DEPTH: u32 = 40;
/// Most pieces in the tabulated initial history.
const MAX_TABULATION_PIECES: usize = 1 << 14;

/// Tabulates the initial history on [t0 − max_delay, t0] by quartic pieces, bisecting until each
/// piece matches [`DdeProblem::initial_history`] at its quarter-midpoints to within
/// min(1e-12 (1 + |x|), 1e-3 (atol + rtol |x|)) per component. Exact for polynomial histories up
/// to degree 4. Without delays a single constant piece holds x(t0).
pub(crate) fn tabulate_initial<P: DdeProblem + ?Sized>(
    problem: &P,
    dim: usize,
    t0: f64,
    max_delay: f64,
    rtol: f64,
    atol: f64,
) -> Segments {
    let mut table = Segments::new(dim, 16);
    let mut samples = vec![0.0; 9 * dim];
    if max_delay <= 0.0 {
        problem.initial_history(t0, &mut samples[..dim]);
        let slot = table.push(t0 - 1.0, t0, false);
        for (c, v) in slot.chunks_exact_mut(NCOEF).zip(&samples[..dim]) {
            c.copy_from_slice(&[*v, 0.0, 0.0, 0.0, 0.0]);
        }
        return table;
    }
    // Fit points θ = 0, 1/4, 1/2, 3/4, 1 then check points θ = 1/8, 3/8, 5/8, 7/8.
    const THETAS: [f64; 9] = [0.0, 0.25, 0.5, 0.75, 1.0, 0.125, 0.375, 0.625, 0.875];
    let mut stack: Vec<(f64, f64, u32)> = vec![(t0 - max_delay, t0, 0)];
    let mut fits = vec![[0.0; 5]; dim];
    while let Some((a, b, depth)) = stack.pop() {
        for (k, th) in THETAS.iter().enumerate() {
            let t = if k == 4 { b } else { a + th * (b - a) };
            problem.initial_history(t, &mut samples[k * dim..(k + 1) * dim]);
        }
        let mut accurate = true;
        for (i, fit) in fits.iter_mut().enumerate() {
            let v = [0, 1, 2, 3, 4].map(|k| samples[k * dim + i]);
            *fit = fit_quartic(v);
            if v.iter().any(|x| !x.is_finite()) {
                continue;
            }
            for (k, th) in THETAS.iter().enumerate().skip(5) {
                let exact = samples[k * dim + i];
                let tol = (1e-12 * (1.0 + exact.abs())).min(1e-3 * (atol + rtol * exact.abs()));
                let close = (quartic(fit, *th) - exact).abs() <= tol;
                accurate &= close;
            }
        }
        let budget_left = table.len() + stack.len() + 2 < MAX_TABULATION_PIECES;
        if accurate || depth >= MAX_TABULATION_DEPTH || !budget_left {
            let slot = table.push(a, b, false);
            for (c, fit) in slot.chunks_exact_mut(NCOEF).zip(&fits) {
                c.copy_from_slice(fit);
            }
        } else {
            let mid = 0.5 * (a + b);
            stack.push((mid, b, depth + 1));
            stack.push((a, mid, depth + 1));
        }
    }
    table
}

/// The history served to the right-hand side: tabulated initial history before t0, accepted
/// steps after, and beyond the last accepted time either the extrapolated last step or, once
/// installed, the continuous extension of the step being attempted.
#[derive(Debug)]
pub(crate) struct DenseHistory {
    dim: usize,
    t0: f64,
    initial: Segments,
    steps: Segments,
    t_now: f64,
    x_now: Vec<f64>,
    jump: Vec<f64>,
    jumped: bool,
    keep: f64,
    peak: usize,
    hint_initial: Cell<usize>,
    hint_steps: Cell<usize>,
    /// Continuous extension of the step being attempted (one segment), serving times after the
    /// present once set.
    trial: Segments,
    trial_active: bool,
    /// Set when a lookup asked for a time after the present.
    overlap: Cell<bool>,
    /// While set, a lookup exactly at a discrete update (or at t0) returns the value just before
    /// it: stages at the end of a step integrate the left limit of the delayed term.
    left_limit: Cell<bool>,
    /// Set when a left-limit lookup landed exactly on a discrete update (or on t0).
    hit_jump: Cell<bool>,
}

impl DenseHistory {
    /// A history at t0 with state `x0`, keeping steps back to `max_delay` before the present.
    pub(crate) fn new(initial: Segments, t0: f64, x0: &[f64], max_delay: f64) -> Self {
        let dim = x0.len();
        Self {
            dim,
            t0,
            initial,
            steps: Segments::new(dim, 64),
            t_now: t0,
            x_now: x0.to_vec(),
            jump: vec![0.0; dim],
            jumped: false,
            keep: max_delay,
            peak: 0,
            hint_initial: Cell::new(0),
            hint_steps: Cell::new(0),
            trial: Segments::new(dim, 1),
            trial_active: false,
            overlap: Cell::new(false),
            left_limit: Cell::new(false),
            hit_jump: Cell::new(false),
        }
    }

    /// Switches left-limit lookups on (for stages at the end of a step) or off.
    pub(crate) fn set_left_limit(&self, on: bool) {
        self.left_limit.set(on);
    }

    /// True if a left-limit lookup since [`DenseHistory::begin_attempt`] landed exactly on a
    /// discrete update or on t0, so the end-of-step derivative is not the one to start the next
    /// step with.
    pub(crate) fn hit_jump(&self) -> bool {
        self.hit_jump.get()
    }

    /// The stored step to read at `t` (t0 ≤ t < t_now) and the time to read it at: normally the
    /// step containing `t`; in left-limit mode, at the start of a step that follows a discrete
    /// update, the previous step at its end.
    #[inline]
    fn step_for(&self, t: f64) -> usize {
        let j = self.steps.locate(t, &self.hint_steps);
        if self.left_limit.get()
            && j > 0
            && self.steps.start(j) == t
            && self.steps.jumps_at_start(j)
        {
            self.hit_jump.set(true);
            return j - 1;
        }
        j
    }

    /// Starts a step attempt: lookups after the present extrapolate the last accepted step again
    /// and the overlap flag is cleared.
    pub(crate) fn begin_attempt(&mut self) {
        self.trial_active = false;
        self.overlap.set(false);
        self.hit_jump.set(false);
    }

    /// True if a lookup since [`DenseHistory::begin_attempt`] asked for a time after the present
    /// (a delay shorter than the step).
    pub(crate) fn overlapped(&self) -> bool {
        self.overlap.get()
    }

    /// Installs the continuous extension of the step being attempted over [present, end]; from
    /// now on it serves lookups after the present. Returns its coefficient slot to fill.
    pub(crate) fn set_trial(&mut self, end: f64) -> &mut [f64] {
        self.trial.pop_front();
        self.trial_active = true;
        self.trial.push(self.t_now, end, false)
    }

    /// Appends the accepted step [start, end] and returns its coefficient slot.
    pub(crate) fn push_step(&mut self, start: f64, end: f64) -> &mut [f64] {
        self.peak = self.peak.max(self.steps.len + 1);
        self.steps.push(start, end, self.jumped)
    }

    /// Evaluates the most recent step's interpolant at `t`.
    pub(crate) fn eval_last(&self, t: f64, out: &mut [f64]) {
        if self.steps.len() > 0 {
            self.steps.eval(self.steps.len() - 1, t, out);
        }
    }

    /// Moves the present to `t` with state `x` (no discrete update yet).
    pub(crate) fn set_now(&mut self, t: f64, x: &[f64]) {
        self.t_now = t;
        self.x_now.copy_from_slice(x);
        self.jumped = false;
    }

    /// Records a discrete update at the present: the state jumps to `x`.
    pub(crate) fn record_jump(&mut self, x: &[f64]) {
        for ((j, now), new) in self.jump.iter_mut().zip(&mut self.x_now).zip(x) {
            *j = new - *now;
            *now = *new;
        }
        self.jumped = true;
    }

    /// Drops steps that ended more than the largest delay before the present, keeping at least
    /// the latest one.
    pub(crate) fn discard_old(&mut self) {
        let horizon = self.t_now - self.keep;
        while self.steps.len() > 1 && self.steps.end(0) < horizon {
            self.steps.pop_front();
        }
    }

    /// Number of accepted steps held.
    pub(crate) fn len(&self) -> usize {
        self.steps.len()
    }

    /// Largest number of steps held at once.
    pub(crate) fn peak(&self) -> usize {
        self.peak
    }
}

impl History for DenseHistory {
    fn state(&self, t: f64, out: &mut [f64]) {
        let n = out.len().min(self.dim);
        let out = &mut out[..n];
        let left = self.left_limit.get();
        if t < self.t0 || (left && t == self.t0) {
            if t == self.t0 {
                self.hit_jump.set(true);
            }
            let j = self.initial.locate(t, &self.hint_initial);
            self.initial.eval(j, t, out);
        } else if t >= self.t_now {
            if t == self.t_now {
                out.copy_from_slice(&self.x_now[..n]);
                if left && self.jumped {
                    self.hit_jump.set(true);
                    for (o, j) in out.iter_mut().zip(&self.jump) {
                        *o -= j;
                    }
                }
                return;
            }
            self.overlap.set(true);
            if self.trial_active {
                self.trial.eval(0, t, out);
            } else if self.steps.len() == 0 {
                out.copy_from_slice(&self.x_now[..n]);
            } else {
                self.steps.eval(self.steps.len() - 1, t, out);
                if self.jumped {
                    for (o, j) in out.iter_mut().zip(&self.jump) {
                        *o += j;
                    }
                }
            }
        } else {
            self.steps.eval(self.step_for(t), t, out);
        }
    }

    fn component(&self, t: f64, i: usize) -> f64 {
        if i >= self.dim {
            return f64::NAN;
        }
        let left = self.left_limit.get();
        if t < self.t0 || (left && t == self.t0) {
            if t == self.t0 {
                self.hit_jump.set(true);
            }
            let j = self.initial.locate(t, &self.hint_initial);
            self.initial.eval_component(j, t, i)
        } else if t >= self.t_now {
            if t == self.t_now {
                if left && self.jumped {
                    self.hit_jump.set(true);
                    return self.x_now[i] - self.jump[i];
                }
                return self.x_now[i];
            }
            self.overlap.set(true);
            if self.trial_active {
                self.trial.eval_component(0, t, i)
            } else if self.steps.len() == 0 {
                self.x_now[i]
            } else {
                let v = self.steps.eval_component(self.steps.len() - 1, t, i);
                if self.jumped { v + self.jump[i] } else { v }
            }
        } else {
            self.steps.eval_component(self.step_for(t), t, i)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The quartic basis fit reproduces any quartic exactly (tabulation is exact for polynomial
    /// histories up to degree 4).
    #[test]
    fn fit_reproduces_quartic() {
        let p = |x: f64| 0.3 - 1.2 * x + 2.5 * x * x - 0.7 * x.powi(3) + 1.9 * x.powi(4);
        let v = [0.0, 0.25, 0.5, 0.75, 1.0].map(p);
        let c = fit_quartic(v);
        for k in 0..=20 {
            let th = k as f64 / 20.0;
            assert!((quartic(&c, th) - p(th)).abs() < 1e-13, "θ = {th}");
        }
    }

    /// The ring keeps logical order across wrap-around and growth, and lookups find the segment
    /// that contains t.
    #[test]
    fn ring_order_and_lookup() {
        let mut s = Segments::new(1, 4);
        let hint = Cell::new(0);
        for k in 0..20 {
            let slot = s.push(k as f64, k as f64 + 1.0, false);
            slot.copy_from_slice(&[k as f64, 1.0, 0.0, 0.0, 0.0]);
            if k % 3 == 2 {
                s.pop_front();
            }
        }
        for i in 1..s.len() {
            assert_eq!(s.start(i), s.start(i - 1) + 1.0);
        }
        let first = s.start(0);
        for k in 0..s.len() {
            let t = first + k as f64 + 0.5;
            let j = s.locate(t, &hint);
            assert_eq!(j, k);
            let mut out = [0.0];
            s.eval(j, t, &mut out);
            assert!((out[0] - t).abs() < 1e-12);
        }
        assert_eq!(s.locate(first - 3.0, &hint), 0);
    }
}
