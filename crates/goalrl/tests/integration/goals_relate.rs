//! Tests of `goalrl::goals::relate` (`crates/goalrl/src/goals/relate.rs`).

use goalrl::goals::relate::*;
use goalrl::learn::goal::Catalog;
use goalrl::learn::reward::{GoalType, RewardParams};

fn bits(s: &str) -> Bits {
    let mut b = Bits::new(s.len());
    for (t, c) in s.chars().enumerate() {
        if c == '1' {
            b.set(t);
        }
    }
    b
}

#[test]
fn the_horizon_marks_the_steps_before_each_rewarded_one() {
    let b = bits("0000100001");
    let w = b.within(2);
    let s: String = (0..w.len()).map(|t| if w.get(t) { '1' } else { '0' }).collect();
    assert_eq!(s, "0011000110");
    assert_eq!(bits("1").within(3).count(), 0);
}

/// A hand-built sequence of 1,000 steps in blocks of 10: `a` is rewarded at the block's
/// step 1, `b` at step 3 (always 2 after `a`), `c` at step 1 of odd blocks only and `d` at
/// steps 5–9 of every block, `e` at step 1 of the even blocks (never with `c`).
fn sequence() -> Vec<Bits> {
    let n = 1000;
    let mut v = vec![Bits::new(n); 5];
    for blk in 0..n / 10 {
        let t0 = blk * 10;
        v[0].set(t0 + 1);
        v[1].set(t0 + 3);
        if blk % 2 == 1 {
            v[2].set(t0 + 1);
        } else {
            v[4].set(t0 + 1);
        }
        for u in 5..10 {
            v[3].set(t0 + u);
        }
    }
    v
}

#[test]
fn relations_on_a_hand_built_sequence() {
    let p = RelateParams {
        k: 3,
        lift: 1.5,
        min_count: 20,
    };
    let v = sequence();
    let rel = relate(&v, &p).unwrap();
    let get = |a: usize, b: usize| *rel.iter().find(|r| r.a == a && r.b == b).unwrap();
    // a → b: b always follows within 3, against 3 of every 10 steps on average: f = 10/3.
    let ab = get(0, 1);
    assert_eq!(ab.n_ab, 0);
    assert!((ab.follows_ab - 10.0 / 3.0).abs() < 0.05, "{ab:?}");
    assert_eq!(ab.excludes_ab, 1.0);
    assert_eq!(ab.verdict, Verdict::Complementary);
    // a and c are rewarded together on every c step: c(a,c) = P(c)/(P(a)P(c)) = 1/P(a) = 10.
    let ac = get(0, 2);
    assert!((ac.together - 10.0).abs() < 0.2, "{ac:?}");
    assert!((ac.excludes_ab - 0.5).abs() < 0.01 && ac.excludes_ba == 0.0, "{ac:?}");
    assert_eq!(ac.verdict, Verdict::Complementary);
    // c and e never together, and neither leads to the other within 3 steps (the next is
    // 10 steps away): conflicting.
    let ce = get(2, 4);
    assert_eq!(ce.n_ab, 0);
    assert_eq!(ce.follows_ab, 0.0);
    assert_eq!(ce.verdict, Verdict::Conflicting);
    // a and d: never together (d at 5-9, a at 1), but d at 8 and 9 are followed by a at 11
    // within 3: f(d→a) = (2/5) / (3/10) = 4/3, f(a→d) = 0 (d comes 4 steps after a): neither
    // complementary (< 1.5) nor conflicting (> 1/1.5): independent.
    let ad = get(0, 3);
    assert!((ad.follows_ba - 4.0 / 3.0).abs() < 0.02, "{ad:?}");
    assert_eq!(ad.follows_ab, 0.0);
    assert_eq!(ad.verdict, Verdict::Independent);
    // Too little evidence: independent whatever the ratios.
    let strict = RelateParams { min_count: 1000, ..p };
    assert!(relate(&v, &strict)
        .unwrap()
        .iter()
        .all(|r| r.verdict == Verdict::Independent));
}

#[test]
fn the_table_is_the_same_whatever_the_thread_count() {
    let v = sequence();
    let p = RelateParams::default();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let four = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap();
    let a = one.install(|| relate(&v, &p).unwrap());
    let b = four.install(|| relate(&v, &p).unwrap());
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
}

#[test]
fn shared_distance_series_give_the_bits_of_judging_each_transition() {
    use goalrl::learn::reward::RewardOn;
    use rand::RngExt;
    let catalogs = [
        Catalog::load("section5-goals").unwrap(),
        Catalog::load("section5-events").unwrap(),
    ];
    let space = catalogs[0].state_space();
    let mut rng = goalrl::rng::rng(7);
    // Random states with long runs of repeats, so that distances below rho, rising and
    // falling, and unchanged states (events) all occur.
    let mut states = Vec::new();
    let mut s: Vec<f64> = vec![0.0; space.len()];
    for t in 0..3_000 {
        if t % 3 == 0 {
            let i = rng.random_range(0..space.len());
            s[i] = rng.random_range(-1.5..1.5);
        }
        states.extend_from_slice(&s);
    }
    for on in [RewardOn::LearningState, RewardOn::StateVector] {
        let params = RewardParams {
            on,
            ..RewardParams::default()
        };
        let cands = candidates(&catalogs, &params).unwrap();
        assert!(cands.iter().any(|c| c.ty == GoalType::Achievement));
        let fast = rewarded(&cands, &states, &space);
        let dim = space.len();
        let mut rewarded_somewhere = 0;
        for (c, bits) in cands.iter().zip(&fast) {
            for t in 1..states.len() / dim {
                let (prev, cur) = (&states[(t - 1) * dim..t * dim], &states[t * dim..(t + 1) * dim]);
                assert_eq!(
                    bits.get(t),
                    c.reward.judge(prev, cur).success,
                    "{} at step {t}",
                    c.label()
                );
            }
            rewarded_somewhere += usize::from(bits.count() > 0);
        }
        assert!(rewarded_somewhere >= 3, "{rewarded_somewhere} candidates rewarded");
    }
}

#[test]
fn bad_parameters_name_the_field() {
    let p = RelateParams {
        lift: 1.0,
        ..RelateParams::default()
    };
    assert!(p.validate("f").unwrap_err().to_string().contains("relate.lift"));
}
