//! The memory budget of this invocation (`--max-memory GB`, default 2 GB): every command that
//! runs something checks the estimate of [`lacs_analysis::budget`] against it first, and an
//! input over it is refused (exit code 2) with the estimate.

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
