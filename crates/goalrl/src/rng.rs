//! The project's random generator and seed derivation.
//!
//! Every function that samples takes a generator explicitly; there is no global randomness. The
//! generator is xoshiro256++ (`rand_xoshiro`), pinned by version and checked by a golden-value
//! test, because `rand::rngs::StdRng` is documented as not reproducible across versions.
//! Seeds for parallel work are derived from the experiment's seed and the work item's
//! coordinates with SplitMix64 mixing, so that results do not depend on scheduling.
//!
//! There is one generator type in the project, defined by the lowest layer:
//! [`goalrl_sim::SimRng`]. [`Rng`] is the same type under the name the learning layer uses, so
//! that one generator can drive the simulator's noise, the agent and the planner in turn.
//!
//! Uniform integers are drawn with Lemire's multiply-shift ([`lemire`], [`below`]): one
//! implementation, used by the planner (which splits one 64-bit draw into two 32-bit ones) and
//! by everything that draws one integer at a time.

use rand::SeedableRng;

/// The generator used everywhere in goalrl: the simulator's [`goalrl_sim::SimRng`]
/// (xoshiro256++), the same type under a second name — not a second generator.
pub type Rng = goalrl_sim::SimRng;

/// SplitMix64's finaliser: a bijective 64-bit mix.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A seed derived from a base seed and a path of coordinates (experiment, goal, trial, …).
pub fn derive_seed(base: u64, path: &[u64]) -> u64 {
    path.iter().fold(mix64(base), |h, &p| mix64(h ^ mix64(p)))
}

/// A seed derived from a string (an experiment or goal id), stable across platforms.
pub fn hash_str(s: &str) -> u64 {
    // FNV-1a, then mixed.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01B3);
    }
    mix64(h)
}

/// Lemire's multiply-shift of one 32-bit draw `x` into `0..n` (`n > 0`): `⌊x·n / 2³²⌋`, or
/// `None` when the low word of `x·n` is below `(2³² − n) mod n` — the rejection zone, of
/// probability below `n / 2³²` — so that the accepted results are exactly uniform (Lemire, "Fast
/// random integer generation in an interval", ACM TOMACS 2019). The remainder is only computed
/// when the low word is below `n`, which is rare.
#[inline(always)]
pub fn lemire(x: u32, n: u32) -> Option<u32> {
    let m = x as u64 * n as u64;
    if (m as u32) < n && (m as u32) < n.wrapping_neg() % n {
        return None;
    }
    Some((m >> 32) as u32)
}

/// A uniform integer in `0..n` (`n > 0`), unbiased: [`lemire`] on fresh 32-bit draws until one
/// is accepted. Hand-rolled because it is the planning loop's inner draw (two per planning
/// update): measured with `cargo bench -p goalrl-bench --bench learn`, replacing `rand`'s
/// `random_range` with it took a 25,000-step trial from ~16.0 ms to the figure in
/// `docs/PERFORMANCE.md`.
#[inline]
pub fn below(rng: &mut Rng, n: u32) -> u32 {
    use rand::Rng as _;
    debug_assert!(n > 0);
    loop {
        if let Some(k) = lemire(rng.next_u32(), n) {
            return k;
        }
    }
}

/// A generator seeded from `seed`.
pub fn rng(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng as _;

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
}
