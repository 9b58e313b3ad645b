//! The two readings of the controller output in Chapter 2 (u as joint torque, (2.1); or the
//! torque decomposition u_T = M_a(q)(A_m r + u) of (3.3)), judged on the quick studies: the
//! paper's 50 ms input-delay runs (Sec 2.5.4, Fig 2.6; Sec 2.6.2, Figs 2.9–2.10) stay bounded
//! only under (3.3), whose filter loop has the gain k (delay bound π/(2k) = 0.157 s at
//! k = 10 rad/s) instead of k M_a⁻¹(q) (π/(2 k λ_max(M_a⁻¹)) ≈ 1.7 ms on the ship arm).

use lacs_reproduce::chapter2::{Fig2_4, Fig2_5, Fig2_6, Fig2_9};
use lacs_reproduce::{Claim, Status, Study, StudyContext};

fn claim<'a>(claims: &'a [Claim], id: &str) -> &'a Claim {
    claims
        .iter()
        .find(|c| c.id == id)
        .unwrap_or_else(|| panic!("no claim {id}"))
}

const QUICK: StudyContext<'static> = StudyContext::REDUCED;

#[test]
fn fig_2_6_the_50ms_ship_run_stays_bounded_only_under_the_3_3_reading() {
    let out = Fig2_6.run(&QUICK);
    let c = &out.claims;
    assert_eq!(
        claim(c, "fig2.6-bounded-adaptive-inertia-weighted").status,
        Status::Reproduced,
        "{:?}",
        claim(c, "fig2.6-bounded-adaptive-inertia-weighted")
    );
    assert_eq!(claim(c, "fig2.6-bounded-adaptive").status, Status::Differs);
    // PD and computed torque with the reference system's error poles lose the 50 ms loop too.
    assert_eq!(claim(c, "fig2.6-bounded-pd").status, Status::Differs);
    assert_eq!(
        claim(c, "fig2.6-bounded-computed-torque").status,
        Status::Differs
    );
    assert_eq!(claim(c, "fig2.6-max-rmsd").status, Status::NotRun);
}

#[test]
fn fig_2_9_the_50ms_rover_run_stays_bounded_only_under_the_3_3_reading() {
    let out = Fig2_9.run(&QUICK);
    let c = &out.claims;
    assert_eq!(
        claim(c, "fig2.9-bounded-adaptive-inertia-weighted").status,
        Status::Reproduced,
        "{:?}",
        claim(c, "fig2.9-bounded-adaptive-inertia-weighted")
    );
    assert_eq!(claim(c, "fig2.9-bounded-adaptive").status, Status::Differs);
}

#[test]
fn fig_2_4_and_2_5_measure_the_adaptive_claims_under_both_readings() {
    let out = Fig2_4.run(&QUICK);
    for id in [
        "fig2.4-max-overshoot",
        "fig2.4-max-overshoot-inertia-weighted",
        "fig2.4-max-settling",
        "fig2.4-max-settling-inertia-weighted",
        "fig2.4-overshoot-objective-adaptive-inertia-weighted",
    ] {
        assert_ne!(claim(&out.claims, id).status, Status::NotRun, "{id}");
    }
    // Sec 2.5.3: max overshoot 4.1 % (goal < 5 %). The (3.3) loop overshoots on q2, where the
    // ship's roll is rejected only through the k = 10 rad/s filter; the torque loop's effective
    // bandwidth k M_a⁻¹ is larger and it overshoots less.
    let os = |id| claim(&out.claims, id).measured.as_f64().unwrap();
    assert!(os("fig2.4-max-overshoot-inertia-weighted") > os("fig2.4-max-overshoot"));
    // Fig 2.5's 20 s RMSD% is measured in quick mode for the (3.3) loop (6 k steps).
    let out = Fig2_5.run(&QUICK);
    let rmsd = claim(&out.claims, "fig2.5-max-rmsd-inertia-weighted");
    assert_ne!(rmsd.status, Status::NotRun);
    assert!(rmsd.measured.as_f64().is_some_and(f64::is_finite));
}
