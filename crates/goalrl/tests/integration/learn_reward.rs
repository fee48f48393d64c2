//! Tests of `goalrl::learn::reward` (`crates/goalrl/src/learn/reward/mod.rs`).

use goalrl::learn::reward::*;
use goalrl::learn::space::Attribute;
use goalrl::learn::space::{change, Binning, StateSpace};

/// A one-attribute space: distances are plain |x − g|.
fn line() -> StateSpace {
    StateSpace {
        name: "line".into(),
        attributes: vec![Attribute {
            name: "x".into(),
            binning: Binning::Uniform {
                min: -10.0,
                max: 10.0,
                bins: 20,
            },
            angle: false,
        }],
    }
}

/// The truth tables are written on the state vector, so that the values are exact.
fn sv() -> RewardParams {
    RewardParams {
        on: RewardOn::StateVector,
        ..Default::default()
    }
}

fn p(ty: GoalType) -> Primitive {
    Primitive::new(ty, vec![0.0], sv(), &line()).unwrap()
}

fn ok(r: &Primitive, prev: f64, cur: f64) -> bool {
    r.evaluate(&[prev], &[cur]).success
}

#[test]
fn maintenance_truth_table() {
    let r = p(GoalType::Maintenance);
    assert!(ok(&r, 5.0, 0.5));
    assert!(ok(&r, 5.0, 0.899));
    assert!(!ok(&r, 0.0, 0.9), "d = ρ is not maintained");
    assert!(!ok(&r, 0.0, 1.5));
    let o = r.evaluate(&[0.0], &[0.0]);
    assert_eq!((o.reward, o.within), (1.0, true));
    assert_eq!(r.evaluate(&[0.0], &[2.0]).reward, -1.0);
}

#[test]
fn approach_truth_table() {
    let r = p(GoalType::Approach);
    assert!(ok(&r, 3.0, 2.0), "closer and still outside ρ");
    assert!(!ok(&r, 2.0, 2.0), "equal distances do not approach");
    assert!(!ok(&r, 2.0, 3.0), "moving away");
    assert!(!ok(&r, 2.0, 0.9), "d = ρ: reached, not approaching");
    assert!(!ok(&r, 2.0, 0.5), "inside ρ is not an approach");
    assert!(ok(&r, 2.0, 0.91));
    assert!(ok(&r, -3.0, 1.0), "distance, not position, decreases");
}

#[test]
fn avoidance_truth_table_and_its_halves() {
    let r = p(GoalType::Avoidance);
    assert!(ok(&r, 2.0, 3.0));
    assert!(!ok(&r, 3.0, 3.0), "equal distances do not avoid");
    assert!(!ok(&r, 3.0, 2.0));
    assert!(!ok(&r, 0.9, 2.0), "d(S_t−1) = ρ: was at the goal");
    assert!(!ok(&r, 0.5, 2.0));
    assert!(ok(&r, 0.91, 2.0));
    assert!(r.evaluate(&[2.0], &[0.5]).within, "M7 counts d(S_t) < ρ");
    let m = p(GoalType::Avoidance).with_avoidance(AvoidanceMode::MovingAway);
    assert!(ok(&m, 0.5, 0.6));
    assert!(!ok(&m, 0.6, 0.6));
    let s = p(GoalType::Avoidance).with_avoidance(AvoidanceMode::StayingAway);
    assert!(ok(&s, 3.0, 2.0));
    assert!(!ok(&s, 3.0, 0.9));
    assert!(ok(&s, 3.0, 0.91));
}

#[test]
fn achievement_truth_table() {
    let r = Primitive::new(GoalType::Achievement, vec![1.0], sv(), &line()).unwrap();
    assert!(ok(&r, 5.0, 6.0), "event +1 regardless of where it starts");
    assert!(ok(&r, -2.0, -1.5));
    assert!(ok(&r, 0.0, 1.89));
    // The boundary, with a ρ and values exact in binary: d(E, G) = ρ is not achieved.
    let rp = RewardParams { rho: 0.5, ..sv() };
    let r = Primitive::new(GoalType::Achievement, vec![1.0], rp, &line()).unwrap();
    assert!(!ok(&r, 0.0, 1.5), "d(E, G) = ρ");
    assert!(!ok(&r, 2.0, 2.5));
    assert!(ok(&r, 2.0, 3.25));
    assert!(!ok(&r, 0.0, 0.0));
}

#[test]
fn on_the_learning_state_values_are_bin_centres() {
    // `line()` has bins of width 1 over [-10, 10]: 0.2 and 0.9 are both in [0, 1), centre 0.5.
    let lp = RewardParams::default();
    assert_eq!(lp.on, RewardOn::LearningState, "the documented default");
    let m = Primitive::new(GoalType::Maintenance, vec![1.3], lp.clone(), &line()).unwrap();
    assert!((m.distance_to(&[0.2]) - 0.8).abs() < 1e-12);
    assert!(m.evaluate(&[5.0], &[0.2]).success, "0.5 is within 0.9 of 1.3");
    // At the edge 1.0 the value belongs to the upper bin [1, 2), centre 1.5.
    assert!((m.distance_to(&[1.0]) - 0.2).abs() < 1e-12);
    assert!((m.distance_to(&[0.999_999]) - 0.8).abs() < 1e-12);
    // An event inside one bin is zero on the learning state (Section 4.4's "the values
    // returned are 0"), however large on the state vector.
    let a = Primitive::new(GoalType::Achievement, vec![1.0], lp.clone(), &line()).unwrap();
    assert!(!a.evaluate(&[0.05], &[0.95]).success, "E = 0 on the learning state");
    let a_sv = Primitive::new(GoalType::Achievement, vec![1.0], sv(), &line()).unwrap();
    assert!(a_sv.evaluate(&[0.05], &[0.95]).success, "E = 0.9 on the state vector");
    assert!(
        a.evaluate(&[0.95], &[1.05]).success,
        "a crossing of one edge is a change of one bin"
    );
    // Approach: moving within a bin does not approach.
    let ap = Primitive::new(GoalType::Approach, vec![5.0], lp, &line()).unwrap();
    assert!(!ap.evaluate(&[0.1], &[0.9]).success);
    assert!(ap.evaluate(&[0.9], &[1.1]).success);
}

#[test]
fn on_change_events_need_a_change() {
    let lp = RewardParams {
        events: EventSteps::OnChange,
        ..Default::default()
    };
    let a = Primitive::new(GoalType::Achievement, vec![0.3], lp, &line()).unwrap();
    assert!(
        !a.evaluate(&[0.2], &[0.7]).success,
        "same bin: no event, although d(0, 0.3) < ρ"
    );
    assert!(a.evaluate(&[0.7], &[1.2]).success, "one bin up: E = 1, within ρ of 0.3");
    let every = Primitive::new(GoalType::Achievement, vec![0.3], RewardParams::default(), &line()).unwrap();
    assert!(
        every.evaluate(&[0.2], &[0.7]).success,
        "as printed, E = 0 achieves a goal near 0"
    );
}

#[test]
fn free_attributes_do_not_count() {
    let s = StateSpace::section5();
    let mut g = vec![0.0; 11];
    g[0] = 1.0;
    g[1] = 1.0;
    let mut free = vec![true; 11];
    free[0] = false;
    free[1] = false;
    let m = Primitive::new(GoalType::Maintenance, g.clone(), RewardParams::default(), &s)
        .unwrap()
        .with_free(&free);
    assert_eq!(m.active(), &[0, 1]);
    let mut behind = g.clone();
    behind[6] = 1.0; // sRL
    assert!(m.evaluate(&g, &behind).success, "the sensors are free");
    let whole = Primitive::new(GoalType::Maintenance, g.clone(), RewardParams::default(), &s).unwrap();
    assert!(
        !whole.evaluate(&g, &behind).success,
        "d = 1 > ρ when the goal fixes sRL = 0"
    );
    let mut back = behind.clone();
    back[1] = 0.0;
    assert!(!m.evaluate(&g, &back).success, "a constrained attribute still counts");
}

#[test]
fn angle_aware_distance_wraps_theta() {
    let s = StateSpace::section4();
    let angles = s.angles();
    let mut a = [0.0; 9];
    let mut b = [0.0; 9];
    a[2] = 3.1;
    b[2] = -3.1;
    assert!((Distance::Euclidean.state(&a, &b, &angles) - 6.2).abs() < 1e-12);
    assert!((Distance::AngleAware.state(&a, &b, &angles) - (2.0 * std::f64::consts::PI - 6.2)).abs() < 1e-12);
    let zero = [0.0; 9];
    assert!(Distance::AngleAware.event(&a, &b, &zero, &angles) < 0.1);
    assert!((Distance::Manhattan.state(&[1.0, -2.0], &[0.0, 0.0], &[false; 2]) - 3.0).abs() < 1e-12);
    let w = Distance::Weighted {
        weights: vec![4.0, 0.0],
    };
    assert!((w.state(&[1.0, 5.0], &[0.0, 0.0], &[false; 2]) - 2.0).abs() < 1e-12);
}

#[test]
fn bad_parameters_are_refused_with_the_fix() {
    let bad = |rp: RewardParams| {
        Primitive::new(GoalType::Maintenance, vec![0.0], rp, &line())
            .unwrap_err()
            .to_string()
    };
    let e = bad(RewardParams {
        phi: 1.0,
        ..Default::default()
    });
    assert!(e.contains("reward.phi") && e.contains("phi < sigma"), "{e}");
    let e = bad(RewardParams {
        rho: -0.5,
        ..Default::default()
    });
    assert!(e.contains("reward.rho") && e.contains("> 0"), "{e}");
    let e = bad(RewardParams {
        sigma: f64::NAN,
        ..Default::default()
    });
    assert!(e.contains("reward.sigma") && e.contains("finite"), "{e}");
    let e = bad(RewardParams {
        distance: Distance::Weighted {
            weights: vec![1.0, 2.0],
        },
        ..Default::default()
    });
    assert!(e.contains("weights"), "{e}");
}

#[test]
fn distances_decided_once_are_the_per_attribute_ones_bit_for_bit() {
    // distance_to and event choose the view and the kind of distance once; the reference
    // asks View::get and Distance::term per attribute. Random vectors of Section 4's space
    // (and out of range), every kind of distance, both views, goals with free attributes.
    use rand::RngExt;
    let space = StateSpace::section4();
    let mut rng = goalrl::rng::rng(4);
    let kinds = [
        Distance::Euclidean,
        Distance::Manhattan,
        Distance::Weighted {
            weights: (0..9).map(|i| 0.5 + i as f64).collect(),
        },
        Distance::AngleAware,
    ];
    for distance in kinds {
        for on in [RewardOn::StateVector, RewardOn::LearningState] {
            for events in [EventSteps::Every, EventSteps::OnChange] {
                let params = RewardParams {
                    distance: distance.clone(),
                    on,
                    events,
                    ..RewardParams::default()
                };
                let goal = vec![1.6, -0.7, 0.5, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
                let free = [false, true, false, false, true, false, false, false, false];
                let r = Primitive::new(GoalType::Achievement, goal, params.clone(), &space)
                    .unwrap()
                    .with_free(&free);
                let (v, d) = (&r.view, &params.distance);
                for _ in 0..2_000 {
                    let mut draw = || -> Vec<f64> { (0..9).map(|_| rng.random_range(-4.0..4.0)).collect() };
                    let (a, mut b) = (draw(), draw());
                    if rng.random_bool(0.3) {
                        b.clone_from(&a);
                    }
                    let sum = |x: &dyn Fn(usize) -> f64| -> f64 {
                        d.combine(r.active.iter().map(|&i| d.term(i, x(i) - r.goal[i], r.angles[i])).sum())
                    };
                    let want = sum(&|i| v.get(&b, i));
                    assert_eq!(r.distance_to(&b).to_bits(), want.to_bits(), "{d:?} {on:?}");
                    let want = sum(&|i| {
                        change(
                            v.get(&a, i),
                            v.get(&b, i),
                            matches!(d, Distance::AngleAware) && r.angles[i],
                        )
                    });
                    let changed = events == EventSteps::Every || (0..9).any(|i| v.get(&a, i) != v.get(&b, i));
                    let (got, got_changed) = r.event(&a, &b);
                    assert_eq!(
                        (got.to_bits(), got_changed),
                        (want.to_bits(), changed),
                        "{d:?} {on:?} {events:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_state_memo_gives_the_very_outcomes_of_evaluate() {
    // A random walk in the small arena (walls, sensors and speeds all change), every goal
    // type on the learning state, with and without the memo: the same outcome at every step.
    use goalrl::learn::env::{ActionSet, Environment, EpuckEnv};
    use goalrl_sim::{Arena, EpuckParams, Simulator};
    let space = StateSpace::section4();
    let sim = Simulator::new(Arena::preset("small-25cm").unwrap(), EpuckParams::default()).unwrap();
    let mut env = EpuckEnv::new(sim, space.clone(), ActionSet::section4(), 3).unwrap();
    let goal = vec![1.6, 1.6, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let rewards: Vec<Primitive> = [GoalType::Maintenance, GoalType::Approach, GoalType::Avoidance]
        .into_iter()
        .map(|ty| Primitive::new(ty, goal.clone(), RewardParams::default(), &space).unwrap())
        .chain([
            Primitive::new(GoalType::Avoidance, goal.clone(), RewardParams::default(), &space)
                .unwrap()
                .with_avoidance(AvoidanceMode::MovingAway),
        ])
        .chain([
            // Events: "right wheel speeds up" (common), and one that needs the pair's change.
            Primitive::new(
                GoalType::Achievement,
                vec![1.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                RewardParams::default(),
                &space,
            )
            .unwrap(),
            Primitive::new(
                GoalType::Achievement,
                vec![0.0; 9],
                RewardParams {
                    events: EventSteps::OnChange,
                    ..RewardParams::default()
                },
                &space,
            )
            .unwrap(),
        ])
        .collect();
    let mut memos: Vec<StateMemo> = rewards.iter().map(|r| r.memo(&space).expect("a memo")).collect();
    let mut rng = goalrl::rng::rng(9);
    let (mut prev, mut s) = (env.observation().to_vec(), env.state_index());
    let mut successes = [0u32; 6];
    for _ in 0..20_000 {
        env.step(goalrl::rng::below(&mut rng, 5) as usize);
        let (cur, s2) = (env.observation().to_vec(), env.state_index());
        for (k, (r, m)) in rewards.iter().zip(&mut memos).enumerate() {
            let o = r.evaluate_at(m, &prev, &cur, s, s2);
            assert_eq!(o, r.evaluate(&prev, &cur));
            successes[k] += o.success as u32;
        }
        (prev, s) = (cur, s2);
    }
    assert!(
        successes.iter().all(|&n| n > 0),
        "every reward is met sometimes: {successes:?}"
    );
    // No memo where the distance is not a function of the index.
    let sv = Primitive::new(GoalType::Maintenance, goal.clone(), sv(), &space).unwrap();
    assert!(sv.memo(&space).is_none(), "on the state vector");
    let ev = Primitive::new(GoalType::Achievement, goal, RewardParams::default(), &space).unwrap();
    assert!(ev.memo(&space).is_some(), "achievement caches pairs");
    assert!(
        rewards[0].memo(&StateSpace::section5()).is_none(),
        "another space's indices"
    );
}
