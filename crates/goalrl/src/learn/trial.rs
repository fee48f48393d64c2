//! One trial: T steps of acting, rewarding, learning and measuring.
//!
//! The loop is the paper's non-episodic learning (Section 4): the agent acts (Dyna-Q:
//! ε-greedily), the environment steps, the reward function judges the transition
//! `(S_{t−1}, S_t)` (Equations 4–7), the agent learns, and the metrics (M1–M7) accumulate.
//! Nothing here knows the e-puck or Dyna-Q: any [`Environment`], any [`RewardFunction`] and any
//! [`Agent`] will do. A caller that wants trajectories or maps observes each step
//! through the `on_step` callback.

use crate::agent::Agent;
use crate::env::Environment;
use crate::metrics::{Metrics, MetricsAccumulator};
use crate::reward::{Outcome, RewardFunction};
use crate::rng::Rng;

/// What a trial reports.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialResult {
    /// The trial's metrics M1–M7.
    pub metrics: Metrics,
    /// Sum of rewards in consecutive windows of `curve_window` steps (the learning curve).
    pub curve: Vec<f64>,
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
    let mut acc = MetricsAccumulator::default();
    let window = curve_window.max(1);
    let mut curve = Vec::with_capacity((steps / window + 1) as usize);
    let mut window_sum = 0.0;
    for t in 0..steps {
        let a = agent.act(s, t, steps, rng);
        env.step(a);
        let cur = env.observation();
        let outcome = reward.evaluate(&prev, cur);
        let s2 = env.state_index();
        agent.learn(s, a, outcome.reward, s2, rng);
        acc.push(outcome.success, outcome.within);
        window_sum += outcome.reward;
        if (t + 1) % window == 0 {
            curve.push(window_sum);
            window_sum = 0.0;
        }
        prev.copy_from_slice(cur);
        s = s2;
        on_step(t, env, &outcome);
    }
    if steps % window != 0 {
        curve.push(window_sum);
    }
    TrialResult {
        metrics: acc.finish(),
        curve,
    }
}
