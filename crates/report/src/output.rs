//! Output directories: written atomically ([`OutputDir`]) or file by file ([`MarkedDir`]), marked
//! with a `.lacs-output` file that lists what lacs wrote, so that lacs never replaces a file it did
//! not write, and named temporaries that a later run removes if their process was killed.

mod marked_dir;
mod marker;
mod temporaries;

use std::fs;
use std::io::Write as _;
use std::path::{Component, Path, PathBuf};

use crate::ReportError;

pub use marked_dir::MarkedDir;
pub use marker::MARKER_FILE;
pub use temporaries::{remove_on_termination, remove_temporaries_and_exit};

/// An output directory written atomically: files go into a hidden temporary sibling
/// (`.<name>.tmp-<pid>-<n>`) and `commit` renames it into place, so a failure leaves no
/// half-written directory. Drop without commit removes the temporary; so does SIGINT/SIGTERM when
/// the program calls [`remove_temporaries_and_exit`] from its handler, and a temporary left by a
/// killed process is removed by the next `create` in the same parent directory.
///
/// An existing directory at the target is replaced only if it carries the marker [`MARKER_FILE`]
/// and holds nothing but the files its marker lists: a file someone added makes `commit` fail
/// ([`ReportError::ForeignFiles`]) and leaves everything as it was.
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
    /// `final_path`'s parent directories if needed and removing temporaries of killed processes
    /// found beside it. Nothing appears at `final_path` yet.
    pub fn create(final_path: &Path) -> Result<Self, ReportError> {
        let name = match final_path.components().next_back() {
            Some(Component::Normal(name)) => name.to_owned(),
            _ => {
                return Err(ReportError::NoDirectoryName {
                    path: final_path.to_owned(),
                });
            }
        };
        let parent = parent_of(final_path);
        fs::create_dir_all(&parent)
            .map_err(|e| ReportError::io("creating directory", &parent, e))?;
        let temp_path = parent.join(temporaries::temp_name(&name));
        {
            let mut live = temporaries::live();
            temporaries::remove_stale(&parent, &live);
            fs::create_dir(&temp_path)
                .map_err(|e| ReportError::io("creating directory", &temp_path, e))?;
            live.push(temp_path.clone());
        }
        let dir = Self {
            final_path: final_path.to_owned(),
            temp_path,
            committed: false,
        };
        // From here on, an error drops `dir`, which removes the temporary directory.
        write_synced(
            &dir.temp_path.join(MARKER_FILE),
            marker::render(&Default::default()).as_bytes(),
        )?;
        Ok(dir)
    }

    /// The temporary directory files are written into until `commit`. Files placed here directly
    /// (e.g. streamed) count as written by lacs, like those given to [`OutputDir::write`].
    pub fn path(&self) -> &Path {
        &self.temp_path
    }

    /// Writes `bytes` to the file `name` (a relative path; missing subdirectories are created),
    /// replacing it if it exists. `..`, absolute paths, line breaks and the marker's name are
    /// refused.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<(), ReportError> {
        let path = self.temp_path.join(checked_name(name)?);
        // Under the lock, so that a signal handler removing the temporary waits for this write
        // instead of racing it (which could re-create the directory it just removed).
        let _live = temporaries::live();
        if let Some(parent) = path.parent() {
            fs::create_dir_all(parent)
                .map_err(|e| ReportError::io("creating directory", parent, e))?;
        }
        write_synced(&path, bytes)
    }

    /// Lists every file of the directory in its marker, then moves the directory to its final
    /// path and returns that path. An existing directory there is replaced only if it carries the
    /// lacs marker ([`ReportError::NotOurs`] otherwise) and holds only files that marker lists
    /// ([`ReportError::ForeignFiles`] otherwise); on either error the new output is discarded and
    /// the old one left untouched. An error while deleting the replaced directory (named in the
    /// error) comes after the new output is already in place.
    pub fn commit(mut self) -> Result<PathBuf, ReportError> {
        let files = marker::files_under(&self.temp_path)?;
        write_synced(
            &self.temp_path.join(MARKER_FILE),
            marker::render(&files).as_bytes(),
        )?;
        let final_path = self.final_path.clone();
        let mut live = temporaries::live();
        let replaced = match fs::symlink_metadata(&final_path) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                rename(&self.temp_path, &final_path)?;
                None
            }
            Err(e) => return Err(ReportError::io("inspecting", &final_path, e)),
            Ok(_) if !temporaries::is_marked(&final_path) => {
                return Err(ReportError::NotOurs { path: final_path });
            }
            Ok(_) => {
                temporaries::remove_stale(&final_path, &live);
                let foreign = marker::foreign_entries(&final_path)?;
                if !foreign.is_empty() {
                    return Err(ReportError::ForeignFiles {
                        path: final_path,
                        files: foreign,
                    });
                }
                let mut old_name = self.temp_path.as_os_str().to_owned();
                old_name.push(temporaries::OLD_SUFFIX);
                let old = PathBuf::from(old_name);
                rename(&final_path, &old)?;
                if let Err(e) = rename(&self.temp_path, &final_path) {
                    // Put the previous output back; the new one is removed by Drop.
                    let _ = fs::rename(&old, &final_path);
                    return Err(e);
                }
                Some(old)
            }
        };
        self.committed = true;
        live.retain(|p| p != &self.temp_path);
        if let Some(old) = replaced {
            fs::remove_dir_all(&old)
                .map_err(|e| ReportError::io("removing previous output", &old, e))?;
        }
        sync_parent(&final_path);
        Ok(final_path)
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            let mut live = temporaries::live();
            // Best effort: Drop cannot report an error.
            let _ = fs::remove_dir_all(&self.temp_path);
            live.retain(|p| p != &self.temp_path);
        }
    }
}

/// The directory `path` is in (`.` for a bare name).
fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
        _ => PathBuf::from("."),
    }
}

/// `name` as a path inside an output directory, if it is a plain relative path that is not the
/// marker and has no line break (the marker lists one name per line).
fn checked_name(name: &str) -> Result<&Path, ReportError> {
    let relative = Path::new(name);
    let plain = !name.is_empty()
        && !name.contains(['\n', '\r'])
        && relative
            .components()
            .all(|c| matches!(c, Component::Normal(_)))
        && relative != Path::new(MARKER_FILE);
    if plain {
        Ok(relative)
    } else {
        Err(ReportError::InvalidFileName {
            name: name.to_owned(),
        })
    }
}

/// Writes a file and flushes it to disk.
fn write_synced(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    let mut file = fs::File::create(path).map_err(|e| ReportError::io("creating", path, e))?;
    file.write_all(bytes)
        .map_err(|e| ReportError::io("writing", path, e))?;
    file.sync_all()
        .map_err(|e| ReportError::io("flushing", path, e))
}

/// Renames `from` to `to`, with both paths in the error.
fn rename(from: &Path, to: &Path) -> Result<(), ReportError> {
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
