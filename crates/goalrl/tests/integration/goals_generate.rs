//! Tests of `goalrl::goals::generate` (`crates/goalrl/src/goals/generate.rs`).

use goalrl::goals::generate::*;
use goalrl::learn::env::ActionSet;
use goalrl::learn::goal::{Catalog, GoalKind};
use goalrl::learn::space::StateSpace;
use goalrl_sim::Simulator;
use goalrl_sim::{Arena, EpuckParams};

#[test]
fn matching_finds_the_nearest_valid_goal() {
    let t1 = Catalog::load("paper-table1").unwrap();
    let mut c = t1.clone();
    c.name = "copy".into();
    c.goals.retain(|g| g.id == "G1" || g.id == "G12");
    c.goals[1].valid = Some(false); // G12 is screened out
    let m = match_goals(&t1, &c).unwrap();
    assert_eq!(m[0], ("G1".to_string(), Some(("G1".to_string(), 0.0))));
    // G12 (1.2, 1.2, -2.7, …) now matches G1 (2.5, 2.5, 1.8, …).
    let (id, d) = m[11].1.clone().unwrap();
    assert_eq!(id, "G1");
    assert!((d - (1.3f64.powi(2) * 2.0 + 4.5f64.powi(2)).sqrt()).abs() < 1e-9);
    assert!(match_goals(&t1, &Catalog::load("paper-table4").unwrap()).is_err());
}

#[test]
fn descriptions_read_like_the_papers() {
    let s = StateSpace::section4();
    let d = |v: &[f64]| describe(&s, GoalKind::State, v);
    assert_eq!(
        d(&[2.5, 2.5, 1.8, 0., 0., 0., 0., 0., 0.]),
        "move forward at high speed in free space"
    );
    assert_eq!(
        d(&[-0.8, -0.8, 1.6, 0., 0., 0., 0., 0., 0.]),
        "move backward at moderate speed in free space"
    );
    assert_eq!(
        d(&[0.0, 0.0, -2.8, 0., 1., 0., 0., 0., 0.]),
        "stopped with an obstacle on the right"
    );
    assert_eq!(
        d(&[0.0, 0.0, 3.0, 1., 0., 1., 1., 0., 0.]),
        "stopped with an obstacle on the left and in front"
    );
    let e = |v: &[f64]| describe(&s, GoalKind::Event, v);
    assert_eq!(e(&[0.9, 0.6, 0., 0., 0., 0., 0., 0., 0.]), "speed up both wheels");
    assert_eq!(e(&[0.; 9]), "no change");
    assert_eq!(
        e(&[0.0, 0.5, 0.2, 0., 0., 1., 0., 0., 0.]),
        "turn right, detect an obstacle in front on the left"
    );
}

#[test]
fn event_bounds_follow_the_action_set_and_motor_model() {
    let sim = Simulator::new(Arena::preset("open-5m").unwrap(), EpuckParams::default()).unwrap();
    let s = StateSpace::section4();
    let b = EventBounds::measure(&sim, &s, ActionSet::section4()).unwrap();
    // One action changes a target by δ = π/2; the lagging motor moves less in one step
    // (measured 15 encoder counts per period, 1.47 rad/s), plus one count of slack.
    assert!(
        b.max_change[0] <= std::f64::consts::FRAC_PI_2 + 1e-9 && b.max_change[0] > 1.0,
        "{:?}",
        b
    );
    // θ changes by at most the top turn rate times dt: 2·r·π/axle·0.064 ≈ 0.155.
    assert!(b.max_change[2] < 0.17 && b.max_change[2] > 0.05, "{:?}", b);
    // The paper's aG22 (Δω_L = 2.0) is out of reach; aG5 (0.9, 0.6) is within it.
    let t4 = Catalog::load("paper-table4").unwrap();
    let sc = Screen {
        sim: &sim,
        space: &s,
        bounds: &b,
        min_cluster: 2,
        samples: 4,
    };
    let why = |id: &str| sc.check(GoalKind::Event, &t4.get(id).unwrap().values, 100);
    assert!(why("aG22").unwrap().contains("wL"), "{:?}", why("aG22"));
    assert_eq!(why("aG5"), None);
    // Without encoder quantisation (`encoder_steps_per_rev = 0`) the bound has no count of
    // slack, and stays finite (it was infinite: 2π / 0).
    let mut p = EpuckParams::default();
    p.motor.encoder_steps_per_rev = 0;
    let exact = Simulator::new(Arena::preset("open-5m").unwrap(), p).unwrap();
    let e = EventBounds::measure(&exact, &s, ActionSet::section4()).unwrap();
    assert!(e.max_change.iter().all(|m| m.is_finite()), "{e:?}");
    assert!(
        e.max_change[0] < b.max_change[0] && e.max_change[0] > 1.0,
        "{e:?} {b:?}"
    );
}

#[test]
fn remembered_event_bounds_are_the_measured_ones() {
    // Each robot, space and action set measured afresh and through the memo, twice over
    // (the second time from the memo): the same bounds, and other inputs get their own.
    let s = StateSpace::section4();
    let mut slow = EpuckParams::default();
    slow.motor.max_speed = 3.0;
    let mut seen = Vec::new();
    for p in [EpuckParams::default(), slow] {
        let sim = Simulator::new(Arena::preset("open-5m").unwrap(), p).unwrap();
        for actions in [ActionSet::section4(), ActionSet::section5()] {
            let fresh = EventBounds::measure_once(&sim, &s, actions).unwrap();
            for _ in 0..2 {
                assert_eq!(EventBounds::measure(&sim, &s, actions).unwrap(), fresh);
            }
            seen.push(fresh);
        }
    }
    assert_ne!(seen[0], seen[2], "the top speed changed nothing");
    assert_ne!(seen[0], seen[1], "the action set changed nothing");
}

#[test]
fn impossible_sensor_patterns_are_flagged_in_the_open_arena() {
    let sim = Simulator::new(Arena::preset("open-5m").unwrap(), EpuckParams::default()).unwrap();
    let s = StateSpace::section4();
    let b = EventBounds::measure(&sim, &s, ActionSet::section4()).unwrap();
    // Walls on the left and the right at once: impossible in a 5 m square.
    let both = [0.0, 0.0, 0.0, 1., 1., 0., 0., 0., 0.];
    let sc = Screen {
        sim: &sim,
        space: &s,
        bounds: &b,
        min_cluster: 2,
        samples: 8,
    };
    let why = sc.check(GoalKind::State, &both, 100).unwrap();
    assert!(why.contains("cannot be read"), "{why}");
    let front = [0.0, 0.0, 0.0, 0., 0., 1., 1., 0., 0.];
    assert_eq!(sc.check(GoalKind::State, &front, 100), None);
    assert!(sc
        .check(GoalKind::State, &front, 1)
        .unwrap()
        .contains("below the minimum"));
}
