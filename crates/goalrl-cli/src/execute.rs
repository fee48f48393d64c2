//! `goalrl run`, `reproduce` and `sweep`: the output library's run into a folder
//! ([`goalrl_report::run_into`]: validate, lock, run resuming from the journal, write every
//! output atomically), with a progress bar, Ctrl-C's message and a summary on the terminal.

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::Path;

use goalrl_report::report;
use goalrl_report::{OutDir, Progress, RunOptions};
use goalrl_repro::experiment::Experiment;
use goalrl_repro::sweep::Sweep;

/// How `run` and `reproduce` were asked to run (the output library's options).
pub type Options = RunOptions;

/// Runs experiments into `opts.out` (see [`goalrl_report::run`]).
pub fn execute(exps: &[Experiment], opts: &Options) -> Result<()> {
    execute_with(exps, None, opts, |_| Ok(()))
}

/// [`execute`] for a sweep's points. `before(dir)` runs once the folder is locked and checked,
/// before the journal is opened (the Ray backend fills the journal there; a merge copies the
/// shards' in). With `opts.journal_only`, nothing is computed.
pub fn execute_sweep(sweep: &Sweep, opts: &Options, before: impl FnOnce(&OutDir) -> Result<()>) -> Result<()> {
    execute_with(&sweep.experiments, Some(sweep), opts, before)
}

/// The progress bar and notices of a run on the terminal.
struct Bar(ProgressBar);

impl Progress for Bar {
    fn start(&self, trials: u64) {
        self.0.set_length(trials);
        self.0.set_message("running");
        self.0.reset_elapsed();
    }
    fn trial(&self) {
        self.0.inc(1);
    }
    fn finish(&self) {
        self.0.finish_and_clear();
    }
    fn notice(&self, message: &str) {
        self.0.suspend(|| eprintln!("warning: {message}"));
    }
}

/// The trials' progress bar.
fn progress_bar() -> Bar {
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} {msg:<10} [{bar:40}] {pos}/{len} trials  {elapsed_precise} (eta {eta})",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    Bar(bar)
}

/// [`execute`] and [`execute_sweep`]: the library's run, the library's errors kept typed (the
/// command line words them as flags: `crate::util::worded`).
fn execute_with(
    exps: &[Experiment],
    sweep: Option<&Sweep>,
    opts: &Options,
    before: impl FnOnce(&OutDir) -> Result<()>,
) -> Result<()> {
    on_interrupt(&opts.out);
    let bar = progress_bar();
    // `before` speaks anyhow (the Ray backend's and the merge's errors); carried through the
    // library's callback and given back as they were.
    let mut failed: Option<anyhow::Error> = None;
    let run = goalrl_report::run_into(exps, sweep, opts, &bar, |dir| {
        before(dir).map_err(|e| {
            let message = format!("{e:#}");
            failed = Some(e);
            goalrl::Error::Io {
                file: dir_name(dir),
                message,
            }
        })
    });
    let done = match (run, failed) {
        (Err(_), Some(e)) => return Err(e),
        (r, _) => r?,
    };
    let stats = &done.output.stats;
    summary(
        &done.output.results,
        &opts.out,
        stats.trials,
        stats.resumed,
        stats.threads,
        done.wall_seconds,
    );
    Ok(())
}

/// The folder's name, for an error carried through the library.
fn dir_name(dir: &OutDir) -> String {
    dir.path("results.json")
        .ok()
        .and_then(|p| p.parent().map(|d| d.display().to_string()))
        .unwrap_or_default()
}

/// Ctrl-C: every finished trial is already in the journal and result files are only ever
/// renamed into place, so stopping at once leaves a consistent directory. Says how to resume.
fn on_interrupt(out: &Path) {
    let shown = out.display().to_string();
    let _ = ctrlc::set_handler(move || {
        eprintln!("\ninterrupted: finished trials are in {shown}/journal.jsonl; run the same command again to resume");
        std::process::exit(130);
    });
}

fn summary(r: &goalrl_repro::results::Results, out: &Path, total: u64, resumed: u64, threads: usize, wall: f64) {
    eprintln!(
        "{} trials ({} from the journal) on {} thread{} in {:.1} s",
        total,
        resumed,
        threads,
        if threads == 1 { "" } else { "s" },
        wall
    );
    let width = r.experiments.iter().map(|e| e.id.len()).max().unwrap_or(0).max(24);
    // A sweep may have thousands of points: the first ten, then a count (all are in the report).
    const SHOWN: usize = 10;
    for e in r.experiments.iter().take(SHOWN) {
        let line = report::score_line(&e.agreement);
        eprintln!("  {:<width$} {:>2} rows  {line}", e.id, e.goals.len());
    }
    if r.experiments.len() > SHOWN {
        eprintln!("  … and {} more experiments (report.md)", r.experiments.len() - SHOWN);
    }
    if r.agreement.numbers.of > 0 {
        let rows: usize = r
            .experiments
            .iter()
            .filter(|e| !e.sensitivity)
            .map(|e| e.goals.len())
            .sum();
        eprintln!(
            "  {:<width$} {rows:>2} rows  {}",
            "all (sensitivity runs aside)",
            report::score_line(&r.agreement)
        );
    }
    let figures = if r.sweep.is_some() || r.experiments.iter().any(|e| !e.figures.is_empty()) {
        ", figures/"
    } else {
        ""
    };
    let sweep = if r.sweep.is_some() {
        ", sweep.csv, summary.csv"
    } else {
        ""
    };
    eprintln!(
        "wrote {}/report.html (and report.md, results.json, tables/{figures}{sweep})",
        out.display()
    );
}
