//! Analyses of simulated closed loops: performance metrics, delay margins by simulation, and
//! parallel, resumable, shardable parameter sweeps of both.

pub mod budget;
pub mod chapter2_bounds;
pub mod columns;
pub mod critical_delay;
pub mod dde_reports;
pub mod dde_spectrum;
pub mod free_response;
pub mod linearize;
pub mod lti_margin;
pub mod metrics;
pub mod pade_bound;
pub mod pade_report;
pub mod run;
pub mod scalar_l1;
pub mod sweep;

pub use critical_delay::{
    CriticalDelay, CriticalDelayOptions, bounded_pockets, critical_delay, critical_delay_report,
};
pub use metrics::{MetricsAccumulator, RunMetrics, run_metrics};
pub use run::{
    DelaySummary, IntegratorSummary, NetworkSummary, OutcomeSummary, RunRecord, RunSummary,
    StreamedRecord, network_summary, run, run_streaming,
};
pub use sweep::{
    Metric, MetricSpec, Param, Progress, RunOptions, Shard, Sweep, SweepError, SweepReport,
    SweepSpec, merge,
};
