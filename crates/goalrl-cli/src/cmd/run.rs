//! `goalrl reproduce` and `goalrl run`: the flags they share, checked before any work; the run
//! itself is [`crate::execute::execute`].

use anyhow::{bail, Result};
use std::path::PathBuf;

use crate::execute;

#[derive(clap::Args)]
pub struct RunArgs {
    /// Output directory (created; an interrupted run in it is resumed).
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// A small budget for testing: 2 trials x 2,000 steps, long runs of 4,000 steps.
    #[arg(long)]
    quick: bool,
    /// Trials per row (overrides the files and --quick).
    #[arg(long)]
    trials: Option<u32>,
    /// Steps per trial (overrides the files and --quick).
    #[arg(long)]
    steps: Option<u64>,
    /// Worker threads (default: one per core). Results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Replace the results in --out even when they are of another budget or other experiments
    /// (without it such a run is refused, so that results are never mixed).
    #[arg(long)]
    force: bool,
}

impl RunArgs {
    /// The arguments `goalrl bench reproduce` runs the reproduction with.
    pub fn bench(out: PathBuf, quick: bool, threads: Option<usize>) -> Self {
        RunArgs {
            out,
            quick,
            trials: None,
            steps: None,
            threads,
            force: false,
        }
    }

    pub fn options(&self) -> Result<execute::Options> {
        if self.trials == Some(0) {
            bail!("--trials 0: no trial to run; fix: run at least one trial, e.g. --trials 10 (the paper's)");
        }
        if self.steps == Some(0) {
            bail!("--steps 0: no step to run; fix: run at least one step, e.g. --steps 25000 (the paper's)");
        }
        if self.threads == Some(0) {
            bail!(
                "--threads 0: no thread to run on; fix: give at least one thread, or omit --threads for one per core"
            );
        }
        if let Some(n) = self.threads {
            let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
            let max = THREADS_PER_CORE * cores;
            if n > max {
                bail!(
                    "--threads {n}: at most {max} on this machine ({THREADS_PER_CORE} per core, {cores} cores); \
                     results do not depend on the thread count, more threads only cost memory; \
                     fix: omit --threads for one per core, or give at most {max}"
                );
            }
        }
        let mut budget = if self.quick {
            goalrl_repro::experiment::BudgetOverrides::QUICK
        } else {
            goalrl_repro::experiment::BudgetOverrides::default()
        };
        if self.trials.is_some() {
            budget.trials = self.trials;
        }
        if self.steps.is_some() {
            budget.steps = self.steps;
        }
        Ok(execute::Options {
            out: self.out.clone(),
            budget,
            quick: self.quick,
            threads: self.threads,
            force: self.force,
            command: std::env::args().collect::<Vec<_>>().join(" "),
            journal_only: false,
        })
    }
}

/// `--threads` is refused above this many threads per core: the work is CPU-bound (one row a
/// thread), so more threads than cores only cost memory, and creating 100,000 of them hangs.
pub const THREADS_PER_CORE: usize = 8;

/// `goalrl reproduce`: the paper's experiments (and the state-vector sensitivity runs), with the
/// experiments of `--with` beside them.
pub fn reproduce(with: Vec<String>, run: RunArgs) -> Result<()> {
    let opts = run.options()?;
    let mut exps = goalrl_repro::experiment::Experiment::reproduction()?;
    exps.extend(load_all(&with)?);
    execute::execute(&exps, &opts)
}

/// `goalrl run`: experiment files or built-in ids.
pub fn run(experiments: Vec<String>, run: RunArgs) -> Result<()> {
    let opts = run.options()?;
    execute::execute(&load_all(&experiments)?, &opts)
}

/// Every experiment file or id, validated before any work starts (a misspelt built-in id gets
/// the library's "did you mean"); `execute` then refuses experiments that would write the same
/// output file (two with one id), before anything is written.
fn load_all(experiments: &[String]) -> Result<Vec<goalrl_repro::experiment::Experiment>> {
    Ok(experiments
        .iter()
        .map(|p| goalrl_repro::experiment::Experiment::load(p))
        .collect::<std::result::Result<Vec<_>, _>>()?)
}
