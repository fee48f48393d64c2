//! The reproduction library's integration tests, one binary: each module is one area, run alone
//! with `cargo test --release -p goalrl-repro --test integration <module>::`.

mod allgoal_compare;
mod shipped;
