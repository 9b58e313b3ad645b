//! x'(t) = −x(t − 1), x = 1 for t ≤ 0, solved with DOPRI5 at rtol 1e-8 on [0, 5] and [0, 20],
//! sampled every 0.01 s.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lacs_dde::{DdeProblem, History, Options, solve, uniform_grid};

struct MinusDelayed;

impl DdeProblem for MinusDelayed {
    fn dim(&self) -> usize {
        1
    }
    fn delays(&self) -> Vec<f64> {
        vec![1.0]
    }
    fn initial_history(&self, _t: f64, out: &mut [f64]) {
        out[0] = 1.0;
    }
    fn rhs(&mut self, t: f64, _x: &[f64], history: &dyn History, dx: &mut [f64]) {
        dx[0] = -history.component(t - 1.0, 0);
    }
}

fn bench(c: &mut Criterion) {
    let opts = Options {
        rtol: 1e-8,
        atol: 1e-10,
        ..Options::default()
    };
    for t_end in [5.0, 20.0] {
        let grid = uniform_grid(0.0, t_end, 0.01);
        c.bench_function(&format!("minus_x_delay_0_{t_end}_rtol1e-8"), |b| {
            b.iter(|| solve(black_box(&mut MinusDelayed), 0.0, t_end, &grid, &opts))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
