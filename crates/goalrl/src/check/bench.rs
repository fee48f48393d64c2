//! The learning-speed workload, defined once: Dyna-Q (n = 25) on Section 4's space driving the
//! e-puck with a maintenance goal (Table 1's G1), the inner loop of every experiment.
//!
//! `cargo bench -p goalrl-bench --bench learn` (criterion) and `goalrl bench learn` (one JSON line)
//! both run [`LearnBench`], so that the two measure the same thing: the criterion bench one
//! trial per iteration, the command line as many trials as asked. Timing is the caller's; the
//! workload returns what it did ([`LearnCounts`]), so that rates can be computed from it.

use goalrl_sim::Simulator;

use crate::error::{Error, Result};
use crate::learn::dynaq::{DynaQ, DynaQParams};
use crate::learn::env::{ActionSet, EpuckEnv};
use crate::learn::goal::Catalog;
use crate::learn::reward::{GoalType, Primitive, RewardParams};
use crate::learn::space::StateSpace;
use crate::learn::trial::run_trial;

/// Steps per window of the learning curve, as the experiments use.
const CURVE_WINDOW: u64 = 1000;

/// The seed of the environment's noise and of the agent's generator.
const SEED: u64 = 1;

/// The workload, built once: the environment at its start pose, the reward and the agent.
#[derive(Debug, Clone)]
pub struct LearnBench {
    env: EpuckEnv,
    reward: Primitive,
    agent: DynaQ,
    steps: u64,
}

/// What [`LearnBench::run`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LearnCounts {
    /// Trials run.
    pub trials: u64,
    /// Real (environment) steps, over all trials.
    pub steps: u64,
    /// Q-value updates, real and planning, over all trials.
    pub q_updates: u64,
    /// Distinct states the agent met, summed over the trials.
    pub states_seen: u64,
    /// Planning updates per real step (Dyna-Q's n).
    pub planning_steps: u32,
    /// Successes (steps rewarded σ), summed over the trials: a check that the work was done.
    pub successes: u64,
}

impl LearnBench {
    /// The workload on `sim`'s arena, in trials of `steps` steps: Section 4's state space and
    /// actions, G1 of `paper-table1` as a maintenance goal with the default reward parameters,
    /// Dyna-Q with its default parameters.
    pub fn new(sim: Simulator, steps: u64) -> Result<Self> {
        let space = StateSpace::section4();
        let g1 = Catalog::load("paper-table1")?
            .get("G1")
            .ok_or_else(|| Error::invalid("paper-table1", "goal", "has no goal G1", "restore the built-in catalog"))?
            .values
            .clone();
        let reward = Primitive::new(GoalType::Maintenance, g1, RewardParams::default(), &space)?;
        let agent = DynaQ::new(DynaQParams::default(), space.num_states(), ActionSet::section4().len())?;
        let env = EpuckEnv::new(sim, space, ActionSet::section4(), SEED)?;
        Ok(Self {
            env,
            reward,
            agent,
            steps,
        })
    }

    /// Runs `trials` trials, each with a fresh agent (the memory kept), from the environment's
    /// start pose and a generator seeded with 1; the robot goes on from trial to trial, as in
    /// the experiments. Every call does the same work.
    pub fn run(&mut self, trials: u64) -> LearnCounts {
        let mut env = self.env.clone();
        let mut rng = crate::rng::rng(SEED);
        let mut counts = LearnCounts {
            trials,
            steps: trials * self.steps,
            q_updates: 0,
            states_seen: 0,
            planning_steps: self.agent.params().planning_steps,
            successes: 0,
        };
        for _ in 0..trials {
            self.agent.reset();
            let res = run_trial(
                &mut env,
                &self.reward,
                &mut self.agent,
                self.steps,
                CURVE_WINDOW,
                &mut rng,
                |_, _, _| {},
            );
            counts.q_updates += self.agent.updates();
            counts.states_seen += self.agent.states_seen() as u64;
            counts.successes += res.metrics.m2 as u64;
        }
        counts
    }
}

// The tests of this module: tests/integration/check_bench.rs.
