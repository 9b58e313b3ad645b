//! Output directories that appear all at once or not at all.

use std::fs;
use std::io::Write as _;
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::ReportError;

/// Name of the marker file that identifies a directory written by lacs.
pub const MARKER_FILE: &str = ".lacs-output";

/// Contents of the marker file.
pub(crate) const MARKER_TEXT: &[u8] = b"This directory was written by lacs; lacs may replace it.\n";

/// Distinguishes temporary directories made by one process.
static SEQUENCE: AtomicU64 = AtomicU64::new(0);

/// An output directory written atomically: files go into a hidden temporary sibling
/// (`.<name>.tmp-<pid>-<n>`) and `commit` renames it into place (replacing an existing directory of
/// that name only if it was created by us — it contains the marker file [`MARKER_FILE`] — else
/// error), so a failure leaves no half-written directory. Drop without commit removes the temp.
///
/// Files are flushed to disk before the rename. Replacing an existing directory takes two
/// renames (old one aside, new one in), so for a moment the name is absent; the old directory is
/// deleted only after the new one is in place, and put back if that second rename fails.
#[derive(Debug)]
pub struct OutputDir {
    /// Where the directory ends up.
    final_path: PathBuf,
    /// The hidden sibling written into until `commit`.
    temp_path: PathBuf,
    /// Set by `commit`, so `Drop` leaves the (renamed) directory alone.
    committed: bool,
}

impl OutputDir {
    /// Starts an output directory that `commit` will place at `final_path`, creating
    /// `final_path`'s parent directories if needed. Nothing appears at `final_path` yet.
    pub fn create(final_path: &Path) -> Result<Self, ReportError> {
        let name = match final_path.components().next_back() {
            Some(Component::Normal(name)) => name.to_owned(),
            _ => {
                return Err(ReportError::NoDirectoryName {
                    path: final_path.to_owned(),
                });
            }
        };
        let parent = match final_path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
            _ => PathBuf::from("."),
        };
        fs::create_dir_all(&parent)
            .map_err(|e| ReportError::io("creating directory", &parent, e))?;
        let sequence = SEQUENCE.fetch_add(1, Ordering::Relaxed);
        let mut temp_name = std::ffi::OsString::from(".");
        temp_name.push(&name);
        temp_name.push(format!(".tmp-{}-{sequence}", std::process::id()));
        let temp_path = parent.join(temp_name);
        if is_ours(&temp_path) {
            // Left behind by an earlier process that had the same id and was killed.
            fs::remove_dir_all(&temp_path)
                .map_err(|e| ReportError::io("removing stale directory", &temp_path, e))?;
        }
        fs::create_dir(&temp_path)
            .map_err(|e| ReportError::io("creating directory", &temp_path, e))?;
        let dir = Self {
            final_path: final_path.to_owned(),
            temp_path,
            committed: false,
        };
        // From here on, an error drops `dir`, which removes the temporary directory.
        write_synced(&dir.temp_path.join(MARKER_FILE), MARKER_TEXT)?;
        Ok(dir)
    }

    /// The temporary directory files are written into until `commit`.
    pub fn path(&self) -> &Path {
        &self.temp_path
    }

    /// Writes `bytes` to the file `name` (a relative path; missing subdirectories are created),
    /// replacing it if it exists. `..`, absolute paths and the marker's name are refused.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<(), ReportError> {
        let relative = Path::new(name);
        let plain = !name.is_empty()
            && relative
                .components()
                .all(|c| matches!(c, Component::Normal(_)))
            && relative != Path::new(MARKER_FILE);
        if !plain {
            return Err(ReportError::InvalidFileName {
                name: name.to_owned(),
            });
        }
        let path = self.temp_path.join(relative);
        if let Some(parent) = path.parent() {
            fs::create_dir_all(parent)
                .map_err(|e| ReportError::io("creating directory", parent, e))?;
        }
        write_synced(&path, bytes)
    }

    /// Moves the directory to its final path and returns that path. An existing directory there
    /// is replaced only if it carries the lacs marker; anything else is an error
    /// ([`ReportError::NotOurs`]) and the new output is discarded. An error while deleting the
    /// replaced directory (named in the error) comes after the new output is already in place.
    pub fn commit(mut self) -> Result<PathBuf, ReportError> {
        let final_path = self.final_path.clone();
        match fs::symlink_metadata(&final_path) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                rename(&self.temp_path, &final_path)?;
            }
            Err(e) => return Err(ReportError::io("inspecting", &final_path, e)),
            Ok(_) if !is_ours(&final_path) => {
                return Err(ReportError::NotOurs { path: final_path });
            }
            Ok(_) => {
                let mut old_name = self
                    .temp_path
                    .file_name()
                    .map(std::ffi::OsStr::to_owned)
                    .unwrap_or_default();
                old_name.push(".old");
                let old = self.temp_path.with_file_name(old_name);
                rename(&final_path, &old)?;
                if let Err(e) = rename(&self.temp_path, &final_path) {
                    // Put the previous output back; the new one is removed by Drop.
                    let _ = fs::rename(&old, &final_path);
                    return Err(e);
                }
                self.committed = true;
                fs::remove_dir_all(&old)
                    .map_err(|e| ReportError::io("removing previous output", &old, e))?;
            }
        }
        self.committed = true;
        sync_parent(&final_path);
        Ok(final_path)
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            // Best effort: Drop cannot report an error.
            let _ = fs::remove_dir_all(&self.temp_path);
        }
    }
}

/// Whether `path` is a real directory (not a symlink) holding the lacs marker file.
pub(crate) fn is_ours(path: &Path) -> bool {
    let is_dir = fs::symlink_metadata(path).is_ok_and(|m| m.is_dir());
    is_dir && fs::symlink_metadata(path.join(MARKER_FILE)).is_ok_and(|m| m.is_file())
}

/// Writes a file and flushes it to disk.
pub(crate) fn write_synced(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    let mut file = fs::File::create(path).map_err(|e| ReportError::io("creating", path, e))?;
    file.write_all(bytes)
        .map_err(|e| ReportError::io("writing", path, e))?;
    file.sync_all()
        .map_err(|e| ReportError::io("flushing", path, e))
}

/// Renames `from` to `to`, with both paths in the error.
pub(crate) fn rename(from: &Path, to: &Path) -> Result<(), ReportError> {
    fs::rename(from, to).map_err(|e| {
        ReportError::io(
            "renaming into place",
            format!("{} -> {}", from.display(), to.display()),
            e,
        )
    })
}

/// Flushes the directory entry of `path` (best effort: not every platform can open a directory).
fn sync_parent(path: &Path) {
    if let Some(parent) = path.parent() {
        let parent = if parent.as_os_str().is_empty() {
            Path::new(".")
        } else {
            parent
        };
        if let Ok(dir) = fs::File::open(parent) {
            let _ = dir.sync_all();
        }
    }
}
