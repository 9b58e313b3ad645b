//! End-to-end checks of `lacs analyze ch2-bounds`: the JSON interface, the bound of Lemma 2.3
//! holding along a run, the Γ study's slopes, and exit code 2 where the bounds do not apply.
mod common;
use common::{assert_exit, json, lacs};

/// The fixed arm without delay: the measured ‖r̃‖∞ lies under (2.40) with the premise on σ
/// met; b_1 follows from m_h and b_F by (2.64); the study fits a slope from two Γ.
#[test]
fn fixed_arm_json_has_the_bounds_and_the_study() {
    let o = lacs(&[
        "analyze",
        "ch2-bounds",
        "fixed-arm",
        "--input-delay",
        "0",
        "--horizon",
        "1",
        "--set",
        "simulation.dt_out_s=0.001",
        "--configurations",
        "100",
        "--jacobian-samples",
        "20",
        "--gamma-study",
        "1e5,1e7",
        "--json",
    ]);
    assert_exit(&o, 0, "fixed-arm");
    let v = json(&o);
    let p = &v["bounds"]["prediction"];
    assert!(p["premise_holds"].as_bool().unwrap());
    assert!(p["measured"].as_f64().unwrap() <= p["bound"].as_f64().unwrap());
    let f = &v["bounds"]["filter"];
    let (m_h, b_f, b_1) = (
        f["m_h"].as_f64().unwrap(),
        f["b_f"].as_f64().unwrap(),
        f["b_1"].as_f64().unwrap(),
    );
    assert!((b_1 - 2.0 / 20.0 * ((m_h + 1.0) * b_f + 1.0)).abs() < 1e-9 * b_1);
    let s = &v["bounds"]["stability"];
    assert_eq!(
        s["holds"].as_bool().unwrap(),
        b_1 < s["best_rhs"].as_f64().unwrap()
    );
    assert_eq!(v["gamma_study"].as_array().unwrap().len(), 2);
    assert!(v["measured_slope"].as_f64().unwrap() < 0.0);
}

/// The rover's speed is a rate channel: (2.49) does not describe it, so no bounds (exit 2).
#[test]
fn rover_is_refused_with_the_reason() {
    let o = lacs(&["analyze", "ch2-bounds", "rover", "--horizon", "0.1"]);
    assert_exit(&o, 2, "rover");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("rate channel"), "{err}");
}
