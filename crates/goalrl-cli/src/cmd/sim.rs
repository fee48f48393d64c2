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
    let mut s = sim.initial_state();
    let mut walk = Walk {
        sim: &sim,
        rng: SimRng::seed_from_u64(seed),
        steps,
        stride: (steps / 5_000).max(1),
        points: vec![[s.x as f32, s.y as f32]],
    };
    let dt = sim.params().dt;
    let start = s;
    if let Some(out) = &out {
        // Streamed: the trajectory is never held in memory.
        write_atomic_with(out, |w| {
            w.write_all(CSV_HEADER.as_bytes())?;
            csv_row(w, 0, dt, &s)?;
            for t in 1..=steps {
                walk.step(&mut s, t);
                csv_row(w, t, dt, &s)?;
            }
            Ok(())
        })
        .map_err(|e| flagged("--out", e))?;
        eprintln!("wrote {} ({} steps)", out.display(), steps);
    } else {
        for t in 1..=steps {
            walk.step(&mut s, t);
        }
    }
    if let Some(file) = &draw {
        let caption = format!(
            "random walk, seed {seed}, {} steps ({:.0} s) in {}",
            thousands(steps),
            steps as f64 * sim.params().dt,
            sim.arena().name
        );
        let svg = draw::trajectory_svg(&sim, &walk.points, Some((&start, &s)), &caption);
        write_figure(file, &svg).map_err(|e| flagged("--draw", e))?;
        eprintln!("wrote {}", file.display());
    }
    Ok(())
}

/// The random walk: uniformly random wheel speeds in [−π, π] each step, and the points kept
/// for `--draw` (at most ~5,000: every `stride`-th step and the last).
struct Walk<'a> {
    sim: &'a Simulator,
    rng: SimRng,
    steps: u64,
    stride: u64,
    points: Vec<[f32; 2]>,
}

impl Walk<'_> {
    /// One random step `t` of the robot at `s`.
    fn step(&mut self, s: &mut goalrl_sim::RobotState, t: u64) {
        let max = std::f64::consts::PI;
        let l = self.rng.random_range(-max..=max);
        let r = self.rng.random_range(-max..=max);
        self.sim.step(s, l, r, &mut self.rng);
        if t % self.stride == 0 || t == self.steps {
            self.points.push([s.x as f32, s.y as f32]);
        }
    }
}

/// One row of the CSV ([`CSV_HEADER`]): step `t`'s time (steps of `dt`), pose, measured wheel
/// speeds and binary sensors.
fn csv_row(w: &mut dyn Write, t: u64, dt: f64, s: &goalrl_sim::RobotState) -> std::io::Result<()> {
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
}
