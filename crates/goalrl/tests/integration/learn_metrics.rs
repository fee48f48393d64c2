//! Tests of `goalrl::learn::metrics` (`crates/goalrl/src/learn/metrics.rs`).

use goalrl::learn::metrics::*;

fn run(seq: &str) -> Metrics {
    let mut m = MetricsAccumulator::default();
    for c in seq.chars() {
        m.push(c == '1', c == 'w');
    }
    m.finish()
}

#[test]
fn hand_built_sequences() {
    // Periods: "11" (2), "1" (1), "111" (3) → J = 3, M1 = 2 long periods.
    let m = run("0110100111");
    assert_eq!(m.m2, 6.0);
    assert_eq!(m.periods, 3.0);
    assert_eq!(m.m1, 2.0);
    assert_eq!(m.m3, 2.0);
    assert_eq!(m.m4, 3.0);
    assert_eq!(m.m5, 60.0);
    assert_eq!(m.m6, 20.0);
    assert_eq!(m.consecutive_steps, 3.0); // the paper's literal formula: t = 3, 9, 10
                                          // A success at t = 1 opens a period.
    let m = run("1");
    assert_eq!((m.m1, m.m2, m.m3, m.m4), (0.0, 1.0, 1.0, 1.0));
    // No success: M3 is 0, not NaN.
    let m = run("0000ww");
    assert_eq!((m.m1, m.m2, m.m3, m.m4, m.m7), (0.0, 0.0, 0.0, 0.0, 2.0));
    // All successes: one period as long as the trial.
    let m = run(&"1".repeat(25_000));
    assert_eq!(
        (m.m1, m.m2, m.m3, m.m4, m.m5),
        (1.0, 25_000.0, 25_000.0, 25_000.0, 100.0)
    );
}

#[test]
fn m1_never_exceeds_the_number_of_periods() {
    let mut x = 12345u64;
    let mut acc = MetricsAccumulator::default();
    for _ in 0..10_000 {
        x = goalrl::rng::mix64(x);
        acc.push(x % 3 != 0, false);
    }
    let m = acc.finish();
    assert!(m.m1 <= m.periods && m.m1 <= m.consecutive_steps);
}

#[test]
fn summary_statistics() {
    let s = Summary::of(&[1.0, 2.0, 3.0, 4.0]);
    assert_eq!(s.mean, 2.5);
    assert!((s.sd - 1.2909944487).abs() < 1e-9);
    assert!((s.ci95 - 3.182 * 1.2909944487 / 2.0).abs() < 1e-9);
    assert_eq!(Summary::of(&[7.0]).sd, 0.0);
}
