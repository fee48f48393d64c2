//! The pipeline as one call: compiled experiments in, results with their verdicts and figure
//! data out. [`reproduce`] is the paper's reproduction (what `goalrl reproduce` runs);
//! [`run`] runs any experiments.
//!
//! The steps, in order:
//!
//! 1. refuse experiments that would write the same output file ([`crate::outputs::check`]) and
//!    budgets that cannot finish ([`crate::validate::limits::budget`]) — before any work;
//! 2. run every trial of every row, its random-policy baseline and the long figure runs on a
//!    rayon pool of `threads` threads ([`crate::runner::run_all`]), taking finished trials from
//!    the store (the [`Journal`]) and adding new ones to it;
//! 3. assemble `results.json`: metrics, the paper's values, the verdicts (learned, pattern,
//!    matched numbers, the baseline test) and the agreement score ([`crate::results::assemble`]),
//!    then the paper's claims tested on them ([`crate::claims::paper::evaluate`]) and the
//!    experiments that vary a default's state space compared ([`crate::spaces::compare`]);
//! 4. compute every figure's data ([`crate::figures::figures`]) and add to the results what is
//!    measured from it (an opportunity map's two maps compared, [`crate::figures::record`]).
//!
//! Design decision: the pipeline writes no files but the journal. Rendering (SVG, PNG, reports)
//! and the output folder's rules (locking, atomic writes, refusing another configuration's
//! folder) are the caller's, so that the CLI and the Python package share every number and
//! differ only in how they show them. Results do not depend on `threads`: every trial's seed
//! derives from its coordinates, and results are gathered in a fixed order.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use goalrl::error::{Error, Result};

use crate::experiment::{BudgetOverrides, Experiment, TrialRecord};
use crate::figures::Figure;
use crate::journal::Journal;
use crate::results::Results;
use crate::runner::{count_trials, run_all, RowRun, TrialStore};

/// How a run is asked to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RunParams {
    /// Trials and steps overriding the experiment files'.
    pub budget: BudgetOverrides,
    /// Whether `budget` is [`BudgetOverrides::QUICK`] (recorded in `results.json`).
    pub quick: bool,
    /// Worker threads (`None`: one per core). Results do not depend on it.
    pub threads: Option<usize>,
    /// Whether to compute figure data (the geometric maps cast rays from every cell of the
    /// arena); without it [`RunOutput::figures`] is empty. [`reproduce`] always computes them.
    pub figures: bool,
}

/// How long each step took and how much was reused: for the report's run details and
/// `timing.json`. Wall-clock seconds; they depend on the machine, the results do not.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunStats {
    /// Worker threads used.
    pub threads: usize,
    /// Trials of the run (baselines and long runs included).
    pub trials: u64,
    /// Of those, taken from the journal.
    pub resumed: u64,
    /// Seconds running trials.
    pub run_seconds: f64,
    /// Seconds assembling the results.
    pub results_seconds: f64,
    /// Seconds computing figure data.
    pub figure_seconds: f64,
    /// Per experiment, the seconds its trials took (the CPU time of the workers that ran them).
    pub trial_seconds: BTreeMap<String, f64>,
    /// Per experiment, the learner's chain trials run in this call (not taken from the journal)
    /// and the seconds they took: the time per learner trial the report's comparison of state
    /// spaces shows.
    pub learner_trials: BTreeMap<String, (u64, f64)>,
}

/// What a run returns: everything a report or a plot needs.
#[derive(Debug)]
pub struct RunOutput {
    /// `results.json`'s content.
    pub results: Results,
    /// Per experiment and row, the finished trials.
    pub runs: Vec<Vec<RowRun>>,
    /// Every figure's data, in the order of [`crate::outputs::figures`].
    pub figures: Vec<Figure>,
    /// Timings and reuse.
    pub stats: RunStats,
}

/// Runs `exps` (see the module docs), keeping finished trials in `store`; `on_trial` is called
/// from worker threads after each trial, with whether it came from the store.
pub fn run(
    exps: &[Experiment],
    params: &RunParams,
    store: &dyn TrialStore,
    on_trial: impl Fn(&TrialRecord, bool) + Sync,
) -> Result<RunOutput> {
    check(exps, params)?;
    let pool = pool(params.threads)?;
    let budget = &params.budget;
    let resumed = AtomicU64::new(0);
    let per_exp = Mutex::new(BTreeMap::<String, f64>::new());
    let learner = Mutex::new(BTreeMap::<String, (u64, f64)>::new());
    let t0 = Instant::now();
    let runs = pool.install(|| {
        run_all(exps, budget, store, |rec, was_resumed, secs| {
            if was_resumed {
                resumed.fetch_add(1, Ordering::Relaxed);
            }
            *per_exp.lock().expect("lock").entry(rec.experiment.clone()).or_default() += secs;
            let chain = matches!(rec.trial, crate::experiment::TrialId::Chain(_));
            if !was_resumed && chain && rec.policy == crate::experiment::Policy::Learner {
                let mut l = learner.lock().expect("lock");
                let entry = l.entry(rec.experiment.clone()).or_default();
                entry.0 += 1;
                entry.1 += secs;
            }
            on_trial(rec, was_resumed);
        })
    })?;
    let run_seconds = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut results = pool.install(|| crate::results::assemble(exps, &runs, budget, params.quick));
    results.claims = crate::claims::paper::evaluate(&results.experiments);
    results.spaces = crate::spaces::compare::compare(&results.experiments);
    let results_seconds = t1.elapsed().as_secs_f64();
    let t2 = Instant::now();
    let figures = if params.figures {
        pool.install(|| crate::figures::figures(exps, &runs, budget))
    } else {
        Vec::new()
    };
    crate::figures::record(&mut results, &figures);
    let stats = RunStats {
        threads: pool.current_num_threads(),
        trials: count_trials(exps, budget),
        resumed: resumed.load(Ordering::Relaxed),
        run_seconds,
        results_seconds,
        figure_seconds: t2.elapsed().as_secs_f64(),
        trial_seconds: per_exp.into_inner().expect("lock"),
        learner_trials: learner.into_inner().expect("lock"),
    };
    Ok(RunOutput {
        results,
        runs,
        figures,
        stats,
    })
}

/// The rayon pool a run works in: `threads` threads (`None`: one per core).
pub fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| {
            Error::parameter(
                "threads",
                format!("cannot start the thread pool: {e}"),
                "give fewer threads",
            )
        })
}

/// Step 1: what can be refused before any work.
pub fn check(exps: &[Experiment], params: &RunParams) -> Result<()> {
    crate::outputs::check(exps)?;
    for e in exps {
        crate::validate::limits::budget(e, &params.budget)?;
    }
    Ok(())
}

/// Reproduces the paper: every built-in experiment (Tables 1–5, Section 4.1's small arena) with
/// its random-policy baseline, and Tables 2 and 3 again with rewards on the state vector
/// ([`Experiment::reproduction`]). With `journal_dir`, finished trials are kept in its
/// `journal.jsonl` (created with the folder when missing) and an interrupted reproduction
/// resumes from them.
pub fn reproduce(params: &RunParams, journal_dir: Option<&Path>) -> Result<RunOutput> {
    let exps = Experiment::reproduction()?;
    let params = &RunParams {
        figures: true,
        ..*params
    };
    check(&exps, params)?;
    match journal_dir {
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
            let journal = Journal::open(&dir.join("journal.jsonl"))?;
            run(&exps, params, &journal, |_, _| {})
        }
        None => run(&exps, params, &crate::runner::NoStore, |_, _| {}),
    }
}

// The tests of this module: tests/integration/pipeline.rs.
