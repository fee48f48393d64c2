//! Tests of `goalrl::rng` (`crates/goalrl/src/rng.rs`).

use goalrl::rng::*;
use rand::Rng as _;
use rand::SeedableRng;

#[test]
fn the_pinned_generator_gives_its_golden_values() {
    // If this fails, the generator changed and every seeded result with it.
    let mut r = rng(42);
    let got: Vec<u64> = (0..3).map(|_| r.next_u64()).collect();
    assert_eq!(got, GOLDEN);
    assert_eq!(derive_seed(1, &[2, 3]), GOLDEN_DERIVED);
    assert_eq!(hash_str("table1-maintenance"), GOLDEN_HASH);
}

const GOLDEN: [u64; 3] = [15021278609987233951, 5881210131331364753, 18149643915985481100];
const GOLDEN_DERIVED: u64 = 105800997263431414;
const GOLDEN_HASH: u64 = 15614571091452954237;

#[test]
fn below_is_in_range_and_uniform() {
    let mut r = rng(5);
    let mut counts = [0u32; 7];
    for _ in 0..70_000 {
        counts[below(&mut r, 7) as usize] += 1;
    }
    assert!(counts.iter().all(|&c| (9_500..10_500).contains(&c)), "{counts:?}");
    assert_eq!(below(&mut r, 1), 0);
}

#[test]
fn below_is_lemire_on_fresh_draws() {
    // `below` consumes one 32-bit draw per attempt and returns the first accepted one, so it
    // and a hand loop over `lemire` agree draw for draw, also for an `n` whose rejection zone
    // is large (n = 3·2³⁰: a quarter of the draws are rejected).
    for n in [1, 2, 3, 7, 25, 1 << 31, 3 << 30, u32::MAX] {
        let (mut a, mut b) = (rng(9), rng(9));
        for _ in 0..2_000 {
            let want = loop {
                if let Some(k) = lemire(b.next_u32(), n) {
                    break k;
                }
            };
            assert_eq!(below(&mut a, n), want, "n = {n}");
        }
        assert_eq!(a.next_u64(), b.next_u64(), "n = {n}: same number of draws");
    }
    // The rejection zone: for n = 3·2³⁰, x = 0 gives the low word 0 < 2³⁰ = (2³² − n) mod n.
    assert_eq!(lemire(0, 3 << 30), None);
    assert_eq!(lemire(u32::MAX, 7), Some(6));
    // One choice is never rejected (the planner's sample relies on it: learn::model).
    for x in [0, 1, 1 << 31, u32::MAX] {
        assert_eq!(lemire(x, 1), Some(0));
    }
}

#[test]
fn one_generator_under_two_names() {
    // `Rng` is the simulator's generator, not a copy of it: a value of one is a value of the
    // other, so one stream can drive the simulator and the learner.
    let r: goalrl_sim::SimRng = rng(3);
    let mut s: Rng = r;
    let mut t = <goalrl_sim::SimRng as SeedableRng>::seed_from_u64(3);
    assert_eq!(s.next_u64(), t.next_u64());
}

#[test]
fn derived_seeds_differ_by_coordinate() {
    assert_ne!(derive_seed(1, &[0, 1]), derive_seed(1, &[1, 0]));
    assert_ne!(derive_seed(1, &[0]), derive_seed(2, &[0]));
}
