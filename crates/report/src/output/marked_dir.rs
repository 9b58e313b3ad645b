//! A marked output directory written file by file: each file appears atomically, and the marker
//! lists it before it appears, so a run that is stopped part-way leaves complete files only and
//! the next run can go on where it stopped.

use std::collections::BTreeSet;
use std::ffi::OsStr;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::{OutputDir, checked_name, marker, rename, temporaries, write_synced};
use crate::ReportError;
use marker::MARKER_FILE;

/// An output directory that carries the lacs marker and is updated one file at a time (for work
/// that is resumed, like a reproduction written study by study). Files already there are kept;
/// [`MarkedDir::write`] replaces a file only if lacs wrote it.
#[derive(Debug)]
pub struct MarkedDir {
    /// The directory.
    path: PathBuf,
    /// The files its marker lists.
    files: Mutex<BTreeSet<String>>,
}

impl MarkedDir {
    /// Opens the marked directory `path`, creating it (atomically, with an empty marker) if it
    /// does not exist, and removes temporaries of killed processes inside it. A directory without
    /// the marker is refused ([`ReportError::NotOurs`]).
    pub fn open(path: &Path) -> Result<Self, ReportError> {
        match fs::symlink_metadata(path) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                OutputDir::create(path)?.commit()?;
            }
            Err(e) => return Err(ReportError::io("inspecting", path, e)),
            Ok(_) if !temporaries::is_marked(path) => {
                return Err(ReportError::NotOurs {
                    path: path.to_owned(),
                });
            }
            Ok(_) => {}
        }
        temporaries::remove_stale(path, &temporaries::live());
        Ok(Self {
            path: path.to_owned(),
            files: Mutex::new(marker::read(path)?),
        })
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Whether the marker lists `name` (a file lacs wrote here, complete since it was renamed
    /// into place whole).
    pub fn contains(&self, name: &str) -> bool {
        self.lock().contains(name)
    }

    /// Writes `bytes` to the file `name` (a relative path, checked like [`OutputDir::write`])
    /// atomically: the marker is updated first, then the bytes go into a temporary that is renamed
    /// over the target. A file of that name that the marker does not list is someone else's and is
    /// refused ([`ReportError::ForeignFiles`]).
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<(), ReportError> {
        let relative = checked_name(name)?;
        let target = self.path.join(relative);
        let mut files = self.lock();
        if !files.contains(name) {
            if fs::symlink_metadata(&target).is_ok() {
                return Err(ReportError::ForeignFiles {
                    path: self.path.clone(),
                    files: vec![name.to_owned()],
                });
            }
            files.insert(name.to_owned());
            let text = marker::render(&files);
            if let Err(e) = self.replace(
                OsStr::new(MARKER_FILE),
                &self.path.join(MARKER_FILE),
                text.as_bytes(),
            ) {
                files.remove(name);
                return Err(e);
            }
        }
        if let Some(parent) = target.parent() {
            fs::create_dir_all(parent)
                .map_err(|e| ReportError::io("creating directory", parent, e))?;
        }
        let leaf = relative.file_name().unwrap_or(OsStr::new("file"));
        self.replace(leaf, &target, bytes)
    }

    /// Writes `bytes` into a temporary at the top of the directory named after `leaf`, then
    /// renames it to `target`, holding the lock of the process's temporaries throughout so that
    /// a signal handler waits for the rename instead of leaving the temporary behind.
    fn replace(&self, leaf: &OsStr, target: &Path, bytes: &[u8]) -> Result<(), ReportError> {
        let temp = self.path.join(temporaries::temp_name(leaf));
        let _live = temporaries::live();
        let result = write_synced(&temp, bytes).and_then(|()| rename(&temp, target));
        if result.is_err() {
            temporaries::remove(&temp);
        }
        result
    }

    /// The marker's list, locked (a panic elsewhere does not make it unusable).
    fn lock(&self) -> std::sync::MutexGuard<'_, BTreeSet<String>> {
        self.files
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}
