//! `goalrl sim`: a random walk in an arena, written as CSV and/or drawn.

use anyhow::Result;
use rand::{RngExt, SeedableRng};
use std::io::Write;
use std::path::PathBuf;

use goalrl_sim::{EpuckParams, SimRng, Simulator};

use crate::util::{flagged, load_arena, steps_flag, thousands, write_atomic_with, write_figure};
use goalrl_draw as draw;

/// `goalrl sim`'s flags: at least one of `--out` and `--draw`.
#[derive(clap::Args)]
#[command(group = clap::ArgGroup::new("output").required(true).multiple(true).args(["out", "draw"]))]
pub struct SimArgs {
    /// Preset name (`goalrl arena list`) or arena TOML file.
    #[arg(long, default_value = "open-5m")]
    pub arena: String,
    /// Steps of 64 ms to simulate.
    #[arg(long, default_value_t = 10_000)]
    pub steps: u64,
    /// Seed of the random walk (the same seed gives the same walk).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output CSV: one row per step with time (s), position (m), heading (rad), measured wheel
    /// speeds (rad/s) and the binary IR and ground sensors.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also draw the walk in its arena: SVG, or PNG when the name ends in `.png`.
    #[arg(long, value_name = "FILE")]
    pub draw: Option<PathBuf>,
}

/// The header of `goalrl sim`'s CSV, units in brackets' place after an underscore.
const CSV_HEADER: &str =
    "t_s,x_m,y_m,theta_rad,wL_rad_per_s,wR_rad_per_s,ps0,ps1,ps2,ps3,ps4,ps5,ps6,ps7,gs0,gs1,gs2\n";

/// Runs `goalrl sim`.
pub fn run(args: SimArgs) -> Result<()> {
    let SimArgs {
        arena,
        steps,
        seed,
        out,
        draw,
    } = args;
    steps_flag(
        "--steps",
        steps,
        goalrl::input::MAX_SIM_STEPS,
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
