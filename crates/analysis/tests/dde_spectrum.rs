//! Checks of the Sec 3.3 analyses: the nonlinear loop (3.19)–(3.25) linearises to (3.26)–(3.27),
//! the built-in system equals the lti example, a characteristic root agrees with the growth of
//! a simulated linear DDE, system files load with located errors, and delay intervals follow
//! the Hopf cuts.

use lacs_analysis::dde_spectrum::{
    LinearDdeProblem, LinearSystem, SystemError, delay_intervals, linearise_one_delay,
    parse_system, peak_growth_rate, unstable_roots_without_delay,
};
use lacs_analysis::scalar_l1::{ScalarL1Loop, ScalarL1Params};
use lacs_dde::{DdeProblem, Options, solve, uniform_grid};
use lacs_lti::examples::scalar_l1_example;
use lacs_lti::{Cut, DdeLinear, Matrix, rightmost_roots};

fn max_diff(a: &Matrix, b: &Matrix) -> f64 {
    a.as_slice()
        .iter()
        .zip(b.as_slice())
        .fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

fn same_dde(a: &DdeLinear, b: &DdeLinear, tol: f64) {
    assert_eq!(a.delayed.len(), b.delayed.len());
    assert!(max_diff(&a.a0, &b.a0) <= tol, "{a:?}\n{b:?}");
    for ((ta, ma), (tb, mb)) in a.delayed.iter().zip(&b.delayed) {
        assert_eq!(ta, tb);
        assert!(max_diff(ma, mb) <= tol, "{a:?}\n{b:?}");
    }
}

#[test]
fn eq_3_25_steady_state_is_1_1_0_1_0_9_and_an_equilibrium() {
    let p = ScalarL1Params::sec_3_3(800.0, 10.0, 0.4);
    let z = p.steady_state();
    assert_eq!(z, [1.0, 1.0, 0.1, 0.9]);
    let f = p.rhs(&z, z[0], z[3]);
    assert!(f.iter().all(|v| v.abs() < 1e-14), "{f:?}");
}

#[test]
fn eq_3_27_finite_difference_jacobians_of_the_nonlinear_loop_equal_a_and_a_tau() {
    // ∂h/∂z(t) and ∂h/∂z(t − τ) of (3.19)–(3.24) at z_ss, by central differences (exact for a
    // quadratic right-hand side up to rounding), against the printed matrices (3.27)
    for (gamma, omega, tau) in [(800.0, 10.0, 0.4), (1.0, 5.0, 0.05), (5000.0, 15.0, 0.9)] {
        let p = ScalarL1Params::sec_3_3(gamma, omega, tau);
        let z = p.steady_state();
        let mut lp = ScalarL1Loop { params: p, z0: z };
        let lin = linearise_one_delay(&mut lp, 0.0, &z, &z, 1e-4).unwrap();
        same_dde(
            &lin,
            &scalar_l1_example(gamma, tau, omega),
            1e-8 * (1.0 + gamma),
        );
    }
}

#[test]
fn built_in_scalar_l1_system_equals_the_eq_3_27_matrices() {
    let mut s = LinearSystem::scalar_l1();
    same_dde(&s.dde().unwrap(), &scalar_l1_example(800.0, 0.4, 10.0), 0.0);
    s.set_param("gamma", 37.0).unwrap();
    s.set_param("omega", 15.0).unwrap();
    s.set_delay(0.08).unwrap();
    same_dde(
        &s.dde().unwrap(),
        &scalar_l1_example(37.0, 0.08, 15.0),
        1e-15,
    );
    let g = s.param_index("gamma").unwrap();
    same_dde(
        &s.dde_at(g, 2500.0, 0.3),
        &scalar_l1_example(2500.0, 0.3, 15.0),
        1e-12,
    );
    assert!(matches!(
        s.set_param("kappa", 1.0),
        Err(SystemError::UnknownParam { .. })
    ));
    assert!(s.set_delay(-0.1).is_err());
}

#[test]
fn fig_3_6_rightmost_root_equals_the_growth_rate_of_the_simulated_linear_dde() {
    // Independent check of the spectrum at (Γ, τ, ω) = (800, 0.4, 10): integrate (3.26) from a
    // constant history with the DDE solver and read the envelope growth of x(t); the next
    // roots are in the left half plane, so the envelope grows like e^{Re λ₁ t}.
    let sys = scalar_l1_example(800.0, 0.4, 10.0);
    let root = rightmost_roots(&sys, 4, 24).unwrap()[0];
    let mut prob = LinearDdeProblem::new(sys, vec![1e-6, 0.0, 0.0, 0.0]).unwrap();
    let grid = uniform_grid(0.0, 12.0, 0.002);
    let opts = Options {
        rtol: 1e-9,
        atol: 1e-14,
        ..Options::default()
    };
    let sol = solve(&mut prob, 0.0, 12.0, &grid, &opts);
    assert!(sol.outcome.is_completed(), "{:?}", sol.outcome);
    let x: Vec<f64> = sol.component(0).collect();
    let rate = peak_growth_rate(&sol.t, &x, 6.0, 12.0).unwrap();
    assert!(
        (rate - root.re).abs() < 1e-3 * root.re,
        "simulated {rate}, root {root:?}"
    );
    println!(
        "Fig 3.6 bottom: simulated growth {rate}, rightmost root {}",
        root.re
    );
}

#[test]
fn fig_3_8_nonlinear_loop_decays_at_tau_0_05_and_grows_at_tau_0_02() {
    // Γ = 800, ω = 10: τ = 0.05 lies in the stable interval between the cuts at 0.029 and
    // 0.079 (the paper's point C), τ = 0.02 in the unstable one between 0.014 and 0.029 (B).
    // The slow real root near −1 dominates the first seconds, so the growth at B is read on
    // [30, 60] s; the decay at C is read on [5, 15] s, before it reaches the solver tolerance.
    let run = |tau: f64, from: f64, to: f64| {
        let mut lp =
            ScalarL1Loop::near_steady_state(ScalarL1Params::sec_3_3(800.0, 10.0, tau), 1e-3);
        let grid = uniform_grid(0.0, to, 0.001);
        let opts = Options {
            rtol: 1e-10,
            atol: 1e-14,
            ..Options::default()
        };
        let sol = solve(&mut lp, 0.0, to, &grid, &opts);
        assert!(sol.outcome.is_completed(), "{:?}", sol.outcome);
        let e: Vec<f64> = sol.component(0).map(|x| x - 1.0).collect();
        peak_growth_rate(&sol.t, &e, from, to).unwrap()
    };
    let c = run(0.05, 5.0, 15.0);
    let b = run(0.02, 30.0, 60.0);
    assert!(c < 0.0, "τ = 0.05: rate {c}");
    assert!(b > 0.0, "τ = 0.02: rate {b}");
    // the growth at τ = 0.02 is the linear one while the amplitude stays small
    let lin = rightmost_roots(&scalar_l1_example(800.0, 0.02, 10.0), 2, 24).unwrap()[0];
    assert!(
        (b - lin.re).abs() < 1e-3 * lin.re,
        "nonlinear {b}, root {lin:?}"
    );
    println!("τ = 0.05: decay {c}; τ = 0.02: growth {b}, root {}", lin.re);
}

#[test]
fn system_file_loads_with_params_and_reports_located_errors() {
    let text = "name = \"osc\"\na0 = [[0.0, 1.0], [-1.0, -0.5]]\n[[delayed]]\ntau = 0.3\na = [[0.0, 0.0], [-1.0, 0.0]]\n[params.k]\nvalue = 2.0\ndelayed = [[[0.0, 0.0], [-1.0, 0.0]]]\n";
    let s = parse_system("osc.toml", text).unwrap();
    let d = s.dde().unwrap();
    assert_eq!(d.delayed[0].0, 0.3);
    assert_eq!(d.delayed[0].1[(1, 0)], -3.0);
    assert_eq!(s.name, "osc");
    let k = s.param_index("k").unwrap();
    assert_eq!(s.dde_at(k, 0.0, 0.5).delayed[0].1[(1, 0)], -1.0);

    let bad = "a0 = [[0.0, 1.0], [-1.0, -0.5]]\n[[delayed]]\ntau = 0.3\na = [[0.0, 0.0, 1.0], [-1.0, 0.0]]\n";
    let e = parse_system("bad.toml", bad).unwrap_err();
    let SystemError::Invalid(e) = e else {
        panic!("{e}")
    };
    assert_eq!((e.line, e.key.as_str()), (4, "delayed[0].a"), "{e}");
    let e = parse_system(
        "neg.toml",
        "a0 = [[1.0]]\n[[delayed]]\ntau = -1.0\na = [[1.0]]\n",
    )
    .unwrap_err();
    assert!(e.to_string().contains("neg.toml:3"), "{e}");
    let e = parse_system("typo.toml", "a0 = [[1.0]]\nb0 = 1\n").unwrap_err();
    assert!(e.to_string().contains("typo.toml:2"), "{e}");
}

#[test]
fn delay_intervals_switch_at_each_cut_by_its_crossing_direction() {
    let cut = |tau, crossing| Cut {
        tau,
        omega: 1.0,
        crossing,
    };
    let iv = delay_intervals(&[cut(0.1, 1.0), cut(0.2, -1.0), cut(0.5, 1.0)], 0, 1.0);
    let counts: Vec<i64> = iv.iter().map(|i| i.unstable_roots).collect();
    assert_eq!(counts, [0, 2, 0, 2]);
    assert_eq!((iv[1].from_s, iv[1].to_s), (0.1, 0.2));
    assert!(iv[2].is_stable() && !iv[3].is_stable());
    assert_eq!(iv[3].to_s, 1.0);
    // at τ = 0 the example is stable: A + A_τ is Hurwitz
    assert_eq!(
        unstable_roots_without_delay(&scalar_l1_example(800.0, 0.0, 10.0)).unwrap(),
        0
    );
}

#[test]
fn linearisation_refuses_problems_without_exactly_one_delay() {
    let mut p = LinearDdeProblem::new(
        DdeLinear::new(Matrix::identity(1), vec![]).unwrap(),
        vec![0.0],
    )
    .unwrap();
    assert_eq!(p.dim(), 1);
    assert!(linearise_one_delay(&mut p, 0.0, &[0.0], &[0.0], 1e-6).is_err());
}
