//! `lacs completions` and `lacs man`: a shell completion script and a roff man page, both
//! derived from the one command definition, so they cannot fall behind the flags.

use crate::stdout::outln;
use anyhow::{Context, Result};
use clap_complete::Shell;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes the completion script of `command` for `shell` to stdout.
pub fn completions(mut command: clap::Command, shell: Shell) -> Result<u8> {
    let name = command.get_name().to_string();
    let mut out = Vec::new();
    clap_complete::generate(shell, &mut command, name, &mut out);
    std::io::stdout().write_all(&out)?;
    Ok(0)
}

/// Writes the man page of `command` (section 1) to stdout, or, with `out`, `lacs.1` and one page
/// per subcommand (`lacs-run.1`, `lacs-delay-critical.1`, …) into that directory, printing the
/// paths written.
pub fn man(command: clap::Command, out: Option<&Path>) -> Result<u8> {
    let Some(dir) = out else {
        let mut page = Vec::new();
        clap_mangen::Man::new(command).render(&mut page)?;
        std::io::stdout().write_all(&page)?;
        return Ok(0);
    };
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut written = Vec::new();
    write_pages(command, dir, &mut written)?;
    for path in written {
        outln!("{}", path.display())?;
    }
    Ok(0)
}

/// Writes the page of `command` (named by its `bin_name`, spaces as dashes) and of every visible
/// subcommand below it.
fn write_pages(command: clap::Command, dir: &Path, written: &mut Vec<PathBuf>) -> Result<()> {
    let name = command
        .get_bin_name()
        .unwrap_or(command.get_name())
        .replace(' ', "-");
    let page_command = command.clone().display_name(name.clone());
    let mut page = Vec::new();
    clap_mangen::Man::new(page_command).render(&mut page)?;
    let path = dir.join(format!("{name}.1"));
    std::fs::write(&path, page).with_context(|| format!("writing {}", path.display()))?;
    written.push(path);
    for sub in command.get_subcommands().filter(|s| !s.is_hide_set()) {
        let sub = sub.clone().bin_name(format!("{name} {}", sub.get_name()));
        write_pages(sub, dir, written)?;
    }
    Ok(())
}
