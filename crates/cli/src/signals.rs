//! SIGINT, SIGTERM and SIGHUP: remove this process's temporary output, then exit with
//! 128 + the signal's number, as a shell reports a process ended by that signal.

/// Starts a thread that waits for SIGINT, SIGTERM or SIGHUP and then removes the temporaries of
/// unfinished outputs ([`lacs_report::output::remove_temporaries_and_exit`]). Outputs already in
/// place stay; an interrupted sweep keeps its finished points and resumes with `--resume`.
#[cfg(unix)]
pub fn clean_up_on_termination() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    // Without the handler a signal still ends the process; the next run removes what it left.
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            lacs_report::output::remove_temporaries_and_exit(128 + signal);
        }
    });
}

/// Elsewhere the default handling stays; the next run removes what an interrupted one left.
#[cfg(not(unix))]
pub fn clean_up_on_termination() {}
