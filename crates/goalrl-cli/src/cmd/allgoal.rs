//! `goalrl allgoal CONFIG --out DIR`: the Section 6.2 comparison (all goals learned at once, goal
//! selection strategies against the paper's protocol) and its report: `results.json`,
//! `report.md`, `report.html` (the same text with the figures inline), `figures/*.svg` and `.png`.
//!
//! The computation is `goalrl_repro::allgoal`, the outputs `goalrl_report::allgoal` (charts by
//! `goalrl_draw::compare`); this module is the flags and the terminal.

use anyhow::{bail, Result};
use std::path::PathBuf;

use goalrl_repro::allgoal::AllGoalConfig;

/// The `allgoal` subcommand's flags.
#[derive(clap::Args)]
pub struct AllGoalArgs {
    /// The comparison's config (e.g. experiments/extensions/all-goal.toml).
    pub config: PathBuf,
    /// Output directory (created; locked while the run lasts; its files are replaced).
    #[arg(long, default_value = "out-allgoal")]
    pub out: PathBuf,
    /// A small budget for testing: 2,000 steps per goal, one repeat, short tests.
    #[arg(long)]
    pub quick: bool,
    /// Worker threads (default: one per core). Results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Runs the comparison and writes its outputs.
pub fn execute(args: &AllGoalArgs) -> Result<()> {
    if args.threads == Some(0) {
        bail!("--threads 0: no thread to run on; fix: give at least one thread, or omit --threads for one per core");
    }
    if let Some(n) = args.threads {
        let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
        let max = crate::cmd::run::THREADS_PER_CORE * cores;
        if n > max {
            bail!("--threads {n}: at most {max} on this machine ({cores} cores); results do not depend on it; fix: omit --threads or give at most {max}");
        }
    }
    let origin = args.config.display().to_string();
    let cfg = AllGoalConfig::read(&args.config)?;
    let cfg = if args.quick { cfg.quick() } else { cfg };
    let prepared = cfg.prepare(&origin, args.config.parent())?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()?;
    // Checked config first, then the folder: locked for this run (one run per folder, as for
    // `run` and `reproduce`).
    let dir = goalrl_report::outdir::OutDir::lock(&args.out)?;
    dir.check_planned(goalrl_report::allgoal::ALLGOAL_FILES)?;
    let runs = prepared.config.strategy.len() * prepared.config.repeats as usize;
    eprintln!(
        "allgoal: {} goals, {} real steps per run, {} runs",
        prepared.total_steps() / prepared.config.steps_per_goal,
        goalrl_draw::thousands(prepared.total_steps()),
        runs
    );
    let start = std::time::Instant::now();
    let result = pool.install(|| prepared.run(&|d, n| eprintln!("  run {d}/{n} done")))?;
    let wall = start.elapsed().as_secs_f64();
    // The files are those of ALLGOAL_FILES, checked before the runs.
    goalrl_report::allgoal::write_allgoal(&dir, &result)?;
    println!("{}", goalrl_report::allgoal::summary_table(&result));
    eprintln!(
        "wrote {} (report.md, report.html, results.json, figures/) in {wall:.1} s",
        args.out.display()
    );
    Ok(())
}
