//! `goalrl bench`: speed, printed as one JSON object (see docs/PERFORMANCE.md).

use anyhow::{bail, Result};
use clap::Subcommand;
use rand::{RngExt, SeedableRng};
use std::time::Instant;

use goalrl_sim::{EpuckParams, SimRng, Simulator};

use crate::util::{load_arena, steps_flag};

#[derive(Subcommand)]
pub enum BenchCmd {
    /// Simulator steps per second: new random wheel speeds every step, all sensors read.
    Sim {
        /// Preset name (`goalrl arena list`) or arena TOML file.
        #[arg(long, default_value = "open-5m")]
        arena: String,
        /// Steps to time.
        #[arg(long, default_value_t = 5_000_000)]
        steps: u64,
    },
    /// Dyna-Q (n = 25) on Section 4's space driving the e-puck with a maintenance goal (G1), in
    /// trials of the paper's length with a fresh agent each.
    Learn {
        /// Preset name (`goalrl arena list`) or arena TOML file.
        #[arg(long, default_value = "open-5m")]
        arena: String,
        /// Steps per trial (the paper: 25,000).
        #[arg(long, default_value_t = 25_000)]
        steps: u64,
        /// Trials to time, each with a fresh agent.
        #[arg(long, default_value_t = 10)]
        trials: u64,
    },
    /// The whole reproduction (`goalrl reproduce`) into a new temporary folder, removed
    /// afterwards: wall time, CPU time (user and system, all threads), peak memory and the
    /// run's phases (`timing.json`).
    Reproduce {
        /// The small budget of `reproduce --quick` (2 trials x 2,000 steps).
        #[arg(long)]
        quick: bool,
        /// Worker threads (default: one per core).
        #[arg(long)]
        threads: Option<usize>,
    },
}

/// The steps `goalrl bench sim` runs at most (about 15 minutes at 12 M steps/s).
const BENCH_STEPS: u64 = 10_000_000_000;

/// Runs `goalrl bench …`.
pub fn run(cmd: BenchCmd) -> Result<()> {
    match cmd {
        BenchCmd::Sim { arena, steps } => sim(&arena, steps),
        BenchCmd::Learn { arena, steps, trials } => learn(&arena, steps, trials),
        BenchCmd::Reproduce { quick, threads } => reproduce(quick, threads),
    }
}

/// `bench reproduce`: the reproduction timed as a whole, CPU time beside wall time.
fn reproduce(quick: bool, threads: Option<usize>) -> Result<()> {
    let dir = std::env::temp_dir().join(format!("goalrl-bench-reproduce-{}", std::process::id()));
    if dir.exists() {
        bail!("{} exists; fix: remove it (a bench that was stopped)", dir.display());
    }
    let args = crate::cmd::run::RunArgs::bench(dir.clone(), quick, threads);
    let opts = args.options()?;
    let exps = goalrl_repro::experiment::Experiment::reproduction()?;
    let (cpu0, t0) = (process_cpu_seconds(), Instant::now());
    let done = crate::execute::execute(&exps, &opts);
    let (wall, cpu1) = (t0.elapsed().as_secs_f64(), process_cpu_seconds());
    let phases = std::fs::read_to_string(dir.join("timing.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
    let _ = std::fs::remove_dir_all(&dir);
    done?;
    let cpu = cpu0
        .zip(cpu1)
        .map(|((u0, s0), (u1, s1))| serde_json::json!({"user": u1 - u0, "system": s1 - s0}));
    println!(
        "{}",
        serde_json::json!({
            "quick": quick, "threads": threads.unwrap_or_else(rayon::current_num_threads),
            "wall_seconds": wall, "cpu_seconds": cpu, "peak_rss_kb": peak_rss_kb(),
            "cpu": goalrl_report::machine::cpu_model(), "phases": phases,
        })
    );
    Ok(())
}

/// This process's user and system CPU seconds so far, all threads (Linux: `/proc/self/stat`,
/// whose times are in USER_HZ = 100 ticks a second on every Linux ABI); `None` elsewhere.
fn process_cpu_seconds() -> Option<(f64, f64)> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which may hold spaces) in parentheses: utime is the 14th
    // field of the line, stime the 15th.
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i)?.parse::<f64>().ok().map(|t| t / 100.0);
    Some((tick(11)?, tick(12)?))
}

/// Peak resident memory in KiB (Linux: `VmHWM` of `/proc/self/status`); `None` elsewhere.
fn peak_rss_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// `bench sim`: simulator steps per second on one thread.
fn sim(arena: &str, steps: u64) -> Result<()> {
    steps_flag("--steps", steps, BENCH_STEPS, "a benchmark that ends")?;
    let sim = Simulator::new(load_arena(arena)?, EpuckParams::default())?;
    let mut rng = SimRng::seed_from_u64(1);
    let mut s = sim.initial_state();
    let max = std::f64::consts::PI;
    let t0 = Instant::now();
    for _ in 0..steps {
        let l = rng.random_range(-max..max);
        let r = rng.random_range(-max..max);
        sim.step(&mut s, l, r, &mut rng);
    }
    let secs = t0.elapsed().as_secs_f64();
    std::hint::black_box(&s);
    println!(
        "{}",
        serde_json::json!({"arena": arena, "steps": steps, "seconds": secs, "steps_per_s": steps as f64 / secs, "threads": 1})
    );
    Ok(())
}

/// `bench learn`: real steps and Q-updates per second of the paper's learner on one thread.
fn learn(arena: &str, steps: u64, trials: u64) -> Result<()> {
    steps_flag(
        "--steps",
        steps,
        goalrl_repro::validate::limits::MAX_STEPS,
        "the longest trial the learner runs",
    )?;
    if trials == 0 || trials > goalrl_repro::validate::limits::MAX_TRIALS as u64 {
        bail!(
            "--trials {trials}: give between 1 and {}; fix: e.g. --trials 10",
            goalrl_repro::validate::limits::MAX_TRIALS
        );
    }
    let sim = Simulator::new(load_arena(arena)?, EpuckParams::default())?;
    // The criterion bench's workload (`cargo bench -p goalrl-bench --bench learn`), timed once.
    let mut bench = goalrl::check::bench::LearnBench::new(sim, steps)?;
    let t0 = Instant::now();
    let c = bench.run(trials);
    let secs = t0.elapsed().as_secs_f64();
    println!(
        "{}",
        serde_json::json!({
            "arena": arena, "steps_per_trial": steps, "trials": trials, "planning_steps": c.planning_steps,
            "seconds": secs, "real_steps_per_s": c.steps as f64 / secs, "q_updates_per_s": c.q_updates as f64 / secs,
            "mean_states_seen": c.states_seen as f64 / trials as f64, "threads": 1
        })
    );
    Ok(())
}
