//! The comparison: on the same budget of real steps as the paper's one-goal-per-trial protocol,
//! which goals each goal-selection strategy masters, and how soon.
//!
//! A config file (`experiments/extensions/all-goal.toml`) names the arena, the goals (catalogs
//! with their goal types), the learner, the competence test, the mastery level and the
//! strategies. The budget is `steps_per_goal × goals` real steps (the paper: 25,000 steps per
//! goal and trial, Section 4), the same for every strategy:
//!
//! - `paper` — the paper's protocol: goal after goal, a fresh learner for each, which learns
//!   only its own goal, the robot back at the start pose, ε decaying over the goal's trial;
//! - every other strategy — one life of the whole budget, one [`AllGoal`] learner updating every
//!   goal from every step; the [`GoalSelector`] picks which goal's
//!   ε-greedy policy drives each attempt (ε follows the learner's schedule over each attempt).
//!
//! Every `competence.every` steps (and at the end) every goal's competence is tested
//! ([`competence`](goalrl::learn::allgoal::competence)). A goal is **mastered** when its mean competence over the
//! repeats reaches [`MasteryParams`]' level against the random policy's; "how soon" is the first
//! test from which it stays mastered to the end.
//!
//! Runs (strategy × repeat) go in parallel; each draws from generators derived from the seed,
//! the strategy's name and the repeat, and results are gathered in order, so the output is the
//! same whatever the thread count.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;

use goalrl::error::{Error, Result};
use goalrl::learn::allgoal::competence::{greedy_competence, random_competence, start_poses, CompetenceParams};
use goalrl::learn::allgoal::learner::{AllGoal, AllGoalParams, GoalSet, PlanFor};
use goalrl::learn::allgoal::select::{GoalSelector, Situation, Strategy};
use goalrl::learn::dynaq::DynaQParams;
use goalrl::learn::env::{ActionSet, Environment, EpuckEnv};
use goalrl::learn::goal::Catalog;
use goalrl::learn::reward::{GoalType, Primitive, RewardParams};
use goalrl::learn::space::StateSpace;
use goalrl::rng::{derive_seed, hash_str, rng};
use goalrl_sim::{Arena, EpuckParams, Simulator};

/// A catalog and the goal type its goals are learned as.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoalSource {
    /// A built-in catalog (`paper-table1`) or a catalog file relative to the config.
    pub catalog: String,
    /// The goal type: `maintenance`, `approach`, `avoidance` or `achievement`.
    pub reward: GoalType,
}

/// When a goal counts as mastered: its competence beats the random policy's by a one-sided
/// Welch's t-test at [`ALPHA`](crate::agreement::ALPHA) = 0.05 (the project's test of
/// "learned", [`welch`](crate::agreement::welch)) over the test runs (start poses × repeats
/// against start poses × random runs), and its mean exceeds the random policy's by at least the
/// larger of a gap in the metric's units and `spread` standard deviations of the random policy's
/// runs, so that a small but consistent gain does not count (the random policy already meets
/// aG1, "no change", on ~390 of 500 steps, ± 12: a policy at 400 is not a master of it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MasteryParams {
    /// Least gain for M1, periods per test run (default 1).
    pub gap_m1: f64,
    /// … for M5, percentage points (default 2).
    pub gap_m5: f64,
    /// … for M2, steps per test run (default 5).
    pub gap_m2: f64,
    /// … for the other metrics (default 1).
    pub gap_other: f64,
    /// Least gain in standard deviations of the random policy's runs (default 2).
    pub spread: f64,
}

impl Default for MasteryParams {
    fn default() -> Self {
        Self {
            gap_m1: 1.0,
            gap_m5: 2.0,
            gap_m2: 5.0,
            gap_other: 1.0,
            spread: 2.0,
        }
    }
}

impl MasteryParams {
    /// The least gain for `metric`.
    pub fn gap(&self, metric: &str) -> f64 {
        match metric {
            "M1" => self.gap_m1,
            "M5" => self.gap_m5,
            "M2" => self.gap_m2,
            _ => self.gap_other,
        }
    }

    /// Whether the test runs `competence` (in `metric`) are mastery against the random policy's
    /// runs `random`.
    pub fn mastered(&self, metric: &str, competence: &[f64], random: &[f64]) -> bool {
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        let (mr, n) = (mean(random), random.len().max(2) as f64);
        let sd = (random.iter().map(|x| (x - mr).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        mean(competence) >= mr + self.gap(metric).max(self.spread * sd)
            && crate::agreement::welch(metric, competence, random, true).is_some_and(|w| w.better)
    }
}

/// The comparison's config file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AllGoalConfig {
    /// The run's id (names nothing on disk; shown in the report).
    pub id: String,
    /// A title for the report.
    #[serde(default)]
    pub title: String,
    /// A preset or an arena file relative to the config (default `open-5m`, Section 4).
    #[serde(default = "default_arena")]
    pub arena: String,
    /// The action set (default `section4`).
    #[serde(default = "default_actions")]
    pub actions: String,
    /// The goals, catalog by catalog (in one state space).
    pub goals: Vec<GoalSource>,
    /// Real steps per goal of the paper's protocol (default 25,000); the budget is this times
    /// the number of goals.
    #[serde(default = "default_steps")]
    pub steps_per_goal: u64,
    /// Independent repeats of each strategy (default 3).
    #[serde(default = "default_repeats")]
    pub repeats: u32,
    /// Base seed (default 2019).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// ρ, σ, φ, the distance (default the paper's, see [`RewardParams`]).
    #[serde(default)]
    pub reward_params: RewardParams,
    /// Dyna-Q's parameters, shared by every goal (default the paper's, see [`DynaQParams`]).
    #[serde(default)]
    pub learner: DynaQParams,
    /// Which goals plan (default the pursued one).
    #[serde(default)]
    pub plan_for: PlanFor,
    /// The competence test.
    #[serde(default)]
    pub competence: CompetenceParams,
    /// The mastery level.
    #[serde(default)]
    pub mastery: MasteryParams,
    /// The strategies compared.
    pub strategy: Vec<Strategy>,
}

fn default_arena() -> String {
    "open-5m".into()
}
fn default_actions() -> String {
    "section4".into()
}
fn default_steps() -> u64 {
    25_000
}
fn default_repeats() -> u32 {
    3
}
fn default_seed() -> u64 {
    2019
}

/// Limits that keep a run's time and memory bounded.
const MAX_STEPS_PER_GOAL: u64 = 10_000_000;
const MAX_REPEATS: u32 = 100;
/// Strategies of one comparison (5,000 took 47 s and 800 MB at the quick budget).
const MAX_STRATEGIES: usize = 32;
/// Random-policy runs per pose of the baseline.
const MAX_RANDOM_RUNS: u32 = 1_000;
/// Simulated steps of one run in all: as an experiment's (`validate::limits::MAX_EXPERIMENT_STEPS`).
const MAX_RUN_STEPS: u64 = crate::validate::limits::MAX_EXPERIMENT_STEPS;

/// One goal as the results list it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GoalInfo {
    /// Id (`G1`, `aG5`).
    pub id: String,
    /// Meaning.
    pub meaning: String,
    /// The goal type.
    pub reward: GoalType,
    /// The competence metric (M1, M5, M2).
    pub metric: String,
    /// The catalog's "valid" column.
    pub valid: Option<bool>,
}

/// One strategy's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StrategyResult {
    /// Its name.
    pub name: String,
    /// Mean competence over the repeats and start poses, `[test][goal]`, at
    /// [`Comparison::test_steps`].
    pub competence: Vec<Vec<f64>>,
    /// Per goal and test, whether it passes the mastery level then (all repeats' runs).
    pub mastered_then: Vec<Vec<bool>>,
    /// Per goal, the first test step from which it stays mastered to the end (`None`: not
    /// mastered at the end), on all the repeats' runs.
    pub mastered_at: Vec<Option<u64>>,
    /// Goals mastered at the end (all repeats' runs).
    pub mastered: usize,
    /// Goals mastered at the end in each repeat (its own runs).
    pub mastered_per_repeat: Vec<usize>,
    /// Per goal, the mean share of the budget spent pursuing it.
    pub pursued_share: Vec<f64>,
    /// Share of the budget spent pursuing goals the catalog marks invalid.
    pub invalid_share: f64,
}

/// The comparison's results (`results.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// The config's id.
    pub id: String,
    /// The config's title.
    pub title: String,
    /// The config as run.
    pub config: AllGoalConfig,
    /// The budget, real steps.
    pub total_steps: u64,
    /// Real steps at each competence test (0 first).
    pub test_steps: Vec<u64>,
    /// The goals.
    pub goals: Vec<GoalInfo>,
    /// The random policy's mean competence per goal.
    pub random: Vec<f64>,
    /// The random policy's test runs per goal (start poses × runs).
    pub random_runs: Vec<Vec<f64>>,
    /// The start poses `(x, y, θ)` of the tests.
    pub poses: Vec<(f64, f64, f64)>,
    /// Per strategy.
    pub strategies: Vec<StrategyResult>,
}

/// A config checked and loaded: the simulator, the goals and the goal set.
pub struct Prepared {
    /// The config.
    pub config: AllGoalConfig,
    env: EpuckEnv,
    space: StateSpace,
    goals: GoalSet,
    singles: Vec<GoalSet>,
    infos: Vec<GoalInfo>,
}

impl AllGoalConfig {
    /// Reads and checks a config file.
    pub fn load(path: &Path) -> Result<Prepared> {
        let origin = path.display().to_string();
        Self::read(path)?.prepare(&origin, path.parent())
    }

    /// Reads a config file, unchecked ([`AllGoalConfig::prepare`] checks it).
    pub fn read(path: &Path) -> Result<Self> {
        let text = Error::read_config(path)?;
        let origin = path.display().to_string();
        toml::from_str(&text).map_err(|e| Error::Parse {
            message: goalrl_sim::input::toml_message(&origin, &text, &e),
            origin,
        })
    }

    /// The same config with a small budget for tests (`--quick`): 2,000 steps per goal, one
    /// repeat, tests every 17,000 steps of 200 steps from 2 poses, 2 random runs.
    pub fn quick(mut self) -> Self {
        self.steps_per_goal = 2_000;
        self.repeats = 1;
        self.competence.every = 17_000;
        self.competence.test_steps = 200;
        self.competence.poses = 2;
        self.competence.random_runs = 2;
        for s in &mut self.strategy {
            if let Strategy::RoundRobin { period, .. } = s {
                *period = (*period).min(2_000);
            }
        }
        self
    }

    /// Refuses a run of more than [`MAX_RUN_STEPS`] simulated steps in all (learning, the
    /// competence tests and the random baseline), counted for `goals` goals before any runs.
    fn check_work(&self, origin: &str, goals: u64) -> Result<()> {
        let c = &self.competence;
        let runs = (self.strategy.len() as u64).saturating_mul(self.repeats as u64);
        let budget = self.steps_per_goal.saturating_mul(goals);
        let learn = budget.saturating_mul(runs);
        let test = goals.saturating_mul(c.poses as u64).saturating_mul(c.test_steps);
        let tests = budget
            .div_ceil(c.every)
            .saturating_add(1)
            .saturating_mul(runs)
            .saturating_mul(test);
        let random = test.saturating_mul(c.random_runs as u64);
        let total = learn.saturating_add(tests).saturating_add(random);
        if total > MAX_RUN_STEPS {
            return Err(Error::invalid(
                origin,
                "competence",
                format!(
                    "makes {total} simulated steps in all ({learn} learning, {tests} in competence tests every {} \
                     steps, {random} for the random baseline), more than the {MAX_RUN_STEPS} a run may take \
                     (about ten minutes on 2 cores)",
                    c.every
                ),
                "test less often (a larger competence.every), with fewer test_steps, poses or random_runs, or run \
                 fewer strategies or repeats",
            ));
        }
        Ok(())
    }

    /// Checks everything and loads the arena and the goals; `origin` names the file in errors and
    /// `base` is its folder (for relative paths).
    pub fn prepare(self, origin: &str, base: Option<&Path>) -> Result<Prepared> {
        // The id and the title go into the report (Markdown, HTML and its chart's SVG).
        goalrl::input::name(origin, "id", &self.id)?;
        goalrl::input::text(origin, "title", &self.title)?;
        self.check_budget(origin)?;
        self.check_competence(origin)?;
        self.check_mastery(origin)?;
        self.check_strategies(origin)?;
        self.check_learner(origin)?;
        let (space, rewards, infos) = self.load_goals(origin, base)?;
        if rewards.len() > goalrl::learn::allgoal::learner::MAX_GOALS {
            return Err(Error::invalid(
                origin,
                "goals",
                format!("holds {} goals", rewards.len()),
                format!("use at most {} goals", goalrl::learn::allgoal::learner::MAX_GOALS),
            ));
        }
        self.check_work(origin, rewards.len() as u64)?;
        let env = self.load_env(base, &space)?;
        let singles = rewards
            .iter()
            .map(|r| GoalSet::new(vec![r.clone()], &space))
            .collect::<Result<Vec<_>>>()?;
        let goals = GoalSet::new(rewards, &space)?;
        Ok(Prepared {
            config: self,
            env,
            space,
            goals,
            singles,
            infos,
        })
    }

    /// Checks `steps_per_goal` and `repeats` against their limits.
    fn check_budget(&self, origin: &str) -> Result<()> {
        if self.steps_per_goal == 0 || self.steps_per_goal > MAX_STEPS_PER_GOAL {
            return Err(Error::invalid(
                origin,
                "steps_per_goal",
                format!("is {}", self.steps_per_goal),
                format!("use between 1 and {MAX_STEPS_PER_GOAL}, e.g. the paper's 25000"),
            ));
        }
        if self.repeats == 0 || self.repeats > MAX_REPEATS {
            return Err(Error::invalid(
                origin,
                "repeats",
                format!("is {}", self.repeats),
                format!("use between 1 and {MAX_REPEATS}"),
            ));
        }
        Ok(())
    }

    /// Checks the competence test: its sizes, the random baseline's runs and the metrics.
    fn check_competence(&self, origin: &str) -> Result<()> {
        let c = &self.competence;
        if c.test_steps == 0 || c.test_steps > 100_000 || c.every == 0 || c.poses == 0 || c.poses > 9 {
            return Err(Error::invalid(
                origin,
                "competence",
                format!("{c:?} has a zero or too large field"),
                "use test_steps in 1..=100000, every >= 1, poses in 1..=9",
            ));
        }
        // The baseline's spread needs two runs in all (random_runs from each of the poses).
        if !(1..=MAX_RANDOM_RUNS).contains(&c.random_runs) || c.random_runs as usize * c.poses < 2 {
            return Err(Error::invalid(
                origin,
                "competence.random_runs",
                format!("is {} (from each of {} poses)", c.random_runs, c.poses),
                format!(
                    "use between 1 and {MAX_RANDOM_RUNS}, at least two runs in all (the baseline's spread needs \
                     two; default 16)"
                ),
            ));
        }
        for ty in [
            GoalType::Maintenance,
            GoalType::Approach,
            GoalType::Avoidance,
            GoalType::Achievement,
        ] {
            let name = c.metrics.of(ty);
            if !goalrl::learn::metrics::NAMES.contains(&name) {
                return Err(Error::invalid(
                    origin,
                    format!("competence.metrics.{}", ty.as_str()),
                    format!("is `{name}`"),
                    "use one of M1, M2, M3, M4, M5, M6, M7",
                ));
            }
        }
        Ok(())
    }

    /// Checks that the mastery level's gaps and spread are finite and not negative.
    fn check_mastery(&self, origin: &str) -> Result<()> {
        let m = &self.mastery;
        if ![m.gap_other, m.gap_m1, m.gap_m2, m.gap_m5, m.spread]
            .iter()
            .all(|v| v.is_finite() && *v >= 0.0)
        {
            return Err(Error::invalid(
                origin,
                "mastery",
                format!("{m:?}"),
                "use finite numbers >= 0",
            ));
        }
        Ok(())
    }

    /// Checks the strategies: at least one, at most [`MAX_STRATEGIES`], each valid and with its
    /// own name.
    fn check_strategies(&self, origin: &str) -> Result<()> {
        if self.strategy.is_empty() {
            return Err(Error::invalid(
                origin,
                "strategy",
                "is empty",
                "add at least one [[strategy]] table",
            ));
        }
        if self.strategy.len() > MAX_STRATEGIES {
            return Err(Error::invalid(
                origin,
                "strategy",
                format!("lists {} strategies", self.strategy.len()),
                format!("compare at most {MAX_STRATEGIES} (each runs `repeats` times, and the report charts them all)"),
            ));
        }
        let mut names = std::collections::BTreeSet::new();
        for (i, s) in self.strategy.iter().enumerate() {
            s.validate(origin, &format!("strategy[{i}]"))?;
            if !names.insert(s.name()) {
                return Err(Error::invalid(
                    origin,
                    format!("strategy[{i}].name"),
                    format!("`{}` is used twice", s.name()),
                    "give each strategy its own name",
                ));
            }
        }
        Ok(())
    }

    /// Checks the learner's parameters (the all-goal learner plans only as the book does).
    fn check_learner(&self, origin: &str) -> Result<()> {
        self.learner.validate(origin)?;
        if self.learner.planning != goalrl::learn::dynaq::Planning::Book {
            return Err(Error::invalid(
                origin,
                "learner.planning",
                "is uniform-pairs",
                "the all-goal learner samples planning as the book does; remove the field",
            ));
        }
        Ok(())
    }

    /// Loads the catalogs of `goals` (relative to `base`), each checked against its goal type and
    /// the first catalog's state space: the space, every goal's reward and its info.
    fn load_goals(&self, origin: &str, base: Option<&Path>) -> Result<(StateSpace, Vec<Primitive>, Vec<GoalInfo>)> {
        if self.goals.is_empty() {
            return Err(Error::invalid(
                origin,
                "goals",
                "is empty",
                "add [[goals]] with a catalog and a reward",
            ));
        }
        let mut space: Option<StateSpace> = None;
        let mut rewards = Vec::new();
        let mut infos = Vec::new();
        for (i, src) in self.goals.iter().enumerate() {
            let builtin = crate::builtin::is(crate::builtin::Kind::Catalog, &src.catalog);
            let name = goalrl::resolve_path(base, &src.catalog, builtin);
            let cat = Catalog::load(&name)?;
            let sp = check_catalog(origin, i, src, &cat, space.as_ref())?;
            for g in &cat.goals {
                let p = Primitive::new(src.reward, g.values.clone(), self.reward_params.clone(), &sp)?
                    .with_free(&g.free_mask(&sp));
                rewards.push(p);
                infos.push(GoalInfo {
                    id: g.id.clone(),
                    meaning: g.meaning.clone(),
                    reward: src.reward,
                    metric: self.competence.metrics.of(src.reward).into(),
                    valid: g.valid,
                });
            }
            space = Some(sp);
        }
        let space = space.expect("at least one catalog");
        Ok((space, rewards, infos))
    }

    /// The environment: the arena (relative to `base`), the e-puck, the action set, in `space`.
    fn load_env(&self, base: Option<&Path>, space: &StateSpace) -> Result<EpuckEnv> {
        let arena_name = goalrl::resolve_path(
            base,
            &self.arena,
            crate::builtin::is(crate::builtin::Kind::Arena, &self.arena),
        );
        let params = EpuckParams::default();
        let arena = Arena::load(&arena_name, params.body_radius)?;
        let sim = Simulator::new(arena, params)?;
        let actions = ActionSet::preset(&self.actions)?;
        EpuckEnv::new(sim, space.clone(), actions, 1)
    }
}

/// Checks catalog `cat` of `goals[i]` (`src`): its kind fits the goal type, and its state space
/// is the first catalog's (`first`, `None` for the first). Returns its state space.
fn check_catalog(
    origin: &str,
    i: usize,
    src: &GoalSource,
    cat: &Catalog,
    first: Option<&StateSpace>,
) -> Result<StateSpace> {
    if cat.kind != src.reward.goal_kind() {
        return Err(Error::invalid(
            origin,
            format!("goals[{i}].reward"),
            format!(
                "`{}` takes {:?} goals but `{}` holds {:?} goals",
                src.reward.as_str(),
                src.reward.goal_kind(),
                src.catalog,
                cat.kind
            ),
            "use achievement for event catalogs and maintenance, approach or avoidance for state catalogs",
        ));
    }
    let sp = cat.state_space();
    if let Some(s0) = first {
        if *s0 != sp {
            return Err(Error::invalid(
                origin,
                format!("goals[{i}].catalog"),
                format!(
                    "`{}` is in space `{}`, the first catalog in `{}`",
                    src.catalog, sp.name, s0.name
                ),
                "use catalogs of one state space",
            ));
        }
    }
    Ok(sp)
}

/// What one run (strategy × repeat) gives.
struct RunOut {
    /// `[test][goal][pose]`.
    competence: Vec<Vec<Vec<f64>>>,
    pursued: Vec<u64>,
}

impl Prepared {
    /// The budget: steps per goal × goals.
    pub fn total_steps(&self) -> u64 {
        self.config.steps_per_goal * self.goals.len() as u64
    }

    /// The real steps at which competence is tested: 0, every `every`, and the end.
    pub fn test_steps(&self) -> Vec<u64> {
        let total = self.total_steps();
        let every = self.config.competence.every;
        let mut v: Vec<u64> = (0..).map(|k| k * every).take_while(|&t| t < total).collect();
        v.push(total);
        v
    }

    fn params(&self, reach: Option<f64>) -> AllGoalParams {
        AllGoalParams {
            dynaq: self.config.learner,
            plan_for: self.config.plan_for,
            reach,
        }
    }

    /// Runs every strategy `repeats` times (in parallel) and gathers the results.
    /// `progress(done, total)` is called as runs finish.
    pub fn run(&self, progress: &(dyn Fn(usize, usize) + Sync)) -> Result<Comparison> {
        let cfg = &self.config;
        let poses = start_poses(&self.env, cfg.competence.poses);
        let random_runs = self.random_baseline(&poses);
        let random: Vec<f64> = random_runs
            .iter()
            .map(|v| v.iter().sum::<f64>() / v.len() as f64)
            .collect();
        let jobs: Vec<(usize, u32)> = (0..cfg.strategy.len())
            .flat_map(|s| (0..cfg.repeats).map(move |r| (s, r)))
            .collect();
        let outs = self.run_jobs(&jobs, &poses, progress)?;
        let test_steps = self.test_steps();
        let strategies = cfg
            .strategy
            .iter()
            .enumerate()
            .map(|(si, s)| {
                let runs: Vec<&RunOut> = jobs
                    .iter()
                    .zip(&outs)
                    .filter(|((j, _), _)| *j == si)
                    .map(|(_, o)| o)
                    .collect();
                self.strategy_result(s, &runs, &random_runs, &test_steps)
            })
            .collect();
        Ok(Comparison {
            id: cfg.id.clone(),
            title: cfg.title.clone(),
            config: cfg.clone(),
            total_steps: self.total_steps(),
            test_steps,
            goals: self.infos.clone(),
            random,
            random_runs,
            poses: poses.iter().map(|p| (p.x, p.y, p.theta)).collect(),
            strategies,
        })
    }

    /// The random policy's test runs per goal (start poses × runs), from its own generator.
    fn random_baseline(&self, poses: &[goalrl_sim::RobotState]) -> Vec<Vec<f64>> {
        let cfg = &self.config;
        let mut scratch = self.env.clone();
        random_competence(
            &mut scratch,
            poses,
            &self.goals,
            &cfg.competence,
            &mut rng(derive_seed(cfg.seed, &[hash_str("random-baseline")])),
        )
    }

    /// Runs the `jobs` (strategy, repeat) in parallel, results in the jobs' order, calling
    /// `progress(done, total)` as each finishes.
    fn run_jobs(
        &self,
        jobs: &[(usize, u32)],
        poses: &[goalrl_sim::RobotState],
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<Vec<RunOut>> {
        let done = std::sync::atomic::AtomicUsize::new(0);
        jobs.par_iter()
            .map(|&(s, r)| {
                let out = self.run_one(&self.config.strategy[s], r, poses);
                let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(d, jobs.len());
                out
            })
            .collect::<Result<Vec<_>>>()
    }

    /// Strategy `s`'s results from its repeats' `runs`, against the random policy's runs.
    fn strategy_result(
        &self,
        s: &Strategy,
        runs: &[&RunOut],
        random_runs: &[Vec<f64>],
        test_steps: &[u64],
    ) -> StrategyResult {
        let total = self.total_steps();
        let g = self.goals.len();
        let n = runs.len() as f64;
        // All repeats' runs of goal `gi` at test `k`.
        let pooled = |k: usize, gi: usize| -> Vec<f64> {
            runs.iter().flat_map(|o| o.competence[k][gi].iter().copied()).collect()
        };
        let competence: Vec<Vec<f64>> = (0..test_steps.len())
            .map(|k| {
                (0..g)
                    .map(|gi| {
                        let v = pooled(k, gi);
                        v.iter().sum::<f64>() / v.len() as f64
                    })
                    .collect()
            })
            .collect();
        let mastered_then: Vec<Vec<bool>> = (0..test_steps.len())
            .map(|k| {
                (0..g)
                    .map(|gi| self.passes(gi, &pooled(k, gi), &random_runs[gi]))
                    .collect()
            })
            .collect();
        let mastered_at = first_for_good(&mastered_then, test_steps);
        let mastered_per_repeat = runs
            .iter()
            .map(|o| self.mastered_in(o, random_runs, test_steps))
            .collect();
        let pursued_share: Vec<f64> = (0..g)
            .map(|gi| runs.iter().map(|o| o.pursued[gi] as f64).sum::<f64>() / n / total as f64)
            .collect();
        let invalid_share = pursued_share
            .iter()
            .zip(&self.infos)
            .filter(|(_, i)| i.valid == Some(false))
            .map(|(p, _)| p)
            .sum();
        StrategyResult {
            name: s.name(),
            mastered: mastered_at.iter().flatten().count(),
            competence,
            mastered_then,
            mastered_at,
            mastered_per_repeat,
            pursued_share,
            invalid_share,
        }
    }

    /// Goals that one run `o` masters at the end, on its own test runs.
    fn mastered_in(&self, o: &RunOut, random_runs: &[Vec<f64>], test_steps: &[u64]) -> usize {
        let g = self.goals.len();
        let then: Vec<Vec<bool>> = o
            .competence
            .iter()
            .map(|row| (0..g).map(|gi| self.passes(gi, &row[gi], &random_runs[gi])).collect())
            .collect();
        first_for_good(&then, test_steps).iter().flatten().count()
    }

    /// Whether goal `g`'s test runs `runs` pass the mastery level.
    fn passes(&self, g: usize, runs: &[f64], random: &[f64]) -> bool {
        self.config.mastery.mastered(&self.infos[g].metric, runs, random)
    }

    /// One run (strategy × repeat): the paper's protocol or one life of the whole budget, from
    /// generators derived from the seed, the strategy's name and the repeat.
    fn run_one(&self, strategy: &Strategy, repeat: u32, poses: &[goalrl_sim::RobotState]) -> Result<RunOut> {
        let base = derive_seed(self.config.seed, &[hash_str(&strategy.name()), repeat as u64]);
        let n = self.space.len();
        let g_count = self.goals.len();
        let mut run = Run {
            r: rng(derive_seed(base, &[1])),
            test_rng: rng(derive_seed(base, &[2])),
            env: self.env.clone(),
            test_env: self.env.clone(),
            prev: vec![0.0; n],
            cur: vec![0.0; n],
            poses,
            pursued: vec![0u64; g_count],
            competence: Vec::with_capacity(self.test_steps().len()),
        };
        match strategy.selector(g_count) {
            None => self.paper_protocol(&mut run)?,
            Some(selector) => self.one_life(&mut run, strategy, selector)?,
        }
        Ok(RunOut {
            competence: run.competence,
            pursued: run.pursued,
        })
    }

    /// The paper's protocol: one fresh single-goal learner per goal, in turn; a test that falls
    /// in goal `g`'s trial tests `g`'s learner so far and the other goals as last tested.
    fn paper_protocol(&self, run: &mut Run) -> Result<()> {
        let cfg = &self.config;
        let tests = self.test_steps();
        let na = run.env.num_actions();
        let empty = AllGoal::new(self.params(None), &self.goals, self.space.num_states(), na)?;
        let mut final_c = greedy_competence(
            &mut run.test_env,
            run.poses,
            &self.goals,
            &empty,
            &cfg.competence,
            &mut run.test_rng,
        );
        let mut next_test = 0;
        for g in 0..self.goals.len() {
            let single = &self.singles[g];
            let learner = self.paper_trial(run, g, &tests, &mut next_test, &final_c)?;
            run.pursued[g] = cfg.steps_per_goal;
            final_c[g] = competence_one(
                &mut run.test_env,
                run.poses,
                single,
                &learner,
                &cfg.competence,
                &mut run.test_rng,
            );
        }
        while run.competence.len() < tests.len() {
            run.competence.push(final_c.clone());
        }
        Ok(())
    }

    /// Goal `g`'s trial of the paper's protocol: a fresh learner of that goal alone, the robot
    /// back at the start pose, ε decaying over the trial; the tests due in it (`tests` from
    /// `next_test`) use `last` for the other goals. Returns the trained learner.
    fn paper_trial(
        &self,
        run: &mut Run,
        g: usize,
        tests: &[u64],
        next_test: &mut usize,
        last: &[Vec<f64>],
    ) -> Result<AllGoal> {
        let cfg = &self.config;
        let single = &self.singles[g];
        let per = cfg.steps_per_goal;
        let na = run.env.num_actions();
        let mut learner = AllGoal::new(self.params(None), single, self.space.num_states(), na)?;
        run.env.reset();
        single.read(run.env.observation(), &mut run.prev);
        let mut s = run.env.state_index();
        for t in 0..per {
            let global = g as u64 * per + t;
            while *next_test < tests.len() && tests[*next_test] == global {
                let mut row = last.to_vec();
                row[g] = competence_one(
                    &mut run.test_env,
                    run.poses,
                    single,
                    &learner,
                    &cfg.competence,
                    &mut run.test_rng,
                );
                run.competence.push(row);
                *next_test += 1;
            }
            let eps = cfg.learner.epsilon.at(t, per);
            let a = learner.act(0, s, eps, &mut run.r);
            run.env.step(a);
            single.read(run.env.observation(), &mut run.cur);
            let (succ, _) = single.judge(&run.prev, &run.cur);
            let s2 = run.env.state_index();
            learner.learn(s, a, succ, s2, 0, &mut run.r);
            std::mem::swap(&mut run.prev, &mut run.cur);
            s = s2;
        }
        Ok(learner)
    }

    /// One life of the whole budget: one all-goal learner updating every goal from every step,
    /// the `selector` picking which goal's ε-greedy policy drives each attempt.
    fn one_life(&self, run: &mut Run, strategy: &Strategy, mut selector: Box<dyn GoalSelector + Send>) -> Result<()> {
        let cfg = &self.config;
        let total = self.total_steps();
        let tests = self.test_steps();
        let na = run.env.num_actions();
        let mut learner = AllGoal::new(self.params(strategy.reach()), &self.goals, self.space.num_states(), na)?;
        let pure = self.goals.is_pure();
        self.goals.read(run.env.observation(), &mut run.prev);
        let mut s = run.env.state_index();
        let (mut goal, mut start, mut end, mut successes) = (0usize, 0u64, 0u64, 0u64);
        let mut next_test = 0;
        for t in 0..total {
            while next_test < tests.len() && tests[next_test] == t {
                self.test_all(run, &learner);
                next_test += 1;
            }
            if t == end {
                if t > 0 {
                    selector.record(goal, successes, t - start);
                }
                goal = selector.choose(
                    &Situation {
                        t,
                        state: s,
                        learner: &learner,
                        pursued: &run.pursued,
                    },
                    &mut run.r,
                );
                start = t;
                end = (t + selector.period()).min(total);
                successes = 0;
            }
            let eps = cfg.learner.epsilon.at(t - start, selector.period());
            let a = learner.act(goal, s, eps, &mut run.r);
            run.env.step(a);
            self.goals.read(run.env.observation(), &mut run.cur);
            let s2 = run.env.state_index();
            let succ = match learner.recall(s, a, s2) {
                Some(bits) if pure => bits,
                _ => self.goals.judge(&run.prev, &run.cur).0,
            };
            learner.learn(s, a, succ, s2, goal, &mut run.r);
            successes += succ >> goal & 1;
            run.pursued[goal] += 1;
            std::mem::swap(&mut run.prev, &mut run.cur);
            s = s2;
        }
        self.test_all(run, &learner);
        Ok(())
    }

    /// Tests every goal's greedy competence under `learner`, adding a row to the run's.
    fn test_all(&self, run: &mut Run, learner: &AllGoal) {
        let row = greedy_competence(
            &mut run.test_env,
            run.poses,
            &self.goals,
            learner,
            &self.config.competence,
            &mut run.test_rng,
        );
        run.competence.push(row);
    }
}

/// One run's state: its generators (the learner's and the tests'), its environments (the
/// learner's and the tests'), the observation buffers, and what it gives so far.
struct Run<'a> {
    r: goalrl::rng::Rng,
    test_rng: goalrl::rng::Rng,
    env: EpuckEnv,
    test_env: EpuckEnv,
    prev: Vec<f64>,
    cur: Vec<f64>,
    poses: &'a [goalrl_sim::RobotState],
    pursued: Vec<u64>,
    /// `[test][goal][pose]`.
    competence: Vec<Vec<Vec<f64>>>,
}

/// Per goal, the first test from which `then[test][goal]` holds to the end.
fn first_for_good(then: &[Vec<bool>], steps: &[u64]) -> Vec<Option<u64>> {
    let goals = then.first().map_or(0, Vec::len);
    (0..goals)
        .map(|g| {
            let last = then.len() - 1;
            if !then[last][g] {
                return None;
            }
            let mut first = last;
            while first > 0 && then[first - 1][g] {
                first -= 1;
            }
            Some(steps[first])
        })
        .collect()
}

/// The competence of a single-goal learner's only goal, one value per pose.
fn competence_one(
    env: &mut EpuckEnv,
    poses: &[goalrl_sim::RobotState],
    single: &GoalSet,
    learner: &AllGoal,
    p: &CompetenceParams,
    rng: &mut goalrl::rng::Rng,
) -> Vec<f64> {
    greedy_competence(env, poses, single, learner, p, rng).swap_remove(0)
}
