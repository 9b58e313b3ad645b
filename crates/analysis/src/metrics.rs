//! Performance metrics of one run (Sec 2.5.2): 2 % settling time, overshoot, RMSD%, peak-to-peak,
//! max |u|, max ‖r̃‖∞, final error, divergence time.

use lacs_sim::controllers::adaptive::R_TILDE;
use lacs_sim::{SimResult, Trajectory};
use serde::Serialize;

/// Metrics of one run; per-output arrays are in output order (`null` where a metric does not
/// apply, e.g. overshoot for a sinusoidal reference).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunMetrics {
    /// Maximum overshoot beyond a constant target, in % of the step size |y_d − y(0)| (Sec 2.5.2:
    /// "% of the desired values", the same when starting from 0). Only for constant references.
    pub overshoot_pct: Vec<Option<f64>>,
    /// 2 % settling time (s): the time after which |y − y_d| stays within 2 % of the final
    /// desired value (of the step size when that value is 0). `null` if it never settles within the
    /// run, or for non-constant references.
    pub settling_time_s: Vec<Option<f64>>,
    /// RMSD%: RMS of y − y_d over the run, divided by the peak-to-peak amplitude of y_d, in %
    /// (Sec 2.5.2). `null` when y_d is constant (zero peak-to-peak).
    pub rmsd_pct: Vec<Option<f64>>,
    /// Peak-to-peak of each output over the run.
    pub peak_to_peak: Vec<f64>,
    /// Peak-to-peak of the tracking error y − y_d over the last quarter of the run, per output: a
    /// residual oscillation amplitude (0 for perfect settling).
    pub tail_error_peak_to_peak: Vec<f64>,
    /// y_d − y at the last sample.
    pub final_error: Vec<f64>,
    /// max_t |u_j(t)| per control input.
    pub max_abs_u: Vec<f64>,
    /// max_t ‖r̃(t)‖∞, the prediction error.
    pub max_prediction_error: f64,
    /// Time the run diverged, if it did.
    pub diverged_at_s: Option<f64>,
    /// Whether the run reached its horizon (false after a divergence, and after a step-size
    /// underflow or an exhausted step budget, which end it early without a divergence).
    pub completed: bool,
    /// Time the run ended (the horizon, or the divergence time).
    pub final_time_s: f64,
}

fn peak_to_peak(v: &[f64]) -> f64 {
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        });
    if lo.is_finite() && hi.is_finite() {
        hi - lo
    } else {
        0.0
    }
}

fn is_constant(v: &[f64]) -> bool {
    v.iter().all(|&x| x == v[0])
}

/// Overshoot (%) of `y` past the constant target `yd`, relative to the step size.
pub fn overshoot_pct(y: &[f64], yd: f64) -> Option<f64> {
    let step = yd - *y.first()?;
    if step.abs() < 1e-12 {
        return None;
    }
    let worst = y
        .iter()
        .map(|&v| (v - yd) * step.signum())
        .fold(0.0, f64::max);
    Some(100.0 * worst / step.abs())
}

/// 2 % settling time of `y` to the constant target `yd` on the grid `t`.
pub fn settling_time_s(t: &[f64], y: &[f64], yd: f64) -> Option<f64> {
    let step = yd - *y.first()?;
    let scale = if yd.abs() > 1e-12 {
        yd.abs()
    } else {
        step.abs()
    };
    if scale < 1e-12 {
        return None;
    }
    let band = 0.02 * scale;
    match y.iter().rposition(|&v| (v - yd).abs() > band) {
        None => Some(t[0]),
        Some(k) if k + 1 < y.len() => Some(t[k + 1]),
        Some(_) => None,
    }
}

/// RMSD% of `y` against `yd` (Sec 2.5.2).
pub fn rmsd_pct(y: &[f64], yd: &[f64]) -> Option<f64> {
    let ptp = peak_to_peak(yd);
    if y.is_empty() || ptp < 1e-12 {
        return None;
    }
    let ms = y.iter().zip(yd).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / y.len() as f64;
    Some(100.0 * ms.sqrt() / ptp)
}

/// Computes the metrics of a run.
pub fn run_metrics(result: &SimResult) -> RunMetrics {
    let tr: &Trajectory = &result.trajectory;
    let n_out = tr.y.len();
    let mut m = RunMetrics {
        overshoot_pct: Vec::with_capacity(n_out),
        settling_time_s: Vec::with_capacity(n_out),
        rmsd_pct: Vec::with_capacity(n_out),
        peak_to_peak: Vec::with_capacity(n_out),
        tail_error_peak_to_peak: Vec::with_capacity(n_out),
        final_error: Vec::with_capacity(n_out),
        max_abs_u: tr
            .u
            .iter()
            .map(|u| u.iter().fold(0.0, |a: f64, &x| a.max(x.abs())))
            .collect(),
        max_prediction_error: tr
            .controller_signal(R_TILDE)
            .iter()
            .flat_map(|s| s.columns.iter().flatten())
            .fold(0.0, |a: f64, &x| a.max(x.abs())),
        diverged_at_s: result.diverged_at_s(),
        completed: matches!(result.outcome, lacs_sim::Outcome::Completed),
        final_time_s: result
            .diverged_at_s()
            .unwrap_or_else(|| tr.t.last().copied().unwrap_or(0.0)),
    };
    let tail_start = tr.t.last().map_or(0.0, |&t_end| 0.75 * t_end);
    let k_tail = tr.t.partition_point(|&t| t < tail_start);
    for i in 0..n_out {
        let (y, yd) = (&tr.y[i], &tr.y_d[i]);
        if y.is_empty() {
            m.overshoot_pct.push(None);
            m.settling_time_s.push(None);
            m.rmsd_pct.push(None);
            m.peak_to_peak.push(0.0);
            m.tail_error_peak_to_peak.push(0.0);
            m.final_error.push(f64::NAN);
            continue;
        }
        let constant = is_constant(yd);
        m.overshoot_pct.push(if constant {
            overshoot_pct(y, yd[0])
        } else {
            None
        });
        m.settling_time_s.push(if constant {
            settling_time_s(&tr.t, y, yd[0])
        } else {
            None
        });
        m.rmsd_pct.push(rmsd_pct(y, yd));
        m.peak_to_peak.push(peak_to_peak(y));
        let err: Vec<f64> = y[k_tail..]
            .iter()
            .zip(&yd[k_tail..])
            .map(|(a, b)| a - b)
            .collect();
        m.tail_error_peak_to_peak.push(peak_to_peak(&err));
        m.final_error.push(yd[yd.len() - 1] - y[y.len() - 1]);
    }
    m
}

/// [`run_metrics`] computed row by row, for a run streamed to disk: the same numbers, bit for
/// bit, from running accumulators. The tail peak-to-peak needs the run's last time, so it
/// takes a second pass over the rows ([`MetricsAccumulator::tail_row`], from
/// [`MetricsAccumulator::tail_start`] on) after the first ([`MetricsAccumulator::row`]).
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    rows: usize,
    t_first: f64,
    t_last: f64,
    channels: Vec<ChannelAccumulator>,
    max_abs_u: Vec<f64>,
    max_prediction_error: f64,
}

/// The running state of one output's metrics.
#[derive(Debug, Clone)]
struct ChannelAccumulator {
    y0: f64,
    yd0: f64,
    constant: bool,
    worst_overshoot: f64,
    /// Whether the last row seen was outside the 2 % band.
    outside: bool,
    /// Whether any row was outside the band.
    ever_outside: bool,
    /// Time of the row after the latest row outside the band.
    t_after_outside: Option<f64>,
    sum_sq: f64,
    yd_lo: f64,
    yd_hi: f64,
    y_lo: f64,
    y_hi: f64,
    y_last: f64,
    yd_last: f64,
    tail_lo: f64,
    tail_hi: f64,
}

impl MetricsAccumulator {
    /// Accumulators for `outputs` outputs and `inputs` control inputs.
    pub fn new(outputs: usize, inputs: usize) -> Self {
        Self {
            rows: 0,
            t_first: 0.0,
            t_last: 0.0,
            channels: (0..outputs)
                .map(|_| ChannelAccumulator {
                    y0: 0.0,
                    yd0: 0.0,
                    constant: true,
                    worst_overshoot: 0.0,
                    outside: false,
                    ever_outside: false,
                    t_after_outside: None,
                    sum_sq: -0.0,
                    yd_lo: f64::INFINITY,
                    yd_hi: f64::NEG_INFINITY,
                    y_lo: f64::INFINITY,
                    y_hi: f64::NEG_INFINITY,
                    y_last: f64::NAN,
                    yd_last: f64::NAN,
                    tail_lo: f64::INFINITY,
                    tail_hi: f64::NEG_INFINITY,
                })
                .collect(),
            max_abs_u: vec![0.0; inputs],
            max_prediction_error: 0.0,
        }
    }

    /// First pass: the row at time `t` with outputs `y`, desired outputs `y_d`, controls `u`
    /// and the prediction error r̃ (empty without one).
    pub fn row(&mut self, t: f64, y: &[f64], y_d: &[f64], u: &[f64], r_tilde: &[f64]) {
        let first = self.rows == 0;
        if first {
            self.t_first = t;
        }
        self.rows += 1;
        self.t_last = t;
        for ((c, &v), &yd) in self.channels.iter_mut().zip(y).zip(y_d) {
            if first {
                c.y0 = v;
                c.yd0 = yd;
            }
            c.constant &= yd == c.yd0;
            let step = c.yd0 - c.y0;
            c.worst_overshoot = c.worst_overshoot.max((v - c.yd0) * step.signum());
            let scale = if c.yd0.abs() > 1e-12 {
                c.yd0.abs()
            } else {
                step.abs()
            };
            if c.outside {
                c.t_after_outside = Some(t);
            }
            c.outside = (v - c.yd0).abs() > 0.02 * scale;
            c.ever_outside |= c.outside;
            c.sum_sq += (v - yd).powi(2);
            c.yd_lo = c.yd_lo.min(yd);
            c.yd_hi = c.yd_hi.max(yd);
            c.y_lo = c.y_lo.min(v);
            c.y_hi = c.y_hi.max(v);
            c.y_last = v;
            c.yd_last = yd;
        }
        for (m, &x) in self.max_abs_u.iter_mut().zip(u) {
            *m = m.max(x.abs());
        }
        for &x in r_tilde {
            self.max_prediction_error = self.max_prediction_error.max(x.abs());
        }
    }

    /// Where the tail of the run begins (0.75 × its last time): rows at or after it go to
    /// [`MetricsAccumulator::tail_row`].
    pub fn tail_start(&self) -> f64 {
        if self.rows == 0 {
            0.0
        } else {
            0.75 * self.t_last
        }
    }

    /// Second pass: a row at or after [`MetricsAccumulator::tail_start`].
    pub fn tail_row(&mut self, y: &[f64], y_d: &[f64]) {
        for ((c, &v), &yd) in self.channels.iter_mut().zip(y).zip(y_d) {
            let e = v - yd;
            c.tail_lo = c.tail_lo.min(e);
            c.tail_hi = c.tail_hi.max(e);
        }
    }

    /// The metrics of the run, which ended with `outcome`.
    pub fn finish(self, outcome: &lacs_sim::Outcome) -> RunMetrics {
        let diverged_at_s = match outcome {
            lacs_sim::Outcome::Diverged { t, .. } => Some(*t),
            _ => None,
        };
        let ptp = |lo: f64, hi: f64| {
            if lo.is_finite() && hi.is_finite() {
                hi - lo
            } else {
                0.0
            }
        };
        let mut m = RunMetrics {
            overshoot_pct: Vec::new(),
            settling_time_s: Vec::new(),
            rmsd_pct: Vec::new(),
            peak_to_peak: Vec::new(),
            tail_error_peak_to_peak: Vec::new(),
            final_error: Vec::new(),
            max_abs_u: self.max_abs_u,
            max_prediction_error: self.max_prediction_error,
            diverged_at_s,
            completed: matches!(outcome, lacs_sim::Outcome::Completed),
            final_time_s: diverged_at_s.unwrap_or(if self.rows == 0 { 0.0 } else { self.t_last }),
        };
        for c in &self.channels {
            if self.rows == 0 {
                m.overshoot_pct.push(None);
                m.settling_time_s.push(None);
                m.rmsd_pct.push(None);
                m.peak_to_peak.push(0.0);
                m.tail_error_peak_to_peak.push(0.0);
                m.final_error.push(f64::NAN);
                continue;
            }
            let step = c.yd0 - c.y0;
            m.overshoot_pct.push(if c.constant && step.abs() >= 1e-12 {
                Some(100.0 * c.worst_overshoot / step.abs())
            } else {
                None
            });
            let scale = if c.yd0.abs() > 1e-12 {
                c.yd0.abs()
            } else {
                step.abs()
            };
            m.settling_time_s.push(if !c.constant || scale < 1e-12 {
                None
            } else if !c.ever_outside {
                Some(self.t_first)
            } else if c.outside {
                None
            } else {
                c.t_after_outside
            });
            let yd_ptp = ptp(c.yd_lo, c.yd_hi);
            m.rmsd_pct.push(if yd_ptp < 1e-12 {
                None
            } else {
                Some(100.0 * (c.sum_sq / self.rows as f64).sqrt() / yd_ptp)
            });
            m.peak_to_peak.push(ptp(c.y_lo, c.y_hi));
            m.tail_error_peak_to_peak.push(ptp(c.tail_lo, c.tail_hi));
            m.final_error.push(c.yd_last - c.y_last);
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_order_step_settles_at_ln50_over_a() {
        // y = 1 − e^{−a t}: within 2 % of 1 after t = ln(50)/a, no overshoot.
        let a = 2.0;
        let t: Vec<f64> = (0..=10_000).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = t.iter().map(|&t| 1.0 - (-a * t).exp()).collect();
        let ts = settling_time_s(&t, &y, 1.0).unwrap();
        assert!((ts - 50f64.ln() / a).abs() < 2e-3, "{ts}");
        assert_eq!(overshoot_pct(&y, 1.0), Some(0.0));
    }

    #[test]
    fn underdamped_overshoot_matches_closed_form() {
        // ζ = 0.5: overshoot exp(−ζπ/√(1−ζ²)) = 16.3 %.
        let (z, wn) = (0.5f64, 2.0f64);
        let wd = wn * (1.0 - z * z).sqrt();
        let t: Vec<f64> = (0..=20_000).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                1.0 - (-z * wn * t).exp()
                    * ((wd * t).cos() + z / (1.0 - z * z).sqrt() * (wd * t).sin())
            })
            .collect();
        let os = overshoot_pct(&y, 1.0).unwrap();
        let exact = 100.0 * (-z * std::f64::consts::PI / (1.0 - z * z).sqrt()).exp();
        assert!((os - exact).abs() < 1e-3, "{os} vs {exact}");
    }

    #[test]
    fn never_settling_is_none_and_rmsd_is_relative_to_peak_to_peak() {
        let t: Vec<f64> = (0..100).map(|k| k as f64).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| if t < 99.0 { 1.0 } else { 0.0 })
            .collect();
        assert_eq!(settling_time_s(&t, &y, 0.5), None);
        // constant offset 0.1 against a sine of peak-to-peak 2 → RMSD% = 5 %.
        let yd: Vec<f64> = (0..1000)
            .map(|k| (k as f64 * 0.01 * std::f64::consts::TAU).sin())
            .collect();
        let y: Vec<f64> = yd.iter().map(|v| v + 0.1).collect();
        let r = rmsd_pct(&y, &yd).unwrap();
        assert!((r - 5.0).abs() < 0.01, "{r}");
        assert_eq!(rmsd_pct(&[1.0, 2.0], &[1.0, 1.0]), None);
    }
}
