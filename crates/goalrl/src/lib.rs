//! # goalrl
//!
//! Open-ended reinforcement learning with task-independent rewards, after Dhakan, Merrick, Rano
//! and Siddique, "Intrinsic Rewards for Maintenance, Approach, Avoidance and Achievement Goal
//! Types". The pipeline:
//!
//! 1. **experience** — a robot moves at random; states and events are recorded;
//! 2. **goals** — clustering turns them into goals ([`goals::sart`], [`mod@goals::generate`]; a
//!    catalog of goals is [`learn::goal`]);
//! 3. **reward** — a goal and its type give a reward function ([`learn::reward`]), or if-then
//!    rules combine several ([`learn::reward::compound`]);
//! 4. **learning** — tabular Dyna-Q ([`learn::dynaq`]), or any [`Agent`] of one's own
//!    ([`learn::agent`]), in trials ([`learn::trial`]);
//! 5. **measurement** — metrics M1–M7 ([`learn::metrics`]).
//!
//! Every module has one path, through its layer: the base ([`error`], [`rng`], [`input`],
//! [`names`]), [`learn`] (spaces, environments, rewards, agents, Dyna-Q, trials), [`goals`]
//! (SART, goal generation, regions, relations, rule generation), then [`check`] and
//! [`builtin`] (the registry of built-ins). No module imports one of a higher layer (checked
//! by `.ci/module-graph`). At the root are only [`Agent`], [`RandomAgent`], [`Environment`],
//! [`Error`], [`Result`], [`Rng`], [`rand`] and [`resolve_path`].
//!
//! ```
//! use goalrl::learn::{env::{ActionSet, EpuckEnv}, goal::Catalog, reward::{GoalType, Primitive, RewardParams}};
//! use goalrl::learn::{dynaq::{DynaQ, DynaQParams}, space::StateSpace, trial::run_trial};
//! use goalrl_sim::{Arena, EpuckParams, Simulator};
//!
//! let sim = Simulator::new(Arena::preset("open-5m")?, EpuckParams::default())?;
//! let mut env = EpuckEnv::new(sim, StateSpace::section4(), ActionSet::section4(), 1)?;
//! let g1 = Catalog::load("paper-table1")?.get("G1").unwrap().values.clone();
//! let reward = Primitive::new(GoalType::Maintenance, g1, RewardParams::default(), &StateSpace::section4())?;
//! let mut agent = DynaQ::new(DynaQParams::default(), StateSpace::section4().num_states(), 5)?;
//! let mut rng = goalrl::rng::rng(7);
//! let result = run_trial(&mut env, &reward, &mut agent, 2_000, 1_000, &mut rng, |_, _, _| {});
//! assert!(result.metrics.m2 <= 2_000.0);
//! # Ok::<(), goalrl::Error>(())
//! ```

#![warn(missing_docs)]

pub mod builtin;
pub mod check;
pub mod error;
pub mod goals;
pub mod input;
pub mod learn;
pub mod names;
pub mod rng;

// The few names a user needs at the root (the crate docs list them); everything else has one
// path, through its layer.
pub use error::{Error, Result};
pub use learn::agent::{Agent, RandomAgent};
pub use learn::env::Environment;
/// The `rand` crate the public signatures use (`rand::SeedableRng`, `rand::RngExt`, …), so that
/// a user's agent draws from [`Rng`] without depending on a matching `rand` version.
pub use rand;
pub use rng::Rng;

pub use names::resolve_path;

/// The short paths of earlier versions (`goalrl::reward` for `goalrl::learn::reward`), kept for
/// one release so that code written against them still builds. Importing one (`use
/// goalrl::reward;`) warns with the path to use instead; a full path through one
/// (`goalrl::reward::Primitive`) builds without a warning (rustc checks the item, not the
/// modules on its path), so CHANGELOG.md lists every move. Nothing in this workspace uses them.
macro_rules! moved {
    ($($name:ident => $($path:ident)::+, $note:literal;)*) => {$(
        #[deprecated(note = $note)]
        #[doc(hidden)]
        pub mod $name {
            pub use crate::$($path)::+::*;
        }
    )*};
}

moved! {
    agent => learn::agent, "use `goalrl::learn::agent` (one path per module)";
    allgoal => learn::allgoal, "use `goalrl::learn::allgoal` (one path per module)";
    dynaq => learn::dynaq, "use `goalrl::learn::dynaq` (one path per module)";
    env => learn::env, "use `goalrl::learn::env` (one path per module)";
    goal => learn::goal, "use `goalrl::learn::goal` (one path per module)";
    metrics => learn::metrics, "use `goalrl::learn::metrics` (one path per module)";
    reward => learn::reward, "use `goalrl::learn::reward` (one path per module)";
    space => learn::space, "use `goalrl::learn::space` (one path per module)";
    trial => learn::trial, "use `goalrl::learn::trial` (one path per module)";
    compound => learn::reward::compound, "use `goalrl::learn::reward::compound` (one path per module)";
    rulecheck => learn::reward::rulecheck, "use `goalrl::learn::reward::rulecheck` (one path per module)";
    generate => goals::generate, "use `goalrl::goals::generate` (one path per module)";
    opportunity => goals::opportunity, "use `goalrl::goals::opportunity` (one path per module)";
    regions => goals::regions, "use `goalrl::goals::regions` (one path per module)";
    relate => goals::relate, "use `goalrl::goals::relate` (one path per module)";
    rulegen => goals::rulegen, "use `goalrl::goals::rulegen` (one path per module)";
    sart => goals::sart, "use `goalrl::goals::sart` (one path per module)";
}
