//! 20 s of tracking synchronisation for 4, 16 and 64 arms on random strongly connected graphs
//! of in-degree at most 3 (a ring plus random chords), T = 1 s on every edge. Uses the
//! decoupled Table 6.1 surrogate (`testbed::ArmsOnPlatform`), whose right-hand side is linear
//! in the number of arms, so the figure isolates the network loop's own cost. Prints the
//! accepted steps of each size so that the cost per arm per accepted step follows from the
//! criterion median. Group `sync_20s` runs the default solver (`auto`), `sync_20s_dopri5` plain
//! Dormand–Prince: the surrogate never enters a projection band, so the two take the same steps
//! and the difference is the cost of `auto`'s stiffness test, which forms and measures the
//! dim × dim Jacobian estimate after every accepted step.

use criterion::{Criterion, criterion_group, criterion_main};
use lacs_control::{AdaptiveController, AdaptiveParams};
use lacs_dde::Method;
use lacs_network::graph::{Digraph, Edge};
use lacs_network::links::{LinkDelay, Links, PreHistory};
use lacs_network::network_loop::{Mode, NetworkConfig, NetworkLoop, RobotMap};
use lacs_network::reference::{Trajectory, Wave};
use lacs_network::run::{SimOptions, simulate};
use lacs_network::scenario::TABLE_6_1_Q0;
use lacs_network::testbed::{ArmsOnPlatform, PlatformMotion, SimpleArm};
use lacs_plants::Plant;
use nalgebra::DMatrix;

fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn random_graph(n: usize, seed: u64) -> Digraph {
    let mut s = seed;
    let mut edges: Vec<Edge> = (0..n)
        .map(|i| Edge {
            from: i,
            to: (i + 1) % n,
            delay_s: None,
        })
        .collect();
    for to in 0..n {
        for _ in 0..2 {
            let from = (splitmix(&mut s) % n as u64) as usize;
            if from != to && !edges.iter().any(|e| e.from == from && e.to == to) {
                edges.push(Edge {
                    from,
                    to,
                    delay_s: None,
                });
            }
        }
    }
    Digraph::new("random", n, edges, None).unwrap()
}

fn network(n_arms: usize) -> NetworkLoop {
    let table = [
        ([11.0, 6.0, 5.5], [0.60, 0.50]),
        ([12.0, 8.0, 5.0], [0.55, 0.55]),
        ([9.0, 7.5, 6.0], [0.65, 0.40]),
        ([10.0, 7.0, 6.5], [0.50, 0.45]),
    ];
    let arms = (0..n_arms)
        .map(|i| SimpleArm::from_table_6_1(table[i % 4].0, table[i % 4].1))
        .collect();
    let plant = ArmsOnPlatform::new(arms, PlatformMotion::ship_like()).unwrap();
    let maps = RobotMap::split(&plant, n_arms).unwrap();
    let mut x0 = vec![0.0; plant.state_dim()];
    for (i, m) in maps.iter().enumerate() {
        for (k, &q) in m.q.iter().enumerate() {
            x0[q] = TABLE_6_1_Q0[i % 4][k];
        }
    }
    let a_m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-15.0, -20.0, -10.0]));
    let controllers = (0..n_arms)
        .map(|_| {
            AdaptiveController::new(
                AdaptiveParams::chapter2(a_m.clone(), 1e5, 20.0, 100.0, 100.0, 0.1).unwrap(),
            )
            .unwrap()
        })
        .collect();
    let graph = random_graph(n_arms, 7 + n_arms as u64);
    let config = NetworkConfig {
        mode: Mode::Sync,
        lambda: 1.0,
        reference: Trajectory {
            joints: vec![
                Wave::sine(1.0, 1.2),
                Wave::sine(1.0, 0.8),
                Wave::cosine(1.0, 1.0),
            ],
        },
        links: Links::from_graph(&graph, LinkDelay::Constant(1.0)).unwrap(),
        pre_history: PreHistory::Initial,
    };
    NetworkLoop::new(Box::new(plant), x0, maps, controllers, config).unwrap()
}

fn bench(c: &mut Criterion) {
    for (name, method) in [
        ("sync_20s", SimOptions::default().method),
        ("sync_20s_dopri5", Method::DormandPrince45),
    ] {
        let opts = SimOptions {
            dt_s: 0.05,
            method,
            ..SimOptions::default()
        };
        let mut group = c.benchmark_group(name);
        group.sample_size(10);
        for n in [4usize, 16, 64] {
            let run = simulate(&mut network(n), &opts);
            println!(
                "{name}, arms {n}: {:?}, accepted steps {}, rhs evaluations {}, switches {}",
                run.outcome, run.stats.accepted, run.stats.rhs_evals, run.stats.switches
            );
            group.bench_function(format!("arms_{n}"), |b| {
                b.iter(|| simulate(&mut network(n), &opts).stats.accepted)
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
