//! Beyond the paper (its Section 6.2): learning a whole goal catalog at once, and choosing which
//! goal to pursue by the opportunities the situation offers or by learning progress.
//!
//! The paper learns one goal per trial and finds that some goals are learned only where the
//! situation offers the opportunity; its Section 6.2 proposes opportunistic learning, attempting
//! only the goals that are feasible now. Because every goal-type reward is a function of the
//! transition alone, every transition can teach every goal:
//!
//! - [`learner`] — [`AllGoal`]: one Dyna-Q per goal over one shared model, every goal updated
//!   off-policy from every real step; [`GoalSet`] judges all the goals' rewards on a step;
//! - [`select`] — [`GoalSelector`] and its strategies (round robin, uniform random,
//!   opportunity-aware, learning progress);
//! - [`competence`] — a goal's competence, measured by running its greedy policy without
//!   learning from fixed start poses;
//!
//! The comparison on the paper's budget, driven by a config file
//! (`experiments/extensions/all-goal.toml`; `goalrl allgoal` on the command line), is
//! `goalrl_repro::allgoal`: it judges mastery with the reproduction's baseline test.
//!
//! Method and results: `docs/EXTENSIONS.md (Section 6.2)`.

pub mod competence;
pub mod learner;
pub mod select;

pub use learner::{AllGoal, AllGoalParams, GoalSet, PlanFor};
pub use select::{GoalSelector, Strategy};
