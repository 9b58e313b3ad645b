//! Cost of one controller right-hand-side evaluation (control + derivative), the per-stage work
//! the closed-loop simulator asks of this crate.

use criterion::{Criterion, criterion_group, criterion_main};
use lacs_control::{AdaptiveController, AdaptiveParams, LowPassFilter};
use nalgebra::{DMatrix, DVector};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    // Ship-arm tuning (Sec 2.5.2), n = m = 3, first-order filters.
    let a_m = DMatrix::from_diagonal(&DVector::from_vec(vec![-30.0, -20.0, -15.0]));
    let ctrl = AdaptiveController::new(
        AdaptiveParams::chapter2(a_m.clone(), 1e6, 10.0, 100.0, 100.0, 0.1).unwrap(),
    )
    .unwrap();
    let xc: Vec<f64> = (0..ctrl.state_dim()).map(|i| 0.01 * i as f64).collect();
    let r = [0.2, -0.1, 0.1];
    let (mut u, mut dxc) = ([0.0; 3], vec![0.0; ctrl.state_dim()]);
    c.bench_function("control+derivative n=m=3 first-order", |b| {
        b.iter(|| {
            ctrl.control(black_box(&xc), 0.5, &[], &mut u);
            ctrl.derivative(black_box(&xc), black_box(&r), 0.5, &u, &[], &mut dxc);
            black_box(&dxc);
        })
    });

    // Same with the second-order filter of Sec 3.1 on every channel.
    let mut p = AdaptiveParams::chapter2(a_m, 1e6, 10.0, 100.0, 100.0, 0.1).unwrap();
    let f2 = LowPassFilter::from_transfer_function(&[13.0, 2.0], &[1.0, 13.0, 2.0]).unwrap();
    p.filters = vec![f2; 3];
    let ctrl2 = AdaptiveController::new(p).unwrap();
    let xc2: Vec<f64> = (0..ctrl2.state_dim()).map(|i| 0.01 * i as f64).collect();
    let mut dxc2 = vec![0.0; ctrl2.state_dim()];
    c.bench_function("control+derivative n=m=3 second-order", |b| {
        b.iter(|| {
            ctrl2.control(black_box(&xc2), 0.5, &[], &mut u);
            ctrl2.derivative(black_box(&xc2), black_box(&r), 0.5, &u, &[], &mut dxc2);
            black_box(&dxc2);
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
