//! `lacs reproduce`: the report of the dissertation's claims, built study by study with a
//! progress bar, resumable, and `--list` of the studies with their expected cost.

use crate::stdout::{errln, outln};
use anyhow::Result;
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use lacs_reproduce::{Category, Event, Options, Study, expected_cost_s, plan, select};
use std::io::IsTerminal;
use std::ops::ControlFlow;
use std::path::Path;
use std::sync::Mutex;
use std::time::Instant;

/// Arguments of `lacs reproduce`.
#[derive(clap::Args)]
pub struct ReproduceArgs {
    /// Output directory (reused: finished studies are kept and only what changed is
    /// recomputed).
    #[arg(long, default_value = "out/reproduce")]
    out: std::path::PathBuf,
    /// Run the paper's resolution (about half an hour on two cores) instead of the default
    /// reduced resolution (`--list` shows both).
    #[arg(long)]
    full: bool,
    /// The default reduced resolution (kept for scripts written before `--full`).
    #[arg(long, hide = true, conflicts_with = "full")]
    quick: bool,
    /// Run only studies whose id starts with this (e.g. `fig4`).
    #[arg(long)]
    only: Option<String>,
    /// Recompute the selected studies even if their stored results are valid.
    #[arg(long)]
    force: bool,
    /// Print the studies with what each computes and its expected cost, and exit.
    #[arg(long)]
    list: bool,
}

/// Runs `lacs reproduce`.
pub fn run(args: &ReproduceArgs) -> Result<u8> {
    if args.list {
        return list(&args.out, args.only.as_deref());
    }
    let opts = Options {
        only: args.only.as_deref(),
        full: args.full,
        force: args.force,
    };
    let progress = Progress::new();
    let (summary, path) = lacs_reproduce::reproduce(&args.out, &opts, &|e| progress.on(e))?;
    progress.finish();
    outln!(
        "{} claims in {} studies ({} resolution) — {}",
        summary.claims.len(),
        summary.studies.len(),
        summary.resolution,
        path.join("index.html").display()
    )?;
    for cat in Category::ALL {
        let n = summary.count_category(cat);
        if n > 0 {
            outln!("  {n:>3} {}", cat.label())?;
        }
    }
    for c in summary
        .claims
        .iter()
        .filter(|c| c.category == Category::DiffersUnexplained)
    {
        outln!(
            "  differs: {} — paper {}, ours {}",
            c.id,
            c.paper,
            c.measured
        )?;
    }
    Ok(0)
}

/// `--list`: every selected study, its expected cost at both resolutions and what each computes.
fn list(out: &Path, only: Option<&str>) -> Result<u8> {
    let studies = select(only)?;
    let cost = |s: &dyn Study, quick| expected_cost_s(out, s, quick);
    let (mut reduced, mut full) = (0.0, 0.0);
    outln!("{:<18} {:>11} {:>11}  title", "study", "default", "--full")?;
    for s in &studies {
        let (r, f) = (cost(s.as_ref(), true), cost(s.as_ref(), false));
        reduced += r;
        full += f;
        outln!(
            "{:<18} {:>11} {:>11}  {}",
            s.id(),
            seconds(r),
            seconds(f),
            s.title()
        )?;
        if let Some(p) = plan::plan_of(s.id()) {
            outln!("{:<18} default: {}", "", p.reduced)?;
            outln!("{:<18} --full:  {}", "", p.full)?;
        }
    }
    outln!(
        "{:<18} {:>11} {:>11}  expected in all (measured on two loaded cores; a stored result costs nothing)",
        "total",
        seconds(reduced),
        seconds(full)
    )?;
    Ok(0)
}

/// A duration for people: "0.4 s", "3 min 20 s".
fn seconds(s: f64) -> String {
    let s = s.max(0.0);
    if s < 60.0 {
        format!("{s:.1} s")
    } else {
        format!("{} min {:02} s", (s / 60.0) as u64, (s % 60.0) as u64)
    }
}

/// The progress display: one bar over the studies, weighted by their expected costs (so its
/// ETA comes from the recorded cost of each study), and one within a long study.
struct Progress {
    /// Whether stderr is a terminal (else plain lines).
    live: bool,
    /// Both bars.
    multi: MultiProgress,
    /// Over the studies, in milliseconds of expected cost.
    studies: ProgressBar,
    /// Within the running study, once it reports steps.
    steps: Mutex<Option<ProgressBar>>,
    /// Expected milliseconds of the finished studies and of the running one; study count.
    state: Mutex<(u64, u64, usize, usize)>,
    /// When the running study started.
    started: Mutex<Instant>,
}

impl Progress {
    fn new() -> Self {
        let live = std::io::stderr().is_terminal();
        let target = if live {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        };
        let multi = MultiProgress::with_draw_target(target);
        let studies = multi.add(ProgressBar::new(0));
        studies.set_style(
            ProgressStyle::with_template(
                "{prefix:>7} [{bar:30}] {percent:>3}% elapsed {elapsed} ETA {eta}  {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        Self {
            live,
            multi,
            studies,
            steps: Mutex::new(None),
            state: Mutex::new((0, 0, 0, 0)),
            started: Mutex::new(Instant::now()),
        }
    }

    fn on(&self, e: Event<'_>) -> ControlFlow<()> {
        let mut st = self.state.lock().unwrap_or_else(|p| p.into_inner());
        match e {
            Event::Planned { studies, reused } => {
                let total: f64 = studies.iter().map(|(_, c)| c).sum();
                self.studies.set_length((total * 1e3) as u64);
                st.3 = studies.len();
                let line = format!(
                    "{} studies to compute (expected {}), {reused} reused from the output directory",
                    studies.len(),
                    seconds(total)
                );
                self.say(&line);
            }
            Event::Started { study, expected_s } => {
                st.1 = (expected_s * 1e3) as u64;
                st.2 += 1;
                *self.started.lock().unwrap_or_else(|p| p.into_inner()) = Instant::now();
                self.studies.set_prefix(format!("{}/{}", st.2, st.3));
                self.studies.set_message(study.title().to_string());
                self.studies.set_position(st.0);
                if !self.live {
                    errln!(
                        "[{}/{}] {} (expected {})",
                        st.2,
                        st.3,
                        study.title(),
                        seconds(expected_s)
                    );
                }
            }
            Event::Step { done, total } => {
                let mut steps = self.steps.lock().unwrap_or_else(|p| p.into_inner());
                let bar = steps.get_or_insert_with(|| {
                    let bar = self.multi.add(ProgressBar::new(total as u64));
                    bar.set_style(
                        ProgressStyle::with_template("        {pos}/{len} runs [{bar:30}]")
                            .unwrap_or_else(|_| ProgressStyle::default_bar())
                            .progress_chars("=> "),
                    );
                    bar
                });
                bar.set_length(total as u64);
                bar.set_position(done as u64);
                let frac = done as f64 / total.max(1) as f64;
                self.studies
                    .set_position(st.0 + (st.1 as f64 * frac.min(1.0)) as u64);
            }
            Event::Finished { study, seconds: s } => {
                st.0 += st.1;
                self.studies.set_position(st.0);
                if let Some(bar) = self.steps.lock().unwrap_or_else(|p| p.into_inner()).take() {
                    bar.finish_and_clear();
                    self.multi.remove(&bar);
                }
                let line = format!("  {} done in {}", study.id(), seconds(s));
                self.say(&line);
            }
        }
        ControlFlow::Continue(())
    }

    /// Prints a line above the bars (or plainly when stderr is not a terminal).
    fn say(&self, line: &str) {
        if self.live {
            let _ = self.multi.println(line);
        } else {
            errln!("{line}");
        }
    }

    fn finish(&self) {
        self.studies.finish_and_clear();
    }
}
