//! The learning layer: what a goal-type reward is computed on, and how an agent learns from it.
//!
//! Everything here is independent of where goals come from ([`crate::goals`]) and of how the
//! paper's experiments are organised (the `goalrl-repro` crate):
//!
//! - [`space`] — the state vector's attributes and the learning state's bins (Section 4);
//! - [`env`](mod@env) — the [`Environment`] trait and the e-puck environment over the simulator;
//! - [`goal`] — goals and catalogs: the target a reward is computed against (Tables 1 and 4);
//! - [`reward`] — distances, the four goal-type rewards (Equations 4–7) and compound if-then
//!   rules ([`reward::compound`], checked by [`reward::rulecheck`]);
//! - [`agent`], [`dynaq`] — the [`Agent`] trait and tabular Dyna-Q, whose model and chunked
//!   planner (`model`, private) the all-goal learner shares;
//! - [`trial`] — one non-episodic trial, CleanRL-style, top to bottom;
//! - [`metrics`] — M1–M7 over a trial's rewards;
//! - [`allgoal`] — beyond the paper (its Section 6.2): every goal of a catalog learned from
//!   every step, and strategies that choose which one to pursue.
//!
//! The goal catalog sits here rather than with goal generation because rewards and rules name
//! goals: a reward needs a goal's values and free attributes, not the clustering that found it.
//! The most used types are re-exported, so that `goalrl::learn::DynaQ` is as good as
//! `goalrl::learn::dynaq::DynaQ`.

pub mod agent;
pub mod allgoal;
pub mod dynaq;
pub mod env;
pub mod goal;
pub mod metrics;
// Public for its tests only (tests/integration/learn_model.rs and learn_dynaq.rs): not part of
// the API, hidden from the docs.
#[doc(hidden)]
pub mod model;
pub mod reward;
pub mod space;
pub mod trial;

pub use agent::{Agent, RandomAgent};
pub use dynaq::{DynaQ, DynaQParams, Epsilon, Planning};
pub use env::{ActionSet, Environment, EpuckEnv, Observable};
pub use goal::{Catalog, Goal, GoalKind};
pub use metrics::{Metrics, MetricsAccumulator, Summary};
pub use reward::compound::Compound;
pub use reward::{GoalType, Judgement, Outcome, Primitive, RewardFunction, RewardOn, RewardParams};
pub use space::{Attribute, Binning, StateSpace};
pub use trial::{run_trial, TrialResult};
