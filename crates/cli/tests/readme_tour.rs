//! The README's tour works as written: every `$ ` line of its ```console blocks runs (through
//! bash, pipes and redirections included) against the binary built for these tests, in a fresh
//! directory, and ends with the exit code the README states on that line (`# exit code 1`,
//! otherwise 0); output lines printed below a command in the README must appear in its stdout.
//!
//! `cargo build` / `cargo install` lines are skipped (the binary under test is already built).
//! With `LACS_TOUR_HORIZON_S=<seconds>` every `run`, `delay critical` and `sweep` command the
//! README expects to succeed gets `--horizon <seconds>` and printed outputs are not compared: a
//! quicker pass over the same commands. Without `jq` on the PATH, a `| jq …` stage is dropped (and said so).

use std::path::{Path, PathBuf};
use std::process::Command;

/// One command of the tour with what the README says about it.
struct TourCommand {
    /// The command line, continuation lines joined.
    line: String,
    /// The exit code the README states, 0 when it states none.
    exit_code: i32,
    /// Output lines the README prints below the command.
    expected: Vec<String>,
}

/// The `$ ` commands of the ```console blocks of `readme`.
fn tour_commands(readme: &str) -> Vec<TourCommand> {
    let mut commands: Vec<TourCommand> = Vec::new();
    let mut in_console = false;
    let mut continuing = false;
    for raw in readme.lines() {
        let line = raw.trim_end();
        if line.trim_start().starts_with("```") {
            in_console = !in_console && line.trim_start() == "```console";
            continuing = false;
            continue;
        }
        if !in_console {
            continue;
        }
        if continuing {
            if let Some(last) = commands.last_mut() {
                last.line.push(' ');
                last.line
                    .push_str(line.trim_start().trim_end_matches('\\').trim_end());
            }
            continuing = line.ends_with('\\');
            continue;
        }
        if let Some(cmd) = line.strip_prefix("$ ") {
            continuing = cmd.ends_with('\\');
            commands.push(TourCommand {
                line: cmd.trim_end_matches('\\').trim_end().to_string(),
                exit_code: 0,
                expected: Vec::new(),
            });
        } else if let Some(last) = commands.last_mut()
            && !line.trim().is_empty()
        {
            last.expected.push(line.trim().to_string());
        }
    }
    commands.retain(|c| !c.line.trim_start().starts_with('#'));
    for c in &mut commands {
        c.exit_code = stated_exit_code(&c.line).unwrap_or(0);
    }
    commands
}

/// The `exit code N` of the command's trailing comment.
fn stated_exit_code(line: &str) -> Option<i32> {
    let comment = line.split_once(" #")?.1;
    let rest = comment.split_once("exit code ")?.1;
    rest.split(|c: char| !c.is_ascii_digit())
        .next()?
        .parse()
        .ok()
}

/// `line` with `extra` inserted before its first pipe, redirection or comment.
fn with_flags(line: &str, extra: &str) -> String {
    let end = [" |", " >", " #"]
        .iter()
        .filter_map(|m| line.find(m))
        .min()
        .unwrap_or(line.len());
    format!("{} {extra}{}", &line[..end], &line[end..])
}

/// Whether a program is on the PATH.
fn on_path(program: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {program}")])
        .output()
        .is_ok_and(|o| o.status.success())
}

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn the_tour_finds_its_commands_and_their_stated_exit_codes() {
    let cmds = tour_commands(
        "x\n```console\n$ lacs a   # exit code 1: diverged\nsome output\n$ lacs b \\\n      --c 2 | jq .d\n$ #   → a note\n```\n$ not a tour line\n",
    );
    let lines: Vec<&str> = cmds.iter().map(|c| c.line.as_str()).collect();
    assert_eq!(
        lines,
        ["lacs a   # exit code 1: diverged", "lacs b --c 2 | jq .d"]
    );
    assert_eq!((cmds[0].exit_code, cmds[1].exit_code), (1, 0));
    assert_eq!(cmds[0].expected, ["some output"]);
    assert_eq!(
        with_flags("lacs run x --json | jq .m", "--horizon 1"),
        "lacs run x --json --horizon 1 | jq .m"
    );
    assert_eq!(
        with_flags("lacs run x", "--horizon 1"),
        "lacs run x --horizon 1"
    );
}

#[test]
fn every_readme_tour_command_works_as_written() {
    let readme = std::fs::read_to_string(repo_root().join("README.md")).expect("README.md");
    let commands = tour_commands(&readme);
    assert!(
        commands.len() >= 10,
        "only {} tour commands found",
        commands.len()
    );
    let dir = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink(repo_root().join("examples"), dir.path().join("examples")).unwrap();
    let binary = env!("CARGO_BIN_EXE_lacs");
    let horizon = std::env::var("LACS_TOUR_HORIZON_S").ok();
    let jq = on_path("jq");
    let mut failures = Vec::new();
    for c in &commands {
        let first = c.line.split_whitespace().next().unwrap_or("");
        if first == "cargo" {
            continue;
        }
        let mut line = c.line.replace("./target/release/lacs", binary);
        if let Some(h) = &horizon {
            let words: Vec<&str> = c.line.split_whitespace().collect();
            let long = matches!(words.get(1..3), Some(["run", _]) | Some(["sweep", _]))
                || matches!(words.get(1..3), Some(["delay", "critical"]));
            // a stated divergence needs the whole horizon to show
            if long && c.exit_code == 0 {
                line = with_flags(&line, &format!("--horizon {h}"));
            }
        }
        if !jq && let Some(at) = line.find("| jq") {
            eprintln!(
                "jq is not installed: running `{}` without its jq stage",
                c.line
            );
            let rest = &line[at + 1..];
            let stage_end = rest.find(" #").map_or(line.len(), |k| at + 1 + k);
            line.replace_range(at..stage_end, "");
        }
        let out = Command::new("bash")
            .args(["-c", &format!("set -o pipefail; {line}")])
            .current_dir(dir.path())
            .output()
            .expect("bash runs");
        let code = out.status.code().unwrap_or(-1);
        let stdout = String::from_utf8_lossy(&out.stdout);
        if code != c.exit_code {
            failures.push(format!(
                "`{}`: exit {code}, README says {}\n{}",
                c.line,
                c.exit_code,
                String::from_utf8_lossy(&out.stderr)
            ));
            continue;
        }
        if horizon.is_none() {
            for want in &c.expected {
                if !stdout.lines().any(|l| l.trim() == want) {
                    failures.push(format!("`{}`: no line `{want}` in\n{stdout}", c.line));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
