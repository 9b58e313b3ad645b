//! The 20 s ship sinusoid of Fig 2.5 (preset `ship-sine`: Γ = 10⁶, rtol 1e-6) end to end, once
//! per integrator: DOPRI5 alone, whose steps are held by the projection band's stiffness, and
//! `auto`, which hands the band phases to the Rosenbrock–W method (target: median ≤ 1 s).

use criterion::{Criterion, criterion_group, criterion_main};
use lacs_sim::simulate;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("ship_sine_20s");
    group.sample_size(10);
    for solver in ["auto", "dormand-prince"] {
        let scenario = lacs_scenario::load("ship-sine", &[format!("simulation.solver={solver}")])
            .expect("the ship-sine preset loads");
        group.bench_function(solver, |b| {
            b.iter(|| {
                let mut cl = scenario.build_loop().expect("the preset builds");
                black_box(simulate(&mut cl, black_box(&scenario.simulation)))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
