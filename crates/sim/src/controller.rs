//! The controller of a closed loop, as one trait: everything [`crate::ClosedLoop`] needs from it.
//!
//! The loop owns the plant, the reference, the delays, the measurement noise and the running
//! maximum ‖r_t‖∞; a controller owns its state (one segment of the loop state, possibly empty),
//! its control law and the law of its state. The loop hands it the measured signals of one
//! instant as a [`ControllerInput`] and never asks which controller it drives: the adaptive
//! controller (2.72)–(2.75), PD and computed torque ([`crate::controllers`]) and a controller
//! written in another crate all plug in through [`crate::ClosedLoop::new`].
//!
//! Every method the loop calls inside a right-hand side ([`Controller::control`],
//! [`Controller::derivative`], [`Controller::stiff_jacobian`]) runs once per integrator stage:
//! implementations keep their scratch in `self` (sized in [`Controller::wire`]) and allocate
//! nothing there.

use crate::closed_loop::{LoopConfig, WiringError};
use lacs_plants::Plant;
use nalgebra::DMatrix;
use std::ops::Range;

/// What a controller sees at one instant t: the plant state, its own state and the signals the
/// loop measured from them.
#[derive(Clone, Copy)]
pub struct ControllerInput<'a> {
    /// The time t (s): the current one, or a past one when the loop evaluates the delayed
    /// control u(t − ε) or u(t − d_p) from the dense history.
    pub t: f64,
    /// The plant state at t, noise-free (the noise is in `r` and in [`LoopConfig::noise`]).
    pub x_plant: &'a [f64],
    /// The controller's own state at t (length [`Controller::state_dim`]).
    pub xc: &'a [f64],
    /// The measured tracking vector r(t) (with noise): the sliding variable (2.49) of a robot
    /// plant, the plant output of a direct one.
    pub r: &'a [f64],
    /// ‖r_t‖∞ = max(m, ‖r(t)‖∞) with m the running maximum of the accepted steps (SPEC 1).
    pub r_max: f64,
    /// The desired trajectory y_d(t) (q_ad(t) for a robot plant).
    pub y_d: &'a [f64],
    /// The plant, for a controller that uses its model ([`Plant::model_torque`]).
    pub plant: &'a dyn Plant,
    /// The loop's configuration: reference (with its derivatives), noise, Λ.
    pub config: &'a LoopConfig,
}

/// One named signal a controller contributes to a run's trajectory (`r_tilde`, `theta_hat`, …).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SignalSpec {
    /// Column prefix in `trajectory.csv` (`theta_hat` gives `theta_hat1`, `theta_hat2`, …) and
    /// the key of [`crate::Trajectory::controller_signal`].
    pub name: &'static str,
    /// The symbol of plot labels (`θ̂`).
    pub symbol: &'static str,
    /// Number of components.
    pub len: usize,
}

/// A controller of the closed loop.
///
/// The loop calls [`Controller::wire`] once, then per right-hand side [`Controller::control`]
/// at t (and at t − ε, t − d_p for the delayed controls) and [`Controller::derivative`] at t.
/// A static controller (no state) implements [`Controller::name`], [`Controller::wire`],
/// [`Controller::input_dim`] and [`Controller::control`]; everything else has a default.
pub trait Controller: Send + Sync {
    /// Short name in messages and scenario files (`adaptive`, `pd`, `computed-torque`).
    fn name(&self) -> &'static str;

    /// Checks that the controller can drive `plant` (starting from `x0_plant`, under `config`)
    /// and sizes its scratch. Called once by [`crate::ClosedLoop::new`], before the loop's own
    /// checks of the initial state, the output matrix, Λ and the reference.
    ///
    /// # Errors
    /// A [`WiringError`] saying what does not fit.
    fn wire(
        &mut self,
        plant: &dyn Plant,
        x0_plant: &[f64],
        config: &LoopConfig,
    ) -> Result<(), WiringError>;

    /// Number of control inputs u it produces (the plant's input dimension once wired).
    fn input_dim(&self) -> usize;

    /// Length of its state inside the loop state (0, the default, for a static controller).
    fn state_dim(&self) -> usize {
        0
    }

    /// Its initial state from the measured r(0) (nothing to write for a static controller).
    fn initial_state(&self, _r0: &[f64], _xc: &mut [f64]) {}

    /// The control u(t) (length [`Controller::input_dim`]) commanded at `input.t`, before any
    /// input delay. NaN entries mark a failure (e.g. a model refusing the state), which the
    /// integrator reports as divergence. Allocates nothing.
    fn control(&mut self, input: &ControllerInput<'_>, u: &mut [f64]);

    /// d/dt of its state at `input.t`, with `u_pred` the control its predictor sees: u(t), or
    /// u(t − d_p) when [`Controller::has_predictor`] and the loop carries a predictor delay
    /// (Sec 3.1). Nothing to write for a static controller (the default). Allocates nothing.
    fn derivative(&self, _input: &ControllerInput<'_>, _u_pred: &[f64], _dxc: &mut [f64]) {}

    /// Whether it has a state predictor whose control term carries the loop's predictor delay
    /// (Sec 3.1); without one (the default) the predictor delay does not apply to it.
    fn has_predictor(&self) -> bool {
        false
    }

    /// The stiff diagonal blocks of its state (ranges relative to its own state, disjoint and
    /// increasing) on which it offers a Jacobian estimate to the DDE integrator
    /// ([`lacs_dde::DdeProblem::stiff_blocks`]); none by default.
    fn stiff_blocks(&self) -> Vec<Range<usize>> {
        Vec::new()
    }

    /// The estimate of ∂(state)'/∂(state) on [`Controller::stiff_blocks`] at `input`: block after
    /// block, each row-major, `blocks` zeroed on entry
    /// ([`lacs_dde::DdeProblem::jacobian_estimate`]). Called only when it declares blocks.
    fn stiff_jacobian(&self, _input: &ControllerInput<'_>, _blocks: &mut [f64]) {}

    /// The desired dynamics A_m (n×n) of the (3.3) input form u_T = M(q)(A_m r + u), for a
    /// controller designed for ṙ = A_m r + u − f (3.4); `None` (the default): that input form
    /// does not apply to it.
    fn desired_dynamics(&self) -> Option<&DMatrix<f64>> {
        None
    }

    /// The signals it contributes to a run's trajectory, in output order (none by default).
    fn signals(&self) -> Vec<SignalSpec> {
        Vec::new()
    }

    /// The values of [`Controller::signals`] at `input`, concatenated in their order into `out`.
    fn write_signals(&self, _input: &ControllerInput<'_>, _out: &mut [f64]) {}

    /// The fastest oscillation (rad/s) of its adaptation loop at a frozen ‖r_t‖∞ = `r_max`, the
    /// frequency an explicit integrator must resolve wherever that loop is excited; `None` (the
    /// default) for a controller without one.
    fn adaptation_loop_frequency(&self, _r_max: f64) -> Option<f64> {
        None
    }
}
