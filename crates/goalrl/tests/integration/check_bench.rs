//! Tests of `goalrl::check::bench` (`crates/goalrl/src/check/bench.rs`).

use goalrl::check::bench::*;
use goalrl_sim::Simulator;
use goalrl_sim::{Arena, EpuckParams};

#[test]
fn the_workload_counts_what_it_did_and_repeats_itself() {
    let sim = Simulator::new(Arena::preset("open-5m").unwrap(), EpuckParams::default()).unwrap();
    let mut b = LearnBench::new(sim, 2_000).unwrap();
    let c = b.run(2);
    assert_eq!((c.trials, c.steps, c.planning_steps), (2, 4_000, 25));
    assert_eq!(c.q_updates, 4_000 * 26, "one real and 25 planning updates a step");
    assert!(c.states_seen > 20 && c.successes > 0, "{c:?}");
    assert_eq!(b.run(2), c, "every call does the same work");
}
