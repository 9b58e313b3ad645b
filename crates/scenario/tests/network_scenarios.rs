//! Network scenario validation (errors with line and key) and the four presets of SPEC 3.

use lacs_network::network_conditions;
use lacs_scenario::parse_network;
use lacs_scenario::{load_network, network::load_graph, presets::NETWORK_PRESETS};

const BASE: &str = r#"mode = "sync"
[graph]
edges = [[1, 2], [2, 3], [3, 4], [4, 1]]
[delay]
communication_s = 1.0
[plant]
model = "test-arms"
[reference]
values = [1.0, 1.2, 1.5]
"#;

#[test]
fn every_preset_loads_and_reports_conditions() {
    for p in NETWORK_PRESETS {
        let sc = load_network(p.name, &[]).unwrap_or_else(|e| panic!("{e}"));
        let c = network_conditions(&sc).unwrap();
        assert!(c.razumikhin_ideal.threshold > 0.0);
    }
}

/// A chain is not strongly connected: sync refuses it, naming line 3 and `graph.edges`.
#[test]
fn sync_on_a_graph_that_is_not_strongly_connected_is_refused_with_line_and_key() {
    let text = BASE.replace(
        "[[1, 2], [2, 3], [3, 4], [4, 1]]",
        "[[1, 2], [2, 3], [3, 4]]",
    );
    let e = parse_network("bad.toml", &text).unwrap_err();
    assert_eq!((e.line, e.key.as_str()), (3, "graph.edges"), "{e}");
    assert!(e.message.contains("strongly connected"), "{e}");
}

/// Leader 5 in a 4-node graph: refused at `leader.index` on its line.
#[test]
fn leader_index_out_of_range_is_refused_with_line_and_key() {
    let text = BASE.replace("mode = \"sync\"", "mode = \"leader\"") + "[leader]\nindex = 5\n";
    let e = parse_network("bad.toml", &text).unwrap_err();
    assert_eq!((e.line, e.key.as_str()), (11, "leader.index"), "{e}");
    assert!(e.message.contains("out of range"), "{e}");
}

/// Negative delays, common or per edge, are refused with line and key.
#[test]
fn negative_delays_are_refused_with_line_and_key() {
    let e = parse_network(
        "bad.toml",
        &BASE.replace("communication_s = 1.0", "communication_s = -0.5"),
    )
    .unwrap_err();
    assert_eq!(
        (e.line, e.key.as_str()),
        (5, "delay.communication_s"),
        "{e}"
    );
    let text = BASE.replace("[4, 1]]", "{ from = 4, to = 1, delay_s = -1.0 }]");
    let e = parse_network("bad.toml", &text).unwrap_err();
    assert_eq!(
        (e.line, e.key.as_str()),
        (3, "graph.edges[3].delay_s"),
        "{e}"
    );
    let text = BASE.replace(
        "communication_s = 1.0",
        "communication_s = 1.0\namplitude_s = 1.5\nfreq_rad_s = 1.0",
    );
    let e = parse_network("bad.toml", &text).unwrap_err();
    assert_eq!((e.line, e.key.as_str()), (6, "delay.amplitude_s"), "{e}");
}

/// `delay.pre_history` is `initial` (the default) or `zero`; anything else names the line and
/// key, and a single-robot file refuses the key.
#[test]
fn pre_history_is_initial_or_zero() {
    use lacs_network::links::PreHistory;
    let sc = parse_network("ok.toml", BASE).unwrap();
    assert_eq!(sc.pre_history, PreHistory::Initial);
    let zero = BASE.replace(
        "communication_s = 1.0",
        "communication_s = 1.0\npre_history = \"zero\"",
    );
    assert_eq!(
        parse_network("ok.toml", &zero).unwrap().pre_history,
        PreHistory::Zero
    );
    let e = parse_network("bad.toml", &zero.replace("\"zero\"", "\"none\"")).unwrap_err();
    assert_eq!((e.line, e.key.as_str()), (6, "delay.pre_history"), "{e}");
    assert!(e.message.contains("`initial` or `zero`"), "{e}");
    let e = lacs_scenario::load("ch4-3d", &["delay.pre_history=zero".to_string()]).unwrap_err();
    assert!(e.to_string().contains("delay.pre_history"), "{e}");
}

/// Unknown keys are refused (deny_unknown_fields), naming the key.
#[test]
fn unknown_keys_are_refused() {
    let e = parse_network(
        "bad.toml",
        &BASE.replace("communication_s = 1.0", "t = 1.0"),
    )
    .unwrap_err();
    assert_eq!(e.key, "delay.t", "{e}");
    assert_eq!(e.line, 5, "{e}");
}

/// `graph info` on the preset and on a user file.
#[test]
fn graph_info_on_presets_and_files() {
    let info = load_graph("fig7-1a").unwrap().info().unwrap();
    assert!(info.strongly_connected && !info.balanced);
    let dir = std::env::temp_dir().join(format!("lacs-network-graph-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("g.toml");
    std::fs::write(
        &path,
        "edges = [[1, 2], [2, 1], { from = 2, to = 3, delay_s = 0.3 }]\n",
    )
    .unwrap();
    let info = load_graph(path.to_str().unwrap()).unwrap().info().unwrap();
    assert_eq!(info.nodes, 3);
    assert!(!info.strongly_connected && info.has_spanning_tree);
    assert_eq!(info.roots, vec![1, 2]);
    std::fs::write(&path, "edges = [[1, 2], [2, 1]]\nnodes = 1\n").unwrap();
    let e = load_graph(path.to_str().unwrap()).unwrap_err();
    assert!(e.to_string().contains(":2:"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `simulation.solver`: `auto` by default, the four adaptive schemes by name, anything else
/// refused with its line and key.
#[test]
fn solver_defaults_to_auto_and_accepts_the_four_names() {
    use lacs_dde::Method;
    let sc = parse_network("ok.toml", BASE).unwrap();
    assert_eq!(sc.simulation.method, Method::Auto);
    for (name, method) in [
        ("auto", Method::Auto),
        ("dormand-prince", Method::DormandPrince45),
        ("rosenbrock-w", Method::RosenbrockW),
        ("rodas4", Method::Rodas4),
    ] {
        let text = format!("{BASE}[simulation]\nsolver = \"{name}\"\n");
        let sc = parse_network("ok.toml", &text).unwrap();
        assert_eq!(sc.simulation.method, method, "{name}");
    }
    let text = format!("{BASE}[simulation]\nsolver = \"rk45\"\n");
    let e = parse_network("bad.toml", &text).unwrap_err();
    assert_eq!((e.line, e.key.as_str()), (11, "simulation.solver"), "{e}");
    assert!(e.message.contains("rosenbrock-w"), "{e}");
}

/// The sections both kinds share go through one validator: a bad value gets the same message
/// in a network file as in a single-robot file, and a key of the other kind is refused naming
/// its line and key.
#[test]
fn shared_sections_have_one_validator_and_refuse_the_other_kinds_keys() {
    let robot = lacs_scenario::source_text("ch4-3d").unwrap().1;
    let robot_err = |from: &str, to: &str| {
        assert!(robot.contains(from), "{from}");
        lacs_scenario::parse("r.toml", &robot.replacen(from, to, 1)).unwrap_err()
    };
    let net_err = |extra: &str| parse_network("n.toml", &format!("{BASE}{extra}")).unwrap_err();
    let n = net_err("[controller]\ngamma = -1.0\n");
    let r = robot_err("gamma = 1e5", "gamma = -1.0");
    assert_eq!(
        (n.key.as_str(), n.message.as_str()),
        ("controller.gamma", r.message.as_str())
    );
    let n = net_err("[simulation]\ndt_out_s = 0.0\n");
    let r = robot_err("dt_out_s = 0.005", "dt_out_s = 0.0");
    assert_eq!(
        (n.key.as_str(), n.message.as_str()),
        ("simulation.dt_out_s", r.message.as_str())
    );
    for (extra, key, line) in [
        ("[controller]\nkind = \"pd\"\n", "controller.kind", 11),
        (
            "[controller]\nfilter = { num = [1.0], den = [1.0, 1.0] }\n",
            "controller.filter",
            11,
        ),
        (
            "[simulation]\nfixed_step_s = 0.001\n",
            "simulation.fixed_step_s",
            11,
        ),
        ("[simulation]\nh_max_s = 0.01\n", "simulation.h_max_s", 11),
    ] {
        let e = net_err(extra);
        assert_eq!((e.key.as_str(), e.line), (key, line), "{e}");
        assert!(e.message.contains("does not apply to network files"), "{e}");
    }
    let e = parse_network(
        "n.toml",
        &BASE.replace(
            "communication_s = 1.0",
            "communication_s = 1.0\ninput_s = 0.1",
        ),
    )
    .unwrap_err();
    assert_eq!((e.key.as_str(), e.line), ("delay.input_s", 6), "{e}");
    let e = robot_err("input_s = 0.04", "communication_s = 0.04");
    assert_eq!(e.key, "delay.communication_s", "{e}");
    assert!(
        e.message.contains("does not apply to single-robot files"),
        "{e}"
    );
}
