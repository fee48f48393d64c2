//! One Dyna-Q learner for a whole goal catalog: a Q-table per goal over one shared model.
//!
//! **Why it works.** Every goal-type reward (Equations 4–7) is a function of the transition
//! `(S_{t−1}, S_t)` alone ([`RewardFunction`]), so every real
//! transition is a training example for every goal at once: each goal's Q-table takes a
//! Q-learning update (S&B Eq. 6.8) from it with that goal's own reward, whatever goal the robot
//! was pursuing (Q-learning is off-policy). The model `(S, A) → S'` (deterministic, last seen, as
//! in [`DynaQ`](crate::learn::dynaq::DynaQ)) is the same for every goal and is stored once.
//!
//! **Rewards in planning.** A planning update of goal `g` replays a stored transition `(S, A, S')`
//! and needs `g`'s reward for it. The stored transition's rewards are judged once, when the real
//! step is stored, for all goals, and kept as one bit per goal (success: σ_g, else φ_g) beside
//! the next state: eight bytes per model entry for up to 64 goals, instead of the transition's
//! two state vectors. This is the reward each goal's own Dyna-Q would have stored with the
//! transition (`Model(S,A) ← (R, S')`), so for one goal the learner is exactly [`DynaQ`](crate::learn::dynaq::DynaQ)
//! (tested). With the default rewards on the learning state ([`RewardOn`])
//! the reward is even a function of the two state indices, so the bit is also what judging
//! `(S, S')` again would give.
//!
//! **Who plans** ([`PlanFor`]): the pursued goal only (the default; `n` planning updates per real
//! step, as one Dyna-Q), every goal (the same `n` samples replayed into every table: `n · G`
//! updates), or the pursued goal plus a rotating share (`n` for the pursued goal and `k` for one
//! other goal, a different one each step).
//!
//! **Cost model** (Q-updates per real step, `G` goals, `n` planning steps): `G` direct updates,
//! plus `n` ([`PlanFor::Pursued`]), `n · G` ([`PlanFor::All`]) or `n + k`
//! ([`PlanFor::Rotating`]); plus `G + n` updates of the reach tables when they are kept
//! ([`AllGoalParams::reach`]). Measured in `cargo bench -p goalrl-bench --bench allgoal`.
//!
//! **Reach tables** (optional). For the opportunity-aware goal choice
//! ([`select`](super::select)), each goal can also keep `P_g(S, A)`: the discounted chance of a
//! success of `g`, learned by the same off-policy updates with reward 1 on a success (which ends
//! the count) and 0 otherwise, started at 0: `P ← P + α [1 − P]` on a success, else
//! `P ← P + α [γ_r max_a' P(S', a') − P]`, from every real step for every goal and, each step,
//! from `n` planning samples for one goal in turn (so a goal's reach spreads through the model
//! even while it is not pursued). A goal that was never met stays at exactly 0 everywhere; a
//! goal met a few steps away from `S` reads about `γ_r^steps`.
//!
//! **Storage and planning.** The model, the observed states, the planning sample and the chunked
//! planner are [`DynaQ`](crate::learn::dynaq::DynaQ)'s own (the private `learn::model`, written
//! once for both): states interned into compact ids on first sight, dense arrays per compact id;
//! a model entry holds the next state and the goals' success bits (16 bytes); one `f32` row of
//! `A` values per state and goal.

use rand::RngExt;

use crate::error::{Error, Result};
use crate::learn::dynaq::{DynaQParams, Planning};
use crate::learn::model::{backup, bootstrap, greedy, max_row, replay, Entry, Model};
use crate::learn::reward::{GoalType, Primitive, RewardFunction, RewardOn};
use crate::learn::space::StateSpace;
use crate::rng::Rng;

/// The most goals one learner holds (one bit each in a model entry).
pub const MAX_GOALS: usize = 64;

/// Which goals plan after each real step (see the module docs for the cost).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, Default)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum PlanFor {
    /// Only the goal being pursued: `n` updates, as one Dyna-Q (default).
    #[default]
    Pursued,
    /// Every goal: the same `n` samples replayed into each goal's table, `n · G` updates.
    All,
    /// The pursued goal (`n` updates) and one other goal in turn (`extra` updates).
    Rotating {
        /// Planning updates for the rotating goal each step.
        extra: u32,
    },
}

/// The learner's parameters.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AllGoalParams {
    /// α, γ, n and the initial value, as for one Dyna-Q (defaults: the paper's, see
    /// [`DynaQParams`]); ε is the behaviour's, read by the caller. Planning samples states as
    /// the book does ([`Planning::Book`]; the other sample is refused).
    pub dynaq: DynaQParams,
    /// Which goals plan (default: the pursued one).
    pub plan_for: PlanFor,
    /// Keep the reach tables, with this discount `γ_r` (default `None`: not kept; the
    /// opportunity-aware choice sets 0.9).
    pub reach: Option<f64>,
}

impl Default for AllGoalParams {
    fn default() -> Self {
        Self {
            dynaq: DynaQParams::default(),
            plan_for: PlanFor::Pursued,
            reach: None,
        }
    }
}

/// The goals' rewards, judged together on each transition.
///
/// All goals must read states the same way (all on the learning state, or all on the state
/// vector), so that the states are quantised once per step ([`GoalSet::read`]) rather than once
/// per goal; each goal is then judged on the state vector of those values, which is the same
/// judgement (quantising a bin centre gives the bin centre back).
#[derive(Debug, Clone)]
pub struct GoalSet {
    /// The goals as given.
    goals: Vec<Primitive>,
    /// The same goals, reading the vectors as given (what [`GoalSet::judge`] calls).
    on_read: Vec<Primitive>,
    space: StateSpace,
    on: RewardOn,
}

impl GoalSet {
    /// A set of at most [`MAX_GOALS`] rewards in `space`, all on the same [`RewardOn`].
    pub fn new(goals: Vec<Primitive>, space: &StateSpace) -> Result<Self> {
        if goals.is_empty() || goals.len() > MAX_GOALS {
            return Err(Error::invalid(
                "all-goal",
                "goals",
                format!("has {} goals", goals.len()),
                format!("give between 1 and {MAX_GOALS} goals"),
            ));
        }
        let on = goals[0].params.on;
        if goals.iter().any(|g| g.params.on != on) {
            return Err(Error::invalid(
                "all-goal",
                "reward.on",
                "differs between goals",
                "compute every goal's reward on the same vector",
            ));
        }
        let on_read = goals
            .iter()
            .map(|g| {
                let mut p = g.clone();
                if on == RewardOn::LearningState {
                    let params = crate::learn::reward::RewardParams {
                        on: RewardOn::StateVector,
                        ..g.params.clone()
                    };
                    let free: Vec<bool> = (0..g.goal.len()).map(|i| !g.active().contains(&i)).collect();
                    p = Primitive::new(g.ty, g.goal.clone(), params, space)?
                        .with_free(&free)
                        .with_avoidance(g.avoidance);
                }
                Ok(p)
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            goals,
            on_read,
            space: space.clone(),
            on,
        })
    }

    /// Number of goals.
    pub fn len(&self) -> usize {
        self.goals.len()
    }

    /// Whether there are no goals (never: [`GoalSet::new`] refuses it).
    pub fn is_empty(&self) -> bool {
        self.goals.is_empty()
    }

    /// Goal `g`'s reward as given.
    pub fn goal(&self, g: usize) -> &Primitive {
        &self.goals[g]
    }

    /// The vector the rewards read for the observation `obs`, written into `out`: the learning
    /// state (bin centres) or `obs` itself.
    #[inline]
    pub fn read(&self, obs: &[f64], out: &mut [f64]) {
        match self.on {
            RewardOn::LearningState => {
                for ((o, &x), a) in out.iter_mut().zip(obs).zip(&self.space.attributes) {
                    *o = a.binning.quantise(x);
                }
            }
            RewardOn::StateVector => out.copy_from_slice(obs),
        }
    }

    /// The successes of every goal on the transition `prev → cur` (both as [`GoalSet::read`]
    /// gives them): bit `g` set when goal `g`'s reward is σ; and the bits of `within`
    /// ([`Outcome::within`](crate::learn::reward::Outcome)).
    ///
    /// Out of line on purpose: one call per step, inside which every goal's reward is inlined.
    /// Inlined into the caller's step loop, the loop grew past what the compiler inlines into,
    /// and the rewards' distance folds became calls: +800 M instructions (+14 %) in a quick
    /// `goalrl allgoal` run, measured with callgrind when the planner moved to `learn::model`.
    #[inline(never)]
    pub fn judge(&self, prev: &[f64], cur: &[f64]) -> (u64, u64) {
        let (mut success, mut within) = (0u64, 0u64);
        for (g, p) in self.on_read.iter().enumerate() {
            let o = p.evaluate(prev, cur);
            success |= (o.success as u64) << g;
            within |= (o.within as u64) << g;
        }
        (success, within)
    }

    /// Goal `g`'s success and within on the transition `prev → cur` (as [`GoalSet::read`] gives
    /// them).
    #[inline]
    pub fn judge_one(&self, g: usize, prev: &[f64], cur: &[f64]) -> (bool, bool) {
        let o = self.on_read[g].evaluate(prev, cur);
        (o.success, o.within)
    }

    /// Whether every reward is a function of the two states' indices alone (rewards on the
    /// learning state, [`RewardOn::LearningState`]): then a transition's successes can be
    /// recalled from the model ([`AllGoal::recall`]) instead of judged again.
    pub fn is_pure(&self) -> bool {
        self.on == RewardOn::LearningState
    }

    /// Goal `g`'s type.
    pub fn goal_type(&self, g: usize) -> GoalType {
        self.goals[g].ty
    }
}

/// Dyna-Q for many goals at once (see the module docs).
#[derive(Debug, Clone)]
pub struct AllGoal {
    params: AllGoalParams,
    num_actions: usize,
    num_goals: usize,
    /// Per goal, Q-values `[id * A + a]`.
    q: Vec<Vec<f32>>,
    /// Per goal, the reach tables `[id * A + a]` (empty when not kept).
    reach: Vec<Vec<f32>>,
    /// σ_g and φ_g as `f32`.
    sigma: Vec<f32>,
    phi: Vec<f32>,
    /// `Model(S, A) ← (the goals' success bits, S')`, shared with [`DynaQ`](crate::learn::dynaq::DynaQ)'s
    /// planner (`learn::model`).
    model: Model<u64>,
    /// Sample buffer for planning every goal on the same samples.
    samples: Vec<u32>,
    rotate: usize,
    reach_rotate: usize,
    updates: u64,
}

impl AllGoal {
    /// A fresh learner for the goals of `goals` (their σ and φ), `num_states` states and
    /// `num_actions` actions (at most 64).
    pub fn new(params: AllGoalParams, goals: &GoalSet, num_states: u64, num_actions: usize) -> Result<Self> {
        params.dynaq.validate("learner")?;
        if params.dynaq.planning != Planning::Book {
            return Err(Error::invalid(
                "learner",
                "learner.planning",
                "is uniform-pairs",
                "the all-goal learner samples planning as the book does; remove the field",
            ));
        }
        if let Some(g) = params.reach {
            if !(g.is_finite() && (0.0..1.0).contains(&g)) {
                return Err(Error::invalid(
                    "learner",
                    "reach",
                    format!("is {g}"),
                    "use a discount in [0, 1), e.g. 0.9",
                ));
            }
        }
        if num_actions == 0 || num_actions > 64 {
            return Err(Error::invalid(
                "learner",
                "num_actions",
                format!("is {num_actions}"),
                "use between 1 and 64 actions",
            ));
        }
        let g = goals.len();
        let states = num_states.min(1 << 12) as usize;
        let reserve = states * num_actions;
        Ok(Self {
            params,
            num_actions,
            num_goals: g,
            q: (0..g).map(|_| Vec::with_capacity(reserve)).collect(),
            reach: (0..if params.reach.is_some() { g } else { 0 })
                .map(|_| Vec::with_capacity(reserve))
                .collect(),
            sigma: goals.goals.iter().map(|p| p.params.sigma as f32).collect(),
            phi: goals.goals.iter().map(|p| p.params.phi as f32).collect(),
            model: Model::new(Planning::Book, num_states, num_actions, states),
            samples: Vec::with_capacity(params.dynaq.planning_steps as usize),
            rotate: 0,
            reach_rotate: 0,
            updates: 0,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &AllGoalParams {
        &self.params
    }

    /// Number of goals.
    pub fn num_goals(&self) -> usize {
        self.num_goals
    }

    /// Number of actions.
    pub fn num_actions(&self) -> usize {
        self.num_actions
    }

    /// Forgets everything, keeping the memory.
    pub fn reset(&mut self) {
        self.q.iter_mut().for_each(Vec::clear);
        self.reach.iter_mut().for_each(Vec::clear);
        self.model.clear();
        self.rotate = 0;
        self.reach_rotate = 0;
        self.updates = 0;
    }

    /// The compact id of state `s`, interning it (and its rows in every goal's tables) on first
    /// sight.
    #[inline(always)]
    fn id(&mut self, s: u64) -> u32 {
        self.model.id(s, || {
            let (init, na) = (self.params.dynaq.q_init as f32, self.num_actions);
            for q in self.q.iter_mut() {
                q.extend(std::iter::repeat_n(init, na));
            }
            for r in self.reach.iter_mut() {
                r.extend(std::iter::repeat_n(0.0, na));
            }
        })
    }

    /// Goal `g`'s Q-values in state `s`, or `None` for a state never seen.
    pub fn q_row(&self, g: usize, s: u64) -> Option<&[f32]> {
        let a = self.num_actions;
        self.model
            .lookup(s)
            .map(|id| &self.q[g][id as usize * a..id as usize * a + a])
    }

    /// `Q_g(s, a)`, or the initial value for a state never seen.
    pub fn q(&self, g: usize, s: u64, a: usize) -> f64 {
        self.q_row(g, s).map_or(self.params.dynaq.q_init, |r| r[a] as f64)
    }

    /// Goal `g`'s discounted chance of a success from `s`, the best over the actions taken in
    /// `s` so far (the reach tables, see the module docs); 0 for a state where no action was
    /// taken, `None` when the reach tables are not kept.
    pub fn reach(&self, g: usize, s: u64) -> Option<f64> {
        let table = self.reach.get(g)?;
        let Some(id) = self.model.lookup(s) else {
            return Some(0.0);
        };
        let mask = self.model.mask(id);
        let a = self.num_actions;
        let row = &table[id as usize * a..id as usize * a + a];
        Some(
            (0..a)
                .filter(|&i| mask >> i & 1 == 1)
                .map(|i| row[i] as f64)
                .fold(0.0, f64::max),
        )
    }

    /// ε-greedy action for goal `g` in state `s`, ties broken at random: the same draws as
    /// [`DynaQ::act`](crate::learn::dynaq::DynaQ::act).
    #[inline]
    pub fn act(&mut self, g: usize, s: u64, epsilon: f64, rng: &mut Rng) -> usize {
        let id = self.id(s) as usize;
        if epsilon > 0.0 && rng.random::<f64>() < epsilon {
            rng.random_range(0..self.num_actions)
        } else {
            let a = self.num_actions;
            greedy(&self.q[g][id * a..id * a + a], rng)
        }
    }

    /// Goal `g`'s greedy action in `s` without learning anything (a state never seen: every
    /// action ties, so one at random).
    pub fn greedy(&self, g: usize, s: u64, rng: &mut Rng) -> usize {
        match self.q_row(g, s) {
            Some(row) => greedy(row, rng),
            None => rng.random_range(0..self.num_actions),
        }
    }

    /// Learns from the real step `s --a--> s2` whose goal successes are `success` (bit `g` for
    /// goal `g`, from [`GoalSet::judge`]), while pursuing goal `pursued`: a direct update of every
    /// goal, the model update, then planning as [`PlanFor`] says.
    #[inline]
    pub fn learn(&mut self, s: u64, a: usize, success: u64, s2: u64, pursued: usize, rng: &mut Rng) {
        match self.num_actions {
            5 => self.learn_n::<5>(s, a, success, s2, pursued, rng),
            3 => self.learn_n::<3>(s, a, success, s2, pursued, rng),
            _ => self.learn_n::<0>(s, a, success, s2, pursued, rng),
        }
    }

    /// Goal `g`'s reward for an entry whose success bits are `success`: σ_g or φ_g.
    #[inline(always)]
    fn reward(sigma: f32, phi: f32, success: u64, g: usize) -> f32 {
        if success >> g & 1 == 1 {
            sigma
        } else {
            phi
        }
    }

    /// The reach tables' target (see the module docs): 1 on a success of goal `g`, else
    /// `γ_r max_a' P(S', a')`.
    #[inline(always)]
    fn reach_target(e: Entry<u64>, g: usize, table: &[f32], na: usize, gr: f32) -> f32 {
        if e.payload >> g & 1 == 1 {
            1.0
        } else {
            gr * max_row(&table[e.next as usize * na..e.next as usize * na + na])
        }
    }

    #[inline(always)]
    fn learn_n<const NA: usize>(&mut self, s: u64, a: usize, success: u64, s2: u64, pursued: usize, rng: &mut Rng) {
        let na = if NA > 0 { NA } else { self.num_actions };
        let i = self.id(s);
        let j = self.id(s2);
        let k = i as usize * na + a;
        let (alpha, gamma) = (self.params.dynaq.alpha as f32, self.params.dynaq.gamma as f32);
        let e = Entry {
            payload: success,
            next: j,
        };

        // (1) Direct RL for every goal, each with its own reward: S&B Eq. 6.8.
        for (g, q) in self.q.iter_mut().enumerate() {
            let r = Self::reward(self.sigma[g], self.phi[g], success, g);
            let target = r + bootstrap(j, q, na, gamma);
            backup(&mut q[k], alpha, target);
        }
        self.updates += self.num_goals as u64;
        if let Some(gr) = self.params.reach {
            for (g, p) in self.reach.iter_mut().enumerate() {
                let target = Self::reach_target(e, g, p, na, gr as f32);
                backup(&mut p[k], alpha, target);
            }
            self.updates += self.num_goals as u64;
        }

        // (2) Model learning: Model(S, A) ← (the goals' successes, S'), last seen.
        self.model.record(i, a, e);

        // (3) Planning, by the planner DynaQ uses (`learn::model`).
        let n = self.params.dynaq.planning_steps as usize;
        match self.params.plan_for {
            PlanFor::Pursued => self.plan::<NA>(pursued, n, rng),
            PlanFor::Rotating { extra } => {
                self.plan::<NA>(pursued, n, rng);
                if self.num_goals > 1 {
                    self.rotate = (self.rotate + 1) % self.num_goals;
                    if self.rotate == pursued {
                        self.rotate = (self.rotate + 1) % self.num_goals;
                    }
                    self.plan::<NA>(self.rotate, extra as usize, rng);
                }
            }
            PlanFor::All => self.plan_all::<NA>(n, rng),
        }
        if self.params.reach.is_some() {
            self.reach_rotate = (self.reach_rotate + 1) % self.num_goals;
            self.plan_reach::<NA>(self.reach_rotate, n, rng);
        }
    }

    /// `n` planning updates of goal `g`'s reach table, sampled as [`AllGoal::plan`] samples.
    fn plan_reach<const NA: usize>(&mut self, g: usize, n: usize, rng: &mut Rng) {
        let alpha = self.params.dynaq.alpha as f32;
        let gr = self.params.reach.unwrap_or(0.0) as f32;
        let na = if NA > 0 { NA } else { self.num_actions };
        let target = |e: Entry<u64>, p: &[f32]| Self::reach_target(e, g, p, na, gr);
        self.model.plan::<NA>(&mut self.reach[g], n, alpha, target, rng);
        self.updates += n as u64;
    }

    /// `n` planning updates of goal `g`: the same draws and updates as
    /// [`DynaQ`](crate::learn::dynaq::DynaQ)'s planner, with goal `g`'s reward read from the
    /// entry's success bits.
    #[inline(always)]
    fn plan<const NA: usize>(&mut self, g: usize, n: usize, rng: &mut Rng) {
        let (alpha, gamma) = (self.params.dynaq.alpha as f32, self.params.dynaq.gamma as f32);
        let na = if NA > 0 { NA } else { self.num_actions };
        let (sigma, phi) = (self.sigma[g], self.phi[g]);
        let target =
            |e: Entry<u64>, q: &[f32]| Self::reward(sigma, phi, e.payload, g) + bootstrap(e.next, q, na, gamma);
        self.model.plan::<NA>(&mut self.q[g], n, alpha, target, rng);
        self.updates += n as u64;
    }

    /// `n` samples replayed into every goal's table.
    fn plan_all<const NA: usize>(&mut self, n: usize, rng: &mut Rng) {
        let (alpha, gamma) = (self.params.dynaq.alpha as f32, self.params.dynaq.gamma as f32);
        let na = if NA > 0 { NA } else { self.num_actions };
        self.model.sample_into::<NA>(&mut self.samples, n, rng);
        for (g, q) in self.q.iter_mut().enumerate() {
            let (sigma, phi) = (self.sigma[g], self.phi[g]);
            let target =
                |e: Entry<u64>, q: &[f32]| Self::reward(sigma, phi, e.payload, g) + bootstrap(e.next, q, na, gamma);
            replay(q, self.model.entries(), &self.samples, alpha, &target);
        }
        self.updates += (n * self.num_goals) as u64;
    }

    /// The goals' successes stored with the model's entry for `s --a-->`, when that entry leads
    /// to `s2`: on the learning state ([`GoalSet::is_pure`]) the successes of `s → s2`, without
    /// judging the 34 rewards again (the real step's cost is then mostly the updates).
    #[inline]
    pub fn recall(&self, s: u64, a: usize, s2: u64) -> Option<u64> {
        let (i, j) = (self.model.lookup(s)?, self.model.lookup(s2)?);
        let e = self.model.entry(i as usize * self.num_actions + a);
        (e.next == j).then_some(e.payload)
    }

    /// Number of distinct states seen.
    pub fn states_seen(&self) -> usize {
        self.model.states_seen()
    }

    /// Number of value updates so far (direct, reach and planning).
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// Bytes of the tables and the model in use: the states seen so far (their Q-, reach and model
    /// rows), and the dense index of every state.
    pub fn used_bytes(&self) -> usize {
        self.model.bytes(false)
            + self.q.iter().map(|q| q.len() * 4).sum::<usize>()
            + self.reach.iter().map(|q| q.len() * 4).sum::<usize>()
    }

    /// Bytes held by the tables and the model (capacity, not counting the struct itself).
    pub fn memory_bytes(&self) -> usize {
        self.model.bytes(true)
            + self.q.iter().map(|q| q.capacity() * 4).sum::<usize>()
            + self.reach.iter().map(|q| q.capacity() * 4).sum::<usize>()
    }
}
