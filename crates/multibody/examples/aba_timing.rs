//! Forward dynamics of the 6-DOF ship arm (the model and state of the `dynamics` benchmark's
//! `forward_dynamics_ship_arm_6dof`), timed per call and printed as JSON with q̈, for the side
//! by side comparison with Pinocchio's `aba` (bench/peers/aba_pinocchio.py).
//!
//! `cargo run --release -p lacs-multibody --example aba_timing -- [CALLS] [REPS]`
//!
//! CPU time is this thread's CPU time (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)`).

use lacs_multibody::{BodyInertia, Data, ModelBuilder, Se3, WORLD, forward_dynamics};
use nalgebra::{Matrix3, Vector3};
use std::hint::black_box;
use std::time::Instant;

/// Nanoseconds of CPU time this thread has used (`CLOCK_THREAD_CPUTIME_ID`).
fn thread_cpu_ns() -> Option<f64> {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime only writes the timespec it is given.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    (rc == 0).then_some(ts.tv_sec as f64 * 1e9 + ts.tv_nsec as f64)
}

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
        .expect("x_b");
    let z = b
        .add_prismatic("z_b", x, Se3::identity(), Vector3::z(), BodyInertia::zero())
        .expect("z_b");
    let ship = b
        .add_revolute(
            "phi_b",
            z,
            Se3::identity(),
            Vector3::y(),
            BodyInertia::new(1e5, Vector3::zeros(), Matrix3::identity() * 1.25e5),
        )
        .expect("phi_b");
    let a = b
        .add_revolute(
            "q3",
            ship,
            Se3::translation(Vector3::new(d_a, 0.0, 0.0)),
            Vector3::z(),
            BodyInertia::zero(),
        )
        .expect("q3");
    let link1 = b
        .add_revolute(
            "q1",
            a,
            Se3::identity(),
            Vector3::x(),
            BodyInertia::solid_cylinder_z(m1, l1 / 5.0, l1),
        )
        .expect("q1");
    b.add_revolute(
        "q2",
        link1,
        Se3::translation(Vector3::new(0.0, 0.0, l1)),
        Vector3::x(),
        BodyInertia::solid_cylinder_z(m2, l2 / 5.0, l2)
            .combined(&BodyInertia::point_mass(me, Vector3::new(0.0, 0.0, l2))),
    )
    .expect("q2");
    b.build()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let parse = |i: usize, default: usize| -> usize {
        args.get(i).map_or(default, |s| match s.parse() {
            Ok(v) if v > 0 => v,
            _ => {
                eprintln!(
                    "aba_timing: argument {} (`{s}`) is not a positive count",
                    i + 1
                );
                std::process::exit(2)
            }
        })
    };
    let (calls, reps) = (parse(0, 1_000_000), parse(1, 5));
    let model = ship_arm();
    let mut data = Data::new(&model);
    let q = [0.3, -0.2, 0.4, 0.5, 0.6, -0.7];
    let qd = [0.1, 0.2, -0.3, 0.4, -0.5, 0.6];
    let tau = [1.0, -2.0, 3.0, 0.5, -0.5, 0.25];
    let qdd = forward_dynamics(&model, &mut data, &q, &qd, &tau)
        .expect("forward dynamics")
        .to_vec();
    let (mut cpu, mut wall) = (Vec::new(), Vec::new());
    for _ in 0..reps {
        let (c0, w0) = (thread_cpu_ns(), Instant::now());
        for _ in 0..calls {
            let a = forward_dynamics(&model, &mut data, black_box(&q), black_box(&qd), &tau)
                .expect("forward dynamics");
            black_box(a[0]);
        }
        let w = w0.elapsed().as_secs_f64() * 1e9 / calls as f64;
        let c = match (c0, thread_cpu_ns()) {
            (Some(a), Some(b)) => (b - a) / calls as f64,
            _ => w,
        };
        cpu.push(c);
        wall.push(w);
    }
    let median = |v: &[f64]| {
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        s[s.len() / 2]
    };
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.2}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    println!(
        "{{\"ours\":\"lacs-multibody forward_dynamics\",\"calls_per_rep\":{calls},\"cpu_ns\":[{}],\"wall_ns\":[{}],\"median_cpu_ns\":{:.2},\"median_wall_ns\":{:.2},\"qdd\":[{}]}}",
        list(&cpu),
        list(&wall),
        median(&cpu),
        median(&wall),
        qdd.iter()
            .map(|x| format!("{x:e}"))
            .collect::<Vec<_>>()
            .join(",")
    );
}
