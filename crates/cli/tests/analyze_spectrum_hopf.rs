//! End-to-end checks of `lacs analyze spectrum` and `lacs analyze hopf`: the JSON shapes other
//! tools rely on, the Sec 3.3 numbers (rightmost pair at (800, 0.4, 10), folds of the ω = 10
//! curve near Γ ≈ 687 and 879, cuts of Γ = 800), system files, and exit code 2 on bad input.
mod common;
use common::{assert_exit, lacs};

fn json(out: &std::process::Output) -> serde_json::Value {
    assert_exit(out, 0, "");
    common::json(out)
}

#[test]
fn spectrum_json_at_gamma_800_tau_0_4_omega_10_gives_2_589_pm_4_267i_sorted() {
    let v = json(&lacs(&[
        "analyze",
        "spectrum",
        "scalar-l1",
        "--gamma",
        "800",
        "--tau",
        "0.4",
        "--omega",
        "10",
        "--json",
    ]));
    let roots = v["roots"].as_array().unwrap();
    assert!(roots.len() >= 4);
    let re: Vec<f64> = roots.iter().map(|r| r["re"].as_f64().unwrap()).collect();
    assert!(re.windows(2).all(|w| w[0] >= w[1]), "{re:?}");
    assert!((re[0] - 2.5885).abs() < 1e-3);
    assert!((roots[0]["im"].as_f64().unwrap().abs() - 4.2666).abs() < 1e-3);
    assert!(roots[0]["residual"].as_f64().unwrap() < 1e-8);
}

/// `roots.csv` names its columns with their units and holds the roots `--json` prints.
#[test]
fn spectrum_roots_csv_has_units_and_the_json_roots() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("roots");
    let args = [
        "analyze",
        "spectrum",
        "scalar-l1",
        "--gamma",
        "800",
        "--tau",
        "0.4",
    ];
    let v = json(&lacs(&[&args[..], &["--json"]].concat()));
    let o = lacs(&[&args[..], &["--out", out.to_str().unwrap()]].concat());
    assert_exit(&o, 0, "spectrum --out");
    let csv = std::fs::read_to_string(out.join("roots.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("re_1_s,im_rad_s,residual"));
    let roots = v["roots"].as_array().unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), roots.len());
    // serde_json's default float parser is correct to within one unit in the last place (its
    // exact mode is a feature this crate does not enable); `str::parse` of the CSV is exact.
    let same = |a: f64, b: f64| (a - b).abs() <= f64::EPSILON * b.abs();
    for (row, root) in rows.iter().zip(roots) {
        let (re, im) = (root["re"].as_f64().unwrap(), root["im"].as_f64().unwrap());
        assert!(same(row[0], re) && same(row[1], im), "{row:?} vs {root}");
    }
}

#[test]
fn hopf_json_lists_the_omega_10_folds_and_writes_branches_csv() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("hopf");
    let v = json(&lacs(&[
        "analyze",
        "hopf",
        "scalar-l1",
        "--param",
        "gamma",
        "--range",
        "1..5000",
        "--tau-max",
        "1",
        "--omega",
        "10",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]));
    let n = v["branches"].as_u64().unwrap();
    assert!(n >= 1);
    let folds = v["folds"].as_array().unwrap();
    let near = |g: f64| {
        folds.iter().any(|f| {
            (f["gamma"].as_f64().unwrap() - g).abs() < 10.0 && f["tau"].as_f64().unwrap() < 0.1
        })
    };
    assert!(near(687.0) && near(879.0), "{folds:?}");
    let csv = std::fs::read_to_string(out.join("branches.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("branch,gamma,tau_s,omega_hopf_rad_s"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() > 100);
    assert!(
        rows.iter()
            .all(|r| r.len() == 4 && r[0] < n as f64 && r[2] <= 1.0)
    );
    assert!(out.join("branches.svg").exists() && out.join("hopf.json").exists());
}

#[test]
fn hopf_at_gamma_800_lists_cuts_and_alternating_intervals() {
    // Fig 3.8: along Γ = 800 (ω = 10) stability is lost at τ ≈ 0.0139, regained at 0.0292
    // and lost again at 0.0793
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("h");
    let v = json(&lacs(&[
        "analyze",
        "hopf",
        "scalar-l1",
        "--range",
        "1..5000",
        "--omega",
        "10",
        "--at",
        "800",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]));
    let cuts = v["cuts"].as_array().unwrap();
    let taus: Vec<f64> = cuts
        .iter()
        .take(3)
        .map(|c| c["tau"].as_f64().unwrap())
        .collect();
    for (t, want) in taus.iter().zip([0.0139, 0.0292, 0.0793]) {
        assert!((t - want).abs() < 5e-4, "{taus:?}");
    }
    let iv = v["intervals"].as_array().unwrap();
    let counts: Vec<i64> = iv
        .iter()
        .take(4)
        .map(|i| i["unstable_roots"].as_i64().unwrap())
        .collect();
    assert_eq!(counts, [0, 2, 0, 2]);
}

#[test]
fn spectrum_of_a_system_file_and_located_errors() {
    let dir = tempfile::tempdir().unwrap();
    // z' = −z(t − τ): stable for τ < π/2; at τ = 1 the rightmost pair solves λ = −e^{−λ}
    let good = dir.path().join("scalar.toml");
    std::fs::write(
        &good,
        "a0 = [[0.0]]\n[[delayed]]\ntau = 1.0\na = [[-1.0]]\n",
    )
    .unwrap();
    let v = json(&lacs(&[
        "analyze",
        "spectrum",
        good.to_str().unwrap(),
        "--json",
    ]));
    let r = &v["roots"][0];
    let lam = (r["re"].as_f64().unwrap(), r["im"].as_f64().unwrap());
    // λ = −0.3181 ± 1.3372i (the principal branch of the Lambert W function, W(−1))
    assert!(
        (lam.0 + 0.31813).abs() < 1e-4 && (lam.1.abs() - 1.33724).abs() < 1e-4,
        "{lam:?}"
    );
    let v = json(&lacs(&[
        "analyze",
        "spectrum",
        good.to_str().unwrap(),
        "--tau",
        "1.6",
        "--json",
    ]));
    assert!(v["roots"][0]["re"].as_f64().unwrap() > 0.0);

    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "a0 = [[0.0, 1.0]]\n").unwrap();
    let o = lacs(&["analyze", "spectrum", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.toml:1") && err.contains("a0"), "{err}");
    let o = lacs(&[
        "analyze",
        "hopf",
        "scalar-l1",
        "--param",
        "kappa",
        "--out",
        dir.path().join("x").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("gamma, omega"));
    assert!(!dir.path().join("x").exists());
    let o = lacs(&["analyze", "hopf", "scalar-l1", "--range", "5..1"]);
    assert_eq!(o.status.code(), Some(2));
}
