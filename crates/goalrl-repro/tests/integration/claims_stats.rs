//! Tests of `goalrl_repro::claims::stats` (`crates/goalrl-repro/src/claims/stats.rs`).

use goalrl_repro::claims::stats::*;

#[test]
fn mid_ranks_share_their_mean() {
    assert_eq!(midranks(&[10.0, 30.0, 20.0, 20.0]), [1.0, 4.0, 2.5, 2.5]);
    assert_eq!(tie_groups(&[1.0, 2.0, 2.0, 3.0, 3.0, 3.0]), [1, 2, 3]);
    assert_eq!(choose(5, 2), 10.0);
    assert_eq!(choose(10, 0), 1.0);
    assert!((mann_whitney_min_p(3, 8) - 1.0 / 165.0).abs() < 1e-15);
}

#[test]
fn mann_whitney_is_exact_on_hand_counted_examples() {
    // Complete separation, 3 above 2: U = 6, p = 1 / C(5, 2) = 0.1.
    let t = mann_whitney(&[3.0, 4.0, 5.0], &[1.0, 2.0]).unwrap();
    assert_eq!((t.u, t.exact), (6.0, true));
    assert!((t.p - 0.1).abs() < 1e-12, "{t:?}");
    // Ranks of x are 2, 4, 5 (sum 11, U = 5); of the 10 rank subsets of size 3, {3,4,5} and
    // {2,4,5} reach 11: p = 0.2 (scipy.stats.mannwhitneyu, method="exact": U 5, p 0.2).
    let t = mann_whitney(&[1.5, 3.0, 4.0], &[1.0, 2.0]).unwrap();
    assert_eq!(t.u, 5.0);
    assert!((t.p - 0.2).abs() < 1e-12, "{t:?}");
    // Ties: values 1, 2, 2, 2, 3 have mid-ranks 1, 3, 3, 3, 5; x = {2, 2, 3} has U = 4 + ½·2
    // = 5 and rank sum 11, reached by 3 of the 10 subsets: p = 0.3.
    let t = mann_whitney(&[2.0, 2.0, 3.0], &[1.0, 2.0]).unwrap();
    assert_eq!(t.u, 5.0);
    assert!((t.p - 0.3).abs() < 1e-12, "{t:?}");
    // The other way round the evidence is weak; nothing to compare is no test.
    assert!(mann_whitney(&[1.0, 2.0], &[3.0, 4.0, 5.0]).unwrap().p > 0.9);
    assert!(mann_whitney(&[], &[1.0]).is_none());
}

#[test]
fn the_normal_approximation_agrees_with_the_exact_count_where_both_apply() {
    // 40 values against 40, shifted by 3: counted exactly (n = 80 = EXACT_MAX); 41 against
    // 41 (just above it) by the approximation: the two p-values are close.
    let x: Vec<f64> = (0..40).map(|i| i as f64 + 3.0).collect();
    let y: Vec<f64> = (0..40).map(|i| i as f64).collect();
    let exact = mann_whitney(&x, &y).unwrap();
    assert!(exact.exact);
    let x2: Vec<f64> = (0..41).map(|i| i as f64 + 3.0).collect();
    let y2: Vec<f64> = (0..41).map(|i| i as f64).collect();
    let approx = mann_whitney(&x2, &y2).unwrap();
    assert!(!approx.exact);
    assert!((exact.p - approx.p).abs() < 0.03, "{exact:?} {approx:?}");
}

#[test]
fn kendall_matches_hand_computations_with_and_without_ties() {
    // One discordant pair of six: S = 4, τ = 4/6, Var(S) = 4·3·13/18.
    let k = kendall(&[1.0, 2.0, 3.0, 4.0], &[1.0, 3.0, 2.0, 4.0]).unwrap();
    assert_eq!(k.s, 4.0);
    assert!((k.tau_b - 2.0 / 3.0).abs() < 1e-12);
    assert!((k.var_s - 156.0 / 18.0).abs() < 1e-12);
    // A tie in each: S = 4, τ-b = 4/√(5·5) = 0.8 (scipy.stats.kendalltau: 0.8), Var(S) =
    // (156 − 18 − 18)/18 + 0 + (2·2)/(2·4·3) = 6.8333.
    let k = kendall(&[1.0, 2.0, 2.0, 3.0], &[1.0, 2.0, 3.0, 3.0]).unwrap();
    assert_eq!(k.s, 4.0);
    assert!((k.tau_b - 0.8).abs() < 1e-12);
    assert!((k.var_s - (120.0 / 18.0 + 4.0 / 24.0)).abs() < 1e-12, "{}", k.var_s);
    // Perfect order of 10: S = 45, z = 44/√125 = 3.94, p ≈ 4.1e-5.
    let v: Vec<f64> = (0..10).map(f64::from).collect();
    let k = kendall(&v, &v).unwrap();
    assert_eq!((k.s, k.tau_b, k.var_s), (45.0, 1.0, 125.0));
    let p = upper_p(k.s, k.var_s);
    assert!((p - 4.12e-5).abs() < 2e-6, "{p}");
    assert!(upper_p(-45.0, 125.0) > 0.99);
    assert_eq!(kendall(&[1.0, 1.0], &[1.0, 2.0]).unwrap().tau_b, 0.0);
    assert!(kendall(&[1.0], &[1.0]).is_none());
}

#[test]
fn the_sign_test_is_a_binomial_tail() {
    // Three of four nonzero differences positive: P(X ≥ 3 | 4, ½) = 5/16.
    let t = SignTest::of(&[1.0, 2.0, 3.0, -1.0, 0.0]);
    assert_eq!((t.positive, t.negative), (3, 1));
    assert!((t.p() - 5.0 / 16.0).abs() < 1e-15);
    assert!((SignTest::of(&[1.0; 6]).p() - 1.0 / 64.0).abs() < 1e-15);
    assert_eq!(SignTest::of(&[0.0]).p(), 1.0);
    assert_eq!(SignTest::min_p(5), 1.0 / 32.0);
}
