//! The quick Chapter 2 studies: Fig 2.3's ship motion is reproduced, and on the Fig 2.4 step
//! the adaptive controller meets the overshoot objective while computed torque with the full
//! model meets both design objectives (< 5 %, < 3 s) and PD, without a model, does not.

use lacs_reproduce::chapter2::{Fig2_3, Fig2_4};
use lacs_reproduce::{Status, Study, StudyContext};

fn status(claims: &[lacs_reproduce::Claim], id: &str) -> Status {
    claims
        .iter()
        .find(|c| c.id == id)
        .unwrap_or_else(|| panic!("no claim {id}"))
        .status
}

#[test]
fn fig_2_3_ship_motion_is_reproduced_in_quick_mode() {
    let out = Fig2_3.run(&StudyContext::REDUCED);
    for id in ["fig2.3-roll-ptp", "fig2.3-surge-ptp", "fig2.3-heave-ptp"] {
        assert_eq!(status(&out.claims, id), Status::Reproduced, "{id}");
    }
}

#[test]
fn fig_2_4_step_objectives_for_the_three_controllers() {
    let out = Fig2_4.run(&StudyContext::REDUCED);
    let c = &out.claims;
    assert_eq!(
        status(c, "fig2.4-overshoot-objective-adaptive"),
        Status::Reproduced
    );
    assert_eq!(
        status(c, "fig2.4-overshoot-objective-computed-torque"),
        Status::Reproduced
    );
    assert_eq!(
        status(c, "fig2.4-settling-objective-computed-torque"),
        Status::Reproduced
    );
    assert_eq!(status(c, "fig2.4-overshoot-objective-pd"), Status::Differs);
    assert_eq!(status(c, "fig2.4-k-units"), Status::NotRun);
}
