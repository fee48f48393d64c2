//! Integration tests of the learning core: Dyna-Q on a textbook problem, and every goal type on
//! the e-puck.

use goalrl::check::{check_env, check_reward, DynaMaze};
use goalrl::learn::dynaq::{DynaQ, DynaQParams, Epsilon};
use goalrl::learn::env::{ActionSet, Environment, EpuckEnv};
use goalrl::learn::goal::Catalog;
use goalrl::learn::reward::{GoalType, Primitive, RewardParams};
use goalrl::learn::space::StateSpace;
use goalrl::learn::trial::run_trial;
use goalrl_sim::{Arena, EpuckParams, Simulator};

/// Runs `episodes` episodes of the Dyna maze; returns the steps each took.
fn maze_episodes(n: u32, episodes: usize, seed: u64) -> (Vec<usize>, DynaQ) {
    let p = DynaQParams {
        alpha: 0.1,
        gamma: 0.95,
        planning_steps: n,
        epsilon: Epsilon::Constant { value: 0.1 },
        ..Default::default()
    };
    let mut env = DynaMaze::new();
    let mut agent = DynaQ::new(p, env.space().num_states(), 4).unwrap();
    let mut rng = goalrl::rng::rng(seed);
    let mut lengths = Vec::new();
    for _ in 0..episodes {
        env.reset();
        let mut steps = 0;
        while !env.at_goal() && steps < 100_000 {
            let s = env.state_index();
            let a = agent.act(s, 0.1, &mut rng);
            env.step(a);
            let r = if env.at_goal() { 1.0 } else { 0.0 };
            agent.learn(s, a, r, env.state_index(), env.at_goal(), &mut rng);
            steps += 1;
        }
        lengths.push(steps);
    }
    (lengths, agent)
}

#[test]
fn dyna_q_finds_the_shortest_path_in_the_dyna_maze() {
    let (_, mut agent) = maze_episodes(50, 50, 1);
    // Follow the greedy policy from the start.
    let mut env = DynaMaze::new();
    let mut rng = goalrl::rng::rng(0);
    let mut steps = 0;
    while !env.at_goal() && steps < 100 {
        let a = agent.best_action(env.state_index(), &mut rng);
        env.step(a);
        steps += 1;
    }
    assert_eq!(steps, DynaMaze::SHORTEST);
}

#[test]
fn planning_needs_far_fewer_episodes_than_q_learning() {
    // S&B Figure 8.2: with n = 50 the agent is near-optimal by episode 3; with n = 0 it takes ~25.
    // Averaged over seeds: total steps over episodes 2..10.
    let total = |n| {
        (0..5)
            .map(|s| maze_episodes(n, 10, s).0[1..].iter().sum::<usize>())
            .sum::<usize>()
    };
    let (planning, direct) = (total(50), total(0));
    assert!(planning * 5 < direct, "planning {planning} vs direct {direct}");
}

fn epuck(arena: &str) -> EpuckEnv {
    let sim = Simulator::new(Arena::preset(arena).unwrap(), EpuckParams::default()).unwrap();
    EpuckEnv::new(sim, StateSpace::section4(), ActionSet::section4(), 5).unwrap()
}

#[test]
fn the_epuck_environments_pass_the_checker() {
    check_env(&epuck("open-5m"), 2000).unwrap();
    let sim = Simulator::new(Arena::preset("maze").unwrap(), EpuckParams::default()).unwrap();
    check_env(
        &EpuckEnv::new(sim, StateSpace::section5(), ActionSet::section5(), 1).unwrap(),
        2000,
    )
    .unwrap();
}

#[test]
fn every_goal_type_runs_a_short_trial_on_the_epuck() {
    let space = StateSpace::section4();
    let t1 = Catalog::load("paper-table1").unwrap();
    let t4 = Catalog::load("paper-table4").unwrap();
    let cases = [
        (GoalType::Maintenance, t1.get("G12").unwrap()),
        (GoalType::Approach, t1.get("G1").unwrap()),
        (GoalType::Avoidance, t1.get("G1").unwrap()),
        (GoalType::Achievement, t4.get("aG1").unwrap()),
    ];
    for (ty, goal) in cases {
        let reward = Primitive::new(ty, goal.values.clone(), RewardParams::default(), &space).unwrap();
        let mut env = epuck("open-5m");
        let mut agent = DynaQ::new(DynaQParams::default(), space.num_states(), 5).unwrap();
        let mut rng = goalrl::rng::rng(11);
        let mut transitions = Vec::new();
        let mut prev = env.observation().to_vec();
        let res = run_trial(&mut env, &reward, &mut agent, 3_000, 1_000, &mut rng, |_, e, _| {
            if transitions.len() < 200 {
                transitions.push((prev.clone(), e.observation().to_vec()));
            }
            prev = e.observation().to_vec();
        });
        check_reward(&reward, &transitions).unwrap();
        let m = res.metrics;
        assert!(m.m2 > 0.0, "{ty:?}: some success in 3000 steps");
        assert!(m.m1 <= m.periods && m.m4 <= m.m2 && m.m2 <= 3_000.0, "{ty:?}: {m:?}");
        assert_eq!(res.curve.len(), 3);
        assert!((res.curve.iter().sum::<f64>() - (m.m2 - (3_000.0 - m.m2))).abs() < 1e-9);
    }
}

#[test]
fn a_trial_is_a_pure_function_of_its_seed() {
    let space = StateSpace::section4();
    let g = Catalog::load("paper-table1").unwrap().get("G1").unwrap().values.clone();
    let reward = Primitive::new(GoalType::Maintenance, g, RewardParams::default(), &space).unwrap();
    let run = |seed| {
        let mut env = epuck("open-5m");
        let mut agent = DynaQ::new(DynaQParams::default(), space.num_states(), 5).unwrap();
        let mut rng = goalrl::rng::rng(seed);
        let r = run_trial(&mut env, &reward, &mut agent, 5_000, 1_000, &mut rng, |_, _, _| {});
        (r, env.robot().x.to_bits())
    };
    assert_eq!(run(3), run(3));
    assert_ne!(run(3).1, run(4).1);
}
