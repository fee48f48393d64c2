//! The simulator's tests, one binary (none are inside the library: README, "Architecture"). A
//! module named after a source module tests it (`broad`: `src/broad.rs`); `walks` tests
//! containment and determinism over long random walks. Run one alone with
//! `cargo test --release -p goalrl-sim --test integration <module>::`.

mod arena;
mod broad;
mod geometry;
mod input;
mod memo;
mod params;
mod sim;
mod walks;
