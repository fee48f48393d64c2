//! The learning core's tests, one binary (none are inside the library: README, "Architecture").
//! A module named after a source module tests it (`learn_model`: `src/learn/model.rs`); the
//! others (`learning`, `allgoal`, `planner_oracle`) test across modules. Run one alone with
//! `cargo test --release -p goalrl --test integration <module>::`.

mod allgoal;
mod builtin;
mod check;
mod check_bench;
mod error;
mod goals_generate;
mod goals_opportunity;
mod goals_regions;
mod goals_relate;
mod goals_rulegen;
mod goals_sart;
mod learn_agent;
mod learn_dynaq;
mod learn_env;
mod learn_goal;
mod learn_metrics;
mod learn_model;
mod learn_reward;
mod learn_reward_compound;
mod learn_reward_rulecheck;
mod learn_space;
mod learn_space_binning;
mod learn_trial;
mod learning;
mod names;
mod planner_oracle;
mod rng;
