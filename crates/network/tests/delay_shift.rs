//! A chain of two robots (the leader sends to the follower): doubling the link delay shifts
//! the follower's response by the added delay (Sec 7.3, the check), and the measured
//! lag of best fit equals the delay difference.

use lacs_control::{AdaptiveController, AdaptiveParams};
use lacs_network::links::{Link, LinkDelay, Links, PreHistory};
use lacs_network::network_loop::{Mode, NetworkConfig, NetworkLoop, RobotMap};
use lacs_network::reference::Trajectory;
use lacs_network::run::{NetworkRun, SimOptions, simulate};
use lacs_network::testbed::{ArmsOnPlatform, PlatformMotion, SimpleArm};
use nalgebra::DMatrix;

fn chain(delay_s: f64) -> NetworkRun {
    let plant = ArmsOnPlatform::new(
        vec![
            SimpleArm::double_integrator(1),
            SimpleArm::double_integrator(1),
        ],
        PlatformMotion::still(),
    )
    .unwrap();
    let maps = RobotMap::split(&plant, 2).unwrap();
    let ctrl = || {
        let p = AdaptiveParams::chapter2(
            DMatrix::from_element(1, 1, -10.0),
            1e4,
            20.0,
            100.0,
            100.0,
            0.1,
        )
        .unwrap();
        AdaptiveController::new(p).unwrap()
    };
    let links = Links::new(
        2,
        vec![Link {
            from: 1,
            to: 0,
            delay: LinkDelay::Constant(delay_s),
        }],
    )
    .unwrap();
    let config = NetworkConfig {
        mode: Mode::Leader {
            leader: 1,
            gain: 1.0,
        },
        lambda: 1.0,
        reference: Trajectory::constant(&[1.0]),
        links,
        pre_history: PreHistory::Initial,
    };
    let mut lp = NetworkLoop::new(
        Box::new(plant),
        vec![0.0; 4],
        maps,
        vec![ctrl(), ctrl()],
        config,
    )
    .unwrap();
    let opts = SimOptions {
        horizon_s: 12.0,
        dt_s: 0.01,
        rtol: 1e-9,
        atol: 1e-11,
        ..SimOptions::default()
    };
    let run = simulate(&mut lp, &opts);
    assert!(run.outcome.is_completed(), "{:?}", run.outcome);
    run
}

#[test]
fn doubling_the_link_delay_shifts_the_follower_by_the_delay() {
    let (t1, t2) = (0.5, 1.0);
    let a = chain(t1);
    let b = chain(t2);
    let shift = ((t2 - t1) / 0.01).round() as usize;
    // The leader does not hear the link: identical in both runs.
    for s in 0..a.t.len() {
        assert!((a.q[1][0][s] - b.q[1][0][s]).abs() < 1e-9);
    }
    // The follower rests exactly until the first message arrives (t = T), then moves.
    for (run, t_link) in [(&a, t1), (&b, t2)] {
        for (s, &t) in run.t.iter().enumerate() {
            if t <= t_link {
                assert_eq!(run.q[0][0][s], 0.0, "t = {t}");
            }
        }
    }
    let first_motion = |run: &NetworkRun| run.q[0][0].iter().position(|v| v.abs() > 1e-6).unwrap();
    assert_eq!(first_motion(&b) - first_motion(&a), shift);
    // q_follower(t; 2T) = q_follower(t − T; T) along the whole run.
    let mut worst: f64 = 0.0;
    for s in shift..a.t.len() {
        worst = worst.max((b.q[0][0][s] - a.q[0][0][s - shift]).abs());
    }
    assert!(worst < 1e-6, "largest mismatch {worst}");
    // It moved substantially (the check is not vacuous).
    assert!(a.q[0][0].last().unwrap().abs() > 0.5);
    // The lag metric recovers the shift.
    let lag = lacs_network::metrics::best_fit_lag(&a.t, &b.q[0][0], &a.q[0][0], 2.0).unwrap();
    assert!((lag - (t2 - t1)).abs() < 0.01, "lag {lag}");
}
