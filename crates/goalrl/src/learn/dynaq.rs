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

use rand::RngExt;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

use crate::error::{Error, Result};
use crate::rng::{below, lemire, Rng};

/// Largest state count mapped through a dense index table (else a hash map).
pub const DENSE_LIMIT: u64 = 1 << 24;

/// Marks a model entry whose next state is terminal.
const TERMINAL: u32 = u32::MAX;
/// Marks a model entry never filled.
const UNSEEN: u32 = u32::MAX - 1;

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

/// How planning picks the `(S, A)` to replay.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Planning {
    /// A previously observed state uniformly, then an action previously taken in it (the book).
    #[default]
    Book,
    /// Uniformly over previously observed `(S, A)` pairs.
    UniformPairs,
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

/// The model's entry for one `(state, action)`: last reward and next state.
#[derive(Debug, Clone, Copy)]
struct Entry {
    reward: f32,
    next: u32,
}

/// A state in which at least one action was taken, with the mask of those actions.
///
/// `base` (`id · A`, the state's first entry) and `count` (the mask's population) are kept
/// beside the mask, so that a planning sample reads one 16-byte record and no lookup table or
/// multiply stands between drawing the state and loading its entry.
#[derive(Debug, Clone, Copy)]
struct Observed {
    mask: u64,
    base: u32,
    count: u32,
}

/// Compact ids of the states seen, numbered in order of first sight (shared by [`DynaQ`] and
/// the all-goal learner). Spaces of at most [`DENSE_LIMIT`] states get a dense table, so that
/// the hot path — a seen state — is one load; larger spaces a hash map. In the dense table
/// `u32::MAX` marks a state not seen yet: a packed `Option<u32>` (4 bytes a state instead of 8),
/// never visible outside this type.
#[derive(Debug, Clone)]
pub(crate) enum StateIds {
    Dense(Vec<u32>),
    Sparse(HashMap<u64, u32>),
}

impl StateIds {
    /// An empty map for a space of `num_states` states.
    pub(crate) fn new(num_states: u64) -> Self {
        if num_states <= DENSE_LIMIT {
            StateIds::Dense(vec![u32::MAX; num_states as usize])
        } else {
            StateIds::Sparse(HashMap::new())
        }
    }

    /// Forgets every state.
    pub(crate) fn clear(&mut self) {
        match self {
            StateIds::Dense(v) => v.fill(u32::MAX),
            StateIds::Sparse(m) => m.clear(),
        }
    }

    /// The id of `s` when the table is dense and `s` was seen: the hot path.
    #[inline(always)]
    pub(crate) fn dense_hit(&self, s: u64) -> Option<u32> {
        match self {
            StateIds::Dense(v) => Some(v[s as usize]).filter(|&id| id != u32::MAX),
            StateIds::Sparse(_) => None,
        }
    }

    /// The id of `s`, if seen.
    pub(crate) fn get(&self, s: u64) -> Option<u32> {
        let id = match self {
            StateIds::Dense(v) => *v.get(s as usize)?,
            StateIds::Sparse(m) => *m.get(&s)?,
        };
        (id != u32::MAX).then_some(id)
    }

    /// The id of `s`, giving it `fresh` when unseen; whether it was new.
    pub(crate) fn get_or_insert(&mut self, s: u64, fresh: u32) -> (u32, bool) {
        let slot = match self {
            StateIds::Dense(v) => &mut v[s as usize],
            StateIds::Sparse(m) => m.entry(s).or_insert(u32::MAX),
        };
        if *slot != u32::MAX {
            return (*slot, false);
        }
        *slot = fresh;
        (fresh, true)
    }

    /// Bytes in use (`len`) or reserved (`capacity`).
    pub(crate) fn bytes(&self, capacity: bool) -> usize {
        match self {
            StateIds::Dense(v) => (if capacity { v.capacity() } else { v.len() }) * 4,
            StateIds::Sparse(m) => (if capacity { m.capacity() } else { m.len() }) * 16,
        }
    }
}

/// `max` of a row of Q-values (see [`DynaQ::max_q`]).
#[inline(always)]
pub(crate) fn max_row(row: &[f32]) -> f32 {
    #[inline(always)]
    fn mx(x: f32, y: f32) -> f32 {
        if y > x {
            y
        } else {
            x
        }
    }
    match row {
        [q0, q1, q2, q3, q4] => mx(mx(mx(*q0, *q1), mx(*q2, *q3)), *q4),
        [q0, q1, q2] => mx(mx(*q0, *q1), *q2),
        _ => row[1..].iter().fold(row[0], |m, &v| mx(m, v)),
    }
}

/// The greedy action of a row holding NaN, where [`max_row`]'s comparisons find no maximum in
/// the row: the first largest of the numbers, or action 0 when none is a number. Validation
/// keeps Q-values finite (`goalrl_repro::validate::limits`, [`crate::input::MAX_REWARD`]), so this is never reached by a valid
/// experiment; it keeps any other input from a panic. Out of line, so the hot path is unchanged.
#[cold]
#[inline(never)]
pub(crate) fn greedy_nan(row: &[f32]) -> usize {
    let mut best: Option<(usize, f32)> = None;
    for (i, &q) in row.iter().enumerate() {
        if !q.is_nan() && best.is_none_or(|(_, b)| q > b) {
            best = Some((i, q));
        }
    }
    best.map_or(0, |(i, _)| i)
}

/// The `k`-th set bit of `mask`.
pub(crate) fn nth_set_bit(mask: u64, k: u32) -> usize {
    let mut seen = 0;
    for a in 0..64 {
        if mask >> a & 1 == 1 {
            if seen == k {
                return a;
            }
            seen += 1;
        }
    }
    unreachable!("k < popcount")
}

/// For an 8-bit mask: the positions of its set bits `[0..count]`, and its count at `[8]`.
/// Replaces a bit loop in the planning sample (measured in `docs/PERFORMANCE.md`).
pub(crate) const NTH_BIT: [[u8; 9]; 256] = {
    let mut t = [[0u8; 9]; 256];
    let mut m = 0;
    while m < 256 {
        let mut c = 0;
        let mut b = 0;
        while b < 8 {
            if m >> b & 1 == 1 {
                t[m][c] = b as u8;
                c += 1;
            }
            b += 1;
        }
        t[m][8] = c as u8;
        m += 1;
    }
    t
};

/// A Dyna-Q agent over `num_states` discrete states and `num_actions` actions (at most 64).
#[derive(Debug, Clone)]
pub struct DynaQ {
    params: DynaQParams,
    num_actions: usize,
    map: StateIds,
    /// Q-values, `[id * A + a]`: kept apart from the model so that the table the `max` reads
    /// stays small (20 bytes a state for 5 actions; a trial's few thousand states fit in L1).
    q: Vec<f32>,
    /// Model, `[id * A + a]`; the next state is TERMINAL or UNSEEN when so.
    entries: Vec<Entry>,
    /// Per state id: its position in `observed`, or `u32::MAX`.
    slot: Vec<u32>,
    /// States with at least one action taken, in order of first visit, with their action masks.
    observed: Vec<Observed>,
    /// Observed `(id * A + a)` pairs, for [`Planning::UniformPairs`].
    pairs: Vec<u32>,
    updates: u64,
}

impl DynaQ {
    /// A fresh agent for `num_states` states and `num_actions` actions (at most 32).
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
        let map = StateIds::new(num_states);
        let reserve = num_states.min(1 << 16) as usize;
        Ok(Self {
            params,
            num_actions,
            map,
            q: Vec::with_capacity(reserve * num_actions),
            entries: Vec::with_capacity(reserve * num_actions),
            slot: Vec::with_capacity(reserve),
            observed: Vec::with_capacity(reserve),
            pairs: Vec::with_capacity(reserve * num_actions),
            updates: 0,
        })
    }

    /// The agent's parameters.
    pub fn params(&self) -> &DynaQParams {
        &self.params
    }

    /// Forgets everything (a fresh Q-table and model), keeping the memory.
    pub fn reset(&mut self) {
        self.map.clear();
        self.q.clear();
        self.entries.clear();
        self.slot.clear();
        self.observed.clear();
        self.pairs.clear();
        self.updates = 0;
    }

    /// The compact id of state `s`, interning it on first sight. The hot path (a seen state in
    /// a dense table) is one load; interning, and every lookup of a sparse table, is kept out of
    /// line.
    #[inline(always)]
    fn id(&mut self, s: u64) -> u32 {
        match self.map.dense_hit(s) {
            Some(id) => id,
            None => self.intern(s),
        }
    }

    #[cold]
    #[inline(never)]
    fn intern(&mut self, s: u64) -> u32 {
        let (fresh, new) = self.map.get_or_insert(s, self.slot.len() as u32);
        if !new {
            return fresh;
        }
        let e = Entry {
            reward: 0.0,
            next: UNSEEN,
        };
        self.entries.extend(std::iter::repeat_n(e, self.num_actions));
        self.q
            .extend(std::iter::repeat_n(self.params.q_init as f32, self.num_actions));
        self.slot.push(u32::MAX);
        fresh
    }

    fn lookup(&self, s: u64) -> Option<u32> {
        self.map.get(s)
    }

    /// `max_a Q(id, a)`.
    ///
    /// Q-values are never NaN (parameters and rewards are checked finite and within what `f32`
    /// holds), so a plain `>` comparison does (a row holding NaN anyway is handled by
    /// [`greedy_nan`]); for the paper's 5- and 3-action sets a fixed-size tree of comparisons
    /// replaces the serial fold. Measured with `cargo bench -p goalrl --bench learn`: the
    /// NaN-aware `f32::max` fold took ~45% of a trial's time; this brings the whole trial from
    /// 1.17 M to the figure in `docs/PERFORMANCE.md`.
    #[inline]
    fn max_q(&self, id: u32) -> f32 {
        let a = self.num_actions;
        max_row(&self.q[id as usize * a..id as usize * a + a])
    }

    /// The greedy action in `s`, ties broken at random.
    #[inline]
    fn greedy(&self, id: u32, rng: &mut Rng) -> usize {
        let a = self.num_actions;
        let row = &self.q[id as usize * a..id as usize * a + a];
        let best = self.max_q(id);
        let ties = row.iter().filter(|&&q| q == best).count();
        if ties == 0 {
            return greedy_nan(row);
        }
        let mut k = if ties > 1 { rng.random_range(0..ties) } else { 0 };
        for (i, &q) in row.iter().enumerate() {
            if q == best {
                if k == 0 {
                    return i;
                }
                k -= 1;
            }
        }
        unreachable!("ties > 0: the maximum is in the row")
    }

    /// ε-greedy action in state `s`.
    #[inline]
    pub fn act(&mut self, s: u64, epsilon: f64, rng: &mut Rng) -> usize {
        let id = self.id(s);
        if epsilon > 0.0 && rng.random::<f64>() < epsilon {
            rng.random_range(0..self.num_actions)
        } else {
            self.greedy(id, rng)
        }
    }

    /// The greedy action in `s` (ties at random), without exploring.
    pub fn best_action(&mut self, s: u64, rng: &mut Rng) -> usize {
        let id = self.id(s);
        self.greedy(id, rng)
    }

    /// `Q(s, a)`, or the initial value for a state never seen.
    pub fn q(&self, s: u64, a: usize) -> f64 {
        self.lookup(s).map_or(self.params.q_init, |id| {
            self.q[id as usize * self.num_actions + a] as f64
        })
    }

    /// One Q-learning update of entry `k = id * A + a` toward `r + γ max Q(next)`.
    #[inline]
    fn update(&mut self, k: usize, r: f32, next: u32) {
        let boot = if next == TERMINAL {
            0.0
        } else {
            self.params.gamma as f32 * self.max_q(next)
        };
        let q = &mut self.q[k];
        *q += self.params.alpha as f32 * (r + boot - *q);
        self.updates += 1;
    }

    /// Learns from the real step `(s, a, r, s2)`: a Q-learning update, the model update, then
    /// `n` planning updates.
    #[inline]
    pub fn learn(&mut self, s: u64, a: usize, r: f64, s2: u64, terminal: bool, rng: &mut Rng) {
        let i = self.id(s);
        let j = if terminal { TERMINAL } else { self.id(s2) };
        let k = i as usize * self.num_actions + a;
        let r = r as f32;

        // (1) Direct RL: S&B Eq. 6.8.
        self.update(k, r, j);

        // (2) Model learning: Model(S, A) ← (R, S'), last seen.
        self.entries[k].next = j;
        self.entries[k].reward = r;
        let slot = self.slot[i as usize];
        if slot == u32::MAX {
            self.slot[i as usize] = self.observed.len() as u32;
            self.observed.push(Observed {
                mask: 1 << a,
                base: i * self.num_actions as u32,
                count: 1,
            });
            self.pairs.push(k as u32);
        } else {
            let o = &mut self.observed[slot as usize];
            if o.mask & (1 << a) == 0 {
                o.mask |= 1 << a;
                o.count += 1;
                self.pairs.push(k as u32);
            }
        }

        // (3) Planning: n simulated updates from the model. The samples are drawn first, in
        // chunks, then replayed: the model's (R, S') and the observed states do not change
        // during planning and the updates draw no random numbers, so this is the same sequence
        // of updates as drawing one and updating one — but the loads of independent samples can
        // overlap in the processor instead of waiting for each other (measured: ~1.6× faster).
        // `tests/integration/planner_oracle.rs` checks the claim against a planner that draws one sample and
        // updates one, Q-table bit for bit.
        let n = self.params.planning_steps as usize;
        // The paper's action sets get loops compiled for their size (row strides and `max`
        // become constants; measured in docs/PERFORMANCE.md); any other size runs the same code
        // with a run-time stride.
        match self.num_actions {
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
        let mut buf = [0u32; 32];
        let mut done = 0;
        // A local copy of the generator's state stays in registers; through `&mut` it would be
        // stored to memory after every draw.
        let mut local = rng.clone();
        while done < n {
            let m = (n - done).min(buf.len());
            for b in &mut buf[..m] {
                *b = self.sample_n::<NA>(&mut local) as u32;
            }
            // Locals instead of `self.` fields: the compiler cannot otherwise keep α, γ and the
            // slices in registers across the stores into `q`.
            let (q, entries) = (&mut self.q[..], &self.entries[..]);
            for &k in &buf[..m] {
                let Entry { reward: r, next } = entries[k as usize];
                let boot = if next == TERMINAL {
                    0.0
                } else {
                    gamma * max_row(&q[next as usize * na..next as usize * na + na])
                };
                let v = &mut q[k as usize];
                *v += alpha * (r + boot - *v);
            }
            done += m;
        }
        *rng = local;
        self.updates += n as u64;
    }

    /// A previously observed `(S, A)` entry, as [`Planning`] says.
    #[inline(always)]
    fn sample_n<const NA: usize>(&self, rng: &mut Rng) -> usize {
        let na = if NA > 0 { NA } else { self.num_actions };
        match self.params.planning {
            Planning::Book => {
                // One 64-bit draw serves both picks (the state from the high half, the action
                // from the low half), each by Lemire's multiply-shift with its rejection test;
                // the rare rejected half falls back to a fresh draw.
                let x = rand::Rng::next_u64(rng);
                let len = self.observed.len() as u32;
                let si = lemire((x >> 32) as u32, len).unwrap_or_else(|| below(rng, len));
                let Observed { mask, base, count } = self.observed[si as usize];
                let chosen = if na <= 8 {
                    let pick = if count > 1 {
                        lemire(x as u32, count).unwrap_or_else(|| below(rng, count))
                    } else {
                        0
                    };
                    NTH_BIT[mask as u8 as usize][pick as usize] as usize
                } else {
                    let pick = if count > 1 { below(rng, count) } else { 0 };
                    nth_set_bit(mask, pick)
                };
                base as usize + chosen
            }
            Planning::UniformPairs => self.pairs[below(rng, self.pairs.len() as u32) as usize] as usize,
        }
    }

    /// Number of distinct states seen so far.
    pub fn states_seen(&self) -> usize {
        self.slot.len()
    }

    /// Number of Q-value updates so far (real and planning).
    pub fn updates(&self) -> u64 {
        self.updates
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_row_holding_nan_still_gives_an_action() {
        // Before: `greedy` found no action equal to the NaN maximum and panicked.
        assert_eq!(greedy_nan(&[f32::NAN, 1.0, 3.0, f32::NAN, 2.0]), 2);
        assert_eq!(greedy_nan(&[f32::NAN; 5]), 0);
        let mut agent = DynaQ::new(DynaQParams::default(), 10, 5).unwrap();
        let mut rng = crate::rng::rng(1);
        let id = agent.id(3);
        agent.q[id as usize * 5..id as usize * 5 + 5].copy_from_slice(&[f32::NAN, 0.5, f32::NAN, 0.1, 0.0]);
        assert_eq!(agent.best_action(3, &mut rng), 1);
        agent.q[id as usize * 5..id as usize * 5 + 5].fill(f32::NAN);
        assert!(agent.best_action(3, &mut rng) < 5);
    }

    #[test]
    fn epsilon_schedules() {
        let l = Epsilon::Linear {
            start: 0.15,
            end: 0.0,
            steps: None,
        };
        assert_eq!(l.at(0, 100), 0.15);
        assert!((l.at(50, 100) - 0.075).abs() < 1e-12);
        assert_eq!(l.at(100, 100), 0.0);
        let l = Epsilon::Linear {
            start: 1.0,
            end: 0.5,
            steps: Some(10),
        };
        assert_eq!(l.at(20, 100), 0.5);
        assert_eq!(Epsilon::Constant { value: 0.1 }.at(7, 9), 0.1);
    }

    #[test]
    fn one_update_follows_equation_6_8() {
        let p = DynaQParams {
            planning_steps: 0,
            alpha: 0.5,
            gamma: 0.9,
            ..Default::default()
        };
        let mut a = DynaQ::new(p, 4, 2).unwrap();
        let mut rng = crate::rng::rng(1);
        a.learn(0, 1, 1.0, 1, false, &mut rng);
        assert!((a.q(0, 1) - 0.5).abs() < 1e-7); // 0 + 0.5 (1 + 0.9·0 − 0)
        a.learn(1, 0, 2.0, 0, false, &mut rng);
        // 0 + 0.5 (2 + 0.9·0.5 − 0) = 1.225
        assert!((a.q(1, 0) - 1.225).abs() < 1e-6);
        a.learn(0, 0, -1.0, 3, true, &mut rng);
        assert!((a.q(0, 0) + 0.5).abs() < 1e-7, "terminal: no bootstrap");
        assert_eq!(a.updates(), 3);
    }

    #[test]
    fn planning_replays_the_model() {
        // A two-state loop with reward 1: with planning, values grow without new real steps.
        let p = DynaQParams {
            planning_steps: 50,
            ..Default::default()
        };
        let mut a = DynaQ::new(p, 2, 1).unwrap();
        let mut rng = crate::rng::rng(2);
        a.learn(0, 0, 1.0, 1, false, &mut rng);
        a.learn(1, 0, 1.0, 0, false, &mut rng);
        assert!(a.q(0, 0) > 1.0 && a.q(1, 0) > 1.0);
        assert_eq!(a.updates(), 2 + 100);
    }

    #[test]
    fn ties_break_at_random_and_uniformly() {
        let mut a = DynaQ::new(DynaQParams::default(), 1, 4).unwrap();
        let mut rng = crate::rng::rng(3);
        let mut counts = [0; 4];
        for _ in 0..4000 {
            counts[a.best_action(0, &mut rng)] += 1;
        }
        assert!(counts.iter().all(|&c| (800..1200).contains(&c)), "{counts:?}");
    }

    #[test]
    fn a_huge_space_uses_the_sparse_map() {
        let mut a = DynaQ::new(DynaQParams::default(), u64::MAX, 3).unwrap();
        let mut rng = crate::rng::rng(4);
        a.learn(u64::MAX - 5, 2, 1.0, 1 << 40, false, &mut rng);
        assert!(a.q(u64::MAX - 5, 2) > 0.0);
        assert_eq!(a.states_seen(), 2);
        a.reset();
        assert_eq!(a.states_seen(), 0);
        assert_eq!(a.q(u64::MAX - 5, 2), 0.0);
    }

    #[test]
    fn bad_parameters_are_refused() {
        let e = DynaQ::new(
            DynaQParams {
                alpha: 0.0,
                ..Default::default()
            },
            4,
            2,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("learner.alpha"), "{e}");
        let e = DynaQ::new(
            DynaQParams {
                epsilon: Epsilon::Constant { value: 2.0 },
                ..Default::default()
            },
            4,
            2,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("learner.epsilon"), "{e}");
    }
}
