//! The per-right-hand-side methods allocate nothing: counted with a wrapping global allocator.

use lacs_alloc_count::{CountingAllocator, allocations};

use lacs_control::{AdaptiveController, AdaptiveParams, LowPassFilter, Variant};
use nalgebra::{DMatrix, DVector};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn control_and_derivative_do_not_allocate() {
    let a_m = DMatrix::from_diagonal(&DVector::from_vec(vec![-30.0, -20.0, -15.0]));
    let mut p = AdaptiveParams::chapter2(a_m, 1e6, 10.0, 100.0, 100.0, 0.1).unwrap();
    p.filters[2] = LowPassFilter::from_transfer_function(&[13.0, 2.0], &[1.0, 13.0, 2.0]).unwrap();
    p.k_d = Some(DMatrix::identity(3, 3) * -2.0);
    let filtered = AdaptiveController::new(p.clone()).unwrap();
    p.variant = Variant::ModelReference;
    let model_ref = AdaptiveController::new(p).unwrap();
    // The counter is live: an allocation is seen.
    let probe_before = allocations();
    let probe = std::hint::black_box(vec![1u8; 16]);
    assert!(allocations() > probe_before);
    drop(probe);
    let r = [0.2, -0.1, 0.1];
    let y_d = [1.0, 1.0, 1.0];
    let mut u = [0.0; 3];
    let mut err = [0.0; 3];
    for c in [&filtered, &model_ref] {
        // θ̂₁ in the projection shell so that the projecting branch runs too.
        let mut xc = vec![0.01; c.state_dim()];
        xc[3] = 99.95;
        let mut dxc = vec![0.0; c.state_dim()];
        let before = allocations();
        for _ in 0..100 {
            c.control(&xc, 0.5, &y_d, &mut u);
            c.derivative(&xc, &r, 0.5, &u, &y_d, &mut dxc);
            c.prediction_error(&xc, &r, &mut err);
        }
        let after = allocations();
        assert_eq!(after, before, "allocations during evaluation");
        assert!(dxc.iter().all(|v| v.is_finite()));
    }
}
