//! The filter-bandwidth condition of the consensus network (7.1)–(7.5) (`lacs_network::bandwidth`):
//! the frozen-configuration reference loop against Routh–Hurwitz, against the adaptive network
//! loop on arms of known inertia, and on the Table 6.1 ship arms at their initial angles.

use lacs_network::bandwidth::{
    ConsensusReference, critical_bandwidth, scalar_threshold, table_6_1_inverse_inertia,
};
use lacs_network::graph::Digraph;
use lacs_network::testbed::{ArmsOnPlatform, PlatformMotion, SimpleArm};
use lacs_network::{NetworkResult, build_network_loop_on, run_network_loop};
use lacs_plants::Plant;
use lacs_scenario::load_network;
use nalgebra::DMatrix;

/// A_m = −diag(15, 20, 10) of Sec 6.9.
const A: [f64; 3] = [15.0, 20.0, 10.0];

fn fig7_1a() -> DMatrix<f64> {
    Digraph::preset("fig7-1a").unwrap().laplacian()
}

/// Routh–Hurwitz on s³ + κs² + κ(a + μ)s + κaμ: on the complete digraph K4 (μ = 4, thrice) the
/// critical bandwidth at ω = 1 is max over joints of aμ/(a + μ) = 80/24 (joint 2).
#[test]
fn critical_bandwidth_matches_routh_hurwitz_on_the_complete_graph() {
    let pairs: Vec<[usize; 2]> = (1..=4)
        .flat_map(|i| (1..=4).filter(move |&j| j != i).map(move |j| [i, j]))
        .collect();
    let l = Digraph::from_pairs("k4", 4, &pairs, None)
        .unwrap()
        .laplacian();
    let k = critical_bandwidth(0.1, 100.0, |k| {
        ConsensusReference::identical(&l, 1.0, &A, k)
    })
    .unwrap()
    .unwrap();
    let expected = A
        .iter()
        .map(|&a| scalar_threshold(a, 4.0))
        .fold(0.0, f64::max);
    assert!((expected - 80.0 / 24.0).abs() < 1e-12);
    assert!(
        (k - expected).abs() < 1e-5 * expected,
        "k* = {k}, Routh {expected}"
    );
}

/// On fig7-1a (μ = 1.5 ± 0.87i, 3) the real mode μ = 3 of joint 2 sets the threshold:
/// kω > 20·3/23; with unit-less inertia I = 1/ω the critical bandwidth is I·60/23.
#[test]
fn fig7_1a_threshold_is_set_by_the_real_laplacian_mode() {
    let l = fig7_1a();
    for inertia in [1.0, 7.0, 8.5] {
        let k = critical_bandwidth(0.1, 1000.0, |k| {
            ConsensusReference::identical(&l, 1.0 / inertia, &A, k)
        })
        .unwrap()
        .unwrap();
        let expected = inertia * scalar_threshold(20.0, 3.0);
        assert!(
            (k - expected).abs() < 1e-4 * expected,
            "I = {inertia}: k* = {k}"
        );
    }
}

/// The Sec 6.9 consensus controller at k = 20 rad/s (Γ = 1e5, fig7-1a; the preset runs at
/// 2π·20 rad/s) on four banks of unit-free
/// double integrators I q̈ = u, platform still, from the Table 6.1 angles.
fn double_integrators(inertia: f64, delay_s: f64, horizon_s: f64) -> NetworkResult {
    double_integrators_with(inertia, delay_s, horizon_s, "initial")
}

/// [`double_integrators`] with `delay.pre_history` set.
fn double_integrators_with(
    inertia: f64,
    delay_s: f64,
    horizon_s: f64,
    pre_history: &str,
) -> NetworkResult {
    let sc = load_network(
        "net-consensus",
        &[
            format!("delay.communication_s={delay_s}"),
            format!("simulation.horizon_s={horizon_s}"),
            format!("delay.pre_history={pre_history}"),
            "controller.bandwidth_rad_s=20".to_string(),
        ],
    )
    .unwrap();
    let arm = SimpleArm {
        inertia: vec![inertia; 3],
        damping: vec![0.0; 3],
        load: vec![0.0; 3],
    };
    let plant = ArmsOnPlatform::new(vec![arm; 4], PlatformMotion::still()).unwrap();
    let x0 = vec![0.0; plant.state_dim()];
    let lp = build_network_loop_on(&sc, Box::new(plant), x0).unwrap();
    run_network_loop(&sc, lp)
}

fn max_abs_r(res: &NetworkResult) -> f64 {
    res.run
        .r
        .iter()
        .flatten()
        .flatten()
        .fold(0.0, |a, v| a.max(v.abs()))
}

/// Below the threshold (I = 6: kω = 3.3 > 60/23) the adaptive loop behaves as (7.33) without
/// bias: ‖r‖ never exceeds ‖r(0)‖∞ = 7 and, with T = 0, the arms reach α^k = lᵀq0^k / lᵀ1.
#[test]
fn heavy_enough_filter_reaches_the_unbiased_consensus_at_t_0() {
    let res = double_integrators(6.0, 0.0, 20.0);
    assert!(res.completed, "{}", res.outcome);
    let r = max_abs_r(&res);
    assert!(r <= 7.0 + 1e-6, "max |r| = {r}");
    let reached = res.metrics.consensus_reached.unwrap();
    let predicted = res.metrics.consensus_predicted.unwrap();
    for (a, b) in reached.iter().zip(&predicted) {
        assert!(
            (a - b).abs() < 1e-3,
            "reached {reached:?}, predicted {predicted:?}"
        );
    }
    let spread = res.metrics.consensus_spread.unwrap();
    assert!(spread.iter().all(|s| *s < 1e-3), "spread {spread:?}");
}

/// With T = 1 s the same arms reach the consensus of the delayed protocol (7.6) from rest,
/// weights l_i(1 + T·|S_i|), not the unbiased α^k.
#[test]
fn heavy_enough_filter_reaches_the_delayed_protocol_consensus_at_t_1() {
    let res = double_integrators(6.0, 1.0, 40.0);
    assert!(res.completed, "{}", res.outcome);
    let reached = res.metrics.consensus_reached.unwrap();
    let delayed = res.metrics.consensus_predicted_delayed.unwrap();
    let unbiased = res.metrics.consensus_predicted.unwrap();
    for k in 0..3 {
        assert!(
            (reached[k] - delayed[k]).abs() < 2e-3,
            "reached {reached:?}, delayed prediction {delayed:?}"
        );
        assert!((reached[k] - unbiased[k]).abs() > 0.02);
    }
}

/// The same with nothing received before t = 0 (`delay.pre_history = "zero"`): the arms reach
/// the zero-pre-history consensus lᵀq0^k / (lᵀ1 + T Σ_i l_i |S_i|), which is the unbiased α^k
/// scaled by lᵀ1 / lᵀ(I + TD)1 = 9/21 on fig7-1a, not the consensus from rest.
#[test]
fn a_zero_pre_history_reaches_the_scaled_consensus_at_t_1() {
    let res = double_integrators_with(6.0, 1.0, 40.0, "zero");
    assert!(res.completed, "{}", res.outcome);
    let reached = res.metrics.consensus_reached.unwrap();
    let zero = res.metrics.consensus_predicted_zero_history.unwrap();
    let rest = res.metrics.consensus_predicted_delayed.unwrap();
    let unbiased = res.metrics.consensus_predicted.unwrap();
    for k in 0..3 {
        assert!(
            (reached[k] - zero[k]).abs() < 2e-3,
            "reached {reached:?}, zero-pre-history prediction {zero:?}"
        );
        assert!((reached[k] - rest[k]).abs() > 0.02);
        assert!((zero[k] - unbiased[k] * 9.0 / 21.0).abs() < 1e-12);
    }
}

/// Past the threshold (I = 8.5: kω = 2.35 < 60/23 and < 15·3/18) the continuous loop is
/// unstable: ‖r‖ grows from 7 to more than three times that, with no projection bound reached.
#[test]
fn too_slow_a_filter_makes_the_consensus_grow() {
    let res = double_integrators(8.5, 0.0, 20.0);
    let r = max_abs_r(&res);
    assert!(r > 21.0, "max |r| = {r}");
}

/// Table 6.1 arms at their initial angles: the smallest eigenvalue of M_a⁻¹ is about 0.07
/// (arms 1 and 2, both with two in-neighbours), so the frozen reference loop is unstable at
/// k = 20 rad/s and stable at the text's "20 (Hz)" = 2π·20 rad/s; it needs k ≈ 34 rad/s.
#[test]
fn ship_arms_need_more_than_20_rad_s() {
    let sc = load_network("net-consensus", &[]).unwrap();
    let w = table_6_1_inverse_inertia(&sc.q0).unwrap();
    let a_m = DMatrix::from_fn(3, 3, |i, j| sc.tuning.a_m[i][j]);
    let l = fig7_1a();
    let at = |k: f64| {
        ConsensusReference::new(&l, &w, &a_m, k)
            .unwrap()
            .abscissa()
            .unwrap()
    };
    let low = at(20.0);
    let high = at(2.0 * std::f64::consts::PI * 20.0);
    assert!(low > 0.0, "k = 20 rad/s: abscissa {low}");
    assert!(high < 0.0, "k = 2π·20 rad/s: abscissa {high}");
    let k_star = critical_bandwidth(1.0, 1000.0, |k| ConsensusReference::new(&l, &w, &a_m, k))
        .unwrap()
        .unwrap();
    assert!(k_star > 30.0 && k_star < 40.0, "k* = {k_star}");
}

/// The scenario form gives the same loop as building it by hand, and the leader's extra
/// c(q_d − q_N) term (7.35) removes the consensus modes.
#[test]
fn scenario_reference_matches_the_hand_built_loop() {
    use lacs_network::bandwidth::scenario_reference;
    let sc = load_network("net-consensus", &[]).unwrap();
    let w = table_6_1_inverse_inertia(&sc.q0).unwrap();
    let a_m = DMatrix::from_fn(3, 3, |i, j| sc.tuning.a_m[i][j]);
    let by_hand = ConsensusReference::new(&fig7_1a(), &w, &a_m, 20.0)
        .unwrap()
        .abscissa()
        .unwrap();
    let from_scenario = scenario_reference(&sc, 20.0).unwrap().abscissa().unwrap();
    assert_eq!(by_hand, from_scenario);
    let leader = load_network("net-leader-const", &[]).unwrap();
    let spectrum = scenario_reference(&leader, 125.0)
        .unwrap()
        .spectrum()
        .unwrap();
    assert_eq!(spectrum.len(), 36);
    assert!(spectrum.iter().all(|z| z[0].hypot(z[1]) > 1e-6));
    let sync = load_network("net-sync", &[]).unwrap();
    assert!(scenario_reference(&sync, 20.0).is_err());
}

/// The ω of (6.4) on the Table 6.1 arms at their initial angles: the eigenvalues of each arm's
/// 3 × 3 block of M_a⁻¹ (symmetric positive definite). The smallest are 0.072, 0.074, 0.16 and
/// 0.23 for arms 1–4, the largest 3.4, far from the ideal ω = I.
#[test]
fn table_6_1_inverse_inertia_eigenvalues_at_the_initial_angles() {
    let sc = load_network("net-consensus", &[]).unwrap();
    let w = table_6_1_inverse_inertia(&sc.q0).unwrap();
    let mut smallest = Vec::new();
    let mut largest: f64 = 0.0;
    for i in 0..4 {
        let block = w.view((3 * i, 3 * i), (3, 3)).clone_owned();
        let sym = (&block + block.transpose()) * 0.5;
        assert!(
            (&block - &sym).amax() < 1e-9 * block.amax(),
            "arm {}",
            i + 1
        );
        let eig = sym.symmetric_eigenvalues();
        smallest.push(eig.min());
        largest = largest.max(eig.max());
    }
    for (got, want) in smallest.iter().zip([0.072, 0.074, 0.16, 0.23]) {
        assert!((got - want).abs() < 0.005, "smallest {smallest:?}");
    }
    assert!((largest - 3.4).abs() < 0.05, "largest {largest}");
}
