//! Agents: what [`run_trial`](crate::learn::trial::run_trial) drives.
//!
//! The paper's learner is tabular Dyna-Q ([`DynaQ`]); a reader who wants to compare it with an
//! agent of their own — or with no learning at all ([`RandomAgent`]) — plugs it in through
//! [`Agent`] and gets the same loop, the same rewards (Equations 4–7 of the paper) and the same
//! metrics (M1–M7) for free.
//!
//! Design decisions:
//!
//! - States are the environment's discrete indices (`u64`, see
//!   [`Environment::state_index`](crate::learn::env::Environment::state_index)), because every agent of
//!   the paper is tabular. An agent that wants the state vector can be given the environment's
//!   space at construction and keep its own copy of what it needs.
//! - [`Agent::act`] receives the step `t` and the trial's length, so that schedules such as the
//!   paper's linearly decaying ε (Section 4) live inside the agent rather than in the loop.
//! - Randomness is passed in explicitly as the project's pinned generator ([`Rng`]), never
//!   drawn from a global source: a trial stays a pure function of its seed whatever the agent.
//! - The trial is non-episodic (Section 4 of the paper), so [`Agent::learn`] has no terminal
//!   flag; [`DynaQ::learn`] keeps one for episodic uses such as Sutton & Barto's Dyna maze.

use crate::learn::dynaq::DynaQ;
use crate::rng::{below, Rng};

/// A learning (or non-learning) agent over discrete states and actions.
///
/// [`DynaQ`] implements it with the paper's ε-greedy policy and Dyna-Q updates; its inherent
/// methods of the same names (with an explicit ε and a terminal flag) stay available, so call
/// the trait's through `Agent::act(&mut agent, …)` when holding a concrete `DynaQ`.
pub trait Agent {
    /// The action to take in state `state` at step `t` (0-based) of a trial of `steps` steps;
    /// actions are `0..n` for the environment's `n = num_actions()`.
    fn act(&mut self, state: u64, t: u64, steps: u64, rng: &mut Rng) -> usize;
    /// Learns from the real transition: `action` in `state` gave `reward` and led to `next`.
    fn learn(&mut self, state: u64, action: usize, reward: f64, next: u64, rng: &mut Rng);
    /// Forgets everything learned, for a fresh trial.
    fn reset(&mut self);
}

impl Agent for DynaQ {
    #[inline]
    fn act(&mut self, state: u64, t: u64, steps: u64, rng: &mut Rng) -> usize {
        let epsilon = self.params().epsilon.at(t, steps);
        DynaQ::act(self, state, epsilon, rng)
    }

    #[inline]
    fn learn(&mut self, state: u64, action: usize, reward: f64, next: u64, rng: &mut Rng) {
        DynaQ::learn(self, state, action, reward, next, false, rng)
    }

    fn reset(&mut self) {
        DynaQ::reset(self)
    }
}

/// The uniformly random policy: every action with probability `1 / num_actions`, nothing
/// learned. A baseline that shows how often a goal is met by chance.
///
/// (The reproduction's baseline, `RowResult.baseline` in `results.json`, is Dyna-Q at ε = 1
/// without planning — the same policy — so that its random stream stays that of the published
/// golden files.)
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RandomAgent {
    num_actions: usize,
}

impl RandomAgent {
    /// A random agent over `num_actions` actions (at least one, at most `u32::MAX`).
    pub fn new(num_actions: usize) -> Self {
        Self {
            num_actions: num_actions.clamp(1, u32::MAX as usize),
        }
    }
}

impl Agent for RandomAgent {
    #[inline]
    fn act(&mut self, _state: u64, _t: u64, _steps: u64, rng: &mut Rng) -> usize {
        below(rng, self.num_actions as u32) as usize
    }

    fn learn(&mut self, _state: u64, _action: usize, _reward: f64, _next: u64, _rng: &mut Rng) {}

    fn reset(&mut self) {}
}

// The tests of this module: tests/integration/learn_agent.rs.
