//! Competence, measured apart from learning.
//!
//! A goal's competence is its metric when the goal's greedy policy (ties at random) runs for a
//! fixed test period from each of a set of start poses, without learning, averaged over the
//! poses: M1 (periods of two or more consecutive successes) for maintenance, M5 (percentage of
//! steps rewarded) for approach and avoidance, M2 (steps rewarded) for achievement, the metrics
//! the paper reports for those types (Tables 1–4). The random policy's competence, measured the
//! same way, is the baseline a goal must beat to count as mastered
//! (`goalrl_repro::allgoal::MasteryParams`).
//!
//! The start poses ([`start_poses`]) are the arena's start and points spread over its bounding
//! box at headings a quarter turn apart, kept only where the robot fits; the robot starts at rest
//! each time, so that a goal needing speed must be reached, not inherited.

use serde::{Deserialize, Serialize};

use crate::learn::env::{Environment, EpuckEnv};
use crate::learn::metrics::MetricsAccumulator;
use crate::learn::reward::GoalType;
use crate::rng::Rng;
use goalrl_sim::RobotState;

use super::learner::{AllGoal, GoalSet};

/// How competence is tested.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CompetenceParams {
    /// Steps of each test run (default 500: 32 s of the robot's time).
    pub test_steps: u64,
    /// Start poses (default 4; at most 9).
    pub poses: usize,
    /// Real steps between two tests of every goal (default 25,000: one paper trial).
    pub every: u64,
    /// Test runs of the random policy per pose for the baseline (default 16).
    pub random_runs: u32,
    /// The metric of each goal type (default M1, M5, M5, M2: see [`metric_of`]).
    pub metrics: CompetenceMetrics,
}

/// The competence metric of each goal type, by name (`M1` … `M7`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CompetenceMetrics {
    /// Maintenance (default M1).
    pub maintenance: String,
    /// Approach (default M5).
    pub approach: String,
    /// Avoidance (default M5).
    pub avoidance: String,
    /// Achievement (default M2).
    pub achievement: String,
}

impl Default for CompetenceMetrics {
    fn default() -> Self {
        Self {
            maintenance: metric_of(GoalType::Maintenance).into(),
            approach: metric_of(GoalType::Approach).into(),
            avoidance: metric_of(GoalType::Avoidance).into(),
            achievement: metric_of(GoalType::Achievement).into(),
        }
    }
}

impl CompetenceMetrics {
    /// The metric of goal type `ty`.
    pub fn of(&self, ty: GoalType) -> &str {
        match ty {
            GoalType::Maintenance => &self.maintenance,
            GoalType::Approach => &self.approach,
            GoalType::Avoidance => &self.avoidance,
            GoalType::Achievement => &self.achievement,
        }
    }
}

impl Default for CompetenceParams {
    fn default() -> Self {
        Self {
            test_steps: 500,
            poses: 4,
            every: 25_000,
            random_runs: 16,
            metrics: CompetenceMetrics::default(),
        }
    }
}

/// The metric that measures a goal type's competence by default: M1, M5 or M2 (see the module
/// docs).
pub fn metric_of(ty: GoalType) -> &'static str {
    match ty {
        GoalType::Maintenance => "M1",
        GoalType::Approach | GoalType::Avoidance => "M5",
        GoalType::Achievement => "M2",
    }
}

/// Up to `n` start poses (at most 9) in `env`'s arena, at rest, sensors read (see the module
/// docs).
pub fn start_poses(env: &EpuckEnv, n: usize) -> Vec<RobotState> {
    use std::f64::consts::FRAC_PI_2;
    let sim = env.simulator();
    let start = sim.initial_state();
    let (lo, hi) = sim.arena().bounds;
    let frac = [
        (0.25, 0.25, 0.0),
        (0.75, 0.75, 2.0),
        (0.75, 0.25, 1.0),
        (0.25, 0.75, -1.0),
        (0.5, 0.2, 1.0),
        (0.5, 0.8, -1.0),
        (0.2, 0.5, 0.0),
        (0.8, 0.5, 2.0),
    ];
    let mut poses = vec![start];
    let mut rng = crate::rng::rng(0);
    for &(fx, fy, turns) in &frac {
        if poses.len() >= n.min(9) {
            break;
        }
        let mut s = start;
        s.x = lo.x + fx * (hi.x - lo.x);
        s.y = lo.y + fy * (hi.y - lo.y);
        s.theta = goalrl_sim::wrap_angle(start.theta + turns * FRAC_PI_2);
        if sim.overlaps(s.position()) {
            continue;
        }
        sim.sense(&mut s, &mut rng);
        poses.push(s);
    }
    poses.truncate(n.max(1));
    poses
}

/// Goal `g`'s competence under `policy(state, rng)`: `metric` of one test run of `steps` steps
/// from each pose, one value per pose. `env` is a scratch environment (its robot is replaced).
#[allow(clippy::too_many_arguments)]
pub fn competence_of<P: FnMut(u64, &mut Rng) -> usize>(
    env: &mut EpuckEnv,
    poses: &[RobotState],
    goals: &GoalSet,
    g: usize,
    metric: &str,
    steps: u64,
    mut policy: P,
    rng: &mut Rng,
) -> Vec<f64> {
    let n = env.space().len();
    let (mut prev, mut cur) = (vec![0.0; n], vec![0.0; n]);
    let mut values = Vec::with_capacity(poses.len());
    for pose in poses {
        env.set_robot(*pose);
        let mut acc = MetricsAccumulator::default();
        goals.read(env.observation(), &mut prev);
        let mut s = env.state_index();
        for _ in 0..steps {
            let a = policy(s, rng);
            env.step(a);
            goals.read(env.observation(), &mut cur);
            let (success, within) = goals.judge_one(g, &prev, &cur);
            acc.push(success, within);
            std::mem::swap(&mut prev, &mut cur);
            s = env.state_index();
        }
        values.push(acc.finish().get(metric).unwrap_or(0.0));
    }
    values
}

/// Every goal's competence under its own greedy policy in `learner`, `[goal][pose]`.
pub fn greedy_competence(
    env: &mut EpuckEnv,
    poses: &[RobotState],
    goals: &GoalSet,
    learner: &AllGoal,
    p: &CompetenceParams,
    rng: &mut Rng,
) -> Vec<Vec<f64>> {
    (0..goals.len())
        .map(|g| {
            let metric = p.metrics.of(goals.goal_type(g));
            competence_of(
                env,
                poses,
                goals,
                g,
                metric,
                p.test_steps,
                |s, r| learner.greedy(g, s, r),
                rng,
            )
        })
        .collect()
}

/// Every goal's competence under the uniformly random policy, `[goal][run × pose]`
/// (`p.random_runs` runs from each pose).
pub fn random_competence(
    env: &mut EpuckEnv,
    poses: &[RobotState],
    goals: &GoalSet,
    p: &CompetenceParams,
    rng: &mut Rng,
) -> Vec<Vec<f64>> {
    let na = env.num_actions() as u32;
    (0..goals.len())
        .map(|g| {
            let metric = p.metrics.of(goals.goal_type(g));
            (0..p.random_runs.max(1))
                .flat_map(|_| {
                    competence_of(
                        env,
                        poses,
                        goals,
                        g,
                        metric,
                        p.test_steps,
                        |_, r| crate::rng::below(r, na) as usize,
                        rng,
                    )
                })
                .collect()
        })
        .collect()
}
