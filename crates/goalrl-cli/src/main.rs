//! The `goalrl` command line: glue only. Every computation lives in `goalrl-sim`, `goalrl` and
//! `goalrl-repro`; this crate parses flags (one module per subcommand, [`cmd`]), shows
//! progress, renders reports and figures, and writes files (atomically).

mod cmd;
mod execute;
mod util;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "goalrl",
    version,
    about = "Open-ended RL with task-independent goal-type rewards, on a built-in e-puck simulator",
    long_about = "Open-ended RL with task-independent goal-type rewards (Dhakan et al., \"Intrinsic \
        Rewards for Maintenance, Approach, Avoidance and Achievement Goal Types\", Frontiers in \
        Neurorobotics 12:63, 2018, doi:10.3389/fnbot.2018.00063), on a built-in e-puck simulator.\n\n\
        Start with `goalrl reproduce --out out`, then open out/report.html."
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// List and draw arenas.
    Arena {
        #[command(subcommand)]
        cmd: cmd::arena::ArenaCmd,
    },
    /// Drive the robot at random (new wheel speeds every step) and write the walk as CSV and/or a
    /// drawing.
    Sim(cmd::sim::SimArgs),
    /// Reproduce the paper: run every built-in experiment (Tables 1-5, Section 4.1's small
    /// arena, the figures) and write results.json, tables/, figures/, report.md and report.html.
    Reproduce {
        /// Experiment files (or built-in ids) to run beside the reproduction, in the same report:
        /// e.g. the sensitivity runs of experiments/sensitivity/granularity/ and nine-values/,
        /// whose comparison of state spaces and claims need their defaults in the same run.
        #[arg(long = "with", value_name = "EXPERIMENT", num_args = 1..)]
        with: Vec<String>,
        #[command(flatten)]
        run: cmd::run::RunArgs,
    },
    /// Run experiment files (or built-in experiment ids) and write the same outputs.
    Run {
        #[arg(
            required = true,
            value_name = "EXPERIMENT",
            help = format!("Experiment TOML files, or built-in ids: {}", goalrl_repro::builtin::experiment_ids().join(", "))
        )]
        experiments: Vec<String>,
        #[command(flatten)]
        run: cmd::run::RunArgs,
    },
    /// Re-run one trial of one row of an experiment and write it to watch: an animated SVG
    /// (.svg), an HTML page with play/pause and a time slider (.html), or the recording (.json).
    Replay(cmd::replay::ReplayArgs),
    /// Run a sweep file (a grid or list of changes to an experiment): here, as one shard
    /// (--shard K/N, joined by `goalrl sweep merge`), or on a Ray cluster (--backend ray).
    Sweep(cmd::sweep::SweepArgs),
    /// List, show and compare goal catalogs; generate goals from experience (SART).
    Goals {
        #[command(subcommand)]
        cmd: cmd::goals::GoalsCmd,
    },
    /// Generate compound rules from experience (the paper's Section 6.1), or show its regions.
    Rules {
        #[command(subcommand)]
        cmd: cmd::rules::RulesCmd,
    },
    /// Beyond the paper (Section 6.2): learn a goal catalog all at once with several ways of
    /// choosing the goal to pursue, against the paper's protocol; writes a report.
    Allgoal(cmd::allgoal::AllGoalArgs),
    /// Measure speed; prints one JSON object.
    Bench {
        #[command(subcommand)]
        cmd: cmd::bench::BenchCmd,
    },
}

fn main() {
    let cli = Cli::parse();
    let done = match cli.cmd {
        Cmd::Arena { cmd } => cmd::arena::run(cmd),
        Cmd::Sim(args) => cmd::sim::run(args),
        Cmd::Reproduce { with, run } => cmd::run::reproduce(with, run),
        Cmd::Run { experiments, run } => cmd::run::run(experiments, run),
        Cmd::Replay(args) => cmd::replay::run(args),
        Cmd::Sweep(args) => cmd::sweep::run(args),
        Cmd::Goals { cmd } => cmd::goals::run(cmd),
        Cmd::Rules { cmd } => cmd::rules::run(cmd),
        Cmd::Allgoal(args) => cmd::allgoal::execute(&args),
        Cmd::Bench { cmd } => cmd::bench::run(cmd),
    };
    if let Err(e) = done {
        eprintln!("error: {}", util::worded(&e));
        std::process::exit(2);
    }
}
