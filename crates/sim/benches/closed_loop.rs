//! The 20 s closed loop of the Chapter 4 3-D example (4.102) at ε = 0.04 s (Fig 4.1).

use criterion::{Criterion, criterion_group, criterion_main};
use lacs_control::adaptive::{
    AdaptiveController, AdaptiveParams, Variant, default_a_sp, reference_gain,
};
use lacs_control::filter::LowPassFilter;
use lacs_plants::chapter4::{Chapter4Plant, Example, LinearPart};
use lacs_sim::{ClosedLoop, InputForm, LoopConfig, Reference, SimOptions, simulate};
use std::hint::black_box;

fn three_d_loop(eps: f64) -> ClosedLoop {
    let ex = Example::ThreeD;
    let gamma = 1e5;
    let params = AdaptiveParams {
        a_m: ex.a_m(),
        a_sp: default_a_sp(3, gamma),
        b: ex.b(),
        gamma,
        theta_b: 100.0,
        sigma_b: 100.0,
        eps: 0.1,
        filters: (0..3)
            .map(|_| LowPassFilter::first_order(10.0).unwrap())
            .collect(),
        k_d: Some(reference_gain(&ex.a_m(), &ex.b(), &ex.d()).unwrap()),
        variant: Variant::Filtered,
        theta0: vec![0.0; 3],
        sigma0: vec![0.0; 3],
    };
    let config = LoopConfig {
        input_delay_s: eps,
        predictor_delay_s: 0.0,
        lambda: vec![],
        output_matrix: Some(ex.d()),
        reference: Reference::constant(&[1.0, 1.0, 1.0]),
        noise: None,
        input_form: InputForm::Torque,
    };
    ClosedLoop::new(
        Box::new(Chapter4Plant::new(ex, LinearPart::Design)),
        vec![0.0; 3],
        Box::new(AdaptiveController::new(params).unwrap()),
        config,
    )
    .unwrap()
}

fn bench(c: &mut Criterion) {
    let opts = SimOptions {
        t_end: 20.0,
        dt_out: 0.005,
        h_max: 0.005,
        ..SimOptions::default()
    };
    c.bench_function("ch4_3d_closed_loop_20s_eps_0.04", |b| {
        b.iter(|| {
            let mut cl = three_d_loop(0.04);
            black_box(simulate(&mut cl, black_box(&opts)))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
