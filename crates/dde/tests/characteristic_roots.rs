//! A linear DDE x' = a x + b x(t − τ) grows at the rate of its rightmost characteristic root
//! λ = a + b e^{−λτ}.

use lacs_dde::{DdeProblem, History, Options, Outcome, solve, uniform_grid};

struct Linear {
    a: f64,
    b: f64,
    tau: f64,
}

impl DdeProblem for Linear {
    fn dim(&self) -> usize {
        1
    }
    fn delays(&self) -> Vec<f64> {
        vec![self.tau]
    }
    fn initial_history(&self, t: f64, out: &mut [f64]) {
        out[0] = 1.0 + 0.5 * t;
    }
    fn rhs(&mut self, t: f64, x: &[f64], history: &dyn History, dx: &mut [f64]) {
        dx[0] = self.a * x[0] + self.b * history.component(t - self.tau, 0);
    }
}

/// Complex numbers, just enough for Newton's method on the characteristic equation.
#[derive(Clone, Copy, Debug)]
struct C(f64, f64);

impl C {
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
    fn exp(self) -> C {
        let m = self.0.exp();
        C(m * self.1.cos(), m * self.1.sin())
    }
    fn abs(self) -> f64 {
        self.0.hypot(self.1)
    }
}

/// The rightmost root of λ − a − b e^{−λτ} = 0: Newton's method from a grid of starting points
/// in the upper half plane, keeping the converged root with the largest real part.
fn rightmost_root(a: f64, b: f64, tau: f64) -> C {
    let mut best: Option<C> = None;
    for re in -8..=8 {
        for im in 0..=20 {
            let mut l = C(re as f64 * 0.25, im as f64 * 0.5);
            for _ in 0..100 {
                let e = C(-l.0 * tau, -l.1 * tau).exp();
                let g = l.add(C(-a, 0.0)).add(C(-b, 0.0).mul(e));
                let dg = C(1.0, 0.0).add(C(b * tau, 0.0).mul(e));
                let step = g.div(dg);
                l = l.add(C(-step.0, -step.1));
                if step.abs() < 1e-15 {
                    break;
                }
            }
            let e = C(-l.0 * tau, -l.1 * tau).exp();
            let residual = l.add(C(-a, 0.0)).add(C(-b, 0.0).mul(e)).abs();
            if residual < 1e-12 && best.is_none_or(|r| l.0 > r.0) {
                best = Some(l);
            }
        }
    }
    best.expect("Newton found a root")
}

fn tight() -> Options {
    Options {
        rtol: 1e-10,
        atol: 1e-12,
        ..Options::default()
    }
}

/// x' = −x(t − 2): the rightmost roots are a complex pair with positive real part, so the
/// solution oscillates with growing amplitude. The ratio of successive maxima over [30, 70]
/// gives the real part, their spacing the imaginary part; both match the root to 1e-3.
#[test]
fn oscillatory_growth_matches_rightmost_root() {
    let (a, b, tau) = (0.0, -1.0, 2.0);
    let root = rightmost_root(a, b, tau);
    assert!(root.0 > 0.0 && root.1 > 0.0, "{root:?}");
    let dt = 1e-3;
    let grid = uniform_grid(30.0, 70.0, dt);
    let sol = solve(&mut Linear { a, b, tau }, 0.0, 70.0, &grid, &tight());
    assert_eq!(sol.outcome, Outcome::Completed);
    let x: Vec<f64> = sol.component(0).collect();
    // Local maxima refined by a parabola through the three samples around them.
    let mut peaks = Vec::new();
    for k in 1..x.len() - 1 {
        if x[k] > x[k - 1] && x[k] >= x[k + 1] && x[k] > 0.0 {
            let (l, c, r) = (x[k - 1], x[k], x[k + 1]);
            let shift = 0.5 * (l - r) / (l - 2.0 * c + r);
            peaks.push((sol.t[k] + shift * dt, c - 0.25 * (l - r) * shift));
        }
    }
    assert!(peaks.len() >= 5, "{} peaks", peaks.len());
    for w in peaks.windows(2) {
        let period = w[1].0 - w[0].0;
        let growth = (w[1].1 / w[0].1).ln() / period;
        let omega = 2.0 * std::f64::consts::PI / period;
        assert!(
            (growth - root.0).abs() < 1e-3,
            "growth {growth} vs {}",
            root.0
        );
        assert!((omega - root.1).abs() < 1e-3, "ω {omega} vs {}", root.1);
    }
}

/// x' = −x + 2 x(t − 1): a real rightmost root; the least-squares slope of ln x over [20, 40]
/// matches it to 1e-3.
#[test]
fn real_growth_matches_rightmost_root() {
    let (a, b, tau) = (-1.0, 2.0, 1.0);
    let root = rightmost_root(a, b, tau);
    assert!(root.1.abs() < 1e-9 && root.0 > 0.0, "{root:?}");
    let grid = uniform_grid(20.0, 40.0, 0.1);
    let sol = solve(&mut Linear { a, b, tau }, 0.0, 40.0, &grid, &tight());
    assert_eq!(sol.outcome, Outcome::Completed);
    let n = sol.t.len() as f64;
    let ys: Vec<f64> = sol.component(0).map(f64::ln).collect();
    let (mt, my) = (sol.t.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let (mut sty, mut stt) = (0.0, 0.0);
    for (t, y) in sol.t.iter().zip(&ys) {
        sty += (t - mt) * (y - my);
        stt += (t - mt) * (t - mt);
    }
    let slope = sty / stt;
    assert!((slope - root.0).abs() < 1e-3, "slope {slope} vs {}", root.0);
}
