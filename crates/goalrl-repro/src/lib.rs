//! # goalrl-repro
//!
//! The reproduction of Dhakan, Merrick, Rano and Siddique, "Intrinsic Rewards for Maintenance,
//! Approach, Avoidance and Achievement Goal Types", as a library over [`goalrl`]:
//!
//! - [`builtin`] — the registry of built-in names (arenas, spaces, action sets, catalogs,
//!   rule sets, experiments) that every loader and message reads;
//! - [`experiment`] — experiments as data (TOML): rows of goals or rule sets, their arenas,
//!   learners, budgets, the paper's printed values and the figures to draw; the built-in ones
//!   reproduce Tables 1–5;
//! - [`validate`] — compiling an experiment file, every field checked before any work starts;
//! - [`runner`] — every trial of every row (and its random-policy baseline) on rayon, resumed
//!   from the [`journal`];
//! - [`results`] — `results.json`: metrics, verdicts against the paper and the baseline
//!   ([`agreement`]);
//! - [`claims`] — the paper's qualitative claims (Sections 3–6), each tested on the run's
//!   results with a stated statistic: supported, not supported, or not testable here;
//! - [`figures`] — what each figure draws, computed from the trials;
//! - [`prose`] — the experiment files' discussions as templates filled from the results;
//! - [`replay`] — one trial re-run step by step and recorded (pose, sensors, action, reward)
//!   for an animated replay;
//! - [`pipeline`] — all of it as one call: [`reproduce`] the paper, or [`run`] any experiments;
//! - [`sweep`] — grids and lists of changes to an experiment, run locally, in shards, or as
//!   batches in other processes (the Python package's Ray backend), with the same results;
//! - [`allgoal`] — beyond the paper (its Section 6.2): the comparison of goal-selection
//!   strategies for all-goal learning against the paper's one-goal-per-trial protocol;
//! - [`files`] — reading what a run finds in its output folder (the journal, `results.json`,
//!   a shard's manifest): regular files only, never blocking, bounded in size;
//! - [`outputs`] — the files a run writes, named before it starts so that two experiments
//!   cannot clash.
//!
//! This crate knows nothing of command lines, progress bars or drawing: the `goalrl` CLI (and
//! the Python package) call it and render what it returns.

#![warn(missing_docs)]

pub mod agreement;
pub mod allgoal;
pub mod builtin;
pub mod claims;
pub mod experiment;
pub mod figures;
pub mod files;
pub mod journal;
pub mod outputs;
pub mod pipeline;
pub mod prose;
pub mod replay;
pub mod results;
pub mod runner;
pub mod spaces;
pub mod sweep;
pub mod validate;

pub use goalrl::{Error, Result};

/// This build's id: a hash of the sources and built-in data of `goalrl-sim`, `goalrl` and this
/// crate, and of the dependencies' versions (`Cargo.lock`), set by `build.rs`. Builds with the
/// same id compute the same trials; a distributed sweep's driver and workers must agree on it
/// ([`sweep::remote`]).
pub const BUILD_ID: &str = env!("GOALRL_BUILD_ID");
pub use pipeline::{reproduce, run, RunOutput, RunParams};

/// The README's Rust examples, compiled and run as doctests (`cargo test`), so that the
/// "use it as a library" section stays true (here, where all three library crates are in
/// reach).
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
