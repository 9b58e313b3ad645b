//! Rightmost characteristic roots of the 4-state example of Sec 3.3 (target ≤ 2 ms per
//! parameter point).

use criterion::{Criterion, criterion_group, criterion_main};
use lacs_lti::examples::scalar_l1_example;
use lacs_lti::rightmost_roots;
use std::hint::black_box;

fn spectrum(c: &mut Criterion) {
    let sys = scalar_l1_example(800.0, 0.4, 10.0);
    for n in [16usize, 24, 32] {
        c.bench_function(&format!("rightmost_roots_sec3_3_N{n}"), |b| {
            b.iter(|| rightmost_roots(black_box(&sys), 4, n))
        });
    }
}

criterion_group!(benches, spectrum);
criterion_main!(benches);
