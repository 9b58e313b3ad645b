//! Rightmost characteristic roots of the 4-state example of Sec 3.3 (target ≤ 2 ms per
//! parameter point; the ten rightmost at N = 24 are the workload compared with DDE-BIFTOOL's
//! `p_stabil` in docs/performance.md), the same through the full collocation matrix of size
//! n(N + 1) (the eigen-solve the reduction avoids), and the three Hopf curves of Fig 3.7
//! (target ≤ 1 s in total) and the single ω = 10 curve set compared with `br_contn`.

use criterion::{Criterion, criterion_group, criterion_main};
use lacs_lti::examples::scalar_l1_example;
use lacs_lti::{HopfOptions, hopf_branches, rightmost_roots};
use std::hint::black_box;

fn spectrum(c: &mut Criterion) {
    let sys = scalar_l1_example(800.0, 0.4, 10.0);
    for n in [16usize, 24] {
        c.bench_function(&format!("rightmost_roots_sec3_3_N{n}"), |b| {
            b.iter(|| rightmost_roots(black_box(&sys), 4, n))
        });
    }
    c.bench_function("rightmost_roots_10_sec3_3_N24", |b| {
        b.iter(|| rightmost_roots(black_box(&sys), 10, 24))
    });
    c.bench_function("eigenvalues_full_collocation_sec3_3_N24", |b| {
        let m = sys.collocation_matrix(24).unwrap();
        b.iter(|| black_box(&m).eigenvalues())
    });
    c.bench_function("eigenvalues_reduced_collocation_sec3_3_N24", |b| {
        let m = sys.reduced_collocation_matrix(24).unwrap();
        b.iter(|| black_box(&m).eigenvalues())
    });
}

fn hopf(c: &mut Criterion) {
    let mut group = c.benchmark_group("hopf");
    group.sample_size(10);
    group.bench_function("fig_3_7_three_branches_gamma_1_5000", |b| {
        b.iter(|| {
            for omega in [5.0, 10.0, 15.0] {
                black_box(
                    hopf_branches(
                        |g, tau| scalar_l1_example(g, tau, omega),
                        (1.0, 5000.0),
                        1.0,
                        &HopfOptions::default(),
                    )
                    .ok(),
                );
            }
        })
    });
    group.bench_function("omega_10_gamma_1_5000", |b| {
        b.iter(|| {
            black_box(
                hopf_branches(
                    |g, tau| scalar_l1_example(g, tau, 10.0),
                    (1.0, 5000.0),
                    1.0,
                    &HopfOptions::default(),
                )
                .ok(),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, spectrum, hopf);
criterion_main!(benches);
