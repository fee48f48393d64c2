//! The reproduction library's tests, one binary (none are inside the library: README,
//! "Architecture"). A module named after a source module tests it (`sweep_shard`:
//! `src/sweep/shard.rs`); `shipped` and `allgoal_compare` test across modules. Run one alone with
//! `cargo test --release -p goalrl-repro --test integration <module>::`.

mod agreement;
mod allgoal_compare;
mod builtin;
mod claims;
mod claims_stats;
mod experiment;
mod figures;
mod files;
mod journal;
mod outputs;
mod pipeline;
mod prose;
mod replay;
mod runner;
mod shipped;
mod sweep;
mod sweep_remote;
mod sweep_shard;
mod validate;
