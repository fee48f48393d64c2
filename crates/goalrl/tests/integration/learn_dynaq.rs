//! Tests of `goalrl::learn::dynaq` (`crates/goalrl/src/learn/dynaq.rs`).

use goalrl::learn::dynaq::*;

#[test]
fn a_row_holding_nan_still_gives_an_action() {
    // Before: `greedy` found no action equal to the NaN maximum and panicked.
    let mut agent = DynaQ::new(DynaQParams::default(), 10, 5).unwrap();
    let mut rng = goalrl::rng::rng(1);
    let id = agent.id(3);
    agent.q[id as usize * 5..id as usize * 5 + 5].copy_from_slice(&[f32::NAN, 0.5, f32::NAN, 0.1, 0.0]);
    assert_eq!(agent.best_action(3, &mut rng), 1);
    agent.q[id as usize * 5..id as usize * 5 + 5].fill(f32::NAN);
    assert!(agent.best_action(3, &mut rng) < 5);
}

#[test]
fn epsilon_schedules() {
    let l = Epsilon::Linear {
        start: 0.15,
        end: 0.0,
        steps: None,
    };
    assert_eq!(l.at(0, 100), 0.15);
    assert!((l.at(50, 100) - 0.075).abs() < 1e-12);
    assert_eq!(l.at(100, 100), 0.0);
    let l = Epsilon::Linear {
        start: 1.0,
        end: 0.5,
        steps: Some(10),
    };
    assert_eq!(l.at(20, 100), 0.5);
    assert_eq!(Epsilon::Constant { value: 0.1 }.at(7, 9), 0.1);
}

#[test]
fn one_update_follows_equation_6_8() {
    let p = DynaQParams {
        planning_steps: 0,
        alpha: 0.5,
        gamma: 0.9,
        ..Default::default()
    };
    let mut a = DynaQ::new(p, 4, 2).unwrap();
    let mut rng = goalrl::rng::rng(1);
    a.learn(0, 1, 1.0, 1, false, &mut rng);
    assert!((a.q(0, 1) - 0.5).abs() < 1e-7); // 0 + 0.5 (1 + 0.9·0 − 0)
    a.learn(1, 0, 2.0, 0, false, &mut rng);
    // 0 + 0.5 (2 + 0.9·0.5 − 0) = 1.225
    assert!((a.q(1, 0) - 1.225).abs() < 1e-6);
    a.learn(0, 0, -1.0, 3, true, &mut rng);
    assert!((a.q(0, 0) + 0.5).abs() < 1e-7, "terminal: no bootstrap");
    assert_eq!(a.updates(), 3);
}

#[test]
fn planning_replays_the_model() {
    // A two-state loop with reward 1: with planning, values grow without new real steps.
    let p = DynaQParams {
        planning_steps: 50,
        ..Default::default()
    };
    let mut a = DynaQ::new(p, 2, 1).unwrap();
    let mut rng = goalrl::rng::rng(2);
    a.learn(0, 0, 1.0, 1, false, &mut rng);
    a.learn(1, 0, 1.0, 0, false, &mut rng);
    assert!(a.q(0, 0) > 1.0 && a.q(1, 0) > 1.0);
    assert_eq!(a.updates(), 2 + 100);
}

#[test]
fn ties_break_at_random_and_uniformly() {
    let mut a = DynaQ::new(DynaQParams::default(), 1, 4).unwrap();
    let mut rng = goalrl::rng::rng(3);
    let mut counts = [0; 4];
    for _ in 0..4000 {
        counts[a.best_action(0, &mut rng)] += 1;
    }
    assert!(counts.iter().all(|&c| (800..1200).contains(&c)), "{counts:?}");
}

#[test]
fn a_huge_space_uses_the_sparse_map() {
    let mut a = DynaQ::new(DynaQParams::default(), u64::MAX, 3).unwrap();
    let mut rng = goalrl::rng::rng(4);
    a.learn(u64::MAX - 5, 2, 1.0, 1 << 40, false, &mut rng);
    assert!(a.q(u64::MAX - 5, 2) > 0.0);
    assert_eq!(a.states_seen(), 2);
    a.reset();
    assert_eq!(a.states_seen(), 0);
    assert_eq!(a.q(u64::MAX - 5, 2), 0.0);
}

#[test]
fn bad_parameters_are_refused() {
    let e = DynaQ::new(
        DynaQParams {
            alpha: 0.0,
            ..Default::default()
        },
        4,
        2,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("learner.alpha"), "{e}");
    let e = DynaQ::new(
        DynaQParams {
            epsilon: Epsilon::Constant { value: 2.0 },
            ..Default::default()
        },
        4,
        2,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("learner.epsilon"), "{e}");
}
