//! The Dyna model and its planner, written once for both learners: [`DynaQ`](super::dynaq::DynaQ)
//! (one reward per model entry) and the all-goal learner
//! ([`AllGoal`](super::allgoal::learner::AllGoal), one success bit per goal in each entry).
//!
//! **What is shared.** Everything of Dyna-Q that does not depend on what a reward is
//! (Sutton & Barto, 2nd ed., §8.2): interning states into compact ids ([`StateIds`]), the model
//! `Model(S, A) ← (payload, S')` (deterministic, last seen), the set of observed states with the
//! actions taken in them, the planning sample ([`Planning`]), the chunked planner
//! ([`Model::plan`]) and the Q-learning target and argmax (S&B Eq. 6.8, [`td_target`],
//! [`greedy`]). What a learner adds is its Q-tables and what an entry's payload means: DynaQ
//! stores the reward `R` itself (`Model<f32>`), the all-goal learner the bits of the goals met on
//! the transition (`Model<u64>`) and reads goal `g`'s reward as `σ_g` or `φ_g` from bit `g`.
//!
//! **Why a closure, not a trait.** The planner is generic over the *target* of an update: a
//! function of the sampled entry and the table being updated (`R + γ max Q(S')` for a Q-table, the
//! reach tables' own target for the all-goal learner). It is called inside the hottest loop of a
//! trial; a closure passed to an `#[inline(always)]` function compiles to the same loop as the
//! hand-written planners it replaced (the instruction counts of `goalrl bench learn`, measured
//! with callgrind before and after, are in `docs/PERFORMANCE.md`).
//!
//! **Why chunks.** The samples are drawn first, up to [`CHUNK`] at a time, then replayed. The
//! model and the observed states do not change during planning and the updates draw no random
//! numbers, so this is the same sequence of updates as drawing one sample and updating at once,
//! but the loads of independent samples can overlap in the processor instead of waiting for each
//! other (measured: ~1.6× faster). `tests/integration/planner_oracle.rs` checks the claim for both
//! learners against planners that draw one sample and update one, Q-tables bit for bit.
//!
//! **Storage.** Dense arrays per compact id: an entry is `[id * A + a]`, 8 bytes for DynaQ's
//! `(f32, u32)` and 16 for the all-goal learner's `(u64, u32)`; an observed state is one 16-byte
//! record (mask, first entry, action count) and, with at most 8 actions (every action set of the
//! paper), also one 8-byte word (first entry, the positions of the mask's set bits 3 bits each,
//! action count) that is all a planning sample reads: no lookup table, no bit loop and no
//! multiply between drawing the state and knowing its entry, and half the bytes, so that a
//! 25,000-step trial's ~3,800 observed states (~30 KB) stay in L1.
//!
//! **Why prefetches.** Planning is bound by the latency of its loads (a trial's entries and
//! Q-rows, ~150 KB and ~75 KB, live in L2), not by arithmetic. While a chunk is drawn, each
//! sample's entry and Q-value are prefetched, so that the replay finds them in L1; the prefetch
//! changes no value. Measured with `goalrl bench learn` (AMD EPYC, docs/PERFORMANCE.md): ~4 %
//! faster; a second prefetch of the next state's row a few samples ahead gained nothing and was
//! left out.
//!
//! **Why unchecked reads.** A planning update reads an observed state's word, its entry, the
//! next state's row and the value it updates; with bounds checks that is four compare-and-branch
//! pairs per update on the latency chain. Each index is in bounds by construction, so the planner
//! checks what that rests on once per call instead (`check_sampling`, the table's length) and
//! once per real step ([`Model::record`]: the action is below the action count and the next
//! state is terminal or interned), and reads without checks in the loop
//! ([`td_target_unchecked`], `replay_unchecked`). Measured with `goalrl bench learn` (AMD EPYC,
//! docs/PERFORMANCE.md): ~6 % more steps per second, almost all of it the next state's row.
//! `replay`, which the all-goal learner calls with samples it holds, checks its samples first.

use rand::RngExt;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

use crate::rng::{below, lemire, Rng};

/// Largest state count mapped through a dense index table (else a hash map).
pub const DENSE_LIMIT: u64 = 1 << 24;

/// Marks a model entry whose next state is terminal.
pub const TERMINAL: u32 = u32::MAX;
/// Marks a model entry never filled.
pub const UNSEEN: u32 = u32::MAX - 1;

/// Planning samples drawn before they are replayed (see the module docs).
pub const CHUNK: usize = 32;

/// The most actions whose positions fit an observed state's packed word (3 bits each in 24).
pub const PACKED_ACTIONS: usize = 8;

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

/// Compact ids of the states seen, numbered in order of first sight. Spaces of at most
/// [`DENSE_LIMIT`] states get a dense table, so that the hot path — a seen state — is one load;
/// larger spaces a hash map (never iterated, so decisions stay deterministic). In the dense table
/// `u32::MAX` marks a state not seen yet: a packed `Option<u32>` (4 bytes a state instead of 8),
/// never visible outside this type.
#[derive(Debug, Clone)]
pub enum StateIds {
    Dense(Vec<u32>),
    Sparse(HashMap<u64, u32>),
}

impl StateIds {
    /// An empty map for a space of `num_states` states.
    pub fn new(num_states: u64) -> Self {
        if num_states <= DENSE_LIMIT {
            StateIds::Dense(vec![u32::MAX; num_states as usize])
        } else {
            StateIds::Sparse(HashMap::new())
        }
    }

    /// Forgets every state.
    pub fn clear(&mut self) {
        match self {
            StateIds::Dense(v) => v.fill(u32::MAX),
            StateIds::Sparse(m) => m.clear(),
        }
    }

    /// The id of `s` when the table is dense and `s` was seen: the hot path.
    #[inline(always)]
    pub fn dense_hit(&self, s: u64) -> Option<u32> {
        match self {
            StateIds::Dense(v) => Some(v[s as usize]).filter(|&id| id != u32::MAX),
            StateIds::Sparse(_) => None,
        }
    }

    /// The id of `s`, if seen.
    pub fn get(&self, s: u64) -> Option<u32> {
        let id = match self {
            StateIds::Dense(v) => *v.get(s as usize)?,
            StateIds::Sparse(m) => *m.get(&s)?,
        };
        (id != u32::MAX).then_some(id)
    }

    /// The id of `s`, giving it `fresh` when unseen; whether it was new.
    pub fn get_or_insert(&mut self, s: u64, fresh: u32) -> (u32, bool) {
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
    pub fn bytes(&self, capacity: bool) -> usize {
        match self {
            StateIds::Dense(v) => (if capacity { v.capacity() } else { v.len() }) * 4,
            StateIds::Sparse(m) => (if capacity { m.capacity() } else { m.len() }) * 16,
        }
    }
}

/// `max` of a row of Q-values.
///
/// Q-values are never NaN (parameters and rewards are checked finite and within what `f32`
/// holds), so a plain `>` comparison does (a row holding NaN anyway is handled by
/// [`greedy_nan`]); for the paper's 5- and 3-action sets a fixed-size tree of comparisons
/// replaces the serial fold. Measured with `cargo bench -p goalrl-bench --bench learn`: the NaN-aware
/// `f32::max` fold took ~45% of a trial's time; this brings the whole trial from 1.17 M to the
/// figure in `docs/PERFORMANCE.md`.
#[inline(always)]
pub fn max_row(row: &[f32]) -> f32 {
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
/// keeps Q-values finite (`goalrl_repro::validate::limits`, [`crate::input::MAX_REWARD`]), so this
/// is never reached by a valid experiment; it keeps any other input from a panic. Out of line, so
/// the hot path is unchanged.
#[cold]
#[inline(never)]
pub fn greedy_nan(row: &[f32]) -> usize {
    let mut best: Option<(usize, f32)> = None;
    for (i, &q) in row.iter().enumerate() {
        if !q.is_nan() && best.is_none_or(|(_, b)| q > b) {
            best = Some((i, q));
        }
    }
    best.map_or(0, |(i, _)| i)
}

/// The greedy action of a row of Q-values, ties broken at random: `random_range(0..ties)` picks
/// among the actions equal to the maximum, in ascending order (no draw when there is one). The
/// protocol is part of the seeded results.
#[inline]
pub fn greedy(row: &[f32], rng: &mut Rng) -> usize {
    let best = max_row(row);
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

/// The Q-learning target `R + γ max_a Q(S', a)` of S&B Eq. 6.8, `R` alone when `next` is
/// [`TERMINAL`]; `table` holds rows of `na` values by compact id.
#[inline(always)]
pub fn td_target(r: f32, next: u32, table: &[f32], na: usize, gamma: f32) -> f32 {
    let boot = if next == TERMINAL {
        0.0
    } else {
        bootstrap(next, table, na, gamma)
    };
    r + boot
}

/// `γ max_a Q(S', a)` for a next state `next` that is not [`TERMINAL`] (the all-goal learner's
/// model has no terminal entries, so it skips the test of [`td_target`]).
#[inline(always)]
pub fn bootstrap(next: u32, table: &[f32], na: usize, gamma: f32) -> f32 {
    gamma * max_row(&table[next as usize * na..next as usize * na + na])
}

/// [`td_target`] without the bounds check of the next state's row, for the planner's hot loop
/// (the check was ~6 % of `goalrl bench learn`, docs/PERFORMANCE.md).
///
/// # Safety
///
/// `next` is [`TERMINAL`] or `(next + 1) · na ≤ table.len()`. A recorded model entry's `next` is
/// one of these for its learner's table ([`Model::record`] asserts that it is `TERMINAL` or an
/// interned state, and a learner keeps a row per interned state).
#[inline(always)]
pub unsafe fn td_target_unchecked(r: f32, next: u32, table: &[f32], na: usize, gamma: f32) -> f32 {
    if next == TERMINAL {
        return r;
    }
    let start = next as usize * na;
    debug_assert!(start + na <= table.len());
    // SAFETY: the caller's contract.
    r + gamma * max_row(unsafe { table.get_unchecked(start..start + na) })
}

/// One update of a value toward its target: `v ← v + α (target − v)` (S&B Eq. 6.8 with the
/// target of [`td_target`], or the reach tables' target).
#[inline(always)]
pub fn backup(v: &mut f32, alpha: f32, target: f32) {
    *v += alpha * (target - *v);
}

/// The `k`-th set bit of `mask`.
pub fn nth_set_bit(mask: u64, k: u32) -> usize {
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

/// The positions of the set bits of an 8-bit mask, 3 bits each from the lowest: the `k`-th set
/// bit is `(POSITIONS[mask] >> 3k) & 7`. Written into an observed state's packed record when its
/// mask changes, so that the planning sample finds the action without a table or a bit loop
/// (measured in `docs/PERFORMANCE.md`).
pub const POSITIONS: [u32; 256] = {
    let mut t = [0u32; 256];
    let mut m = 0;
    while m < 256 {
        let (mut c, mut b) = (0, 0);
        while b < 8 {
            if m >> b & 1 == 1 {
                t[m] |= (b as u32) << (3 * c);
                c += 1;
            }
            b += 1;
        }
        m += 1;
    }
    t
};

/// The model's entry for one `(state, action)`: the learner's payload (a reward, or the goals'
/// success bits) and the next state's id ([`TERMINAL`], or [`UNSEEN`] when never filled).
#[derive(Debug, Clone, Copy)]
pub struct Entry<P> {
    pub payload: P,
    pub next: u32,
}

/// A state in which at least one action was taken, with the mask of those actions.
///
/// `base` (`id · A`, the state's first entry) and `count` (the mask's population) are kept
/// beside the mask, so that a planning sample reads one 16-byte record.
#[derive(Debug, Clone, Copy)]
struct Observed {
    mask: u64,
    base: u32,
    count: u32,
}

/// The Dyna model over compact state ids (see the module docs); `P` is what an entry stores
/// besides the next state.
#[derive(Debug, Clone)]
pub struct Model<P> {
    planning: Planning,
    num_actions: usize,
    map: StateIds,
    /// `[id * A + a]`.
    entries: Vec<Entry<P>>,
    /// Per state id: its position in `observed`, or `u32::MAX`.
    slot: Vec<u32>,
    /// States with at least one action taken, in order of first visit, with their action masks.
    observed: Vec<Observed>,
    /// The same records in 8 bytes each when there are at most 8 actions (`base | positions << 32
    /// | count << 56`, [`POSITIONS`] of the mask; empty otherwise): what the planning sample reads.
    /// Half the bytes of `observed`, so that a trial's few thousand records stay in L1 (a
    /// 25,000-step trial: ~31 KB), and the action is a shift away.
    packed: Vec<u64>,
    /// Observed `(id * A + a)` pairs in order of first observation, for
    /// [`Planning::UniformPairs`] only (empty otherwise).
    pub pairs: Vec<u32>,
}

impl<P: Copy + Default> Model<P> {
    /// An empty model for `num_states` states and `num_actions` actions (at most 64), with room
    /// reserved for `reserve` states.
    pub fn new(planning: Planning, num_states: u64, num_actions: usize, reserve: usize) -> Self {
        let pairs = if planning == Planning::UniformPairs {
            reserve * num_actions
        } else {
            0
        };
        Self {
            planning,
            num_actions,
            map: StateIds::new(num_states),
            entries: Vec::with_capacity(reserve * num_actions),
            slot: Vec::with_capacity(reserve),
            observed: Vec::with_capacity(reserve),
            packed: Vec::with_capacity(if num_actions <= PACKED_ACTIONS { reserve } else { 0 }),
            pairs: Vec::with_capacity(pairs),
        }
    }

    /// Forgets every state and entry, keeping the memory.
    pub fn clear(&mut self) {
        self.map.clear();
        self.entries.clear();
        self.slot.clear();
        self.observed.clear();
        self.packed.clear();
        self.pairs.clear();
    }

    /// The compact id of state `s`, numbering it and giving it empty entries on first sight,
    /// when `add_rows` adds the learner's rows of values for it. The hot path (a seen state in a
    /// dense table) is one load; interning, and every lookup of a sparse table, is kept out of
    /// line.
    #[inline(always)]
    pub fn id(&mut self, s: u64, add_rows: impl FnOnce()) -> u32 {
        match self.map.dense_hit(s) {
            Some(id) => id,
            None => self.intern(s, add_rows),
        }
    }

    #[cold]
    #[inline(never)]
    fn intern(&mut self, s: u64, add_rows: impl FnOnce()) -> u32 {
        let (id, new) = self.map.get_or_insert(s, self.slot.len() as u32);
        if new {
            let e = Entry {
                payload: P::default(),
                next: UNSEEN,
            };
            self.entries.extend(std::iter::repeat_n(e, self.num_actions));
            self.slot.push(u32::MAX);
            add_rows();
        }
        id
    }

    /// The id of `s`, if seen.
    pub fn lookup(&self, s: u64) -> Option<u32> {
        self.map.get(s)
    }

    /// Model learning: `Model(S, A) ← entry` for state id `i` and action `a`, last seen; the
    /// first time `a` is taken in `i` it joins the observed states' actions.
    #[inline(always)]
    pub fn record(&mut self, i: u32, a: usize, entry: Entry<P>) {
        // What the planner's unchecked reads rely on ([`td_target_unchecked`], `Model::plan`).
        assert!(a < self.num_actions, "action {a} of {}", self.num_actions);
        assert!(
            entry.next == TERMINAL || (entry.next as usize) < self.slot.len(),
            "a model entry to a state never interned"
        );
        let k = i as usize * self.num_actions + a;
        self.entries[k] = entry;
        let slot = self.slot[i as usize];
        let o = if slot == u32::MAX {
            self.slot[i as usize] = self.observed.len() as u32;
            self.observed.push(Observed {
                mask: 0,
                base: i * self.num_actions as u32,
                count: 0,
            });
            if self.num_actions <= PACKED_ACTIONS {
                self.packed.push(0);
            }
            self.observed.len() - 1
        } else {
            slot as usize
        };
        let rec = &mut self.observed[o];
        if rec.mask & (1 << a) == 0 {
            rec.mask |= 1 << a;
            rec.count += 1;
            if self.num_actions <= PACKED_ACTIONS {
                let positions = POSITIONS[rec.mask as u8 as usize] as u64;
                self.packed[o] = rec.base as u64 | positions << 32 | (rec.count as u64) << 56;
            }
            self.new_pair(k);
        }
    }

    #[inline(always)]
    fn new_pair(&mut self, k: usize) {
        if self.planning == Planning::UniformPairs {
            self.pairs.push(k as u32);
        }
    }

    /// Entry `k = id * A + a`.
    #[inline(always)]
    pub fn entry(&self, k: usize) -> Entry<P> {
        self.entries[k]
    }

    /// Every entry, `[id * A + a]` (what [`replay`] reads).
    pub fn entries(&self) -> &[Entry<P>] {
        &self.entries
    }

    /// The actions taken so far in state id `id`, as a bit mask (0 when none).
    pub fn mask(&self, id: u32) -> u64 {
        match self.slot[id as usize] {
            u32::MAX => 0,
            slot => self.observed[slot as usize].mask,
        }
    }

    /// Number of distinct states seen.
    pub fn states_seen(&self) -> usize {
        self.slot.len()
    }

    /// Bytes of the model in use (`len`) or reserved (`capacity`), the state map included.
    pub fn bytes(&self, capacity: bool) -> usize {
        let n = |len: usize, cap: usize| if capacity { cap } else { len };
        self.map.bytes(capacity)
            + n(self.entries.len(), self.entries.capacity()) * std::mem::size_of::<Entry<P>>()
            + n(self.slot.len(), self.slot.capacity()) * 4
            + n(self.observed.len(), self.observed.capacity()) * std::mem::size_of::<Observed>()
            + n(self.packed.len(), self.packed.capacity()) * 8
            + n(self.pairs.len(), self.pairs.capacity()) * 4
    }

    /// `n` planning updates of `table` (rows of `A` values by compact id): each a previously
    /// observed entry `k` drawn as [`Planning`] says, then `table[k] ← table[k] + α (target −
    /// table[k])` with `target(entry k, table)`. Drawn and replayed in chunks (see the module
    /// docs). `NA` is the number of actions, or 0 for "read it at run time": the paper's action
    /// sets get loops compiled for their size.
    #[inline(always)]
    pub fn plan<const NA: usize>(
        &self,
        table: &mut [f32],
        n: usize,
        alpha: f32,
        target: impl Fn(Entry<P>, &[f32]) -> f32,
        rng: &mut Rng,
    ) {
        let mut buf = [0u32; CHUNK];
        let mut done = 0;
        self.check_sampling::<NA>(n);
        // Neither the model nor the table's length changes while planning: checked once.
        assert!(self.entries.len() <= table.len(), "a table shorter than the model");
        // A local copy of the generator's state stays in registers; through `&mut` it would be
        // stored to memory after every draw.
        let mut local = rng.clone();
        while done < n {
            let m = (n - done).min(CHUNK);
            for b in &mut buf[..m] {
                let k = self.sample::<NA>(&mut local);
                prefetch(self.entries.as_ptr().wrapping_add(k));
                prefetch(table.as_ptr().wrapping_add(k));
                *b = k as u32;
            }
            // SAFETY: every sample is an entry of the model (`sample`: an observed state's first
            // entry plus an action taken in it, below the action count that `record` asserts),
            // and the table is at least as long as the entries (asserted before the loop).
            unsafe { replay_unchecked(table, &self.entries, &buf[..m], alpha, &target) };
            done += m;
        }
        *rng = local;
    }

    /// `n` planning samples into `out` (cleared first), drawn as [`Model::plan`] draws them: for
    /// replaying the same samples into several tables ([`replay`]).
    #[inline(always)]
    pub fn sample_into<const NA: usize>(&self, out: &mut Vec<u32>, n: usize, rng: &mut Rng) {
        out.clear();
        self.check_sampling::<NA>(n);
        let mut local = rng.clone();
        for _ in 0..n {
            out.push(self.sample::<NA>(&mut local) as u32);
        }
        *rng = local;
    }

    /// What [`Model::sample`]'s unchecked read of `packed` relies on, checked once per call of
    /// the planner instead of once per sample: `NA` is the model's own action count (or 0), the
    /// packed words are there for every observed state, and there is a state to draw.
    #[inline(always)]
    fn check_sampling<const NA: usize>(&self, n: usize) {
        assert!(NA == 0 || NA == self.num_actions, "planning compiled for {NA} actions");
        assert!(self.num_actions > PACKED_ACTIONS || self.packed.len() == self.observed.len());
        assert!(
            n == 0 || self.planning == Planning::UniformPairs || !self.observed.is_empty(),
            "nothing observed to plan from"
        );
    }

    /// A previously observed `(S, A)` entry, as [`Planning`] says.
    #[inline(always)]
    fn sample<const NA: usize>(&self, rng: &mut Rng) -> usize {
        let na = if NA > 0 { NA } else { self.num_actions };
        match self.planning {
            Planning::Book => {
                // One 64-bit draw serves both picks (the state from the high half, the action
                // from the low half), each by Lemire's multiply-shift with its rejection test;
                // the rare rejected half falls back to a fresh draw.
                let x = rand::Rng::next_u64(rng);
                let len = self.observed.len() as u32;
                let si = lemire((x >> 32) as u32, len).unwrap_or_else(|| below(rng, len));
                if na <= PACKED_ACTIONS {
                    // SAFETY: si < observed.len() (Lemire's pick is below its bound), and `packed`
                    // holds a word per observed state whenever na ≤ PACKED_ACTIONS (`record`;
                    // `plan` and `sample_into` assert that NA is the model's own count).
                    let rec = unsafe { *self.packed.get_unchecked(si as usize) };
                    let (base, positions, count) = (rec as u32, (rec >> 32) as u32 & 0xff_ffff, (rec >> 56) as u32);
                    // No test of `count > 1`: `lemire(x, 1)` is always `Some(0)` (its rejection
                    // needs a remainder of 2³² mod 1 = 0), the pick the test gave, and the branch
                    // it saves was unpredictable (states with one action and with several mix).
                    let pick = lemire(x as u32, count).unwrap_or_else(|| below(rng, count));
                    base as usize + (positions >> (3 * pick) & 7) as usize
                } else {
                    let Observed { mask, base, count } = self.observed[si as usize];
                    let pick = if count > 1 { below(rng, count) } else { 0 };
                    base as usize + nth_set_bit(mask, pick)
                }
            }
            Planning::UniformPairs => self.pairs[below(rng, self.pairs.len() as u32) as usize] as usize,
        }
    }
}

/// Asks the processor to bring the cache line at `p` into L1 (no effect on results; any address
/// is allowed).
#[inline(always)]
fn prefetch<T>(p: *const T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch reads nothing architecturally and cannot fault, whatever the address.
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(p as *const i8)
    };
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}

/// Replays the entries `samples` into `table`: `table[k] ← table[k] + α (target(entry k, table)
/// − table[k])` for each `k` in order.
#[inline(always)]
pub fn replay<P: Copy>(
    table: &mut [f32],
    entries: &[Entry<P>],
    samples: &[u32],
    alpha: f32,
    target: &impl Fn(Entry<P>, &[f32]) -> f32,
) {
    // One check of every index up front, so that the loop needs none.
    assert!(entries.len() <= table.len(), "a table shorter than the model");
    assert!(
        samples.iter().all(|&k| (k as usize) < entries.len()),
        "a sample outside the model"
    );
    // SAFETY: both conditions of `replay_unchecked`, asserted above.
    unsafe { replay_unchecked(table, entries, samples, alpha, target) }
}

/// [`replay`] without its checks.
///
/// # Safety
///
/// Every sample is below `entries.len()`, and `entries.len() <= table.len()`.
#[inline(always)]
unsafe fn replay_unchecked<P: Copy>(
    table: &mut [f32],
    entries: &[Entry<P>],
    samples: &[u32],
    alpha: f32,
    target: &impl Fn(Entry<P>, &[f32]) -> f32,
) {
    for &k in samples {
        let k = k as usize;
        debug_assert!(k < entries.len() && entries.len() <= table.len());
        // SAFETY: the caller's contract.
        let e = unsafe { *entries.get_unchecked(k) };
        let t = target(e, table);
        // SAFETY: the caller's contract.
        backup(unsafe { table.get_unchecked_mut(k) }, alpha, t);
    }
}

// The tests of this module: tests/integration/learn_model.rs.
