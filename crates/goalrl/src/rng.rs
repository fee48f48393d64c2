//! The project's random generator and seed derivation.
//!
//! Every function that samples takes a generator explicitly; there is no global randomness. The
//! generator is xoshiro256++ (`rand_xoshiro`), pinned by version and checked by a golden-value
//! test, because `rand::rngs::StdRng` is documented as not reproducible across versions.
//! Seeds for parallel work are derived from the experiment's seed and the work item's
//! coordinates with SplitMix64 mixing, so that results do not depend on scheduling.

use rand::SeedableRng;

/// The generator used everywhere in goalrl.
pub type Rng = rand_xoshiro::Xoshiro256PlusPlus;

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

/// A uniform integer in `0..n` (`n > 0`), unbiased: Lemire's multiply-shift with rejection
/// ("Fast random integer generation in an interval", ACM TOMACS 2019). Hand-rolled because it is
/// the planning loop's inner draw (two per planning update): measured with
/// `cargo bench -p goalrl --bench learn`, replacing `rand`'s `random_range` with it took a
/// 25,000-step trial from ~16.0 ms to the figure in `docs/PERFORMANCE.md`.
#[inline]
pub fn below(rng: &mut Rng, n: u32) -> u32 {
    use rand::Rng as _;
    debug_assert!(n > 0);
    let mut m = rng.next_u32() as u64 * n as u64;
    if (m as u32) < n {
        let t = n.wrapping_neg() % n; // (2^32 − n) mod n
        while (m as u32) < t {
            m = rng.next_u32() as u64 * n as u64;
        }
    }
    (m >> 32) as u32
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
    fn derived_seeds_differ_by_coordinate() {
        assert_ne!(derive_seed(1, &[0, 1]), derive_seed(1, &[1, 0]));
        assert_ne!(derive_seed(1, &[0]), derive_seed(2, &[0]));
    }
}
