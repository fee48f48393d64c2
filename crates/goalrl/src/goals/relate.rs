//! Goal relations measured from experience: which goals are complementary, which conflict — the
//! "formal framework for identifying complementary or conflicting goals" that the paper's
//! Section 6.1 asks for, so that complementary goals can be combined into compound rewards and
//! conflicting ones kept apart.
//!
//! ## Definition
//!
//! A *candidate* is a goal with a goal type (a state goal as maintenance, approach or avoidance;
//! an event goal as achievement). Over an experience `S_0, …, S_T` each candidate `a` is
//! *rewarded* at step `t ≥ 1` when its reward (Equations 4–7, [`Primitive::judge`]) succeeds on
//! the transition `(S_{t−1}, S_t)`; `a_t` says so, `n_a` counts it. With `k` the horizon
//! ([`RelateParams::k`], default 8 steps, about half a second of Section 5's control), the steps
//! `t` of the measures below are those with a full horizon after them (`1 ≤ t ≤ T − k`), and
//! `b_(t,t+k]` says that `b` is rewarded at some step of `t+1, …, t+k`:
//!
//! | measure | formula | reads |
//! |---|---|---|
//! | together | `c(a,b) = P(a_t ∧ b_t) / (P(a_t) P(b_t))` | 1: as often together as chance; 0: never together |
//! | follows | `f(a→b) = P(b_(t,t+k] ∣ a_t) / P(b_(t,t+k])` | > 1: rewarding `a` makes `b` come sooner than from an average step |
//! | excludes | `x(a,b) = 1 − P(b_t ∣ a_t)` | the share of `a`'s rewarded steps on which `b` is not rewarded |
//!
//! With `λ` the lift ([`RelateParams::lift`], default 1.5) and `n_min` the evidence
//! ([`RelateParams::min_count`], default 20 rewarded steps each):
//!
//! - **complementary**: `max(c(a,b), f(a→b), f(b→a)) ≥ λ` — rewarding one goes with, or leads to,
//!   rewarding the other more often than chance;
//! - **conflicting**: `c(a,b) ≤ 1/λ` and `max(f(a→b), f(b→a)) ≤ 1/λ` — rewarding one makes the
//!   other less likely at the same step *and* in the next `k` steps;
//! - **independent**: neither, or either goal rewarded fewer than `n_min` times (no evidence
//!   either way).
//!
//! Two goals that exclude each other at a step but alternate freely (turn left, move forward)
//! are therefore not conflicting: a compound reward can ask for one after the other. What
//! conflicts is a pair where pursuing one keeps the other away.
//!
//! The measures are properties of the *experience*: under a random policy they describe what the
//! dynamics of the arena make likely, not what a learned policy could reach. A relation measured
//! under one policy may not hold under another; `docs/EXTENSIONS.md` discusses what this means
//! for the generated rules.
//!
//! Rewarded steps are bit sets (one `u64` per 64 steps), so that every pair's counts are
//! popcounts; pairs are measured in parallel (rayon), in a fixed order, so the table is the same
//! whatever the number of threads.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::learn::goal::{Catalog, GoalKind};
use crate::learn::reward::{GoalType, Primitive, RewardFunction, RewardParams};
use crate::learn::space::StateSpace;
use crate::learn::trial::Ids;

/// The relation measures' parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RelateParams {
    /// The horizon `k`, steps (default 8).
    pub k: u64,
    /// The lift `λ > 1` that makes a relation complementary (≥ λ) or conflicting (≤ 1/λ)
    /// (default 1.5).
    pub lift: f64,
    /// Rewarded steps each goal needs before a verdict other than independent (default 20).
    pub min_count: u64,
}

/// The default horizon k of the relations, steps.
pub const DEFAULT_K: u64 = 8;

impl Default for RelateParams {
    fn default() -> Self {
        Self {
            k: DEFAULT_K,
            lift: 1.5,
            min_count: 20,
        }
    }
}

impl RelateParams {
    /// Checks `k ≥ 1` and `λ > 1`, finite.
    pub fn validate(&self, origin: &str) -> Result<()> {
        if self.k == 0 {
            return Err(Error::invalid(
                origin,
                "relate.k",
                "is 0",
                "use a horizon of at least 1 step, e.g. 8",
            ));
        }
        if !(self.lift.is_finite() && self.lift > 1.0) {
            return Err(Error::invalid(
                origin,
                "relate.lift",
                format!("is {}", self.lift),
                "use a finite lift > 1, e.g. 1.5",
            ));
        }
        Ok(())
    }
}

/// A goal with a goal type.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// The goal's id in its catalog.
    pub goal: String,
    /// The goal type.
    pub ty: GoalType,
    /// The goal's meaning, from its catalog.
    pub meaning: String,
    /// Its reward.
    pub reward: Primitive,
}

impl Candidate {
    /// `maintain G3`, `achieve aG2`, …
    pub fn label(&self) -> String {
        let verb = match self.ty {
            GoalType::Maintenance => "maintain",
            GoalType::Approach => "approach",
            GoalType::Avoidance => "avoid",
            GoalType::Achievement => "achieve",
        };
        format!("{verb} {}", self.goal)
    }
}

/// Every goal of the catalogs with every type it takes: state goals as maintenance, approach and
/// avoidance, event goals as achievement. Goals a catalog marks invalid are left out; goals'
/// `free` attributes are honoured.
pub fn candidates(catalogs: &[Catalog], params: &RewardParams) -> Result<Vec<Candidate>> {
    let mut out = Vec::new();
    for c in catalogs {
        let space = c.state_space();
        let types: &[GoalType] = match c.kind {
            GoalKind::State => &[GoalType::Maintenance, GoalType::Approach, GoalType::Avoidance],
            GoalKind::Event => &[GoalType::Achievement],
        };
        for g in c.goals.iter().filter(|g| g.valid != Some(false)) {
            for &ty in types {
                out.push(Candidate {
                    goal: g.id.clone(),
                    ty,
                    meaning: g.meaning.clone(),
                    reward: Primitive::new(ty, g.values.clone(), params.clone(), &space)?
                        .with_free(&g.free_mask(&space)),
                });
            }
        }
    }
    Ok(out)
}

/// Steps as a bit set.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Bits {
    words: Vec<u64>,
    len: usize,
}

impl Bits {
    /// `len` steps, none set.
    pub fn new(len: usize) -> Self {
        Self {
            words: vec![0; len.div_ceil(64)],
            len,
        }
    }

    /// Sets step `t`.
    #[inline]
    pub fn set(&mut self, t: usize) {
        self.words[t / 64] |= 1 << (t % 64);
    }

    /// Whether step `t` is set.
    #[inline]
    pub fn get(&self, t: usize) -> bool {
        self.words[t / 64] >> (t % 64) & 1 == 1
    }

    /// Steps.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are no steps.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Steps set.
    pub fn count(&self) -> u64 {
        self.words.iter().map(|w| w.count_ones() as u64).sum()
    }

    /// The steps set in both.
    pub fn and(&self, o: &Bits) -> Bits {
        Bits {
            words: self.words.iter().zip(&o.words).map(|(a, b)| a & b).collect(),
            len: self.len.min(o.len),
        }
    }

    /// Steps set in both.
    pub fn and_count(&self, o: &Bits) -> u64 {
        self.words
            .iter()
            .zip(&o.words)
            .map(|(a, b)| (a & b).count_ones() as u64)
            .sum()
    }

    /// The steps `t` such that some step of `t+1 ..= t+k` is set (the horizon of
    /// [`RelateParams::k`]).
    pub fn within(&self, k: usize) -> Bits {
        let mut out = Bits::new(self.len);
        // Sliding count of set steps in (t, t+k].
        let mut n = (1..=k.min(self.len.saturating_sub(1))).filter(|&u| self.get(u)).count();
        for t in 0..self.len {
            if n > 0 {
                out.set(t);
            }
            if t + 1 < self.len && self.get(t + 1) {
                n -= 1;
            }
            if t + 1 + k < self.len && self.get(t + 1 + k) {
                n += 1;
            }
        }
        out
    }

    /// This set restricted to the steps `lo..hi`.
    pub fn restrict(&self, lo: usize, hi: usize) -> Bits {
        let mut out = self.clone();
        for t in (0..lo.min(self.len)).chain(hi.min(self.len)..self.len) {
            out.words[t / 64] &= !(1 << (t % 64));
        }
        out
    }
}

/// Each candidate's rewarded steps over the experience `states` (flat, `space.len()` a row):
/// bit `t` is set when the transition `(S_{t−1}, S_t)` is rewarded. Computed in parallel, the
/// same whatever the thread count.
///
/// The state goals' distances `d(S_t, G)` are computed once per goal and *learning state*:
/// maintenance, approach and avoidance of one goal read the same series
/// ([`Primitive::same_distance`]), a step's `d(S_t, G)` is the next step's `d(S_{t−1}, G)`
/// (Equations 4–6), and with rewards on the learning state of `space` (the default) the distance
/// is a function of that state, so it is computed for the first step in each state and read for
/// the others ([`RewardFunction::memo`], as a trial does). Achievement goals (Equation 7) read
/// their event distance through the same memo, by the pair of states. The judgement is the one
/// [`Primitive::judge`] makes on the same two distances, so the bits are the same. Computing the
/// distances per candidate and transition made `goalrl rules generate` spend half its time in
/// them, and per step (100,000 steps of the maze visit ~3,000 learning states) still 60 %.
pub fn rewarded(candidates: &[Candidate], states: &[f64], space: &StateSpace) -> Vec<Bits> {
    let dim = space.len();
    let steps = states.len() / dim;
    let state = |t: usize| &states[t * dim..(t + 1) * dim];
    let measures_states = |c: &Candidate| c.reward.ty != GoalType::Achievement;
    let (ids, first) = intern(states, space);
    // For each candidate, the first candidate whose distance series it shares (itself for an
    // achievement goal, which has none).
    let series_of: Vec<usize> = candidates
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let shares = |o: &Candidate| measures_states(o) && o.reward.same_distance(&c.reward);
            if measures_states(c) {
                candidates[..i].iter().position(shares).unwrap_or(i)
            } else {
                i
            }
        })
        .collect();
    let series: Vec<Option<Vec<f64>>> = candidates
        .par_iter()
        .enumerate()
        .map(|(i, c)| {
            (measures_states(c) && series_of[i] == i).then(|| match c.reward.memo(space) {
                Some(_) => {
                    let per_state: Vec<f64> = first.iter().map(|&t| c.reward.distance_to(state(t))).collect();
                    ids.iter().map(|&id| per_state[id as usize]).collect()
                }
                None => (0..steps).map(|t| c.reward.distance_to(state(t))).collect(),
            })
        })
        .collect();
    candidates
        .par_iter()
        .zip(&series_of)
        .map(|(c, &shared)| {
            let mut b = Bits::new(steps);
            let mut memo = if series[shared].is_none() {
                c.reward.memo(space)
            } else {
                None
            };
            for t in 1..steps {
                let success = match (&series[shared], memo.as_mut()) {
                    (Some(d), _) => c.reward.judge_distances(d[t - 1], d[t]).success,
                    (None, Some(m)) => {
                        let (prev, cur) = (ids[t - 1] as u64, ids[t] as u64);
                        c.reward.evaluate_at(m, state(t - 1), state(t), prev, cur).success
                    }
                    (None, None) => c.reward.judge(state(t - 1), state(t)).success,
                };
                if success {
                    b.set(t);
                }
            }
            b
        })
        .collect()
}

/// Each step's learning state as a compact id (numbered in order of first visit, as a trial
/// numbers them), and the first step of each id.
fn intern(states: &[f64], space: &StateSpace) -> (Vec<u32>, Vec<usize>) {
    let mut ids = Ids::new(space);
    let mut first = Vec::new();
    let per_step = states
        .chunks_exact(space.len())
        .enumerate()
        .map(|(t, v)| {
            let id = ids.of(space.index(v));
            if id == first.len() as u64 {
                first.push(t);
            }
            id as u32
        })
        .collect();
    (per_step, first)
}

/// The verdict on a pair of goals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// Rewarding one goes with, or leads to, the other more often than chance.
    Complementary,
    /// Rewarding one keeps the other away, now and for the next `k` steps.
    Conflicting,
    /// Neither, or too few rewarded steps to tell.
    Independent,
}

impl Verdict {
    /// `complementary`, `conflicting`, `independent`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Verdict::Complementary => "complementary",
            Verdict::Conflicting => "conflicting",
            Verdict::Independent => "independent",
        }
    }
}

/// The measures of one pair `(a, b)` (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Relation {
    /// The first candidate's index.
    pub a: usize,
    /// The second candidate's index.
    pub b: usize,
    /// Steps `a` is rewarded (over the measured steps).
    pub n_a: u64,
    /// Steps `b` is rewarded.
    pub n_b: u64,
    /// Steps both are rewarded.
    pub n_ab: u64,
    /// `c(a,b)`: together against chance.
    pub together: f64,
    /// `f(a→b)`: `b` within `k` steps after `a`, against any step.
    pub follows_ab: f64,
    /// `f(b→a)`.
    pub follows_ba: f64,
    /// `x(a,b) = 1 − P(b_t | a_t)`.
    pub excludes_ab: f64,
    /// `x(b,a)`.
    pub excludes_ba: f64,
    /// The verdict.
    pub verdict: Verdict,
}

/// What the relation of two rewarded-step sets says: the measures for `(a, b)`, over the steps
/// with a full horizon after them. `within_b` is `b.within(k)` restricted alike (computed once
/// per goal by [`relate`]).
pub fn measure(a: &Bits, b: &Bits, within_a: &Bits, within_b: &Bits, p: &RelateParams) -> Relation {
    let (n_ab, a_then_b, b_then_a) = pair_counts(a, b, within_a, within_b);
    from_counts(
        a.len(),
        [a.count(), b.count()],
        [within_a.count(), within_b.count()],
        n_ab,
        [a_then_b, b_then_a],
        p,
    )
}

/// `|a ∧ b|`, `|a ∧ within_b|` and `|b ∧ within_a|` in one pass over the four sets' words
/// ([`relate`] counts each set once and only these per pair: a third of the bit counting of
/// [`measure`]'s seven counts, which was a quarter of `goalrl rules generate`).
fn pair_counts(a: &Bits, b: &Bits, within_a: &Bits, within_b: &Bits) -> (u64, u64, u64) {
    let mut n = (0u64, 0u64, 0u64);
    for (((a, b), wa), wb) in a.words.iter().zip(&b.words).zip(&within_a.words).zip(&within_b.words) {
        n.0 += (a & b).count_ones() as u64;
        n.1 += (a & wb).count_ones() as u64;
        n.2 += (b & wa).count_ones() as u64;
    }
    n
}

/// The measures and the verdict from the counts: `n` the rewarded steps of `a` and `b`, `soon`
/// those of their horizons, `n_ab` both at once, `then` `a` followed by `b` and `b` by `a`.
fn from_counts(len: usize, n: [u64; 2], soon: [u64; 2], n_ab: u64, then: [u64; 2], p: &RelateParams) -> Relation {
    let steps = len.saturating_sub(p.k as usize).saturating_sub(1).max(1) as f64;
    let [n_a, n_b] = n;
    let ratio = |num: f64, den: f64| if den > 0.0 { num / den } else { 0.0 };
    let together = ratio(n_ab as f64 * steps, n_a as f64 * n_b as f64);
    let follows = |x_then_y: u64, n_x: u64, soon_y: u64| {
        let p_soon = soon_y as f64 / steps;
        ratio(ratio(x_then_y as f64, n_x as f64), p_soon)
    };
    let follows_ab = follows(then[0], n_a, soon[1]);
    let follows_ba = follows(then[1], n_b, soon[0]);
    let excludes_ab = if n_a > 0 { 1.0 - n_ab as f64 / n_a as f64 } else { 0.0 };
    let excludes_ba = if n_b > 0 { 1.0 - n_ab as f64 / n_b as f64 } else { 0.0 };
    let lam = p.lift;
    let verdict = if n_a.min(n_b) < p.min_count {
        Verdict::Independent
    } else if together.max(follows_ab).max(follows_ba) >= lam {
        Verdict::Complementary
    } else if together <= 1.0 / lam && follows_ab.max(follows_ba) <= 1.0 / lam {
        Verdict::Conflicting
    } else {
        Verdict::Independent
    };
    Relation {
        a: 0,
        b: 0,
        n_a,
        n_b,
        n_ab,
        together,
        follows_ab,
        follows_ba,
        excludes_ab,
        excludes_ba,
        verdict,
    }
}

/// The rewarded steps of each goal restricted to the measured steps `1 ..= T − k`, and their
/// horizons `(t, t+k]`.
pub fn prepare(rewarded: &[Bits], p: &RelateParams) -> (Vec<Bits>, Vec<Bits>) {
    let k = p.k as usize;
    rewarded
        .par_iter()
        .map(|b| {
            let hi = b.len().saturating_sub(k);
            (b.restrict(1, hi), b.within(k).restrict(1, hi))
        })
        .unzip()
}

/// The relation of every pair `a < b` of the goals whose rewarded steps are `rewarded`, in the
/// order (0,1), (0,2), …, (1,2), …
pub fn relate(rewarded: &[Bits], p: &RelateParams) -> Result<Vec<Relation>> {
    p.validate("relate")?;
    let (r, w) = prepare(rewarded, p);
    let n = r.len();
    let counts: Vec<(u64, u64)> = r.iter().zip(&w).map(|(r, w)| (r.count(), w.count())).collect();
    Ok((0..n)
        .into_par_iter()
        .flat_map_iter(|a| {
            let (r, w, counts) = (&r, &w, &counts);
            (a + 1..n).map(move |b| {
                let (n_ab, a_then_b, b_then_a) = pair_counts(&r[a], &r[b], &w[a], &w[b]);
                let ((n_a, soon_a), (n_b, soon_b)) = (counts[a], counts[b]);
                Relation {
                    a,
                    b,
                    ..from_counts(r[a].len(), [n_a, n_b], [soon_a, soon_b], n_ab, [a_then_b, b_then_a], p)
                }
            })
        })
        .collect())
}

// The tests of this module: tests/integration/goals_relate.rs.
