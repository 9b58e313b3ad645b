//! How `lacs run` recognises a network scenario, and the `simulation.max_steps` cap.

use lacs_network::run_network;
use lacs_scenario::parse_network;
use lacs_scenario::{Kind, kind_of};

fn is_network(preset_or_path: &str) -> bool {
    kind_of(preset_or_path) == Kind::Network
}

const BASE: &str = r#"mode = "sync"
[graph]
edges = [[1, 2], [2, 3], [3, 4], [4, 1]]
[delay]
communication_s = 1.0
[plant]
model = "test-arms"
[reference]
values = [1.0, 1.2, 1.5]
[simulation]
horizon_s = 2.0
"#;

fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("lacs-network-run-options-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Network presets and files with a `[graph]` table are network scenarios; single-robot
/// presets, single-robot files, non-TOML text and missing files are not.
#[test]
fn network_sources_are_recognised_by_preset_name_or_graph_table() {
    for p in [
        "net-sync",
        "net-consensus",
        "net-leader-const",
        "net-leader-sine",
    ] {
        assert!(is_network(p), "{p}");
    }
    assert!(!is_network("ship-step"));
    assert!(!is_network("/no/such/file.toml"));
    let net = temp_file("net.toml", BASE);
    assert!(is_network(net.to_str().unwrap()));
    // A `[graph]` table without `mode` is still routed to the network loader, which then
    // reports the missing key.
    let no_mode = temp_file("no_mode.toml", &BASE.replace("mode = \"sync\"\n", ""));
    assert!(is_network(no_mode.to_str().unwrap()));
    let single = temp_file(
        "single.toml",
        "[plant]\nmodel = \"ship-arm\"\n[controller]\ngamma = 1e5\n",
    );
    assert!(!is_network(single.to_str().unwrap()));
    let broken = temp_file("broken.toml", "[graph\nedges = ");
    assert!(!is_network(broken.to_str().unwrap()));
}

/// `simulation.max_steps` caps the attempted steps: a cap of 50 stops a 2 s run early with
/// `MaxStepsReached`, and a cap below 1 is refused at its line and key.
#[test]
fn max_steps_caps_the_run_and_is_validated() {
    let sc = parse_network("cap.toml", &format!("{BASE}max_steps = 50\n")).unwrap();
    assert_eq!(sc.simulation.max_steps, 50);
    let res = run_network(&sc).unwrap();
    assert!(!res.completed);
    assert_eq!(res.run.outcome.status(), "step-budget-exhausted");
    assert!(res.outcome.contains("step budget"), "{}", res.outcome);
    assert!(res.accepted_steps + res.rejected_steps <= 50);
    let full = parse_network("full.toml", BASE).unwrap();
    assert_eq!(full.simulation.max_steps, 400_000);
    assert!(run_network(&full).unwrap().completed);
    let e = parse_network("bad.toml", &format!("{BASE}max_steps = 0\n")).unwrap_err();
    assert_eq!(
        (e.line, e.key.as_str()),
        (12, "simulation.max_steps"),
        "{e}"
    );
}
