//! The times steps must land on: user breakpoints and the derivative discontinuities that the
//! delays propagate from t0.

/// Most propagated discontinuities generated; deeper levels are dropped once this is reached
/// (many incommensurate delays would otherwise produce combinatorially many sums).
const MAX_PROPAGATED: usize = 100_000;

/// Sorts and merges points closer than `h_min · max(1, |t|)` (at least a few ulps).
fn merge_close(points: &mut Vec<f64>, h_min: f64) {
    points.sort_by(f64::total_cmp);
    let tol = |t: f64| h_min.max(4.0 * f64::EPSILON) * t.abs().max(1.0);
    points.dedup_by(|later, kept| *later - *kept <= tol(*later));
}

/// The landing schedule for a run on [t0, t_end]: t0 + every sum of up to `order` positive delays
/// (the discontinuities of x', x'', … propagated from t0, Bellen–Zennaro Sec. 4.1), plus the user
/// breakpoints, restricted to (t0, t_end), sorted, with near-duplicates merged, and ending with
/// t_end.
pub(crate) fn landing_schedule(
    t0: f64,
    t_end: f64,
    delays: &[f64],
    order: usize,
    user: &[f64],
    h_min: f64,
) -> Vec<f64> {
    let horizon = t_end - t0;
    let mut positive: Vec<f64> = delays.iter().copied().filter(|d| *d > 0.0).collect();
    merge_close(&mut positive, h_min);
    let mut offsets: Vec<f64> = Vec::new();
    let mut level = vec![0.0];
    for _ in 0..order {
        let mut next = Vec::new();
        for s in &level {
            for d in &positive {
                let v = s + d;
                if v < horizon {
                    next.push(v);
                }
            }
        }
        merge_close(&mut next, h_min);
        if next.is_empty() || offsets.len() + next.len() > MAX_PROPAGATED {
            break;
        }
        offsets.extend_from_slice(&next);
        level = next;
    }
    let mut points: Vec<f64> = offsets.iter().map(|s| t0 + s).collect();
    points.extend(user.iter().copied().filter(|b| *b > t0 && *b < t_end));
    merge_close(&mut points, h_min);
    let tol = |t: f64| h_min.max(4.0 * f64::EPSILON) * t.abs().max(1.0);
    points.retain(|b| *b - t0 > tol(*b) && t_end - *b > tol(t_end));
    points.push(t_end);
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Delays 1 and 1.5 from t0 = 0 up to order 3 within 4: 1, 1.5, 2, 2.5, 3, 3.5 (4 and 4.5
    /// fall outside), plus the user point 0.25 and the end 4.
    #[test]
    fn sums_of_delays_sorted_and_merged() {
        let s = landing_schedule(
            0.0,
            4.0,
            &[1.5, 1.0, 0.0, 1.0],
            3,
            &[0.25, 9.0, -1.0],
            1e-12,
        );
        assert_eq!(s, vec![0.25, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0]);
    }

    /// Order 0 keeps only user points and the end.
    #[test]
    fn order_zero_disables_propagation() {
        assert_eq!(landing_schedule(1.0, 2.0, &[0.1], 0, &[], 1e-12), vec![2.0]);
    }
}
