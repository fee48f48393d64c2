//! Tabular Dyna-Q (Sutton & Barto, *Reinforcement Learning: An Introduction*, 2nd ed., §8.2),
//! readable top to bottom.
//!
//! After each real step `(S, A, R, S')`:
//! 1. direct RL — one Q-learning update (S&B Eq. 6.8):
//!    `Q(S,A) ← Q(S,A) + α [R + γ max_a Q(S',a) − Q(S,A)]`;
//! 2. model learning — `Model(S,A) ← (R, S')` (deterministic, last seen; the paper, Section 4);
//! 3. planning — `n` times: a previously observed state `S` at random, an action `A` previously
//!    taken in it at random, `(R, S') ← Model(S,A)`, and the same Q-learning update
//!    ([`Planning::Book`]; uniform over observed `(S, A)` pairs is [`Planning::UniformPairs`]).
//!
//! Actions are chosen ε-greedily with ties in the argmax broken at random.
//!
//! **Storage.** States are interned on first sight into compact ids `0, 1, 2, …`, and the
//! Q-table and the model are dense arrays indexed by compact id and action. Only visited states
//! take memory, visited states sit together in cache (a 25,000-step trial on the e-puck visits a
//! few thousand of Section 4's 46,656 states), and a space too large for a dense index table
//! maps its states through a hash map instead (never iterated, so decisions stay
//! deterministic). Arrays are reserved up front, so a trial does not allocate per step for
//! spaces up to [`DENSE_LIMIT`] states. Q-values are `f32`: rewards are ±1 and values stay
//! within ±1/(1−γ), far inside its precision, and half the cache footprint of `f64`.
//!
//! The model, its planning sample and the chunked planner live in `learn::model` (private)
//! and are the all-goal learner's too; this file is what makes them Dyna-Q: the model stores
//! the reward itself, and the agent holds one Q-table.

use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::learn::model::{backup, greedy, td_target, td_target_unchecked, Entry, Model, TERMINAL};
use crate::rng::Rng;

pub use crate::learn::model::{Planning, DENSE_LIMIT};

/// The exploration rate over a trial.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Epsilon {
    /// The same ε at every step (Section 5: 0.1).
    Constant {
        /// ε.
        value: f64,
    },
    /// From `start` down to `end` linearly over `steps` steps (default: the whole trial), then
    /// `end` (Section 4: 0.15 with a linear decay; the end is not reported, 0 by default).
    Linear {
        /// ε at the first step.
        start: f64,
        /// ε from `steps` on (default 0).
        #[serde(default)]
        end: f64,
        /// Steps of the decay (default: the whole trial).
        #[serde(default)]
        steps: Option<u64>,
    },
}

impl Epsilon {
    /// ε at step `t` (0-based) of a trial of `total` steps.
    #[inline]
    pub fn at(&self, t: u64, total: u64) -> f64 {
        match *self {
            Epsilon::Constant { value } => value,
            Epsilon::Linear { start, end, steps } => {
                let n = steps.unwrap_or(total).max(1);
                if t >= n {
                    end
                } else {
                    start + (end - start) * (t as f64 / n as f64)
                }
            }
        }
    }

    fn validate(&self, origin: &str) -> Result<()> {
        let ok = |v: f64| v.is_finite() && (0.0..=1.0).contains(&v);
        let fine = match *self {
            Epsilon::Constant { value } => ok(value),
            Epsilon::Linear { start, end, .. } => ok(start) && ok(end),
        };
        if fine {
            Ok(())
        } else {
            Err(Error::invalid(
                origin,
                "learner.epsilon",
                format!("{self:?} is outside [0, 1]"),
                "use exploration rates between 0 and 1",
            ))
        }
    }
}

/// Dyna-Q's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DynaQParams {
    /// Step size α (default 0.1: not reported in the paper; S&B's Dyna maze, Example 8.1).
    pub alpha: f64,
    /// Discount γ (default 0.95: not reported in the paper; S&B's Dyna maze, Example 8.1).
    pub gamma: f64,
    /// Planning updates per real step n (default 25: Section 4).
    pub planning_steps: u32,
    /// Exploration (default linear from 0.15 to 0 over the trial: Section 4).
    pub epsilon: Epsilon,
    /// Planning sample (default the book's).
    pub planning: Planning,
    /// Initial Q-value (default 0).
    pub q_init: f64,
}

impl Default for DynaQParams {
    fn default() -> Self {
        Self {
            alpha: 0.1,
            gamma: 0.95,
            planning_steps: 25,
            epsilon: Epsilon::Linear {
                start: 0.15,
                end: 0.0,
                steps: None,
            },
            planning: Planning::Book,
            q_init: 0.0,
        }
    }
}

impl DynaQParams {
    /// Checks that every parameter is finite and in range; `origin` names the file for the message.
    pub fn validate(&self, origin: &str) -> Result<()> {
        if !(self.alpha.is_finite() && self.alpha > 0.0 && self.alpha <= 1.0) {
            return Err(Error::invalid(
                origin,
                "learner.alpha",
                format!("is {}", self.alpha),
                "use a step size in (0, 1]",
            ));
        }
        if !(self.gamma.is_finite() && (0.0..=1.0).contains(&self.gamma)) {
            return Err(Error::invalid(
                origin,
                "learner.gamma",
                format!("is {}", self.gamma),
                "use a discount in [0, 1]",
            ));
        }
        if !self.q_init.is_finite() {
            return Err(Error::invalid(
                origin,
                "learner.q_init",
                "is not finite",
                "use a finite initial value",
            ));
        }
        self.epsilon.validate(origin)
    }
}

/// A Dyna-Q agent over `num_states` discrete states and `num_actions` actions (at most 64).
#[derive(Debug, Clone)]
pub struct DynaQ {
    params: DynaQParams,
    num_actions: usize,
    /// Q-values, `[id * A + a]`: kept apart from the model so that the table the `max` reads
    /// stays small (20 bytes a state for 5 actions; a trial's few thousand states fit in L1).
    #[doc(hidden)] // public for tests/integration/learn_dynaq.rs only, not part of the API
    pub q: Vec<f32>,
    /// `Model(S, A) ← (R, S')` and the observed states planning samples from.
    model: Model<f32>,
    updates: u64,
}

impl DynaQ {
    /// A fresh agent for `num_states` states and `num_actions` actions (at most 64).
    pub fn new(params: DynaQParams, num_states: u64, num_actions: usize) -> Result<Self> {
        params.validate("learner")?;
        if num_actions == 0 || num_actions > 64 {
            return Err(Error::invalid(
                "learner",
                "num_actions",
                format!("is {num_actions}"),
                "use between 1 and 64 actions",
            ));
        }
        let reserve = num_states.min(1 << 16) as usize;
        Ok(Self {
            params,
            num_actions,
            q: Vec::with_capacity(reserve * num_actions),
            model: Model::new(params.planning, num_states, num_actions, reserve),
            updates: 0,
        })
    }

    /// The agent's parameters.
    pub fn params(&self) -> &DynaQParams {
        &self.params
    }

    /// Forgets everything (a fresh Q-table and model), keeping the memory.
    pub fn reset(&mut self) {
        self.q.clear();
        self.model.clear();
        self.updates = 0;
    }

    /// The compact id of state `s`, interning it (and its row of initial values) on first sight.
    #[inline(always)]
    #[doc(hidden)] // public for tests/integration/learn_dynaq.rs only, not part of the API
    pub fn id(&mut self, s: u64) -> u32 {
        self.model.id(s, || {
            self.q
                .extend(std::iter::repeat_n(self.params.q_init as f32, self.num_actions))
        })
    }

    /// State id `id`'s row of Q-values.
    #[inline(always)]
    fn row(&self, id: u32) -> &[f32] {
        let a = self.num_actions;
        &self.q[id as usize * a..id as usize * a + a]
    }

    /// ε-greedy action in state `s`, ties in the argmax broken at random.
    #[inline]
    pub fn act(&mut self, s: u64, epsilon: f64, rng: &mut Rng) -> usize {
        let id = self.id(s);
        if epsilon > 0.0 && rng.random::<f64>() < epsilon {
            rng.random_range(0..self.num_actions)
        } else {
            greedy(self.row(id), rng)
        }
    }

    /// The greedy action in `s` (ties at random), without exploring.
    pub fn best_action(&mut self, s: u64, rng: &mut Rng) -> usize {
        let id = self.id(s);
        greedy(self.row(id), rng)
    }

    /// `Q(s, a)`, or the initial value for a state never seen.
    pub fn q(&self, s: u64, a: usize) -> f64 {
        self.model.lookup(s).map_or(self.params.q_init, |id| {
            self.q[id as usize * self.num_actions + a] as f64
        })
    }

    /// Learns from the real step `(s, a, r, s2)`: a Q-learning update, the model update, then
    /// `n` planning updates.
    #[inline]
    pub fn learn(&mut self, s: u64, a: usize, r: f64, s2: u64, terminal: bool, rng: &mut Rng) {
        let i = self.id(s);
        let j = if terminal { TERMINAL } else { self.id(s2) };
        let na = self.num_actions;
        let k = i as usize * na + a;
        let r = r as f32;
        let (alpha, gamma) = (self.params.alpha as f32, self.params.gamma as f32);

        // (1) Direct RL: S&B Eq. 6.8.
        let target = td_target(r, j, &self.q, na, gamma);
        backup(&mut self.q[k], alpha, target);
        self.updates += 1;

        // (2) Model learning: Model(S, A) ← (R, S'), last seen.
        self.model.record(i, a, Entry { payload: r, next: j });

        // (3) Planning: n simulated updates from the model, drawn and replayed in chunks by the
        // planner both learners share (`learn::model`; `tests/integration/planner_oracle.rs`
        // checks it against one sample drawn and applied at a time, bit for bit). The paper's
        // action sets get loops compiled for their size (row strides and `max` become
        // constants; measured in docs/PERFORMANCE.md); any other size runs the same code with a
        // run-time stride.
        let n = self.params.planning_steps as usize;
        match na {
            5 => self.plan::<5>(n, rng),
            3 => self.plan::<3>(n, rng),
            _ => self.plan::<0>(n, rng),
        }
    }

    /// `n` planning updates; `NA` is the number of actions, or 0 for "read it at run time".
    #[inline(always)]
    fn plan<const NA: usize>(&mut self, n: usize, rng: &mut Rng) {
        let (alpha, gamma) = (self.params.alpha as f32, self.params.gamma as f32);
        let na = if NA > 0 { NA } else { self.num_actions };
        // A row per interned state, so that every recorded entry's next row is in the table.
        assert_eq!(self.q.len(), self.model.states_seen() * na);
        // SAFETY: the planner hands the target only recorded entries with this table, whose next
        // is TERMINAL or an interned state (`Model::record` asserts it), and the table holds a
        // row per interned state (asserted above).
        let target = |e: Entry<f32>, q: &[f32]| unsafe { td_target_unchecked(e.payload, e.next, q, na, gamma) };
        self.model.plan::<NA>(&mut self.q, n, alpha, target, rng);
        self.updates += n as u64;
    }

    /// Number of distinct states seen so far.
    pub fn states_seen(&self) -> usize {
        self.model.states_seen()
    }

    /// Number of Q-value updates so far (real and planning).
    pub fn updates(&self) -> u64 {
        self.updates
    }
}

// The tests of this module: tests/integration/learn_dynaq.rs.
