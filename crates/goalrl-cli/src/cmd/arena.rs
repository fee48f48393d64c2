//! `goalrl arena`: the built-in arenas, and drawings of any arena.

use anyhow::Result;
use clap::Subcommand;
use std::path::PathBuf;

use goalrl_sim::{Arena, EpuckParams, Simulator, PRESETS};

use crate::util::{flagged, load_arena, write_figure};
use goalrl_draw as draw;

#[derive(Subcommand)]
pub enum ArenaCmd {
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

/// Runs `goalrl arena …`.
pub fn run(cmd: ArenaCmd) -> Result<()> {
    match cmd {
        ArenaCmd::List => list(),
        ArenaCmd::Draw { arena, out } => {
            let sim = Simulator::new(load_arena(&arena)?, EpuckParams::default())?;
            let svg = draw::arena_svg(&sim, &sim.initial_state(), &[]);
            write_figure(&out, &svg).map_err(|e| flagged("--out", e))?;
            eprintln!("wrote {}", out.display());
            Ok(())
        }
    }
}

/// `arena list`: one line per preset with its size and contents.
fn list() -> Result<()> {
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
