//! Experiments as data, and one trial of a row. Their validation and compilation, section by
//! section, is in [`crate::validate`]; the runner in [`crate::runner`].
//!
//! An experiment file (`experiments/*.toml`) names an arena, a state space, an action set, a goal
//! catalog and a reward type (or rows with rules files), a budget (trials × steps), the learner's
//! and the reward's parameters, a seed, the paper's reported values and the figures to draw:
//!
//! ```toml
//! id = "table1-maintenance"
//! title = "Maintenance goals in the 5 m arena"
//! paper = "Table 1"
//! arena = "open-5m"            # preset or arena file (relative to this file)
//! space = "section4"           # default; a space file, or { name = …, attributes = [...] }
//! actions = "section4"         # default
//! chain_trials = true          # default: a trial starts where the last ended (Section 4.1)
//! goals = "paper-table1"       # built-in catalog or catalog file
//! reward = "maintenance"       # maintenance | approach | avoidance | achievement
//! trials = 10                  # default
//! steps = 25000                # default
//! seed = 1
//! metrics = ["M1", "M2", "M3", "M4"]   # the columns the paper reports
//! paper_learned = ["G5"]       # rows the paper says were learned without printing numbers
//! discussion = "Agrees for {pattern} goals; G1 {G1.M1} against {G1.M1.paper}."  # crate::prose
//! [reward_params]              # rho, sigma, phi, distance = { kind = "euclidean" } (the paper's defaults),
//!                              # on = "learning-state" | "state-vector", events = "every" | "on-change"
//! [learner]                    # alpha, gamma, planning_steps, epsilon = { kind = "linear", start = 0.15 }, …
//! [robot]                      # any e-puck parameter (defaults: Webots' e-puck)
//! [action_speeds]              # delta, limit (section4) or forward, turn (section5), rad/s
//!                              # (default: the action set's own)
//! [paper_values]
//! G1 = { M1 = [37, 8], M2 = [493, 91] }  # [mean] or [mean, ± spread]
//! [[figure]]
//! id = "fig2a"
//! kind = "trajectory"          # trajectory | opportunity | curve
//! row = "G1"
//! ```
//!
//! The `id` names the experiment's output files (`tables/<id>.csv`, `figures/<id>/<figure>.svg`;
//! see [`crate::outputs`]), so it is a plain file name, and the experiments of one run have
//! different ids.
//!
//! `extends = "table2-approach"` (a built-in id or a file) starts from another experiment and
//! overrides only what the file sets; `experiments/sensitivity/` holds examples
//! (`sensitivity = true` keeps them out of a run's overall paper-agreement score).
//!
//! Every row also runs a random-policy baseline (`baseline = true`, the default): the same
//! trials with every action uniformly at random and no planning, from which the report's
//! "learned" verdict is drawn ([`crate::agreement`]). A compound row may name the behaviour that
//! judges it: `behaviour = "forward-along-wall" | "contacts" | "on-track"` ([`BehaviourMeasure`]).
//!
//! Without `[[row]]` tables every goal of the catalog is a row (`only = [...]` picks some); a
//! `[[row]]` may instead name its own `arena`, `rules` file (a compound reward) or `goal`.
//!
//! ## Runner design (see [`crate::runner`])
//!
//! A *row* (one goal or one rule set) runs `trials` trials one after another, because the robot's
//! pose at the end of a trial is the start of the next (Section 4.1; `chain_trials = false`, a
//! sensitivity run, starts each at the arena's start pose instead, inside the trial, so that the
//! runner, a resumed journal and a replay agree); the Q-table and the model are fresh in each. Rows are independent, so the runner spreads rows (and the long figure runs) over
//! rayon's pool. Every trial's seed is [`derive_seed`]`(seed, [experiment, row, trial])`, and the
//! simulator's noise generator is re-seeded from it at the start of every trial, so a trial's
//! result depends only on its coordinates and its start pose: results are bit-identical whatever
//! the number of threads, and a journaled trial can be resumed from its recorded end pose.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

mod load;

use goalrl_sim::{EpuckParams, RobotState, Simulator, LEFT, RIGHT};

use goalrl::error::{Error, Result};
use goalrl::goals::opportunity::Grid;
use goalrl::learn::agent::{Agent, RandomAgent};
use goalrl::learn::dynaq::{DynaQ, DynaQParams};
use goalrl::learn::env::{ActionSet, ActionSpeeds, Environment, EpuckEnv};
use goalrl::learn::goal::GoalKind;
use goalrl::learn::metrics::Metrics;
use goalrl::learn::reward::compound::Compound;
use goalrl::learn::reward::{AvoidanceMode, GoalType, Outcome, Primitive, RewardFunction, RewardParams, StateMemo};
use goalrl::learn::space::{SpaceRef, StateSpace};
use goalrl::learn::trial::{run_trial, run_walk};
use goalrl::rng::{derive_seed, hash_str, rng};

/// The paper's experiments that `goalrl reproduce` also runs with rewards on the state vector,
/// beside the default learning state, as sensitivity runs: the two tables where that choice
/// decides the score (24 of 24 printed numbers matched against 0, 27 of 36 against 14;
/// docs/REPRODUCTION.md, "Where rewards are computed"). Tables 1 and 4 move by a few numbers
/// either way and Table 5's binary space reads the same on both; their state-vector runs are
/// `experiments/sensitivity/reward-on-state-vector/`, kept out of `reproduce` so that it stays
/// within about 10 s on two cores.
pub const REPRODUCTION_VARIANTS: [&str; 2] = ["table2-approach", "table3-avoidance"];

fn default_actions() -> String {
    "section4".into()
}
fn default_trials() -> u32 {
    10
}
fn default_steps() -> u64 {
    25_000
}
fn default_window() -> u64 {
    1_000
}

/// How the paper's `±` figures are to be read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Spread {
    /// Sample standard deviation (Tables 1, 2, 3, 5).
    #[default]
    Sd,
    /// Half-width of a 95% confidence interval (Table 4).
    Ci95,
}

/// What a figure shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FigureKind {
    /// The path of the robot in one trial (the first, or a long run with `steps`).
    Trajectory,
    /// The opportunity map: the counting argument from the geometry beside where reward was
    /// received.
    Opportunity,
    /// Reward per `curve_window` steps, mean over trials.
    Curve,
}

/// A figure to draw from a row's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FigureSpec {
    /// Names its files, `figures/<experiment>/<id>.svg` and `.png` ([`crate::outputs`]): a plain
    /// file name, unique in the experiment, not `curves`.
    pub id: String,
    /// What to draw.
    pub kind: FigureKind,
    /// The row it draws.
    pub row: String,
    /// For trajectories: a separate long run of this many steps instead of the first trial.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<u64>,
    /// The caption under the figure in the report (a default from the kind when empty).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub caption: String,
}

/// One row as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RowSpec {
    /// Row id (defaults to the goal id).
    #[serde(default)]
    pub name: Option<String>,
    /// A human label ("Wall following").
    #[serde(default)]
    pub label: Option<String>,
    /// A goal id in the experiment's catalog.
    #[serde(default)]
    pub goal: Option<String>,
    /// A rules file or built-in rule set: a compound reward.
    #[serde(default)]
    pub rules: Option<String>,
    /// Overrides the experiment's arena.
    #[serde(default)]
    pub arena: Option<String>,
    /// Overrides the experiment's reward type.
    #[serde(default)]
    pub reward: Option<GoalType>,
    /// The behaviour that shows the task was learned, measured from the simulator (compound
    /// rows: `forward-along-wall`, `contacts`, `on-track`).
    #[serde(default)]
    pub behaviour: Option<BehaviourMeasure>,
}

/// A behaviour measured from the simulator, not from the reward (Section 5's tasks).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BehaviourMeasure {
    /// Wall following: % of steps moving forward (both measured wheel speeds > 0, and not
    /// stopped or deflected by a wall: pushing into a wall turns the wheels but is not moving)
    /// with a wall or obstacle beside (the side sensor ps2 or ps5 in range). Higher is better.
    ForwardAlongWall,
    /// Obstacle avoidance: steps in contact (stopped or deflected by a wall or an obstacle) per
    /// 1,000 steps. Lower is better. A robot pushing against a wall counts on every step it
    /// pushes, so being stuck is not mistaken for avoiding.
    Contacts,
    /// Track following: % of steps with the centre ground sensor (gs1) on a dark track.
    /// Higher is better.
    OnTrack,
}

impl BehaviourMeasure {
    /// The name of the measure in `results.json`.
    pub fn key(&self) -> &'static str {
        match self {
            BehaviourMeasure::ForwardAlongWall => "forward_along_wall_pct",
            BehaviourMeasure::Contacts => "contacts_per_1000",
            BehaviourMeasure::OnTrack => "on_track_pct",
        }
    }

    /// Whether larger values are better.
    pub fn higher_is_better(&self) -> bool {
        !matches!(self, BehaviourMeasure::Contacts)
    }

    /// The measure's value for one trial.
    pub fn of(&self, b: &Behaviour, steps: u64) -> f64 {
        let per = |n: u64, k: f64| k * n as f64 / steps.max(1) as f64;
        match self {
            BehaviourMeasure::ForwardAlongWall => per(b.forward_along_wall, 100.0),
            BehaviourMeasure::Contacts => per(b.contacts, 1000.0),
            BehaviourMeasure::OnTrack => per(b.on_track, 100.0),
        }
    }

    /// Every measure, in the report's order.
    pub const ALL: [BehaviourMeasure; 3] = [
        BehaviourMeasure::ForwardAlongWall,
        BehaviourMeasure::Contacts,
        BehaviourMeasure::OnTrack,
    ];
}

/// Behaviour counts of one trial, from the simulator (see [`BehaviourMeasure`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Behaviour {
    /// Steps moving forward, unobstructed, with a wall or obstacle beside.
    pub forward_along_wall: u64,
    /// Steps in contact with a wall or an obstacle.
    pub contacts: u64,
    /// Distance covered, m.
    pub distance: f64,
    /// Steps with the centre ground sensor on a dark track.
    pub on_track: u64,
}

/// Who acts in a trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Policy {
    /// Dyna-Q with the experiment's learner parameters.
    #[default]
    Learner,
    /// The random-policy baseline: every action uniformly at random (ε = 1 at every step, no
    /// planning), in the same arena, from the same start, for the same steps and reward.
    Random,
}

impl Policy {
    fn is_learner(&self) -> bool {
        *self == Policy::Learner
    }
}

/// An experiment file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentSpec {
    /// The experiment's id: names its table and figure folder (a plain file name).
    pub id: String,
    /// The title of its section in the report.
    #[serde(default)]
    pub title: String,
    /// The paper's artifact ("Table 1").
    #[serde(default)]
    pub paper: String,
    /// What the paper says where it gives no numbers, and other context for the report.
    #[serde(default)]
    pub paper_note: String,
    /// A preset (`goalrl arena list`) or an arena file relative to this file (required unless every row names one).
    #[serde(default)]
    pub arena: Option<String>,
    /// The state space: a built-in (`section4`, the default; `section4-lr`; `section5`), a space
    /// file relative to this file, or a table written in place (`goalrl::learn::space::SpaceRef`;
    /// docs/DEFINITIONS.md, "State spaces").
    #[serde(default)]
    pub space: SpaceRef,
    /// The action set: `section4` (default) or `section5`.
    #[serde(default = "default_actions")]
    pub actions: String,
    /// Speeds in place of the action set's own (`[action_speeds]`: `delta`, `limit` for
    /// `section4`; `forward`, `turn` for `section5`; rad/s). Default: none, the preset's
    /// (Section 4's δ = π/2 is the paper's; Section 5's speeds are not reported). A sensitivity
    /// knob ([`ActionSet::with_speeds`] checks it).
    #[serde(default, skip_serializing_if = "ActionSpeeds::is_empty")]
    pub action_speeds: ActionSpeeds,
    /// A goal catalog: a built-in name (`goalrl goals list`) or a file relative to this file (required unless rows are given).
    #[serde(default)]
    pub goals: Option<String>,
    /// Read the catalog's values position by position in the experiment's space, even when the
    /// catalog names another space of the same length (a sensitivity run: e.g. the paper's
    /// goals with the wheels in the other order, `space = "section4-lr"`).
    #[serde(default)]
    pub relabel_goals: bool,
    /// The goal type of every goal row: `maintenance`, `approach`, `avoidance` or `achievement` (required unless rows are given).
    #[serde(default)]
    pub reward: Option<GoalType>,
    /// How avoidance rewards (Equation 6, or one of its two conditions alone).
    #[serde(default)]
    pub avoidance: AvoidanceMode,
    /// A subset of the catalog's goals, in this order.
    #[serde(default)]
    pub only: Vec<String>,
    /// Explicit rows (`[[row]]`), e.g. compound rules, instead of or besides the catalog's goals.
    #[serde(default, rename = "row")]
    pub rows: Vec<RowSpec>,
    /// Trials per row (the paper: 10).
    #[serde(default = "default_trials")]
    pub trials: u32,
    /// Whether each trial of a row starts where the previous one left the robot (default true:
    /// the paper's protocol, Section 4.1 and 4.4); `false` starts every trial at the arena's
    /// start pose, the random baseline's too. A sensitivity knob.
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub chain_trials: bool,
    /// Steps per trial (the paper: 25,000).
    #[serde(default = "default_steps")]
    pub steps: u64,
    /// Seed of every random stream of the experiment.
    #[serde(default)]
    pub seed: u64,
    /// Window of the learning curve, steps.
    #[serde(default = "default_window")]
    pub curve_window: u64,
    /// Metrics the report shows (the paper's columns).
    #[serde(default)]
    pub metrics: Vec<String>,
    /// The spread the report prints: `sd` or `ci95` (the paper's Table 4).
    #[serde(default)]
    pub spread: Spread,
    /// σ, φ, ρ and the distance of Equations 4–7.
    #[serde(default)]
    pub reward_params: RewardParams,
    /// Dyna-Q's parameters.
    #[serde(default)]
    pub learner: DynaQParams,
    /// The robot's parameters.
    #[serde(default)]
    pub robot: EpuckParams,
    /// The paper's values: row → metric → `[mean]` or `[mean, spread]`.
    #[serde(default)]
    pub paper_values: BTreeMap<String, BTreeMap<String, Vec<f64>>>,
    /// Rows the paper states were learned without printing their numbers (Section 4.1 says the
    /// robot "learnt to attain G5 and G8" in the 0.25 m arena): their pattern is compared with
    /// that statement (default: none).
    #[serde(default)]
    pub paper_learned: Vec<String>,
    /// Per-row explanations of differences from the paper, shown in the report.
    #[serde(default)]
    pub explain: BTreeMap<String, String>,
    /// The experiment's comparison with the paper in words, shown in the report.
    #[serde(default)]
    pub discussion: String,
    /// Figures to draw (`[[figure]]`).
    #[serde(default, rename = "figure")]
    pub figures: Vec<FigureSpec>,
    /// Run the random-policy baseline beside every row (default true): the test of learning.
    /// Rows of one environment share its walks (`goalrl::learn::trial::run_walk`, docs/DEFINITIONS.md).
    #[serde(default = "yes")]
    pub baseline: bool,
    /// A sensitivity run, not one of the paper's artifacts: reported, but left out of the
    /// run's overall paper-agreement score.
    #[serde(default)]
    pub sensitivity: bool,
    /// The experiment id whose trial seeds this one uses (default: its own). A sensitivity run
    /// that names the experiment it varies sees the same random numbers, row by row and trial
    /// by trial, so its differences come from the change alone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seeds_from: Option<String>,
}

fn yes() -> bool {
    true
}

fn is_true(b: &bool) -> bool {
    *b
}

/// The reward of a row.
#[derive(Debug, Clone, PartialEq)]
pub enum RowReward {
    /// A goal with its goal type (Equations 4–7).
    Primitive(Primitive),
    /// If-then rules over primitive rewards.
    Compound(Compound),
}

/// What kind of reward a row learns from: a goal type, or compound rules.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RewardKind {
    /// One goal with its goal type.
    Goal(GoalType),
    /// If-then rules over goal-type rewards.
    Compound,
}

impl RewardKind {
    /// `maintenance`, `approach`, `avoidance`, `achievement` or `compound`.
    pub fn as_str(self) -> &'static str {
        match self {
            RewardKind::Goal(t) => t.as_str(),
            RewardKind::Compound => "compound",
        }
    }
}

impl RowReward {
    /// The reward's kind.
    pub fn kind(&self) -> RewardKind {
        match self {
            RowReward::Primitive(p) => RewardKind::Goal(p.ty),
            RowReward::Compound(_) => RewardKind::Compound,
        }
    }

    /// The reward as `results.json` names it: the goal type, or `compound:<rule set>`.
    pub fn label(&self) -> String {
        match self {
            RowReward::Primitive(p) => p.ty.as_str().to_string(),
            RowReward::Compound(c) => format!("compound:{}", c.name),
        }
    }
}

impl RewardFunction for RowReward {
    #[inline]
    fn evaluate(&self, prev: &[f64], cur: &[f64]) -> Outcome {
        match self {
            RowReward::Primitive(p) => p.evaluate(prev, cur),
            RowReward::Compound(c) => c.evaluate(prev, cur),
        }
    }

    fn memo(&self, space: &StateSpace) -> Option<StateMemo> {
        match self {
            RowReward::Primitive(p) => p.memo(space),
            RowReward::Compound(c) => c.memo(space),
        }
    }

    #[inline]
    fn evaluate_at(&self, memo: &mut StateMemo, prev: &[f64], cur: &[f64], s_prev: u64, s_cur: u64) -> Outcome {
        match self {
            RowReward::Primitive(p) => p.evaluate_at(memo, prev, cur, s_prev, s_cur),
            RowReward::Compound(c) => c.evaluate_at(memo, prev, cur, s_prev, s_cur),
        }
    }
}

/// A compiled row: everything one chain of trials needs.
#[derive(Debug, Clone)]
pub struct Row {
    /// The row's name (a goal id, or the `[[row]]`'s name).
    pub name: String,
    /// What the row is (the goal's meaning).
    pub label: String,
    /// The arena's name.
    pub arena: String,
    /// The goal's values, for goal rows.
    pub goal: Option<Vec<f64>>,
    /// For goal rows: the goal's kind and its catalog's validity column (the paper's, for the
    /// paper's catalogs).
    pub goal_meta: Option<(GoalKind, Option<bool>)>,
    /// The simulator of the row's arena.
    pub sim: Simulator,
    /// The reward function.
    pub reward: RowReward,
    /// The behaviour measure that judges the row (compound rows), if any.
    pub behaviour: Option<BehaviourMeasure>,
    /// Hash of everything that determines this row's results (journal key).
    pub fingerprint: u64,
    /// Hash of everything its random-policy walk depends on (arena, robot, space, actions,
    /// seed): rows with the same `walk` (and steps) share their baseline walks.
    pub walk: u64,
}

impl Row {
    /// For a goal row, `free[i]`: whether the goal leaves attribute `i` free (`free` in its
    /// catalog); empty for compound rows.
    pub fn free(&self) -> Vec<bool> {
        match &self.reward {
            RowReward::Primitive(p) => (0..p.goal.len()).map(|i| !p.active().contains(&i)).collect(),
            RowReward::Compound(_) => vec![],
        }
    }
}

/// A compiled, validated experiment.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// The experiment as written (after `extends`).
    pub spec: ExperimentSpec,
    /// The file it came from (for messages).
    pub origin: String,
    /// The state space.
    pub space: StateSpace,
    /// The action set.
    pub actions: ActionSet,
    /// The rows, in the report's order.
    pub rows: Vec<Row>,
}

/// Trials and steps, overriding the files' (`--quick`, `--trials`, `--steps`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct BudgetOverrides {
    /// Trials per row instead of the files'.
    pub trials: Option<u32>,
    /// Steps per trial instead of the files'.
    pub steps: Option<u64>,
    /// Steps of the long figure runs (default: as written).
    pub long_steps: Option<u64>,
}

impl BudgetOverrides {
    /// `--quick`: 2 trials × 2,000 steps, long runs of 4,000 — a small budget for testing.
    pub const QUICK: BudgetOverrides = BudgetOverrides {
        trials: Some(2),
        steps: Some(2_000),
        long_steps: Some(4_000),
    };
}

impl Experiment {
    /// Trials after the budget override.
    pub fn trials(&self, b: &BudgetOverrides) -> u32 {
        b.trials.unwrap_or(self.spec.trials)
    }

    /// Steps per trial after the budget override.
    pub fn steps(&self, b: &BudgetOverrides) -> u64 {
        b.steps.unwrap_or(self.spec.steps)
    }

    /// The long runs the figures ask for, one per row (validated): `(row index, steps, figure id)`.
    pub fn long_runs(&self, b: &BudgetOverrides) -> Vec<(usize, u64, String)> {
        let mut runs: Vec<(usize, u64, String)> = Vec::new();
        for f in self.spec.figures.iter().filter(|f| f.kind == FigureKind::Trajectory) {
            if let (Some(steps), Some(row)) = (f.steps, self.row_index(&f.row)) {
                if !runs.iter().any(|r| r.0 == row) {
                    runs.push((row, b.long_steps.unwrap_or(steps), f.id.clone()));
                }
            }
        }
        runs
    }

    /// The index of the row named `name`.
    pub fn row_index(&self, name: &str) -> Option<usize> {
        self.rows.iter().position(|r| r.name == name)
    }

    /// Whether trial `trial` of row `row` records its trajectory or where reward was received.
    pub fn recording(&self, row: usize, trial: TrialId) -> Recording {
        let name = &self.rows[row].name;
        let figs = || self.spec.figures.iter().filter(|f| &f.row == name);
        Recording {
            trajectory: trial == TrialId::Chain(0)
                && figs().any(|f| f.kind == FigureKind::Trajectory && f.steps.is_none()),
            rewards: figs().any(|f| f.kind == FigureKind::Opportunity),
        }
    }

    /// The seed of trial `trial` of row `row`.
    pub fn trial_seed(&self, row: usize, trial: TrialId) -> u64 {
        derive_seed(
            self.spec.seed,
            &[
                hash_str(self.spec.seeds_from.as_deref().unwrap_or(&self.spec.id)),
                hash_str(&self.rows[row].name),
                trial.seed_index(),
            ],
        )
    }

    /// The seed of trial `trial` of row `row`'s random-policy walk: a function of the row's
    /// walk key ([`Row::walk`]: arena, robot, space, actions, the experiment's seed) and the
    /// trial's number only, so every row (of any experiment) with the same environment walks the
    /// same walk, and no walk shares a stream with a learner's trial.
    pub fn walk_seed(&self, row: usize, trial: TrialId) -> u64 {
        derive_seed(self.rows[row].walk, &[hash_str("random-walk"), trial.seed_index()])
    }

    /// Where a trial handed `start` begins: there when the experiment chains its trials (the
    /// default, Section 4.1: "the end position and orientation of the e-puck mobile robot became
    /// the start position and orientation for the next trial"), at the arena's start pose
    /// (`None`) when `chain_trials = false`. Applied inside the trial, so that every caller (the
    /// runner, a resumed journal, a replay) starts it at the same place.
    fn chained<'a>(&self, start: Option<&'a RobotState>) -> Option<&'a RobotState> {
        start.filter(|_| self.spec.chain_trials)
    }

    /// The learner's parameters (Dyna-Q as the experiment sets it).
    pub fn learner_params(&self) -> DynaQParams {
        self.spec.learner
    }

    /// Runs trial `trial` of row `row` with `policy` acting, from `start` (the arena's start
    /// pose when `None`, or when the experiment does not chain its trials). (One trial of a compiled row; [`goalrl::learn::trial::run_trial`] is the
    /// loop it drives. The random policy's trial is the row's share of its walk,
    /// [`run_walk_trial`].)
    pub fn run_row_trial(
        &self,
        row: usize,
        trial: TrialId,
        steps: u64,
        start: Option<&RobotState>,
        rec: Recording,
        policy: Policy,
    ) -> Result<TrialRecord> {
        self.run_row_trial_watched(row, trial, steps, start, rec, policy, |_| {})
    }

    /// [`Experiment::run_row_trial`], with `watch` called after every step with what the step
    /// did ([`StepSeen`]): the same trial, step for step (the replay, `crate::replay`, records
    /// it this way).
    #[allow(clippy::too_many_arguments)]
    pub fn run_row_trial_watched<W: FnMut(&StepSeen)>(
        &self,
        row: usize,
        trial: TrialId,
        steps: u64,
        start: Option<&RobotState>,
        rec: Recording,
        policy: Policy,
        mut watch: W,
    ) -> Result<TrialRecord> {
        if policy == Policy::Random {
            let mut recs = run_walk_trial_watched(&[(self, row)], trial, steps, start, watch)?;
            return Ok(recs.remove(0));
        }
        let r = &self.rows[row];
        let seed = self.trial_seed(row, trial);
        let mut env = EpuckEnv::new(r.sim.clone(), self.space.clone(), self.actions, derive_seed(seed, &[1]))?;
        if let Some(s) = self.chained(start) {
            env.set_robot(*s);
        }
        let action = std::cell::Cell::new(0);
        let dynaq = DynaQ::new(self.learner_params(), self.space.num_states(), env.num_actions())?;
        let mut agent = Tap {
            agent: dynaq,
            action: &action,
        };
        let mut rng = rng(derive_seed(seed, &[2]));
        let mut seen = Seen::new(self, row, steps, rec, env.robot());
        let res = run_trial(
            &mut env,
            &r.reward,
            &mut agent,
            steps,
            self.spec.curve_window,
            &mut rng,
            |t, e: &EpuckEnv, o| {
                seen.step(t, e, std::slice::from_ref(o));
                watch(&StepSeen {
                    t,
                    robot: e.robot(),
                    action: action.get(),
                    outcomes: std::slice::from_ref(o),
                });
            },
        );
        Ok(seen.record(self, row, trial, Policy::Learner, res, env.robot()))
    }
}

/// What one step of a trial did, as [`Experiment::run_row_trial_watched`] shows it.
#[derive(Debug, Clone, Copy)]
pub struct StepSeen<'a> {
    /// The step, 0-based.
    pub t: u64,
    /// The robot after the step.
    pub robot: &'a RobotState,
    /// The action taken.
    pub action: usize,
    /// The reward's outcome of the step: one for a learner's trial; for a walk, one per member
    /// of the walk, in order.
    pub outcomes: &'a [Outcome],
}

/// An agent whose every action is noted in a cell, for a trial's watcher; otherwise the agent
/// itself (the same calls, the same random numbers).
struct Tap<'a, A> {
    agent: A,
    action: &'a std::cell::Cell<usize>,
}

impl<A: Agent> Agent for Tap<'_, A> {
    #[inline]
    fn act(&mut self, state: u64, t: u64, steps: u64, rng: &mut goalrl::rng::Rng) -> usize {
        let a = self.agent.act(state, t, steps, rng);
        self.action.set(a);
        a
    }

    #[inline]
    fn learn(&mut self, state: u64, action: usize, reward: f64, next: u64, rng: &mut goalrl::rng::Rng) {
        self.agent.learn(state, action, reward, next, rng)
    }

    fn reset(&mut self) {
        self.agent.reset()
    }
}

/// What a learner's trial records as it goes: the path and the rewarded cells when asked
/// ([`Recording`]), the behaviour and the compound rules' counts.
struct Seen<'a> {
    rec: Recording,
    steps: u64,
    stride: u64,
    trajectory: Vec<[f32; 2]>,
    grid: Grid,
    cells: BTreeMap<u32, u32>,
    behaviour: Behaviour,
    last: goalrl_sim::Vec2,
    rules: RuleCounts<'a>,
}

impl<'a> Seen<'a> {
    fn new(e: &'a Experiment, row: usize, steps: u64, rec: Recording, robot: &RobotState) -> Self {
        let r = &e.rows[row];
        let mut trajectory = Vec::new();
        if rec.trajectory {
            trajectory.push([robot.x as f32, robot.y as f32]);
        }
        Seen {
            rec,
            steps,
            stride: (steps / TRAJECTORY_POINTS).max(1),
            trajectory,
            grid: Grid::of(r.sim.arena()),
            cells: BTreeMap::new(),
            behaviour: Behaviour::default(),
            last: robot.position(),
            rules: RuleCounts::of(&r.reward),
        }
    }

    #[inline]
    fn step(&mut self, t: u64, e: &EpuckEnv, o: &[Outcome]) {
        let p = e.robot();
        let success = o[0].success;
        if self.rec.trajectory && (t + 1) % self.stride == 0 {
            self.trajectory.push([p.x as f32, p.y as f32]);
        }
        if self.rec.rewards && success {
            if let Some(c) = self.grid.cell_of(p.x, p.y) {
                *self.cells.entry(c).or_default() += 1;
            }
        }
        self.behaviour.observe(p, &mut self.last);
        self.rules.count(e.observation(), success);
    }

    fn record(
        self,
        e: &Experiment,
        row: usize,
        trial: TrialId,
        policy: Policy,
        res: goalrl::learn::trial::TrialResult,
        end: &RobotState,
    ) -> TrialRecord {
        let r = &e.rows[row];
        TrialRecord {
            experiment: e.spec.id.clone(),
            row: r.name.clone(),
            trial,
            policy,
            behaviour: self.behaviour,
            rule_steps: self.rules.steps,
            fingerprint: r.fingerprint,
            steps: self.steps,
            metrics: res.metrics,
            curve: res.curve,
            states: res.states,
            end: *end,
            trajectory: self.rec.trajectory.then_some(self.trajectory),
            reward_cells: self
                .rec
                .rewards
                .then(|| self.cells.into_iter().map(|(c, n)| [c, n]).collect()),
        }
    }
}

/// Compound rows: per rule, `[steps active, steps rewarded]`.
struct RuleCounts<'a> {
    compound: Option<&'a Compound>,
    steps: Vec<[u64; 2]>,
}

impl<'a> RuleCounts<'a> {
    fn of(reward: &'a RowReward) -> Self {
        let compound = match reward {
            RowReward::Compound(c) => Some(c),
            RowReward::Primitive(_) => None,
        };
        RuleCounts {
            compound,
            steps: vec![[0u64; 2]; compound.map_or(0, |c| c.rules.len())],
        }
    }

    #[inline]
    fn count(&mut self, observation: &[f64], success: bool) {
        if let Some(i) = self.compound.and_then(|c| c.rule_for(observation)) {
            self.steps[i][0] += 1;
            self.steps[i][1] += success as u64;
        }
    }
}

impl Behaviour {
    /// Adds one step of the robot at `p` (`last`: its previous position, updated).
    #[inline]
    fn observe(&mut self, p: &RobotState, last: &mut goalrl_sim::Vec2) {
        let forward = p.wheels[LEFT].measured > 0.0 && p.wheels[RIGHT].measured > 0.0 && !p.blocked;
        self.forward_along_wall += (forward && (p.readings.ir(2) || p.readings.ir(5))) as u64;
        self.contacts += p.blocked as u64;
        self.on_track += p.readings.dark(1) as u64;
        self.distance += (p.position() - *last).norm();
        *last = p.position();
    }
}

/// Trial `trial` of the random policy's walk shared by `members` (rows, each of its experiment,
/// all with one walk key, [`Row::walk`]), from `start`: the walk is run once, with the uniformly
/// random policy ([`RandomAgent`], nothing learned), and scored for every member's reward (its
/// metrics, curve and rule counts); one record per member, in order. A member's record is the
/// same whichever other members share the walk. Baselines record no trajectory or reward map.
pub fn run_walk_trial(
    members: &[(&Experiment, usize)],
    trial: TrialId,
    steps: u64,
    start: Option<&RobotState>,
) -> Result<Vec<TrialRecord>> {
    run_walk_trial_watched(members, trial, steps, start, |_| {})
}

/// [`run_walk_trial`], with `watch` called after every step with what the step did
/// ([`StepSeen`], an outcome per member).
pub fn run_walk_trial_watched<W: FnMut(&StepSeen)>(
    members: &[(&Experiment, usize)],
    trial: TrialId,
    steps: u64,
    start: Option<&RobotState>,
    mut watch: W,
) -> Result<Vec<TrialRecord>> {
    let Some(&(e0, row0)) = members.first() else {
        return Ok(vec![]);
    };
    one_walk(members)?;
    let r0 = &e0.rows[row0];
    let seed = e0.walk_seed(row0, trial);
    let mut env = EpuckEnv::new(r0.sim.clone(), e0.space.clone(), e0.actions, derive_seed(seed, &[1]))?;
    // (Members share a walk only with the same `chain_trials`: it is part of the walk key.)
    if let Some(s) = e0.chained(start) {
        env.set_robot(*s);
    }
    let mut rng = rng(derive_seed(seed, &[2]));
    let rewards: Vec<(&dyn RewardFunction, u64)> = members
        .iter()
        .map(|(e, row)| (&e.rows[*row].reward as &dyn RewardFunction, e.spec.curve_window))
        .collect();
    let mut rules: Vec<RuleCounts> = members
        .iter()
        .map(|(e, row)| RuleCounts::of(&e.rows[*row].reward))
        .collect();
    let mut behaviour = Behaviour::default();
    let mut last = env.robot().position();
    let action = std::cell::Cell::new(0);
    let mut agent = Tap {
        agent: RandomAgent::new(e0.actions.len()),
        action: &action,
    };
    let results = run_walk(
        &mut env,
        &rewards,
        &mut agent,
        steps,
        &mut rng,
        |t, e: &EpuckEnv, outcomes| {
            behaviour.observe(e.robot(), &mut last);
            for (k, o) in outcomes.iter().enumerate() {
                rules[k].count(e.observation(), o.success);
            }
            watch(&StepSeen {
                t,
                robot: e.robot(),
                action: action.get(),
                outcomes,
            });
        },
    );
    Ok(members
        .iter()
        .zip(results)
        .zip(rules)
        .map(|((&(e, row), res), rules)| {
            let r = &e.rows[row];
            TrialRecord {
                experiment: e.spec.id.clone(),
                row: r.name.clone(),
                trial,
                policy: Policy::Random,
                behaviour,
                rule_steps: rules.steps,
                fingerprint: r.fingerprint,
                steps,
                metrics: res.metrics,
                curve: res.curve,
                states: res.states,
                end: *env.robot(),
                trajectory: None,
                reward_cells: None,
            }
        })
        .collect())
}

/// Refuses members (rows of experiments) that do not share one walk key ([`Row::walk`]).
fn one_walk(members: &[(&Experiment, usize)]) -> Result<()> {
    let Some(&(e0, row0)) = members.first() else {
        return Ok(());
    };
    let walk = e0.rows[row0].walk;
    match members.iter().find(|(e, row)| e.rows[*row].walk != walk) {
        Some((e, row)) => Err(Error::invalid(
            &e.origin,
            format!("row `{}`", e.rows[*row].name),
            "has another environment than the walk it was given to share",
            "report this: the runner groups rows by walk key",
        )),
        None => Ok(()),
    }
}

/// At most about this many points are kept of a trajectory.
pub const TRAJECTORY_POINTS: u64 = 5_000;

/// What a trial records besides its metrics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Recording {
    /// Record the robot's path (for a trajectory figure).
    pub trajectory: bool,
    /// Record where reward was received (for an opportunity map).
    pub rewards: bool,
}

/// One finished trial: what the journal stores and the results are built from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialRecord {
    /// The experiment's id.
    pub experiment: String,
    /// The row's name.
    pub row: String,
    /// Which trial of the row.
    pub trial: TrialId,
    /// Who acted (absent in the journal: the learner).
    #[serde(default, skip_serializing_if = "Policy::is_learner")]
    pub policy: Policy,
    /// What the robot did, measured from the simulator.
    #[serde(default)]
    pub behaviour: Behaviour,
    /// Compound rows: per rule, `[steps active, steps rewarded]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rule_steps: Vec<[u64; 2]>,
    /// The row's fingerprint when it ran (a journal entry of another configuration is not reused).
    pub fingerprint: u64,
    /// Steps of the trial.
    pub steps: u64,
    /// Metrics M1–M7.
    pub metrics: Metrics,
    /// Sum of rewards per window of the learning curve.
    pub curve: Vec<f64>,
    /// Distinct learning states visited ([`goalrl::learn::trial::TrialResult::states`]).
    #[serde(default)]
    pub states: u64,
    /// The robot at the end: the start of the next trial.
    pub end: RobotState,
    /// The path, about [`TRAJECTORY_POINTS`] points, when recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<Vec<[f32; 2]>>,
    /// `[cell, count]` of the steps that received σ, on [`Grid::of`] the arena.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reward_cells: Option<Vec<[u32; 2]>>,
}

/// Which trial of a row: the n-th (0-based) of its chain, or the long figure run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TrialId {
    /// Trial `n` of the row's chain (each starts where the previous one ended).
    Chain(u32),
    /// The long run a trajectory figure asks for (from the start pose).
    Long,
}

impl TrialId {
    /// The number the trial's seed derives from: `n` for trial `n`, and 2³² − 1 for the long
    /// run (the value earlier versions used to mark it, kept so that seeds and results stay
    /// the same).
    pub fn seed_index(self) -> u64 {
        match self {
            TrialId::Chain(n) => u64::from(n),
            TrialId::Long => u64::from(u32::MAX),
        }
    }
}

// The tests of this module: tests/integration/experiment.rs.
