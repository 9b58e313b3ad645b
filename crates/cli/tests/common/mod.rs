//! Helpers shared by the end-to-end tests of the `lacs` binary.

use std::process::{Command, Output};

/// Runs the `lacs` binary built for these tests.
pub fn lacs(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lacs"))
        .args(args)
        .output()
        .expect("lacs runs")
}

/// Parses stdout as one JSON object, with the output in the panic message when it is not.
pub fn json(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not one JSON object ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

/// Asserts the exit code, with `context` and the command's stderr in the panic message.
pub fn assert_exit(out: &Output, code: i32, context: &str) {
    assert_eq!(
        out.status.code(),
        Some(code),
        "{context}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}
