//! Tests of `goalrl::learn::agent` (`crates/goalrl/src/learn/agent.rs`).

use goalrl::learn::agent::*;
use goalrl::learn::dynaq::DynaQ;
use goalrl::learn::dynaq::{DynaQParams, Epsilon};

#[test]
fn the_random_agent_uses_every_action_about_equally() {
    let mut a = RandomAgent::new(5);
    let mut rng = goalrl::rng::rng(3);
    let mut counts = [0u32; 5];
    for t in 0..10_000 {
        counts[a.act(0, t, 10_000, &mut rng)] += 1;
    }
    for c in counts {
        assert!((1_800..2_200).contains(&c), "{counts:?}");
    }
}

#[test]
fn dynaq_through_the_trait_follows_its_epsilon_schedule() {
    // ε decays from 1 to 0 over the trial: at the last step the agent is greedy, so it picks
    // the action it was rewarded for; the inherent call with the same ε agrees.
    let p = DynaQParams {
        epsilon: Epsilon::Linear {
            start: 1.0,
            end: 0.0,
            steps: None,
        },
        planning_steps: 0,
        ..DynaQParams::default()
    };
    let mut a = DynaQ::new(p, 4, 3).unwrap();
    let mut rng = goalrl::rng::rng(1);
    for _ in 0..20 {
        Agent::learn(&mut a, 0, 2, 1.0, 1, &mut rng);
    }
    assert_eq!(Agent::act(&mut a, 0, 100, 100, &mut rng), 2);
    Agent::reset(&mut a);
    assert_eq!(a.q(0, 2), p.q_init);
}
