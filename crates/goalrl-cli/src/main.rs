//! The `goalrl` command line: glue only. Every computation lives in `goalrl-sim` and `goalrl`;
//! this crate parses flags, shows progress, and writes files (atomically).

mod allgoal_cmd;
mod draw;
mod outdir;
mod report;
mod reproduce;

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use goalrl::dynaq::{DynaQ, DynaQParams};
use goalrl::env::{ActionSet, EpuckEnv};
use goalrl::goal::Catalog;
use goalrl::reward::{GoalType, Primitive, RewardParams};
use goalrl::space::StateSpace;
use goalrl::trial::run_trial;
use goalrl_sim::{Arena, EpuckParams, SimRng, Simulator, PRESETS};
use rand::{RngExt, SeedableRng};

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
        cmd: ArenaCmd,
    },
    /// Drive the robot at random (new wheel speeds every step) and write the walk as CSV and/or a
    /// drawing.
    #[command(group = clap::ArgGroup::new("output").required(true).multiple(true).args(["out", "draw"]))]
    Sim {
        /// Preset name (`goalrl arena list`) or arena TOML file.
        #[arg(long, default_value = "open-5m")]
        arena: String,
        /// Steps of 64 ms to simulate.
        #[arg(long, default_value_t = 10_000)]
        steps: u64,
        /// Seed of the random walk (the same seed gives the same walk).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output CSV: one row per step with time (s), position (m), heading (rad), measured wheel
        /// speeds (rad/s) and the binary IR and ground sensors.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also draw the walk in its arena: SVG, or PNG when the name ends in `.png`.
        #[arg(long, value_name = "FILE")]
        draw: Option<PathBuf>,
    },
    /// Reproduce the paper: run every built-in experiment (Tables 1-5, Section 4.1's small
    /// arena, the figures) and write results.json, tables/, figures/, report.md and report.html.
    Reproduce {
        #[command(flatten)]
        run: RunArgs,
    },
    /// Run experiment files (or built-in experiment ids) and write the same outputs.
    Run {
        /// Experiment TOML files, or built-in ids (table1-maintenance, …; see experiments/).
        #[arg(required = true, value_name = "EXPERIMENT")]
        experiments: Vec<String>,
        #[command(flatten)]
        run: RunArgs,
    },
    /// List, show and compare goal catalogs; generate goals from experience (SART).
    Goals {
        #[command(subcommand)]
        cmd: GoalsCmd,
    },
    /// Beyond the paper (Section 6.2): learn a goal catalog all at once with several ways of
    /// choosing the goal to pursue, against the paper's protocol; writes a report.
    Allgoal(allgoal_cmd::AllGoalArgs),
    /// Measure speed; prints one JSON object.
    Bench {
        #[command(subcommand)]
        cmd: BenchCmd,
    },
}

#[derive(clap::Args)]
struct RunArgs {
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
    fn options(&self) -> Result<reproduce::Options> {
        if self.trials == Some(0) {
            bail!("--trials 0: run at least one trial");
        }
        if self.steps == Some(0) {
            bail!("--steps 0: run at least one step");
        }
        if self.threads == Some(0) {
            bail!("--threads 0: use at least one thread, or omit it for one per core");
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
            reproduce::QUICK
        } else {
            goalrl::experiment::Budget::default()
        };
        if self.trials.is_some() {
            budget.trials = self.trials;
        }
        if self.steps.is_some() {
            budget.steps = self.steps;
        }
        Ok(reproduce::Options {
            out: self.out.clone(),
            budget,
            quick: self.quick,
            threads: self.threads,
            force: self.force,
            command: std::env::args().collect::<Vec<_>>().join(" "),
        })
    }
}

/// `--threads` is refused above this many threads per core: the work is CPU-bound (one row a
/// thread), so more threads than cores only cost memory, and creating 100,000 of them hangs.
const THREADS_PER_CORE: usize = 8;

/// Checks a similarity threshold given as a flag.
fn unit_interval(flag: &str, v: f64) -> Result<()> {
    if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
        bail!("{flag} {v}: a vigilance is a similarity threshold in [0, 1]; fix: give e.g. {flag} 0.85 (higher: more clusters)");
    }
    Ok(())
}

/// Refuses a step count above `max`, naming the flag and why.
fn steps_flag(flag: &str, steps: u64, max: u64, why: &str) -> Result<()> {
    if steps > max {
        bail!("{flag} {steps}: more than the {max} steps allowed ({why}); fix: give at most {flag} {max}");
    }
    Ok(())
}

#[derive(Subcommand)]
enum GoalsCmd {
    /// List the built-in catalogs (the paper's goal tables).
    List,
    /// Random-policy experience, clustered into maintenance.toml (states) and achievement.toml
    /// (events), screened and described.
    Generate {
        /// Preset name (`goalrl arena list`) or arena TOML file.
        #[arg(long, default_value = "open-5m")]
        arena: String,
        /// Steps of random experience to cluster.
        #[arg(long, default_value_t = 100_000)]
        steps: u64,
        /// SART vigilance, a similarity threshold in [0, 1]: higher gives more clusters.
        #[arg(long, default_value_t = 0.85)]
        vigilance: f64,
        /// Vigilance for the events (default: --vigilance).
        #[arg(long)]
        event_vigilance: Option<f64>,
        /// Seed of the random experience.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// State space (section4, section5).
        #[arg(long, default_value = "section4")]
        space: String,
        /// Action set (section4, section5).
        #[arg(long, default_value = "section4")]
        actions: String,
        /// Flag clusters smaller than this (default 0.02% of the steps).
        #[arg(long)]
        min_cluster: Option<u64>,
        /// Output folder for maintenance.toml and achievement.toml.
        #[arg(long)]
        out: PathBuf,
    },
    /// Print a catalog as a table: id, attributes, cluster size, valid or why not, description.
    Show {
        /// A built-in catalog (`goalrl goals list`) or a catalog TOML file.
        catalog: String,
    },
    /// For each goal of REFERENCE (e.g. paper-table1), the nearest valid goal of CATALOG.
    Match {
        /// The catalog to search (e.g. one written by `goalrl goals generate`).
        catalog: String,
        /// The goals to look for: a built-in catalog (`goalrl goals list`) or a file.
        reference: String,
    },
}

#[derive(Subcommand)]
enum ArenaCmd {
    /// List the built-in presets with their sizes.
    List,
    /// Draw an arena, the robot at its start pose and its sensor rays.
    Draw {
        /// Preset name (`goalrl arena list`) or arena TOML file.
        arena: String,
        /// Output file: SVG, or PNG when the name ends in `.png`.
        #[arg(long)]
        out: PathBuf,
    },
}

#[derive(Subcommand)]
enum BenchCmd {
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
}

fn main() {
    let cli = Cli::parse();
    if let Err(e) = run(cli) {
        eprintln!("error: {e:#}");
        std::process::exit(2);
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.cmd {
        Cmd::Goals {
            cmd:
                GoalsCmd::Generate {
                    arena,
                    steps,
                    vigilance,
                    event_vigilance,
                    seed,
                    space,
                    actions,
                    min_cluster,
                    out,
                },
        } => {
            if steps == 0 {
                bail!("--steps 0: gather at least one step of experience");
            }
            steps_flag(
                "--steps",
                steps,
                goalrl::validate::limits::MAX_GENERATE_STEPS,
                "the experience is held in memory, 16 bytes per attribute and step",
            )?;
            unit_interval("--vigilance", vigilance)?;
            if let Some(v) = event_vigilance {
                unit_interval("--event-vigilance", v)?;
            }
            let sim = Simulator::new(load_arena(&arena)?, EpuckParams::default())?;
            known("state space", &space, &["section4", "section4-lr", "section5"], false)?;
            known("action set", &actions, &["section4", "section5"], false)?;
            let space = StateSpace::preset(&space).map_err(|_| {
                anyhow::anyhow!("--space {space}: not a state space; fix: use section4, section4-lr or section5")
            })?;
            let actions = ActionSet::preset(&actions).map_err(|_| {
                anyhow::anyhow!("--actions {actions}: not an action set; fix: use section4 or section5")
            })?;
            if out.exists() && !out.is_dir() {
                bail!(
                    "--out {}: is a file, not a folder; fix: give a folder (it is created)",
                    out.display()
                );
            }
            let p = goalrl::generate::GenerateParams {
                steps,
                seed,
                sart: goalrl::sart::SartParams {
                    vigilance,
                    ..Default::default()
                },
                event_vigilance,
                min_cluster: min_cluster.unwrap_or(0),
                ..Default::default()
            };
            p.sart.validate("--vigilance")?;
            let t0 = Instant::now();
            let (states, events) = goalrl::generate::generate(&sim, &space, actions, &p)?;
            for (c, f) in [(&states, "maintenance.toml"), (&events, "achievement.toml")] {
                write_atomic(&out.join(f), c.to_toml().as_bytes()).map_err(|e| flagged("--out", e))?;
                let valid = c.goals.iter().filter(|g| g.valid == Some(true)).count();
                eprintln!(
                    "wrote {} ({} goals, {} valid)",
                    out.join(f).display(),
                    c.goals.len(),
                    valid
                );
            }
            eprintln!("{:.2} s", t0.elapsed().as_secs_f64());
            Ok(())
        }
        Cmd::Goals {
            cmd: GoalsCmd::Match { catalog, reference },
        } => {
            let (c, r) = (load_catalog(&catalog)?, load_catalog(&reference)?);
            print!("{}", match_table(&r, &c)?);
            Ok(())
        }
        Cmd::Goals { cmd: GoalsCmd::List } => {
            print!("{}", list_catalogs()?);
            Ok(())
        }
        Cmd::Goals {
            cmd: GoalsCmd::Show { catalog },
        } => {
            let c = load_catalog(&catalog)?;
            print!("{}", show_catalog(&c));
            Ok(())
        }
        Cmd::Allgoal(args) => allgoal_cmd::execute(&args),
        Cmd::Reproduce { run } => {
            let opts = run.options()?;
            let exps = goalrl::experiment::Experiment::reproduction()?;
            check_run(&exps, &opts)?;
            reproduce::execute(&exps, &opts)
        }
        Cmd::Run { experiments, run } => {
            let opts = run.options()?;
            // Validate every file before any work starts; `execute` then refuses experiments that
            // would write the same output file (two with one id), before anything is written.
            let ids: Vec<&str> = goalrl::experiment::BUILTIN.iter().map(|(id, _)| *id).collect();
            for e in &experiments {
                known("experiment", e, &ids, true)?;
            }
            let exps = experiments
                .iter()
                .map(|p| goalrl::experiment::Experiment::load(p))
                .collect::<std::result::Result<Vec<_>, _>>()?;
            check_run(&exps, &opts)?;
            reproduce::execute(&exps, &opts)
        }
        Cmd::Arena { cmd: ArenaCmd::List } => {
            for (name, _) in PRESETS {
                let a = Arena::preset(name)?;
                let (lo, hi) = a.bounds;
                println!(
                    "{name:<15} {:.2} m x {:.2} m  {:>2} walls/sides, {} cylinders, {} tracks  {}",
                    hi.x - lo.x,
                    hi.y - lo.y,
                    a.segments.len() + a.enclosures.len(),
                    a.cylinders.len(),
                    a.tracks.len(),
                    a.description
                );
            }
            Ok(())
        }
        Cmd::Arena {
            cmd: ArenaCmd::Draw { arena, out },
        } => {
            let sim = Simulator::new(load_arena(&arena)?, EpuckParams::default())?;
            let svg = draw::arena_svg(&sim, &sim.initial_state(), &[]);
            write_figure(&out, &svg).map_err(|e| flagged("--out", e))?;
            eprintln!("wrote {}", out.display());
            Ok(())
        }
        Cmd::Sim {
            arena,
            steps,
            seed,
            out,
            draw,
        } => {
            steps_flag(
                "--steps",
                steps,
                goalrl::validate::limits::MAX_SIM_STEPS,
                "the CSV takes about 100 bytes a step",
            )?;
            let sim = Simulator::new(load_arena(&arena)?, EpuckParams::default())?;
            let mut rng = SimRng::seed_from_u64(seed);
            let mut s = sim.initial_state();
            let max = std::f64::consts::PI;
            let stride = (steps / 5_000).max(1);
            let mut walk = vec![[s.x as f32, s.y as f32]];
            let dt = sim.params().dt;
            let row = |w: &mut dyn Write, t: u64, s: &goalrl_sim::RobotState| -> std::io::Result<()> {
                write!(
                    w,
                    "{:.3},{:.6},{:.6},{:.6},{:.4},{:.4}",
                    t as f64 * dt,
                    s.x,
                    s.y,
                    s.theta,
                    s.wheels[0].measured,
                    s.wheels[1].measured
                )?;
                for i in 0..8 {
                    write!(w, ",{}", s.readings.ir(i) as u8)?;
                }
                for i in 0..3 {
                    write!(w, ",{}", s.readings.dark(i) as u8)?;
                }
                w.write_all(b"\n")
            };
            let start = s;
            // One random step; the walk for --draw keeps at most ~5,000 points.
            let mut go = |s: &mut goalrl_sim::RobotState, t: u64| {
                let l = rng.random_range(-max..=max);
                let r = rng.random_range(-max..=max);
                sim.step(s, l, r, &mut rng);
                if t % stride == 0 || t == steps {
                    walk.push([s.x as f32, s.y as f32]);
                }
            };
            if let Some(out) = &out {
                // Streamed: the trajectory is never held in memory.
                write_atomic_with(out, |w| {
                    w.write_all(CSV_HEADER.as_bytes())?;
                    row(w, 0, &s)?;
                    for t in 1..=steps {
                        go(&mut s, t);
                        row(w, t, &s)?;
                    }
                    Ok(())
                })
                .map_err(|e| flagged("--out", e))?;
                eprintln!("wrote {} ({} steps)", out.display(), steps);
            } else {
                for t in 1..=steps {
                    go(&mut s, t);
                }
            }
            if let Some(file) = &draw {
                let caption = format!(
                    "random walk, seed {seed}, {} steps ({:.0} s) in {}",
                    thousands(steps),
                    steps as f64 * sim.params().dt,
                    sim.arena().name
                );
                let svg = draw::trajectory_svg(&sim, &walk, Some((&start, &s)), &caption);
                write_figure(file, &svg).map_err(|e| flagged("--draw", e))?;
                eprintln!("wrote {}", file.display());
            }
            Ok(())
        }
        Cmd::Bench {
            cmd: BenchCmd::Sim { arena, steps },
        } => {
            steps_flag("--steps", steps, BENCH_STEPS, "a benchmark that ends")?;
            let sim = Simulator::new(load_arena(&arena)?, EpuckParams::default())?;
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
        Cmd::Bench {
            cmd: BenchCmd::Learn { arena, steps, trials },
        } => {
            steps_flag(
                "--steps",
                steps,
                goalrl::validate::limits::MAX_STEPS,
                "the longest trial the learner runs",
            )?;
            if trials == 0 || trials > goalrl::validate::limits::MAX_TRIALS as u64 {
                bail!(
                    "--trials {trials}: give between 1 and {}; fix: e.g. --trials 10",
                    goalrl::validate::limits::MAX_TRIALS
                );
            }
            let sim = Simulator::new(load_arena(&arena)?, EpuckParams::default())?;
            let space = StateSpace::section4();
            let g = Catalog::load("paper-table1")?
                .get("G1")
                .context("G1 in the catalog")?
                .values
                .clone();
            let reward = Primitive::new(GoalType::Maintenance, g, RewardParams::default(), &space)?;
            let dp = DynaQParams::default();
            let mut agent = DynaQ::new(dp, space.num_states(), 5)?;
            let mut env = EpuckEnv::new(sim, space, ActionSet::section4(), 1)?;
            let mut rng = goalrl::rng::rng(1);
            let t0 = Instant::now();
            let (mut updates, mut states) = (0u64, 0usize);
            for _ in 0..trials {
                agent.reset();
                let res = run_trial(&mut env, &reward, &mut agent, steps, 1000, &mut rng, |_, _, _| {});
                std::hint::black_box(res);
                updates += agent.updates();
                states += agent.states_seen();
            }
            let secs = t0.elapsed().as_secs_f64();
            let total = steps * trials;
            println!(
                "{}",
                serde_json::json!({
                    "arena": arena, "steps_per_trial": steps, "trials": trials, "planning_steps": dp.planning_steps,
                    "seconds": secs, "real_steps_per_s": total as f64 / secs, "q_updates_per_s": updates as f64 / secs,
                    "mean_states_seen": states as f64 / trials as f64, "threads": 1
                })
            );
            Ok(())
        }
    }
}

/// The header of `goalrl sim`'s CSV, units in brackets' place after an underscore.
const CSV_HEADER: &str =
    "t_s,x_m,y_m,theta_rad,wL_rad_per_s,wR_rad_per_s,ps0,ps1,ps2,ps3,ps4,ps5,ps6,ps7,gs0,gs1,gs2\n";

/// `12,345`.
pub fn thousands(n: u64) -> String {
    let d = n.to_string();
    let mut s = String::new();
    for (i, c) in d.chars().enumerate() {
        if i > 0 && (d.len() - i) % 3 == 0 {
            s.push(',');
        }
        s.push(c);
    }
    s
}

/// The closest of `candidates` to `name`, when it is close enough to be a misspelling.
fn closest<'a>(name: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(2);
    candidates
        .iter()
        .map(|c| (strsim::levenshtein(&name.to_lowercase(), &c.to_lowercase()), *c))
        .filter(|(d, _)| *d <= limit)
        .min()
        .map(|(_, c)| c)
}

/// Refuses a `kind` name that is neither one of `candidates` nor (when `files`) an existing file,
/// suggesting the closest candidate. Anything else is left to the loader, whose message names
/// the file and the fix.
fn known(kind: &str, name: &str, candidates: &[&str], files: bool) -> Result<()> {
    if candidates.contains(&name) || (files && Path::new(name).exists()) {
        return Ok(());
    }
    if let Some(c) = closest(name, candidates) {
        bail!(
            "unknown {kind} `{name}`: did you mean `{c}`? (built-in: {})",
            candidates.join(", ")
        );
    }
    Ok(())
}

/// An arena preset or file, with a "did you mean" for a misspelt preset.
fn load_arena(name: &str) -> Result<Arena> {
    let presets: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
    known("arena", name, &presets, true)?;
    Ok(Arena::load(name, EpuckParams::default().body_radius)?)
}

/// A built-in catalog or a catalog file, with a "did you mean" for a misspelt name.
fn load_catalog(name: &str) -> Result<Catalog> {
    known("catalog", name, &Catalog::BUILTIN, true)?;
    Ok(Catalog::load(name)?)
}

/// Writes a figure: PNG when `path` ends in `.png`, the SVG text otherwise.
fn write_figure(path: &Path, svg: &str) -> Result<()> {
    let png = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if png {
        let bytes = draw::png(svg).with_context(|| format!("rasterising {}", path.display()))?;
        write_atomic(path, &bytes)
    } else {
        write_atomic(path, svg.as_bytes())
    }
}

/// Left-aligned text columns, two spaces apart, the last column unpadded.
fn text_table(head: &[&str], rows: &[Vec<String>]) -> String {
    use std::fmt::Write as _;
    let n = head.len();
    let w: Vec<usize> = (0..n)
        .map(|i| {
            rows.iter()
                .map(|r| r[i].chars().count())
                .max()
                .unwrap_or(0)
                .max(head[i].chars().count())
        })
        .collect();
    let mut s = String::new();
    let head: Vec<String> = head.iter().map(|h| h.to_string()).collect();
    for r in std::iter::once(&head).chain(rows) {
        let mut line = String::new();
        for (i, cell) in r.iter().enumerate() {
            if i + 1 == n {
                line.push_str(cell);
            } else {
                let _ = write!(line, "{cell:<width$}  ", width = w[i]);
            }
        }
        let _ = writeln!(s, "{}", line.trim_end());
    }
    s
}

/// The steps `goalrl bench sim` runs at most (about 15 minutes at 12 M steps/s).
const BENCH_STEPS: u64 = 10_000_000_000;

/// The whole run, checked before any work: the experiments against each other (ids, output
/// files) and each budget after the flags.
fn check_run(exps: &[goalrl::experiment::Experiment], opts: &reproduce::Options) -> Result<()> {
    goalrl::validate::together(exps)?;
    for e in exps {
        goalrl::validate::limits::budget(e, &opts.budget)?;
    }
    Ok(())
}

/// An output error, prefixed with the flag that named the path and a fix.
fn flagged(flag: &str, e: anyhow::Error) -> anyhow::Error {
    let fix = match e.downcast_ref::<std::io::Error>().map(|e| e.kind()) {
        Some(std::io::ErrorKind::PermissionDenied) => "choose a place you may write to, or fix its permissions",
        _ => "give a path in a folder you can write to (a folder where a file is expected, or a file where a folder is, does not do)",
    };
    anyhow::anyhow!("{flag}: {e:#}; fix: {fix}")
}

/// `(0, 1.5, 1)`, with `*` for the attributes the goal leaves free (`free` in its catalog).
fn attributes(g: &goalrl::goal::Goal, space: &StateSpace) -> String {
    let v: Vec<String> = g
        .values
        .iter()
        .enumerate()
        .map(|(i, x)| {
            if g.constrains(space, i) {
                format!("{x}")
            } else {
                "*".to_string()
            }
        })
        .collect();
    format!("({})", v.join(", "))
}

/// `yes`, `no: why`, `no` or `?`.
fn validity(g: &goalrl::goal::Goal) -> String {
    match g.valid {
        Some(true) => "yes".to_string(),
        Some(false) if !g.note.is_empty() => format!("no: {}", g.note),
        Some(false) => "no".to_string(),
        None => "?".to_string(),
    }
}

/// The built-in catalogs, one line each.
fn list_catalogs() -> Result<String> {
    let rows = Catalog::BUILTIN
        .iter()
        .map(|name| -> Result<Vec<String>> {
            let c = Catalog::load(name)?;
            Ok(vec![
                name.to_string(),
                format!("{:?}", c.kind).to_lowercase(),
                c.goals.len().to_string(),
                c.state_space().name.clone(),
                c.source.clone(),
            ])
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(text_table(&["name", "kind", "goals", "space", "source"], &rows))
}

/// For each goal of `r`, the nearest valid goal of `c`: the same columns as `goals show`, the
/// reference's goal and its match side by side.
fn match_table(r: &Catalog, c: &Catalog) -> Result<String> {
    let m = goalrl::generate::match_goals(r, c)?;
    let rows: Vec<Vec<String>> = m
        .into_iter()
        .map(|(rid, best)| {
            let rg = r.get(&rid).expect("from the catalog");
            let mut row = vec![rid.clone(), attributes(rg, &r.state_space()), rg.meaning.clone()];
            match best.and_then(|(cid, d)| c.get(&cid).map(|g| (g, d))) {
                Some((cg, d)) => row.extend([
                    cg.id.clone(),
                    attributes(cg, &c.state_space()),
                    cg.cluster_size.map(|n| n.to_string()).unwrap_or_else(|| "-".into()),
                    format!("{d:.2}"),
                    cg.meaning.clone(),
                ]),
                None => row.extend(["-", "", "", "", "no valid goal"].map(String::from)),
            }
            row
        })
        .collect();
    let head = format!("{} goal", r.name);
    let nearest = format!("nearest in {}", c.name);
    Ok(format!(
        "{} -> {}\n{}",
        r.name,
        c.name,
        text_table(
            &[
                &head,
                "attributes",
                "meaning",
                &nearest,
                "attributes",
                "cluster",
                "distance",
                "description"
            ],
            &rows
        )
    ))
}

/// A catalog as a text table: id, attributes, cluster size, validity (or why not), description.
fn show_catalog(c: &Catalog) -> String {
    let space = c.state_space();
    let rows: Vec<Vec<String>> = c
        .goals
        .iter()
        .map(|g| {
            vec![
                g.id.clone(),
                attributes(g, &space),
                g.cluster_size.map(|n| n.to_string()).unwrap_or_else(|| "-".into()),
                validity(g),
                g.meaning.clone(),
            ]
        })
        .collect();
    format!(
        "{} ({:?} goals in space {}: {})\n{}",
        c.name,
        c.kind,
        space.name,
        space.names().join(", "),
        text_table(&["id", "attributes", "cluster", "valid", "description"], &rows)
    )
}

/// Writes a file atomically: a temporary file beside it, then a rename, so that an interrupted
/// run never leaves a half-written result.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// [`write_atomic`] with the bytes written by `fill`, streamed through a buffer.
pub fn write_atomic_with(path: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let Some(name) = name else {
        bail!("{}: not a file path", path.display())
    };
    if path.is_dir() {
        bail!("{}: is a folder, not a file", path.display());
    }
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    let f = std::fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
    let mut w = std::io::BufWriter::new(f);
    let written = fill(&mut w).and_then(|_| w.flush());
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(anyhow::Error::new(e).context(format!("writing {}", tmp.display())));
    }
    let f = w.into_inner().map_err(|e| e.into_error())?;
    f.sync_all().ok();
    drop(f);
    std::fs::rename(&tmp, path).with_context(|| format!("renaming {} to {}", tmp.display(), path.display()))?;
    Ok(())
}
