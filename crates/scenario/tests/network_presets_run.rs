//! Runs the four SPEC 3 presets on the multibody ship arms (slow in debug builds: run with
//! `cargo test -p lacs-network --release --test presets_run -- --ignored --nocapture`).

use lacs_network::run_network;
use lacs_scenario::load_network;

#[test]
#[ignore = "up to 10 s per preset in release (the k = 20 rad/s consensus runs grow until |q| > 10 rad)"]
fn presets_run_and_report() {
    for name in [
        "net-sync",
        "net-consensus",
        "net-leader-const",
        "net-leader-sine",
    ] {
        let sc = load_network(name, &[]).unwrap();
        let res = run_network(&sc).unwrap();
        println!("{}", serde_json::to_string(&res).unwrap());
    }
}
