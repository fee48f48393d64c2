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
use crate::learn::reward::{GoalType, Primitive, RewardParams};
use crate::learn::space::StateSpace;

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
/// The state goals' distances `d(S_t, G)` are computed once per goal and step: maintenance,
/// approach and avoidance of one goal read the same series ([`Primitive::same_distance`]), and a
/// step's `d(S_t, G)` is the next step's `d(S_{t−1}, G)` (Equations 4–6). The judgement is the
/// one [`Primitive::judge`] makes on the same two distances (maintenance reads only `d(S_t, G)`),
/// so the bits are the same; computing
/// the distances per candidate and transition made `goalrl rules generate` spend half its time
/// in them.
pub fn rewarded(candidates: &[Candidate], states: &[f64], space: &StateSpace) -> Vec<Bits> {
    let dim = space.len();
    let steps = states.len() / dim;
    let state = |t: usize| &states[t * dim..(t + 1) * dim];
    let measures_states = |c: &Candidate| c.reward.ty != GoalType::Achievement;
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
            (measures_states(c) && series_of[i] == i)
                .then(|| (0..steps).map(|t| c.reward.distance_to(state(t))).collect())
        })
        .collect();
    candidates
        .par_iter()
        .zip(&series_of)
        .map(|(c, &shared)| {
            let mut b = Bits::new(steps);
            for t in 1..steps {
                let success = match &series[shared] {
                    Some(d) => c.reward.judge_distances(d[t - 1], d[t]).success,
                    None => c.reward.judge(state(t - 1), state(t)).success,
                };
                if success {
                    b.set(t);
                }
            }
            b
        })
        .collect()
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
    let steps = a.len().saturating_sub(p.k as usize).saturating_sub(1).max(1) as f64;
    let (n_a, n_b, n_ab) = (a.count(), b.count(), a.and_count(b));
    let ratio = |num: f64, den: f64| if den > 0.0 { num / den } else { 0.0 };
    let together = ratio(n_ab as f64 * steps, n_a as f64 * n_b as f64);
    let follows = |x: &Bits, n_x: u64, w_y: &Bits| {
        let p_soon = w_y.count() as f64 / steps;
        ratio(ratio(x.and_count(w_y) as f64, n_x as f64), p_soon)
    };
    let follows_ab = follows(a, n_a, within_b);
    let follows_ba = follows(b, n_b, within_a);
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
    Ok((0..n)
        .into_par_iter()
        .flat_map_iter(|a| {
            let (r, w) = (&r, &w);
            (a + 1..n).map(move |b| Relation {
                a,
                b,
                ..measure(&r[a], &r[b], &w[a], &w[b], p)
            })
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bits(s: &str) -> Bits {
        let mut b = Bits::new(s.len());
        for (t, c) in s.chars().enumerate() {
            if c == '1' {
                b.set(t);
            }
        }
        b
    }

    #[test]
    fn the_horizon_marks_the_steps_before_each_rewarded_one() {
        let b = bits("0000100001");
        let w = b.within(2);
        let s: String = (0..w.len()).map(|t| if w.get(t) { '1' } else { '0' }).collect();
        assert_eq!(s, "0011000110");
        assert_eq!(bits("1").within(3).count(), 0);
    }

    /// A hand-built sequence of 1,000 steps in blocks of 10: `a` is rewarded at the block's
    /// step 1, `b` at step 3 (always 2 after `a`), `c` at step 1 of odd blocks only and `d` at
    /// steps 5–9 of every block, `e` at step 1 of the even blocks (never with `c`).
    fn sequence() -> Vec<Bits> {
        let n = 1000;
        let mut v = vec![Bits::new(n); 5];
        for blk in 0..n / 10 {
            let t0 = blk * 10;
            v[0].set(t0 + 1);
            v[1].set(t0 + 3);
            if blk % 2 == 1 {
                v[2].set(t0 + 1);
            } else {
                v[4].set(t0 + 1);
            }
            for u in 5..10 {
                v[3].set(t0 + u);
            }
        }
        v
    }

    #[test]
    fn relations_on_a_hand_built_sequence() {
        let p = RelateParams {
            k: 3,
            lift: 1.5,
            min_count: 20,
        };
        let v = sequence();
        let rel = relate(&v, &p).unwrap();
        let get = |a: usize, b: usize| *rel.iter().find(|r| r.a == a && r.b == b).unwrap();
        // a → b: b always follows within 3, against 3 of every 10 steps on average: f = 10/3.
        let ab = get(0, 1);
        assert_eq!(ab.n_ab, 0);
        assert!((ab.follows_ab - 10.0 / 3.0).abs() < 0.05, "{ab:?}");
        assert_eq!(ab.excludes_ab, 1.0);
        assert_eq!(ab.verdict, Verdict::Complementary);
        // a and c are rewarded together on every c step: c(a,c) = P(c)/(P(a)P(c)) = 1/P(a) = 10.
        let ac = get(0, 2);
        assert!((ac.together - 10.0).abs() < 0.2, "{ac:?}");
        assert!((ac.excludes_ab - 0.5).abs() < 0.01 && ac.excludes_ba == 0.0, "{ac:?}");
        assert_eq!(ac.verdict, Verdict::Complementary);
        // c and e never together, and neither leads to the other within 3 steps (the next is
        // 10 steps away): conflicting.
        let ce = get(2, 4);
        assert_eq!(ce.n_ab, 0);
        assert_eq!(ce.follows_ab, 0.0);
        assert_eq!(ce.verdict, Verdict::Conflicting);
        // a and d: never together (d at 5-9, a at 1), but d at 8 and 9 are followed by a at 11
        // within 3: f(d→a) = (2/5) / (3/10) = 4/3, f(a→d) = 0 (d comes 4 steps after a): neither
        // complementary (< 1.5) nor conflicting (> 1/1.5): independent.
        let ad = get(0, 3);
        assert!((ad.follows_ba - 4.0 / 3.0).abs() < 0.02, "{ad:?}");
        assert_eq!(ad.follows_ab, 0.0);
        assert_eq!(ad.verdict, Verdict::Independent);
        // Too little evidence: independent whatever the ratios.
        let strict = RelateParams { min_count: 1000, ..p };
        assert!(relate(&v, &strict)
            .unwrap()
            .iter()
            .all(|r| r.verdict == Verdict::Independent));
    }

    #[test]
    fn the_table_is_the_same_whatever_the_thread_count() {
        let v = sequence();
        let p = RelateParams::default();
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let four = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap();
        let a = one.install(|| relate(&v, &p).unwrap());
        let b = four.install(|| relate(&v, &p).unwrap());
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
    }

    #[test]
    fn shared_distance_series_give_the_bits_of_judging_each_transition() {
        use crate::learn::reward::RewardOn;
        use rand::RngExt;
        let catalogs = [
            Catalog::load("section5-goals").unwrap(),
            Catalog::load("section5-events").unwrap(),
        ];
        let space = catalogs[0].state_space();
        let mut rng = crate::rng::rng(7);
        // Random states with long runs of repeats, so that distances below rho, rising and
        // falling, and unchanged states (events) all occur.
        let mut states = Vec::new();
        let mut s: Vec<f64> = vec![0.0; space.len()];
        for t in 0..3_000 {
            if t % 3 == 0 {
                let i = rng.random_range(0..space.len());
                s[i] = rng.random_range(-1.5..1.5);
            }
            states.extend_from_slice(&s);
        }
        for on in [RewardOn::LearningState, RewardOn::StateVector] {
            let params = RewardParams {
                on,
                ..RewardParams::default()
            };
            let cands = candidates(&catalogs, &params).unwrap();
            assert!(cands.iter().any(|c| c.ty == GoalType::Achievement));
            let fast = rewarded(&cands, &states, &space);
            let dim = space.len();
            let mut rewarded_somewhere = 0;
            for (c, bits) in cands.iter().zip(&fast) {
                for t in 1..states.len() / dim {
                    let (prev, cur) = (&states[(t - 1) * dim..t * dim], &states[t * dim..(t + 1) * dim]);
                    assert_eq!(
                        bits.get(t),
                        c.reward.judge(prev, cur).success,
                        "{} at step {t}",
                        c.label()
                    );
                }
                rewarded_somewhere += usize::from(bits.count() > 0);
            }
            assert!(rewarded_somewhere >= 3, "{rewarded_somewhere} candidates rewarded");
        }
    }

    #[test]
    fn bad_parameters_name_the_field() {
        let p = RelateParams {
            lift: 1.0,
            ..RelateParams::default()
        };
        assert!(p.validate("f").unwrap_err().to_string().contains("relate.lift"));
    }
}
