//! Tests of `goalrl::learn::env` (`crates/goalrl/src/learn/env.rs`).

use goalrl::learn::env::*;
use goalrl::learn::space::StateSpace;
use goalrl_sim::Simulator;
use goalrl_sim::{Arena, EpuckParams};
use std::f64::consts::PI;

#[test]
fn section4_actions_step_and_clamp() {
    let a = ActionSet::section4();
    let t = a.apply(0, [0.0, 0.0]);
    assert_eq!(t, [PI / 2.0, 0.0]);
    let t = a.apply(0, a.apply(0, a.apply(0, t)));
    assert_eq!(t, [PI, 0.0]);
    assert_eq!(a.apply(4, t), t);
    assert_eq!(a.apply(3, t), [PI, -PI / 2.0]);
}

#[test]
fn speeds_replace_a_presets_own_and_are_checked() {
    let none = ActionSpeeds::default();
    assert!(none.is_empty());
    // No speed given: the preset itself, for both kinds.
    for a in [ActionSet::section4(), ActionSet::section5()] {
        assert_eq!(a.with_speeds(&none, "x.toml").unwrap(), a);
    }
    let quarter = ActionSpeeds {
        delta: Some(PI / 4.0),
        ..none
    };
    let a = ActionSet::section4().with_speeds(&quarter, "x.toml").unwrap();
    assert_eq!(
        a,
        ActionSet::WheelIncrements {
            delta: PI / 4.0,
            limit: PI
        }
    );
    assert_eq!(a.apply(0, [0.0, 0.0]), [PI / 4.0, 0.0]);
    let slow = ActionSpeeds {
        forward: Some(PI / 2.0),
        turn: Some(PI),
        ..none
    };
    let s = ActionSet::section5().with_speeds(&slow, "x.toml").unwrap();
    assert_eq!(s.apply(1, [0.0; 2]), [PI / 2.0, PI / 2.0]);
    assert_eq!(s.apply(0, [0.0; 2]), [-PI, PI]);
    // A speed of the other kind, or not a positive number: the field and the fix.
    let e = ActionSet::section4()
        .with_speeds(&slow, "x.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("x.toml") && e.contains("action_speeds.forward") && e.contains("section4"),
        "{e}"
    );
    let e = ActionSet::section5()
        .with_speeds(&quarter, "x.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("action_speeds.delta") && e.contains("section5"), "{e}");
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let s = ActionSpeeds {
            turn: Some(bad),
            ..none
        };
        let e = ActionSet::section5().with_speeds(&s, "x.toml").unwrap_err().to_string();
        assert!(e.contains("action_speeds.turn") && e.contains("> 0"), "{bad}: {e}");
    }
}

#[test]
fn observables_read_the_paper_sensor_order() {
    // Section 4: sensors clockwise FR ps0, R ps2, RR ps3, RL ps4, L ps5, FL ps7.
    assert_eq!(Observable::from_name("sFR"), Some(Observable::Ir(0)));
    assert_eq!(Observable::from_name("sL"), Some(Observable::Ir(5)));
    assert_eq!(Observable::from_name("ps6"), Some(Observable::Ir(6)));
    assert_eq!(Observable::from_name("ps8"), None);
}

#[test]
fn the_epuck_env_observes_measured_speeds() {
    let sim = Simulator::new(Arena::preset("open-5m").unwrap(), EpuckParams::default()).unwrap();
    let mut env = EpuckEnv::new(sim, StateSpace::section4(), ActionSet::section4(), 1).unwrap();
    assert_eq!(env.observation()[0], 0.0);
    env.step(1); // right +δ
    let w_r = env.observation()[0];
    assert!(
        w_r > 0.0 && w_r < PI / 2.0,
        "a lagging motor measures less than the target: {w_r}"
    );
    for _ in 0..30 {
        env.step(4);
    }
    assert!((env.observation()[0] - PI / 2.0).abs() < 0.15);
    assert_eq!(env.observation()[1], 0.0);
}

#[test]
fn reset_returns_to_the_start_and_replays_the_same_walk() {
    let sim = Simulator::new(Arena::preset("open-5m").unwrap(), EpuckParams::default()).unwrap();
    let mut env = EpuckEnv::new(sim, StateSpace::section4(), ActionSet::section4(), 1).unwrap();
    let start = (*env.robot(), env.observation().to_vec());
    let walk = |env: &mut EpuckEnv| {
        (0..200)
            .map(|t| {
                env.step([0, 1, 0, 4, 1][t % 5]);
                env.robot().position()
            })
            .collect::<Vec<_>>()
    };
    let first = walk(&mut env);
    assert_ne!(env.robot().position(), start.0.position());
    env.reset();
    assert_eq!((*env.robot(), env.observation().to_vec()), start);
    assert_eq!(env.targets(), [0.0; 2]);
    assert_eq!(walk(&mut env), first);
}
