//! The 20 s ship step of Fig 2.4 at α = 1 (preset `ship-step`: Γ = 10⁶, rtol 1e-6, atol 1e-8)
//! end to end, the closed loop that docs/performance.md times against SciPy's RK45 on
//! Pinocchio's `aba` (bench/peers/ship_step_scipy.py): `auto` (the default) and DOPRI5 alone,
//! whose step count is the one to compare with RK45's.

use criterion::{Criterion, criterion_group, criterion_main};
use lacs_sim::simulate;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("ship_step_alpha_1_20s");
    group.sample_size(10);
    for solver in ["auto", "dormand-prince"] {
        let scenario = lacs_scenario::load(
            "ship-step",
            &[
                "reference.alpha=1".into(),
                "simulation.horizon_s=20".into(),
                format!("simulation.solver={solver}"),
            ],
        )
        .expect("the ship-step preset loads");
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
