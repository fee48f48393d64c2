//! Tests of `goalrl::learn::trial` (`crates/goalrl/src/learn/trial.rs`).

use goalrl::learn::agent::RandomAgent;
use goalrl::learn::env::{ActionSet, EpuckEnv};
use goalrl::learn::reward::{GoalType, Primitive, RewardOn, RewardParams};
use goalrl::learn::reward::{Outcome, RewardFunction};
use goalrl::learn::space::StateSpace;
use goalrl::learn::trial::*;
use goalrl_sim::{Arena, EpuckParams, Simulator};

#[test]
fn a_curve_sums_whole_windows_and_then_the_rest() {
    // Rewards 1, 2, …, 10 in windows of 3: 1+2+3, 4+5+6, 7+8+9, then the partial 10.
    for (steps, want) in [
        (10, vec![6.0, 15.0, 24.0, 10.0]),
        (9, vec![6.0, 15.0, 24.0]),
        (0, vec![]),
    ] {
        let mut sc = Score::new(steps, 3);
        for t in 0..steps {
            sc.push(&Outcome {
                reward: (t + 1) as f64,
                success: false,
                within: false,
            });
        }
        assert_eq!(sc.finish(0).curve, want, "{steps} steps");
    }
}

#[test]
fn one_walk_scored_for_many_rewards_is_each_rewards_own_trial() {
    let space = StateSpace::section4();
    let sim = Simulator::new(Arena::preset("small-25cm").unwrap(), EpuckParams::default()).unwrap();
    let env0 = EpuckEnv::new(sim, space.clone(), ActionSet::section4(), 4).unwrap();
    let g = vec![0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let sv = RewardParams {
        on: RewardOn::StateVector,
        ..RewardParams::default()
    };
    let rewards = [
        Primitive::new(GoalType::Maintenance, g.clone(), RewardParams::default(), &space).unwrap(),
        Primitive::new(GoalType::Approach, g.clone(), sv, &space).unwrap(),
        Primitive::new(GoalType::Achievement, vec![0.0; 9], RewardParams::default(), &space).unwrap(),
    ];
    let windows = [1_000, 300, 7];
    let scored: Vec<(&dyn RewardFunction, u64)> = rewards
        .iter()
        .zip(windows)
        .map(|(r, w)| (r as &dyn RewardFunction, w))
        .collect();
    let mut env = env0.clone();
    let mut steps_seen = 0;
    let walk = run_walk(
        &mut env,
        &scored,
        &mut RandomAgent::new(5),
        5_000,
        &mut goalrl::rng::rng(8),
        |_, _, o| {
            assert_eq!(o.len(), 3);
            steps_seen += 1;
        },
    );
    assert_eq!(steps_seen, 5_000);
    for (k, r) in rewards.iter().enumerate() {
        let mut e = env0.clone();
        let own = run_trial(
            &mut e,
            r,
            &mut RandomAgent::new(5),
            5_000,
            windows[k],
            &mut goalrl::rng::rng(8),
            |_, _, _| {},
        );
        assert_eq!(walk[k], own, "reward {k}");
        assert_eq!(e.robot(), env.robot());
    }
    assert!(walk[1].metrics.m2 > 0.0 && walk[2].metrics.m2 > 0.0, "{walk:?}");
    // States visited: more than one, at most one per step plus the start, and the same for
    // every reward scored on the walk.
    assert!(walk[0].states > 10 && walk[0].states <= 5_001, "{}", walk[0].states);
    assert!(walk.iter().all(|w| w.states == walk[0].states));
}
