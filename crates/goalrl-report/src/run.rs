//! A run into an output folder, from the validated experiments to the last file: lock the
//! folder, open the journal, run (resuming from it), then write `results.json`, the tables, the
//! sweep's tables and charts, the figures, the reports and the timings, each file atomically.
//! The command line's `run`, `reproduce` and `sweep` and Python's `goalrl.run(..., out=...)` are
//! this one call; a front end adds only its progress display ([`Progress`]).
//!
//! Design decisions:
//!
//! - **Everything refused before any work.** Two experiments writing one file, a budget that
//!   cannot finish ([`goalrl_repro::pipeline::check`]), a folder in use or holding another
//!   configuration's results, and every planned file that could not be written (a folder where
//!   a file goes, a FIFO, a name too long) are errors before the first trial.
//! - **Nothing computed is lost.** Every finished trial is in the journal (one line each, a
//!   partial last line dropped on resume), and result files are only ever renamed into place,
//!   so a run stopped at any moment leaves a consistent folder that the same call resumes.
//! - **The output folder's configuration.** A folder holding the results of another budget or
//!   other experiments is refused unless `force` (which removes the old outputs first): the
//!   journal alone is keyed by each row's fingerprint, so stale trials are never reused, but the
//!   tables and figures of experiments not in this run would stay.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use goalrl::{Error, Result};
use goalrl_repro::experiment::{BudgetOverrides, Experiment};
use goalrl_repro::journal::Journal;
use goalrl_repro::pipeline::{RunOutput, RunParams, RunStats};
use goalrl_repro::results::Results;
use goalrl_repro::runner::count_trials;
use goalrl_repro::sweep::Sweep;

use crate::figures::{write_figures, write_sweep, Drawn};
use crate::files::write_atomic;
use crate::outdir::{out_problem, OutDir};
use crate::report::{self, RunDetails};

/// How a run into an output folder was asked for.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The output folder (created; locked while the run lasts).
    pub out: PathBuf,
    /// Trials and steps overriding the experiment files.
    pub budget: BudgetOverrides,
    /// The quick budget (recorded in `results.json`'s configuration).
    pub quick: bool,
    /// Worker threads (`None`: one per core). Results do not depend on it.
    pub threads: Option<usize>,
    /// Replace the results of another configuration in `out` (default `false`: refused).
    pub force: bool,
    /// The command (or call) that asked for the run, for the report's run details.
    pub command: String,
    /// Compute nothing: every trial must already be in the journal (after another process
    /// filled it: the Ray backend, or a merge of shards).
    pub journal_only: bool,
}

/// What a front end shows while a run goes on. Every method has a default that shows nothing.
pub trait Progress: Sync {
    /// The run starts, with `trials` trials in all (those in the journal included).
    fn start(&self, _trials: u64) {}
    /// One more trial is finished.
    fn trial(&self) {}
    /// The trials are done; the outputs are being written.
    fn finish(&self) {}
    /// Something the user should know that does not stop the run (journal lines dropped, old
    /// results replaced).
    fn notice(&self, _message: &str) {}
}

/// Shows nothing.
pub struct Quiet;
impl Progress for Quiet {}

/// What a finished run gives back: its results and figures, its statistics and wall time.
pub struct Finished {
    /// The run's output, as the pipeline returned it.
    pub output: RunOutput,
    /// Wall time of the whole call, seconds.
    pub wall_seconds: f64,
}

/// Runs `exps` (a sweep's points when `sweep` is given) into `opts.out` (see the module docs).
/// `before(dir)` runs once the folder is locked and checked, before the journal is opened:
/// another process may fill the journal there (the Ray backend), or a merge of shards copies
/// theirs in.
pub fn run_into(
    exps: &[Experiment],
    sweep: Option<&Sweep>,
    opts: &RunOptions,
    progress: &dyn Progress,
    before: impl FnOnce(&OutDir) -> Result<()>,
) -> Result<Finished> {
    let params = RunParams {
        budget: opts.budget,
        quick: opts.quick,
        threads: opts.threads,
        figures: sweep.is_none_or(|s| s.spec.figures),
    };
    goalrl_repro::pipeline::check(exps, &params)?;
    let t0 = Instant::now();
    let dir = OutDir::lock(&opts.out)?;
    check_out(exps, opts, progress)?;
    dir.check_planned(planned_files(exps, sweep).iter().map(String::as_str))?;
    before(&dir)?;
    // The journal's own lock, which a Python sweep's driver takes too: taken after `before`,
    // in which the Ray driver holds it.
    let _journal_lock = dir.lock_journal()?;
    let journal = Journal::open(&dir.path("journal.jsonl")?)?;
    if opts.journal_only {
        check_journal_full(exps, opts, &journal, &dir)?;
    }
    warn_journal(&journal, progress);
    progress.start(count_trials(exps, &opts.budget));
    let output = match sweep {
        Some(s) => goalrl_repro::sweep::run(s, &params, &journal, |_, _| progress.trial())?,
        None => goalrl_repro::pipeline::run(exps, &params, &journal, |_, _| progress.trial())?,
    };
    progress.finish();
    let details = |stats: &RunStats| run_details(exps, opts, stats, t0.elapsed().as_secs_f64());
    // The figures and replays are drawn on as many threads as the trials ran on (`--threads`),
    // not on rayon's global pool of one thread per core.
    let pool = goalrl_repro::pipeline::pool(opts.threads)?;
    pool.install(|| write_outputs(&dir, exps, &opts.budget, &output, t0, details))?;
    Ok(Finished {
        output,
        wall_seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Writes a run's outputs into the locked folder `dir`: `results.json`, the tables, a sweep's
/// tables and charts, the figures (SVG and PNG), `report.md`, `report.html` (with a replay of
/// each figure-bearing row, recorded at `budget`) and `timing.json`. `details` gives the report's run details once the figures are drawn (so that
/// their wall time is the whole call's, `t0` its start).
pub fn write_outputs(
    dir: &OutDir,
    exps: &[Experiment],
    budget: &BudgetOverrides,
    output: &RunOutput,
    t0: Instant,
    details: impl FnOnce(&RunStats) -> RunDetails,
) -> Result<()> {
    let RunOutput {
        results,
        figures,
        stats,
        ..
    } = output;
    let json = serde_json::to_string_pretty(results).map_err(|e| Error::Io {
        file: "results.json".into(),
        message: e.to_string(),
    })? + "\n";
    write_atomic(&dir.path("results.json")?, json.as_bytes())?;
    for e in &results.experiments {
        write_atomic(&dir.path(&e.table)?, e.to_csv().as_bytes())?;
    }
    let sweep_svgs = write_sweep(dir, results)?;
    let t1 = Instant::now();
    let drawn = write_figures(dir, exps, figures)?;
    let t_fig = stats.figure_seconds + t1.elapsed().as_secs_f64();
    let details = details(stats);
    let replays = if figures.is_empty() {
        BTreeMap::new()
    } else {
        crate::replays::replays(exps, results, budget)?
    };
    write_reports(dir, results, drawn, sweep_svgs, &replays, &details)?;
    write_timing(dir, stats, t_fig, t0.elapsed().as_secs_f64())
}

/// Every file a run of `exps` (a sweep's points when `sweep` is given) writes, relative to its
/// folder.
pub fn planned_files(exps: &[Experiment], sweep: Option<&Sweep>) -> Vec<String> {
    let mut planned: Vec<String> = ["results.json", "report.md", "report.html", "timing.json"]
        .map(String::from)
        .to_vec();
    planned.extend(exps.iter().flat_map(goalrl_repro::outputs::files));
    // The comparison of state spaces' charts, written when the run has one (known only from
    // its results), checked whatever.
    for (file, _) in crate::spaces::CHARTS {
        planned.extend(["svg", "png"].map(|x| format!("{file}.{x}")));
    }
    if let Some(s) = sweep {
        planned.extend(["sweep.csv".to_string(), "summary.csv".to_string()]);
        for a in &s.axes {
            planned.extend(["svg", "png"].map(|x| goalrl_repro::sweep::chart_file(&a.field, x)));
        }
    }
    planned
}

/// `journal_only`: refuses to go on unless every job's trials are in the journal.
fn check_journal_full(exps: &[Experiment], opts: &RunOptions, journal: &Journal, dir: &OutDir) -> Result<()> {
    let missing = goalrl_repro::runner::missing(exps, &opts.budget, journal);
    if missing.is_empty() {
        return Ok(());
    }
    Err(out_problem(
        &opts.out,
        format!(
            "{} of {} jobs still lack trials in {}",
            missing.len(),
            goalrl_repro::runner::jobs(exps, &opts.budget).len(),
            dir.path("journal.jsonl")?.display()
        ),
        "run the same command again (it resumes)",
    ))
}

/// Tells of journal lines that were dropped (unreadable, or failing their checksum).
fn warn_journal(journal: &Journal, progress: &dyn Progress) {
    if journal.unreadable() > 0 {
        progress.notice(&format!(
            "{} journal lines could not be read (another version?); their trials run again",
            journal.unreadable()
        ));
    }
    if journal.corrupt() > 0 {
        progress.notice(&format!(
            "{} journal lines failed their checksum (edited or damaged) and were dropped; their trials run again",
            journal.corrupt()
        ));
    }
}

/// The run's details for the reports: the command, when, how long (`wall` seconds), where, the
/// trials and the seeds.
fn run_details(exps: &[Experiment], opts: &RunOptions, stats: &RunStats, wall: f64) -> RunDetails {
    RunDetails {
        command: opts.command.clone(),
        date: crate::machine::utc_now(),
        wall_seconds: wall,
        threads: stats.threads,
        machine: crate::machine::machine(),
        trials: stats.trials,
        resumed: stats.resumed,
        seeds: exps.iter().map(|e| (e.spec.id.clone(), e.spec.seed)).collect(),
        learner_trials: stats.learner_trials.clone(),
    }
}

/// `report.md` and `report.html`, with the figures `drawn`, the sweep's charts and the run's
/// details.
fn write_reports(
    dir: &OutDir,
    results: &Results,
    drawn: Vec<Drawn>,
    sweep_svgs: Vec<(String, String)>,
    replays: &BTreeMap<String, Vec<crate::replays::Replay>>,
    details: &RunDetails,
) -> Result<()> {
    let facts: BTreeMap<String, String> = drawn.iter().map(|d| (d.file.svg.clone(), d.facts.clone())).collect();
    let mut svgs: BTreeMap<String, String> = drawn
        .into_iter()
        .map(|d| (d.file.svg, d.svg))
        .chain(sweep_svgs)
        .collect();
    let extra = report::Extra {
        run: Some(details),
        facts: &facts,
        replays,
    };
    svgs.extend(crate::figures::write_space_charts(
        dir,
        results,
        Some(&details.learner_trials),
    )?);
    write_atomic(&dir.path("report.md")?, report::markdown(results, &extra).as_bytes())?;
    write_atomic(
        &dir.path("report.html")?,
        report::html(results, &svgs, &extra).as_bytes(),
    )
}

/// `timing.json`: the run's threads, trials and timings (`t_fig` the figures', `wall` in all).
fn write_timing(dir: &OutDir, stats: &RunStats, t_fig: f64, wall: f64) -> Result<()> {
    let timing = serde_json::json!({
        "threads": stats.threads, "trials": stats.trials, "resumed_trials": stats.resumed,
        "run_seconds": stats.run_seconds, "results_seconds": stats.results_seconds, "figure_seconds": t_fig, "wall_seconds": wall,
        "trial_seconds_per_experiment": stats.trial_seconds,
        "learner_trials_per_experiment": stats.learner_trials.iter()
            .map(|(id, (n, s))| (id.clone(), serde_json::json!({"trials": n, "seconds": s})))
            .collect::<serde_json::Map<String, serde_json::Value>>(),
    });
    let text = serde_json::to_string_pretty(&timing).expect("plain JSON") + "\n";
    write_atomic(&dir.path("timing.json")?, text.as_bytes())
}

/// What a run in `out` is: each experiment with its trials and steps, and the budget. Two runs
/// with the same signature write the same files from the same trials.
fn signature(config: &serde_json::Value, experiments: &[serde_json::Value]) -> String {
    let mut s = format!(
        "quick {} trials {} steps {} long {}",
        config["quick"], config["trials"], config["steps"], config["long_steps"]
    );
    for e in experiments {
        s.push_str(&format!("; {} {}x{}", e["id"], e["trials"], e["steps"]));
    }
    s
}

/// Refuses to run into a folder that holds the results of another configuration (another
/// budget or other experiments), unless `force`, which removes the old outputs first.
fn check_out(exps: &[Experiment], opts: &RunOptions, progress: &dyn Progress) -> Result<()> {
    let path = opts.out.join("results.json");
    if std::fs::symlink_metadata(&path).is_err() {
        return Ok(());
    }
    let text = goalrl_repro::files::read_bounded(
        &path,
        "results.json",
        goalrl_repro::files::MAX_RESULTS_BYTES,
        "remove it (or give another `out`): goalrl writes it again",
    )?;
    let old: serde_json::Value = serde_json::from_slice(&text).unwrap_or_default();
    let olds = old["experiments"].as_array().cloned().unwrap_or_default();
    let budget = &opts.budget;
    let config = serde_json::json!({
        "quick": opts.quick, "trials": budget.trials, "steps": budget.steps, "long_steps": budget.long_steps,
    });
    let news: Vec<serde_json::Value> = exps
        .iter()
        .map(|e| serde_json::json!({"id": e.spec.id, "trials": e.trials(budget), "steps": e.steps(budget)}))
        .collect();
    if signature(&old["config"], &olds) == signature(&config, &news) {
        return Ok(());
    }
    if !opts.force {
        return Err(out_problem(
            &opts.out,
            format!(
                "holds the results of another run ({}), not of this one ({})",
                describe(&olds, &old["config"]),
                describe(&news, &config)
            ),
            "choose a new `out`, or add `force` to replace them",
        ));
    }
    progress.notice(&format!("replacing the results in {} (force)", opts.out.display()));
    remove_outputs(&opts.out);
    Ok(())
}

/// Removes a run's outputs from `out` (for `force`).
fn remove_outputs(out: &Path) {
    for f in [
        "results.json",
        "report.md",
        "report.html",
        "timing.json",
        "journal.jsonl",
        "sweep.csv",
        "summary.csv",
        goalrl_repro::sweep::shard::MANIFEST,
    ] {
        let _ = std::fs::remove_file(out.join(f));
    }
    for d in ["tables", "figures"] {
        let _ = std::fs::remove_dir_all(out.join(d));
    }
}

/// `3 experiments, 2 trials x 2,000 steps (quick)`, for the refusal's message.
fn describe(exps: &[serde_json::Value], config: &serde_json::Value) -> String {
    let ids: Vec<String> = exps
        .iter()
        .map(|e| e["id"].as_str().unwrap_or("?").to_string())
        .collect();
    let sizes: std::collections::BTreeSet<String> = exps
        .iter()
        .map(|e| {
            let steps = e["steps"]
                .as_u64()
                .map(goalrl_draw::thousands)
                .unwrap_or_else(|| e["steps"].to_string());
            format!("{} trials x {steps} steps", e["trials"])
        })
        .collect();
    let mut s = match ids.len() {
        0 => "no experiments".to_string(),
        1..=3 => ids.join(", "),
        n => format!("{n} experiments: {}, …", ids[..2].join(", ")),
    };
    s.push_str(&format!("; {}", sizes.into_iter().collect::<Vec<_>>().join(" / ")));
    if config["quick"] == serde_json::Value::Bool(true) {
        s.push_str(", quick budget");
    }
    s
}
