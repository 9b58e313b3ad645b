//! Atomic output directories: commit, drop, replacing only our own directories.

use std::fs;

use lacs_report::ReportError;
use lacs_report::output::{MARKER_FILE, OutputDir};

/// Entries of `dir`, sorted, as strings.
fn entries(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn commit_moves_the_directory_into_place() {
    let root = tempfile::tempdir().unwrap();
    let target = root.path().join("run1");
    let out = OutputDir::create(&target).unwrap();
    let temp = out.path().to_owned();
    assert!(temp.starts_with(root.path()));
    assert!(
        temp.file_name()
            .unwrap()
            .to_string_lossy()
            .starts_with(".run1.tmp-")
    );
    out.write("trajectory.csv", b"t_s\n0\n").unwrap();
    out.write("figures/step.svg", b"<svg></svg>").unwrap();
    assert!(!target.exists(), "nothing appears before commit");
    let placed = out.commit().unwrap();
    assert_eq!(placed, target);
    assert!(!temp.exists());
    assert_eq!(
        fs::read(target.join("trajectory.csv")).unwrap(),
        b"t_s\n0\n"
    );
    assert!(target.join("figures/step.svg").is_file());
    assert!(target.join(MARKER_FILE).is_file());
    assert_eq!(entries(root.path()), vec!["run1"]);
}

#[test]
fn drop_without_commit_leaves_nothing() {
    let root = tempfile::tempdir().unwrap();
    let target = root.path().join("run");
    {
        let out = OutputDir::create(&target).unwrap();
        out.write("a.csv", b"x\n").unwrap();
    }
    assert!(entries(root.path()).is_empty());
}

#[test]
fn commit_replaces_an_earlier_lacs_output() {
    let root = tempfile::tempdir().unwrap();
    let target = root.path().join("run");
    let first = OutputDir::create(&target).unwrap();
    first.write("old.csv", b"old").unwrap();
    first.commit().unwrap();
    let second = OutputDir::create(&target).unwrap();
    second.write("new.csv", b"new").unwrap();
    second.commit().unwrap();
    assert_eq!(entries(&target), vec![MARKER_FILE, "new.csv"]);
    assert_eq!(
        entries(root.path()),
        vec!["run"],
        "no temporary or old directory is left"
    );
}

#[test]
fn refuses_to_overwrite_a_directory_lacs_did_not_write() {
    let root = tempfile::tempdir().unwrap();
    let target = root.path().join("thesis");
    fs::create_dir(&target).unwrap();
    fs::write(target.join("chapter1.tex"), b"precious").unwrap();
    let out = OutputDir::create(&target).unwrap();
    out.write("a.csv", b"x").unwrap();
    let err = out.commit().unwrap_err();
    assert!(matches!(err, ReportError::NotOurs { .. }));
    assert!(err.to_string().contains("thesis"));
    assert_eq!(fs::read(target.join("chapter1.tex")).unwrap(), b"precious");
    assert_eq!(
        entries(root.path()),
        vec!["thesis"],
        "the temporary directory is removed"
    );

    // A plain file of that name is not ours either.
    let file = root.path().join("notes");
    fs::write(&file, b"keep").unwrap();
    let out = OutputDir::create(&file).unwrap();
    assert!(matches!(out.commit(), Err(ReportError::NotOurs { .. })));
    assert_eq!(fs::read(&file).unwrap(), b"keep");
}

#[test]
fn bad_names_are_refused() {
    let root = tempfile::tempdir().unwrap();
    let out = OutputDir::create(&root.path().join("run")).unwrap();
    for name in ["", "../escape.csv", "/etc/passwd", "a/../../b", MARKER_FILE] {
        assert!(
            matches!(
                out.write(name, b"x"),
                Err(ReportError::InvalidFileName { .. })
            ),
            "{name:?} was accepted"
        );
    }
    assert!(!root.path().join("escape.csv").exists());
    assert!(matches!(
        OutputDir::create(std::path::Path::new("/")),
        Err(ReportError::NoDirectoryName { .. })
    ));
}

#[test]
fn two_directories_for_one_target_do_not_collide() {
    let root = tempfile::tempdir().unwrap();
    let target = root.path().join("run");
    let a = OutputDir::create(&target).unwrap();
    let b = OutputDir::create(&target).unwrap();
    assert_ne!(a.path(), b.path());
    a.write("a", b"a").unwrap();
    b.write("b", b"b").unwrap();
    a.commit().unwrap();
    b.commit().unwrap();
    assert_eq!(entries(&target), vec![MARKER_FILE, "b"]);
}
