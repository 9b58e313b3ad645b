//! End-to-end checks of `lacs analyze lti-margin` (Sec 3.2, Fig 3.5).
mod common;
use common::{assert_exit, json, lacs};

#[test]
fn fig_3_5_margins_in_json_and_plots_on_disk() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("lti");
    let o = lacs(&[
        "analyze",
        "lti-margin",
        "fixed-arm",
        "--input-form",
        "computed-torque",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_exit(&o, 0, "");
    let v = json(&o);
    let (w, b, phi, tau) = (
        v["omega_gc_rad_s"].as_f64().unwrap(),
        v["beta_sigma_db"].as_f64().unwrap(),
        v["phi_m_rad"].as_f64().unwrap(),
        v["tau_m_s"].as_f64().unwrap(),
    );
    // (3.17)–(3.18) hold between the printed numbers
    let beta = 10f64.powf(b / 20.0);
    assert!((phi - 2.0 * (beta / 2.0).asin()).abs() < 1e-9);
    assert!((tau - phi / w).abs() < 1e-12);
    assert!(v["nominally_stable"].as_bool().unwrap());
    assert!(tau < v["lti_delay_margin_s"].as_f64().unwrap());
    for f in [
        "fig3_5_loop_gain.svg",
        "fig3_5_return_difference.svg",
        "sigma.csv",
        "margin.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
}

#[test]
fn torque_input_loop_unstable_without_delay_exits_1() {
    let o = lacs(&[
        "analyze",
        "lti-margin",
        "fixed-arm",
        "--input-form",
        "torque",
        "--json",
    ]);
    assert_exit(&o, 1, "");
    let v = json(&o);
    assert!(!v["nominally_stable"].as_bool().unwrap());
    assert_eq!(v["lti_delay_margin_s"].as_f64(), Some(0.0));
}

#[test]
fn plants_outside_sec_3_2_are_bad_input() {
    for sc in ["ship-step", "ch4-3d", "no-such-preset"] {
        let o = lacs(&["analyze", "lti-margin", sc, "--json"]);
        assert_eq!(o.status.code(), Some(2), "{sc}");
        assert!(o.stdout.is_empty());
    }
}

#[test]
fn default_input_form_follows_the_scenario() {
    // the fixed-arm preset uses the (3.3) decomposition, so the default linearisation does too
    let o = lacs(&["analyze", "lti-margin", "fixed-arm", "--json"]);
    assert_exit(&o, 0, "");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["input_form"], "computed-torque");
    let tau = v["tau_m_s"].as_f64().unwrap();
    assert!(tau > 0.0 && tau < v["lti_delay_margin_s"].as_f64().unwrap());
}
