//! `lacs`: the filtered adaptive controller of *Stability and robustness of adaptive controllers
//! for underactuated Lagrangian systems and robotic networks* — a state predictor (2.72),
//! projection-based fast adaptation (2.74)–(2.75) and a low-pass filter on the control (2.73) —
//! on plants it knows nothing about, with input delays, as delay-differential equations.
//!
//! This crate is the library front door: a scenario (a preset or a TOML file, with every
//! parameter of the plant in it) goes in, a run record comes out. The command-line tool `lacs`
//! calls the same functions.
//!
//! # Run a preset
//!
//! ```
//! let sc = lacs::load("ship-sine", &["simulation.horizon_s=1".into()])?;
//! let record = lacs::run(&sc)?;
//! assert_eq!(record.outcome().status(), "completed");
//! println!("RMSD% per joint: {:?}", record.metrics.rmsd_pct);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Change a parameter
//!
//! Any key of the scenario file can be overridden as `key.path=value`, the plant's physical
//! parameters included (`lacs scenario show ship-sine` lists them); a validated [`Scenario`] can
//! also be changed field by field.
//!
//! ```
//! let heavy = lacs::load(
//!     "ship-sine",
//!     &["plant.arm.m_e=8.0".into(), "simulation.horizon_s=0.5".into()],
//! )?;
//! let mut fast = heavy.clone();
//! fast.controller.gamma = 1e7;
//! assert_ne!(heavy.plant, lacs::load("ship-sine", &[])?.plant);
//! assert!(lacs::run(&fast)?.outcome().is_completed());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Write a plant in Rust
//!
//! Implement [`Plant`]: a state, a right-hand side driven by the control that reaches the plant,
//! and what the controller may measure. Here a pendulum m l² θ̈ = −m g l sin θ − c θ̇ + u, its
//! angle tracked by the adaptive controller of a preset:
//!
//! ```
//! use lacs::{Channel, Measurement, Plant, PlantSpec};
//!
//! #[derive(Debug, Clone)]
//! struct Pendulum { m: f64, l: f64, c: f64 }
//!
//! impl Plant for Pendulum {
//!     fn name(&self) -> &str { "pendulum" }
//!     fn state_dim(&self) -> usize { 2 }
//!     fn input_dim(&self) -> usize { 1 }
//!     fn state_names(&self) -> Vec<String> { vec!["theta_rad".into(), "theta_dot_rad_s".into()] }
//!     fn measurement(&self) -> Measurement {
//!         Measurement::Lagrangian { channels: vec![Channel::Position { q: 0, qd: 1 }] }
//!     }
//!     fn rhs(&self, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
//!         let ml2 = self.m * self.l * self.l;
//!         dx[0] = x[1];
//!         dx[1] = (u[0] - self.m * 9.81 * self.l * x[0].sin() - self.c * x[1]) / ml2;
//!     }
//! }
//!
//! let mut sc = lacs::load("ship-step", &["simulation.horizon_s=2".into()])?;
//! sc.plant = PlantSpec::from_plant("pendulum", Pendulum { m: 1.0, l: 0.5, c: 0.1 });
//! sc.initial_state = vec![0.0, 0.0];
//! sc.controller.a_m = lacs::DMatrix::from_element(1, 1, -5.0);
//! sc.controller.a_sp = None; // the default −0.1 √Γ I, of the new size
//! sc.controller.lambda = vec![2.0];
//! sc.controller.theta0 = vec![0.0];
//! sc.controller.sigma0 = vec![0.0];
//! sc.reference = lacs::Reference::constant(&[1.0]);
//! sc.input_delay_s = 0.0;
//! let record = lacs::run(&sc)?;
//! let theta = record.result.trajectory.y[0].last().copied().unwrap();
//! assert!((theta - 1.0).abs() < 0.05, "θ(2 s) = {theta}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! A plant can also be written without Rust, from its energies (`model = "lagrangian"`) or as
//! ẋ = f(t, x, u) (`model = "state-space"`) in a scenario file: see `docs/scenario.md` and
//! `examples/`.
//!
//! # Search a critical delay
//!
//! The largest input delay for which the response stays inside a bound over the horizon (the
//! criterion of Sec 2.5.5), by a coarse scan and bisection:
//!
//! ```
//! let sc = lacs::load("ch4-3d", &[])?;
//! let opts = lacs::CriticalDelayOptions {
//!     d_max: 0.1,
//!     scan_intervals: 5,
//!     tol: 5e-3,
//!     bound: 100.0,
//!     horizon: 5.0,
//!     ..Default::default()
//! };
//! let cd = lacs::critical_delay(&sc, &opts)?;
//! assert!(cd.critical_delay_s > 0.02 && cd.critical_delay_s < 0.1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub use lacs_analysis::critical_delay::{CriticalDelay, CriticalDelayError, CriticalDelayOptions};
pub use lacs_analysis::{
    OutcomeSummary, RunMetrics, RunRecord, bounded_pockets, critical_delay, critical_delay_report,
    run,
};
pub use lacs_plants::inspect::Inspection;
pub use lacs_plants::{Channel, Measurement, Plant};
pub use lacs_scenario::catalog::{CATALOG, PlantModel, PlantSpec};
pub use lacs_scenario::{
    BuildError, ControllerKind, CustomController, Scenario, ScenarioError, load, parse,
};
pub use lacs_sim::{Controller, Outcome, Reference, Signal, SimOptions, Trajectory};
/// Matrices of the scenario (A_m, A_sp, ω).
pub use nalgebra::DMatrix;
