//! `goalrl rules generate | regions` and `goalrl goals relate`: compound rules the robot
//! generates for itself (the paper's Section 6.1). Glue only: the work is in
//! `goalrl::goals::regions`, `goalrl::goals::relate` and `goalrl::goals::rulegen`.

use anyhow::{bail, Result};
use clap::{Args, Subcommand};
use std::path::{Path, PathBuf};

use goalrl::goals::regions::RegionParams;
use goalrl::goals::relate::{RelateParams, Verdict};
use goalrl::goals::rulegen::RuleGenParams;
use goalrl::goals::sart::SartParams;
use goalrl::learn::env::{ActionSet, EpuckEnv};
use goalrl::learn::goal::Catalog;
use goalrl::learn::reward::RewardParams;
use goalrl::learn::space::StateSpace;
use goalrl_sim::{EpuckParams, Simulator};

use crate::util::{
    flagged, known, load_arena, load_catalog, steps_flag, text_table, thousands, unit_interval, write_atomic,
};
use goalrl_repro::builtin::Kind;

/// The flags' defaults are the library's (a recorded command line leaves them out).
const DEFAULT_VIGILANCE: f64 = goalrl::goals::sart::DEFAULT_VIGILANCE;
/// Region SART's vigilance ([`goalrl::goals::regions::RegionParams`]'s default).
const DEFAULT_REGION_VIGILANCE: f64 = goalrl::goals::regions::DEFAULT_REGION_VIGILANCE;
/// The relations' horizon ([`goalrl::goals::relate::RelateParams`]'s default).
const DEFAULT_K: u64 = goalrl::goals::relate::DEFAULT_K;

/// `goalrl rules …`.
#[derive(Subcommand)]
pub enum RulesCmd {
    /// Generate compound rules from random-policy experience: regions of the sensed states, each
    /// mapped to the generated goal that leads soonest to a compound goal; checked by the rule
    /// checker and written in the rules format (with the two generated catalogs beside it).
    Generate {
        #[command(flatten)]
        exp: ExperienceArgs,
        #[command(flatten)]
        gen: GenArgs,
        /// The compound goal, as `maintain G3` (default: the hub of the goal relations).
        #[arg(long)]
        target: Option<String>,
        /// Output rules file (`NAME.toml`); `NAME-states.toml` and `NAME-events.toml` are written
        /// beside it. NAME names the rule set.
        #[arg(long)]
        out: PathBuf,
    },
    /// Print the regions of random-policy experience: condition, words, share of the steps.
    Regions {
        #[command(flatten)]
        exp: ExperienceArgs,
        /// Region SART vigilance (coarse: default 0.6).
        #[arg(long, default_value_t = DEFAULT_REGION_VIGILANCE)]
        region_vigilance: f64,
    },
}

/// Random-policy experience: arena, steps, seed, space, actions.
#[derive(Args)]
pub struct ExperienceArgs {
    /// Preset name (`goalrl arena list`) or arena TOML file.
    #[arg(long)]
    arena: String,
    /// Steps of random experience.
    #[arg(long, default_value_t = 100_000)]
    steps: u64,
    /// Seed of the random experience.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// State space (Section 5's by default, as the paper's compound rules).
    #[arg(long, default_value = "section5")]
    space: String,
    /// Action set.
    #[arg(long, default_value = "section5")]
    actions: String,
}

/// Rule generation's tuning flags.
#[derive(Args)]
pub struct GenArgs {
    /// Goal SART vigilance.
    #[arg(long, default_value_t = DEFAULT_VIGILANCE)]
    vigilance: f64,
    /// Region SART vigilance (coarse).
    #[arg(long, default_value_t = DEFAULT_REGION_VIGILANCE)]
    region_vigilance: f64,
    /// Horizon k of the relations, steps.
    #[arg(long, default_value_t = DEFAULT_K)]
    k: u64,
}

/// `goalrl goals relate`.
#[derive(Args)]
pub struct RelateArgs {
    /// Goal catalogs (built-in names or files) in one state space; every goal of every type it
    /// takes is a candidate.
    #[arg(required = true, value_name = "CATALOG")]
    catalogs: Vec<String>,
    /// The experience: an arena (preset or file) driven by a uniformly random policy, or a CSV of
    /// recorded state vectors whose header names the catalogs' attributes.
    #[arg(long)]
    experience: String,
    /// Steps of random experience (for an arena).
    #[arg(long, default_value_t = 100_000)]
    steps: u64,
    /// Seed of the random experience (for an arena).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Action set of the random policy (for an arena).
    #[arg(long, default_value = "section5")]
    actions: String,
    /// Horizon k, steps.
    #[arg(long, default_value_t = DEFAULT_K)]
    k: u64,
    /// Lift λ > 1 of a complementary (≥ λ) or conflicting (≤ 1/λ) relation.
    #[arg(long, default_value_t = 1.5)]
    lift: f64,
    /// Print only pairs with this verdict (complementary, conflicting, independent).
    #[arg(long)]
    only: Option<String>,
}

struct Experience {
    sim: Simulator,
    space: StateSpace,
    actions: ActionSet,
}

fn experience(e: &ExperienceArgs) -> Result<Experience> {
    if e.steps == 0 {
        bail!("--steps 0: no experience to gather; fix: gather at least one step, e.g. --steps 100000");
    }
    steps_flag(
        "--steps",
        e.steps,
        goalrl::input::MAX_GENERATE_STEPS,
        "the experience is held in memory, 16 bytes per attribute and step",
    )?;
    known(Kind::Space, &e.space, false)?;
    known(Kind::ActionSet, &e.actions, false)?;
    let space = StateSpace::preset(&e.space).map_err(|_| {
        anyhow::anyhow!(
            "--space {}: not a state space; fix: use section4, section4-lr or section5",
            e.space
        )
    })?;
    let actions = ActionSet::preset(&e.actions).map_err(|_| {
        anyhow::anyhow!(
            "--actions {}: not an action set; fix: use section4 or section5",
            e.actions
        )
    })?;
    let sim = Simulator::new(load_arena(&e.arena)?, EpuckParams::default())?;
    Ok(Experience { sim, space, actions })
}

/// The command line as it should be recorded: no binary path, the output as given.
fn recorded(args: &[(&str, String)]) -> String {
    let mut s = "goalrl rules generate".to_string();
    for (f, v) in args {
        s.push_str(&format!(" --{f} {v}"));
    }
    s
}

/// Runs `goalrl rules …`.
pub fn run(cmd: RulesCmd) -> Result<()> {
    match cmd {
        RulesCmd::Generate { exp, gen, target, out } => generate(&exp, &gen, target, &out),
        RulesCmd::Regions { exp, region_vigilance } => regions(&exp, region_vigilance),
    }
}

/// `goalrl rules generate`: checks the flags, generates the rules and writes them with their two
/// catalogs beside them, then says what was made.
fn generate(exp: &ExperienceArgs, gen: &GenArgs, target: Option<String>, out: &Path) -> Result<()> {
    unit_interval("--vigilance", gen.vigilance)?;
    unit_interval("--region-vigilance", gen.region_vigilance)?;
    if gen.k == 0 {
        bail!("--k 0: the horizon is at least one step; fix: give e.g. --k 8");
    }
    let stem = rule_set_name(out)?;
    let e = experience(exp)?;
    let files = [format!("{stem}-states.toml"), format!("{stem}-events.toml")];
    let p = gen_params(exp, gen, target.clone());
    let g = goalrl::goals::rulegen::generate(&e.sim, &e.space, e.actions, &stem, [&files[0], &files[1]], &p)?;
    let header = generated_header(exp, gen, target.as_deref(), out);
    let dir = out
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let mut states = g.states.clone();
    let mut events = g.events.clone();
    for c in [&mut states, &mut events] {
        c.source = format!("{} (for the rules in {stem}.toml)", c.source);
    }
    write_atomic(out, g.rules_toml(&header).as_bytes()).map_err(|e| flagged("--out", e))?;
    write_atomic(&dir.join(&files[0]), states.to_toml().as_bytes()).map_err(|e| flagged("--out", e))?;
    write_atomic(&dir.join(&files[1]), events.to_toml().as_bytes()).map_err(|e| flagged("--out", e))?;
    print_generated(&g);
    eprintln!("wrote {} (and {}, {} beside it)", out.display(), files[0], files[1]);
    Ok(())
}

/// The rule set's name: the stem of `--out`, which must be a `.toml` file named by an id.
fn rule_set_name(out: &Path) -> Result<String> {
    let stem = out.file_stem().and_then(|s| s.to_str()).unwrap_or_default().to_string();
    if out.extension().and_then(|e| e.to_str()) != Some("toml") || stem.is_empty() {
        bail!(
            "--out {}: not a rules file name; fix: give a name ending in .toml, e.g. --out maze.toml",
            out.display()
        );
    }
    goalrl_sim::input::check_id(&stem).map_err(|e| {
        anyhow::anyhow!(
            "--out {}: the file name names the rule set: {e}; fix: {}",
            out.display(),
            goalrl_sim::input::ID_FIX
        )
    })?;
    Ok(stem)
}

/// Rule generation's parameters from the flags (the library's defaults for the rest).
fn gen_params(exp: &ExperienceArgs, gen: &GenArgs, target: Option<String>) -> RuleGenParams {
    RuleGenParams {
        goals: goalrl::goals::generate::GenerateParams {
            steps: exp.steps,
            seed: exp.seed,
            sart: SartParams {
                vigilance: gen.vigilance,
                ..SartParams::default()
            },
            ..Default::default()
        },
        regions: RegionParams {
            sart: SartParams {
                vigilance: gen.region_vigilance,
                ..SartParams::default()
            },
            ..RegionParams::default()
        },
        relate: RelateParams {
            k: gen.k,
            ..RelateParams::default()
        },
        target,
        ..RuleGenParams::default()
    }
}

/// The rules file's header: the command line that regenerates it (flags left at their defaults
/// left out, the output as given unless absolute) and a warning not to edit it.
fn generated_header(exp: &ExperienceArgs, gen: &GenArgs, target: Option<&str>, out: &Path) -> Vec<String> {
    // The output as given, unless absolute (no path of this machine goes into the file).
    let shown = if out.is_absolute() {
        PathBuf::from(out.file_name().unwrap_or_default())
    } else {
        out.to_path_buf()
    };
    let mut args = vec![
        ("arena", exp.arena.clone()),
        ("steps", exp.steps.to_string()),
        ("seed", exp.seed.to_string()),
    ];
    if exp.space != "section5" {
        args.push(("space", exp.space.clone()));
    }
    if exp.actions != "section5" {
        args.push(("actions", exp.actions.clone()));
    }
    if gen.vigilance != DEFAULT_VIGILANCE {
        args.push(("vigilance", gen.vigilance.to_string()));
    }
    if gen.region_vigilance != DEFAULT_REGION_VIGILANCE {
        args.push(("region-vigilance", gen.region_vigilance.to_string()));
    }
    if gen.k != DEFAULT_K {
        args.push(("k", gen.k.to_string()));
    }
    if let Some(t) = target {
        args.push(("target", format!("\"{t}\"")));
    }
    args.push(("out", shown.display().to_string()));
    vec![
        format!(
            "Generated by `{}` (goalrl {}).",
            recorded(&args),
            env!("CARGO_PKG_VERSION")
        ),
        "Do not edit: regenerate with the command above (a test checks that it gives these bytes).".to_string(),
    ]
}

/// Says on stderr what was generated: the regions, the target, each rule and the regions
/// without one.
fn print_generated(g: &goalrl::goals::rulegen::GeneratedRules) {
    eprintln!(
        "{} regions, target {} ({}); {} rules:",
        g.regions.len(),
        g.target.0,
        g.target.1,
        g.choices.len()
    );
    for (r, c) in g.spec.rules.iter().zip(&g.choices) {
        eprintln!(
            "  {:<5} {:>5.1}%  when {}  ->  {} {} (lift {:.2}, opportunity {:.0}%)",
            c.region,
            100.0 * c.region_share,
            r.when,
            r.ty.as_str(),
            r.goal,
            c.lift,
            100.0 * c.opportunity
        );
    }
    for s in &g.skipped {
        eprintln!("  no rule: {s}");
    }
}

/// `goalrl rules regions`: the regions of random-policy experience, as a table on stdout.
fn regions(exp: &ExperienceArgs, region_vigilance: f64) -> Result<()> {
    unit_interval("--region-vigilance", region_vigilance)?;
    let e = experience(exp)?;
    let mut env = EpuckEnv::new(e.sim.clone(), e.space.clone(), e.actions, exp.seed)?;
    let x = goalrl::goals::generate::gather(&mut env, exp.steps, exp.seed);
    let p = RegionParams {
        sart: SartParams {
            vigilance: region_vigilance,
            ..SartParams::default()
        },
        ..RegionParams::default()
    };
    let regions = goalrl::goals::regions::find(&x.states, &e.space, &p)?;
    let rows: Vec<Vec<String>> = regions
        .iter()
        .map(|r| {
            vec![
                r.id.clone(),
                thousands(r.steps),
                format!("{:.1}%", 100.0 * r.share),
                r.condition.clone(),
                r.words.clone(),
            ]
        })
        .collect();
    print!(
        "{}",
        text_table(&["region", "steps", "share", "condition", "in words"], &rows)
    );
    Ok(())
}

/// Reads recorded state vectors: a CSV whose header names the space's attributes (any order,
/// other columns ignored).
fn read_states(path: &str, space: &StateSpace) -> Result<Vec<f64>> {
    let text = goalrl::Error::read_config(path)?;
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap_or_default().split(',').map(str::trim).collect();
    let cols: Vec<usize> = space
        .names()
        .iter()
        .map(|n| {
            head.iter().position(|h| h == n).ok_or_else(|| {
                anyhow::anyhow!(
                    "--experience {path}: the header has no column `{n}`; fix: name the columns {}",
                    space.names().join(",")
                )
            })
        })
        .collect::<Result<_>>()?;
    let mut out = Vec::new();
    for (i, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        for &c in &cols {
            let v: f64 = cells
                .get(c)
                .and_then(|s| s.parse().ok())
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| {
                    anyhow::anyhow!(
                        "--experience {path}: line {}: column {} is not a finite number; fix: write the experience CSV as goalrl writes it (finite numbers only)",
                        i + 2,
                        c + 1
                    )
                })?;
            out.push(v);
        }
    }
    if out.is_empty() {
        bail!("--experience {path}: no rows; fix: record at least two states");
    }
    Ok(out)
}

/// Runs `goalrl goals relate`.
pub fn relate(a: RelateArgs) -> Result<()> {
    let cats: Vec<Catalog> = a.catalogs.iter().map(|c| load_catalog(c)).collect::<Result<_>>()?;
    let space = cats[0].state_space();
    if let Some(c) = cats.iter().find(|c| c.state_space().names() != space.names()) {
        bail!(
            "{}: in space `{}`, the first catalog in `{}`; fix: relate catalogs of one state space",
            c.name,
            c.state_space().name,
            space.name
        );
    }
    let only = match a.only.as_deref() {
        None => None,
        Some("complementary") => Some(Verdict::Complementary),
        Some("conflicting") => Some(Verdict::Conflicting),
        Some("independent") => Some(Verdict::Independent),
        Some(o) => bail!("--only {o}: fix: give complementary, conflicting or independent"),
    };
    let p = RelateParams {
        k: a.k,
        lift: a.lift,
        ..RelateParams::default()
    };
    p.validate("--k/--lift").map_err(|e| anyhow::anyhow!("{e}"))?;
    let states = if a.experience.ends_with(".csv") {
        read_states(&a.experience, &space)?
    } else {
        let e = experience(&ExperienceArgs {
            arena: a.experience.clone(),
            steps: a.steps,
            seed: a.seed,
            space: space.name.clone(),
            actions: a.actions.clone(),
        })?;
        let mut env = EpuckEnv::new(e.sim, space.clone(), e.actions, a.seed)?;
        goalrl::goals::generate::gather(&mut env, a.steps, a.seed).states
    };
    let cands = goalrl::goals::relate::candidates(&cats, &RewardParams::default())?;
    let bits = goalrl::goals::relate::rewarded(&cands, &states, &space);
    let rel = goalrl::goals::relate::relate(&bits, &p)?;
    let rows: Vec<Vec<String>> = rel
        .iter()
        .filter(|r| only.is_none_or(|v| v == r.verdict))
        .map(|r| {
            vec![
                cands[r.a].label(),
                cands[r.b].label(),
                r.n_a.to_string(),
                r.n_b.to_string(),
                format!("{:.2}", r.together),
                format!("{:.2}", r.follows_ab),
                format!("{:.2}", r.follows_ba),
                format!("{:.2}", r.excludes_ab),
                format!("{:.2}", r.excludes_ba),
                r.verdict.as_str().to_string(),
            ]
        })
        .collect();
    println!(
        "# {} candidates, {} pairs over {} steps; k = {}, lift = {} (docs/EXTENSIONS.md)",
        cands.len(),
        rel.len(),
        states.len() / space.len(),
        p.k,
        p.lift
    );
    print!(
        "{}",
        text_table(
            &["a", "b", "n_a", "n_b", "together", "a->b", "b->a", "a excl b", "b excl a", "verdict"],
            &rows
        )
    );
    Ok(())
}
