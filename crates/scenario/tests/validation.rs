//! Validation of scenario files: every error names the source, line, column and key.

use lacs_scenario::{ScenarioError, load, parse, presets::PRESETS};

const BASE: &str = r#"
name = "t"
[plant]
model = "ch4-3d"
[controller]
gamma = 1e5
a_m = -2.0
bandwidth_rad_s = 10.0
[delay]
input_s = 0.04
[reference]
values = [1.0, 1.0, 1.0]
"#;

fn err(text: &str) -> ScenarioError {
    parse("test.toml", text).expect_err("scenario should be rejected")
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn every_preset_parses_and_builds() {
    for p in PRESETS {
        let sc = parse(p.name, p.toml).unwrap_or_else(|e| panic!("{e}"));
        sc.build_loop()
            .unwrap_or_else(|e| panic!("{}: {e}", p.name));
        assert!(!sc.description.is_empty());
    }
}

#[test]
fn base_text_is_valid() {
    let sc = parse("test.toml", BASE).unwrap();
    assert_eq!(sc.input_delay_s, 0.04);
    assert_eq!(sc.controller.a_sp()[(0, 0)], -0.1 * 1e5f64.sqrt());
}

#[test]
fn syntax_error_has_line_and_column() {
    let text = BASE.replace("gamma = 1e5", "gamma = = 1e5");
    let e = err(&text);
    assert_eq!(e.line, line_of(&text, "gamma = ="));
    assert!(e.column > 0);
    assert_eq!(e.source_name, "test.toml");
    let at = format!("test.toml:{}:{}", e.line, e.column);
    assert!(e.to_string().contains(&at), "{e}");
}

#[test]
fn unknown_key_is_rejected_with_its_name_and_line() {
    let text = BASE.replace(
        "bandwidth_rad_s = 10.0",
        "bandwidth_rad_s = 10.0\ngama = 3.0",
    );
    let e = err(&text);
    assert_eq!(e.key, "controller.gama");
    assert_eq!(e.line, line_of(&text, "gama"));
    assert!(e.message.contains("unknown field"), "{}", e.message);
}

#[test]
fn wrong_dimension_names_the_key() {
    let text = BASE.replace("values = [1.0, 1.0, 1.0]", "values = [1.0, 1.0]");
    let e = err(&text);
    assert_eq!(e.key, "reference.values");
    assert_eq!(e.line, line_of(&text, "values = [1.0, 1.0]"));
    assert!(e.message.contains("3 entries"), "{}", e.message);
    let text = BASE.replace("a_m = -2.0", "a_m = [[-2.0, 0.0], [0.0, -2.0]]");
    assert_eq!(err(&text).key, "controller.a_m");
}

#[test]
fn non_hurwitz_a_m_and_a_sp_are_rejected() {
    let text = BASE.replace("a_m = -2.0", "a_m = [-2.0, 0.5, -1.0]");
    let e = err(&text);
    assert_eq!(e.key, "controller.a_m");
    assert!(e.message.contains("Hurwitz"));
    let text = BASE.replace(
        "a_m = -2.0",
        "a_m = -2.0\na_sp = [[-1.0, 5.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, -1.0]]",
    );
    assert_eq!(err(&text).key, "controller.a_sp");
}

#[test]
fn negative_delay_gamma_and_bounds_are_rejected() {
    for (from, to, key) in [
        ("input_s = 0.04", "input_s = -0.01", "delay.input_s"),
        ("gamma = 1e5", "gamma = 0.0", "controller.gamma"),
        ("gamma = 1e5", "gamma = nan", "controller.gamma"),
        (
            "bandwidth_rad_s = 10.0",
            "bandwidth_rad_s = 10.0\ntheta_b = -1.0",
            "controller.theta_b",
        ),
        (
            "bandwidth_rad_s = 10.0",
            "bandwidth_rad_s = 10.0\neps = 200.0",
            "controller.eps",
        ),
    ] {
        let text = BASE.replace(from, to);
        let e = err(&text);
        assert_eq!(e.key, key, "{to}: {e}");
        assert!(e.line > 0, "{to}: {e}");
    }
}

#[test]
fn horizon_must_be_positive() {
    let text = format!("{BASE}\n[simulation]\nhorizon_s = 0.0\n");
    let e = err(&text);
    assert_eq!(e.key, "simulation.horizon_s");
    assert_eq!(e.line, line_of(&text, "horizon_s = 0.0"));
}

#[test]
fn unknown_model_lists_the_known_ones() {
    let e = err(&BASE.replace("model = \"ch4-3d\"", "model = \"ch9\""));
    assert_eq!(e.key, "plant.model");
    assert!(e.message.contains("ch4-unbounded"));
}

#[test]
fn improper_filter_is_rejected() {
    let text = BASE.replace(
        "bandwidth_rad_s = 10.0",
        "filter = { num = [1.0, 0.0], den = [1.0, 1.0] }",
    );
    assert_eq!(err(&text).key, "controller.filter");
}

#[test]
fn signal_channels_are_checked() {
    let text = BASE.replace(
        "values = [1.0, 1.0, 1.0]",
        "channels = [{ kind = \"sine\", amplitude = 1.0, freq_rad_s = 0.4 }, { kind = \"cosine\", amplitude = 1.0, freq_rad_s = 0.4 }, { kind = \"sine\", amplitude = 1.0 }]",
    );
    let e = err(&text);
    assert_eq!(e.key, "reference.channels[2].freq_rad_s");
    let text = BASE.replace("values = [1.0, 1.0, 1.0]", "channels = [{ kind = \"square\" }, { kind = \"constant\", value = 1.0 }, { kind = \"constant\", value = 1.0 }]");
    assert_eq!(err(&text).key, "reference.channels[0].kind");
}

#[test]
fn overrides_apply_and_bad_overrides_are_located() {
    let sc = load(
        "ch4-3d",
        &["controller.gamma=1e6".into(), "delay.input_s=0.05".into()],
    )
    .unwrap();
    assert_eq!(sc.controller.gamma, 1e6);
    assert_eq!(sc.input_delay_s, 0.05);
    let e = load("ch4-3d", &["delay.input_s=-1".into()]).unwrap_err();
    assert_eq!(e.key, "delay.input_s");
    assert!(e.source_name.contains("--set"));
    let e = load("ch4-3d", &["controller.gammma=3".into()]).unwrap_err();
    assert_eq!(e.key, "controller.gammma");
    assert!(load("ch4-3d", &["no-equals-sign".into()]).is_err());
}

#[test]
fn unknown_preset_or_missing_file() {
    let e = load("no-such-thing", &[]).unwrap_err();
    assert!(e.message.contains("ch4-3d"), "{}", e.message);
}
