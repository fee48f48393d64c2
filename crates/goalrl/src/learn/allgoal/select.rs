//! Which goal to pursue: strategies behind one small trait, [`GoalSelector`].
//!
//! The driver (`goalrl_repro::allgoal`) asks the selector for a goal at the start of each
//! *attempt*, a run of [`GoalSelector::period`] real steps during which the behaviour is ε-greedy
//! for that goal, and tells it afterwards how the attempt went ([`GoalSelector::record`]). Every
//! goal learns from every step whatever is pursued ([`AllGoal`]); the choice decides only which
//! goal's policy drives the robot (and which goal plans).
//!
//! - [`RoundRobin`] — the goals in catalog order, one attempt each in turn. With a period of
//!   25,000 steps this is the paper's schedule (one goal per trial, Section 4), the baseline.
//! - [`UniformRandom`] — a goal uniformly at random for each attempt.
//! - [`Opportunity`] — Section 6.2's opportunistic learning: only a goal whose estimated chance
//!   of a success from the current state ([`AllGoal::reach`], learned online from the real steps
//!   by off-policy updates) passes a threshold is chosen; among those, the one pursued least so
//!   far. When no goal passes, one at random (so that new opportunities can still be found).
//! - [`LearningProgress`] — competence progress as in intrinsically motivated goal exploration:
//!   SAGG-RIAC (Baranes & Oudeyer, "Active learning of inverse models with intrinsically
//!   motivated goal exploration in robots", Robotics and Autonomous Systems 61(1):49–73, 2013),
//!   whose interest of a region is the absolute difference between the mean competence of the
//!   newer and the older half of its last ζ attempts, and whose goals are drawn in proportion to
//!   interest with some uniformly random draws mixed in; the same progress measure picks a
//!   module in IMGEP (Forestier, Mollard & Oudeyer, "Intrinsically motivated goal exploration
//!   processes with automatic curriculum learning", JMLR 23(152), 2022). Here a goal plays the
//!   region (or module), and an attempt's competence is the share of its steps rewarded σ for
//!   the pursued goal. Goals with fewer than ζ attempts are tried first, in catalog order.

use serde::{Deserialize, Serialize};

use super::learner::AllGoal;
use crate::error::{Error, Result};
use crate::rng::{below, Rng};
use rand::RngExt;

/// What a selector may look at when it chooses.
pub struct Situation<'a> {
    /// Real steps so far.
    pub t: u64,
    /// The current state's index.
    pub state: u64,
    /// The learner (its Q-values and, when kept, its reach tables).
    pub learner: &'a AllGoal,
    /// Real steps spent pursuing each goal so far.
    pub pursued: &'a [u64],
}

/// A goal-selection strategy.
pub trait GoalSelector {
    /// Steps per attempt: how long a chosen goal is pursued before choosing again.
    fn period(&self) -> u64;
    /// The goal to pursue next (an index into the catalog's goals).
    fn choose(&mut self, now: &Situation<'_>, rng: &mut Rng) -> usize;
    /// How the attempt at `goal` went: `successes` of its `steps` steps were rewarded σ.
    fn record(&mut self, _goal: usize, _successes: u64, _steps: u64) {}
}

/// A strategy as a config file writes it (`kind = "..."` and its parameters).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Strategy {
    /// The paper's protocol: a fresh learner per goal, one goal per trial of `steps_per_goal`
    /// steps, learning only its own goal (run by the driver, not a [`GoalSelector`]).
    Paper {
        /// Name in tables (default `paper`).
        #[serde(default)]
        name: Option<String>,
    },
    /// [`RoundRobin`].
    RoundRobin {
        /// Name in tables (default `round-robin-<period>`).
        #[serde(default)]
        name: Option<String>,
        /// Steps per attempt (default 25,000: the paper's trial).
        #[serde(default = "default_rr_period")]
        period: u64,
    },
    /// [`UniformRandom`].
    Random {
        /// Name in tables (default `random`).
        #[serde(default)]
        name: Option<String>,
        /// Steps per attempt (default 1,000).
        #[serde(default = "default_period")]
        period: u64,
    },
    /// [`Opportunity`].
    Opportunity {
        /// Name in tables (default `opportunity`).
        #[serde(default)]
        name: Option<String>,
        /// Steps per attempt (default 200: the situation changes quickly).
        #[serde(default = "default_opp_period")]
        period: u64,
        /// Least estimated chance ([`AllGoal::reach`]) for a goal to be chosen (default 0.1:
        /// with γ_r = 0.9, a success about 20 steps away).
        #[serde(default = "default_threshold")]
        threshold: f64,
        /// The reach tables' discount γ_r (default 0.9).
        #[serde(default = "default_reach")]
        reach_discount: f64,
    },
    /// [`LearningProgress`].
    Progress {
        /// Name in tables (default `progress`).
        #[serde(default)]
        name: Option<String>,
        /// Steps per attempt (default 500).
        #[serde(default = "default_lp_period")]
        period: u64,
        /// ζ: attempts per goal in the window, an even number (default 4).
        #[serde(default = "default_window")]
        window: usize,
        /// Share of attempts at a uniformly random goal (default 0.2).
        #[serde(default = "default_random_share")]
        random: f64,
    },
}

fn default_rr_period() -> u64 {
    25_000
}
fn default_period() -> u64 {
    1_000
}
fn default_opp_period() -> u64 {
    200
}
fn default_lp_period() -> u64 {
    500
}
fn default_threshold() -> f64 {
    0.1
}
fn default_reach() -> f64 {
    0.9
}
fn default_window() -> usize {
    4
}
fn default_random_share() -> f64 {
    0.2
}

impl Strategy {
    /// The name in tables and figures.
    pub fn name(&self) -> String {
        match self {
            Strategy::Paper { name } => name.clone().unwrap_or_else(|| "paper".into()),
            Strategy::RoundRobin { name, period } => name.clone().unwrap_or_else(|| format!("round-robin-{period}")),
            Strategy::Random { name, .. } => name.clone().unwrap_or_else(|| "random".into()),
            Strategy::Opportunity { name, .. } => name.clone().unwrap_or_else(|| "opportunity".into()),
            Strategy::Progress { name, .. } => name.clone().unwrap_or_else(|| "progress".into()),
        }
    }

    /// The reach discount the strategy needs the learner to keep, if any.
    pub fn reach(&self) -> Option<f64> {
        match self {
            Strategy::Opportunity { reach_discount, .. } => Some(*reach_discount),
            _ => None,
        }
    }

    /// Checks the parameters; `origin` and `field` (e.g. `strategy[2]`) name them in errors.
    pub fn validate(&self, origin: &str, field: &str) -> Result<()> {
        let bad =
            |f: &str, problem: String, fix: &str| Err(Error::invalid(origin, format!("{field}.{f}"), problem, fix));
        let period = match self {
            Strategy::Paper { .. } => None,
            Strategy::RoundRobin { period, .. } | Strategy::Random { period, .. } => Some(*period),
            Strategy::Opportunity {
                period,
                threshold,
                reach_discount,
                ..
            } => {
                if !(threshold.is_finite() && (0.0..=1.0).contains(threshold)) {
                    return bad(
                        "threshold",
                        format!("is {threshold}"),
                        "use a chance in [0, 1], e.g. 0.1",
                    );
                }
                if !(reach_discount.is_finite() && (0.0..1.0).contains(reach_discount)) {
                    return bad(
                        "reach_discount",
                        format!("is {reach_discount}"),
                        "use a discount in [0, 1), e.g. 0.9",
                    );
                }
                Some(*period)
            }
            Strategy::Progress {
                period, window, random, ..
            } => {
                if *window < 2 || window % 2 != 0 {
                    return bad(
                        "window",
                        format!("is {window}"),
                        "use an even number of attempts >= 2, e.g. 4",
                    );
                }
                if !(random.is_finite() && (0.0..=1.0).contains(random)) {
                    return bad("random", format!("is {random}"), "use a share in [0, 1], e.g. 0.2");
                }
                Some(*period)
            }
        };
        if period == Some(0) {
            return bad(
                "period",
                "is 0".into(),
                "pursue a goal for at least one step, e.g. 1000",
            );
        }
        // The name heads a table column and a chart's legend.
        crate::input::text(origin, format!("{field}.name"), &self.name())
    }

    /// The selector for `goals` goals (`None` for [`Strategy::Paper`], which the driver runs
    /// itself).
    pub fn selector(&self, goals: usize) -> Option<Box<dyn GoalSelector + Send>> {
        Some(match *self {
            Strategy::Paper { .. } => return None,
            Strategy::RoundRobin { period, .. } => Box::new(RoundRobin::new(goals, period)),
            Strategy::Random { period, .. } => Box::new(UniformRandom::new(goals, period)),
            Strategy::Opportunity { period, threshold, .. } => Box::new(Opportunity::new(goals, period, threshold)),
            Strategy::Progress {
                period, window, random, ..
            } => Box::new(LearningProgress::new(goals, period, window, random)),
        })
    }
}

/// The goals in order, one attempt each in turn (the paper's schedule at a period of 25,000).
#[derive(Debug, Clone)]
pub struct RoundRobin {
    goals: usize,
    period: u64,
    next: usize,
}

impl RoundRobin {
    /// Round robin over `goals` goals, `period` steps each.
    pub fn new(goals: usize, period: u64) -> Self {
        Self {
            goals: goals.max(1),
            period,
            next: 0,
        }
    }
}

impl GoalSelector for RoundRobin {
    fn period(&self) -> u64 {
        self.period
    }
    fn choose(&mut self, _now: &Situation<'_>, _rng: &mut Rng) -> usize {
        let g = self.next;
        self.next = (self.next + 1) % self.goals;
        g
    }
}

/// A goal uniformly at random for each attempt.
#[derive(Debug, Clone)]
pub struct UniformRandom {
    goals: usize,
    period: u64,
}

impl UniformRandom {
    /// Uniform choice over `goals` goals, `period` steps each.
    pub fn new(goals: usize, period: u64) -> Self {
        Self {
            goals: goals.max(1),
            period,
        }
    }
}

impl GoalSelector for UniformRandom {
    fn period(&self) -> u64 {
        self.period
    }
    fn choose(&mut self, _now: &Situation<'_>, rng: &mut Rng) -> usize {
        below(rng, self.goals as u32) as usize
    }
}

/// Opportunistic choice: only goals whose estimated chance of a success from here passes the
/// threshold (see the module docs). Needs the learner's reach tables.
#[derive(Debug, Clone)]
pub struct Opportunity {
    goals: usize,
    period: u64,
    threshold: f64,
    /// Attempts where no goal passed (fallback to a random goal).
    pub fallbacks: u64,
}

impl Opportunity {
    /// Opportunistic choice over `goals` goals, `period` steps each, chance at least `threshold`.
    pub fn new(goals: usize, period: u64, threshold: f64) -> Self {
        Self {
            goals: goals.max(1),
            period,
            threshold,
            fallbacks: 0,
        }
    }
}

impl GoalSelector for Opportunity {
    fn period(&self) -> u64 {
        self.period
    }
    fn choose(&mut self, now: &Situation<'_>, rng: &mut Rng) -> usize {
        let mut best: Option<(u64, usize)> = None;
        for g in 0..self.goals {
            let chance = now.learner.reach(g, now.state).unwrap_or(0.0);
            if chance >= self.threshold && chance > 0.0 {
                let p = now.pursued.get(g).copied().unwrap_or(0);
                if best.is_none_or(|(bp, _)| p < bp) {
                    best = Some((p, g));
                }
            }
        }
        match best {
            Some((_, g)) => g,
            None => {
                self.fallbacks += 1;
                below(rng, self.goals as u32) as usize
            }
        }
    }
}

/// Competence progress (SAGG-RIAC's interest; see the module docs).
#[derive(Debug, Clone)]
pub struct LearningProgress {
    period: u64,
    window: usize,
    random: f64,
    /// Per goal, the competences of its attempts, oldest first (only the last `window` kept).
    history: Vec<Vec<f64>>,
}

impl LearningProgress {
    /// Progress-driven choice over `goals` goals, `period` steps each, a window of `window`
    /// attempts (even) and a share `random` of uniformly random choices.
    pub fn new(goals: usize, period: u64, window: usize, random: f64) -> Self {
        Self {
            period,
            window: window.max(2),
            random,
            history: vec![Vec::new(); goals.max(1)],
        }
    }

    /// Goal `g`'s interest: `|mean(newer half) − mean(older half)|` of its last ζ attempts;
    /// `None` before it has ζ attempts.
    pub fn interest(&self, g: usize) -> Option<f64> {
        let h = &self.history[g];
        if h.len() < self.window {
            return None;
        }
        let w = &h[h.len() - self.window..];
        let half = self.window / 2;
        let old: f64 = w[..half].iter().sum::<f64>() / half as f64;
        let new: f64 = w[half..].iter().sum::<f64>() / half as f64;
        Some((new - old).abs())
    }
}

impl GoalSelector for LearningProgress {
    fn period(&self) -> u64 {
        self.period
    }
    fn choose(&mut self, _now: &Situation<'_>, rng: &mut Rng) -> usize {
        let n = self.history.len();
        if let Some(g) = (0..n).find(|&g| self.history[g].len() < self.window) {
            return g;
        }
        if rng.random::<f64>() < self.random {
            return below(rng, n as u32) as usize;
        }
        let interest: Vec<f64> = (0..n).map(|g| self.interest(g).unwrap_or(0.0)).collect();
        let total: f64 = interest.iter().sum();
        if total <= 0.0 {
            return below(rng, n as u32) as usize;
        }
        let mut x = rng.random::<f64>() * total;
        for (g, &i) in interest.iter().enumerate() {
            if x < i {
                return g;
            }
            x -= i;
        }
        interest.iter().rposition(|&i| i > 0.0).unwrap_or(0)
    }
    fn record(&mut self, goal: usize, successes: u64, steps: u64) {
        let h = &mut self.history[goal];
        h.push(successes as f64 / steps.max(1) as f64);
        if h.len() > self.window {
            h.remove(0);
        }
    }
}
