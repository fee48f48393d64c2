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

// The tests of this module: tests/integration/rng.rs.
