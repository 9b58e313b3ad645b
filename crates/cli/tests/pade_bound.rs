//! End-to-end checks of `lacs analyze pade-bound` (Sec 4.5): the JSON interface, the paper's
//! critical bandwidth, ε_l < ε_us, and exit code 2 on bad input.
mod common;
use common::{assert_exit, json, lacs};

/// Sec 4.5.1: `critical_k` near the paper's ≈ 2.25 and `eps_l` rows `{k, eps_l, eps_us}` with
/// 0 < ε_l < ε_us = π/(2 · 1.2 k) (4.59).
#[test]
fn unbounded_json_has_critical_k_and_eps_l_rows() {
    let o = lacs(&[
        "analyze",
        "pade-bound",
        "ch4-unbounded",
        "--k",
        "5,40",
        "--json",
    ]);
    assert_exit(&o, 0, "");
    let v = json(&o);
    let ck = v["critical_k"].as_f64().unwrap();
    assert!((ck - 2.25).abs() < 0.1, "critical k {ck}");
    let rows = v["eps_l"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for r in rows {
        let (k, el, eus) = (
            r["k"].as_f64().unwrap(),
            r["eps_l"].as_f64().unwrap(),
            r["eps_us"].as_f64().unwrap(),
        );
        assert!((eus - std::f64::consts::PI / (2.4 * k)).abs() < 1e-12);
        assert!(0.0 < el && el < eus, "k = {k}: {el} vs {eus}");
    }
}

/// Sec 4.5.2: without --rho the finite example picks ρ maximising h_l − h(0, ρ) per k.
#[test]
fn finite_example_chooses_rho_by_the_gap_heuristic() {
    let o = lacs(&[
        "analyze",
        "pade-bound",
        "ch4-finite",
        "--k",
        "20",
        "--order",
        "2",
        "--json",
    ]);
    assert_exit(&o, 0, "");
    let v = json(&o);
    assert_eq!(v["rho_ref"], "max-gap");
    let rho = v["eps_l"][0]["rho"].as_f64().unwrap();
    // h_l > 0 needs ρ > ρ_ic b_ic; the maximiser is finite because d_η grows with δ
    assert!(
        rho > 2.0 * v["rho_ic"]["upper"].as_f64().unwrap() && rho < 1e5,
        "{rho}"
    );
}

/// Both readings of ρ_ic b_ic: `best_rho` holds the maximiser under the L1 norm (4.50) (`l1`,
/// the row's `rho`) and under the free-response peak (`peak`, below it), with ε_l of each.
#[test]
fn finite_example_reports_best_rho_under_both_readings() {
    let o = lacs(&["analyze", "pade-bound", "ch4-finite", "--k", "20", "--json"]);
    assert_exit(&o, 0, "");
    let v = json(&o);
    let row = &v["eps_l"][0];
    let (l1, peak) = (
        v["best_rho"]["l1"].as_f64().unwrap(),
        v["best_rho"]["peak"].as_f64().unwrap(),
    );
    assert_eq!(v["best_rho"]["k"], 20.0);
    assert_eq!(row["best_rho"]["l1"], v["best_rho"]["l1"]);
    assert_eq!(row["rho"].as_f64().unwrap(), l1);
    assert_eq!(row["rho_peak"].as_f64().unwrap(), peak);
    assert!(peak < l1, "{peak} vs {l1}");
    let fr = v["free_response_peak"]["upper"].as_f64().unwrap();
    assert!(fr <= 2.0 * v["rho_ic"]["lower"].as_f64().unwrap());
    assert!(row["eps_l_peak"].as_f64().unwrap() >= row["eps_l"].as_f64().unwrap());
}

#[test]
fn bad_input_exits_2() {
    for args in [
        vec!["analyze", "pade-bound", "no-such-example"],
        vec!["analyze", "pade-bound", "ch4-unbounded", "--k", "-3"],
        vec!["analyze", "pade-bound", "ch4-unbounded", "--order", "0"],
        vec!["analyze", "pade-bound", "ch4-unbounded", "--rho", "0"],
    ] {
        let o = lacs(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(o.stdout.is_empty());
    }
}
