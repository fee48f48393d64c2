//! The command line's integration tests, one binary (one link of the library and the binary's
//! dependencies instead of one per file): each module is one area, run alone with
//! `cargo test --release -p goalrl-cli --test integration <module>::`.

mod common;

mod allgoal_cli;
mod claims_cli;
mod cli;
mod fuzz;
mod hardening;
mod knobs;
mod prose;
mod replay_cli;
mod reproduce;
mod rules;
mod spaces;
mod sweep;
