//! One trial: T steps of acting, rewarding, learning and measuring.
//!
//! The loop is the paper's non-episodic learning (Section 4): the agent acts (Dyna-Q:
//! ε-greedily), the environment steps, the reward function judges the transition
//! `(S_{t−1}, S_t)` (Equations 4–7), the agent learns, and the metrics (M1–M7) accumulate.
//! Nothing here knows the e-puck or Dyna-Q: any [`Environment`], any [`RewardFunction`] and any
//! [`Agent`] will do. A caller that wants trajectories or maps observes each step
//! through the `on_step` callback.

use crate::learn::agent::Agent;
use crate::learn::env::Environment;
use crate::learn::metrics::{Metrics, MetricsAccumulator};
use crate::learn::reward::{Outcome, RewardFunction};
use crate::rng::Rng;

/// What a trial reports.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialResult {
    /// The trial's metrics M1–M7.
    pub metrics: Metrics,
    /// Sum of rewards in consecutive windows of `curve_window` steps (the learning curve).
    pub curve: Vec<f64>,
    /// Distinct learning states visited in the trial, its start state included: how much of the
    /// space (and of a tabular learner's Q-table) the trial filled.
    pub states: u64,
}

/// Runs `steps` steps. `agent` should be fresh (see [`Agent::reset`]); the environment goes on
/// from wherever it is (see [`Environment::reset`]). `on_step(t, env, outcome)` is called after
/// every step.
pub fn run_trial<E, R, A, F>(
    env: &mut E,
    reward: &R,
    agent: &mut A,
    steps: u64,
    curve_window: u64,
    rng: &mut Rng,
    mut on_step: F,
) -> TrialResult
where
    E: Environment + ?Sized,
    R: RewardFunction + ?Sized,
    A: Agent + ?Sized,
    F: FnMut(u64, &E, &Outcome),
{
    let mut prev = env.observation().to_vec();
    let mut s = env.state_index();
    let mut score = Score::new(steps, curve_window);
    // Distances per learning state, when the reward offers to remember them (the same outcomes).
    let mut memo = reward.memo(env.space());
    let mut ids = Ids::new(env.space());
    let mut id = ids.of(s);
    for t in 0..steps {
        let a = agent.act(s, t, steps, rng);
        env.step(a);
        let cur = env.observation();
        let s2 = env.state_index();
        let id2 = ids.of(s2);
        let outcome = match memo.as_mut() {
            Some(m) => reward.evaluate_at(m, &prev, cur, id, id2),
            None => reward.evaluate(&prev, cur),
        };
        id = id2;
        agent.learn(s, a, outcome.reward, s2, rng);
        score.push(&outcome);
        prev.copy_from_slice(cur);
        s = s2;
        on_step(t, env, &outcome);
    }
    score.finish(ids.len())
}

/// Runs `steps` steps of a policy that learns nothing and reads no reward (a random walk), and
/// scores the one walk for every reward of `rewards` (each with its own learning-curve window):
/// the same metrics and curve that [`run_trial`] would give each reward with this policy, the
/// walk computed once. `on_step(t, env, outcomes)` is called after every step with the outcome
/// of each reward, in order.
///
/// The agent's [`Agent::learn`] is never called, so the walk cannot depend on any reward: this
/// is what lets the reproduction share one random-policy baseline walk between every goal of an
/// arena (docs/DEFINITIONS.md, "The random baseline").
pub fn run_walk<E, A, F>(
    env: &mut E,
    rewards: &[(&dyn RewardFunction, u64)],
    agent: &mut A,
    steps: u64,
    rng: &mut Rng,
    mut on_step: F,
) -> Vec<TrialResult>
where
    E: Environment + ?Sized,
    A: Agent + ?Sized,
    F: FnMut(u64, &E, &[Outcome]),
{
    let mut prev = env.observation().to_vec();
    let mut s = env.state_index();
    let mut scores: Vec<Score> = rewards.iter().map(|&(_, w)| Score::new(steps, w)).collect();
    let mut memos: Vec<_> = rewards.iter().map(|(r, _)| r.memo(env.space())).collect();
    let mut ids = Ids::new(env.space());
    let mut id = ids.of(s);
    let mut outcomes = vec![
        Outcome {
            reward: 0.0,
            success: false,
            within: false,
        };
        rewards.len()
    ];
    for t in 0..steps {
        let a = agent.act(s, t, steps, rng);
        env.step(a);
        let cur = env.observation();
        let s2 = env.state_index();
        let id2 = ids.of(s2);
        for (k, ((r, _), memo)) in rewards.iter().zip(&mut memos).enumerate() {
            let o = match memo.as_mut() {
                Some(m) => r.evaluate_at(m, &prev, cur, id, id2),
                None => r.evaluate(&prev, cur),
            };
            scores[k].push(&o);
            outcomes[k] = o;
        }
        id = id2;
        prev.copy_from_slice(cur);
        s = s2;
        on_step(t, env, &outcomes);
    }
    scores.into_iter().map(|sc| sc.finish(ids.len())).collect()
}

/// Compact ids of a trial's learning states (first visit first), for the reward memos (a memo
/// then holds one value per state visited) and the count of states visited
/// ([`TrialResult::states`]). Interned whether or not a memo is used: one load per step from a
/// table of `num_states` `u32`s (187 KB for Section 4's space), beside a simulator step that
/// costs far more. Goal relations intern an experience's states with it too
/// (`goals::relate::rewarded`).
pub(crate) struct Ids {
    map: crate::learn::model::StateIds,
    next: u32,
}

impl Ids {
    pub(crate) fn new(space: &crate::learn::space::StateSpace) -> Self {
        Ids {
            map: crate::learn::model::StateIds::new(space.num_states()),
            next: 0,
        }
    }

    /// States interned so far.
    pub(crate) fn len(&self) -> u64 {
        u64::from(self.next)
    }

    /// The id of dense state index `s`, a new one (`len()` before the call) on its first visit.
    #[inline]
    pub(crate) fn of(&mut self, s: u64) -> u64 {
        let map = &mut self.map;
        if let Some(id) = map.dense_hit(s) {
            return u64::from(id);
        }
        let (id, new) = map.get_or_insert(s, self.next);
        self.next += new as u32;
        u64::from(id)
    }
}

/// The metrics and the learning curve of one reward over a trial, step by step.
#[doc(hidden)] // public for tests/integration/learn_trial.rs only, not part of the API
pub struct Score {
    acc: MetricsAccumulator,
    window: u64,
    /// Steps until the current window closes: a countdown instead of `(t + 1) % window` per
    /// step, a 64-bit division that a shared walk paid once per row it scores (58 in the
    /// reproduction's open arena).
    left: u64,
    curve: Vec<f64>,
    window_sum: f64,
}

impl Score {
    pub fn new(steps: u64, curve_window: u64) -> Self {
        let window = curve_window.max(1);
        Score {
            acc: MetricsAccumulator::default(),
            window,
            left: window,
            curve: Vec::with_capacity((steps / window + 1) as usize),
            window_sum: 0.0,
        }
    }

    #[inline]
    pub fn push(&mut self, o: &Outcome) {
        self.acc.push(o.success, o.within);
        self.window_sum += o.reward;
        self.left -= 1;
        if self.left == 0 {
            self.curve.push(self.window_sum);
            self.window_sum = 0.0;
            self.left = self.window;
        }
    }

    pub fn finish(mut self, states: u64) -> TrialResult {
        // A window begun and not closed: the last, shorter point of the curve.
        if self.left != self.window {
            self.curve.push(self.window_sum);
        }
        TrialResult {
            metrics: self.acc.finish(),
            curve: self.curve,
            states,
        }
    }
}

// The tests of this module: tests/integration/learn_trial.rs.
