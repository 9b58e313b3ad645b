//! The claims of Secs 6.3–6.8 and the Sec 7.4 observations at the reduced resolution: each
//! is computed in about a second, and each is filed where the evidence puts it.

use lacs_reproduce::chapter6_7_claims::{Sec6Conditions, Sec7Observations};
use lacs_reproduce::{Category, Study, StudyContext, StudyOutput};

const QUICK: StudyContext<'static> = StudyContext::REDUCED;

fn category(out: &StudyOutput, id: &str) -> Category {
    out.claims
        .iter()
        .find(|c| c.id == id)
        .unwrap_or_else(|| panic!("no claim {id} in {:?}", out.claims))
        .category
}

/// (6.15) decays on the ring at T = 1 and 10 s; (6.55) and (6.80) are evaluated and filed as
/// the project's (the text never evaluates them); Remark 6.3's conflict and the growth of the
/// smallest k with ‖A_m‖∞ reproduce; the alternate design removes A_m from L, but its LMI is
/// not satisfied by a more negative A_m (the paper's argument drops e^{aT}k² and aI).
#[test]
fn sec_6_conditions_are_measured_and_filed() {
    let out = Sec6Conditions.run(&QUICK);
    for id in [
        "sec6.3-perfect-cancellation-decays",
        "sec6.6-remark6.3-conflict",
        "sec6.6-remark6.3-k-grows-with-am",
        "sec6.8-alternate-removes-a-m-from-l",
    ] {
        assert_eq!(category(&out, id), Category::Reproduced, "{id}");
    }
    for id in ["sec6.5-razumikhin-margin", "sec6.6-k-condition-6.80"] {
        assert_eq!(category(&out, id), Category::ProjectAddition, "{id}");
    }
    assert_eq!(
        category(&out, "sec6.8-alternate-lmi-satisfiable"),
        Category::DiffersPaperError
    );
    let k = out
        .claims
        .iter()
        .find(|c| c.id == "sec6.6-k-condition-6.80")
        .unwrap();
    let b1 = k.measured.as_f64().unwrap();
    assert!(b1 > 0.04 && b1 < 0.06, "b_1 = {b1}");
}

/// Sec 7.4 on the ideal leader–follower dynamics: every observation reproduces; the ship-arm
/// check is left to the paper's resolution.
#[test]
fn sec_7_4_observations_reproduce_on_the_ideal_dynamics() {
    let out = Sec7Observations.run(&QUICK);
    for id in [
        "sec7.4-robots12-no-lag",
        "sec7.4-lag-vanishes-all-hear-leader",
        "sec7.4-lag-grows-with-faster-qd",
        "sec7.4-lag-grows-with-delay",
    ] {
        assert_eq!(category(&out, id), Category::Reproduced, "{id}");
    }
    assert_eq!(
        category(&out, "sec7.4-robots12-no-lag-ship"),
        Category::NotRun
    );
}
