//! A controller written outside `lacs-sim`, through the public [`Controller`] trait only: a
//! proportional–integral law on the sliding variable r = ė + Λ e (2.49) of the fixed-base arm
//! (Sec 3.1). Its integral action removes the gravity offset that PD leaves
//! (`pd_settles_at_the_gravity_offset` in `baselines.rs`), and its integral state appears in
//! the trajectory under the name it declares.

use lacs_plants::Plant;
use lacs_plants::fixed_arm::FixedArm;
use lacs_sim::{
    ClosedLoop, Controller, ControllerInput, InputForm, LoopConfig, Outcome, Reference, SignalSpec,
    SimOptions, WiringError, simulate,
};

/// u = −k r − k_i z with z' = r: one gain pair for every channel, state z (one per channel).
struct ProportionalIntegral {
    k: f64,
    k_i: f64,
    n: usize,
}

impl Controller for ProportionalIntegral {
    fn name(&self) -> &'static str {
        "pi"
    }

    fn wire(&mut self, plant: &dyn Plant, _: &[f64], _: &LoopConfig) -> Result<(), WiringError> {
        self.n = plant.input_dim();
        if plant.measurement().r_dim() != self.n {
            return Err(WiringError("one input per channel".into()));
        }
        Ok(())
    }

    fn input_dim(&self) -> usize {
        self.n
    }

    fn state_dim(&self) -> usize {
        self.n
    }

    fn control(&mut self, input: &ControllerInput<'_>, u: &mut [f64]) {
        for ((ui, r), z) in u.iter_mut().zip(input.r).zip(input.xc) {
            *ui = -self.k * r - self.k_i * z;
        }
    }

    fn derivative(&self, input: &ControllerInput<'_>, _u_pred: &[f64], dxc: &mut [f64]) {
        dxc.copy_from_slice(input.r);
    }

    fn signals(&self) -> Vec<SignalSpec> {
        vec![SignalSpec {
            name: "r_integral",
            symbol: "∫r",
            len: self.n,
        }]
    }

    fn write_signals(&self, input: &ControllerInput<'_>, out: &mut [f64]) {
        out.copy_from_slice(input.xc);
    }
}

/// The fixed arm from rest towards q_d = (1, 1, 1) rad under u = −k r − k_i z for 30 s.
fn final_errors_and_integral(k_i: f64) -> (Vec<f64>, Vec<f64>) {
    let plant = FixedArm::paper();
    let x0 = plant.initial_state([0.0; 3]);
    let config = LoopConfig {
        input_delay_s: 0.0,
        predictor_delay_s: 0.0,
        lambda: vec![2.0; 3],
        output_matrix: None,
        reference: Reference::constant(&[1.0; 3]),
        noise: None,
        input_form: InputForm::Torque,
    };
    let controller = ProportionalIntegral {
        k: 200.0,
        k_i,
        n: 0,
    };
    let mut cl = ClosedLoop::new(Box::new(plant), x0, Box::new(controller), config).unwrap();
    assert_eq!(cl.controller_range().len(), 3);
    let opts = SimOptions {
        t_end: 30.0,
        divergence_bound: 10.0,
        ..SimOptions::default()
    };
    let res = simulate(&mut cl, &opts);
    assert!(matches!(res.outcome, Outcome::Completed));
    let tr = &res.trajectory;
    let last = tr.t.len() - 1;
    let z = tr.controller_signal("r_integral").unwrap();
    assert_eq!((z.symbol, z.columns.len()), ("∫r", 3));
    (
        (0..3).map(|i| tr.y[i][last] - 1.0).collect(),
        z.columns.iter().map(|c| c[last]).collect(),
    )
}

/// With k = 200 and Λ = 2 the proportional part alone is PD with K_d = 200, K_p = 400: it stops
/// short of q_d by G/K_p on the pitch joints. With the integral every joint reaches q_d, and the
/// integral holds the gravity torque: k_i z = −G, not 0.
#[test]
fn an_outside_pi_controller_removes_the_gravity_offset_of_the_fixed_arm() {
    let (e_p, _) = final_errors_and_integral(0.0);
    assert!(e_p.iter().any(|e| e.abs() > 1e-3), "P only: {e_p:?}");
    let (e_pi, z) = final_errors_and_integral(100.0);
    for (i, e) in e_pi.iter().enumerate() {
        assert!(e.abs() < 1e-4, "joint {i}: final error {e} rad");
    }
    assert!(z.iter().any(|z| z.abs() > 1e-2), "integral {z:?}");
}
