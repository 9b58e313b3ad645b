//! The per-study results of `lacs reproduce`, kept under the output directory
//! (`studies/<id>.json`) and keyed by a hash of the study's inputs, so a rerun recomputes only
//! what changed and a killed run resumes where it stopped.
//!
//! The key hashes the study id, the resolution, [`SCHEMA`], the package version and a
//! fingerprint of the running executable (its bytes): a study's parameters are code, so any
//! change to them, to the numerics under them or to the toolchain builds a different binary and
//! invalidates every entry. That is coarser than per-parameter keys but never serves a stale
//! result.

use std::path::Path;
use std::sync::OnceLock;

use lacs_report::html::FigureRef;
use lacs_report::output::MarkedDir;
use serde::{Deserialize, Serialize};

use crate::claim::Claim;

/// Version of the entry format; raise it when [`Entry`] or the meaning of its fields changes.
pub const SCHEMA: u32 = 1;

/// Folder of the entries inside the output directory.
pub const FOLDER: &str = "studies";

/// One finished study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    /// Hash of the inputs ([`key`]).
    pub key: String,
    /// The study's id.
    pub id: String,
    /// Whether it ran at the reduced resolution.
    pub quick: bool,
    /// Wall time it took (s), the expected cost of the next run.
    pub seconds: f64,
    /// The study's paragraph.
    pub text: String,
    /// Its figures (SVG files next to `index.html`).
    pub figures: Vec<FigureRef>,
    /// Its claims.
    pub claims: Vec<Claim>,
}

/// FNV-1a, 64 bit: a hash whose value does not depend on the Rust release.
fn fnv1a(bytes: &[u8], mut h: u64) -> u64 {
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Offset basis of FNV-1a.
const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// The package version and a hash of the running executable's bytes (the version alone if the
/// executable cannot be read), computed once.
pub fn build_fingerprint() -> &'static str {
    static FINGERPRINT: OnceLock<String> = OnceLock::new();
    FINGERPRINT.get_or_init(|| {
        let exe = std::env::current_exe().and_then(std::fs::read);
        match exe {
            Ok(bytes) => format!(
                "{}+{:016x}",
                env!("CARGO_PKG_VERSION"),
                fnv1a(&bytes, FNV_OFFSET)
            ),
            Err(_) => env!("CARGO_PKG_VERSION").to_string(),
        }
    })
}

/// The key of study `id` at a resolution for this build.
pub fn key(id: &str, quick: bool) -> String {
    let text = format!(
        "schema {SCHEMA}; build {}; study {id}; {}",
        build_fingerprint(),
        if quick { "reduced" } else { "full" }
    );
    format!("{:016x}", fnv1a(text.as_bytes(), FNV_OFFSET))
}

/// File of study `id`'s entry, relative to the output directory.
fn entry_name(id: &str) -> String {
    format!("{FOLDER}/{id}.json")
}

/// The stored entry of study `id`, whatever its key (`None` if absent or unreadable).
pub fn load(dir: &Path, id: &str) -> Option<Entry> {
    let text = std::fs::read_to_string(dir.join(entry_name(id))).ok()?;
    serde_json::from_str::<Entry>(&text)
        .ok()
        .filter(|e| e.id == id)
}

/// The stored entry of study `id` if it is valid for `key` and all its figures are present.
pub fn load_valid(dir: &Path, id: &str, key: &str) -> Option<Entry> {
    load(dir, id)
        .filter(|e| e.key == key && e.figures.iter().all(|f| dir.join(&f.file_name).is_file()))
}

/// Stores `entry` atomically (its figures must already be written) and returns it as stored,
/// read back from its JSON: parsing a float may differ from the computed one in the last bit,
/// so a report always uses the stored values, and a resumed run reports exactly what an
/// uninterrupted one does.
pub fn store(dir: &MarkedDir, entry: &Entry) -> Result<Entry, crate::ReproduceError> {
    let json = serde_json::to_string_pretty(entry)?;
    dir.write(&entry_name(&entry.id), json.as_bytes())?;
    Ok(serde_json::from_str(&json)?)
}
