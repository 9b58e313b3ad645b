//! The memory budget of this invocation (`--max-memory GB`, default 2 GB): every command that
//! runs something checks the estimate of [`lacs_analysis::budget`] against it first, and an
//! input over it is refused (exit code 2) with the estimate. `lacs run` streams its trajectory to
//! disk, so its files are checked against a disk budget too (`--max-disk GB`, default 20 GB).

use lacs_analysis::budget::{DEFAULT_MAX_BYTES, Estimate};
use std::sync::OnceLock;

/// The budget in bytes, set once from the command line.
static MAX_BYTES: OnceLock<f64> = OnceLock::new();

/// Sets the budget from `--max-memory` (GB; `inf` lifts it).
pub fn set(gb: f64) -> anyhow::Result<()> {
    if gb.is_nan() || gb <= 0.0 {
        anyhow::bail!(
            "--max-memory must be a positive number of GB (inf lifts the limit), got {gb:?}"
        );
    }
    let _ = MAX_BYTES.set(gb * 1e9);
    Ok(())
}

/// The disk budget in bytes, set once from the command line.
static MAX_DISK_BYTES: OnceLock<f64> = OnceLock::new();

/// The default disk budget (GB).
const DEFAULT_MAX_DISK_GB: f64 = 20.0;

/// Sets the disk budget from `--max-disk` (GB; `inf` lifts it).
pub fn set_disk(gb: f64) -> anyhow::Result<()> {
    if gb.is_nan() || gb <= 0.0 {
        anyhow::bail!(
            "--max-disk must be a positive number of GB (inf lifts the limit), got {gb:?}"
        );
    }
    let _ = MAX_DISK_BYTES.set(gb * 1e9);
    Ok(())
}

/// Refuses `estimate` of the files a command writes when it exceeds the disk budget; `what`
/// names the input.
pub fn check_disk(what: &str, estimate: Estimate) -> anyhow::Result<()> {
    let max = *MAX_DISK_BYTES.get().unwrap_or(&(DEFAULT_MAX_DISK_GB * 1e9));
    let total = estimate.bytes();
    if total.is_nan() || total > max {
        let items: Vec<String> = estimate
            .items
            .iter()
            .map(|i| {
                format!(
                    "{} {:.3e} ({})",
                    i.what,
                    i.count,
                    lacs_analysis::budget::human_bytes(i.bytes)
                )
            })
            .collect();
        anyhow::bail!(
            "{what}: would write about {} to disk, over the disk budget of {}, for {}; shorten \
             the horizon or coarsen the output step (simulation.dt_out_s), or raise the budget \
             with --max-disk GB",
            lacs_analysis::budget::human_bytes(total),
            lacs_analysis::budget::human_bytes(max),
            items.join("; ")
        );
    }
    Ok(())
}

/// The budget in bytes.
pub fn max_bytes() -> f64 {
    *MAX_BYTES.get().unwrap_or(&DEFAULT_MAX_BYTES)
}

/// Refuses `estimate` when it exceeds the budget; `what` names the input (`lacs run ch4-3d`).
pub fn check(what: &str, estimate: Estimate) -> anyhow::Result<()> {
    estimate
        .check(max_bytes())
        .map_err(|e| anyhow::anyhow!("{what}: {e}"))
}
