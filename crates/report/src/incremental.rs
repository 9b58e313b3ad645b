//! An output directory updated in place, one whole file at a time, for outputs that grow while a
//! long job runs (the report of `lacs reproduce`): a reader or a killed run only ever sees
//! complete files.

use std::fs;
use std::path::{Component, Path, PathBuf};

use crate::ReportError;
use crate::output::{MARKER_FILE, MARKER_TEXT, is_ours, rename, write_synced};

/// Marks the hidden temporary files of [`IncrementalDir::write`] (`.<name>.tmp-<pid>`).
const TEMP_TAG: &str = ".tmp-";

/// A directory written by lacs (it holds the marker [`MARKER_FILE`]) whose files are replaced
/// one by one, each atomically: written to a hidden temporary in the same directory, flushed,
/// then renamed over the old file.
#[derive(Debug)]
pub struct IncrementalDir {
    /// The directory.
    path: PathBuf,
}

impl IncrementalDir {
    /// Opens `path` for in-place updates: creates it (and its parents) with the marker if it is
    /// absent, reuses it if it carries the marker or is empty, and refuses anything else
    /// ([`ReportError::NotOurs`]). Temporaries left by a killed run are removed.
    pub fn open(path: &Path) -> Result<Self, ReportError> {
        match fs::symlink_metadata(path) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                fs::create_dir_all(path)
                    .map_err(|e| ReportError::io("creating directory", path, e))?;
            }
            Err(e) => return Err(ReportError::io("inspecting", path, e)),
            Ok(_) if is_ours(path) => {}
            Ok(m) if m.is_dir() && is_empty(path)? => {}
            Ok(_) => {
                return Err(ReportError::NotOurs {
                    path: path.to_owned(),
                });
            }
        }
        if !is_ours(path) {
            write_synced(&path.join(MARKER_FILE), MARKER_TEXT)?;
        }
        let dir = Self {
            path: path.to_owned(),
        };
        dir.remove_stale_temporaries(path)?;
        Ok(dir)
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Replaces the file `name` (a plain relative path; missing subdirectories are created) by
    /// `bytes`, atomically. `..`, absolute paths and the marker's name are refused.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<(), ReportError> {
        let relative = Path::new(name);
        let plain = !name.is_empty()
            && relative
                .components()
                .all(|c| matches!(c, Component::Normal(_)))
            && relative != Path::new(MARKER_FILE);
        let file_name = relative.file_name().and_then(|f| f.to_str());
        let Some(file_name) = file_name.filter(|_| plain) else {
            return Err(ReportError::InvalidFileName {
                name: name.to_owned(),
            });
        };
        let path = self.path.join(relative);
        let parent = path.parent().unwrap_or(&self.path);
        fs::create_dir_all(parent).map_err(|e| ReportError::io("creating directory", parent, e))?;
        let temp = parent.join(format!(".{file_name}{TEMP_TAG}{}", std::process::id()));
        if let Err(e) = write_synced(&temp, bytes).and_then(|()| rename(&temp, &path)) {
            let _ = fs::remove_file(&temp);
            return Err(e);
        }
        Ok(())
    }

    /// Removes `.<name>.tmp-<pid>` files in `dir` and its subdirectories.
    fn remove_stale_temporaries(&self, dir: &Path) -> Result<(), ReportError> {
        let entries = fs::read_dir(dir).map_err(|e| ReportError::io("listing", dir, e))?;
        for entry in entries.flatten() {
            let path = entry.path();
            let name = entry.file_name();
            let name = name.to_string_lossy();
            let is_dir = entry.file_type().is_ok_and(|t| t.is_dir());
            if is_dir {
                self.remove_stale_temporaries(&path)?;
            } else if name.starts_with('.') && name.contains(TEMP_TAG) {
                fs::remove_file(&path)
                    .map_err(|e| ReportError::io("removing stale temporary", &path, e))?;
            }
        }
        Ok(())
    }
}

/// Whether the directory `path` has no entries.
fn is_empty(path: &Path) -> Result<bool, ReportError> {
    let mut entries = fs::read_dir(path).map_err(|e| ReportError::io("listing", path, e))?;
    Ok(entries.next().is_none())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_are_replaced_whole_and_stale_temporaries_removed() {
        let root = tempfile::tempdir().unwrap();
        let tmp = root.path().join("report");
        let dir = IncrementalDir::open(&tmp).unwrap();
        dir.write("studies/a.json", b"one").unwrap();
        dir.write("studies/a.json", b"two").unwrap();
        assert_eq!(fs::read(tmp.join("studies/a.json")).unwrap(), b"two");
        fs::write(tmp.join("studies/.a.json.tmp-1"), b"half").unwrap();
        drop(dir);
        let again = IncrementalDir::open(&tmp).unwrap();
        let left: Vec<_> = fs::read_dir(tmp.join("studies"))
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(left, vec![std::ffi::OsString::from("a.json")]);
        assert!(again.write("../x", b"").is_err());
        assert!(again.write(MARKER_FILE, b"").is_err());
    }

    #[test]
    fn a_directory_not_written_by_lacs_is_refused() {
        let root = tempfile::tempdir().unwrap();
        let tmp = root.path();
        fs::write(tmp.join("thesis.tex"), b"mine").unwrap();
        assert!(matches!(
            IncrementalDir::open(tmp),
            Err(ReportError::NotOurs { .. })
        ));
    }
}
