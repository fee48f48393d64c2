//! # goalrl
//!
//! Open-ended reinforcement learning with task-independent rewards, after Dhakan, Merrick, Rano
//! and Siddique, "Intrinsic Rewards for Maintenance, Approach, Avoidance and Achievement Goal
//! Types". The pipeline:
//!
//! 1. **experience** — a robot moves at random; states and events are recorded;
//! 2. **goals** — clustering turns them into goals ([`goal`]);
//! 3. **reward** — a goal and its type give a reward function ([`reward`]), or if-then rules
//!    combine several ([`compound`]);
//! 4. **learning** — tabular Dyna-Q ([`dynaq`]), or any [`Agent`] of one's own ([`agent`]), in
//!    trials ([`trial`]);
//! 5. **measurement** — metrics M1–M7 ([`metrics`]).
//!
//! ```
//! use goalrl::{env::{ActionSet, EpuckEnv}, goal::Catalog, reward::{GoalType, Primitive, RewardParams}};
//! use goalrl::{dynaq::{DynaQ, DynaQParams}, space::StateSpace, trial::run_trial};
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
pub mod rng;

// Short paths for the modules of the layers (`goalrl::reward` is `goalrl::learn::reward`).
#[doc(no_inline)]
pub use goals::{generate, opportunity, regions, relate, rulegen, sart};
#[doc(no_inline)]
pub use learn::reward::{compound, rulecheck};
#[doc(no_inline)]
pub use learn::{agent, allgoal, dynaq, env, goal, metrics, reward, space, trial};

pub use agent::{Agent, RandomAgent};
pub use env::Environment;
pub use error::{Error, Result};
/// The `rand` crate the public signatures use (`rand::SeedableRng`, `rand::RngExt`, …), so that
/// a user's agent draws from [`Rng`] without depending on a matching `rand` version.
pub use rand;
pub use rng::Rng;

/// A file named in a file at `base`: relative paths are relative to that file's folder;
/// built-in names and absolute paths are left as they are.
pub fn resolve_path(base: Option<&std::path::Path>, name: &str, builtin: bool) -> String {
    match base {
        Some(b) if !builtin && std::path::Path::new(name).is_relative() => b.join(name).display().to_string(),
        _ => name.to_string(),
    }
}
