//! Forward dynamics of the 6-DOF ship + arm model (3 ship DOF: surge x along w1, heave z along
//! w3, roll about w2; then the 3-DOF arm of SPEC 2.1), plus CRBA and RNEA alone.

use criterion::{Criterion, criterion_group, criterion_main};
use lacs_multibody::{
    BodyInertia, Data, ModelBuilder, Se3, WORLD, bias_forces, crba, forward_dynamics,
};
use nalgebra::{Matrix3, Vector3};
use std::hint::black_box;

fn ship_arm() -> lacs_multibody::Model {
    let (l1, l2, m1, m2, me, d_a) = (0.25, 0.2, 6.0, 4.0, 5.0, 3.0);
    let mut b = ModelBuilder::new();
    let x = b
        .add_prismatic(
            "x_b",
            WORLD,
            Se3::identity(),
            Vector3::x(),
            BodyInertia::zero(),
        )
        .unwrap();
    let z = b
        .add_prismatic("z_b", x, Se3::identity(), Vector3::z(), BodyInertia::zero())
        .unwrap();
    let ship = b
        .add_revolute(
            "phi_b",
            z,
            Se3::identity(),
            Vector3::y(),
            BodyInertia::new(1e5, Vector3::zeros(), Matrix3::identity() * 1.25e5),
        )
        .unwrap();
    let a = b
        .add_revolute(
            "q3",
            ship,
            Se3::translation(Vector3::new(d_a, 0.0, 0.0)),
            Vector3::z(),
            BodyInertia::zero(),
        )
        .unwrap();
    let link1 = b
        .add_revolute(
            "q1",
            a,
            Se3::identity(),
            Vector3::x(),
            BodyInertia::solid_cylinder_z(m1, l1 / 5.0, l1),
        )
        .unwrap();
    b.add_revolute(
        "q2",
        link1,
        Se3::translation(Vector3::new(0.0, 0.0, l1)),
        Vector3::x(),
        BodyInertia::solid_cylinder_z(m2, l2 / 5.0, l2)
            .combined(&BodyInertia::point_mass(me, Vector3::new(0.0, 0.0, l2))),
    )
    .unwrap();
    b.build()
}

fn bench(c: &mut Criterion) {
    let model = ship_arm();
    let mut data = Data::new(&model);
    let q = [0.3, -0.2, 0.4, 0.5, 0.6, -0.7];
    let qd = [0.1, 0.2, -0.3, 0.4, -0.5, 0.6];
    let tau = [1.0, -2.0, 3.0, 0.5, -0.5, 0.25];
    c.bench_function("forward_dynamics_ship_arm_6dof", |b| {
        b.iter(|| {
            let qdd =
                forward_dynamics(&model, &mut data, black_box(&q), black_box(&qd), &tau).unwrap();
            black_box(qdd[0]);
        })
    });
    c.bench_function("crba_ship_arm_6dof", |b| {
        b.iter(|| black_box(crba(&model, &mut data, black_box(&q)).unwrap()[(0, 0)]))
    });
    c.bench_function("rnea_bias_ship_arm_6dof", |b| {
        b.iter(|| {
            black_box(bias_forces(&model, &mut data, black_box(&q), black_box(&qd)).unwrap()[0])
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
