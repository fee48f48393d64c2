//! Tests of `goalrl::check` (`crates/goalrl/src/check/mod.rs`).

use goalrl::check::*;

#[test]
fn the_maze_passes_its_own_checker() {
    check_env(&DynaMaze::new(), 500).unwrap();
}
