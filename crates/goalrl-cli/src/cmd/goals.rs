//! `goalrl goals`: list, show and compare catalogs; generate goals from experience (SART,
//! Section 3 of the paper).

use anyhow::{bail, Result};
use clap::Subcommand;
use std::path::{Path, PathBuf};
use std::time::Instant;

use goalrl::learn::env::ActionSet;
use goalrl::learn::goal::Catalog;
use goalrl::learn::space::StateSpace;
use goalrl_repro::builtin::{names, one_of, Kind};
use goalrl_sim::{EpuckParams, Simulator};

use crate::util::{flagged, known, load_arena, load_catalog, steps_flag, text_table, unit_interval, write_atomic};

#[derive(Subcommand)]
pub enum GoalsCmd {
    /// For every pair of goals (every type each takes), measured on experience: together,
    /// followed within k steps, excluded; complementary, conflicting or independent.
    Relate(crate::cmd::rules::RelateArgs),
    /// List the built-in catalogs (the paper's goal tables).
    List,
    /// Random-policy experience, clustered into maintenance.toml (states) and achievement.toml
    /// (events), screened and described.
    Generate(GenerateArgs),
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

/// Runs `goalrl goals …`.
pub fn run(cmd: GoalsCmd) -> Result<()> {
    match cmd {
        GoalsCmd::Relate(a) => crate::cmd::rules::relate(a),
        GoalsCmd::List => {
            print!("{}", list_catalogs()?);
            Ok(())
        }
        GoalsCmd::Show { catalog } => {
            print!("{}", show_catalog(&load_catalog(&catalog)?));
            Ok(())
        }
        GoalsCmd::Match { catalog, reference } => {
            let (c, r) = (load_catalog(&catalog)?, load_catalog(&reference)?);
            print!("{}", match_table(&r, &c)?);
            Ok(())
        }
        GoalsCmd::Generate(args) => generate(args),
    }
}

/// `goals generate`'s flags.
#[derive(clap::Args)]
pub struct GenerateArgs {
    /// Preset name (`goalrl arena list`) or arena TOML file.
    #[arg(long, default_value = "open-5m")]
    pub arena: String,
    /// Steps of random experience to cluster.
    #[arg(long, default_value_t = 100_000)]
    pub steps: u64,
    /// SART vigilance, a similarity threshold in [0, 1]: higher gives more clusters.
    #[arg(long, default_value_t = 0.85)]
    pub vigilance: f64,
    /// Vigilance for the events (default: --vigilance).
    #[arg(long)]
    pub event_vigilance: Option<f64>,
    /// Seed of the random experience.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long, default_value = "section4", help = format!("State space: {}", names(Kind::Space).join(", ")))]
    pub space: String,
    #[arg(long, default_value = "section4", help = format!("Action set: {}", names(Kind::ActionSet).join(", ")))]
    pub actions: String,
    /// Flag clusters smaller than this (default 0.02% of the steps).
    #[arg(long)]
    pub min_cluster: Option<u64>,
    /// Output folder for maintenance.toml and achievement.toml.
    #[arg(long)]
    pub out: PathBuf,
}

/// `goals generate`: every flag checked, then experience gathered, clustered, screened and
/// written as two catalogs.
fn generate(a: GenerateArgs) -> Result<()> {
    check_generate_flags(&a)?;
    let GenerateArgs {
        arena,
        steps,
        vigilance,
        event_vigilance,
        seed,
        space,
        actions,
        min_cluster,
        out,
    } = a;
    let sim = Simulator::new(load_arena(&arena)?, EpuckParams::default())?;
    let (space, actions) = space_and_actions(&space, &actions)?;
    // One generation per folder at a time, as for runs: a second is refused at once.
    let dir = goalrl_report::outdir::OutDir::lock(&out)?;
    let files = ["maintenance.toml", "achievement.toml"];
    dir.check_planned(files)?;
    not_over_arena(&dir, &out, &arena, files)?;
    let p = goalrl::goals::generate::GenerateParams {
        steps,
        seed,
        sart: goalrl::goals::sart::SartParams {
            vigilance,
            ..Default::default()
        },
        event_vigilance,
        min_cluster: min_cluster.unwrap_or(0),
        ..Default::default()
    };
    p.sart.validate("--vigilance")?;
    let t0 = Instant::now();
    let (states, events) = match goalrl::goals::generate::generate(&sim, &space, actions, &p) {
        Ok(g) => g,
        Err(e) => {
            // Stopped before writing (a clustering that would not finish): leave no folder.
            dir.abandon();
            return Err(e.into());
        }
    };
    for (c, f) in [(&states, "maintenance.toml"), (&events, "achievement.toml")] {
        write_atomic(&dir.path(f)?, c.to_toml().as_bytes()).map_err(|e| flagged("--out", e))?;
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

/// The numeric flags of `goals generate`: some steps, not too many, vigilances in [0, 1].
fn check_generate_flags(a: &GenerateArgs) -> Result<()> {
    if a.steps == 0 {
        bail!("--steps 0: no experience to gather; fix: gather at least one step, e.g. --steps 100000");
    }
    steps_flag(
        "--steps",
        a.steps,
        goalrl::input::MAX_GENERATE_STEPS,
        "the experience is held in memory, 16 bytes per attribute and step",
    )?;
    unit_interval("--vigilance", a.vigilance)?;
    if let Some(v) = a.event_vigilance {
        unit_interval("--event-vigilance", v)?;
    }
    Ok(())
}

/// The state space and the action set named by `--space` and `--actions`.
fn space_and_actions(space: &str, actions: &str) -> Result<(StateSpace, ActionSet)> {
    known(Kind::Space, space, false)?;
    known(Kind::ActionSet, actions, false)?;
    let space = StateSpace::preset(space)
        .map_err(|_| anyhow::anyhow!("--space {space}: not a state space; fix: use {}", one_of(Kind::Space)))?;
    let actions = ActionSet::preset(actions).map_err(|_| {
        anyhow::anyhow!(
            "--actions {actions}: not an action set; fix: use {}",
            one_of(Kind::ActionSet)
        )
    })?;
    Ok((space, actions))
}

/// The arena file read is not one of the `files` written in `dir` (`--out`).
fn not_over_arena(dir: &goalrl_report::outdir::OutDir, out: &Path, arena: &str, files: [&str; 2]) -> Result<()> {
    if let Ok(input) = std::fs::canonicalize(arena) {
        for f in files {
            if std::fs::canonicalize(dir.path(f)?).is_ok_and(|o| o == input) {
                bail!(
                    "--out {}: would write {f} over the arena file it reads (--arena {arena}); fix: give another --out",
                    out.display()
                );
            }
        }
    }
    Ok(())
}

/// `(0, 1.5, 1)`, with `*` for the attributes the goal leaves free (`free` in its catalog).
fn attributes(g: &goalrl::learn::goal::Goal, space: &StateSpace) -> String {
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
fn validity(g: &goalrl::learn::goal::Goal) -> String {
    match g.valid {
        Some(true) => "yes".to_string(),
        Some(false) if !g.note.is_empty() => format!("no: {}", g.note),
        Some(false) => "no".to_string(),
        None => "?".to_string(),
    }
}

/// The built-in catalogs, one line each.
fn list_catalogs() -> Result<String> {
    let rows = names(Kind::Catalog)
        .into_iter()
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
    let m = goalrl::goals::generate::match_goals(r, c)?;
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
