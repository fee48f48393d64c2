//! `goalrl run` and `goalrl reproduce`: validate everything, run (resuming from the journal),
//! then write results, tables, figures and reports, each file atomically. The files' names are
//! `goalrl_repro::outputs`'s (`tables/<experiment>.csv`, `figures/<experiment>/<figure>.svg`), checked
//! to be distinct before anything runs.

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use goalrl_repro::experiment::{BudgetOverrides, Experiment};
use goalrl_repro::figures::{Figure, FigureData};
use goalrl_repro::journal::Journal;
use goalrl_repro::outputs::FigureFile;
use goalrl_repro::pipeline::{RunOutput, RunParams};
use goalrl_repro::runner::count_trials;
use goalrl_repro::sweep::Sweep;

use crate::outdir::OutDir;
use crate::report;
use crate::util::write_atomic;
use goalrl_draw as draw;

/// How `run` and `reproduce` were asked to run.
pub struct Options {
    /// The output directory.
    pub out: PathBuf,
    /// Trials and steps overriding the experiment files.
    pub budget: BudgetOverrides,
    /// `--quick`.
    pub quick: bool,
    /// Worker threads (`None`: one per core).
    pub threads: Option<usize>,
    /// Replace results of another configuration in `out` (`--force`).
    pub force: bool,
    /// The command line, for the report's run details.
    pub command: String,
    /// Compute nothing: every trial must already be in the journal (after the Ray backend or a
    /// merge of shards filled it).
    pub journal_only: bool,
}

/// Runs experiments into `opts.out`: the library's pipeline ([`goalrl_repro::pipeline::run`]),
/// with the journal in the output folder, a progress bar, and every output file written
/// atomically. Every input was validated when `exps` were compiled.
pub fn execute(exps: &[Experiment], opts: &Options) -> Result<()> {
    execute_with(exps, None, opts, |_| Ok(()))
}

/// [`execute`] for a sweep's points: no figures unless the sweep keeps them, the sweep's section
/// in `results.json`, and its tables `sweep.csv` and `summary.csv`. `before(dir)` runs once the
/// folder is locked and checked, before the journal is opened: another process may fill the
/// journal there (the Ray backend), or the merge of shards copies theirs in. With
/// `opts.journal_only`, nothing is computed: every trial must then be in the journal.
pub fn execute_sweep(sweep: &Sweep, opts: &Options, before: impl FnOnce(&OutDir) -> Result<()>) -> Result<()> {
    execute_with(&sweep.experiments, Some(sweep), opts, before)
}

/// [`execute`] and [`execute_sweep`]: check, lock the folder, open the journal, run, then write
/// the results, the sweep's tables and charts, the figures, the reports and the timings.
fn execute_with(
    exps: &[Experiment],
    sweep: Option<&Sweep>,
    opts: &Options,
    before: impl FnOnce(&OutDir) -> Result<()>,
) -> Result<()> {
    let params = RunParams {
        budget: opts.budget,
        quick: opts.quick,
        threads: opts.threads,
        figures: sweep.is_none_or(|s| s.spec.figures),
    };
    // Two experiments writing one file, or a budget that cannot finish, would fail after all
    // the work: refuse them now, before the output directory is created.
    goalrl_repro::pipeline::check(exps, &params)?;
    let t0 = Instant::now();
    let out = &opts.out;
    // Locked for this run until it returns; stale temporaries removed. A folder that holds
    // another configuration's results is refused (or, with --force, emptied) under the lock.
    let dir = OutDir::lock(out)?;
    check_out(exps, opts)?;
    // Every file the run will write, checked before the work (a folder where a file goes, a
    // FIFO, a name too long would otherwise fail after every trial).
    let planned = planned_files(exps, sweep);
    dir.check_planned(planned.iter().map(String::as_str))?;
    before(&dir)?;
    // The journal's own lock, which a Python sweep (`goalrl.sweep(…, journal=…)`, the Ray
    // driver) takes too: taken after `before`, in which the Ray driver holds it.
    let _journal_lock = dir.lock_journal()?;
    let journal = Journal::open(&dir.path("journal.jsonl")?)?;
    if opts.journal_only {
        check_journal_full(exps, opts, &journal, &dir)?;
    }
    on_interrupt(out);
    warn_journal(&journal);
    let bar = progress_bar(count_trials(exps, &opts.budget));
    let output = match sweep {
        Some(s) => goalrl_repro::sweep::run(s, &params, &journal, |_, _| bar.inc(1))?,
        None => goalrl_repro::pipeline::run(exps, &params, &journal, |_, _| bar.inc(1))?,
    };
    bar.finish_and_clear();
    let RunOutput {
        results,
        figures,
        stats,
        ..
    } = output;
    let json = serde_json::to_string_pretty(&results)? + "\n";
    write_atomic(&dir.path("results.json")?, json.as_bytes())?;
    for e in &results.experiments {
        write_atomic(&dir.path(&e.table)?, e.to_csv().as_bytes())?;
    }
    let sweep_svgs = write_sweep(&dir, &results)?;
    let t1 = Instant::now();
    let drawn = write_figures(&dir, exps, &figures)?;
    let t_fig = stats.figure_seconds + t1.elapsed().as_secs_f64();
    let wall = t0.elapsed().as_secs_f64();
    let details = run_details(exps, opts, &stats, wall);
    write_reports(&dir, &results, drawn, sweep_svgs, &details)?;
    write_timing(&dir, &stats, t_fig, wall)?;
    summary(&results, out, stats.trials, stats.resumed, stats.threads, wall);
    Ok(())
}

/// Every file a run of `exps` (a sweep's points when `sweep` is given) writes, relative to its
/// folder.
fn planned_files(exps: &[Experiment], sweep: Option<&Sweep>) -> Vec<String> {
    let mut planned: Vec<String> = ["results.json", "report.md", "report.html", "timing.json"]
        .map(String::from)
        .to_vec();
    planned.extend(exps.iter().flat_map(goalrl_repro::outputs::files));
    if let Some(s) = sweep {
        planned.extend(["sweep.csv".to_string(), "summary.csv".to_string()]);
        for a in &s.axes {
            planned.extend(["svg", "png"].map(|x| goalrl_repro::sweep::chart_file(&a.field, x)));
        }
    }
    planned
}

/// `--journal-only`: refuses to go on unless every job's trials are in the journal.
fn check_journal_full(exps: &[Experiment], opts: &Options, journal: &Journal, dir: &OutDir) -> Result<()> {
    let missing = goalrl_repro::runner::missing(exps, &opts.budget, journal);
    if !missing.is_empty() {
        anyhow::bail!(
            "{} of {} jobs still lack trials in {}; fix: run the same command again (it resumes)",
            missing.len(),
            goalrl_repro::runner::jobs(exps, &opts.budget).len(),
            dir.path("journal.jsonl")?.display()
        );
    }
    Ok(())
}

/// Ctrl-C: every finished trial is already in the journal (one line each, a partial last line
/// is dropped on resume) and result files are only ever renamed into place, so stopping at
/// once leaves a consistent directory. Says how to resume.
fn on_interrupt(out: &Path) {
    let shown = out.display().to_string();
    let _ = ctrlc::set_handler(move || {
        eprintln!("\ninterrupted: finished trials are in {shown}/journal.jsonl; run the same command again to resume");
        std::process::exit(130);
    });
}

/// Warns of journal lines that were dropped (unreadable, or failing their checksum).
fn warn_journal(journal: &Journal) {
    if journal.unreadable() > 0 {
        eprintln!(
            "warning: {} journal lines could not be read (another version?); their trials run again",
            journal.unreadable()
        );
    }
    if journal.corrupt() > 0 {
        eprintln!(
            "warning: {} journal lines failed their checksum (edited or damaged) and were dropped; their trials run again",
            journal.corrupt()
        );
    }
}

/// The trials' progress bar, of `trials` in all.
fn progress_bar(trials: u64) -> ProgressBar {
    let bar = ProgressBar::new(trials);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} {msg:<10} [{bar:40}] {pos}/{len} trials  {elapsed_precise} (eta {eta})",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    bar.set_message("running");
    bar
}

/// A sweep's tables, and its summary drawn: one chart per swept field (SVG and PNG). Returns
/// the charts' `(file, SVG)` for the report (none when `results` are no sweep's).
fn write_sweep(dir: &OutDir, results: &goalrl_repro::results::Results) -> Result<Vec<(String, String)>> {
    let mut sweep_svgs: Vec<(String, String)> = Vec::new();
    if let Some(info) = &results.sweep {
        write_atomic(&dir.path("sweep.csv")?, info.points_csv(results).as_bytes())?;
        write_atomic(&dir.path("summary.csv")?, info.summary_csv().as_bytes())?;
        for chart in info.charts(results) {
            let title = format!("{} / {}: {} by {}", info.id, chart.field, chart.metric, chart.field);
            let svg = draw::sweep_svg(&title, &chart);
            let file = goalrl_repro::sweep::chart_file(&chart.field, "svg");
            write_atomic(&dir.path(&file)?, svg.as_bytes())?;
            let png = draw::png(&svg).with_context(|| format!("rasterising {file}"))?;
            write_atomic(&dir.path(goalrl_repro::sweep::chart_file(&chart.field, "png"))?, &png)?;
            sweep_svgs.push((file, svg));
        }
    }
    Ok(sweep_svgs)
}

/// Draws every figure (in parallel) and writes its SVG and PNG.
fn write_figures(dir: &OutDir, exps: &[Experiment], figures: &[Figure]) -> Result<Vec<Drawn>> {
    let drawn: Vec<Drawn> = figures.par_iter().map(|f| draw_figure(exps, f)).collect();
    drawn.par_iter().try_for_each(|d| -> Result<()> {
        write_atomic(&dir.path(&d.file.svg)?, d.svg.as_bytes())?;
        let png = draw::png(&d.svg).with_context(|| format!("rasterising {}", d.file.svg))?;
        write_atomic(&dir.path(&d.file.png)?, &png)
    })?;
    Ok(drawn)
}

/// The run's details for the reports: the command, when, how long (`wall` seconds), where, the
/// trials and the seeds.
fn run_details(
    exps: &[Experiment],
    opts: &Options,
    stats: &goalrl_repro::pipeline::RunStats,
    wall: f64,
) -> report::RunDetails {
    report::RunDetails {
        command: opts.command.clone(),
        date: utc_now(),
        wall_seconds: wall,
        threads: stats.threads,
        machine: machine(),
        trials: stats.trials,
        resumed: stats.resumed,
        seeds: exps.iter().map(|e| (e.spec.id.clone(), e.spec.seed)).collect(),
    }
}

/// `report.md` and `report.html`, with the figures `drawn`, the sweep's charts and the run's
/// details.
fn write_reports(
    dir: &OutDir,
    results: &goalrl_repro::results::Results,
    drawn: Vec<Drawn>,
    sweep_svgs: Vec<(String, String)>,
    details: &report::RunDetails,
) -> Result<()> {
    let facts: BTreeMap<String, String> = drawn.iter().map(|d| (d.file.svg.clone(), d.facts.clone())).collect();
    let svgs: BTreeMap<String, String> = drawn
        .into_iter()
        .map(|d| (d.file.svg, d.svg))
        .chain(sweep_svgs)
        .collect();
    let extra = report::Extra {
        run: Some(details),
        facts: &facts,
    };
    write_atomic(&dir.path("report.md")?, report::markdown(results, &extra).as_bytes())?;
    write_atomic(
        &dir.path("report.html")?,
        report::html(results, &svgs, &extra).as_bytes(),
    )?;
    Ok(())
}

/// `timing.json`: the run's threads, trials and timings (`t_fig` the figures', `wall` in all).
fn write_timing(dir: &OutDir, stats: &goalrl_repro::pipeline::RunStats, t_fig: f64, wall: f64) -> Result<()> {
    let timing = serde_json::json!({
        "threads": stats.threads, "trials": stats.trials, "resumed_trials": stats.resumed,
        "run_seconds": stats.run_seconds, "results_seconds": stats.results_seconds, "figure_seconds": t_fig, "wall_seconds": wall,
        "trial_seconds_per_experiment": stats.trial_seconds,
    });
    write_atomic(
        &dir.path("timing.json")?,
        (serde_json::to_string_pretty(&timing)? + "\n").as_bytes(),
    )?;
    Ok(())
}

/// What a run in `out` is: each experiment with its trials and steps, and the budget flags. Two
/// runs with the same signature write the same files from the same trials; anything else
/// would mix results of two configurations in one folder.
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
/// budget or other experiments), unless `--force`, which removes the old outputs first. The
/// journal alone is not enough to tell: it is keyed by each row's fingerprint, so stale trials
/// are never reused, but the tables and figures of experiments not in this run would stay.
fn check_out(exps: &[Experiment], opts: &Options) -> Result<()> {
    let path = opts.out.join("results.json");
    if std::fs::symlink_metadata(&path).is_err() {
        return Ok(());
    }
    let text = goalrl_repro::files::read_bounded(
        &path,
        "results.json",
        goalrl_repro::files::MAX_RESULTS_BYTES,
        "remove it (or give another --out): goalrl writes it again",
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
    let (was, now) = (signature(&old["config"], &olds), signature(&config, &news));
    if was == now {
        return Ok(());
    }
    if !opts.force {
        anyhow::bail!(
            "{} holds the results of another run ({}), not of this one ({}); fix: choose a new --out, \
             or add --force to replace them",
            opts.out.display(),
            describe(&olds, &old["config"]),
            describe(&news, &config)
        );
    }
    eprintln!("--force: replacing the results in {}", opts.out.display());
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
        let _ = std::fs::remove_file(opts.out.join(f));
    }
    for d in ["tables", "figures"] {
        let _ = std::fs::remove_dir_all(opts.out.join(d));
    }
    Ok(())
}

/// `3 experiments, 2 trials x 2,000 steps (--quick)`, for the refusal's message.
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
        s.push_str(", --quick");
    }
    s
}

/// The date and time now, UTC, as `2026-12-13 19:44 UTC` (from the system clock; civil date
/// from days since 1970 by Howard Hinnant's algorithm).
fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1_460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + (m <= 2) as i64;
    format!("{y:04}-{m:02}-{d:02} {:02}:{:02} UTC", rem / 3600, rem % 3600 / 60)
}

/// The CPU model (Linux: /proc/cpuinfo; the architecture elsewhere).
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string())
}

/// The machine: CPU model (Linux: /proc/cpuinfo), cores, operating system.
fn machine() -> String {
    let cpu = cpu_model();
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    format!("{cpu}, {cores} cores, {}", std::env::consts::OS)
}

fn summary(r: &goalrl_repro::results::Results, out: &Path, total: u64, resumed: u64, threads: usize, wall: f64) {
    eprintln!(
        "{} trials ({} from the journal) on {} threads in {:.1} s",
        total, resumed, threads, wall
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

/// A drawn figure: its file names, its SVG text, and what the report says below it besides the
/// experiment file's caption (the run's own numbers: steps drawn, map totals).
pub struct Drawn {
    /// The figure's files.
    pub file: FigureFile,
    /// The SVG text.
    pub svg: String,
    /// Facts of this run for the caption.
    pub facts: String,
}

/// A figure's SVG and the facts of this run for its caption. Titles inside the drawings are
/// `<experiment> / <figure>`, so that a figure says whose it is wherever it is copied; the
/// caption is the report's.
fn draw_figure(exps: &[Experiment], f: &Figure) -> Drawn {
    let e = &exps[f.experiment];
    let name = format!("{} / {}", e.spec.id, f.file.id);
    let (svg, facts) = match (&f.data, f.row) {
        (FigureData::Curves { panels }, row) => draw_curves(e, f, &name, panels, row.is_none()),
        (
            FigureData::Trajectory {
                points,
                ends,
                steps,
                long,
            },
            Some(ri),
        ) => {
            let ends = ends.as_deref().map(|(a, b)| (a, b));
            draw_trajectory(&name, &e.rows[ri], points, ends, *steps, *long)
        }
        (FigureData::Opportunity { geometric, rewarded }, Some(ri)) => {
            draw_opportunity(&name, &e.rows[ri], geometric, rewarded, f.trials, f.steps)
        }
        (_, None) => unreachable!("only the learning-curve chart draws no single row"),
    };
    Drawn {
        file: f.file.clone(),
        svg,
        facts,
    }
}

/// Learning curves, SVG and facts: the experiment's chart of every row (`every_row`, titled by
/// the experiment) or a `[[figure]]`'s (titled by its caption).
fn draw_curves(
    e: &Experiment,
    f: &Figure,
    name: &str,
    panels: &[goalrl_repro::figures::CurvePanel],
    every_row: bool,
) -> (String, String) {
    let (trials, steps) = (f.trials, f.steps);
    let window = e.spec.curve_window;
    if every_row {
        let svg = draw::curves_svg(&titled(name, &e.spec.title), window, steps, trials, panels);
        let facts = format!(
            "One panel per row: the share of steps on which the row's reward was σ, in windows of {} steps; \
             line and band: mean ± sd over {trials} trials of {} steps; dashed: the random policy. \
             Each panel has its own y scale.",
            goalrl_draw::thousands(window),
            goalrl_draw::thousands(steps)
        );
        (svg, facts)
    } else {
        let svg = draw::curves_svg(&titled(name, &f.caption), window, steps, trials, panels);
        let facts = format!(
            "Share of steps on which the reward was σ, in windows of {} steps; mean ± sd over {trials} \
             trials; dashed: the random policy.",
            goalrl_draw::thousands(window)
        );
        (svg, facts)
    }
}

/// A row's recorded path (`steps` steps of trial 1, or of the long run), SVG and facts.
fn draw_trajectory(
    name: &str,
    row: &goalrl_repro::experiment::Row,
    points: &[[f32; 2]],
    ends: Option<(&goalrl_sim::RobotState, &goalrl_sim::RobotState)>,
    steps: u64,
    long: bool,
) -> (String, String) {
    let svg = draw::trajectory_svg(&row.sim, points, ends, &format!("{name}: row {}", row.name));
    let which = if long { "one long run" } else { "trial 1" };
    let facts = format!(
        "Drawn: {which} of row {}, {} steps ({:.0} s of robot time) in `{}`.",
        row.name,
        goalrl_draw::thousands(steps),
        steps as f64 * row.sim.params().dt,
        row.arena
    );
    (svg, facts)
}

/// A row's opportunity maps, SVG and facts: where the goal's sensor pattern can be read
/// (`geometric`) beside where the learner received σ (`rewarded`, over `trials` of `steps`).
fn draw_opportunity(
    name: &str,
    row: &goalrl_repro::experiment::Row,
    geometric: &goalrl::goals::opportunity::GeometricMap,
    rewarded: &[f64],
    trials: u32,
    steps: u64,
) -> (String, String) {
    let grid = &geometric.grid;
    let received: f64 = rewarded.iter().sum();
    let cm = grid.cell * 100.0;
    let unit_geo = "share of sampled poses reading the pattern".to_string();
    let unit_rew = format!("steps rewarded per {cm:.0} cm cell, {trials} trials");
    let title_rew = format!("where reward σ was received (row {})", row.name);
    let svg = draw::heatmaps_svg(
        &row.sim,
        grid,
        &format!("{name}: row {}", row.name),
        [
            draw::MapPanel {
                title: "where the goal's sensor pattern can be read",
                unit: &unit_geo,
                values: &geometric.value,
                empty: "no pose reads this pattern",
                decimals: 2,
            },
            draw::MapPanel {
                title: &title_rew,
                unit: &unit_rew,
                values: rewarded,
                empty: "no reward received in any trial",
                decimals: 0,
            },
        ],
    );
    let facts = format!(
        "Left, geometry alone: per {cm:.0} cm cell, the share of sampled poses (positions in the cell, \
         headings in the goal's orientation bucket) at which the robot reads the goal's IR pattern; \
         over the arena {:.3}% of placements do, and the chance of the whole goal state is {:.4}% \
         (the paper's 9 × 9 orientation × speed buckets). Right, what the learner received: {} \
         rewarded steps in {trials} trials of {} steps. The maps differ where the pattern can be read \
         but the learner never earned σ there (it did not go there, or not with the goal's wheel \
         speeds and heading), and where σ was earned although the exact pattern cannot be read \
         (the reward's threshold ρ accepts states near the goal, Equation 4).",
        100.0 * geometric.coverage,
        100.0 * geometric.state_probability,
        goalrl_draw::thousands(received as u64),
        goalrl_draw::thousands(steps)
    );
    (svg, facts)
}

/// `name: text`, or `name` alone when there is no text.
fn titled(name: &str, text: &str) -> String {
    match text.trim() {
        "" => name.to_string(),
        t => format!("{name}: {t}"),
    }
}
