//! An agent of one's own in the paper's loop: plain Q-learning (no planning), beside the paper's
//! Dyna-Q and the random baseline, on maintenance goal G1 of Table 1 in the 5 m arena.
//!
//! Run it with `cargo run --release -p goalrl --example own_agent`; `cargo test` compiles it, so
//! it stays in step with the library.

use goalrl::learn::dynaq::{DynaQ, DynaQParams};
use goalrl::learn::env::{ActionSet, EpuckEnv};
use goalrl::learn::goal::Catalog;
use goalrl::learn::reward::{GoalType, Primitive, RewardParams};
use goalrl::learn::space::StateSpace;
use goalrl::learn::trial::run_trial;
use goalrl::rand::RngExt;
use goalrl::{Agent, Environment, RandomAgent, Rng};
use goalrl_sim::{Arena, EpuckParams, Simulator};
use std::collections::HashMap;

/// One-step Q-learning with a constant ε: the user's own agent.
struct QLearning {
    q: HashMap<(u64, usize), f64>,
    actions: usize,
    alpha: f64,
    gamma: f64,
    epsilon: f64,
}

impl QLearning {
    fn best(&self, s: u64) -> usize {
        (0..self.actions)
            .max_by(|&a, &b| {
                let (x, y) = (self.q.get(&(s, a)), self.q.get(&(s, b)));
                x.unwrap_or(&0.0).total_cmp(y.unwrap_or(&0.0))
            })
            .unwrap_or(0)
    }
}

impl Agent for QLearning {
    fn act(&mut self, state: u64, _t: u64, _steps: u64, rng: &mut Rng) -> usize {
        if rng.random::<f64>() < self.epsilon {
            rng.random_range(0..self.actions)
        } else {
            self.best(state)
        }
    }

    fn learn(&mut self, state: u64, action: usize, reward: f64, next: u64, _rng: &mut Rng) {
        let target = reward + self.gamma * self.q.get(&(next, self.best(next))).unwrap_or(&0.0);
        let q = self.q.entry((state, action)).or_insert(0.0);
        *q += self.alpha * (target - *q);
    }

    fn reset(&mut self) {
        self.q.clear();
    }
}

fn main() -> Result<(), goalrl::Error> {
    let space = StateSpace::section4();
    let sim = Simulator::new(Arena::preset("open-5m")?, EpuckParams::default())?;
    let mut env = EpuckEnv::new(sim, space.clone(), ActionSet::section4(), 1)?;
    let g1 = Catalog::load("paper-table1")?
        .get("G1")
        .expect("in Table 1")
        .values
        .clone();
    let reward = Primitive::new(GoalType::Maintenance, g1, RewardParams::default(), &space)?;
    let steps = 25_000;

    let mut agents: Vec<(&str, Box<dyn Agent>)> = vec![
        (
            "Dyna-Q (the paper's)",
            Box::new(DynaQ::new(DynaQParams::default(), space.num_states(), 5)?),
        ),
        (
            "Q-learning (our own)",
            Box::new(QLearning {
                q: HashMap::new(),
                actions: env.num_actions(),
                alpha: 0.1,
                gamma: 0.9,
                epsilon: 0.1,
            }),
        ),
        ("random", Box::new(RandomAgent::new(env.num_actions()))),
    ];
    for (name, agent) in &mut agents {
        env.reset();
        agent.reset();
        let mut rng = goalrl::rng::rng(7);
        let r = run_trial(&mut env, &reward, agent.as_mut(), steps, 1_000, &mut rng, |_, _, _| {});
        println!(
            "{name:<22} M1 {:>5}  M2 {:>6}  M4 {:>5}",
            r.metrics.m1, r.metrics.m2, r.metrics.m4
        );
    }
    Ok(())
}
