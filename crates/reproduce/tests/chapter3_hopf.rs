//! The Sec 3.3 studies run, produce their figures, and every claim is measured; the claims that
//! the paper's numbers support are reproduced, and the two readings of Fig 3.6 that differ are
//! reported as differing (at ω = 10 the pair is 2.589 ± 4.267i, the paper's 1.7 ± 3.8i is the
//! ω = 5 pair).

use lacs_reproduce::chapter3_hopf::{Fig3_6, Fig3_7, Fig3_8};
use lacs_reproduce::{Status, Study, StudyContext};

fn run(study: &dyn Study) -> Vec<(String, Status, String, String)> {
    let out = study.run(&StudyContext::REDUCED);
    assert!(!out.figures.is_empty(), "{}: no figure", study.id());
    for f in &out.figures {
        lacs_report::render_svg(&f.figure).unwrap();
    }
    out.claims
        .into_iter()
        .map(|c| (c.id, c.status, c.measured.to_string(), c.note))
        .collect()
}

fn status_of(claims: &[(String, Status, String, String)], id: &str) -> Status {
    claims
        .iter()
        .find(|c| c.0 == id)
        .unwrap_or_else(|| panic!("no claim {id}: {claims:#?}"))
        .1
}

#[test]
fn fig_3_6_stable_at_0_05_hopf_near_0_08_and_root_differs_from_the_paper_at_omega_10() {
    let c = run(&Fig3_6);
    for id in [
        "fig3.6-stable-tau-0.05",
        "fig3.6-hopf-tau-0.08-real-part",
        "fig3.6-hopf-crossing-tau",
        "fig3.6-unbounded-growth-tau-0.4",
    ] {
        assert_eq!(status_of(&c, id), Status::Reproduced, "{id}: {c:#?}");
    }
    for id in ["fig3.6-rightmost-re-tau-0.4", "fig3.6-rightmost-im-tau-0.4"] {
        assert_eq!(status_of(&c, id), Status::Differs, "{id}: {c:#?}");
    }
}

#[test]
fn fig_3_7_folds_plateau_fall_off_and_small_delay_stability() {
    let c = run(&Fig3_7);
    for (id, status, measured, note) in &c {
        assert_eq!(*status, Status::Reproduced, "{id}: {measured} ({note})");
    }
    assert_eq!(c.len(), 10);
}

#[test]
fn fig_3_8_intervals_and_nonlinear_points_a_to_d() {
    let c = run(&Fig3_8);
    for (id, status, measured, note) in &c {
        assert_eq!(*status, Status::Reproduced, "{id}: {measured} ({note})");
    }
    assert_eq!(c.len(), 6);
}
