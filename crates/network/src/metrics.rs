//! Network metrics (SPEC 3): synchronisation error, tracking RMSD%, the consensus reached
//! against the predictions and the paper, and the followers' lag behind the leader.

use serde::{Deserialize, Serialize};

use crate::graph::Digraph;
use crate::links::Links;
use crate::network_loop::Mode;
use crate::run::NetworkRun;

/// The paper's consensus configuration (Sec 7.4) in joint order 1, 2, 3 (printed in the order
/// 3, 1, 2 as [0.1503, −0.2134, −0.0892]).
pub const PAPER_CONSENSUS: [f64; 3] = [-0.2134, -0.0892, 0.1503];

/// The paper's unbiased prediction (Sec 7.4) in joint order 1, 2, 3 (printed in the order
/// 3, 1, 2 as [0.3222, −0.4222, −0.1778]).
pub const PAPER_PREDICTION: [f64; 3] = [-0.4222, -0.1778, 0.3222];

/// Metrics of one network run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NetworkMetrics {
    /// max over robot pairs, joints and the last 5 s of |q_ai − q_aj| (rad).
    pub sync_error: Option<f64>,
    /// Per joint, the largest over the tracking robots (all robots when synchronising, the
    /// leader in leader mode) of RMSD%: RMS(q_a − q_d) over the run divided by q_d's
    /// peak-to-peak amplitude, × 100; `None` for a constant q_d or in consensus mode.
    pub tracking_rmsd_pct: Vec<Option<f64>>,
    /// Per joint, the mean over robots and the last second of q_a (rad) (consensus modes).
    pub consensus_reached: Option<Vec<f64>>,
    /// Per joint, the spread max_i − min_i of the robots' last-second means (rad).
    pub consensus_spread: Option<Vec<f64>>,
    /// Per joint, the unbiased prediction α^k = lᵀ q0^k / lᵀ 1 (Sec 7.4).
    pub consensus_predicted: Option<Vec<f64>>,
    /// Per joint, the consensus of the delayed protocol (7.6) from rest:
    /// (lᵀq0^k + Σ_i l_i Σ_{j∈S_i} T_ij q0_j^k) / (lᵀ1 + Σ_i l_i Σ_{j∈S_i} T_ij).
    pub consensus_predicted_delayed: Option<Vec<f64>>,
    /// Per joint, the consensus of the delayed protocol (7.6) started from a zero pre-history
    /// (nothing received before t = 0): lᵀq0^k / (lᵀ1 + Σ_i l_i Σ_{j∈S_i} T_ij).
    pub consensus_predicted_zero_history: Option<Vec<f64>>,
    /// The paper's consensus configuration, joint order 1…n (consensus mode, 3 joints).
    pub consensus_paper: Option<Vec<f64>>,
    /// The paper's printed prediction, joint order 1…n (consensus mode, 3 joints).
    pub consensus_paper_predicted: Option<Vec<f64>>,
    /// Per robot, the mean over joints of the time shift of best fit behind the leader (s)
    /// (leader mode; `None` for the leader itself).
    pub follower_lag_s: Option<Vec<Option<f64>>>,
    /// Per joint, |q_leader − q_d| at the end of the run (leader mode).
    pub leader_final_error: Option<Vec<f64>>,
    /// Per control input (robot-major: robot 1's joints, then robot 2's, …), the largest |u|
    /// over the samples (N m).
    pub max_abs_u: Vec<f64>,
    /// Time the run reached (s): the horizon, or where it stopped early.
    pub final_time_s: f64,
}

/// The time shift τ ∈ [0, max_lag_s] for which `follower(t)` best matches `leader(t − τ)`
/// (least squares over t ∈ [max_lag_s, end]), refined between samples by a parabola through
/// the three best shifts; `None` for fewer than three candidate shifts or a constant fit.
pub fn best_fit_lag(t: &[f64], follower: &[f64], leader: &[f64], max_lag_s: f64) -> Option<f64> {
    if t.len() < 3 || follower.len() != t.len() || leader.len() != t.len() {
        return None;
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let max_shift = ((max_lag_s / dt).round() as usize).min(t.len() / 2);
    if max_shift < 2 {
        return None;
    }
    let cost = |s: usize| -> f64 {
        (max_shift..t.len())
            .map(|k| (follower[k] - leader[k - s]).powi(2))
            .sum::<f64>()
    };
    let costs: Vec<f64> = (0..=max_shift).map(cost).collect();
    let (best, _) = costs.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1))?;
    let mut tau = best as f64 * dt;
    if best > 0 && best < max_shift {
        let (c0, c1, c2) = (costs[best - 1], costs[best], costs[best + 1]);
        let den = c0 - 2.0 * c1 + c2;
        if den > 0.0 {
            tau += 0.5 * (c0 - c2) / den * dt;
        }
    }
    Some(tau)
}

fn rmsd_pct(y: &[f64], yd: &[f64], p2p: f64) -> Option<f64> {
    if p2p.is_nan() || p2p <= 0.0 || y.is_empty() {
        return None;
    }
    let ms = y.iter().zip(yd).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / y.len() as f64;
    Some(100.0 * ms.sqrt() / p2p)
}

/// First sample index at or after time `from`.
fn index_from(t: &[f64], from: f64) -> usize {
    t.iter().position(|&x| x >= from - 1e-12).unwrap_or(t.len())
}

/// Computes every metric of a run.
pub fn network_metrics(
    run: &NetworkRun,
    mode: Mode,
    graph: &Digraph,
    links: &Links,
    peak_to_peak: &[f64],
) -> NetworkMetrics {
    let big_n = run.q.len();
    let n = run.q.first().map_or(0, Vec::len);
    let end = run.t.last().copied().unwrap_or(0.0);
    let last5 = index_from(&run.t, end - 5.0);
    let sync_error = if run.t.is_empty() || big_n < 2 {
        None
    } else {
        let mut worst: f64 = 0.0;
        for i in 0..big_n {
            for j in i + 1..big_n {
                for k in 0..n {
                    for s in last5..run.t.len() {
                        worst = worst.max((run.q[i][k][s] - run.q[j][k][s]).abs());
                    }
                }
            }
        }
        Some(worst)
    };
    let trackers: Vec<usize> = match mode {
        Mode::Sync | Mode::SyncAlternate => (0..big_n).collect(),
        Mode::Leader { leader, .. } => vec![leader],
        Mode::Consensus => Vec::new(),
    };
    let tracking_rmsd_pct = (0..n)
        .map(|k| {
            trackers
                .iter()
                .filter_map(|&i| rmsd_pct(&run.q[i][k], &run.q_d[k], peak_to_peak[k]))
                .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))))
        })
        .collect();
    let consensus = matches!(mode, Mode::Consensus | Mode::Leader { .. });
    let last1 = index_from(&run.t, end - 1.0);
    let (consensus_reached, consensus_spread) = if consensus && last1 < run.t.len() {
        let means: Vec<Vec<f64>> = (0..big_n)
            .map(|i| {
                (0..n)
                    .map(|k| {
                        let w = &run.q[i][k][last1..];
                        w.iter().sum::<f64>() / w.len() as f64
                    })
                    .collect()
            })
            .collect();
        let reached = (0..n)
            .map(|k| means.iter().map(|m| m[k]).sum::<f64>() / big_n as f64)
            .collect();
        let spread = (0..n)
            .map(|k| {
                let (lo, hi) = means
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |a, m| {
                        (a.0.min(m[k]), a.1.max(m[k]))
                    });
                hi - lo
            })
            .collect();
        (Some(reached), Some(spread))
    } else {
        (None, None)
    };
    let (consensus_predicted, consensus_predicted_delayed, consensus_predicted_zero_history) =
        if consensus {
            let predicted = graph.predicted_consensus(&run.q0).ok().flatten();
            // The invariant of (7.6), lᵀq(t) + Σ_i l_i Σ_{j∈S_i} ∫_{t−T_ij}^t q_j, evaluated at
            // t = 0 over the pre-history and at the consensus α, where it is α (lᵀ1 + Σ l_i T_ij).
            let weights = graph.left_null_vector().map(|l| {
                let mut w: Vec<f64> = l.clone();
                for (i, li) in l.iter().enumerate() {
                    for link in links.incoming(i) {
                        w[link.from] += li * link.delay.mean();
                    }
                }
                // Σ w = lᵀ1 + Σ_i l_i Σ_{j∈S_i} T_ij
                let total: f64 = w.iter().sum();
                (l, w, total)
            });
            let weighted = |w: &[f64], total: f64| -> Vec<f64> {
                (0..n)
                    .map(|k| w.iter().zip(&run.q0).map(|(wi, q)| wi * q[k]).sum::<f64>() / total)
                    .collect()
            };
            let delayed = weights.as_ref().map(|(_, w, total)| weighted(w, *total));
            let zero = weights.as_ref().map(|(l, _, total)| weighted(l, *total));
            (predicted, delayed, zero)
        } else {
            (None, None, None)
        };
    let paper = |v: [f64; 3]| (mode == Mode::Consensus && n == 3).then(|| v.to_vec());
    let (follower_lag_s, leader_final_error) = match mode {
        Mode::Leader { leader, .. } => {
            let lags = (0..big_n)
                .map(|i| {
                    if i == leader {
                        return None;
                    }
                    let per_joint: Vec<f64> = (0..n)
                        .filter_map(|k| {
                            best_fit_lag(&run.t, &run.q[i][k], &run.q[leader][k], 0.25 * end)
                        })
                        .collect();
                    (!per_joint.is_empty())
                        .then(|| per_joint.iter().sum::<f64>() / per_joint.len() as f64)
                })
                .collect();
            let fin = (0..n)
                .map(|k| {
                    let s = run.t.len().saturating_sub(1);
                    (run.q[leader][k][s] - run.q_d[k][s]).abs()
                })
                .collect();
            (Some(lags), Some(fin))
        }
        _ => (None, None),
    };
    let max_abs_u = run
        .u
        .iter()
        .flatten()
        .map(|u| u.iter().fold(0.0, |m: f64, v| m.max(v.abs())))
        .collect();
    NetworkMetrics {
        sync_error,
        tracking_rmsd_pct,
        consensus_reached,
        consensus_spread,
        consensus_predicted,
        consensus_predicted_delayed,
        consensus_predicted_zero_history,
        consensus_paper: paper(PAPER_CONSENSUS),
        consensus_paper_predicted: paper(PAPER_PREDICTION),
        follower_lag_s,
        leader_final_error,
        max_abs_u,
        final_time_s: run.t.last().copied().unwrap_or(0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sine and its copy delayed by 0.37 s: the best-fit lag is 0.37 s to well below a
    /// sample (parabolic refinement); no lag for identical signals.
    #[test]
    fn best_fit_lag_recovers_a_known_shift() {
        let t: Vec<f64> = (0..2001).map(|k| k as f64 * 0.01).collect();
        let lead: Vec<f64> = t.iter().map(|&x| (0.7 * x).sin()).collect();
        let follow: Vec<f64> = t.iter().map(|&x| (0.7 * (x - 0.37)).sin()).collect();
        let lag = best_fit_lag(&t, &follow, &lead, 2.0).unwrap();
        assert!((lag - 0.37).abs() < 2e-3, "{lag}");
        assert_eq!(best_fit_lag(&t, &lead, &lead, 2.0), Some(0.0));
    }
}
