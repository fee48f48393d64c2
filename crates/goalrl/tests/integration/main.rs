//! The learning core's integration tests, one binary: each module is one area, run alone with
//! `cargo test --release -p goalrl --test integration <module>::`.

mod allgoal;
mod learning;
mod planner_oracle;
