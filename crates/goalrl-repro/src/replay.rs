//! A trial to watch: one trial of one row re-run step for step, with what the robot did at each
//! step recorded — its pose, its sensors, the action it took and the reward it got — as plain
//! data ([`Recording`]) that `goalrl-draw` animates (an HTML replay with play/pause and a time
//! slider, or an animated SVG) and that serialises as JSON for anything else.
//!
//! A trial is a pure function of the experiment, its row, the trial's coordinates and its start
//! pose ([`crate::experiment`]): re-running it gives the very trial the results came from, so
//! nothing is stored during a run to make a replay. Trial `n` of a row's chain starts where trial
//! `n − 1` ended, so [`record`] runs the trials before it first (without recording), then the
//! trial itself through [`Experiment::run_row_trial_watched`] — the runner's own code path, the
//! same random numbers. The recording carries the trial's metrics and end pose, and
//! [`Recording::agrees_with`] / [`Recording::agrees_with_results`] check them against the
//! journal's record or `results.json`, so a replay that drifted from its results is refused
//! rather than shown.
//!
//! Design decisions:
//!
//! - **What a frame holds.** The robot's pose `(x, y, θ)`, the eight IR sensors (raw value,
//!   distance to the surface each ray hits capped at the ray's length, and the binary bit the
//!   learner sees), the ground sensors, the action taken and the step's reward with whether it
//!   was σ. About 110 bytes in memory; the drawings quantise further.
//! - **How many frames.** At most [`DEFAULT_FRAMES`] (2,000) by default: every `k`-th step with
//!   `k = ⌈steps / 2,000⌉` (13 for the paper's 25,000-step trials). That is a minute of
//!   animation at 30 frames a second, and an HTML replay of 105–145 kB (an animated SVG of
//!   110–230 kB, the JSON ~0.5 MB), small enough to embed one per figure-bearing row of a
//!   report (eleven in the reproduction). The robot drives at most π rad/s × 2 cm = 6.3 cm/s,
//!   4 mm a step, so frames 13 steps apart are at most ~5 cm apart: smooth in the 5 m arena,
//!   jumpy in the 25 cm one, where [`Keep::last`] (the last `N` steps, every step) shows the
//!   learned behaviour at full resolution instead. [`Keep::every`] sets `k` directly; nothing keeps
//!   more than [`MAX_FRAMES`].
//! - **No reward lost to sampling.** Each frame also holds the share of steps rewarded σ since
//!   the previous frame ([`Frame::share`]), so a reward strip drawn from the frames shows every
//!   step's reward whatever `k`; the robot's colour shows the frame's own step.
//! - **Plain data.** The arena is copied as geometry ([`ArenaShape`]: walls, cylinders,
//!   enclosures, dark tracks) and the robot as its sensor layout ([`RobotShape`]), so that a
//!   recording draws without a simulator and reads back from JSON alone.
//!
//! (Not to be confused with [`crate::experiment::Recording`], the two switches that make a
//! trial keep its path and rewarded cells for the figures.)

use serde::{Deserialize, Serialize};

use goalrl::error::{Error, Result};
use goalrl::learn::metrics::{Metric, Metrics};
use goalrl::learn::space::Observable;
use goalrl_sim::{RobotState, Simulator, Track};

use crate::experiment::{BudgetOverrides, Experiment, Policy, StepSeen, TrialId, TrialRecord};
use crate::results::Results;

/// Frames a recording keeps by default: see the module docs.
pub const DEFAULT_FRAMES: u64 = 2_000;

/// The most frames a recording keeps (about 11 MB in memory, 4 MB of HTML): a replay is for
/// watching, and a browser animates a few thousand frames smoothly.
pub const MAX_FRAMES: u64 = 100_000;

/// Which steps of a trial a recording keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Keep {
    /// Only the last this many steps of the trial (`None`: all of them).
    pub last: Option<u64>,
    /// Every this many steps (`None`: as few as keep at most `max_frames` frames).
    pub every: Option<u64>,
    /// The most frames to keep when `every` is not given.
    pub max_frames: u64,
}

impl Default for Keep {
    fn default() -> Self {
        Keep {
            last: None,
            every: None,
            max_frames: DEFAULT_FRAMES,
        }
    }
}

impl Keep {
    /// For a trial of `steps` steps: the first step of the window kept (1-based) and the
    /// stride `k`. Frames are then at steps `first − 1 + k`, `first − 1 + 2k`, … and the last
    /// step: `⌈window / k⌉` of them.
    pub fn plan(&self, steps: u64) -> Result<(u64, u64)> {
        if self.last == Some(0) {
            return Err(Error::parameter_value(
                "last",
                "0",
                "keeps no step",
                "keep at least one step",
            ));
        }
        if self.every == Some(0) {
            return Err(Error::parameter_value(
                "every",
                "0",
                "is no stride",
                "give 1 for every step",
            ));
        }
        if self.max_frames == 0 || self.max_frames > MAX_FRAMES {
            return Err(Error::parameter_value(
                "frames",
                self.max_frames.to_string(),
                format!("must be from 1 to {MAX_FRAMES}"),
                format!("give about {DEFAULT_FRAMES} (the default)"),
            ));
        }
        let window = self.last.map_or(steps, |l| l.min(steps)).max(1);
        let every = self.every.unwrap_or_else(|| window.div_ceil(self.max_frames)).max(1);
        let frames = window.div_ceil(every);
        if frames > MAX_FRAMES {
            return Err(Error::parameter_value(
                "every",
                every.to_string(),
                format!("keeps {frames} frames of {window} steps, more than the {MAX_FRAMES} a recording holds"),
                format!("give at least {}, or keep fewer steps", window.div_ceil(MAX_FRAMES)),
            ));
        }
        Ok((steps.saturating_sub(window) + 1, every))
    }
}

/// What to record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ReplayOptions {
    /// Which trial: [`TrialId::Chain`]`(0)` is trial 1 (the default); [`TrialId::Long`] the
    /// long run of a trajectory figure.
    pub trial: TrialId,
    /// Who acts: the learner (default) or the random-policy baseline.
    pub policy: Policy,
    /// Which steps to keep.
    pub keep: Keep,
}

impl Default for ReplayOptions {
    fn default() -> Self {
        ReplayOptions {
            trial: TrialId::Chain(0),
            policy: Policy::Learner,
            keep: Keep::default(),
        }
    }
}

/// One recorded step: the robot after it, what it sensed, what it did and what it got.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Steps done (1-based: frame of step 1 is the robot after the first step).
    pub step: u64,
    /// Position x, metres.
    pub x: f32,
    /// Position y, metres.
    pub y: f32,
    /// Heading, rad, in `[-π, π]`.
    pub theta: f32,
    /// Raw IR values ps0..ps7 (the e-puck's lookup table, noise included when enabled).
    pub ir_raw: [f32; 8],
    /// Distance from each IR sensor to the surface its ray hits, metres, capped at the ray's
    /// length ([`RobotShape::ir_max_range`]: nothing in range).
    pub ir_distance: [f32; 8],
    /// Binary IR readings, the learner's: bit `i` is ps`i` within the binary range.
    pub ir: u8,
    /// Ground sensors: bit 0 gs0 (left), bit 1 gs1 (centre), bit 2 gs2 (right); 1 = dark.
    pub ground: u8,
    /// The action taken at this step (an index into [`Recording::actions`]).
    pub action: u8,
    /// The step's reward (σ or φ for a goal row; the rule's value for a compound row).
    pub reward: f32,
    /// Whether the step was rewarded σ (a success, the metrics' unit).
    pub success: bool,
    /// The share of steps rewarded σ since the previous frame, this one included: the reward of
    /// the steps between frames, so that nothing is lost to sampling.
    pub share: f32,
}

/// A dark floor region, as drawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum TrackShape {
    /// Points within `half_width` of the segments `[x1, y1, x2, y2]`.
    Polyline {
        /// The track's centre line, segment by segment, metres.
        segments: Vec<[f64; 4]>,
        /// Half the track's width, metres.
        half_width: f64,
    },
    /// Points within `half_width` of the circle of `radius` about `center`.
    Ring {
        /// Centre `[x, y]`, metres.
        center: [f64; 2],
        /// Radius of the centre line, metres.
        radius: f64,
        /// Half the ring's width, metres.
        half_width: f64,
    },
}

/// An arena's geometry, as drawn: everything the robot can hit or sense.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArenaShape {
    /// The arena's name.
    pub name: String,
    /// Bounding box `[min x, min y, max x, max y]`, metres.
    pub bounds: [f64; 4],
    /// Straight walls `[x1, y1, x2, y2]` (rectangle outlines and box sides included), metres.
    pub walls: Vec<[f64; 4]>,
    /// Solid cylinders `[x, y, radius]`, metres.
    pub cylinders: Vec<[f64; 3]>,
    /// Circular walls enclosing the arena `[x, y, radius]`, metres.
    pub enclosures: Vec<[f64; 3]>,
    /// Dark floor tracks.
    pub tracks: Vec<TrackShape>,
}

impl ArenaShape {
    /// The geometry of `sim`'s arena.
    pub fn of(sim: &Simulator) -> Self {
        let a = sim.arena();
        let seg = |s: &goalrl_sim::Segment| [s.a.x, s.a.y, s.b.x, s.b.y];
        let circle = |c: &goalrl_sim::Circle| [c.c.x, c.c.y, c.r];
        ArenaShape {
            name: a.name.clone(),
            bounds: [a.bounds.0.x, a.bounds.0.y, a.bounds.1.x, a.bounds.1.y],
            walls: a.segments.iter().map(seg).collect(),
            cylinders: a.cylinders.iter().map(circle).collect(),
            enclosures: a.enclosures.iter().map(circle).collect(),
            tracks: a
                .tracks
                .iter()
                .map(|t| match t {
                    Track::Polyline { segments, half_width } => TrackShape::Polyline {
                        segments: segments.iter().map(seg).collect(),
                        half_width: *half_width,
                    },
                    Track::Ring {
                        center,
                        radius,
                        half_width,
                    } => TrackShape::Ring {
                        center: [center.x, center.y],
                        radius: *radius,
                        half_width: *half_width,
                    },
                })
                .collect(),
        }
    }
}

/// The robot's body and sensor layout, in its own frame (x forward, y left), metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotShape {
    /// Body radius.
    pub body_radius: f64,
    /// IR sensors ps0..ps7: `[x, y, heading]` (heading in rad, counter-clockwise from forward).
    pub ir_mounts: [[f64; 3]; 8],
    /// The binary IR range: a surface closer than this sets the sensor's bit.
    pub ir_binary_range: f64,
    /// The ray's length (the end of the lookup table or the binary range).
    pub ir_max_range: f64,
    /// The largest raw IR value (the lookup table's, at contact).
    pub ir_raw_max: f64,
    /// Ground sensors gs0..gs2: `[x, y]`.
    pub ground_mounts: [[f64; 2]; 3],
    /// Whether the ground sensors matter here (the state space reads them, or the arena has
    /// dark tracks): drawn only then.
    pub ground_used: bool,
}

impl RobotShape {
    /// The robot of `sim`; `ground_used` as [`RobotShape::ground_used`].
    pub fn of(sim: &Simulator, ground_used: bool) -> Self {
        let p = sim.params();
        let ir = &p.ir;
        RobotShape {
            body_radius: p.body_radius,
            ir_mounts: std::array::from_fn(|i| [ir.mounts[i].pos.x, ir.mounts[i].pos.y, ir.mounts[i].heading]),
            ir_binary_range: ir.binary_range,
            ir_max_range: ir.max_range(),
            ir_raw_max: ir.lookup.iter().map(|r| r.1).fold(0.0, f64::max),
            ground_mounts: std::array::from_fn(|i| [p.ground_mounts[i].x, p.ground_mounts[i].y]),
            ground_used,
        }
    }
}

/// One trial, step by step (see the module docs): plain data, serialisable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Recording {
    /// The experiment's id.
    pub experiment: String,
    /// The row's name.
    pub row: String,
    /// What the row is (the goal's meaning).
    pub label: String,
    /// The reward as `results.json` names it (`maintenance`, `compound:wall-following`).
    pub reward: String,
    /// Who acted.
    pub policy: Policy,
    /// Which trial of the row.
    pub trial: TrialId,
    /// Steps of the trial.
    pub steps: u64,
    /// Seconds a step.
    pub dt: f64,
    /// The reward for a success (σ).
    pub sigma: f64,
    /// The reward otherwise (φ).
    pub phi: f64,
    /// The action set's names, by action index.
    pub actions: Vec<String>,
    /// The stride: a frame every this many steps (and at the last step).
    pub every: u64,
    /// The arena.
    pub arena: ArenaShape,
    /// The robot.
    pub robot: RobotShape,
    /// The trial's metrics M1–M7: the same as its results'.
    pub metrics: Metrics,
    /// The robot at the end of the trial: the same as its journal record's.
    pub end: RobotState,
    /// The frames, in step order.
    pub frames: Vec<Frame>,
}

impl Recording {
    /// "trial 1" (1-based), or "the long run".
    pub fn trial_label(&self) -> String {
        match self.trial {
            TrialId::Chain(n) => format!("trial {}", u64::from(n) + 1),
            TrialId::Long => "the long run".to_string(),
        }
    }

    /// Checks that this is the trial `t` records (the journal's, or a run's in memory): the same
    /// experiment, row, trial, policy, steps, metrics and end pose.
    pub fn agrees_with(&self, t: &TrialRecord) -> Result<()> {
        let same = (&t.experiment, &t.row, t.trial, t.policy, t.steps)
            == (&self.experiment, &self.row, self.trial, self.policy, self.steps);
        if !same {
            return Err(self.disagrees(format!(
                "is of {} row {} {:?} ({:?}, {} steps), not of this replay's",
                t.experiment, t.row, t.trial, t.policy, t.steps
            )));
        }
        if t.metrics != self.metrics || t.end != self.end {
            return Err(self.disagrees("has other metrics or another end pose than the re-run".into()));
        }
        Ok(())
    }

    /// Checks the recording's metrics against the trial's values in `results.json` (the row's
    /// `metrics`, or `baseline` for the random policy, at this trial's place).
    pub fn agrees_with_results(&self, results: &Results) -> Result<()> {
        let TrialId::Chain(n) = self.trial else {
            return Err(self.disagrees("cannot be checked: results.json holds no metrics of the long runs".into()));
        };
        let exp = results.experiments.iter().find(|e| e.id == self.experiment);
        let row = exp.and_then(|e| e.goals.iter().find(|r| r.goal == self.row));
        let (Some(exp), Some(row)) = (exp, row) else {
            return Err(self.disagrees(format!("has no row {} of {}", self.row, self.experiment)));
        };
        if exp.steps != self.steps {
            return Err(self.disagrees(format!(
                "ran {} steps a trial, the replay {}: give the replay the run's budget",
                exp.steps, self.steps
            )));
        }
        let summaries = match self.policy {
            Policy::Learner => &row.metrics,
            Policy::Random => &row.baseline,
        };
        for m in Metric::ALL {
            let Some(s) = summaries.get(m.as_str()) else { continue };
            match s.values.get(n as usize) {
                Some(&v) if v == self.metrics.value(m) => {}
                Some(&v) => {
                    return Err(self.disagrees(format!("gives {m} = {v}, the re-run {}", self.metrics.value(m))))
                }
                None => return Err(self.disagrees(format!("has {} trials, fewer than {n} + 1", s.values.len()))),
            }
        }
        Ok(())
    }

    fn disagrees(&self, problem: String) -> Error {
        Error::invalid(
            &format!("replay of {} row {}", self.experiment, self.row),
            self.trial_label(),
            format!("the record to check {problem}"),
            "compare with the results of the same experiment, budget and build",
        )
    }
}

/// The index of the row named `name` in `e`; an unknown name is refused with the closest row
/// name and every row's.
pub fn row_index(e: &Experiment, name: &str) -> Result<usize> {
    if let Some(i) = e.row_index(name) {
        return Ok(i);
    }
    let names: Vec<&str> = e.rows.iter().map(|r| r.name.as_str()).collect();
    let guess = goalrl_sim::input::closest(name, &names)
        .map(|c| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default();
    Err(Error::parameter_value(
        "row",
        name,
        format!("experiment `{}` has no such row{guess}", e.spec.id),
        format!("give one of its rows: {}", goalrl::names::one_of_names(&names)),
    ))
}

/// The rows of `e` that a `[[figure]]` draws (a trajectory, an opportunity map or a row's
/// curve), each once, in the order the figures first name them: the rows a report shows a
/// replay of.
pub fn figure_rows(e: &Experiment) -> Vec<usize> {
    let mut rows: Vec<usize> = Vec::new();
    for r in e.spec.figures.iter().filter_map(|f| e.row_index(&f.row)) {
        if !rows.contains(&r) {
            rows.push(r);
        }
    }
    rows
}

/// Records the trial of row `row` (a name, see [`row_index`]) that `opts` names, at the budget
/// `budget` (the run's, so that the trial is the run's): see the module docs.
pub fn record(e: &Experiment, row: &str, budget: &BudgetOverrides, opts: &ReplayOptions) -> Result<Recording> {
    record_row(e, row_index(e, row)?, budget, opts)
}

/// [`record`] by row index.
pub fn record_row(e: &Experiment, row: usize, budget: &BudgetOverrides, opts: &ReplayOptions) -> Result<Recording> {
    crate::validate::limits::budget(e, budget)?;
    let (steps, start) = trial_start(e, row, budget, opts)?;
    let (first, every) = opts.keep.plan(steps)?;
    let max_range = e.rows[row].sim.params().ir.max_range();
    let mut rec = Recorder {
        first,
        every,
        steps,
        max_range,
        frames: Vec::with_capacity((steps + 1 - first).div_ceil(every) as usize),
        block: [0; 2],
    };
    let t = e.run_row_trial_watched(
        row,
        opts.trial,
        steps,
        start.as_ref(),
        Default::default(),
        opts.policy,
        |s| rec.see(s),
    )?;
    let r = &e.rows[row];
    let ground_used = !r.sim.arena().tracks.is_empty()
        || e.space
            .attributes
            .iter()
            .any(|a| matches!(a.observable(), Some(Observable::Ground(_))));
    Ok(Recording {
        experiment: e.spec.id.clone(),
        row: r.name.clone(),
        label: r.label.clone(),
        reward: r.reward.label(),
        policy: opts.policy,
        trial: opts.trial,
        steps,
        dt: r.sim.params().dt,
        sigma: e.spec.reward_params.sigma,
        phi: e.spec.reward_params.phi,
        actions: e.actions.names().iter().map(|n| n.to_string()).collect(),
        every,
        arena: ArenaShape::of(&r.sim),
        robot: RobotShape::of(&r.sim, ground_used),
        metrics: t.metrics,
        end: t.end,
        frames: rec.frames,
    })
}

/// The trial's steps and start pose: for trial `n` of the chain, where trial `n − 1` ended
/// (the trials before it are run, unrecorded); the long run, and every trial of an experiment
/// with `chain_trials = false`, starts at the arena's start pose.
fn trial_start(
    e: &Experiment,
    row: usize,
    budget: &BudgetOverrides,
    opts: &ReplayOptions,
) -> Result<(u64, Option<RobotState>)> {
    let n = match opts.trial {
        TrialId::Long => {
            let long = e.long_runs(budget).into_iter().find(|l| l.0 == row);
            return match long {
                Some((_, steps, _)) => Ok((steps, None)),
                None => Err(Error::parameter_value(
                    "trial",
                    "long",
                    format!(
                        "row `{}` of `{}` has no long run (no trajectory figure of its own length)",
                        e.rows[row].name, e.spec.id
                    ),
                    "replay one of the row's trials instead",
                )),
            };
        }
        TrialId::Chain(n) => n,
    };
    let trials = e.trials(budget);
    if n >= trials {
        return Err(Error::parameter_value(
            "trial",
            (u64::from(n) + 1).to_string(),
            format!("`{}` runs {trials} trials a row at this budget", e.spec.id),
            format!("give a trial from 1 to {trials}"),
        ));
    }
    let steps = e.steps(budget);
    let mut start = None;
    if !e.spec.chain_trials {
        return Ok((steps, start));
    }
    for k in 0..n {
        let t = e.run_row_trial(
            row,
            TrialId::Chain(k),
            steps,
            start.as_ref(),
            Default::default(),
            opts.policy,
        )?;
        start = Some(t.end);
    }
    Ok((steps, start))
}

/// Keeps the frames of a trial as its steps go by.
struct Recorder {
    first: u64,
    every: u64,
    steps: u64,
    max_range: f64,
    frames: Vec<Frame>,
    /// Successes and steps since the last frame.
    block: [u64; 2],
}

impl Recorder {
    fn see(&mut self, s: &StepSeen) {
        let step = s.t + 1;
        if step < self.first {
            return;
        }
        let o = &s.outcomes[0];
        self.block[0] += o.success as u64;
        self.block[1] += 1;
        if (step + 1 - self.first) % self.every != 0 && step != self.steps {
            return;
        }
        let r = s.robot;
        let rd = &r.readings;
        self.frames.push(Frame {
            step,
            x: r.x as f32,
            y: r.y as f32,
            theta: r.theta as f32,
            ir_raw: rd.ir_raw.map(|v| v as f32),
            ir_distance: rd.ir_distance.map(|d| d.min(self.max_range) as f32),
            ir: rd.ir_binary,
            ground: rd.ground,
            action: u8::try_from(s.action).unwrap_or(u8::MAX),
            reward: o.reward as f32,
            success: o.success,
            share: self.block[0] as f32 / self.block[1] as f32,
        });
        self.block = [0; 2];
    }
}

// The tests of this module: tests/integration/replay.rs.
