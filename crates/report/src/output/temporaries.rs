//! Temporary names (`.<name>.tmp-<pid>-<n>`), the list of this process's open temporaries, and the
//! removal of temporaries left behind by processes that were killed.
//!
//! Every temporary directory or file lacs writes is named after the process that made it. A later
//! run removes those whose process is gone ([`remove_stale`]); a process that receives SIGINT or
//! SIGTERM removes its own ([`remove_temporaries_and_exit`]).

use std::ffi::{OsStr, OsString};
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

use super::marker::MARKER_FILE;

/// Distinguishes temporaries made by one process.
static SEQUENCE: AtomicU64 = AtomicU64::new(0);

/// The temporaries this process has open. Holding the lock keeps the set, and the directories it
/// guards, from changing: commits and removals happen under it.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Suffix of a replaced output directory while its successor is moved in.
pub(crate) const OLD_SUFFIX: &str = ".old";

/// Locks the list of open temporaries (a panic elsewhere does not disable the cleanup).
pub(crate) fn live() -> MutexGuard<'static, Vec<PathBuf>> {
    LIVE.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// A fresh temporary name for `name`: `.<name>.tmp-<pid>-<n>`.
pub(crate) fn temp_name(name: &OsStr) -> OsString {
    let sequence = SEQUENCE.fetch_add(1, Ordering::Relaxed);
    let mut temp = OsString::from(".");
    temp.push(name);
    temp.push(format!(".tmp-{}-{sequence}", std::process::id()));
    temp
}

/// Removes every temporary this process has open, then exits with `code`, holding the lock so
/// that no other thread commits or starts an output meanwhile. Meant for a SIGINT/SIGTERM handler.
pub fn remove_temporaries_and_exit(code: i32) -> ! {
    let live = live();
    for path in live.iter() {
        remove(path);
    }
    std::process::exit(code)
}

/// Adds `path` to what [`remove_temporaries_and_exit`] removes: a temporary file that another
/// writer makes under a fixed name (a sweep's `.results.json.tmp`), so that SIGINT or SIGTERM
/// during its write leaves nothing behind. The path need not exist; one that does not is skipped.
pub fn remove_on_termination(path: PathBuf) {
    let mut live = live();
    if !live.contains(&path) {
        live.push(path);
    }
}

/// Removes the temporaries in `dir` left by processes that no longer run, and this process's
/// own leftovers of an earlier process with the same id (those not in `live`). Best effort: an
/// entry that cannot be removed is left for a later run.
pub(crate) fn remove_stale(dir: &Path, live: &[PathBuf]) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    let own = std::process::id();
    for entry in entries.flatten() {
        let Some(pid) = temp_pid(&entry.file_name()) else {
            continue;
        };
        let path = entry.path();
        let gone = if pid == own {
            !live.contains(&path)
        } else {
            !process_alive(pid)
        };
        if gone && is_ours(&path, dir) {
            remove(&path);
        }
    }
}

/// Removes a temporary directory or file, best effort.
pub(crate) fn remove(path: &Path) {
    if fs::symlink_metadata(path).is_ok_and(|m| m.is_dir()) {
        let _ = fs::remove_dir_all(path);
    } else {
        let _ = fs::remove_file(path);
    }
}

/// The process id in a temporary's name `.<name>.tmp-<pid>-<n>` (or `….old`), if it is one.
fn temp_pid(file_name: &OsStr) -> Option<u32> {
    let name = file_name.to_str()?;
    if !name.starts_with('.') {
        return None;
    }
    let name = name.strip_suffix(OLD_SUFFIX).unwrap_or(name);
    let (_, tail) = name.rsplit_once(".tmp-")?;
    let (pid, sequence) = tail.split_once('-')?;
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    (digits(pid) && digits(sequence))
        .then(|| pid.parse().ok())
        .flatten()
}

/// Whether a temporary named like ours really is ours: a directory holding the marker, an empty
/// directory (a process killed between creating its temporary and writing the marker into it
/// leaves one; removing it loses nothing), or a file inside a directory holding the marker.
fn is_ours(path: &Path, dir: &Path) -> bool {
    match fs::symlink_metadata(path) {
        Ok(m) if m.is_dir() => {
            is_marked(path) || fs::read_dir(path).is_ok_and(|mut e| e.next().is_none())
        }
        Ok(m) if m.is_file() => is_marked(dir),
        _ => false,
    }
}

/// Whether `path` is a real directory (not a symlink) holding the lacs marker file.
pub(crate) fn is_marked(path: &Path) -> bool {
    let is_dir = fs::symlink_metadata(path).is_ok_and(|m| m.is_dir());
    is_dir && fs::symlink_metadata(path.join(MARKER_FILE)).is_ok_and(|m| m.is_file())
}

/// Whether a process with this id exists (on Unix, `kill(pid, 0)`; elsewhere every id counts as
/// alive, so nothing is removed that might still be written).
#[cfg(unix)]
fn process_alive(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else {
        return true;
    };
    // SAFETY: signal 0 sends nothing; kill only checks that the process exists.
    let status = unsafe { libc::kill(pid, 0) };
    status == 0 || std::io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
}

/// Whether a process with this id exists (on Unix, `kill(pid, 0)`; elsewhere every id counts as
/// alive, so nothing is removed that might still be written).
#[cfg(not(unix))]
fn process_alive(_pid: u32) -> bool {
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_carry_the_process_id() {
        let own = std::process::id();
        let name = temp_name(OsStr::new("run"));
        assert_eq!(temp_pid(&name), Some(own));
        let mut old = name.clone();
        old.push(OLD_SUFFIX);
        assert_eq!(temp_pid(&old), Some(own));
        for other in [
            "run",
            ".run",
            ".run.tmp-",
            ".run.tmp-12",
            ".run.tmp-12-x",
            "a.tmp-1-2",
        ] {
            assert_eq!(temp_pid(OsStr::new(other)), None, "{other}");
        }
    }

    #[test]
    fn this_process_is_alive_and_an_unused_id_is_not() {
        assert!(process_alive(std::process::id()));
        // Above the largest id Linux hands out (2^22).
        if cfg!(target_os = "linux") {
            assert!(!process_alive(4_194_304 + 17));
        }
    }
}
