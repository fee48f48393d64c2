//! Tests of `goalrl_repro::agreement` (`crates/goalrl-repro/src/agreement.rs`).

use goalrl::learn::metrics::Metric;
use goalrl::learn::reward::GoalType;
use goalrl_repro::agreement::*;
use goalrl_repro::experiment::RewardKind;

#[test]
fn welch_matches_a_hand_computation() {
    // a: mean 5, var 2.5 (n 5); b: mean 3, var 2.5 (n 5): t = 2 / sqrt(1) = 2, df = 8.
    let a = [3.0, 4.0, 5.0, 6.0, 7.0];
    let b = [1.0, 2.0, 3.0, 4.0, 5.0];
    let w = welch("M1", &a, &b, true).unwrap();
    assert!((w.t - 2.0).abs() < 1e-12 && (w.df - 8.0).abs() < 1e-9, "{w:?}");
    // One-sided p for t = 2 with 8 d.o.f. is 0.0403 (standard tables).
    assert!((w.p - 0.0403).abs() < 5e-4, "{}", w.p);
    assert!(w.better);
    // The other way round it is not better; lower-is-better flips the sign.
    assert!(!welch("M1", &b, &a, true).unwrap().better);
    assert!(welch("contacts", &b, &a, false).unwrap().better);
    // Equal samples: p = 0.5, not better.
    let same = welch("M1", &a, &a, true).unwrap();
    assert!((same.p - 0.5).abs() < 1e-12 && !same.better);
}

#[test]
fn welch_handles_no_spread_and_too_few_trials() {
    let z = [0.0, 0.0, 0.0];
    assert!(!welch("M2", &z, &z, true).unwrap().better, "nothing beats nothing");
    assert!(welch("M2", &[1.0, 1.0], &z, true).unwrap().better);
    assert!(welch("M2", &[1.0], &z, true).is_none());
}

#[test]
fn a_number_matches_within_a_quarter_or_two_spreads() {
    assert!(matches(100.0, None, 125.0));
    assert!(!matches(100.0, None, 126.0));
    assert!(matches(100.0, Some(20.0), 139.0), "two sd of 20");
    assert!(!matches(100.0, Some(20.0), 141.0));
    assert!(matches(0.0, None, 0.0) && !matches(0.0, None, 0.5));
    let mut a = Agreement::default();
    a.number("M1", 10.0, None, 12.0);
    a.number("M1", 10.0, None, 20.0);
    a.number("M1", 0.0, None, 0.0);
    a.number("M2", 4.0, None, 2.0);
    let a = a.finish();
    assert_eq!(a.numbers, Count { agree: 2, of: 4 });
    assert!((a.median_ratio["M1"] - 1.6).abs() < 1e-12);
    let t = Agreement::total([&a, &a]);
    assert_eq!(t.numbers, Count { agree: 4, of: 8 });
    assert!((t.median_ratio["M1"] - 1.6).abs() < 1e-12);
}

#[test]
fn a_notable_difference_exceeds_the_spreads_ten_percent_and_two_units() {
    assert!(notable(37.0, Some(8.0), 80.0, 10.0));
    assert!(
        !notable(37.0, Some(8.0), 50.0, 10.0),
        "within twice the combined spread"
    );
    assert!(!notable(1.0, None, 2.5, 0.0), "less than 2 units");
    assert!(!notable(1000.0, None, 1050.0, 0.0), "within 10%");
}

#[test]
fn the_reading_follows_the_papers_words() {
    let m = |v: f64| move |_: Metric| Some(v);
    assert_eq!(
        learned_by_reading(RewardKind::Goal(GoalType::Maintenance), 25_000, m(37.0)),
        Some(true)
    );
    assert_eq!(
        learned_by_reading(RewardKind::Goal(GoalType::Maintenance), 25_000, m(1.0)),
        Some(false)
    );
    assert_eq!(
        learned_by_reading(RewardKind::Goal(GoalType::Achievement), 25_000, m(250.0)),
        Some(true)
    );
    assert_eq!(
        learned_by_reading(RewardKind::Goal(GoalType::Achievement), 25_000, m(249.0)),
        Some(false)
    );
    assert_eq!(
        learned_by_reading(RewardKind::Goal(GoalType::Approach), 25_000, m(33.0)),
        Some(true)
    );
    assert_eq!(
        learned_by_reading(RewardKind::Goal(GoalType::Approach), 25_000, |_| None),
        None
    );
    assert_eq!(judged_metric(RewardKind::Goal(GoalType::Avoidance)), Metric::M5);
}
