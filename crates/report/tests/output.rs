//! Atomic output directories: commit, drop, replacing only our own directories.

use std::fs;

use lacs_report::ReportError;
use lacs_report::output::{MARKER_FILE, MarkedDir, OutputDir};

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

/// A process id no process has (above Linux's largest, 2^22).
const DEAD_PID: u32 = 4_194_304 + 17;

/// Makes `dir` look like a temporary of a lacs process: a directory with the marker and a file.
fn fake_temporary(dir: &std::path::Path) {
    fs::create_dir(dir).unwrap();
    fs::write(dir.join(MARKER_FILE), b"").unwrap();
    fs::write(dir.join("trajectory.csv"), b"t_s\n0\n").unwrap();
}

#[test]
fn the_marker_lists_every_file_written() {
    let root = tempfile::tempdir().unwrap();
    let target = root.path().join("run");
    let out = OutputDir::create(&target).unwrap();
    out.write("metrics.json", b"{}").unwrap();
    out.write("figures/step.svg", b"<svg/>").unwrap();
    // Placed directly (as a streamed file would be), not through `write`.
    fs::write(out.path().join("trajectory.csv"), b"t_s\n").unwrap();
    out.commit().unwrap();
    let marker = fs::read_to_string(target.join(MARKER_FILE)).unwrap();
    let listed: Vec<&str> = marker.lines().skip(1).collect();
    assert_eq!(
        listed,
        vec!["figures/step.svg", "metrics.json", "trajectory.csv"]
    );
}

#[test]
fn a_file_added_to_a_lacs_output_blocks_its_replacement() {
    let root = tempfile::tempdir().unwrap();
    let target = root.path().join("d");
    let first = OutputDir::create(&target).unwrap();
    first.write("metrics.json", b"old").unwrap();
    first.commit().unwrap();
    fs::write(target.join("thesis.tex"), b"precious").unwrap();
    fs::create_dir(target.join("notes")).unwrap();

    let second = OutputDir::create(&target).unwrap();
    second.write("metrics.json", b"new").unwrap();
    let err = second.commit().unwrap_err();
    match &err {
        ReportError::ForeignFiles { files, .. } => {
            assert_eq!(files, &vec!["notes/".to_string(), "thesis.tex".to_string()]);
        }
        other => panic!("expected ForeignFiles, got {other:?}"),
    }
    let message = err.to_string();
    assert!(
        message.contains("thesis.tex") && message.contains("d"),
        "{message}"
    );
    assert_eq!(fs::read(target.join("thesis.tex")).unwrap(), b"precious");
    assert_eq!(fs::read(target.join("metrics.json")).unwrap(), b"old");
    assert_eq!(
        entries(root.path()),
        vec!["d"],
        "the new output is discarded"
    );
}

#[test]
fn a_bare_marker_protects_every_file_beside_it() {
    // `touch d/.lacs-output; echo x > d/thesis.tex`: a marker without a list claims nothing.
    let root = tempfile::tempdir().unwrap();
    let target = root.path().join("d");
    fs::create_dir(&target).unwrap();
    fs::write(target.join(MARKER_FILE), b"").unwrap();
    fs::write(target.join("thesis.tex"), b"x\n").unwrap();
    let out = OutputDir::create(&target).unwrap();
    out.write("metrics.json", b"{}").unwrap();
    assert!(matches!(
        out.commit(),
        Err(ReportError::ForeignFiles { files, .. }) if files == vec!["thesis.tex".to_string()]
    ));
    assert_eq!(fs::read(target.join("thesis.tex")).unwrap(), b"x\n");

    // An empty marked directory is replaced.
    fs::remove_file(target.join("thesis.tex")).unwrap();
    let out = OutputDir::create(&target).unwrap();
    out.write("metrics.json", b"{}").unwrap();
    out.commit().unwrap();
    assert_eq!(entries(&target), vec![MARKER_FILE, "metrics.json"]);
}

#[test]
fn temporaries_of_killed_processes_are_removed_by_the_next_output() {
    let root = tempfile::tempdir().unwrap();
    let stale = [
        format!(".run.tmp-{DEAD_PID}-0"),
        format!(".other.tmp-{DEAD_PID}-4"),
        format!(".run.tmp-{DEAD_PID}-1.old"),
    ];
    for name in &stale {
        fake_temporary(&root.path().join(name));
    }
    // Removed too: the empty temporary of a process killed before it wrote the marker.
    fs::create_dir(root.path().join(format!(".early.tmp-{DEAD_PID}-0"))).unwrap();
    // Kept: a live process's temporary (pid 1 always runs), and a look-alike without the marker
    // that holds something.
    let alive = ".run.tmp-1-0";
    fake_temporary(&root.path().join(alive));
    let unmarked = format!(".notes.tmp-{DEAD_PID}-0");
    fs::create_dir(root.path().join(&unmarked)).unwrap();
    fs::write(root.path().join(&unmarked).join("notes.txt"), b"mine").unwrap();

    let out = OutputDir::create(&root.path().join("run")).unwrap();
    out.write("a.csv", b"x").unwrap();
    out.commit().unwrap();
    let mut expected = vec![alive.to_string(), unmarked, "run".to_string()];
    expected.sort();
    assert_eq!(entries(root.path()), expected);
}

#[test]
fn a_stale_temporary_inside_the_target_is_not_foreign() {
    let root = tempfile::tempdir().unwrap();
    let target = root.path().join("run");
    let first = OutputDir::create(&target).unwrap();
    first.write("a.csv", b"1").unwrap();
    first.commit().unwrap();
    fs::write(target.join(format!(".a.csv.tmp-{DEAD_PID}-0")), b"half").unwrap();
    let second = OutputDir::create(&target).unwrap();
    second.write("a.csv", b"2").unwrap();
    second.commit().unwrap();
    assert_eq!(entries(&target), vec![MARKER_FILE, "a.csv"]);
    assert_eq!(fs::read(target.join("a.csv")).unwrap(), b"2");
}

#[test]
fn line_breaks_in_file_names_are_refused() {
    let root = tempfile::tempdir().unwrap();
    let out = OutputDir::create(&root.path().join("run")).unwrap();
    for name in ["a\nb.csv", "a\rb.csv"] {
        assert!(matches!(
            out.write(name, b"x"),
            Err(ReportError::InvalidFileName { .. })
        ));
    }
}

#[test]
fn a_marked_directory_grows_file_by_file_and_keeps_its_files() {
    let root = tempfile::tempdir().unwrap();
    let target = root.path().join("reproduce");
    {
        let dir = MarkedDir::open(&target).unwrap();
        dir.write("fig2/step.svg", b"<svg/>").unwrap();
        dir.write("summary.json", b"1").unwrap();
        assert!(dir.contains("summary.json"));
    }
    let dir = MarkedDir::open(&target).unwrap();
    assert!(dir.contains("fig2/step.svg"), "the list survives reopening");
    dir.write("summary.json", b"2").unwrap();
    assert_eq!(fs::read(target.join("summary.json")).unwrap(), b"2");
    assert_eq!(fs::read(target.join("fig2/step.svg")).unwrap(), b"<svg/>");
    assert_eq!(entries(&target), vec![MARKER_FILE, "fig2", "summary.json"]);
    assert_eq!(entries(root.path()), vec!["reproduce"]);

    // A file lacs did not write is neither replaced nor hidden.
    fs::write(target.join("thesis.tex"), b"precious").unwrap();
    assert!(matches!(
        dir.write("thesis.tex", b"x"),
        Err(ReportError::ForeignFiles { .. })
    ));
    assert_eq!(fs::read(target.join("thesis.tex")).unwrap(), b"precious");
    // … and it blocks a whole-directory replacement as well.
    let out = OutputDir::create(&target).unwrap();
    assert!(matches!(
        out.commit(),
        Err(ReportError::ForeignFiles { files, .. }) if files == vec!["thesis.tex".to_string()]
    ));
}

#[test]
fn a_marked_directory_refuses_an_unmarked_one_and_cleans_stale_files() {
    let root = tempfile::tempdir().unwrap();
    let plain = root.path().join("thesis");
    fs::create_dir(&plain).unwrap();
    assert!(matches!(
        MarkedDir::open(&plain),
        Err(ReportError::NotOurs { .. })
    ));

    let target = root.path().join("reproduce");
    MarkedDir::open(&target)
        .unwrap()
        .write("a.svg", b"1")
        .unwrap();
    let stale = format!(".a.svg.tmp-{DEAD_PID}-2");
    fs::write(target.join(&stale), b"half").unwrap();
    let dir = MarkedDir::open(&target).unwrap();
    assert_eq!(entries(dir.path()), vec![MARKER_FILE, "a.svg"]);
}
