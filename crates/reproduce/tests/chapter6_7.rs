//! The Chapter 6–7 studies in quick mode (graph facts, the unbiased consensus prediction, the
//! LMI trend against the bandwidth) and the artefacts of a network run.

use lacs_network::run_network;
use lacs_reproduce::chapter6_7::{
    BandwidthTradeOff, Fig7_2, Fig7_3, network_run_figures, network_trajectory_csv,
};
use lacs_reproduce::{Status, Study, StudyContext};
use lacs_scenario::load_network;

const QUICK: StudyContext<'static> = StudyContext::REDUCED;

fn status(out: &lacs_reproduce::StudyOutput, id: &str) -> Status {
    out.claims
        .iter()
        .find(|c| c.id == id)
        .unwrap_or_else(|| panic!("no claim {id}"))
        .status
}

/// Sec 7.4: l ∝ [1, 2, 3, 3] printed as [0.209 0.417 0.626 0.626], and the unbiased
/// prediction α = [−0.4222, −0.1778, 0.3222] in joint order 1…3 (printed 3, 1, 2), both
/// measured in quick mode; the runs themselves are full-mode only.
#[test]
fn fig_7_2_quick_reproduces_the_left_null_vector_and_the_prediction() {
    let out = Fig7_2.run(&QUICK);
    assert_eq!(status(&out, "fig7.2-left-null-vector"), Status::Reproduced);
    for k in 1..=3 {
        assert_eq!(
            status(&out, &format!("fig7.2-prediction-joint{k}")),
            Status::Reproduced
        );
        assert_eq!(
            status(&out, &format!("fig7.2-consensus-joint{k}-k20")),
            Status::NotRun
        );
    }
}

/// Sec 6.9 ("better tracking … with a trade-off in the system robustness"): the (6.67) LMI
/// at T = 1 s is violated more at k = 40 than at 20 than at 10 rad/s.
#[test]
fn sec_6_9_lmi_violation_grows_with_the_bandwidth() {
    let out = BandwidthTradeOff.run(&QUICK);
    assert_eq!(
        status(&out, "sec6.9-lmi-violation-grows-with-k"),
        Status::Reproduced,
        "{:?}",
        out.claims
    );
}

/// Quick mode does not run the leader–follower studies.
#[test]
fn fig_7_3_quick_marks_its_claims_not_run() {
    let out = Fig7_3.run(&QUICK);
    assert!(!out.claims.is_empty());
    assert!(out.claims.iter().all(|c| c.status == Status::NotRun));
}

/// A short synchronisation run on the surrogate arms: the CSV has t, q_d (3) and 9 columns per
/// arm, one row per sample; the figures are joints (q_d dashed), controls and tracking.
#[test]
fn network_run_artefacts_have_every_arm_and_joint() {
    let sc = load_network(
        "net-sync",
        &[
            "plant.model=\"test-arms\"".into(),
            "simulation.horizon_s=0.5".into(),
        ],
    )
    .unwrap();
    let res = run_network(&sc).unwrap();
    assert!(res.completed);
    let csv = network_trajectory_csv(&res).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 1 + 3 + 4 * 9);
    assert_eq!(header[4], "arm1_q1_rad");
    assert_eq!(header[7], "arm1_r1_rad_s");
    assert_eq!(header[39], "arm4_u3_N_m");
    assert_eq!(lines.count(), res.run.t.len());
    let figs = network_run_figures(&res, "test");
    let names: Vec<&str> = figs.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["joints.svg", "controls.svg", "tracking.svg"]);
    let joints = &figs[0].1;
    assert_eq!(joints.panels.len(), 3);
    assert_eq!(joints.panels[0].series.len(), 5);
    assert_eq!(figs[1].1.panels[0].series.len(), 4);
}
