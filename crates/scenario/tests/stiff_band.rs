//! The ship sinusoid of Fig 2.5 (Γ = 10⁶) rides its projection bound from the start: the
//! default `auto` integrator must give the same trajectory as DOPRI5 alone, with a fraction of
//! its work, by handing the band phases to the Rosenbrock–W method.

use lacs_sim::simulate;

fn run(solver: &str, tolerances: &[&str]) -> lacs_sim::SimResult {
    let mut set = vec![
        format!("simulation.solver={solver}"),
        "simulation.horizon_s=2.0".into(),
    ];
    set.extend(tolerances.iter().map(|s| (*s).to_owned()));
    let scenario = lacs_scenario::load("ship-sine", &set).unwrap();
    let mut cl = scenario.build_loop().unwrap();
    simulate(&mut cl, &scenario.simulation)
}

/// Over the first 2 s (θ̂ inside its band for most of them) `auto` switches at least once each
/// way and needs under a third of DOPRI5's right-hand-side evaluations at the preset's
/// tolerances (rtol 1e-6, atol 1e-8). The joint angles agree with DOPRI5's to 1e-4 rad on the
/// whole output grid, compared at rtol 1e-8 / atol 1e-10: at the preset's rtol the Γ = 10⁶ band
/// amplifies rounding to about that size by itself (changing rtol by 1e-7 or 1e-6 of itself moves
/// DOPRI5's joint angles by 2.9e-5 to 2.5e-4 rad over these 2 s), while at rtol 1e-8 the two
/// methods agree to about 5e-6 rad.
#[test]
fn auto_matches_dormand_prince_on_the_projection_band_with_less_work() {
    let auto = run("auto", &[]);
    let dp5 = run("dormand-prince", &[]);
    assert!(auto.outcome.is_completed(), "{:?}", auto.outcome);
    assert!(dp5.outcome.is_completed(), "{:?}", dp5.outcome);
    assert!(auto.stats.switches >= 2, "{:?}", auto.stats);
    assert!(
        3 * auto.stats.rhs_evals < dp5.stats.rhs_evals,
        "auto {:?} vs DOPRI5 {:?}",
        auto.stats,
        dp5.stats
    );
    let tight = ["simulation.rtol=1e-8", "simulation.atol=1e-10"];
    let auto = run("auto", &tight);
    let dp5 = run("dormand-prince", &tight);
    assert!(auto.stats.switches >= 2, "{:?}", auto.stats);
    assert_eq!(auto.trajectory.t, dp5.trajectory.t);
    let mut worst: f64 = 0.0;
    for (a, b) in auto.trajectory.y.iter().zip(&dp5.trajectory.y) {
        for (x, y) in a.iter().zip(b) {
            worst = worst.max((x - y).abs());
        }
    }
    assert!(worst < 1e-4, "largest joint-angle difference {worst:e} rad");
}

/// Every accepted `simulation.solver` value maps to the method whose name it is, and the default
/// is `auto`.
#[test]
fn solver_names_round_trip_and_default_is_auto() {
    for name in ["auto", "dormand-prince", "rosenbrock-w", "rodas4"] {
        let sc = lacs_scenario::load("ship-sine", &[format!("simulation.solver={name}")]).unwrap();
        assert_eq!(sc.simulation.solver.name(), name);
    }
    let default = lacs_scenario::load("ship-sine", &[]).unwrap();
    assert_eq!(default.simulation.solver, lacs_sim::Solver::Auto);
}
