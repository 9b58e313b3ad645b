//! Right-hand-side cost of the plants: the 6-DOF ship arm (target ≤ 1 µs) on its generated M(q),
//! h(q, q̇) and on the multibody algorithms, the raw multibody forward dynamics (to show the cost
//! of the coordinate permutation, the sea forces and the scratch lock), an uncontended `Mutex` lock
//! alone, the rover with its constraint reduction, the 15-DOF ship with four arms, and the plants
//! from equations against their hand-written counterparts (the ship arm from T, U and sea forces;
//! the Chapter 4 3-D example from f(t, x, u)).

use std::hint::black_box;
use std::sync::Mutex;

use criterion::{Criterion, criterion_group, criterion_main};
use lacs_multibody::{Data, forward_dynamics};
use lacs_plants::Plant;
use lacs_plants::chapter4::{Chapter4Plant, Example, LinearPart};
use lacs_plants::equations::{LagrangianPlant, StateSpacePlant};
use lacs_plants::rover::Rover;
use lacs_plants::ship_arm::ShipArm;
use lacs_plants::ship_arms::ShipArms;

#[path = "../tests/common/specs.rs"]
mod specs;

fn bench(c: &mut Criterion) {
    let ship = ShipArm::paper();
    let x = [
        0.3, -0.2, 0.4, 0.05, 0.6, -0.7, 0.1, 0.2, -0.3, 0.01, -0.5, 0.6,
    ];
    let u = [1.0, -2.0, 3.0];
    let mut dx = [0.0; 12];
    c.bench_function("ship_arm_rhs_6dof", |b| {
        b.iter(|| {
            ship.rhs(black_box(1.3), black_box(&x), black_box(&u), &mut dx);
            black_box(dx[11]);
        })
    });

    c.bench_function("ship_arm_rhs_6dof_multibody", |b| {
        b.iter(|| {
            ship.rhs_multibody(black_box(1.3), black_box(&x), black_box(&u), &mut dx);
            black_box(dx[11]);
        })
    });

    let model = ship.model();
    let mut data = Data::new(model);
    let (q, qd, tau) = (&x[..6], &x[6..], [0.0, 0.0, 0.0, 3.0, 1.0, -2.0]);
    c.bench_function("multibody_forward_dynamics_ship_arm_6dof", |b| {
        b.iter(|| {
            let qdd = forward_dynamics(model, &mut data, black_box(q), black_box(qd), &tau);
            black_box(qdd.map(|a| a[0]).unwrap_or(0.0));
        })
    });

    let m = Mutex::new(0u64);
    c.bench_function("uncontended_mutex_lock", |b| {
        b.iter(|| {
            let mut g = m.lock().unwrap_or_else(|e| e.into_inner());
            *g += 1;
            black_box(*g);
        })
    });

    let rover = Rover::paper();
    let xr = [0.3, -0.2, 0.05, 0.4, 1.0, 2.0, 0.1, 0.2, -0.3, 0.5, 0.2];
    let ur = [1.0, -2.0, 0.5, 3.0];
    let mut dxr = [0.0; 11];
    c.bench_function("rover_rhs_constrained", |b| {
        b.iter(|| {
            rover.rhs(black_box(1.3), black_box(&xr), black_box(&ur), &mut dxr);
            black_box(dxr[10]);
        })
    });

    let arms = ShipArms::table_6_1();
    let xa = arms.initial_state();
    let ua = [0.5; 12];
    let mut dxa = vec![0.0; 30];
    c.bench_function("ship_4arms_rhs_15dof", |b| {
        b.iter(|| {
            arms.rhs(black_box(1.3), black_box(&xa), black_box(&ua), &mut dxa);
            black_box(dxa[29]);
        })
    });
}

fn bench_equations(c: &mut Criterion) {
    let x = [
        0.3, -0.2, 0.4, 0.05, 0.6, -0.7, 0.1, 0.2, -0.3, 0.01, -0.5, 0.6,
    ];
    let u = [1.0, -2.0, 3.0];
    let mut dx = [0.0; 12];
    let ship_spec = specs::lagrangian("ship_arm.toml");
    c.bench_function("ship_arm_equations_build", |b| {
        b.iter(|| black_box(LagrangianPlant::new(black_box(&ship_spec)).is_ok()))
    });
    let ship = LagrangianPlant::new(&ship_spec).expect("valid spec");
    println!(
        "ship arm from equations: {} instructions",
        ship.instructions()
    );
    c.bench_function("ship_arm_equations_rhs_6dof", |b| {
        b.iter(|| {
            ship.rhs(black_box(1.3), black_box(&x), black_box(&u), &mut dx);
            black_box(dx[11]);
        })
    });

    let (r, ur) = ([0.3, -0.8, 1.1], [0.5, -1.0, 2.0]);
    let mut dr = [0.0; 3];
    let hand = Chapter4Plant::new(Example::ThreeD, LinearPart::Printed);
    c.bench_function("ch4_3d_rhs", |b| {
        b.iter(|| {
            hand.rhs(black_box(1.3), black_box(&r), black_box(&ur), &mut dr);
            black_box(dr[2]);
        })
    });
    let eq = StateSpacePlant::new(&specs::state_space("ch4_3d.toml")).expect("valid spec");
    println!("ch4-3d from equations: {} instructions", eq.instructions());
    c.bench_function("ch4_3d_equations_rhs", |b| {
        b.iter(|| {
            eq.rhs(black_box(1.3), black_box(&r), black_box(&ur), &mut dr);
            black_box(dr[2]);
        })
    });
}

criterion_group!(benches, bench, bench_equations);
criterion_main!(benches);
