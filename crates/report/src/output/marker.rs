//! The `.lacs-output` marker: which files of a directory lacs wrote, so that lacs replaces those
//! and never a file someone else put there.
//!
//! The marker is plain text: a fixed first line, then one relative path per line (sorted, `/` as
//! the separator). A marker without that first line (an empty file, or one from an older lacs)
//! lists nothing, so every other file of its directory counts as foreign.

use std::collections::BTreeSet;
use std::fs;
use std::path::Path;

use crate::ReportError;

/// Name of the marker file that identifies a directory written by lacs.
pub const MARKER_FILE: &str = ".lacs-output";

/// First line of a marker that lists its directory's files.
const HEADER: &str =
    "lacs output directory: lacs may replace the files listed below and no others.";

/// The marker's text for `files`.
pub(crate) fn render(files: &BTreeSet<String>) -> String {
    let mut text = String::from(HEADER);
    text.push('\n');
    for f in files {
        text.push_str(f);
        text.push('\n');
    }
    text
}

/// The files listed by the marker of `dir` (empty when it has no list).
pub(crate) fn read(dir: &Path) -> Result<BTreeSet<String>, ReportError> {
    let path = dir.join(MARKER_FILE);
    let bytes = fs::read(&path).map_err(|e| ReportError::io("reading", &path, e))?;
    let text = String::from_utf8_lossy(&bytes);
    let mut lines = text.lines();
    if lines.next() != Some(HEADER) {
        return Ok(BTreeSet::new());
    }
    Ok(lines.filter(|l| !l.is_empty()).map(str::to_owned).collect())
}

/// Every file under `dir` (relative, `/`-separated, sorted), except the marker itself. Symbolic
/// links are listed, not followed.
pub(crate) fn files_under(dir: &Path) -> Result<BTreeSet<String>, ReportError> {
    let mut found = BTreeSet::new();
    walk(dir, "", &mut found, &mut |_| {})?;
    found.remove(MARKER_FILE);
    Ok(found)
}

/// The entries under `dir` that its marker does not list: files, and directories that are empty
/// or hold only such entries (reported once, by the directory's name).
pub(crate) fn foreign_entries(dir: &Path) -> Result<Vec<String>, ReportError> {
    let listed = read(dir)?;
    let mut files = BTreeSet::new();
    let mut empty_dirs = Vec::new();
    walk(dir, "", &mut files, &mut |d| empty_dirs.push(d))?;
    files.remove(MARKER_FILE);
    let mut foreign: Vec<String> = files.difference(&listed).cloned().collect();
    foreign.extend(empty_dirs.into_iter().map(|d| format!("{d}/")));
    foreign.sort();
    Ok(foreign)
}

/// Collects the non-directory entries under `dir` into `found` (prefixed by `prefix`) and tells
/// `empty` of every empty subdirectory.
fn walk(
    dir: &Path,
    prefix: &str,
    found: &mut BTreeSet<String>,
    empty: &mut dyn FnMut(String),
) -> Result<(), ReportError> {
    let entries = fs::read_dir(dir).map_err(|e| ReportError::io("listing", dir, e))?;
    for entry in entries {
        let entry = entry.map_err(|e| ReportError::io("listing", dir, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let relative = if prefix.is_empty() {
            name
        } else {
            format!("{prefix}/{name}")
        };
        let kind = entry
            .file_type()
            .map_err(|e| ReportError::io("inspecting", entry.path(), e))?;
        if kind.is_dir() {
            let before = found.len();
            let mut saw_empty = false;
            walk(&entry.path(), &relative, found, &mut |d| {
                saw_empty = true;
                empty(d);
            })?;
            if found.len() == before && !saw_empty {
                empty(relative);
            }
        } else {
            found.insert(relative);
        }
    }
    Ok(())
}
