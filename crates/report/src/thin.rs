//! Thinning long polylines for drawing, keeping their envelope ("M4" decimation).
//!
//! Consecutive points that fall in the same pixel column form a run; of each run only the first
//! point, the lowest, the highest and the last are kept, in their original order. Drawn at that
//! resolution the polyline covers exactly the same pixels, so a fast oscillation keeps its
//! envelope, while a 20 000-point trajectory over a 800-pixel axis shrinks to at most
//! 4 × 800 points. Runs are consecutive points, not all points of a column, so a curve that
//! comes back to a column (a phase portrait) is thinned correctly too.

/// Appends to `out` the M4-thinned copy of `points` (plot-space `(x, y)`), where `column(x)`
/// gives the pixel column of an x value.
pub(crate) fn thin_m4(
    points: &[(f64, f64)],
    column: impl Fn(f64) -> i64,
    out: &mut Vec<(f64, f64)>,
) {
    let mut start = 0;
    while start < points.len() {
        let col = column(points[start].0);
        let mut end = start + 1;
        while end < points.len() && column(points[end].0) == col {
            end += 1;
        }
        push_run(&points[start..end], out);
        start = end;
    }
}

/// Pushes the first, lowest, highest and last point of one run, in index order, without repeats.
fn push_run(run: &[(f64, f64)], out: &mut Vec<(f64, f64)>) {
    let last = run.len() - 1;
    let (mut lo, mut hi) = (0, 0);
    for (i, p) in run.iter().enumerate() {
        if p.1 < run[lo].1 {
            lo = i;
        }
        if p.1 > run[hi].1 {
            hi = i;
        }
    }
    let mut keep = [0, lo.min(hi), lo.max(hi), last];
    keep.sort_unstable();
    let mut previous = None;
    for i in keep {
        if previous != Some(i) {
            out.push(run[i]);
            previous = Some(i);
        }
    }
}

/// [`thin_m4`] one point at a time: the run of the current pixel column, emitted (first,
/// lowest, highest, last, as `push_run` keeps them) when a point of another column arrives or the
/// segment ends.
#[derive(Debug, Default)]
pub(crate) struct M4Stream {
    /// The current run: its column, first point, lowest and highest (index in the run, point)
    /// and last (index, point).
    run: Option<Run>,
}

#[derive(Debug, Clone, Copy)]
struct Run {
    column: i64,
    first: (f64, f64),
    lo: (usize, (f64, f64)),
    hi: (usize, (f64, f64)),
    last: (usize, (f64, f64)),
}

impl M4Stream {
    /// Adds a point of pixel column `column`; a finished run's kept points go to `out`.
    pub(crate) fn push(&mut self, column: i64, p: (f64, f64), out: &mut Vec<(f64, f64)>) {
        match &mut self.run {
            Some(r) if r.column == column => {
                let i = r.last.0 + 1;
                if p.1 < r.lo.1.1 {
                    r.lo = (i, p);
                }
                if p.1 > r.hi.1.1 {
                    r.hi = (i, p);
                }
                r.last = (i, p);
            }
            _ => {
                self.flush(out);
                self.run = Some(Run {
                    column,
                    first: p,
                    lo: (0, p),
                    hi: (0, p),
                    last: (0, p),
                });
            }
        }
    }

    /// Emits the current run, if any (at the end of a segment).
    pub(crate) fn flush(&mut self, out: &mut Vec<(f64, f64)>) {
        let Some(r) = self.run.take() else {
            return;
        };
        let (a, b) = if r.lo.0 <= r.hi.0 {
            (r.lo, r.hi)
        } else {
            (r.hi, r.lo)
        };
        let mut keep = [(0, r.first), a, b, r.last];
        keep.sort_by_key(|k| k.0);
        let mut previous = None;
        for (i, p) in keep {
            if previous != Some(i) {
                out.push(p);
                previous = Some(i);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_envelope_of_fast_oscillation() {
        // 20 000 points of a ±1 oscillation with 10 periods per column of 100 pixels.
        let n = 20_000;
        let points: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let x = i as f64 / n as f64;
                (x, (x * 1000.0 * std::f64::consts::TAU).sin())
            })
            .collect();
        let mut out = Vec::new();
        thin_m4(&points, |x| (x * 100.0).floor() as i64, &mut out);
        assert!(out.len() <= 4 * 100, "{} points kept", out.len());
        let max = out.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let min = out.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        assert!(max > 0.999 && min < -0.999);
        assert_eq!(out.first(), points.first());
        assert_eq!(out.last(), points.last());
        // Order is preserved.
        assert!(out.windows(2).all(|w| w[0].0 <= w[1].0));
    }

    /// Point by point keeps exactly the points of the whole-slice thinning, ties included.
    #[test]
    fn streamed_thinning_equals_the_slice_thinning() {
        let points: Vec<(f64, f64)> = (0..5000)
            .map(|i| {
                let x = i as f64 / 5000.0;
                (x, ((x * 700.0).sin() * 4.0).round())
            })
            .collect();
        let column = |x: f64| (x * 137.0).floor() as i64;
        let mut whole = Vec::new();
        thin_m4(&points, column, &mut whole);
        let mut streamed = Vec::new();
        let mut m4 = M4Stream::default();
        for p in &points {
            m4.push(column(p.0), *p, &mut streamed);
        }
        m4.flush(&mut streamed);
        assert_eq!(streamed, whole);
        assert!(whole.len() < points.len());
    }

    #[test]
    fn short_runs_are_unchanged() {
        let points = vec![(0.0, 1.0), (1.0, 2.0), (2.0, 0.0)];
        let mut out = Vec::new();
        thin_m4(&points, |x| x as i64, &mut out);
        assert_eq!(out, points);
    }
}
