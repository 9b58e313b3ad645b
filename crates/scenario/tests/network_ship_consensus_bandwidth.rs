//! Why the ship-arm consensus (Fig 7.2) does not settle at the presets' k = 20 rad/s: over the
//! first 5 s the consensus vectors r grow far beyond their initial size, while at the text's
//! "20 (Hz)" = 2π·20 rad/s they never exceed it. Slow (about 20 s in release): run with
//! `cargo test -p lacs-network --release --test ship_consensus_bandwidth -- --ignored`.

use lacs_network::run_network;
use lacs_scenario::load_network;

/// Largest |r_ik| over arms, joints and samples, and the largest at t = 0.
fn r_max(bandwidth: f64) -> (f64, f64, bool) {
    let sc = load_network(
        "net-consensus",
        &[
            format!("controller.bandwidth_rad_s={bandwidth}"),
            "simulation.horizon_s=5.0".into(),
            "simulation.max_steps=2000000".into(),
        ],
    )
    .unwrap();
    let res = run_network(&sc).unwrap();
    let r = &res.run.r;
    let all = r
        .iter()
        .flatten()
        .flatten()
        .fold(0.0f64, |a, v| a.max(v.abs()));
    let initial = r.iter().flatten().fold(0.0f64, |a, c| a.max(c[0].abs()));
    (all, initial, res.completed)
}

#[test]
#[ignore = "about 20 s in release"]
fn fig_7_2_consensus_r_grows_at_20_rad_s_and_stays_bounded_at_20_hz() {
    let (low, r0, _) = r_max(20.0);
    assert!((r0 - 7.0).abs() < 1e-9, "r(0) = {r0}");
    assert!(low > 2.0 * r0, "k = 20 rad/s: max |r| = {low}");
    let (high, r0h, completed) = r_max(2.0 * std::f64::consts::PI * 20.0);
    assert!(completed);
    assert!(high < 1.05 * r0h, "k = 2π·20 rad/s: max |r| = {high}");
}
