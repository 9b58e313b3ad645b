//! The ship arm's generated M(q), h(q, q̇) leave closed-loop results where the multibody
//! algorithms put them, to within the integrator's tolerance, on loops that do not amplify
//! rounding: PD in high sea (Sec 2.5.1), 20 s at the presets' rtol 1e-6 / atol 1e-8. (The
//! adaptive presets at Γ = 10⁶ amplify any rounding difference: a 10⁻⁶ relative change of rtol
//! moves their θ̂ as far as the change of dynamics does, so they are compared through the
//! reproduce claims instead.)

use lacs_plants::ship_arm::ShipArm;
use lacs_plants::{Measurement, Plant};
use lacs_sim::{
    Baseline, BaselineKind, ClosedLoop, InputForm, LoopConfig, Reference, Signal, SimOptions,
    Stats, simulate,
};

/// The ship arm with its right-hand side from the multibody algorithms.
struct Multibody(ShipArm);

impl Plant for Multibody {
    fn name(&self) -> &str {
        self.0.name()
    }
    fn state_dim(&self) -> usize {
        self.0.state_dim()
    }
    fn input_dim(&self) -> usize {
        self.0.input_dim()
    }
    fn state_names(&self) -> Vec<String> {
        self.0.state_names()
    }
    fn measurement(&self) -> Measurement {
        self.0.measurement()
    }
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.0.rhs_multibody(t, x, u, dx);
    }
}

fn pd_run(plant: Box<dyn Plant>) -> (Vec<Vec<f64>>, Stats) {
    let x0 = ShipArm::paper().initial_state([0.5; 3]);
    let baseline = Baseline {
        kind: BaselineKind::Pd,
        kp: vec![400.0; 3],
        kd: vec![80.0; 3],
    };
    let sine = |phase| Signal::Sine {
        amplitude: 1.0,
        freq: 0.4,
        phase,
        offset: 0.0,
    };
    let config = LoopConfig {
        input_delay_s: 0.0,
        predictor_delay_s: 0.0,
        lambda: vec![2.0; 3],
        output_matrix: None,
        reference: Reference {
            channels: vec![sine(0.0), sine(0.0), sine(std::f64::consts::FRAC_PI_2)],
        },
        noise: None,
        input_form: InputForm::Torque,
    };
    let mut cl = ClosedLoop::new(plant, x0, baseline.controller(), config).unwrap();
    let opts = SimOptions {
        t_end: 20.0,
        dt_out: 0.01,
        rtol: 1e-6,
        atol: 1e-8,
        h_max: 0.005,
        divergence_bound: 10.0,
        ..SimOptions::default()
    };
    let res = simulate(&mut cl, &opts);
    assert!(res.diverged_at_s().is_none());
    (res.trajectory.plant, res.stats)
}

#[test]
fn pd_in_high_sea_matches_the_multibody_plant_within_the_tolerance() {
    let (fast, fast_stats) = pd_run(Box::new(ShipArm::paper()));
    let (reference, ref_stats) = pd_run(Box::new(Multibody(ShipArm::paper())));
    assert_eq!(fast[0].len(), 2001);
    let mut worst: f64 = 0.0;
    for (a, b) in fast.iter().zip(&reference) {
        for (x, y) in a.iter().zip(b) {
            worst = worst.max((x - y).abs() / (1.0 + y.abs()));
        }
    }
    eprintln!(
        "largest relative difference {worst:e}; steps {} / {} accepted, {} / {} rejected",
        fast_stats.accepted, ref_stats.accepted, fast_stats.rejected, ref_stats.rejected
    );
    // The two runs must agree to within the integrator's relative tolerance.
    assert!(worst < 1e-6, "largest relative difference {worst:e}");
    // The ship moves and the arm tracks: the comparison is not of two resting states.
    let roll = &reference[3];
    let ptp = roll.iter().cloned().fold(f64::MIN, f64::max)
        - roll.iter().cloned().fold(f64::MAX, f64::min);
    assert!(ptp > 0.3, "roll peak-to-peak {ptp} rad");
}
