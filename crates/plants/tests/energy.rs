//! Passive motion (no damping, no forcing, no control) conserves the mechanical energy
//! T + U_gravity + U_platform (springs, buoyancy): relative drift ≤ 1e-8 over 10 s at tight
//! tolerances, for every model — the rover with its no-side-slip constraint included (the
//! constraint force does no work) and URDF arms on each platform.

mod common;

use common::{PlantOde, Rng, integrate};
use lacs_plants::Plant;
use lacs_plants::fixed_arm::FixedArm;
use lacs_plants::inspect::Energy;
use lacs_plants::rover::{Rover, RoverParams, RoverPlatform};
use lacs_plants::ship_arm::{ShipArm, ShipArmParams};
use lacs_plants::ship_arms::{ShipArms, ShipArmsParams, ShipParams};
use lacs_plants::urdf_arm::{Platform, UrdfArm};

const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/arm3.urdf");

/// Largest |E(t) − E(0)| / (|T| + |U_g| + |U_p|)(0) over a 10 s passive run from x0.
fn drift<P: Plant>(plant: &P, energy: impl Fn(&[f64]) -> Energy, x0: Vec<f64>) -> f64 {
    let e0 = energy(&x0);
    assert!(e0.kinetic > 0.0);
    let mut ode = PlantOde::passive(plant, x0);
    let sol = integrate(&mut ode, 10.0, 0.05, 1e-12, 1e-12);
    assert!((sol.t_final - 10.0).abs() < 1e-12);
    (0..sol.t.len())
        .map(|k| (energy(sol.state(k)).total() - e0.total()).abs() / e0.magnitude())
        .fold(0.0, f64::max)
}

/// A random state: arm angles in ±1.5 rad, ship/platform coordinates small, rates ±0.8.
fn random_state(rng: &mut Rng, n_arm: usize, n_platform: usize, n_rates: usize) -> Vec<f64> {
    let mut x = rng.vec(n_arm, -1.5, 1.5);
    x.extend(rng.vec(n_platform, -0.2, 0.2));
    x.extend(rng.vec(n_rates, -0.8, 0.8));
    x
}

fn check(name: &str, d: f64) {
    println!("{name}: relative energy drift {d:.2e}");
    assert!(d <= 1e-8, "{name}: relative energy drift {d:e}");
}

#[test]
fn passive_ship_arm_conserves_energy() {
    let plant = ShipArm::new(ShipArmParams {
        ship: ShipParams::sec_2_5().passive(),
        ..ShipArmParams::sec_2_5()
    })
    .unwrap();
    let x0 = random_state(&mut Rng::new(1), 3, 3, 6);
    check("ship-arm", drift(&plant, |x| plant.energy(x).unwrap(), x0));
}

#[test]
fn passive_ship_with_four_arms_conserves_energy() {
    let mut p = ShipArmsParams::table_6_1();
    p.ship = p.ship.passive();
    let plant = ShipArms::new(p).unwrap();
    let x0 = random_state(&mut Rng::new(2), 12, 3, 15);
    check(
        "ship-4arms",
        drift(&plant, |x| plant.energy(x).unwrap(), x0),
    );
}

#[test]
fn passive_fixed_arm_conserves_energy() {
    let plant = FixedArm::paper();
    let x0 = random_state(&mut Rng::new(3), 3, 0, 3);
    check("fixed-arm", drift(&plant, |x| plant.energy(x).unwrap(), x0));
}

#[test]
fn passive_rover_with_no_side_slip_conserves_energy() {
    let plant = Rover::new(RoverParams {
        platform: RoverPlatform::sec_2_6().passive(),
        ..RoverParams::sec_2_6()
    })
    .unwrap();
    // [q1, q2, phi_p, phi_h, x_v, y_v | q1', q2', phi_p', s, phi_h'].
    let x0 = random_state(&mut Rng::new(4), 2, 4, 5);
    check("rover", drift(&plant, |x| plant.energy(x).unwrap(), x0));
}

#[test]
fn passive_urdf_arms_on_each_platform_conserve_energy() {
    let platforms = [
        Platform::Fixed,
        Platform::Ship {
            ship: ShipParams::sec_2_5().passive(),
            d_a: 3.0,
        },
        Platform::Rover(RoverPlatform::sec_2_6().passive()),
    ];
    for (k, platform) in platforms.iter().enumerate() {
        let plant = UrdfArm::from_file(URDF, platform, 9.81).unwrap();
        let (np, nr) = match platform {
            Platform::Fixed => (0, 3),
            Platform::Ship { .. } => (3, 6),
            Platform::Rover(_) => (4, 6),
        };
        let x0 = random_state(&mut Rng::new(10 + k as u64), 3, np, nr);
        assert_eq!(x0.len(), plant.state_dim());
        check(
            plant.name(),
            drift(&plant, |x| plant.energy(x).unwrap(), x0),
        );
    }
}
