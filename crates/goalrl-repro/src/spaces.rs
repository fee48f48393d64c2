//! State spaces compared: experiments of one run that differ from a default of the same run only
//! in their state space, set side by side (the report's "State spaces compared").
//!
//! Two questions of the paper are answered this way. Section 4.4 says aG2, aG3, aG6, aG7 and
//! aG15 "could not be achieved due to the granularity of discretization" and that learning them
//! would need finer bins, at the price of a larger Q-table and a longer time to learn
//! (`experiments/sensitivity/granularity/`: Tables 1 and 4 with 17, 33 and 65 bins per wheel
//! speed and orientation); and its "discretized into nine values ranging from −π to π" has two
//! readings (`experiments/sensitivity/nine-values/`). docs/REPRODUCTION.md, "Granularity" and
//! "Nine values: two readings".
//!
//! **What makes a group.** A default experiment (one with its own seeds) and every experiment of
//! the run that takes its trial seeds (`seeds_from`) with the same reward vector but another
//! space: the same goals, seeds and budget, so the differences come from the space alone. Each
//! member ran its own random-policy baseline in its own space, so "learned" is judged per space.
//! The comparison ([`compare::compare`], a module of its own so that these types, which
//! `results.json` holds, import nothing of the results) is computed from `results.json`'s
//! experiments alone; the time per trial,
//! which depends on the machine, is the report's (`goalrl-report`), never here.

use serde::{Deserialize, Serialize};

use crate::agreement::Count;

pub mod compare;

/// The goals Section 4.4 says the paper's 9 bins kept from being achieved.
pub const GRANULARITY_GOALS: [&str; 5] = ["aG2", "aG3", "aG6", "aG7", "aG15"];

/// A default and the experiments that vary only its space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpaceComparison {
    /// The default experiment's id.
    pub base: String,
    /// The default's paper artifact ("Table 4").
    pub paper: String,
    /// The default first, then the variants from the fewest states to the most.
    pub members: Vec<SpaceMember>,
}

/// One experiment of a comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpaceMember {
    /// The experiment's id.
    pub experiment: String,
    /// Its space and the Q-table it implies.
    pub space: SpaceInfo,
    /// The paper-agreement counts of its table.
    pub pattern: Count,
    /// Printed numbers matched.
    pub numbers: Count,
    /// Goals learned against its own random baseline.
    pub learned: Count,
    /// Distinct learning states the learner visited per trial, mean over rows and trials.
    pub states_visited: f64,
    /// The goals of [`GRANULARITY_GOALS`] among its rows.
    pub goals: Vec<GoalAt>,
}

/// One goal in one space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GoalAt {
    /// The goal's id.
    pub goal: String,
    /// The learner's mean of M2 (steps rewarded; for an achievement goal, times achieved).
    pub m2: f64,
    /// The random policy's mean of M2.
    pub random_m2: f64,
    /// Learned against the random baseline (the row's test); `None` when it could not be judged.
    pub learned: Option<bool>,
}

impl GoalAt {
    /// Achieved at all: rewarded in some step of some trial, by the learner or the random walk.
    pub fn achieved(&self) -> bool {
        self.m2 > 0.0 || self.random_m2 > 0.0
    }
}

/// An experiment's state space as the report states it ([`StateSpace::size_text`]).
///
/// [`StateSpace::size_text`]: goalrl::learn::space::StateSpace::size_text
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SpaceInfo {
    /// The space's name (`section4`, or a space file's `name`).
    pub name: String,
    /// The bin counts as a product: `9 × 9 × 9 × 2^6`.
    pub size: String,
    /// Number of discrete states.
    pub states: u64,
    /// Number of actions.
    pub actions: u32,
    /// Entries of a full Q-table: states × actions (a tabular learner allocates only the states
    /// it visits; the rows' `states` say how many).
    pub q_entries: u64,
}

impl SpaceInfo {
    /// The space and action count of an experiment.
    pub fn of(space: &goalrl::learn::space::StateSpace, actions: usize) -> Self {
        SpaceInfo {
            name: space.name.clone(),
            size: space.size_text(),
            states: space.num_states(),
            actions: actions as u32,
            q_entries: space.num_states().saturating_mul(actions as u64),
        }
    }
}
