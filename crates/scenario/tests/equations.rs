//! Plants from equations in scenario files: the ship arm written as T and U closes the same loop
//! as the built-in ship arm, errors point inside the expressions, and the state-space form reads
//! its D and B from the equations.

use lacs_scenario::{Scenario, load, parse};
use lacs_sim::{SimResult, simulate};

const SHIP_ARM: &str = include_str!("../../../examples/ship-arm-lagrangian.toml");
const CART_POLE: &str = include_str!("../../../examples/cart-pole.toml");
const CH4_3D: &str = include_str!("../../../examples/ch4-3d-state-space.toml");

fn with(text: &str, overrides: &[&str]) -> Scenario {
    let ov: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let effective = lacs_scenario::apply_overrides("example", text, &ov).unwrap();
    parse("example", &effective).unwrap_or_else(|e| panic!("{e}"))
}

fn run(sc: &Scenario) -> SimResult {
    simulate(&mut sc.build_loop().unwrap(), &sc.simulation)
}

/// Largest |a − b| over the shared signals, relative to the largest |b| of each signal.
fn worst_relative(a: &SimResult, b: &SimResult) -> f64 {
    let (ta, tb) = (&a.trajectory, &b.trajectory);
    assert_eq!(ta.t, tb.t);
    let mut worst = 0.0f64;
    let mut pairs = vec![
        (&ta.y, &tb.y),
        (&ta.u, &tb.u),
        (&ta.r, &tb.r),
        (&ta.plant, &tb.plant),
    ];
    // the controller's own signals (r̃, θ̂, σ̂ of the adaptive controller)
    assert_eq!(ta.controller.len(), tb.controller.len());
    pairs.extend(
        ta.controller
            .iter()
            .zip(&tb.controller)
            .map(|(a, b)| (&a.columns, &b.columns)),
    );
    for (sa, sb) in pairs {
        for (x, y) in sa.iter().zip(sb) {
            let scale = y.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
            let d = x
                .iter()
                .zip(y)
                .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
            worst = worst.max(d / scale);
        }
    }
    worst
}

#[test]
fn ship_arm_from_its_energies_closes_the_same_loop_as_the_built_in() {
    // a PD loop over 5 s, both plants under the same fixed-step RK4
    let set = [
        "controller.kind=\"pd\"",
        "controller.pd.kp=400.0",
        "controller.pd.kd=40.0",
        "simulation.horizon_s=5.0",
        "simulation.fixed_step_s=2e-4",
    ];
    let eq = with(SHIP_ARM, &set);
    let built_in = load("ship-sine", &set.map(String::from)).unwrap();
    let (a, b) = (run(&eq), run(&built_in));
    assert!(b.outcome.is_completed(), "{}", b.outcome);
    let d = worst_relative(&a, &b);
    assert!(d < 1e-9, "PD loop: equations vs built-in differ by {d:.2e}");

    // the adaptive loop of Fig 2.5 (Γ = 1e6) over its first 30 ms
    let set = [
        "simulation.horizon_s=0.03",
        "simulation.dt_out_s=0.001",
        "simulation.fixed_step_s=5e-5",
    ];
    let (a, b) = (
        run(&with(SHIP_ARM, &set)),
        run(&load("ship-sine", &set.map(String::from)).unwrap()),
    );
    let d = worst_relative(&a, &b);
    assert!(
        d < 1e-9,
        "adaptive loop: equations vs built-in differ by {d:.2e}"
    );
}

#[test]
fn the_fast_adaptation_transient_amplifies_rounding_level_differences() {
    // Why the adaptive comparison above stops at 30 ms: at Γ = 1e6 the transient of the
    // estimates in their projection band amplifies any difference of rounding size. The
    // built-in plant against itself, started 1e-13 rad apart, differs at the percent level in
    // 1 s; so does any pair of implementations that round differently.
    let set = |q1: &str| {
        [
            "simulation.horizon_s=1.0".to_string(),
            "simulation.fixed_step_s=5e-5".to_string(),
            format!("plant.initial_q=[{q1}, 0.5, 0.5]"),
        ]
    };
    let a = run(&load("ship-sine", &set("0.5")).unwrap());
    let b = run(&load("ship-sine", &set("0.5000000000001")).unwrap());
    let d = worst_relative(&a, &b);
    assert!(d > 1e-3, "a 1e-13 rad start difference stays at {d:.2e}");
}

#[test]
fn cart_pole_runs_under_the_adaptive_controller_and_reports_its_model() {
    let sc = with(CART_POLE, &["simulation.horizon_s=5.0"]);
    let res = run(&sc);
    assert!(res.outcome.is_completed(), "{}", res.outcome);
    let y = &res.trajectory.y[0];
    assert!(
        (y.last().unwrap() - 1.0).abs() < 0.05,
        "cart at {}",
        y.last().unwrap()
    );
    // the pole swings: unactuated but excited by the cart
    let th = &res.trajectory.plant[1];
    assert!(th.iter().fold(0.0f64, |m, v| m.max(v.abs())) > 0.05);
    // M(q) of T = ½(m_c + m_p) ẋ² + m_p l ẋ θ̇ cos θ + ½(m_p l² + j_p) θ̇²
    let ins = sc
        .plant
        .build()
        .unwrap()
        .inspect(&[0.0, 0.3], &[0.0, 0.0])
        .unwrap();
    assert!((ins.m[0][0] - 1.3).abs() < 1e-12);
    assert!((ins.m[0][1] - 0.3 * 0.5 * 0.3f64.cos()).abs() < 1e-12);
    assert!((ins.m[1][1] - (0.3 * 0.25 + 0.025)).abs() < 1e-12);
    assert_eq!(ins.coordinates, ["x", "th"]);
}

#[test]
fn an_unknown_symbol_is_located_inside_the_expression_and_the_declared_ones_listed() {
    let text = CART_POLE.replace("-m_p*g*l*cos(th)", "-m_p*g*l*cos(theta)");
    let e = parse("cart.toml", &text).unwrap_err();
    assert_eq!(e.key, "plant.potential");
    let line = text
        .lines()
        .position(|l| l.starts_with("potential"))
        .unwrap()
        + 1;
    assert_eq!(e.line, line);
    let col = text.lines().nth(line - 1).unwrap().find("theta").unwrap() + 1;
    assert_eq!(e.column, col, "{e}");
    assert!(e.message.contains("theta"), "{}", e.message);
    assert!(
        e.message.contains("m_c"),
        "declared names listed: {}",
        e.message
    );
}

#[test]
fn a_syntax_error_in_a_multi_line_expression_points_at_its_line() {
    let text = SHIP_ARM.replace("+ 0.5*m_e*(dt(ex)^2", "+ 0.5*m_e*(dt(ex)^^2");
    let e = parse("ship.toml", &text).unwrap_err();
    assert_eq!(e.key, "plant.kinetic");
    let line = text.lines().position(|l| l.contains("^^2")).unwrap() + 1;
    assert_eq!(e.line, line, "{e}");
}

#[test]
fn a_state_space_plant_takes_its_output_and_input_matrices_from_the_equations() {
    let text = r#"
[plant]
model = "state-space"
states = ["x1", "x2"]
inputs = ["u"]
dynamics = ["x2", "-k*x1 - c*x2 + b*u + 0.1*sin(x1)"]
outputs = ["x1 + 0.5*x2"]
initial_state = [0.2, 0.0]
[plant.parameters]
k = 4.0
c = 1.0
b = 2.0
[controller]
a_m = [[-1.0, 0.0], [0.0, -2.0]]
[reference]
values = [1.0]
[simulation]
horizon_s = 2.0
"#;
    let sc = parse("ss.toml", text).unwrap();
    let d = sc.plant.output_matrix().unwrap();
    assert_eq!((d[(0, 0)], d[(0, 1)]), (1.0, 0.5));
    let b = sc.plant.input_matrix(1);
    assert_eq!((b[(0, 0)], b[(1, 0)]), (0.0, 2.0));
    let res = run(&sc);
    assert!(res.trajectory.y[0].iter().all(|v| v.is_finite()));
    // a non-linear output is refused at its position
    let e = parse("ss.toml", &text.replace("x1 + 0.5*x2", "x1*x2")).unwrap_err();
    assert_eq!(e.key, "plant.outputs[0]");
}

#[test]
fn chapter_4_system_from_equations_closes_the_same_loop_as_the_built_in() {
    // Fig 4.1's loop (input delay 0.04 s) over 20 s under the adaptive solver: this loop does
    // not amplify rounding, so the whole run agrees
    let eq = run(&with(CH4_3D, &[]));
    let built_in = run(&load("ch4-3d", &["plant.linear_part=\"printed\"".into()]).unwrap());
    assert!(built_in.outcome.is_completed(), "{}", built_in.outcome);
    let d = worst_relative(&eq, &built_in);
    assert!(
        d < 1e-9,
        "state-space equations vs built-in differ by {d:.2e}"
    );
}

#[test]
fn the_cart_pole_example_conserves_energy_uncontrolled() {
    // the example without pivot friction, u = 0, from a tilted pole with the cart moving:
    // T + U of the derived model stays constant (RK4, h = 1e-4 s, 10 s)
    let sc = with(CART_POLE, &["plant.parameters.c_th=0.0"]);
    let plant = sc.plant.build().unwrap();
    let energy = |x: &[f64]| {
        let ins = plant.inspect(&x[..2], &x[2..]).unwrap();
        ins.kinetic_energy + ins.potential_energy
    };
    let mut x = vec![0.0, 0.8, 0.3, -0.5];
    let e0 = energy(&x);
    let (h, u) = (1e-4, [0.0]);
    let f = |x: &[f64]| {
        let mut dx = vec![0.0; 4];
        plant.rhs(0.0, x, &u, &mut dx);
        dx
    };
    let mut worst = 0.0f64;
    let mut swing = 0.0f64;
    for _ in 0..100_000 {
        let k1 = f(&x);
        let k2 = f(&x
            .iter()
            .zip(&k1)
            .map(|(a, k)| a + 0.5 * h * k)
            .collect::<Vec<_>>());
        let k3 = f(&x
            .iter()
            .zip(&k2)
            .map(|(a, k)| a + 0.5 * h * k)
            .collect::<Vec<_>>());
        let k4 = f(&x
            .iter()
            .zip(&k3)
            .map(|(a, k)| a + h * k)
            .collect::<Vec<_>>());
        for i in 0..4 {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        worst = worst.max((energy(&x) - e0).abs());
        swing = swing.max(x[1].abs());
    }
    let scale = e0.abs();
    assert!(
        worst / scale < 1e-8,
        "energy drift {:.2e} of {scale:.3} J",
        worst
    );
    assert!(swing > 0.7, "the pole swings (max |θ| = {swing})");
}
