//! Memory budgets: what a run, a critical-delay search, a sweep or a graph will hold, estimated
//! from the validated input before anything is allocated, so an input that passes validation
//! but would exhaust memory (a horizon of 10⁶ s at 5 ms output, a noise hold of 10⁻³²⁰ s, a
//! 10¹²-point scan) is refused with the estimate instead of aborting the process.
//!
//! The estimates are upper-bound-style counts of the large buffers, each one named: output rows
//! (the solver's solution, 8 bytes per state component and row, and the recorded trajectory, its
//! copy and its CSV text, about 40 bytes per trajectory column and row; none for `lacs run`,
//! which streams them to disk, see [`streamed_run`]), the dense delay history (5 coefficients
//! per component for every step inside the longest delay, up to the history's limit
//! [`lacs_sim::history_limit`], at which a run stops), the noise hold boundaries (one breakpoint per
//! hold), scan and grid points. `docs/bad-input.md` documents the default budget.

use crate::critical_delay::{CriticalDelayOptions, DelayRun, OUTPUT_SAMPLES};
use crate::sweep::MetricSpec;
use lacs_dde::DdeProblem as _;
use lacs_scenario::{BuildError, Scenario};
use lacs_sim::ClosedLoop;

/// The default memory budget (bytes): 2 GB, a hundred times what the largest preset run
/// needs.
pub const DEFAULT_MAX_BYTES: f64 = 2e9;

/// Bytes per column of the recorded trajectory and output row: the trajectory (8), the copy
/// the CSV writer holds (8) and about 24 characters of CSV text.
const BYTES_PER_ROW_VALUE: f64 = 40.0;
/// Bytes per state component (and the time and output grid) of the solver's solution per output
/// row.
const BYTES_PER_SOLUTION_VALUE: f64 = 8.0;
/// Bytes per noise hold boundary (one breakpoint).
const BYTES_PER_BREAKPOINT: f64 = 8.0;
/// Bytes per grid point of a sweep besides its runs: its result row and bookkeeping.
const BYTES_PER_SWEEP_POINT: f64 = 512.0;
/// Bytes per node² of a graph: the dense adjacency, degree and Laplacian matrices and their
/// eigen-decomposition workspace.
const BYTES_PER_GRAPH_ENTRY: f64 = 64.0;

/// The number of runs a critical-delay search or a sweep holds at once: the threads of the
/// pool it runs in.
pub fn threads() -> usize {
    rayon::current_num_threads()
}

/// One large buffer of an estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    /// What is counted, e.g. `output rows (horizon / dt_out)`.
    pub what: String,
    /// How many.
    pub count: f64,
    /// Bytes it takes.
    pub bytes: f64,
}

/// The memory an input needs, as a list of its large buffers.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Estimate {
    /// The buffers.
    pub items: Vec<Item>,
}

impl Estimate {
    /// Adds `count` items of `bytes_each` bytes, described by `what`.
    fn add(&mut self, what: impl Into<String>, count: f64, bytes_each: f64) {
        self.items.push(Item {
            what: what.into(),
            count,
            bytes: count * bytes_each,
        });
    }

    /// The total (bytes; `inf` when a count overflows).
    pub fn bytes(&self) -> f64 {
        self.items.iter().map(|i| i.bytes).sum()
    }

    /// Every item of `other`, each multiplied by `factor` and prefixed by `label`.
    fn add_scaled(&mut self, other: &Estimate, factor: f64, label: &str) {
        for i in &other.items {
            self.items.push(Item {
                what: format!("{label}{}", i.what),
                count: i.count * factor,
                bytes: i.bytes * factor,
            });
        }
    }

    /// Refuses the estimate when it exceeds `max_bytes`, with every item in the message.
    ///
    /// # Errors
    /// [`OverBudget`] with this estimate and the budget.
    pub fn check(self, max_bytes: f64) -> Result<(), OverBudget> {
        if self.bytes().is_nan() || self.bytes() > max_bytes {
            return Err(OverBudget {
                estimate: self,
                max_bytes,
            });
        }
        Ok(())
    }
}

/// An input whose estimated memory exceeds the budget.
#[derive(Debug, Clone, PartialEq)]
pub struct OverBudget {
    /// The estimate.
    pub estimate: Estimate,
    /// The budget (bytes).
    pub max_bytes: f64,
}

/// A byte count with a decimal unit (`25.6 GB`).
pub fn human_bytes(b: f64) -> String {
    if !b.is_finite() {
        return "an uncountable amount".into();
    }
    let units = [("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)];
    match units.iter().find(|(_, u)| b >= *u) {
        Some((name, u)) => format!("{:.1} {name}", b / u),
        None => format!("{b:.0} B"),
    }
}

impl std::fmt::Display for OverBudget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let total = self.estimate.bytes();
        if total.is_finite() {
            write!(f, "needs about {} of memory", human_bytes(total))?;
        } else {
            write!(f, "needs more memory than can be counted")?;
        }
        write!(
            f,
            ", over the budget of {}, for",
            human_bytes(self.max_bytes)
        )?;
        let mut items: Vec<&Item> = self.estimate.items.iter().collect();
        items.sort_by(|a, b| b.bytes.total_cmp(&a.bytes));
        for i in items {
            write!(f, " {} {:.3e} ({});", i.what, i.count, human_bytes(i.bytes))?;
        }
        write!(
            f,
            " shorten the horizon or coarsen the grid, or raise the budget with --max-memory GB"
        )
    }
}

impl std::error::Error for OverBudget {}

/// The estimate of one simulation of `sc` (see the module doc).
///
/// # Errors
/// The [`BuildError`] when the scenario's loop cannot be built (its dimension is needed).
pub fn run(sc: &Scenario) -> Result<Estimate, BuildError> {
    let cl = sc.build_loop()?;
    let dim = cl.dim() as f64;
    let s = &sc.simulation;
    let mut e = Estimate::default();
    e.add(
        "output rows (horizon / dt_out)",
        (s.t_end / s.dt_out).floor() + 1.0,
        BYTES_PER_SOLUTION_VALUE * (dim + 2.0)
            + BYTES_PER_ROW_VALUE * trajectory_columns(&cl) as f64,
    );
    let delay = sc.input_delay_s.max(sc.predictor_delay_s);
    if delay > 0.0 {
        // Every accepted step inside the longest delay stays in the history; the steps can be
        // far shorter than h_max or the noise hold (a collapsing or diverging loop), so the
        // bound is the history's own limit, at which the run stops.
        let limit = lacs_sim::history_limit(cl.dim());
        e.add(
            "delay-history steps (at most, the history limit)",
            limit as f64,
            lacs_dde::history_bytes(cl.dim(), limit) / limit as f64,
        );
    }
    if let Some(n) = &sc.noise {
        e.add(
            "noise holds (horizon / hold)",
            (s.t_end / n.hold_s).floor(),
            BYTES_PER_BREAKPOINT,
        );
    }
    Ok(e)
}

/// Drawable points a figure series keeps when streamed: every point up to the thinning
/// threshold of the figures (4000), and at most first/lowest/highest/last per pixel column
/// (4 × 900) above it.
const FIGURE_POINTS_PER_SERIES: f64 = 4000.0;
/// Bytes per kept figure point (x and y).
const BYTES_PER_FIGURE_POINT: f64 = 16.0;
/// Bytes of the write buffers of a streamed run: 64 kB for `trajectory.csv` and, for
/// `trajectory.mat`, 8 kB per column.
const CSV_BUFFER_BYTES: f64 = 65_536.0;
/// See [`CSV_BUFFER_BYTES`].
const MAT_BUFFER_BYTES_PER_COLUMN: f64 = 8_192.0;
/// Characters of one CSV value and its separator, at most (`-1.2345678901234567e-300,`).
pub const CSV_BYTES_PER_VALUE: f64 = 25.0;

/// The estimate of `lacs run` of `sc`, which streams its rows to disk
/// (`lacs_reproduce::streamed`): the delay history and the noise holds as for [`run`], the
/// figures' thinned copies and the write buffers, but no output rows, whatever the horizon.
/// `mat`: also `trajectory.mat` (one spill buffer per column).
///
/// # Errors
/// As [`run`].
pub fn streamed_run(sc: &Scenario, mat: bool) -> Result<Estimate, BuildError> {
    let cl = sc.build_loop()?;
    let mut e = run(sc)?;
    e.items.retain(|i| !i.what.starts_with("output rows"));
    let signals: usize = cl.controller().signals().iter().map(|s| s.len).sum();
    let series = 2 * cl.output_dim() + cl.input_dim() + signals;
    e.add(
        "figure points (thinned, per series)",
        FIGURE_POINTS_PER_SERIES * series as f64,
        BYTES_PER_FIGURE_POINT,
    );
    let columns = trajectory_columns(&cl) as f64;
    e.add(
        "write buffers",
        1.0,
        CSV_BUFFER_BYTES
            + if mat {
                MAT_BUFFER_BYTES_PER_COLUMN * columns
            } else {
                0.0
            },
    );
    Ok(e)
}

/// The disk space `lacs run` of `sc` writes for its trajectory: `trajectory.csv` at most
/// [`CSV_BYTES_PER_VALUE`] per value, and `trajectory.mat` (when `mat`) 8 bytes per value,
/// plus as much again for its spill files while it is assembled. Figures and `metrics.json`
/// are bounded (a few MB) and not counted.
///
/// # Errors
/// As [`run`].
pub fn streamed_run_disk(sc: &Scenario, mat: bool) -> Result<Estimate, BuildError> {
    let cl = sc.build_loop()?;
    let s = &sc.simulation;
    let rows = (s.t_end / s.dt_out).floor() + 1.0;
    let columns = trajectory_columns(&cl) as f64;
    let mut e = Estimate::default();
    e.add(
        "trajectory.csv (rows × columns)",
        rows * columns,
        CSV_BYTES_PER_VALUE,
    );
    if mat {
        e.add("trajectory.mat and its spill files", rows * columns, 16.0);
    }
    Ok(e)
}

/// The columns of the trajectory a run of `cl` records (and writes to `trajectory.csv`): the
/// time, the plant state, r, y, y_d, u, the controller's signals and the running maximum of
/// ‖r‖∞.
pub fn trajectory_columns(cl: &ClosedLoop) -> usize {
    let signals: usize = cl.controller().signals().iter().map(|s| s.len).sum();
    1 + cl.plant_range().len() + cl.r_dim() + 2 * cl.output_dim() + cl.input_dim() + signals + 1
}

/// The estimate of a critical-delay search of `sc`: its scan, and one run at the largest
/// delay per thread (`threads` run at once).
///
/// # Errors
/// As [`run`].
pub fn critical_delay(
    sc: &Scenario,
    options: &CriticalDelayOptions,
    threads: usize,
) -> Result<Estimate, BuildError> {
    let mut one = sc.clone();
    one.input_delay_s = options.d_max;
    one.simulation.t_end = options.horizon;
    one.simulation.dt_out = options.horizon / OUTPUT_SAMPLES as f64;
    let mut e = Estimate::default();
    e.add(
        "scan points (--scan + 1)",
        options.scan_intervals as f64 + 1.0,
        (std::mem::size_of::<DelayRun>() + 2 * std::mem::size_of::<f64>()) as f64,
    );
    let per_run = run(&one)?;
    e.add_scaled(
        &per_run,
        threads as f64,
        &format!("{threads} concurrent runs: "),
    );
    Ok(e)
}

/// The estimate of one sweep point of `sc` under `metric`. Its critical-delay search and its
/// run (at the metric's horizon when one is given) happen one after the other, so the larger
/// of the two counts.
///
/// # Errors
/// As [`run`].
pub fn sweep_point(sc: &Scenario, metric: &MetricSpec) -> Result<Estimate, BuildError> {
    let mut worst = Estimate::default();
    if let Some(cd) = &metric.critical_delay {
        worst = critical_delay(sc, cd, 1)?;
    }
    if metric.metrics.iter().any(|m| m.is_run_metric()) {
        let mut sc = sc.clone();
        if let Some(h) = metric.run_horizon_s {
            sc.simulation.t_end = h;
        }
        let e = run(&sc)?;
        if e.bytes().is_nan() || e.bytes() > worst.bytes() {
            worst = e;
        }
    }
    Ok(worst)
}

/// The estimate of a sweep of `points` grid points, each as `per_point` estimates one, with
/// `threads` points at once.
pub fn sweep(points: f64, per_point: &Estimate, threads: usize) -> Estimate {
    let mut e = Estimate::default();
    e.add("sweep grid points", points, BYTES_PER_SWEEP_POINT);
    e.add_scaled(
        per_point,
        threads as f64,
        &format!("{threads} concurrent points: "),
    );
    e
}

/// The estimate of one network run: its graph and its output rows. Each row holds the
/// solution (8 bytes per state component) and the recorded q, r and u of every arm with their
/// copy and CSV text (40 bytes per column); those columns are fewer than the states, so 40
/// bytes per state component bound them.
///
/// The graph is estimated first: when it alone exceeds `max_bytes` the loop (as large as the
/// graph) is not built.
///
/// # Errors
/// The [`NetworkError`](lacs_network::NetworkError) when the loop cannot be built (its
/// dimension is needed).
pub fn network_run(
    sc: &lacs_network::NetworkScenario,
    max_bytes: f64,
) -> Result<Estimate, lacs_network::NetworkError> {
    let mut e = graph(sc.graph.nodes());
    if e.bytes().is_nan() || e.bytes() > max_bytes {
        return Ok(e);
    }
    let dim = lacs_network::build_network_loop(sc)?.dim() as f64;
    let s = &sc.simulation;
    e.add(
        "output rows (horizon / dt)",
        (s.horizon_s / s.dt_s).floor() + 1.0,
        (BYTES_PER_SOLUTION_VALUE + BYTES_PER_ROW_VALUE) * (dim + 1.0),
    );
    Ok(e)
}

/// The estimate of a graph of `nodes` nodes (its dense matrices).
pub fn graph(nodes: usize) -> Estimate {
    let mut e = Estimate::default();
    let n = nodes as f64;
    e.add(
        "graph matrix entries (nodes²)",
        n * n,
        BYTES_PER_GRAPH_ENTRY,
    );
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use lacs_scenario::presets::{NETWORK_PRESETS, PRESETS};

    fn preset(name: &str, set: &[&str]) -> Scenario {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        lacs_scenario::load(name, &set).unwrap()
    }

    fn item<'a>(e: &'a Estimate, what: &str) -> &'a Item {
        e.items.iter().find(|i| i.what.starts_with(what)).unwrap()
    }

    #[test]
    fn every_preset_fits_a_tenth_of_the_default_budget() {
        for p in PRESETS {
            let e = run(&preset(p.name, &[])).unwrap();
            assert!(
                e.bytes() < DEFAULT_MAX_BYTES / 10.0,
                "{}: {}",
                p.name,
                human_bytes(e.bytes())
            );
        }
        for p in NETWORK_PRESETS {
            let sc = lacs_scenario::load_network(p.name, &[]).unwrap();
            let e = network_run(&sc, DEFAULT_MAX_BYTES).unwrap();
            assert!(e.bytes() < DEFAULT_MAX_BYTES / 100.0, "{}", p.name);
        }
    }

    #[test]
    fn output_rows_follow_horizon_over_dt_out() {
        let short = run(&preset("ch4-3d", &["simulation.horizon_s=1"])).unwrap();
        let long = run(&preset("ch4-3d", &["simulation.horizon_s=1000"])).unwrap();
        let rows = |e: &Estimate| item(e, "output rows").count;
        assert_eq!(rows(&short), 1.0 / 0.005 + 1.0);
        assert_eq!(rows(&long), 1000.0 / 0.005 + 1.0);
        let row_bytes = |e: &Estimate| item(e, "output rows").bytes;
        assert!(row_bytes(&long) > 900.0 * row_bytes(&short));
        let refused = run(&preset("ch4-3d", &["simulation.horizon_s=1e6"]))
            .unwrap()
            .check(DEFAULT_MAX_BYTES)
            .unwrap_err();
        let msg = refused.to_string();
        assert!(
            msg.contains("output rows (horizon / dt_out) 2.000e8"),
            "{msg}"
        );
        assert!(msg.contains("over the budget of 2.0 GB"), "{msg}");
    }

    /// `lacs run` streams its rows: its memory estimate has no output rows and does not grow
    /// with the horizon, while its disk estimate does.
    #[test]
    fn a_streamed_run_counts_rows_on_disk_not_in_memory() {
        for mat in [false, true] {
            let short = streamed_run(&preset("ch4-3d", &["simulation.horizon_s=1"]), mat).unwrap();
            let long = streamed_run(&preset("ch4-3d", &["simulation.horizon_s=1e6"]), mat).unwrap();
            assert!(
                long.items
                    .iter()
                    .all(|i| !i.what.starts_with("output rows"))
            );
            assert_eq!(short.bytes(), long.bytes());
            assert!(long.check(DEFAULT_MAX_BYTES).is_ok());
            let disk = |h: &str| {
                streamed_run_disk(
                    &preset("ch4-3d", &[&format!("simulation.horizon_s={h}")]),
                    mat,
                )
                .unwrap()
                .bytes()
            };
            let cl = preset("ch4-3d", &[]).build_loop().unwrap();
            let values = (1000.0f64 / 0.005 + 1.0) * trajectory_columns(&cl) as f64;
            let per_value = if mat {
                CSV_BYTES_PER_VALUE + 16.0
            } else {
                CSV_BYTES_PER_VALUE
            };
            assert_eq!(disk("1000"), values * per_value);
            assert!(disk("1e6") > 900.0 * disk("1000"));
        }
    }

    #[test]
    fn trajectory_columns_are_those_a_run_records() {
        for name in ["ch4-3d", "ship-sine", "ship-sine-delay-noise"] {
            let sc = preset(name, &["simulation.horizon_s=0.01"]);
            let tr = crate::run(&sc).unwrap().result.trajectory;
            let recorded = 2
                + [&tr.plant, &tr.r, &tr.y, &tr.y_d, &tr.u]
                    .iter()
                    .map(|c| c.len())
                    .sum::<usize>()
                + tr.controller.iter().map(|s| s.columns.len()).sum::<usize>();
            let cl = sc.build_loop().unwrap();
            assert_eq!(trajectory_columns(&cl), recorded, "{name}");
        }
    }

    #[test]
    fn network_rows_bound_the_recorded_columns() {
        let mut sc = lacs_scenario::load_network("net-sync", &[]).unwrap();
        sc.simulation.horizon_s = 0.01;
        let dim = lacs_network::build_network_loop(&sc).unwrap().dim();
        let run = lacs_network::run_network(&sc).unwrap().run;
        let recorded = 1
            + run.q_d.len()
            + [&run.q, &run.r, &run.u]
                .iter()
                .map(|arms| arms.iter().map(|a| a.len()).sum::<usize>())
                .sum::<usize>();
        assert!(recorded <= dim + 1, "{recorded} columns, {dim} states");
        let e = network_run(&sc, DEFAULT_MAX_BYTES).unwrap();
        assert_eq!(
            item(&e, "output rows").count,
            (0.01f64 / sc.simulation.dt_s).floor() + 1.0
        );
        let sc = lacs_scenario::load_network("net-sync", &[]).unwrap();
        let only_graph = network_run(&sc, 1.0).unwrap();
        assert_eq!(
            only_graph.items.len(),
            1,
            "over budget on the graph alone: no loop built"
        );
    }

    #[test]
    fn delay_history_and_noise_holds_are_counted() {
        let e = run(&preset("ship-sine-delay-noise", &[])).unwrap();
        let cl = preset("ship-sine-delay-noise", &[]).build_loop().unwrap();
        let limit = lacs_sim::history_limit(cl.dim());
        assert_eq!(item(&e, "delay-history").count, limit as f64);
        assert!(item(&e, "delay-history").bytes <= lacs_sim::MAX_HISTORY_BYTES);
        assert_eq!(item(&e, "noise holds").count, (20.0f64 / 0.01).floor());
        let tiny = run(&preset("ship-sine-delay-noise", &["noise.hold_s=5e-324"])).unwrap();
        let msg = tiny.check(DEFAULT_MAX_BYTES).unwrap_err().to_string();
        assert!(
            msg.starts_with("needs more memory than can be counted, over"),
            "{msg}"
        );
        let without = run(&preset("ship-sine", &[])).unwrap();
        assert!(without.items.iter().all(|i| !i.what.starts_with("noise")));
        assert!(without.items.iter().all(|i| !i.what.starts_with("delay")));
    }

    /// The history estimate bounds what the solver holds, measured as the steps it held (not
    /// the process's memory), on runs whose steps collapse far below h_max and the noise hold:
    /// a 10⁻⁴ s hold that diverges, and a run stopped at the history's limit. The estimate is
    /// within a small factor of the history's memory when the history fills up.
    #[test]
    fn history_estimate_bounds_the_steps_held() {
        for set in [
            vec!["noise.hold_s=1e-4", "simulation.horizon_s=0.3"],
            vec!["noise.hold_s=1e-5", "simulation.horizon_s=0.3"],
        ] {
            let sc = preset("ship-sine-delay-noise", &set);
            let dim = sc.build_loop().unwrap().dim();
            let estimate = item(&run(&sc).unwrap(), "delay-history").clone();
            let record = crate::run(&sc).unwrap();
            let held = record.result.stats.peak_history_steps;
            let held_bytes = lacs_dde::history_bytes(dim, held);
            assert!(
                estimate.count >= held as f64 && estimate.bytes >= held_bytes,
                "{set:?}: estimate {} steps ({}), held {held} ({})",
                estimate.count,
                human_bytes(estimate.bytes),
                human_bytes(held_bytes)
            );
            // Far more steps than delay / min(h_max, hold), the old estimate.
            assert!(held > 10 * 501, "{set:?}: {held} steps");
            if held + 1 >= estimate.count as usize {
                assert_eq!(
                    record.outcome().status(),
                    "history-limit-reached",
                    "{set:?}"
                );
                assert!(estimate.bytes <= 2.0 * held_bytes, "{set:?}");
            }
        }
    }

    #[test]
    fn critical_delay_counts_its_scan_and_concurrent_runs() {
        let sc = preset("ch4-3d", &[]);
        let options = CriticalDelayOptions {
            scan_intervals: 1_000_000_000_000,
            ..Default::default()
        };
        let one = critical_delay(&sc, &options, 1).unwrap();
        let four = critical_delay(&sc, &options, 4).unwrap();
        assert_eq!(item(&one, "scan points").count, 1e12 + 1.0);
        assert!(one.clone().check(DEFAULT_MAX_BYTES).is_err());
        let runs = |e: &Estimate| e.bytes() - item(e, "scan points").bytes;
        assert!((runs(&four) - 4.0 * runs(&one)).abs() < 1e-6 * runs(&four));
        let default = critical_delay(&sc, &CriticalDelayOptions::default(), 4).unwrap();
        assert!(default.check(DEFAULT_MAX_BYTES).is_ok());
    }

    #[test]
    fn graphs_and_sweep_grids_are_counted() {
        assert!(graph(1_000_000).check(DEFAULT_MAX_BYTES).is_err());
        assert!(graph(100).check(DEFAULT_MAX_BYTES).is_ok());
        let point = run(&preset("ch4-3d", &[])).unwrap();
        assert!(sweep(1e3, &point, 2).check(DEFAULT_MAX_BYTES).is_ok());
        let big = sweep(1e14, &point, 2);
        assert_eq!(item(&big, "sweep grid points").count, 1e14);
        assert!(big.check(DEFAULT_MAX_BYTES).is_err());
    }

    #[test]
    fn a_sweep_point_counts_the_larger_of_its_search_and_its_run() {
        use crate::sweep::Metric;
        let sc = preset("ch4-3d", &[]);
        let cd = CriticalDelayOptions::default();
        let both =
            |h| MetricSpec::new(&[Metric::CriticalDelay, Metric::Rmsd], cd.clone(), h).unwrap();
        let search = critical_delay(&sc, &cd, 1).unwrap().bytes();
        let mut long = sc.clone();
        long.simulation.t_end = 1e6;
        let long_run = run(&long).unwrap().bytes();
        assert!(long_run > search);
        assert_eq!(
            sweep_point(&sc, &both(Some(1e6))).unwrap().bytes(),
            long_run
        );
        let short = sweep_point(&sc, &both(Some(1e-3))).unwrap().bytes();
        assert_eq!(short, search, "a short run: the search is the larger");
        let only_run = MetricSpec::new(&[Metric::Rmsd], cd, None).unwrap();
        assert_eq!(
            sweep_point(&sc, &only_run).unwrap().bytes(),
            run(&sc).unwrap().bytes()
        );
    }

    #[test]
    fn byte_counts_read_with_decimal_units() {
        assert_eq!(human_bytes(999.0), "999 B");
        assert_eq!(human_bytes(2.56e10), "25.6 GB");
        assert_eq!(human_bytes(f64::INFINITY), "an uncountable amount");
        let nan = Estimate {
            items: vec![Item {
                what: "x".into(),
                count: f64::NAN,
                bytes: f64::NAN,
            }],
        };
        assert!(
            nan.check(f64::INFINITY).is_err(),
            "NaN is never under budget"
        );
    }
}
