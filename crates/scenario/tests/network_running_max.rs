//! The running maximum ‖r_i,t‖∞ of the consensus modes (7.1), (7.35) is raised from the
//! accepted state (SPEC 1), whatever state the integrator's last stage evaluated: RODAS
//! evaluates the end of its step at the embedded solution, not at the accepted one.

use lacs_dde::DdeProblem;

mod common;
use common::Constant;
use lacs_network::build_network_loop_on;
use lacs_network::testbed::{ArmsOnPlatform, PlatformMotion, SimpleArm};
use lacs_plants::Plant;
use lacs_scenario::load_network;

fn consensus_loop(preset: &str) -> lacs_network::network_loop::NetworkLoop {
    let sc = load_network(preset, &["delay.communication_s=1.0".into()]).unwrap();
    let plant = ArmsOnPlatform::new(
        vec![SimpleArm::double_integrator(3); 4],
        PlatformMotion::still(),
    )
    .unwrap();
    let x0 = vec![0.0; plant.state_dim()];
    build_network_loop_on(&sc, Box::new(plant), x0).unwrap()
}

/// r_1(0) = (L q0)_1 = [7, 1.6, −4.9] from the Table 6.1 angles (‖·‖∞ = 7). A last stage at a
/// state with every joint rate 50 rad/s must not raise m_1; the accepted state with q̇_11 = 0.5
/// gives r_11 = 7.5, so m_1 becomes 7.5 and the other arms keep their m_i(0).
#[test]
fn consensus_running_max_comes_from_the_accepted_state() {
    for preset in ["net-consensus", "net-leader-const"] {
        let mut lp = consensus_loop(preset);
        let dim = lp.dim();
        let mut x0 = vec![0.0; dim];
        lp.initial_state(0.0, &mut x0);
        let m: Vec<usize> = (0..4).map(|i| lp.running_max_index(i)).collect();
        let m0: Vec<f64> = m.iter().map(|&k| x0[k]).collect();
        assert!((m0[0] - 7.0).abs() < 1e-12, "{preset}: m(0) = {m0:?}");
        let history = Constant(x0.clone());
        let qd = lp.robot_maps()[0].qd.clone();
        let mut stage = x0.clone();
        for map in lp.robot_maps() {
            for &k in &map.qd {
                stage[k] = 50.0;
            }
        }
        let mut dx = vec![0.0; dim];
        lp.rhs(0.5, &stage, &history, &mut dx);
        let mut accepted = x0.clone();
        accepted[qd[0]] = 0.5;
        assert!(lp.after_step(0.5, &mut accepted), "{preset}");
        assert!(
            (accepted[m[0]] - 7.5).abs() < 1e-12,
            "{preset}: m_1 = {}",
            accepted[m[0]]
        );
        for i in 1..4 {
            assert_eq!(accepted[m[i]], m0[i], "{preset}: arm {}", i + 1);
        }
    }
}
