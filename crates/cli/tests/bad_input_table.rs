//! Keeps `docs/bad-input.md` true: every row of its table is run (in a fresh directory holding
//! the row's input file) and must end with the row's exit code and a message containing the
//! row's excerpt, without a panic. Each defect found by the reliability campaign also has a
//! test of its own below, named after its input class, that runs its row.

use std::path::Path;
use std::process::{Command, Output, Stdio};

/// The table's text.
const TABLE: &str = include_str!("../../../docs/bad-input.md");

/// One row of the table.
#[derive(Debug)]
struct Row {
    /// The input class, e.g. `scenario-name-escape`.
    class: String,
    /// The input file the command reads: its name and bytes.
    file: Option<(String, Vec<u8>)>,
    /// The command line, `lacs` first.
    args: Vec<String>,
    /// The exit code.
    exit: i32,
    /// What the message contains.
    excerpt: String,
}

/// The text of a Markdown code span (`` `x` `` or ``` `` x `` ```), or `None` for a cell that
/// is not one.
fn code_span(cell: &str) -> Option<&str> {
    let cell = cell.trim();
    let ticks = cell.len() - cell.trim_start_matches('`').len();
    if ticks == 0 || cell.len() < 2 * ticks {
        return None;
    }
    let inner = &cell[ticks..cell.len() - ticks];
    Some(if ticks > 1 { inner.trim() } else { inner })
}

/// Expands the table's escapes: `\n` is a line break, `\|` a bar and `«text»×N` the text
/// repeated N times.
fn expand(s: &str) -> String {
    let s = s.replace("\\n", "\n").replace("\\|", "|");
    let mut out = String::new();
    let mut rest = s.as_str();
    while let Some(start) = rest.find('«') {
        out.push_str(&rest[..start]);
        let after = &rest[start + '«'.len_utf8()..];
        let (text, tail) = after.split_once("»×").expect("«text»×N");
        let digits = tail.len() - tail.trim_start_matches(|c: char| c.is_ascii_digit()).len();
        let n: usize = tail[..digits].parse().expect("a repeat count after ×");
        out.push_str(&text.repeat(n));
        rest = &tail[digits..];
    }
    out.push_str(rest);
    out
}

/// The bytes of `s` with each `\\xHH` replaced by that byte.
fn bytes(s: &str) -> Vec<u8> {
    let mut out = Vec::new();
    let mut rest = s;
    while let Some(at) = rest.find("\\x") {
        out.extend_from_slice(&rest.as_bytes()[..at]);
        let hex = &rest[at + 2..at + 4];
        out.push(u8::from_str_radix(hex, 16).expect("two hex digits after \\x"));
        rest = &rest[at + 4..];
    }
    out.extend_from_slice(rest.as_bytes());
    out
}

/// Splits a command line at spaces; `'…'` quotes literally and `$'…'` expands `\n`.
fn words(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut started = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            ' ' => {
                if started {
                    out.push(std::mem::take(&mut cur));
                    started = false;
                }
            }
            '$' if chars.peek() == Some(&'\'') => {
                chars.next();
                let quoted: String = chars.by_ref().take_while(|&c| c != '\'').collect();
                cur.push_str(&quoted.replace("\\n", "\n"));
                started = true;
            }
            '\'' => {
                cur.extend(chars.by_ref().take_while(|&c| c != '\''));
                started = true;
            }
            c => {
                cur.push(c);
                started = true;
            }
        }
    }
    if started {
        out.push(cur);
    }
    out
}

/// Splits a table line into cells at bars that are not escaped.
fn cells(line: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    let mut chars = line.trim().trim_start_matches('|').chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => {
                chars.next();
                out.last_mut().unwrap().push_str("\\|");
            }
            '|' => out.push(String::new()),
            c => out.last_mut().unwrap().push(c),
        }
    }
    if out.last().is_some_and(|c| c.trim().is_empty()) {
        out.pop();
    }
    out
}

/// Every row of the table (the lines after its `| class |` header).
fn rows() -> Vec<Row> {
    let mut lines = TABLE.lines().skip_while(|l| !l.starts_with("| class |"));
    lines.next().expect("the table header `| class | …`");
    lines.next().expect("the header rule");
    lines
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            let c = cells(l);
            assert_eq!(c.len(), 5, "five cells in {l}");
            let class = code_span(&c[0]).expect("class is code").to_string();
            let file = code_span(&c[1]).map(|f| {
                let (name, text) = f.split_once(": ").expect("input is `NAME: TEXT`");
                (name.to_string(), bytes(&expand(text)))
            });
            let cmd = expand(code_span(&c[2]).expect("command is code"));
            let args = words(&cmd);
            assert_eq!(args[0], "lacs", "{class}: the command starts with lacs");
            Row {
                class,
                file,
                args: args[1..].to_vec(),
                exit: c[3].trim().parse().expect("exit code"),
                excerpt: expand(code_span(&c[4]).expect("excerpt is code")),
            }
        })
        .collect()
}

/// Runs `lacs` in `dir` with `args`.
fn lacs_in(dir: &Path, args: &[String]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lacs"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .expect("lacs runs")
}

impl Row {
    /// Runs the row in a fresh directory; the failure, if any, in words.
    fn check(&self) -> Result<(), String> {
        let dir = tempfile::tempdir().expect("temp dir");
        if let Some((name, text)) = &self.file {
            std::fs::write(dir.path().join(name), text).expect("write the input file");
        }
        let out = lacs_in(dir.path(), &self.args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        let stdout = String::from_utf8_lossy(&out.stdout);
        let fail = |why: String| Err(format!("{}: {why}\nstderr: {stderr}", self.class));
        if stderr.contains("panicked") {
            return fail("panicked".into());
        }
        if out.status.code() != Some(self.exit) {
            return fail(format!(
                "exit {:?}, the table says {}",
                out.status, self.exit
            ));
        }
        if !stderr.contains(&self.excerpt) && !stdout.contains(&self.excerpt) {
            return fail(format!("the message lacks `{}`", self.excerpt));
        }
        if self.exit == 2 && dir.path().join("out").exists() {
            return fail("bad input wrote out/".into());
        }
        Ok(())
    }
}

/// Runs the row of class `class`, panicking with the failure.
fn check(class: &str) {
    let rows = rows();
    let row = rows
        .iter()
        .find(|r| r.class == class)
        .unwrap_or_else(|| panic!("docs/bad-input.md has no row `{class}`"));
    if let Err(e) = row.check() {
        panic!("{e}");
    }
}

#[test]
fn every_row_of_the_bad_input_table_holds() {
    let rows = rows();
    assert!(rows.len() >= 40, "the table has {} rows", rows.len());
    let mut classes: Vec<&str> = rows.iter().map(|r| r.class.as_str()).collect();
    classes.sort_unstable();
    let n = classes.len();
    classes.dedup();
    assert_eq!(classes.len(), n, "class names are unique");
    let mut failures = Vec::new();
    let mut slowest = (std::time::Duration::ZERO, "");
    for r in &rows {
        let start = std::time::Instant::now();
        if let Err(e) = r.check() {
            failures.push(e);
        }
        slowest = slowest.max((start.elapsed(), r.class.as_str()));
    }
    eprintln!(
        "{} rows; the slowest, `{}`, took {:.2} s",
        rows.len(),
        slowest.1,
        slowest.0.as_secs_f64()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn table_escapes_expand() {
    assert_eq!(expand("«ab»×3c\\nd"), "abababc\nd");
    assert_eq!(bytes("a\\xffb"), [b'a', 0xff, b'b']);
    assert_eq!(
        words("lacs run x --set $'a=1\\nb' 'c d'"),
        ["lacs", "run", "x", "--set", "a=1\nb", "c d"]
    );
    assert_eq!(code_span("`` a`b ``"), Some("a`b"));
    assert_eq!(cells("| `a` | b \\| c |").len(), 2);
}

/// Runs the row of class `class` and checks that its message does not say `stale` (what it
/// said before it named the culprit).
fn check_without(class: &str, stale: &str) {
    check(class);
    let row = rows().into_iter().find(|r| r.class == class).unwrap();
    let dir = tempfile::tempdir().expect("temp dir");
    if let Some((name, text)) = &row.file {
        std::fs::write(dir.path().join(name), text).expect("write the input file");
    }
    let stderr = String::from_utf8_lossy(&lacs_in(dir.path(), &row.args).stderr).into_owned();
    assert!(
        !stderr.contains(stale),
        "{class}: still says `{stale}`: {stderr}"
    );
}

/// `lacs run ship-sine --horizon 0.5 --json --out DIR`, in a fresh directory.
fn json_run(dir: &Path) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_lacs"));
    cmd.args([
        "run",
        "ship-sine",
        "--horizon",
        "0.5",
        "--json",
        "--out",
        "x",
    ])
    .current_dir(dir)
    .stdin(Stdio::null())
    .stderr(Stdio::piped());
    cmd
}

#[test]
fn stdout_closed_early_ends_quietly_with_the_run_exit_code() {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut child = json_run(dir.path())
        .stdout(Stdio::piped())
        .spawn()
        .expect("lacs runs");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("lacs ends");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        dir.path().join("x/metrics.json").is_file(),
        "the run still writes its files"
    );
}

#[test]
fn stdout_full_is_exit_2_naming_stdout() {
    let Ok(full) = std::fs::File::create("/dev/full") else {
        return; // no /dev/full on this system
    };
    let dir = tempfile::tempdir().expect("temp dir");
    let out = json_run(dir.path())
        .stdout(full)
        .output()
        .expect("lacs runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.contains("stdout"), "{stderr}");
}

#[test]
fn memory_budget_flag_sets_and_lifts_the_limit() {
    let dir = tempfile::tempdir().expect("temp dir");
    let run = |budget: &str| {
        let args: Vec<String> = ["run", "ch4-3d", "--horizon", "0.1", "--out", "o"]
            .iter()
            .map(|s| s.to_string())
            .chain(["--max-memory".to_string(), budget.to_string()])
            .collect();
        lacs_in(dir.path(), &args)
    };
    let tight = run("1e-6");
    let stderr = String::from_utf8_lossy(&tight.stderr);
    assert_eq!(tight.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("over the budget of 1.0 kB"), "{stderr}");
    assert!(!dir.path().join("o").exists(), "nothing is written");
    let lifted = run("inf");
    assert_eq!(
        lifted.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&lifted.stderr)
    );
}

// Valid inputs too large to run are refused with the estimate (the resource budget).

#[test]
fn run_output_rows_over_disk_budget() {
    check("run-output-rows-over-disk-budget");
}

#[test]
fn run_output_step_over_disk_budget() {
    check("run-output-step-over-disk-budget");
}

/// `lacs run` streams its rows to disk: a horizon whose rows would not fit in memory runs
/// (here until its step budget stops it) once the disk budget allows its files.
#[test]
fn run_long_horizon_streams() {
    check("run-long-horizon-streams");
}

#[test]
fn max_disk_invalid() {
    check("max-disk-invalid");
}

#[test]
fn run_noise_hold_over_budget() {
    check("run-noise-hold-over-budget");
}

#[test]
fn graph_over_budget() {
    check("graph-over-budget");
}

#[test]
fn graph_too_many_nodes() {
    check("graph-too-many-nodes");
}

#[test]
fn sweep_range_over_budget() {
    check("sweep-range-over-budget");
}

#[test]
fn sweep_range_too_long() {
    check("sweep-range-too-long");
}

#[test]
fn sweep_grid_over_budget() {
    check("sweep-grid-over-budget");
}

#[test]
fn sweep_point_over_budget() {
    check("sweep-point-over-budget");
}

#[test]
fn sweep_run_horizon_over_budget() {
    check("sweep-run-horizon-over-budget");
}

#[test]
fn critical_scan_over_budget() {
    check("critical-scan-over-budget");
}

// Item 3: deep nesting.

#[test]
fn urdf_nesting_depth() {
    check("urdf-nesting-depth");
}

// Item 4: the scenario name is the output directory.

#[test]
fn scenario_name_escape() {
    check("scenario-name-escape");
}

#[test]
fn scenario_name_absolute() {
    check("scenario-name-absolute");
}

#[test]
fn scenario_name_set_escape() {
    check("scenario-name-set-escape");
}

#[test]
fn scenario_name_dotdot() {
    check("scenario-name-dotdot");
}

// Item 7: unknown keys in graph edge tables.

#[test]
fn graph_edge_unknown_key() {
    check("graph-edge-unknown-key");
}

// Item 8: conflicting input.

#[test]
fn flag_and_set_conflict() {
    check("flag-and-set-conflict");
}

#[test]
fn set_and_flag_conflict() {
    check("set-and-flag-conflict");
}

#[test]
fn set_line_break() {
    check("set-line-break");
}

#[test]
fn set_key_twice() {
    check("set-key-twice");
}

// Item 9: messages name the culprit.

#[test]
fn graph_edge_shape() {
    check_without("graph-edge-shape", "untagged");
}

#[test]
fn matrix_shape() {
    check_without("matrix-shape", "untagged");
}

#[test]
fn critical_option() {
    check_without("critical-option", "max delay, tol, horizon");
}

#[test]
fn flag_not_finite() {
    check_without("flag-not-finite", "string \"NaN\"");
}

#[test]
fn not_utf8() {
    check("not-utf8");
}

#[test]
fn projection_bound_below_eps() {
    check_without("projection-bound-below-eps", "`controller.eps`:");
}

#[test]
fn urdf_duplicate_link() {
    check_without("urdf-duplicate-link", "unknown link");
}

#[test]
fn spectrum_coefficients_overflow() {
    check_without("spectrum-coefficients-overflow", "NoConvergence");
}

// Item 10: inputs that used to be accepted without a word.

#[test]
fn singular_input_gain() {
    check("singular-input-gain");
}

#[test]
fn inspect_state_not_finite() {
    check("inspect-state-not-finite");
}

#[test]
fn urdf_inertia_triangle() {
    check("urdf-inertia-triangle");
}

#[test]
fn urdf_joint_limits() {
    check("urdf-joint-limits");
}

#[test]
fn tolerance_too_large() {
    check("tolerance-too-large");
}

#[test]
fn atol_too_large() {
    check("atol-too-large");
}
