//! The four goal-type reward functions (the paper's Equations 4–7) and their distance.
//!
//! A reward is a function of the *transition* `(S_{t−1}, S_t)`, not of a state: approach and
//! avoidance compare the distances at both ends of the step, and achievement measures the event
//! `E_t = S_t − S_{t−1}`. With `d` the distance, `ρ` the threshold, `σ` the reward on success and
//! `φ` otherwise:
//!
//! | type | success at step t | paper |
//! |---|---|---|
//! | maintenance | `d(S_t, G) < ρ` | Eq. 4 |
//! | approach | `d(S_t, G) < d(S_{t−1}, G)` and `d(S_t, G) > ρ` | Eq. 5 |
//! | avoidance | `d(S_t, G) > d(S_{t−1}, G)` and `d(S_{t−1}, G) > ρ` | Eq. 6 |
//! | achievement | `d(E_t, G) < ρ` | Eq. 7 |
//!
//! Avoidance's two halves are selectable on their own ([`AvoidanceMode`]): *moving away*
//! (`d(S_t, G) > d(S_{t−1}, G)`) and *staying away* (`d(S_t, G) > ρ`; the paper's text says its
//! second condition means "the current state is not G", so the half on its own is written on
//! `S_t`). All comparisons are strict, as in the paper: `d = ρ` is neither maintained nor
//! approached, and equal successive distances neither approach nor avoid.

pub mod compound;
pub mod rule;
pub mod rulecheck;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::learn::space::{change, Binning, StateSpace};

/// How far a state (or event) is from a goal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Distance {
    /// `√Σ (x_i − g_i)²` — the paper's.
    #[default]
    Euclidean,
    /// `Σ |x_i − g_i|`.
    Manhattan,
    /// `√Σ w_i (x_i − g_i)²`, one non-negative weight per attribute.
    Weighted {
        /// The weights `w_i`, one per attribute in the state space's order, each finite and ≥ 0
        /// ([`Distance::validate`]); a weight of 0 leaves its attribute out.
        weights: Vec<f64>,
    },
    /// Euclidean, with differences of angle attributes wrapped to `[-π, π]` (θ = 3.1 and
    /// θ = −3.1 are 0.08 apart rather than 6.2).
    AngleAware,
}

#[inline]
fn wrap(d: f64) -> f64 {
    goalrl_sim::wrap_angle(d)
}

impl Distance {
    /// Distance from `g` of the vector whose `i`-th component is `x(i)`, over the attributes
    /// `idx` only (a goal's constrained attributes; see [`Primitive::with_free`]): the
    /// [`term`](Self::term)s of those attributes, [`combine`](Self::combine)d. `angles[i]` says
    /// whether attribute `i` is an angle.
    #[inline]
    pub fn eval_with(
        &self,
        idx: impl IntoIterator<Item = usize>,
        x: impl Fn(usize) -> f64,
        g: &[f64],
        angles: &[bool],
    ) -> f64 {
        let sum = || -> f64 { idx.into_iter().map(|i| self.term(i, x(i) - g[i], angles[i])).sum() };
        // The same sum in every arm: matching first lets the compiler take the kind of distance
        // as known inside the loop ([`term`](Self::term)'s own match folds away) instead of
        // testing it once per attribute.
        self.combine(match self {
            Distance::Euclidean => sum(),
            Distance::Manhattan => sum(),
            Distance::Weighted { .. } => sum(),
            Distance::AngleAware => sum(),
        })
    }

    /// One attribute's share of the distance before the outer root: `(x − g)²` (weighted, or
    /// wrapped for angles) or `|x − g|` for Manhattan. The rule checker bounds distances with it.
    #[inline]
    pub fn term(&self, i: usize, diff: f64, angle: bool) -> f64 {
        match self {
            Distance::Euclidean => diff * diff,
            Distance::Manhattan => diff.abs(),
            Distance::Weighted { weights } => weights[i] * (diff * diff),
            Distance::AngleAware => {
                let d = if angle { wrap(diff) } else { diff };
                d * d
            }
        }
    }

    /// The distance whose per-attribute [`term`](Self::term)s add up to `sum`.
    #[inline]
    pub fn combine(&self, sum: f64) -> f64 {
        match self {
            Distance::Manhattan => sum,
            _ => sum.sqrt(),
        }
    }

    /// `d(s, g)` over every attribute.
    #[inline]
    pub fn state(&self, s: &[f64], g: &[f64], angles: &[bool]) -> f64 {
        self.eval_with(0..g.len(), |i| s[i], g, angles)
    }

    /// `d(E, g)` with `E = cur − prev`, over every attribute; with [`Distance::AngleAware`] the
    /// event of an angle is itself wrapped (a step from 3.1 to −3.1 is a change of +0.08).
    #[inline]
    pub fn event(&self, prev: &[f64], cur: &[f64], g: &[f64], angles: &[bool]) -> f64 {
        self.event_with(0..g.len(), |i| prev[i], |i| cur[i], g, angles)
    }

    /// `d(E, g)` over the attributes `idx`, components read through `prev(i)` and `cur(i)`.
    ///
    /// The event is [`crate::learn::space::change`], the crate's one definition of `E_t`. Angles are
    /// wrapped only with [`Distance::AngleAware`]: with the other distances Equation 7's
    /// `E_t = S_t − S_{t−1}` is taken as printed, a turn across ±π being a change of about ±2π.
    /// Goal generation wraps always (`crate::learn::space` explains the difference, which is kept on
    /// purpose: wrapping here would change the published results).
    #[inline]
    pub fn event_with(
        &self,
        idx: impl IntoIterator<Item = usize>,
        prev: impl Fn(usize) -> f64,
        cur: impl Fn(usize) -> f64,
        g: &[f64],
        angles: &[bool],
    ) -> f64 {
        // Two calls rather than one test per attribute, so that the common case compiles to
        // plain differences.
        if matches!(self, Distance::AngleAware) {
            self.eval_with(idx, |i| change(prev(i), cur(i), angles[i]), g, angles)
        } else {
            self.eval_with(idx, |i| change(prev(i), cur(i), false), g, angles)
        }
    }

    /// Checks that a weighted distance has exactly `n` weights (one per attribute of the state
    /// space), all finite and ≥ 0; the error names the file `origin` and the field
    /// `reward.distance.weights`. The other distances have nothing to check.
    pub fn validate(&self, origin: &str, n: usize) -> Result<()> {
        if let Distance::Weighted { weights } = self {
            if weights.len() != n {
                return Err(Error::invalid(
                    origin,
                    "reward.distance.weights",
                    format!("has {} weights for {n} attributes", weights.len()),
                    format!("give exactly {n} weights"),
                ));
            }
            if weights.iter().any(|w| !w.is_finite() || *w < 0.0) {
                return Err(Error::invalid(
                    origin,
                    "reward.distance.weights",
                    "has a negative or non-finite weight",
                    "use finite weights >= 0",
                ));
            }
        }
        Ok(())
    }
}

/// Which vector Equations 4–7, events and M7 are computed on.
///
/// The paper does not say. Its explanation of aG6 and aG7 in Section 4.4 ("when discretized;
/// the values returned are 0 … 9 buckets gives the granularity of 0.7 radians") reads as if its
/// rewards saw the agent's discretised state; docs/REPRODUCTION.md ("Where rewards are
/// computed") gives the evidence for the default.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum RewardOn {
    /// The continuous state vector the robot perceives.
    StateVector,
    /// The learning state: every attribute replaced by its bin's representative (the bin centre,
    /// [`crate::learn::space::Binning::representative`]); events are differences of learning states.
    #[default]
    LearningState,
}

impl RewardOn {
    /// The name files and `results.json` use: `state-vector` or `learning-state`.
    pub fn as_str(&self) -> &'static str {
        match self {
            RewardOn::StateVector => "state-vector",
            RewardOn::LearningState => "learning-state",
        }
    }
}

/// How a reward reads a state vector: as it is, or as the learning state ([`RewardOn`]).
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    /// The attributes' binnings, on the learning state; `None` on the state vector.
    bins: Option<Vec<Binning>>,
}

impl View {
    /// A view that reads states as `on` says; on the learning state it quantises each attribute
    /// with its binning in `space`.
    pub fn new(on: RewardOn, space: &StateSpace) -> Self {
        View {
            bins: (on == RewardOn::LearningState).then(|| space.attributes.iter().map(|a| a.binning.clone()).collect()),
        }
    }

    /// Attribute `i` of `s` as the reward sees it.
    #[inline]
    pub fn get(&self, s: &[f64], i: usize) -> f64 {
        match &self.bins {
            Some(b) => b[i].quantise(s[i]),
            None => s[i],
        }
    }

    /// Which vector this view reads: the learning state or the state vector.
    pub fn on(&self) -> RewardOn {
        if self.bins.is_some() {
            RewardOn::LearningState
        } else {
            RewardOn::StateVector
        }
    }
}

/// `ρ`, `σ`, `φ` and the distance of Equations 4–7.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RewardParams {
    /// Distance threshold ρ (default 0.9: Section 4.1).
    pub rho: f64,
    /// Reward on success σ (default 1: Section 4.1).
    pub sigma: f64,
    /// Reward otherwise φ, `φ < σ` (default −1: Section 4.1).
    pub phi: f64,
    /// Distance function (default Euclidean: Section 4.1).
    pub distance: Distance,
    /// Which vector the rewards are computed on (default: the learning state; see [`RewardOn`]).
    pub on: RewardOn,
    /// Which steps can achieve an event goal (default: every step, as Equation 7 reads).
    pub events: EventSteps,
}

/// Which steps count as events for achievement (Equation 7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum EventSteps {
    /// Every step: `E_t = S_t − S_{t−1}` even when nothing changed (`E_t = 0`), as printed.
    #[default]
    Every,
    /// Only steps on which the vector the rewards read changed: a step with `E_t = 0` achieves
    /// nothing. A reading of Section 4.4's explanation of aG6 and aG7 (events near 0 "when
    /// discretized … the values returned are 0"), tested as a sensitivity run.
    OnChange,
}

impl Default for RewardParams {
    fn default() -> Self {
        Self {
            rho: 0.9,
            sigma: 1.0,
            phi: -1.0,
            distance: Distance::Euclidean,
            on: RewardOn::default(),
            events: EventSteps::default(),
        }
    }
}

impl RewardParams {
    /// Checks `ρ > 0`, `φ < σ`, all finite.
    pub fn validate(&self, origin: &str, n: usize) -> Result<()> {
        for (name, v) in [
            ("reward.rho", self.rho),
            ("reward.sigma", self.sigma),
            ("reward.phi", self.phi),
        ] {
            if !v.is_finite() {
                return Err(Error::invalid(origin, name, format!("is {v}"), "write a finite number"));
            }
        }
        if self.rho <= 0.0 {
            return Err(Error::invalid(
                origin,
                "reward.rho",
                format!("is {} but the distance threshold must be > 0", self.rho),
                "use a positive threshold, e.g. the paper's 0.9",
            ));
        }
        if self.phi >= self.sigma {
            return Err(Error::invalid(
                origin,
                "reward.phi",
                format!("({}) must be less than reward.sigma ({})", self.phi, self.sigma),
                "make phi < sigma, e.g. the paper's sigma = 1, phi = -1",
            ));
        }
        self.distance.validate(origin, n)
    }
}

/// Which halves of Equation 6 count as avoiding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AvoidanceMode {
    /// Both (the paper's Equation 6).
    #[default]
    Combined,
    /// `d(S_t, G) > d(S_{t−1}, G)` only.
    MovingAway,
    /// `d(S_t, G) > ρ` only.
    StayingAway,
}

/// The goal types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GoalType {
    /// Stay at a goal state: success when `d(S_t, G) < ρ` (Equation 4).
    Maintenance,
    /// Move toward a goal state: success when `d(S_t, G) < d(S_{t−1}, G)` and `d(S_t, G) > ρ`
    /// (Equation 5).
    Approach,
    /// Move away from a goal state: success when `d(S_t, G) > d(S_{t−1}, G)` and
    /// `d(S_{t−1}, G) > ρ` (Equation 6; its halves alone with [`AvoidanceMode`]).
    Avoidance,
    /// Cause a goal event: success when `d(E_t, G) < ρ` with `E_t = S_t − S_{t−1}` (Equation 7).
    Achievement,
}

impl GoalType {
    /// The goal type named `s`: `maintenance`, `approach`, `avoidance` or `achievement`, or the
    /// verbs `maintain`, `avoid` and `achieve`; `None` for anything else (case matters).
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "maintenance" | "maintain" => Some(Self::Maintenance),
            "approach" => Some(Self::Approach),
            "avoidance" | "avoid" => Some(Self::Avoidance),
            "achievement" | "achieve" => Some(Self::Achievement),
            _ => None,
        }
    }
    /// The kind of goal this type takes: events for achievement, states for the others.
    pub fn goal_kind(&self) -> crate::learn::goal::GoalKind {
        match self {
            Self::Achievement => crate::learn::goal::GoalKind::Event,
            _ => crate::learn::goal::GoalKind::State,
        }
    }

    /// The type's name as files and reports write it: `maintenance`, `approach`, `avoidance` or
    /// `achievement`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Maintenance => "maintenance",
            Self::Approach => "approach",
            Self::Avoidance => "avoidance",
            Self::Achievement => "achievement",
        }
    }
}

/// What one step's reward says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// σ on success, φ otherwise.
    pub reward: f64,
    /// Whether the step met the goal type's condition (Equations 4–7), so that the reward is σ;
    /// the successes M1–M6 count.
    pub success: bool,
    /// `d(S_t, G) < ρ` (counted by M7; for achievement, `d(E_t, G) < ρ`).
    pub within: bool,
}

/// A reward computed from a transition. Implementations must be pure.
///
/// Only [`evaluate`](Self::evaluate) is required. A reward whose value depends on the two states
/// only through their learning-state indices may also offer a [`StateMemo`]
/// ([`memo`](Self::memo)), so that a trial computes what depends on one state once per state
/// seen instead of once per step ([`run_trial`](crate::learn::trial::run_trial) does this whenever a
/// memo is offered); the result must be the very same [`Outcome`].
pub trait RewardFunction: Sync {
    /// The reward for moving from `prev` to `cur`.
    fn evaluate(&self, prev: &[f64], cur: &[f64]) -> Outcome;

    /// A fresh memo for states of `space` given by ids of their learning states (see
    /// [`evaluate_at`](Self::evaluate_at)), or `None` (the default) when this reward is not a
    /// function of the learning states or gains nothing from one.
    fn memo(&self, space: &StateSpace) -> Option<StateMemo> {
        let _ = space;
        None
    }

    /// [`evaluate`](Self::evaluate), where `s_prev` and `s_cur` are ids of the learning states
    /// of `prev` and `cur` in the space `memo` was made for by this reward's
    /// [`memo`](Self::memo): equal ids for equal learning states, different ids for different
    /// ones, within one memo's life (a trial).
    fn evaluate_at(&self, memo: &mut StateMemo, prev: &[f64], cur: &[f64], s_prev: u64, s_cur: u64) -> Outcome {
        let _ = (memo, s_prev, s_cur);
        self.evaluate(prev, cur)
    }
}

/// Per-state values a reward remembers during one trial: `d(S, G)` by the state's id.
///
/// With rewards on the learning state (the default, [`RewardOn::LearningState`]) the distance of
/// Equations 4–6 reads each attribute as its bin's representative, so it is a function of the
/// learning state: computed on the first visit, looked up afterwards (a trial of 25,000 steps
/// visits ~3,000–4,000 of Section 4's 46,656 states). The caller names states by compact ids,
/// numbered in order of first visit within the trial ([`run_trial`](crate::learn::trial::run_trial)
/// and [`run_walk`](crate::learn::trial::run_walk) intern the space's dense indices), so a memo holds
/// one `f64` per state *visited* — a walk scored for a hundred rows keeps a hundred small memos,
/// not a hundred tables of the whole space — and spaces of any size are memoised.
/// Achievement (Equation 7) depends on the pair of states: a direct-mapped cache keyed by the
/// pair holds its event distance ([`StateMemo::for_events`]). Rewards on the state vector keep
/// their per-step computation (exact values, nothing to share).
#[derive(Debug, Clone, Default)]
pub struct StateMemo {
    /// `d(S, G)` per state id; NaN where not computed yet.
    distance: Vec<f64>,
    /// Events: a direct-mapped cache of `(S_{t−1}, S_t) → (d(E_t, G), counts)`.
    events: Vec<EventSlot>,
}

/// One slot of the event cache; `prev == u64::MAX` marks it empty.
#[derive(Debug, Clone, Copy)]
struct EventSlot {
    prev: u64,
    cur: u64,
    d: f64,
    counts: bool,
}

impl StateMemo {
    /// A memo of per-state distances, empty; it grows with the ids it is asked for.
    pub fn new() -> Self {
        StateMemo::default()
    }

    /// Slots of the event cache (2¹², 128 KiB): a trial's transitions repeat a few thousand
    /// pairs of states most of the time.
    const EVENT_SLOTS: usize = 1 << 12;

    /// A memo of event distances by the pair of states (any size of space): a cache, so a
    /// pair evicted by another is computed again.
    pub fn for_events() -> Self {
        StateMemo {
            distance: vec![],
            events: vec![
                EventSlot {
                    prev: u64::MAX,
                    cur: 0,
                    d: 0.0,
                    counts: false,
                };
                Self::EVENT_SLOTS
            ],
        }
    }

    /// The event value remembered for the pair `(prev, cur)`, computed by `f` when not cached.
    #[inline]
    pub fn event(&mut self, prev: u64, cur: u64, f: impl FnOnce() -> (f64, bool)) -> (f64, bool) {
        let h = (prev.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ cur).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        let Some(slot) = self.events.get_mut((h >> 52) as usize) else {
            return f();
        };
        if slot.prev == prev && slot.cur == cur {
            return (slot.d, slot.counts);
        }
        let (d, counts) = f();
        *slot = EventSlot { prev, cur, d, counts };
        (d, counts)
    }

    /// The value remembered for the state of id `s`, computed by `f` on the first call.
    #[inline]
    pub fn distance(&mut self, s: u64, f: impl FnOnce() -> f64) -> f64 {
        let i = s as usize;
        if let Some(&d) = self.distance.get(i) {
            if !d.is_nan() {
                return d;
            }
        } else {
            self.distance.resize(i + 1, f64::NAN);
        }
        let d = f();
        self.distance[i] = d;
        d
    }
}

/// How one transition stands against one goal: [`Primitive::judge`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Judgement {
    /// The goal type's condition holds: the reward is σ (Equations 4–7).
    pub success: bool,
    /// `S_t` (or, for achievement, `E_t`) lies within ρ of the goal (M7 counts these steps).
    pub within: bool,
}

impl Judgement {
    /// A judgement.
    #[inline]
    pub fn new(success: bool, within: bool) -> Self {
        Judgement { success, within }
    }
}

/// One goal-type reward for one goal.
#[derive(Debug, Clone, PartialEq)]
pub struct Primitive {
    /// The goal type: which of Equations 4–7 the reward applies.
    pub ty: GoalType,
    /// Which halves of Equation 6 count as avoiding (set by [`Primitive::with_avoidance`]); read
    /// only when `ty` is [`GoalType::Avoidance`].
    pub avoidance: AvoidanceMode,
    /// The goal G, one value per attribute of the state space: a state for maintenance, approach
    /// and avoidance, an event (a change of state in one step) for achievement.
    pub goal: Vec<f64>,
    /// ρ, σ, φ, the distance, and which vector the reward is computed on.
    pub params: RewardParams,
    #[doc(hidden)] // public for tests/integration/learn_reward.rs only, not part of the API
    pub angles: Vec<bool>,
    /// The attributes the goal constrains (all but those left free).
    #[doc(hidden)] // public for tests/integration/learn_reward.rs only, not part of the API
    pub active: Vec<usize>,
    #[doc(hidden)] // public for tests/integration/learn_reward.rs only, not part of the API
    pub view: View,
}

impl Primitive {
    /// A primitive reward; the goal must have one value per attribute of `space`.
    pub fn new(ty: GoalType, goal: Vec<f64>, params: RewardParams, space: &StateSpace) -> Result<Self> {
        params.validate("reward", space.len())?;
        if goal.len() != space.len() {
            return Err(Error::invalid(
                "reward",
                "goal",
                format!(
                    "has {} values for the {} attributes of `{}`",
                    goal.len(),
                    space.len(),
                    space.name
                ),
                "use a goal from a catalog of the same state space",
            ));
        }
        Ok(Self {
            ty,
            avoidance: AvoidanceMode::Combined,
            goal,
            angles: space.angles(),
            active: (0..space.len()).collect(),
            view: View::new(params.on, space),
            params,
        })
    }

    /// Leaves the attributes where `free[i]` is true out of every distance: the goal constrains
    /// only the others (a goal "move forward" that says nothing of the sensors).
    pub fn with_free(mut self, free: &[bool]) -> Self {
        self.active = (0..self.goal.len())
            .filter(|&i| !free.get(i).copied().unwrap_or(false))
            .collect();
        self
    }

    /// The attributes the goal constrains.
    pub fn active(&self) -> &[usize] {
        &self.active
    }

    /// How this reward reads state vectors.
    pub fn view(&self) -> &View {
        &self.view
    }

    /// Whether attribute `i` is an angle.
    pub fn is_angle(&self, i: usize) -> bool {
        self.angles[i]
    }

    /// Sets which halves of Equation 6 count as avoiding ([`Primitive::new`] gives
    /// [`AvoidanceMode::Combined`], the paper's); no effect on the other goal types.
    pub fn with_avoidance(mut self, mode: AvoidanceMode) -> Self {
        self.avoidance = mode;
        self
    }

    /// Whether `other` measures `d(S, G)` exactly as this reward does ([`Primitive::distance_to`]:
    /// the same goal, attributes, view, angles and kind of distance), whatever the goal types:
    /// maintenance, approach and avoidance of one goal share their distances.
    pub fn same_distance(&self, other: &Primitive) -> bool {
        // Bit for bit, so that goals with NaN entries compare too.
        self.goal
            .iter()
            .map(|g| g.to_bits())
            .eq(other.goal.iter().map(|g| g.to_bits()))
            && self.active == other.active
            && self.view == other.view
            && self.angles == other.angles
            && self.params.distance == other.params.distance
    }

    /// `d(S, G)` for a state as this reward reads it (masked, on its [`View`]).
    #[inline]
    pub fn distance_to(&self, s: &[f64]) -> f64 {
        let (d, idx, g, angles) = (
            &self.params.distance,
            self.active.iter().copied(),
            &self.goal,
            &self.angles,
        );
        // The view decided once, not per attribute ([`View::get`] is the same choice).
        match &self.view.bins {
            None => d.eval_with(idx, |i| s[i], g, angles),
            Some(bins) => d.eval_with(idx, |i| bins[i].quantise(s[i]), g, angles),
        }
    }

    /// How the transition `prev → cur` stands against the goal (Equations 4–7).
    #[inline]
    pub fn judge(&self, prev: &[f64], cur: &[f64]) -> Judgement {
        let p = &self.params;
        let rho = p.rho;
        match self.ty {
            GoalType::Maintenance => self.judge_distances(f64::NAN, self.distance_to(cur)),
            GoalType::Approach | GoalType::Avoidance => {
                self.judge_distances(self.distance_to(prev), self.distance_to(cur))
            }
            GoalType::Achievement => {
                let (d, changed) = self.event(prev, cur);
                Judgement::new(d < rho && changed, d < rho)
            }
        }
    }

    /// Achievement's `d(E_t, G)` (Equation 7, with `E_t = S_t − S_{t−1}` of the vectors as the
    /// reward reads them) and whether the event counts ([`EventSteps`]).
    #[inline]
    #[doc(hidden)] // public for tests/integration/learn_reward.rs only, not part of the API
    pub fn event(&self, prev: &[f64], cur: &[f64]) -> (f64, bool) {
        // The view decided once, not per attribute ([`View::get`] is the same choice).
        match &self.view.bins {
            None => self.event_of(cur.len(), |i| prev[i], |i| cur[i]),
            Some(bins) => self.event_of(cur.len(), |i| bins[i].quantise(prev[i]), |i| bins[i].quantise(cur[i])),
        }
    }

    /// [`Primitive::event`] over `n` attributes read through `prev` and `cur`.
    #[inline(always)]
    fn event_of(&self, n: usize, prev: impl Fn(usize) -> f64, cur: impl Fn(usize) -> f64) -> (f64, bool) {
        let p = &self.params;
        let d = p
            .distance
            .event_with(self.active.iter().copied(), &prev, &cur, &self.goal, &self.angles);
        let changed = p.events == EventSteps::Every || (0..n).any(|i| prev(i) != cur(i));
        (d, changed)
    }
}

impl Primitive {
    /// Equations 4–6 from the distances `d0 = d(S_{t−1}, G)` and `d = d(S_t, G)` (maintenance
    /// reads `d` only). Not for achievement, which measures the event.
    #[inline]
    pub(crate) fn judge_distances(&self, d0: f64, d: f64) -> Judgement {
        let rho = self.params.rho;
        match self.ty {
            GoalType::Maintenance => Judgement::new(d < rho, d < rho), // Eq. 4
            GoalType::Approach => Judgement::new(d < d0 && d > rho, d < rho), // Eq. 5
            // Avoidance (achievement never comes here: `judge` measures its event).
            _ => {
                let ok = match self.avoidance {
                    AvoidanceMode::Combined => d > d0 && d0 > rho, // Eq. 6
                    AvoidanceMode::MovingAway => d > d0,
                    AvoidanceMode::StayingAway => d > rho,
                };
                Judgement::new(ok, d < rho)
            }
        }
    }

    #[inline]
    fn outcome(&self, Judgement { success, within }: Judgement) -> Outcome {
        Outcome {
            reward: if success { self.params.sigma } else { self.params.phi },
            success,
            within,
        }
    }
}

impl RewardFunction for Primitive {
    #[inline]
    fn evaluate(&self, prev: &[f64], cur: &[f64]) -> Outcome {
        self.outcome(self.judge(prev, cur))
    }

    /// A memo of `d(S, G)` per state when the reward reads the learning state of `space` itself
    /// (the same bins) and the goal is a state ([`StateMemo`]).
    fn memo(&self, space: &StateSpace) -> Option<StateMemo> {
        let same_bins =
            self.view.bins.as_ref().is_some_and(|b| {
                b.len() == space.len() && b.iter().zip(&space.attributes).all(|(b, a)| *b == a.binning)
            });
        if !same_bins {
            None
        } else if self.ty == GoalType::Achievement {
            Some(StateMemo::for_events())
        } else {
            Some(StateMemo::new())
        }
    }

    #[inline]
    fn evaluate_at(&self, memo: &mut StateMemo, prev: &[f64], cur: &[f64], s_prev: u64, s_cur: u64) -> Outcome {
        if self.ty == GoalType::Achievement {
            let (d, counts) = memo.event(s_prev, s_cur, || self.event(prev, cur));
            let rho = self.params.rho;
            return self.outcome(Judgement::new(d < rho && counts, d < rho));
        }
        let d = memo.distance(s_cur, || self.distance_to(cur));
        let d0 = if self.ty == GoalType::Maintenance {
            f64::NAN
        } else {
            memo.distance(s_prev, || self.distance_to(prev))
        };
        self.outcome(self.judge_distances(d0, d))
    }
}

// The tests of this module: tests/integration/learn_reward.rs.
