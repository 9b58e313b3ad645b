//! Plants from equations: a cart-pole written as T and U conserves energy and matches the
//! closed-form equations of motion; the ship arm of Sec 2.5.1 written as T, U and sea forces
//! (tests/data/ship_arm.toml) has the built-in plant's M, h and right-hand side; the Chapter 4
//! 3-D example (4.102) written as f(t, x, u) (tests/data/ch4_3d.toml) has the built-in's
//! right-hand side, D and B; malformed specs are reported at the right field and byte.

mod common;

use common::{PlantOde, Rng, integrate, specs};
use lacs_plants::chapter4::{Chapter4Plant, Example, LinearPart};
use lacs_plants::equations::{
    EquationError, LagrangianPlant, LagrangianSpec, StateSpacePlant, StateSpaceSpec,
};
use lacs_plants::ship_arm::ShipArm;
use lacs_plants::{Channel, Measurement, Plant};
use nalgebra::DMatrix;

const CART_MASS: f64 = 2.0;
const POLE_MASS: f64 = 0.7;
const POLE_LENGTH: f64 = 0.9;
const G: f64 = 9.81;

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| (*s).to_owned()).collect()
}

fn pairs<T: Clone>(v: &[(&str, T)]) -> Vec<(String, T)> {
    v.iter()
        .map(|(k, x)| ((*k).to_owned(), x.clone()))
        .collect()
}

/// A cart (position x, actuated) carrying a pendulum (angle th from the upward vertical,
/// unactuated) with a point mass at its end, written from positions with `dt`.
fn cart_pole_spec() -> LagrangianSpec {
    LagrangianSpec {
        name: "cart-pole".into(),
        coordinates: names(&["x", "th"]),
        actuated: names(&["x"]),
        parameters: pairs(&[
            ("mc", CART_MASS),
            ("mp", POLE_MASS),
            ("l", POLE_LENGTH),
            ("g", G),
        ]),
        // px uses s, defined after it: definitions may come in any order.
        definitions: pairs(&[("px", "x + l*s"), ("s", "sin(th)"), ("pz", "l*cos(th)")])
            .into_iter()
            .map(|(k, v)| (k, v.to_owned()))
            .collect(),
        kinetic: "0.5*mc*x_dot^2 + 0.5*mp*(dt(px)^2 + dt(pz)^2)".into(),
        potential: "mp*g*pz".into(),
        forces: Vec::new(),
    }
}

#[test]
fn cart_pole_mass_matrix_and_bias_match_the_closed_form() {
    let plant = LagrangianPlant::new(&cart_pole_spec()).unwrap();
    let (m, l) = (POLE_MASS, POLE_LENGTH);
    let mut rng = Rng::new(7);
    for _ in 0..5 {
        let q = rng.vec(2, -2.0, 2.0);
        let qd = rng.vec(2, -3.0, 3.0);
        let ins = plant.inspect(&q, &qd).unwrap();
        let (s, c) = q[1].sin_cos();
        let m_ref = [[CART_MASS + m, m * l * c], [m * l * c, m * l * l]];
        let h_ref = [-m * l * s * qd[1] * qd[1], -m * G * l * s];
        for (i, (row, row_ref)) in ins.m.iter().zip(&m_ref).enumerate() {
            for (j, (mij, mij_ref)) in row.iter().zip(row_ref).enumerate() {
                assert!((mij - mij_ref).abs() < 1e-14, "M[{i}][{j}]");
            }
            assert!((ins.h[i] - h_ref[i]).abs() < 1e-13, "h[{i}]");
        }
        let t_ref = 0.5 * (qd[0] * m_ref[0][0] * qd[0] + 2.0 * qd[0] * m_ref[0][1] * qd[1])
            + 0.5 * m_ref[1][1] * qd[1] * qd[1];
        assert!((ins.kinetic_energy - t_ref).abs() < 1e-13);
        assert!((ins.potential_energy - m * G * l * c).abs() < 1e-13);
    }
    assert_eq!(
        plant.measurement(),
        Measurement::Lagrangian {
            channels: vec![Channel::Position { q: 0, qd: 2 }]
        }
    );
    assert_eq!(plant.state_names(), names(&["x", "th", "x_dot", "th_dot"]));
}

#[test]
fn uncontrolled_cart_pole_conserves_energy() {
    let plant = LagrangianPlant::new(&cart_pole_spec()).unwrap();
    let x0 = vec![0.1, 0.6, 0.3, -0.5];
    let e0 = plant.energy(&x0).unwrap();
    let mut ode = PlantOde::passive(&plant, x0);
    let sol = integrate(&mut ode, 10.0, 0.05, 1e-12, 1e-12);
    let drift = (0..sol.t.len())
        .map(|k| (plant.energy(sol.state(k)).unwrap().total() - e0.total()).abs() / e0.magnitude())
        .fold(0.0, f64::max);
    println!("cart-pole: relative energy drift {drift:.2e}");
    assert!(drift <= 1e-8, "relative energy drift {drift:e}");
    // The pole did swing through a large angle (the test is not vacuous).
    let th_range = common::peak_to_peak(&sol, 1, 0.0, 10.0);
    assert!(th_range > 1.0, "pole angle range {th_range}");
}

#[test]
fn cart_pole_model_torque_gives_the_asked_cart_acceleration() {
    let plant = LagrangianPlant::new(&cart_pole_spec()).unwrap();
    let x = [0.2, 0.4, -0.1, 0.8];
    let mut u = [0.0];
    plant.model_torque(0.0, &x, &[1.5], &mut u).unwrap();
    let mut dx = [0.0; 4];
    plant.rhs(0.0, &x, &u, &mut dx);
    assert!((dx[2] - 1.5).abs() < 1e-12, "cart acceleration {}", dx[2]);
}

/// Largest |a − b| / scale over matching entries.
fn rel_err(a: &[f64], b: &[f64], scale: f64) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / scale)
        .fold(0.0, f64::max)
}

fn random_ship_state(rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    let mut q = rng.vec(3, -2.0, 2.0);
    q.extend(rng.vec(3, -0.5, 0.5));
    (q, rng.vec(6, -1.0, 1.0))
}

#[test]
fn ship_arm_from_energies_matches_the_built_in_m_and_h() {
    let eq = LagrangianPlant::new(&specs::lagrangian("ship_arm.toml")).unwrap();
    let built_in = ShipArm::paper();
    assert_eq!(eq.coordinates(), built_in.coordinates());
    let mut rng = Rng::new(11);
    let (mut worst_m, mut worst_h) = (0.0_f64, 0.0_f64);
    for k in 0..8 {
        let (q, qd) = random_ship_state(&mut rng);
        let a = eq.inspect(&q, &qd).unwrap();
        let b = built_in.inspect(&q, &qd).unwrap();
        // Entry (i, j) of M is compared on the scale √(M_ii M_jj) of its row and column.
        for i in 0..6 {
            for j in 0..6 {
                let scale = (b.m[i][i] * b.m[j][j]).sqrt();
                let e = (a.m[i][j] - b.m[i][j]).abs() / scale;
                worst_m = worst_m.max(e);
                assert!(
                    e < 1e-9,
                    "state {k}: M[{i}][{j}] {} vs {}",
                    a.m[i][j],
                    b.m[i][j]
                );
            }
        }
        // h on the scale of its largest entry and of the ship's weight moment.
        let h_scale = b.h.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
        let e = rel_err(&a.h, &b.h, h_scale);
        worst_h = worst_h.max(e);
        assert!(e < 1e-9, "state {k}: h {:?} vs {:?}", a.h, b.h);
        assert!((a.kinetic_energy - b.kinetic_energy).abs() < 1e-9 * b.kinetic_energy.abs());
        let u_scale = a.potential_energy.abs().max(b.potential_energy.abs());
        assert!((a.potential_energy - b.potential_energy).abs() < 1e-9 * u_scale);
    }
    println!("ship arm: largest relative error of M {worst_m:.1e}, of h {worst_h:.1e}");
}

#[test]
fn ship_arm_from_energies_matches_the_built_in_rhs_with_sea_forces() {
    let eq = LagrangianPlant::new(&specs::lagrangian("ship_arm.toml")).unwrap();
    let built_in = ShipArm::paper();
    let mut rng = Rng::new(12);
    let mut worst = 0.0_f64;
    for k in 0..8 {
        let (mut x, qd) = random_ship_state(&mut rng);
        x.extend(qd);
        let u = rng.vec(3, -20.0, 20.0);
        let t = rng.uniform(0.0, 20.0);
        let (mut a, mut b) = ([0.0; 12], [0.0; 12]);
        eq.rhs(t, &x, &u, &mut a);
        built_in.rhs(t, &x, &u, &mut b);
        for i in 0..12 {
            let e = (a[i] - b[i]).abs() / b[i].abs().max(1.0);
            worst = worst.max(e);
            assert!(e < 1e-9, "state {k}, t = {t}: dx[{i}] {} vs {}", a[i], b[i]);
        }
        let accel = rng.vec(3, -2.0, 2.0);
        let (mut ua, mut ub) = ([0.0; 3], [0.0; 3]);
        eq.model_torque(t, &x, &accel, &mut ua).unwrap();
        built_in.model_torque(t, &x, &accel, &mut ub).unwrap();
        assert!(rel_err(&ua, &ub, ub.iter().fold(1.0, |s: f64, v| s.max(v.abs()))) < 1e-9);
    }
    println!("ship arm: largest relative error of the rhs {worst:.1e}");
}

#[test]
fn ch4_3d_from_expressions_matches_the_built_in() {
    let eq = StateSpacePlant::new(&specs::state_space("ch4_3d.toml")).unwrap();
    let built_in = Chapter4Plant::new(Example::ThreeD, LinearPart::Printed);
    let mut rng = Rng::new(13);
    for _ in 0..20 {
        let x = rng.vec(3, -2.0, 2.0);
        let u = rng.vec(3, -5.0, 5.0);
        let t = rng.uniform(0.0, 10.0);
        let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
        eq.rhs(t, &x, &u, &mut a);
        built_in.rhs(t, &x, &u, &mut b);
        for i in 0..3 {
            assert!(
                (a[i] - b[i]).abs() <= 1e-12 * b[i].abs().max(1.0),
                "dx[{i}]"
            );
        }
    }
    let ex = Example::ThreeD;
    assert_eq!(eq.output_matrix(), ex.d());
    assert_eq!(eq.input_matrix_at_origin(), ex.b() * ex.omega());
    assert_eq!(eq.measurement(), Measurement::Direct { dim: 3 });
    assert_eq!(eq.state_names(), names(&["r1", "r2", "r3"]));
}

#[test]
fn state_jacobian_matches_finite_differences() {
    let eq = StateSpacePlant::new(&specs::state_space("ch4_3d.toml")).unwrap();
    let (t, x, u) = (0.7, [0.3, -0.8, 1.1], [0.5, -1.0, 2.0]);
    let mut jac = DMatrix::zeros(3, 3);
    eq.state_jacobian(t, &x, &u, &mut jac).unwrap();
    let step = 1e-6;
    for j in 0..3 {
        let (mut xp, mut xm) = (x, x);
        xp[j] += step;
        xm[j] -= step;
        let (mut fp, mut fm) = ([0.0; 3], [0.0; 3]);
        eq.rhs(t, &xp, &u, &mut fp);
        eq.rhs(t, &xm, &u, &mut fm);
        for i in 0..3 {
            let fd = (fp[i] - fm[i]) / (2.0 * step);
            assert!(
                (jac[(i, j)] - fd).abs() < 1e-7,
                "J[{i}][{j}] {} vs {fd}",
                jac[(i, j)]
            );
        }
    }
}

fn chapter_4_like(outputs: &[&str]) -> StateSpaceSpec {
    StateSpaceSpec {
        name: "two".into(),
        states: names(&["r1", "r2"]),
        inputs: names(&["u"]),
        parameters: pairs(&[("k", 2.0)]),
        definitions: Vec::new(),
        dynamics: names(&["r2", "-k*r1 - r2 + u"]),
        outputs: names(outputs),
    }
}

#[test]
fn output_matrix_of_a_linear_combination() {
    let p = StateSpacePlant::new(&chapter_4_like(&["k*r1 - r2/4", "r2"])).unwrap();
    assert_eq!(
        p.output_matrix(),
        DMatrix::from_row_slice(2, 2, &[2.0, -0.25, 0.0, 1.0])
    );
    assert_eq!(
        p.input_matrix_at_origin(),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0])
    );
}

#[test]
fn unknown_symbol_is_located_and_lists_the_declared_names() {
    let mut spec = cart_pole_spec();
    spec.potential = "mp*g*pz + k*x".into();
    let e = LagrangianPlant::new(&spec).unwrap_err();
    let EquationError::UnknownSymbol {
        field,
        offset,
        len,
        name,
        declared,
        message,
    } = &e
    else {
        panic!("{e:?}")
    };
    assert_eq!(
        (field.as_str(), *offset, *len, name.as_str()),
        ("potential", 10, 1, "k")
    );
    for d in [
        "t", "x", "th", "x_dot", "th_dot", "mc", "mp", "l", "g", "px", "s", "pz",
    ] {
        assert!(
            declared.iter().any(|n| n == d),
            "{d} missing from {declared:?}"
        );
        assert!(message.contains(d));
    }
    assert!(e.to_string().starts_with("potential: at byte 10"), "{e}");
}

#[test]
fn unknown_symbol_in_a_definition_lists_every_definition() {
    let mut spec = cart_pole_spec();
    spec.definitions[0].1 = "x + l*s + zeta".into();
    let e = LagrangianPlant::new(&spec).unwrap_err();
    let EquationError::UnknownSymbol { declared, .. } = &e else {
        panic!("{e:?}")
    };
    assert_eq!((e.field(), e.span()), ("definitions.px", (10, 4)));
    // pz is resolved after px, yet it is listed.
    for d in ["px", "s", "pz"] {
        assert!(
            declared.iter().any(|n| n == d),
            "{d} missing from {declared:?}"
        );
        assert!(e.message().contains(d), "{e}");
    }
}

#[test]
fn syntax_error_offset() {
    let mut spec = cart_pole_spec();
    spec.definitions[1].1 = "sin(th))".into();
    let e = LagrangianPlant::new(&spec).unwrap_err();
    assert!(matches!(e, EquationError::Syntax { .. }), "{e:?}");
    assert_eq!((e.field(), e.span()), ("definitions.s", (7, 1)));
    let mut spec = chapter_4_like(&["r1"]);
    spec.dynamics[1] = "-k*r1 - * u".into();
    let e = StateSpacePlant::new(&spec).unwrap_err();
    assert_eq!((e.field(), e.span()), ("dynamics[1]", (8, 1)));
}

#[test]
fn definition_cycle_is_reported() {
    let mut spec = cart_pole_spec();
    spec.definitions = pairs(&[
        ("px", "x + l*s"),
        ("s", "sin(th) + 0*pz"),
        ("pz", "l*cos(th) + 0*s"),
    ])
    .into_iter()
    .map(|(k, v)| (k, v.to_owned()))
    .collect();
    let e = LagrangianPlant::new(&spec).unwrap_err();
    let EquationError::Cycle { cycle, .. } = &e else {
        panic!("{e:?}")
    };
    assert_eq!(cycle, &names(&["s", "pz", "s"]));
    assert_eq!((e.field(), e.span()), ("definitions.s", (12, 2)));
    assert!(e.message().contains("s → pz → s"), "{e}");
}

#[test]
fn non_linear_output_is_refused() {
    let e = StateSpacePlant::new(&chapter_4_like(&["r1", "r1*r2"])).unwrap_err();
    assert!(matches!(e, EquationError::NonLinearOutput { .. }), "{e:?}");
    assert_eq!(e.field(), "outputs[1]");
    assert!(e.message().contains("∂y/∂r1 depends on r2"), "{e}");
    let e = StateSpacePlant::new(&chapter_4_like(&["r1 + 1"])).unwrap_err();
    assert!(matches!(e, EquationError::NonLinearOutput { .. }), "{e:?}");
    let e = StateSpacePlant::new(&chapter_4_like(&["r1 + u"])).unwrap_err();
    assert!(e.message().contains("depends on `u`"), "{e}");
}

#[test]
fn kinetic_energy_not_quadratic_in_the_velocities_is_refused() {
    let mut spec = cart_pole_spec();
    spec.kinetic = "0.5*mc*x_dot^2 + 0.5*mp*(dt(px)^2 + dt(pz)^2) + mp*th_dot^2*x_dot".into();
    let e = LagrangianPlant::new(&spec).unwrap_err();
    assert!(matches!(e, EquationError::NotQuadratic { .. }), "{e:?}");
    assert_eq!(e.field(), "kinetic");
    assert!(e.message().contains("depends on `"), "{e}");
}

#[test]
fn misuse_is_reported_at_the_field() {
    let mut spec = cart_pole_spec();
    spec.kinetic = "0.5*mc*dt(x_dot)^2".into();
    let e = LagrangianPlant::new(&spec).unwrap_err();
    assert_eq!((e.field(), e.span()), ("kinetic", (7, 2)));
    let mut spec = cart_pole_spec();
    spec.actuated = names(&["y"]);
    assert_eq!(
        LagrangianPlant::new(&spec).unwrap_err().field(),
        "actuated[0]"
    );
    let mut spec = cart_pole_spec();
    spec.potential = "mp*g*pz*th_dot".into();
    assert_eq!(
        LagrangianPlant::new(&spec).unwrap_err().field(),
        "potential"
    );
    let mut spec = cart_pole_spec();
    spec.parameters.push(("x".into(), 1.0));
    assert_eq!(
        LagrangianPlant::new(&spec).unwrap_err().field(),
        "parameters.x"
    );
    let mut spec = cart_pole_spec();
    spec.forces = pairs(&[("th", "-sinh(th)".to_owned())]);
    let e = LagrangianPlant::new(&spec).unwrap_err();
    assert_eq!((e.field(), e.span()), ("forces.th", (1, 4)));
}
