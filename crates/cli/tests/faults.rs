//! Faults: `lacs run`, `lacs sweep` and `lacs reproduce` stopped by kill -9 or SIGTERM at seeded
//! random moments. After each stop: no output directory looks complete without being byte-equal
//! to an uninterrupted run's, SIGTERM leaves no temporary, kill -9's temporaries are removed by
//! the next run, and a resumed sweep writes the same bytes as one never interrupted.
//!
//! A sweep directory is finished once its `results.csv` is in place (`results.json` is written
//! before it); the figure `sweep.svg` is drawn from `results.json` afterwards, so a stop in
//! between leaves a finished sweep without its figure, which `--resume` draws.
//!
//! A report (`reproduce`) is written study by study, each file whole: a stop leaves stored
//! studies equal to an uninterrupted run's, a `summary.json` without pending studies only once
//! the report is finished, and the next run completes it to the same files.
#![cfg(unix)]

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use std::os::unix::process::ExitStatusExt as _;

/// Stops per command and signal.
const STOPS: usize = 20;

/// Seed of the stop moments.
const SEED: u64 = 0x5eed_fa17;

/// The moments are drawn uniformly from [0, LATE · duration of an uninterrupted run], so a few
/// runs finish before the signal.
const LATE: f64 = 1.1;

/// Every other stop is counted from the moment the command starts writing its output (the first
/// temporary appears) and lands within this window after it: moments drawn over the whole run
/// rarely hit the short writing phase, where kill -9 leaves temporaries behind.
const WRITE_WINDOW: Duration = Duration::from_millis(40);

/// Runs per stop timed from the first temporary, at most, until the command is seen writing.
const WRITE_ATTEMPTS: usize = 4;

/// Uninterrupted runs per command: the reference files and the duration the moments scale with.
const REFERENCE_RUNS: usize = 3;

/// splitmix64: a small seeded generator, enough to spread the stop moments.
struct Rng(u64);

impl Rng {
    /// A number uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// One command under test: its arguments (with `OUT` standing for the output path) and the files
/// that must match an uninterrupted run.
struct Case {
    /// A name for messages.
    name: &'static str,
    /// Arguments; `OUT` is replaced by the output path.
    args: &'static [&'static str],
    /// Arguments added to continue after a stop (`--resume` for a sweep).
    resume: &'static [&'static str],
    /// How the output directory is written.
    output: Output,
    /// Part of the name of the temporary that shows the command writing its result (the stops
    /// timed from writing count from its appearance).
    writing: &'static str,
}

/// How a command writes its output directory.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Output {
    /// Atomically as a whole (run): a directory in place is complete.
    Atomic,
    /// Point by point (sweep): only the final results are compared.
    Sweep,
    /// Study by study, each file whole (reproduce): a report whose `summary.json` lists no
    /// pending study is complete; the stored studies' `seconds` (the measured cost that the next
    /// run's progress estimate reads) is a wall-clock time and is not compared.
    Report,
}

/// Files of a sweep directory that an uninterrupted sweep and a resumed one write identically
/// (`timing.json` holds wall-clock times, `points.jsonl` is in completion order).
const SWEEP_RESULTS: &[&str] = &["results.csv", "results.json", "sweep.svg", "sweep.json"];

/// The file whose presence marks a finished sweep.
const SWEEP_FINISHED: &str = "results.csv";

/// The sweep's figure, drawn after the results are in place.
const SWEEP_FIGURE: &str = "sweep.svg";

const CASES: &[Case] = &[
    Case {
        name: "run",
        args: &["run", "ship-sine", "--horizon", "1", "--out", "OUT"],
        resume: &[],
        output: Output::Atomic,
        writing: ".out.tmp",
    },
    Case {
        name: "sweep",
        args: &[
            "sweep",
            "ship-sine",
            "--param",
            "gamma=1..100:log:6",
            "--metric",
            "rmsd",
            "--horizon",
            "0.5",
            "--quiet",
            "--out",
            "OUT",
        ],
        resume: &["--resume"],
        output: Output::Sweep,
        writing: ".results.json.tmp",
    },
    Case {
        name: "reproduce",
        args: &["reproduce", "--only", "fig2.3", "--out", "OUT"],
        resume: &[],
        output: Output::Report,
        writing: ".out.tmp",
    },
];

/// What the stops of one command and signal gave.
#[derive(Debug, Default)]
struct Tally {
    /// The command finished before the signal arrived.
    finished: usize,
    /// The signal stopped it.
    stopped: usize,
    /// Stops timed from the first temporary (the command was seen writing before the signal).
    while_writing: usize,
    /// Stops after which the output directory was in place (and byte-equal to the reference).
    complete_output: usize,
    /// Sweeps stopped after their results were in place but before their figure was drawn.
    figure_missing: usize,
    /// Stops that left temporaries behind (kill -9 only), all removed by the next run.
    temporaries_left: usize,
}

/// The `lacs` command for `case`, writing to `out`, with `extra` arguments.
fn command(case: &Case, out: &Path, extra: &[&str]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_lacs"));
    for a in case.args {
        if *a == "OUT" {
            cmd.arg(out);
        } else {
            cmd.arg(a);
        }
    }
    cmd.args(extra)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    cmd
}

/// Every file under `dir` with its bytes, by relative path (empty if `dir` is absent).
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, into: &mut BTreeMap<PathBuf, Vec<u8>>) {
        let Ok(entries) = fs::read_dir(dir) else {
            return;
        };
        for e in entries.map(Result::unwrap) {
            let path = e.path();
            if e.file_type().unwrap().is_dir() {
                walk(root, &path, into);
            } else {
                let rel = path.strip_prefix(root).unwrap().to_owned();
                into.insert(rel, fs::read(&path).unwrap());
            }
        }
    }
    let mut files = BTreeMap::new();
    walk(dir, dir, &mut files);
    files
}

/// Panics with the names of the files that are missing, extra or different if `actual` is not
/// `expected`.
fn assert_same(
    actual: &BTreeMap<PathBuf, Vec<u8>>,
    expected: &BTreeMap<PathBuf, Vec<u8>>,
    context: &str,
) {
    let missing: Vec<_> = expected
        .keys()
        .filter(|p| !actual.contains_key(*p))
        .collect();
    let extra: Vec<_> = actual
        .keys()
        .filter(|p| !expected.contains_key(*p))
        .collect();
    let different: Vec<_> = actual
        .iter()
        .filter(|(p, bytes)| expected.get(*p).is_some_and(|e| e != *bytes))
        .map(|(p, _)| p)
        .collect();
    assert!(
        missing.is_empty() && extra.is_empty() && different.is_empty(),
        "{context}: missing {missing:?}, extra {extra:?}, different {different:?}"
    );
}

/// The files of `dir` compared between runs of `case`.
fn compared(case: &Case, dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    match case.output {
        Output::Atomic => snapshot(dir),
        Output::Sweep => sweep_results(dir),
        Output::Report => report_files(dir),
    }
}

/// The files of a report directory, with the `"seconds"` line of each stored study removed.
fn report_files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    snapshot(dir)
        .into_iter()
        .map(|(p, bytes)| {
            if p.starts_with("studies") {
                let text = String::from_utf8(bytes).unwrap();
                let kept: Vec<&str> = text
                    .lines()
                    .filter(|l| !l.trim_start().starts_with("\"seconds\":"))
                    .collect();
                (p, kept.join("\n").into_bytes())
            } else {
                (p, bytes)
            }
        })
        .collect()
}

/// The sweep files compared between runs.
fn sweep_results(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    snapshot(dir)
        .into_iter()
        .filter(|(p, _)| SWEEP_RESULTS.iter().any(|r| p == Path::new(r)))
        .collect()
}

/// Names of the temporaries (`.NAME.tmp-PID-N…`) directly inside `dir`.
fn temporaries(dir: &Path) -> Vec<String> {
    let Ok(entries) = fs::read_dir(dir) else {
        return Vec::new();
    };
    entries
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.') && n.contains(".tmp"))
        .collect()
}

/// Sends `signal` to the process `pid`.
fn send(pid: u32, signal: i32) {
    let pid = libc::pid_t::try_from(pid).unwrap();
    // SAFETY: kill has no memory effects; the child has not been waited for, so the id is ours.
    let status = unsafe { libc::kill(pid, signal) };
    assert_eq!(
        status,
        0,
        "kill failed: {}",
        std::io::Error::last_os_error()
    );
}

/// Starts the command, sends `signal` after `delay`, and returns how it ended and whether a
/// temporary was seen. With `writing` the delay counts from the moment a temporary whose name
/// contains the given text appears in one of the directories (if the command ends before, no
/// signal is sent).
fn stop_after(
    mut cmd: Command,
    delay: Duration,
    signal: i32,
    writing: Option<(&[&Path], &str)>,
) -> (ExitStatus, bool) {
    let mut child = cmd.spawn().unwrap();
    let mut seen = false;
    if let Some((dirs, name)) = writing {
        while !dirs
            .iter()
            .any(|d| temporaries(d).iter().any(|t| t.contains(name)))
        {
            if let Some(status) = child.try_wait().unwrap() {
                return (status, false);
            }
            std::thread::sleep(Duration::from_micros(500));
        }
        seen = true;
    }
    let deadline = Instant::now() + delay;
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return (status, seen);
        }
        let now = Instant::now();
        if now >= deadline {
            break;
        }
        std::thread::sleep((deadline - now).min(Duration::from_millis(2)));
    }
    send(child.id(), signal);
    (child.wait().unwrap(), seen)
}

/// Uninterrupted runs of `case` into `root/reference-<k>/out`, which must agree; returns the
/// files to compare and the shortest duration (the first run pays for cold caches).
fn reference(case: &Case, root: &Path) -> (BTreeMap<PathBuf, Vec<u8>>, Duration) {
    let mut shortest = Duration::MAX;
    let mut expected = None;
    for k in 0..REFERENCE_RUNS {
        let out = root.join(format!("reference-{k}")).join("out");
        let start = Instant::now();
        let status = command(case, &out, &[]).status().unwrap();
        shortest = shortest.min(start.elapsed());
        assert!(
            status.success(),
            "{}: reference run failed: {status}",
            case.name
        );
        let files = compared(case, &out);
        assert!(!files.is_empty());
        let first = expected.get_or_insert_with(|| files.clone());
        assert_eq!(first, &files, "{}: uninterrupted runs differ", case.name);
    }
    (expected.unwrap_or_default(), shortest)
}

/// Stops `case` `STOPS` times with `signal` and checks the invariants after each stop.
fn stop_repeatedly(case: &Case, signal: i32, rng: &mut Rng, root: &Path) -> Tally {
    let (expected, duration) = reference(case, root);
    let mut tally = Tally::default();
    for stop in 0..STOPS {
        let parent = root.join(format!("stop-{stop}"));
        let out = parent.join("out");
        let from_writing = stop % 2 == 1;
        let delay = if from_writing {
            WRITE_WINDOW.mul_f64(rng.unit())
        } else {
            duration.mul_f64(LATE * rng.unit())
        };
        let watched = [parent.as_path(), out.as_path()];
        let (mut status, mut seen) = stop_after(
            command(case, &out, &[]),
            delay,
            signal,
            from_writing.then_some((&watched[..], case.writing)),
        );
        // A stop meant to land while the command writes needs it seen writing: a short-lived
        // temporary can come and go between two looks on a loaded machine, and the command then
        // finishes first. Such a run is repeated from scratch, a few times at most.
        for _ in 1..WRITE_ATTEMPTS {
            if !(from_writing && !seen && status.success()) {
                break;
            }
            fs::remove_dir_all(&parent).unwrap();
            (status, seen) = stop_after(
                command(case, &out, &[]),
                delay,
                signal,
                Some((&watched[..], case.writing)),
            );
        }
        tally.while_writing += usize::from(seen);
        let context = format!(
            "{} stopped by signal {signal} {delay:?} after {}",
            case.name,
            if from_writing {
                "the first temporary"
            } else {
                "the start"
            }
        );
        if status.success() {
            tally.finished += 1;
        } else {
            tally.stopped += 1;
            let by_handler = status.code() == Some(128 + signal);
            let by_signal = status.signal() == Some(signal);
            assert!(by_handler || by_signal, "{context}: ended with {status}");
            if signal == libc::SIGKILL {
                assert!(by_signal, "{context}: ended with {status}");
            }
        }

        // Nothing looks complete that is not.
        if case.output == Output::Report {
            let files = report_files(&out);
            let summary = files.get(Path::new("summary.json"));
            let pending =
                summary.is_none_or(|b| String::from_utf8_lossy(b).contains("\"pending\""));
            if pending {
                // A partial report: whatever is there is whole and as an uninterrupted run's.
                for (p, bytes) in &files {
                    if p.starts_with("studies") {
                        assert_eq!(
                            Some(bytes),
                            expected.get(p),
                            "{context}: a partial study file {p:?}"
                        );
                    }
                }
            } else {
                tally.complete_output += 1;
                assert_same(&files, &expected, &format!("{context}: a finished report"));
            }
        } else if case.output == Output::Atomic {
            if out.exists() {
                tally.complete_output += 1;
                assert_same(
                    &snapshot(&out),
                    &expected,
                    &format!("{context}: a partial output is in place"),
                );
            }
        } else {
            let results = sweep_results(&out);
            if results.contains_key(Path::new(SWEEP_FINISHED)) {
                tally.complete_output += 1;
                let mut expected = expected.clone();
                if !results.contains_key(Path::new(SWEEP_FIGURE)) {
                    tally.figure_missing += 1;
                    expected.remove(Path::new(SWEEP_FIGURE));
                }
                assert_same(
                    &results,
                    &expected,
                    &format!("{context}: partial sweep results"),
                );
            } else {
                // An unfinished sweep: its header, and perhaps the results.json written just
                // before the stop; whatever is there is whole, and no figure yet.
                assert!(
                    !results.contains_key(Path::new(SWEEP_FIGURE)),
                    "{context}: {SWEEP_FIGURE} without {SWEEP_FINISHED}"
                );
                let expected: BTreeMap<_, _> = expected
                    .iter()
                    .filter(|(p, _)| results.contains_key(*p))
                    .map(|(p, b)| (p.clone(), b.clone()))
                    .collect();
                assert_same(&results, &expected, &format!("{context}: unfinished sweep"));
            }
        }

        // SIGTERM cleans up at once; kill -9 leaves it to the next run.
        let mut left = temporaries(&parent);
        left.extend(
            temporaries(&out)
                .into_iter()
                .filter(|_| case.output != Output::Atomic),
        );
        if signal == libc::SIGKILL {
            tally.temporaries_left += usize::from(!left.is_empty());
        } else {
            assert!(left.is_empty(), "{context}: temporaries {left:?} left");
        }

        let status = command(case, &out, case.resume).status().unwrap();
        assert!(status.success(), "{context}: the next run failed: {status}");
        let again = compared(case, &out);
        assert_same(
            &again,
            &expected,
            &format!("{context}: the next run differs"),
        );
        let left = temporaries(&parent);
        assert!(left.is_empty(), "{context}: the next run left {left:?}");
        if case.output != Output::Atomic {
            let inside = temporaries(&out);
            assert!(inside.is_empty(), "{context}: {inside:?} in the sweep");
        }
    }
    tally
}

#[test]
fn kill_9_and_sigterm_at_random_moments_leave_no_false_or_stale_output() {
    let root = tempfile::tempdir().unwrap();
    let tallies: Vec<(String, Tally)> = std::thread::scope(|scope| {
        let handles: Vec<_> = CASES
            .iter()
            .enumerate()
            .map(|(k, case)| {
                let root = root.path().join(case.name);
                scope.spawn(move || {
                    let mut rng = Rng(SEED + k as u64);
                    [("kill -9", libc::SIGKILL), ("SIGTERM", libc::SIGTERM)]
                        .into_iter()
                        .map(|(label, signal)| {
                            let tally = stop_repeatedly(case, signal, &mut rng, &root.join(label));
                            (format!("{} / {label}", case.name), tally)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    for (name, tally) in &tallies {
        eprintln!("{name}: {tally:?}");
        assert_eq!(tally.finished + tally.stopped, STOPS);
        assert!(
            tally.while_writing >= STOPS / 4,
            "{name}: only {} stops were timed from the first temporary; is it still named so?",
            tally.while_writing
        );
        assert!(
            tally.stopped >= STOPS / 4,
            "{name}: only {} of {STOPS} runs were stopped; the moments miss the work",
            tally.stopped
        );
    }
}
