//! The linear delayed network of perfect cancellation (6.15) and of the consensus protocol
//! (7.6), with a delay per link:
//!
//! ```text
//! ẋ_i(t) = A_i x_i(t) + Σ_{j∈S_i} (x_j(t − T_ij(t)) − x_i(t)),   x_i ∈ ℝⁿ
//! ```
//!
//! With A_i = A_m,i and a common T this is ṙ = (A_m − D⊗I) r + (A_d⊗I) r(t − T) (6.15); with
//! A_i = 0 it is q̇ = −(D⊗I) q + (A_d⊗I) q(t − T) (7.6). It is the ideal behaviour the adaptive
//! network approaches (Sec 6.3, 7.1) and, being linear, a reference for the link machinery.

use lacs_dde::{DdeProblem, History};

use crate::error::NetworkError;
use crate::links::Links;

/// The linear delayed network (6.15)/(7.6) as a DDE; node i occupies state components
/// `i·n .. (i+1)·n`.
#[derive(Debug, Clone)]
pub struct LinearNetwork {
    n: usize,
    /// A_i, row-major n×n, one per node.
    a: Vec<Vec<f64>>,
    links: Links,
    history0: Vec<f64>,
    x0: Vec<f64>,
}

impl LinearNetwork {
    /// A network of `links.nodes()` nodes with n-dimensional states, node matrices `a[i]`
    /// (row-major n×n), the constant initial history `history0` (t < 0) and the state `x0` at
    /// t = 0 (both of length N·n).
    ///
    /// # Errors
    /// [`NetworkError::Dimension`] when the sizes disagree.
    pub fn new(
        n: usize,
        a: Vec<Vec<f64>>,
        links: Links,
        history0: Vec<f64>,
        x0: Vec<f64>,
    ) -> Result<Self, NetworkError> {
        let nodes = links.nodes();
        if a.len() != nodes || a.iter().any(|m| m.len() != n * n) {
            return Err(NetworkError::Dimension(format!(
                "need {nodes} node matrices of {n}×{n}"
            )));
        }
        if history0.len() != nodes * n || x0.len() != nodes * n {
            return Err(NetworkError::Dimension(format!(
                "initial history and state need {} entries",
                nodes * n
            )));
        }
        Ok(Self {
            n,
            a,
            links,
            history0,
            x0,
        })
    }

    /// The links.
    pub fn links(&self) -> &Links {
        &self.links
    }
}

impl DdeProblem for LinearNetwork {
    fn dim(&self) -> usize {
        self.x0.len()
    }

    fn delays(&self) -> Vec<f64> {
        self.links.declared_delays()
    }

    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.history0);
    }

    fn initial_state(&self, _t0: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.x0);
    }

    fn rhs(&mut self, t: f64, x: &[f64], history: &dyn History, dx: &mut [f64]) {
        let n = self.n;
        for (i, a) in self.a.iter().enumerate() {
            let xi = &x[i * n..(i + 1) * n];
            let incoming = self.links.incoming(i);
            for k in 0..n {
                let mut acc: f64 = (0..n).map(|c| a[k * n + c] * xi[c]).sum();
                for l in incoming {
                    let d = l.delay.at(t);
                    let idx = l.from * n + k;
                    let xj = if d > 0.0 {
                        history.component(t - d, idx)
                    } else {
                        x[idx]
                    };
                    acc += xj - xi[k];
                }
                dx[i * n + k] = acc;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::links::{Link, LinkDelay};
    use lacs_dde::{Options, solve, uniform_grid};

    fn opts() -> Options {
        Options {
            rtol: 1e-10,
            atol: 1e-12,
            ..Options::default()
        }
    }

    /// Per-edge constant delays on the chain 1 → 2 → 3 (delays T1, T2), node 1 held at 1 from
    /// t = 0 on (0 before): the method of steps gives x2 = 1 − e^{−s}, s = t − T1, and
    /// x3 = 1 − e^{−s} − s e^{−s}, s = t − T1 − T2 (0 before), in closed form.
    #[test]
    fn per_edge_delays_match_method_of_steps() {
        let (t1, t2) = (0.4, 0.9);
        let links = Links::new(
            3,
            vec![
                Link {
                    from: 0,
                    to: 1,
                    delay: LinkDelay::Constant(t1),
                },
                Link {
                    from: 1,
                    to: 2,
                    delay: LinkDelay::Constant(t2),
                },
            ],
        )
        .unwrap();
        let mut p = LinearNetwork::new(
            1,
            vec![vec![0.0]; 3],
            links,
            vec![0.0; 3],
            vec![1.0, 0.0, 0.0],
        )
        .unwrap();
        let grid = uniform_grid(0.0, 6.0, 0.05);
        let sol = solve(&mut p, 0.0, 6.0, &grid, &opts());
        assert!(sol.outcome.is_completed());
        for (k, &t) in sol.t.iter().enumerate() {
            let x = sol.state(k);
            let s2 = (t - t1).max(0.0);
            let s3 = (t - t1 - t2).max(0.0);
            let x2 = 1.0 - (-s2).exp();
            let x3 = 1.0 - (-s3).exp() - s3 * (-s3).exp();
            assert!((x[0] - 1.0).abs() < 1e-12);
            assert!((x[1] - x2).abs() < 1e-8, "t = {t}: {} vs {x2}", x[1]);
            assert!((x[2] - x3).abs() < 1e-8, "t = {t}: {} vs {x3}", x[2]);
        }
    }

    /// Hand integration (fixed-step RK4 with cubic Hermite interpolation of its own samples)
    /// of a three-node network with one time-varying link T(t) = 0.5 + 0.3 sin 2t and two
    /// constant links of different delays, driven by an oscillator node, agrees with the
    /// library loop that reads the integrator's dense history.
    #[test]
    fn time_varying_and_per_edge_delays_match_hand_integration() {
        // Node 3 (index 2) is a harmonic oscillator (A = [[0, 1], [−1, 0]]), nodes 1, 2 have
        // A = −0.5 I. Links: 3 → 1 with T(t), 3 → 2 with 0.7, 1 → 2 with 0.2.
        let tv = LinkDelay::Sinusoidal {
            mean_s: 0.5,
            amplitude_s: 0.3,
            freq_rad_s: 2.0,
        };
        let links = vec![
            Link {
                from: 2,
                to: 0,
                delay: tv,
            },
            Link {
                from: 2,
                to: 1,
                delay: LinkDelay::Constant(0.7),
            },
            Link {
                from: 0,
                to: 1,
                delay: LinkDelay::Constant(0.2),
            },
        ];
        let a_node = vec![-0.5, 0.0, 0.0, -0.5];
        let a_osc = vec![0.0, 1.0, -1.0, 0.0];
        let x0 = vec![0.2, -0.1, 0.0, 0.3, 1.0, 0.0];
        let mut p = LinearNetwork::new(
            2,
            vec![a_node.clone(), a_node.clone(), a_osc.clone()],
            Links::new(3, links.clone()).unwrap(),
            x0.clone(),
            x0.clone(),
        )
        .unwrap();
        let t_end = 8.0;
        let grid = uniform_grid(0.0, t_end, 0.1);
        let sol = solve(&mut p, 0.0, t_end, &grid, &opts());
        assert!(sol.outcome.is_completed());

        // Hand integration.
        let h = 1e-3;
        let steps = (t_end / h).round() as usize;
        let dim = 6;
        let mut xs = vec![x0.clone()];
        let mut fs: Vec<Vec<f64>> = Vec::new();
        let mats = [a_node.clone(), a_node, a_osc];
        let f = |t: f64, x: &[f64], xs: &[Vec<f64>], fs: &[Vec<f64>]| -> Vec<f64> {
            // Past value of component c at time s, by cubic Hermite on the hand grid.
            let past = |s: f64, c: usize| -> f64 {
                if s <= 0.0 {
                    return x0[c];
                }
                let k = ((s / h).floor() as usize).min(fs.len().saturating_sub(2));
                let th = (s - k as f64 * h) / h;
                let (y0, y1) = (xs[k][c], xs[k + 1][c]);
                let (d0, d1) = (fs[k][c] * h, fs[k + 1][c] * h);
                let h00 = 2.0 * th.powi(3) - 3.0 * th * th + 1.0;
                let h10 = th.powi(3) - 2.0 * th * th + th;
                let h01 = -2.0 * th.powi(3) + 3.0 * th * th;
                let h11 = th.powi(3) - th * th;
                h00 * y0 + h10 * d0 + h01 * y1 + h11 * d1
            };
            let mut dx = vec![0.0; dim];
            for i in 0..3 {
                for k in 0..2 {
                    let mut acc = mats[i][k * 2] * x[i * 2] + mats[i][k * 2 + 1] * x[i * 2 + 1];
                    for l in links.iter().filter(|l| l.to == i) {
                        acc += past(t - l.delay.at(t), l.from * 2 + k) - x[i * 2 + k];
                    }
                    dx[i * 2 + k] = acc;
                }
            }
            dx
        };
        // Delays ≥ 0.2 ≫ h keep every lookup inside the samples stored so far.
        let f0 = f(0.0, &xs[0], &xs, &fs);
        fs.push(f0);
        for s in 0..steps {
            let t = s as f64 * h;
            let x = xs[s].clone();
            let add = |a: &[f64], b: &[f64], c: f64| -> Vec<f64> {
                a.iter().zip(b).map(|(u, v)| u + c * v).collect()
            };
            let k1 = fs[s].clone();
            let k2 = f(t + h / 2.0, &add(&x, &k1, h / 2.0), &xs, &fs);
            let k3 = f(t + h / 2.0, &add(&x, &k2, h / 2.0), &xs, &fs);
            let k4 = f(t + h, &add(&x, &k3, h), &xs, &fs);
            let next: Vec<f64> = (0..dim)
                .map(|c| x[c] + h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]))
                .collect();
            let f_next = f(t + h, &next, &xs, &fs);
            xs.push(next);
            fs.push(f_next);
        }
        let mut worst: f64 = 0.0;
        for (k, &t) in sol.t.iter().enumerate() {
            let idx = (t / h).round() as usize;
            for (a, b) in sol.state(k).iter().zip(&xs[idx]) {
                worst = worst.max((a - b).abs());
            }
        }
        // The integrand has kinks where t − T(t) crosses 0 (not integrator breakpoints), which
        // limit both integrations there; measured agreement is about 1e-8.
        assert!(worst < 1e-7, "largest difference {worst}");
    }
}
