//! The filtered adaptive controller (2.72)–(2.75) / (4.69)–(4.72) of `lacs-control` as a loop
//! controller: its state is [r̂ | θ̂ | σ̂ | filter states], its stiff blocks are θ̂ and σ̂ (the
//! projection Jacobians of (2.74)–(2.75)), its signals are r̃, θ̂ and σ̂.

use crate::closed_loop::{LoopConfig, WiringError};
use crate::controller::{Controller, ControllerInput, SignalSpec};
use lacs_control::adaptive::AdaptiveController;
use lacs_plants::Plant;
use nalgebra::DMatrix;
use std::ops::Range;

/// Name of the prediction error r̃ = r̂ − r in a trajectory ([`crate::Trajectory::controller_signal`]).
pub const R_TILDE: &str = "r_tilde";
/// Name of the estimate θ̂ in a trajectory.
pub const THETA_HAT: &str = "theta_hat";
/// Name of the estimate σ̂ in a trajectory.
pub const SIGMA_HAT: &str = "sigma_hat";

// The inherent methods of `AdaptiveController` are called by path (`AdaptiveController::f`),
// which resolves to them rather than to the trait methods of the same name.
impl Controller for AdaptiveController {
    fn name(&self) -> &'static str {
        "adaptive"
    }

    /// r of the plant has the controller's n entries and the plant takes its m inputs.
    fn wire(
        &mut self,
        plant: &dyn Plant,
        _x0_plant: &[f64],
        _config: &LoopConfig,
    ) -> Result<(), WiringError> {
        let n = plant.measurement().r_dim();
        if self.n() != n {
            return Err(WiringError(format!(
                "controller works on r of length {}, the plant measures {n}",
                self.n()
            )));
        }
        if self.m() != plant.input_dim() {
            return Err(WiringError(format!(
                "controller has {} inputs, the plant {} takes {}",
                self.m(),
                plant.name(),
                plant.input_dim()
            )));
        }
        Ok(())
    }

    fn input_dim(&self) -> usize {
        self.m()
    }

    fn state_dim(&self) -> usize {
        AdaptiveController::state_dim(self)
    }

    /// r̂(0) = r(0), θ̂(0) = θ̂0, σ̂(0) = σ̂0, filter states 0.
    fn initial_state(&self, r0: &[f64], xc: &mut [f64]) {
        AdaptiveController::initial_state(self, r0, xc);
    }

    /// u = C(s)[−(θ̂ ‖r_t‖∞ + σ̂ + K_d y_d)] (2.73)/(4.69), or the model-reference form.
    fn control(&mut self, input: &ControllerInput<'_>, u: &mut [f64]) {
        AdaptiveController::control(self, input.xc, input.r_max, input.y_d, u);
    }

    /// Predictor (2.72), adaptive laws (2.74)–(2.75) and filters (2.73).
    fn derivative(&self, input: &ControllerInput<'_>, u_pred: &[f64], dxc: &mut [f64]) {
        AdaptiveController::derivative(
            self,
            input.xc,
            input.r,
            input.r_max,
            u_pred,
            input.y_d,
            dxc,
        );
    }

    fn has_predictor(&self) -> bool {
        true
    }

    /// θ̂ and σ̂: inside a projection band their radial eigenvalue −2Γ yᵀx / (2εx_b − ε²) reaches
    /// −10⁵…−10⁶ s⁻¹ at Γ = 10⁶, which is what holds an explicit method's steps; everything else
    /// in the loop is slow enough for explicit stages.
    fn stiff_blocks(&self) -> Vec<Range<usize>> {
        let (n, m) = (self.n(), self.m());
        vec![n..n + m, n + m..n + 2 * m]
    }

    /// ∂θ̂'/∂θ̂ and ∂σ̂'/∂σ̂ of (2.74)–(2.75) at the current r̃ and ‖r_t‖∞
    /// ([`AdaptiveController::estimate_jacobian`]).
    fn stiff_jacobian(&self, input: &ControllerInput<'_>, blocks: &mut [f64]) {
        let m = self.m();
        let (d_theta, d_sigma) = blocks.split_at_mut(m * m);
        self.estimate_jacobian(input.xc, input.r, input.r_max, d_theta, d_sigma);
    }

    fn desired_dynamics(&self) -> Option<&DMatrix<f64>> {
        Some(&self.params().a_m)
    }

    /// r̃ (n), θ̂ (m), σ̂ (m).
    fn signals(&self) -> Vec<SignalSpec> {
        let (n, m) = (self.n(), self.m());
        vec![
            SignalSpec {
                name: R_TILDE,
                symbol: "r̃",
                len: n,
            },
            SignalSpec {
                name: THETA_HAT,
                symbol: "θ̂",
                len: m,
            },
            SignalSpec {
                name: SIGMA_HAT,
                symbol: "σ̂",
                len: m,
            },
        ]
    }

    fn write_signals(&self, input: &ControllerInput<'_>, out: &mut [f64]) {
        let (n, m) = (self.n(), self.m());
        let (r_tilde, rest) = out.split_at_mut(n);
        let (theta, sigma) = rest.split_at_mut(m);
        self.prediction_error(input.xc, input.r, r_tilde);
        theta.copy_from_slice(self.theta_hat(input.xc));
        sigma.copy_from_slice(self.sigma_hat(input.xc));
    }

    /// The ringing of the predictor–adaptation loop (2.72), (2.74)–(2.75)
    /// ([`AdaptiveController::adaptation_loop_frequency`]).
    fn adaptation_loop_frequency(&self, r_max: f64) -> Option<f64> {
        AdaptiveController::adaptation_loop_frequency(self, r_max)
    }
}
