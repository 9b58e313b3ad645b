//! The command line itself: completion scripts and man pages derived from the command
//! definition, hints for misspelt presets, one clear message for a scenario of the wrong kind,
//! each error reported once, flags only where they mean something, default output folders, and
//! the estimates figure a run writes.

mod common;

use common::{assert_exit, lacs};
use std::process::Command;

fn stdout(args: &[&str]) -> String {
    let o = lacs(args);
    assert_exit(&o, 0, &args.join(" "));
    String::from_utf8(o.stdout).expect("UTF-8")
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Every shell's script names the binary and knows subcommands and their flags.
#[test]
fn completion_scripts_cover_the_subcommands() {
    for (shell, marker) in [
        ("bash", "complete -F _lacs"),
        ("zsh", "#compdef lacs"),
        ("fish", "complete -c lacs"),
    ] {
        let script = stdout(&["completions", shell]);
        assert!(script.contains(marker), "{shell}: no `{marker}`");
        for word in ["reproduce", "critical", "max-delay", "completions"] {
            assert!(script.contains(word), "{shell}: `{word}` missing");
        }
    }
    assert_exit(&lacs(&["completions", "tcsh-9"]), 2, "unknown shell");
}

/// `lacs man` prints a roff page; `--out` writes one page per command, flags included.
#[test]
fn man_pages_are_generated_for_every_command() {
    let page = stdout(&["man"]);
    assert!(
        page.contains(".TH lacs 1"),
        "{}",
        &page[..page.len().min(300)]
    );
    assert!(page.contains("reproduce") && page.contains("completions"));
    let dir = tempfile::tempdir().unwrap();
    let listed = stdout(&["man", "--out", dir.path().to_str().unwrap()]);
    for name in [
        "lacs.1",
        "lacs-run.1",
        "lacs-delay-critical.1",
        "lacs-analyze-lti-margin.1",
    ] {
        let path = dir.path().join(name);
        assert!(path.is_file(), "{name} not written; listed:\n{listed}");
    }
    let critical = std::fs::read_to_string(dir.path().join("lacs-delay-critical.1")).unwrap();
    assert!(critical.contains("max\\-delay"), "{critical}");
}

/// A misspelt preset gets the nearest name; a name far from every preset gets none.
#[test]
fn misspelt_presets_get_a_did_you_mean() {
    let o = lacs(&["run", "ship-sin"]);
    assert_exit(&o, 2, "misspelt preset");
    assert!(
        stderr(&o).contains("did you mean `ship-sine`?"),
        "{}",
        stderr(&o)
    );
    let o = lacs(&["delay", "critical", "net-concensus"]);
    assert_exit(&o, 2, "misspelt network preset");
    assert!(
        stderr(&o).contains("did you mean `net-consensus`?"),
        "{}",
        stderr(&o)
    );
    let o = lacs(&["run", "/no/such/scenario-file.toml"]);
    assert_exit(&o, 2, "missing file");
    assert!(!stderr(&o).contains("did you mean"), "{}", stderr(&o));
}

/// A network preset where a single-robot scenario is needed: exit 2 and what to use instead,
/// not a complaint about its `[graph]` table.
#[test]
fn network_scenarios_get_a_clear_message_where_they_do_not_fit() {
    let o = lacs(&["delay", "critical", "net-sync"]);
    assert_exit(&o, 2, "delay critical net-sync");
    let e = stderr(&o);
    assert!(e.contains("network conditions net-sync"), "{e}");
    assert!(!e.contains("unknown field"), "{e}");
    let o = lacs(&["analyze", "lti-margin", "net-consensus"]);
    assert_exit(&o, 2, "lti-margin net-consensus");
    let e = stderr(&o);
    assert!(e.contains("is a network scenario"), "{e}");
    assert!(!e.contains("unknown field"), "{e}");
}

/// `model inspect` of a network preset inspects its arms' plant, as `model inspect ship-4arms`.
#[test]
fn model_inspect_takes_a_network_preset() {
    let q = "--q=0.1,0.2,0.3,0.1,0.2,0.3,0.1,0.2,0.3,0.1,0.2,0.3,0,0,0";
    let by_preset = lacs(&["model", "inspect", "net-sync", q, "--json"]);
    let by_model = lacs(&["model", "inspect", "ship-4arms", q, "--json"]);
    assert_exit(&by_model, 0, "model inspect ship-4arms");
    assert_exit(&by_preset, 0, "model inspect net-sync");
    assert_eq!(by_preset.stdout, by_model.stdout);
}

/// `graph info` of a network preset describes that preset's graph, as the graph's own name does.
#[test]
fn graph_info_takes_a_network_preset() {
    for (preset, graph) in [("net-sync", "fig6-3a"), ("net-consensus", "fig7-1a")] {
        let by_preset = common::json(&lacs(&["graph", "info", preset, "--json"]));
        let by_graph = common::json(&lacs(&["graph", "info", graph, "--json"]));
        assert_eq!(by_preset["laplacian"], by_graph["laplacian"], "{preset}");
        assert_eq!(by_preset["nodes"], by_graph["nodes"], "{preset}");
    }
    let o = lacs(&["graph", "info", "net-synk"]);
    assert_exit(&o, 2, "misspelt network preset");
    assert!(
        stderr(&o).contains("did you mean `net-sync`?"),
        "{}",
        stderr(&o)
    );
}

/// A single-robot preset where a network is needed gets the converse message.
#[test]
fn robot_scenarios_get_a_clear_message_where_a_network_is_needed() {
    let o = lacs(&["network", "conditions", "ship-sine"]);
    assert_exit(&o, 2, "network conditions ship-sine");
    let e = stderr(&o);
    assert!(e.contains("is a single-robot scenario"), "{e}");
    assert!(!e.contains("invalid type"), "{e}");
}

/// An error whose cause repeats its own text prints that text once.
#[test]
fn an_error_chain_prints_each_cause_once() {
    let o = lacs(&["analyze", "spectrum", "/no/such/system.toml"]);
    assert_exit(&o, 2, "missing system file");
    let e = stderr(&o);
    assert_eq!(e.matches("No such file").count(), 1, "{e}");
}

/// A located scenario error is reported once: one `error:` line, the excerpt below it.
#[test]
fn a_scenario_error_is_printed_once() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    let shown = stdout(&["scenario", "show", "ch4-3d"]);
    let line = 1 + shown
        .lines()
        .position(|l| l.starts_with("gamma = "))
        .unwrap();
    std::fs::write(&path, shown.replacen("gamma = 1e5", "gamma = -1.0", 1)).unwrap();
    let o = lacs(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        dir.path().join("o").to_str().unwrap(),
    ]);
    assert_exit(&o, 2, "bad gamma");
    let e = stderr(&o);
    assert_eq!(e.matches("error:").count(), 1, "{e}");
    assert!(
        e.contains(&format!("bad.toml:{line}:")),
        "no file:line: {e}"
    );
    assert!(e.contains("controller.gamma"), "no key: {e}");
}

/// Each help lists a flag once, and `lti-margin` only flags that change its linear loop.
#[test]
fn help_lists_each_flag_once_and_only_meaningful_ones() {
    let critical = stdout(&["delay", "critical", "--help"]);
    assert_eq!(critical.matches("--horizon").count(), 1, "{critical}");
    // the search varies the input delay itself
    assert!(!critical.contains("--input-delay"), "{critical}");
    for command in [
        &["run"][..],
        &["delay", "critical"],
        &["sweep"],
        &["analyze", "lti-margin"],
        &["analyze", "spectrum"],
        &["analyze", "hopf"],
        &["analyze", "pade-bound"],
        &["network", "conditions"],
        &["graph", "info"],
        &["model", "inspect"],
        &["reproduce"],
    ] {
        let help = stdout(&[command, &["--help"]].concat());
        // the flags the help defines: the first `--name` of each option line
        let mut flags: Vec<&str> = help
            .lines()
            .filter_map(|l| {
                let l = l.trim_start();
                let l = l
                    .strip_prefix('-')
                    .filter(|r| !r.starts_with('-'))
                    .map_or(l, |r| r.split_once(", ").map_or(l, |(_, rest)| rest));
                l.starts_with("--")
                    .then(|| l.split([' ', '=', '<']).next().unwrap_or(l))
            })
            .collect();
        assert!(flags.len() >= 2, "{command:?}: no flags found in\n{help}");
        let n = flags.len();
        flags.sort_unstable();
        flags.dedup();
        assert_eq!(flags.len(), n, "{command:?} lists a flag twice:\n{help}");
    }
    let margin = stdout(&["analyze", "lti-margin", "--help"]);
    for meaningless in ["--horizon", "--seed", "--gamma", "--input-delay"] {
        assert!(!margin.contains(meaningless), "{meaningless} in:\n{margin}");
    }
    assert!(margin.contains("--bandwidth") && margin.contains("--set"));
}

/// The phase margin is printed in radians and degrees, and the JSON carries both, equal.
#[test]
fn phase_margin_in_degrees_too() {
    let text = stdout(&["analyze", "lti-margin", "fixed-arm"]);
    let line = text.lines().find(|l| l.contains("φ_m")).expect("φ_m line");
    assert!(line.contains("rad") && line.contains('°'), "{line}");
    let o = lacs(&["analyze", "lti-margin", "fixed-arm", "--json"]);
    let v = common::json(&o);
    let (rad, deg) = (
        v["phi_m_rad"].as_f64().unwrap(),
        v["phi_m_deg"].as_f64().unwrap(),
    );
    assert!((rad.to_degrees() - deg).abs() < 1e-9, "{rad} rad, {deg}°");
}

/// `lacs run my.toml` writes to out/my, whatever name the file gives its scenario; a preset to
/// out/<preset>.
#[test]
fn default_output_folder_follows_the_file_name() {
    let dir = tempfile::tempdir().unwrap();
    let shown = stdout(&["scenario", "show", "ch4-3d"]);
    std::fs::write(dir.path().join("my.toml"), shown).unwrap();
    let run = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_lacs"))
            .args(args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert_exit(&o, 0, &args.join(" "));
    };
    run(&["run", "my.toml", "--horizon", "0.5"]);
    assert!(dir.path().join("out/my/trajectory.csv").is_file());
    assert!(!dir.path().join("out/ch4-3d").exists());
    run(&["run", "ch4-unbounded", "--horizon", "0.5"]);
    assert!(
        dir.path()
            .join("out/ch4-unbounded/trajectory.csv")
            .is_file()
    );
}

/// The svg's `<text>` contents.
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|tag| {
            let body = tag.split_once('>')?.1;
            Some(body.split("</text>").next()?.trim().to_string())
        })
        .collect()
}

/// `estimates.svg` has one panel per estimate and channel, each axis with its unit, so that no
/// estimate chattering across its projection ball covers another.
#[test]
fn estimates_get_one_panel_per_channel_with_units() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = lacs(&[
        "run",
        "ship-sine",
        "--horizon",
        "0.5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_exit(&o, 0, "run ship-sine");
    let texts = svg_texts(&std::fs::read_to_string(out.join("estimates.svg")).unwrap());
    for i in 1..=3 {
        for (title, axis) in [
            (
                format!("Adaptive estimate θ̂{i} (gain on ‖r_t‖∞)"),
                format!("θ̂{i} (N m/(rad/s))"),
            ),
            (format!("Adaptive estimate σ̂{i}"), format!("σ̂{i} (N m)")),
        ] {
            assert!(texts.contains(&title), "no panel `{title}` in {texts:?}");
            assert!(texts.contains(&axis), "no axis `{axis}` in {texts:?}");
        }
    }
    // a baseline has neither estimates nor a predictor: no empty figures for them
    let pd = dir.path().join("pd");
    let o = lacs(&[
        "run",
        "ship-sine",
        "--horizon",
        "0.5",
        "--set",
        "controller.kind=pd",
        "--set",
        "controller.pd.kp=100",
        "--set",
        "controller.pd.kd=20",
        "--out",
        pd.to_str().unwrap(),
    ]);
    assert_exit(&o, 0, "run ship-sine with the PD baseline");
    assert!(pd.join("outputs.svg").is_file() && pd.join("controls.svg").is_file());
    assert!(!pd.join("estimates.svg").exists());
    assert!(!pd.join("prediction_error.svg").exists());
}
