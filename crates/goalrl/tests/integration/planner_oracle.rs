//! A plain Dyna-Q and a plain all-goal learner, one planning sample at a time, as the test
//! oracles of the chunked planner both [`DynaQ`] and [`AllGoal`] use.
//!
//! [`DynaQ`] plans in chunks: it draws up to 32 samples into a buffer, then replays them, from
//! interned compact ids, dense arrays, a bit table for the action pick and a generator copy kept
//! in registers. Its documentation claims that this makes the same sequence of updates as
//! drawing one sample and updating at once, because the model and the set of observed states do
//! not change during planning and the updates draw no random numbers. The oracle below has none
//! of those devices: hash maps keyed by the raw state, sorted action sets, one sample drawn and
//! applied at a time, a plain fold for `max`. The tests drive both with the same seeds and
//! require the same Q-table **bit for bit**, and the same update count, on random MDPs (several
//! action counts, both planning samples, planning lengths across the chunk size, terminal
//! transitions, changing models) and on the e-puck (whole trials of the paper's length through
//! [`run_trial`], which also requires the same actions and metrics).
//!
//! What the oracle must share with [`DynaQ`] to be comparable at all is the *protocol* of the
//! random draws, which is part of the seeded results, not of the chunking: ε-greedy as
//! `random::<f64>() < ε`, then `random_range(0..A)`; ties broken by `random_range(0..ties)`; a
//! book planning sample takes one 64-bit draw whose high half picks the observed state (in the
//! order of first visit) and whose low half picks the action among those taken there (in
//! ascending order) with Lemire's [`lemire`], a rejected half being redrawn with [`below`] (for
//! more than 8 actions the action is always a fresh [`below`]); a uniform-pairs sample is one
//! [`below`] over the pairs in order of first observation.
//!
//! [`AllGoal`] plans with the same planner over a model whose entries hold the goals' success
//! bits. Its oracle, `PlainAllGoal`, is written the same plain way (a hash map per goal, one
//! sample at a time) for every way of planning ([`PlanFor`]: the pursued goal, every goal on the
//! same samples, a rotating extra goal) and for the reach tables, and is required to give every
//! goal's Q-values and reach bit for bit.

use std::collections::{BTreeSet, HashMap};

use goalrl::learn::allgoal::{AllGoal, AllGoalParams, GoalSet, PlanFor};
use goalrl::learn::dynaq::{DynaQ, DynaQParams, Epsilon, Planning};
use goalrl::learn::env::{ActionSet, EpuckEnv};
use goalrl::learn::goal::Catalog;
use goalrl::learn::reward::{GoalType, Primitive, RewardParams};
use goalrl::learn::space::StateSpace;
use goalrl::learn::trial::run_trial;
use goalrl::rand::{Rng as _, RngExt};
use goalrl::rng::{below, lemire, rng, Rng};
use goalrl::Agent;
use goalrl_sim::{Arena, EpuckParams, Simulator};

/// Dyna-Q written the plain way (Sutton & Barto §8.2), for comparison only.
struct PlainDynaQ {
    p: DynaQParams,
    na: usize,
    /// Q-values by raw state, `f32` as in [`DynaQ`] (the precision is part of the results).
    q: HashMap<u64, Vec<f32>>,
    /// `Model(S, A) = (R, S')`, `None` for a terminal next state.
    model: HashMap<(u64, usize), (f32, Option<u64>)>,
    /// States learnt from, in order of first visit, with the actions taken in them.
    observed: Vec<(u64, BTreeSet<usize>)>,
    position: HashMap<u64, usize>,
    /// `(S, A)` pairs in order of first observation.
    pairs: Vec<(u64, usize)>,
    updates: u64,
}

impl PlainDynaQ {
    fn new(p: DynaQParams, na: usize) -> Self {
        Self {
            p,
            na,
            q: HashMap::new(),
            model: HashMap::new(),
            observed: Vec::new(),
            position: HashMap::new(),
            pairs: Vec::new(),
            updates: 0,
        }
    }

    fn row(&mut self, s: u64) -> &mut Vec<f32> {
        let (na, init) = (self.na, self.p.q_init as f32);
        self.q.entry(s).or_insert_with(|| vec![init; na])
    }

    fn value(&self, s: u64, a: usize) -> f32 {
        self.q.get(&s).map_or(self.p.q_init as f32, |r| r[a])
    }

    fn max_q(&mut self, s: u64) -> f32 {
        self.row(s).iter().copied().fold(f32::NEG_INFINITY, f32::max)
    }

    /// `Q(S,A) ← Q(S,A) + α [R + γ max_a Q(S',a) − Q(S,A)]` (S&B Eq. 6.8).
    fn update(&mut self, s: u64, a: usize, r: f32, next: Option<u64>) {
        let (alpha, gamma) = (self.p.alpha as f32, self.p.gamma as f32);
        let boot = match next {
            None => 0.0,
            Some(s2) => gamma * self.max_q(s2),
        };
        let q = &mut self.row(s)[a];
        *q += alpha * (r + boot - *q);
        self.updates += 1;
    }

    /// One planning sample: a previously observed `(S, A)`.
    fn sample(&self, rng: &mut Rng) -> (u64, usize) {
        match self.p.planning {
            Planning::Book => book_sample(&self.observed, self.na, rng),
            Planning::UniformPairs => self.pairs[below(rng, self.pairs.len() as u32) as usize],
        }
    }

    fn learn(&mut self, s: u64, a: usize, r: f64, s2: u64, terminal: bool, rng: &mut Rng) {
        let r = r as f32;
        let next = (!terminal).then_some(s2);
        self.update(s, a, r, next);
        self.model.insert((s, a), (r, next));
        match self.position.get(&s) {
            None => {
                self.position.insert(s, self.observed.len());
                self.observed.push((s, BTreeSet::from([a])));
                self.pairs.push((s, a));
            }
            Some(&i) => {
                if self.observed[i].1.insert(a) {
                    self.pairs.push((s, a));
                }
            }
        }
        for _ in 0..self.p.planning_steps {
            let (ps, pa) = self.sample(rng);
            let (pr, pnext) = self.model[&(ps, pa)];
            self.update(ps, pa, pr, pnext);
        }
    }

    fn act(&mut self, s: u64, epsilon: f64, rng: &mut Rng) -> usize {
        if epsilon > 0.0 && rng.random::<f64>() < epsilon {
            return rng.random_range(0..self.na);
        }
        let best = self.max_q(s);
        let ties: Vec<usize> = (0..self.na).filter(|&a| self.value(s, a) == best).collect();
        let k = if ties.len() > 1 {
            rng.random_range(0..ties.len())
        } else {
            0
        };
        ties[k]
    }
}

/// A book planning sample, drawn plainly: one 64-bit draw, the high half picking a state of
/// `observed` (in order of first visit), the low half an action taken there (ascending), each
/// by Lemire's method with a rejected half redrawn; more than 8 actions: a fresh draw.
fn book_sample(observed: &[(u64, BTreeSet<usize>)], na: usize, rng: &mut Rng) -> (u64, usize) {
    let x = rng.next_u64();
    let len = observed.len() as u32;
    let si = lemire((x >> 32) as u32, len).unwrap_or_else(|| below(rng, len));
    let (s, actions) = &observed[si as usize];
    let count = actions.len() as u32;
    let pick = match count {
        1 => 0,
        _ if na <= 8 => lemire(x as u32, count).unwrap_or_else(|| below(rng, count)),
        _ => below(rng, count),
    };
    (*s, *actions.iter().nth(pick as usize).unwrap())
}

impl Agent for PlainDynaQ {
    fn act(&mut self, state: u64, t: u64, steps: u64, rng: &mut Rng) -> usize {
        let e = self.p.epsilon.at(t, steps);
        PlainDynaQ::act(self, state, e, rng)
    }
    fn learn(&mut self, state: u64, action: usize, reward: f64, next: u64, rng: &mut Rng) {
        PlainDynaQ::learn(self, state, action, reward, next, false, rng)
    }
    fn reset(&mut self) {
        *self = PlainDynaQ::new(self.p, self.na);
    }
}

/// The first `(state, action)` whose Q-values differ in their bits, over `0..num_states`.
fn first_difference(chunked: &DynaQ, plain: &PlainDynaQ, num_states: u64, na: usize) -> Option<(u64, usize, f64, f64)> {
    (0..num_states)
        .flat_map(|s| (0..na).map(move |a| (s, a)))
        .map(|(s, a)| (s, a, chunked.q(s, a), plain.value(s, a) as f64))
        .find(|(_, _, c, p)| c.to_bits() != p.to_bits())
}

/// A random MDP with stochastic transitions (so the model's entries are overwritten as the
/// walk goes on), rewards of a few magnitudes and occasional terminal transitions.
struct RandomMdp {
    states: u64,
    actions: usize,
    /// Per `(s, a)`: three possible next states and their rewards.
    table: Vec<[(u64, f64); 3]>,
}

impl RandomMdp {
    fn new(states: u64, actions: usize, seed: u64) -> Self {
        let mut r = rng(seed);
        let rewards = [-1.0, 1.0, 0.0, 0.25, -0.5, 3.0];
        let table = (0..states as usize * actions)
            .map(|_| {
                [(); 3].map(|_| {
                    let next = r.random_range(0..states);
                    (next, rewards[r.random_range(0..rewards.len())])
                })
            })
            .collect();
        Self { states, actions, table }
    }

    /// `(reward, next, terminal)` for `a` in `s`, the branch drawn from `env`.
    fn step(&self, s: u64, a: usize, env: &mut Rng) -> (f64, u64, bool) {
        let (next, reward) = self.table[s as usize * self.actions + a][env.random_range(0..3)];
        (reward, next, env.random_range(0..50) == 0)
    }
}

/// Runs both agents on `mdp` for `steps` steps, actions chosen ε-greedily by the chunked agent
/// from a generator of their own (so both learners see the same transitions) and each learner
/// planning with its own copy of one seed; compares the Q-tables every 97 steps and at the end.
/// `sparse` declares a space too large for [`DynaQ`]'s dense index table, so that its states go
/// through the hash map instead.
fn agree_on_mdp(mdp: &RandomMdp, p: DynaQParams, steps: u64, seed: u64, sparse: bool) {
    let na = mdp.actions;
    let declared = if sparse { u64::MAX } else { mdp.states };
    let mut chunked = DynaQ::new(p, declared, na).unwrap();
    let mut plain = PlainDynaQ::new(p, na);
    let (mut act_rng, mut env_rng) = (rng(seed ^ 0xA5A5), rng(seed ^ 0x5A5A));
    let (mut plan_c, mut plan_p) = (rng(seed), rng(seed));
    let mut s = 0;
    for t in 0..steps {
        let a = chunked.act(s, p.epsilon.at(t, steps), &mut act_rng);
        let (r, s2, terminal) = mdp.step(s, a, &mut env_rng);
        chunked.learn(s, a, r, s2, terminal, &mut plan_c);
        plain.learn(s, a, r, s2, terminal, &mut plan_p);
        if t % 97 == 0 || t + 1 == steps {
            if let Some((ds, da, c, q)) = first_difference(&chunked, &plain, mdp.states, na) {
                panic!(
                    "{na} actions, {p:?}, seed {seed}: after step {t}, Q({ds}, {da}) is {c} chunked but {q} one at a time"
                );
            }
        }
        s = if terminal { 0 } else { s2 };
    }
    assert_eq!(chunked.updates(), plain.updates);
    assert_eq!(chunked.updates(), steps * (1 + p.planning_steps as u64));
    // The planners consumed the same random numbers.
    assert_eq!(plan_c.next_u64(), plan_p.next_u64(), "{na} actions, {p:?}");
}

#[test]
fn the_chunked_planner_makes_the_same_updates_as_one_sample_at_a_time_on_random_mdps() {
    // 1 and 2 actions: no action draw at all, or a 1-bit one; 3 and 5: the paper's sets (and
    // their compiled loops); 9 and 12: the generic loop and the > 8 actions pick. Planning
    // lengths 1, the paper's 25, 32 (one full chunk) and 70 (three chunks, the last partial).
    let mut runs = 0;
    for (k, &na) in [1usize, 2, 3, 5, 9, 12].iter().enumerate() {
        let mdp = RandomMdp::new(40, na, 100 + k as u64);
        for planning in [Planning::Book, Planning::UniformPairs] {
            for n in [1, 25, 32, 70] {
                let p = DynaQParams {
                    planning_steps: n,
                    planning,
                    epsilon: Epsilon::Constant { value: 0.3 },
                    ..DynaQParams::default()
                };
                agree_on_mdp(&mdp, p, 6_000, 7 + runs, false);
                runs += 1;
            }
        }
    }
    // More states than a trial visits, an initial value other than 0, other α and γ, and the
    // same through the sparse map.
    let mdp = RandomMdp::new(3_000, 5, 9);
    let p = DynaQParams {
        q_init: 0.5,
        gamma: 0.9,
        alpha: 0.25,
        ..DynaQParams::default()
    };
    agree_on_mdp(&mdp, p, 20_000, 1, false);
    agree_on_mdp(&mdp, p, 20_000, 2, true);
    assert_eq!(runs, 48);
}

#[test]
fn the_chunked_planner_makes_the_same_updates_as_one_sample_at_a_time_on_the_epuck() {
    // Whole trials through `run_trial`: both agents act too, so the same actions, rewards,
    // metrics and learning curves are required as well as the same final Q-table.
    let cases = [
        (
            "open-5m",
            StateSpace::section4(),
            ActionSet::section4(),
            "paper-table1",
            "G1",
            GoalType::Maintenance,
            25_000,
        ),
        (
            "obstacles",
            StateSpace::section4(),
            ActionSet::section4(),
            "paper-table4",
            "aG1",
            GoalType::Achievement,
            25_000,
        ),
        (
            "maze",
            StateSpace::section5(),
            ActionSet::section5(),
            "section5-goals",
            "",
            GoalType::Avoidance,
            15_000,
        ),
    ];
    for (arena, space, actions, catalog, goal, ty, steps) in cases {
        let sim = Simulator::new(Arena::preset(arena).unwrap(), EpuckParams::default()).unwrap();
        let cat = Catalog::load(catalog).unwrap();
        let g = if goal.is_empty() {
            &cat.goals[0]
        } else {
            cat.get(goal).unwrap()
        };
        let reward = Primitive::new(ty, g.values.clone(), RewardParams::default(), &space).unwrap();
        let p = DynaQParams::default();
        let na = actions.len();
        let env = EpuckEnv::new(sim, space.clone(), actions, 3).unwrap();
        let (mut env_c, mut env_p) = (env.clone(), env);
        let mut chunked = DynaQ::new(p, space.num_states(), na).unwrap();
        let mut plain = PlainDynaQ::new(p, na);
        let (mut rng_c, mut rng_p) = (rng(11), rng(11));
        let rc = run_trial(&mut env_c, &reward, &mut chunked, steps, 1000, &mut rng_c, |_, _, _| {});
        let rp = run_trial(&mut env_p, &reward, &mut plain, steps, 1000, &mut rng_p, |_, _, _| {});
        assert_eq!(rc, rp, "{arena}: the trials differ");
        assert!(
            rc.metrics.m2 > 0.0 || ty == GoalType::Achievement,
            "{arena}: a trial that rewards something"
        );
        assert_eq!(env_c.robot(), env_p.robot(), "{arena}");
        if let Some(d) = first_difference(&chunked, &plain, space.num_states(), na) {
            panic!("{arena}: Q{d:?} (state, action, chunked, one at a time) differ");
        }
        assert_eq!(chunked.updates(), plain.updates);
        assert_eq!(chunked.updates(), steps * (1 + p.planning_steps as u64));
        assert!(
            plain.observed.len() > 50,
            "{arena}: the trial visited {} states",
            plain.observed.len()
        );
        assert_eq!(rng_c.next_u64(), rng_p.next_u64(), "{arena}");
    }
}

/// The all-goal learner written the plain way, for comparison only: one Q-table (and reach table)
/// per goal as hash maps by raw state, `Model(S, A) = (success bits, S')`, one planning sample
/// drawn and applied at a time ([`PlainDynaQ`]'s protocol of draws), [`PlanFor`] and the reach
/// tables as the learner's module docs define them.
struct PlainAllGoal {
    p: AllGoalParams,
    na: usize,
    sigma: Vec<f32>,
    phi: Vec<f32>,
    q: Vec<HashMap<u64, Vec<f32>>>,
    reach: Vec<HashMap<u64, Vec<f32>>>,
    model: HashMap<(u64, usize), (u64, u64)>,
    observed: Vec<(u64, BTreeSet<usize>)>,
    position: HashMap<u64, usize>,
    rotate: usize,
    reach_rotate: usize,
    updates: u64,
}

impl PlainAllGoal {
    fn new(p: AllGoalParams, goals: &GoalSet, na: usize) -> Self {
        let g = goals.len();
        Self {
            p,
            na,
            sigma: (0..g).map(|i| goals.goal(i).params.sigma as f32).collect(),
            phi: (0..g).map(|i| goals.goal(i).params.phi as f32).collect(),
            q: vec![HashMap::new(); g],
            reach: vec![HashMap::new(); if p.reach.is_some() { g } else { 0 }],
            model: HashMap::new(),
            observed: Vec::new(),
            position: HashMap::new(),
            rotate: 0,
            reach_rotate: 0,
            updates: 0,
        }
    }

    fn value(&self, g: usize, s: u64, a: usize) -> f32 {
        self.q[g].get(&s).map_or(self.p.dynaq.q_init as f32, |r| r[a])
    }

    fn reach_value(&self, g: usize, s: u64, a: usize) -> f32 {
        self.reach[g].get(&s).map_or(0.0, |r| r[a])
    }

    /// The reach the learner reports: the best over the actions taken in `s`, 0 when none.
    fn reach_of(&self, g: usize, s: u64) -> f64 {
        self.position.get(&s).map_or(0.0, |&i| {
            self.observed[i]
                .1
                .iter()
                .map(|&a| self.reach_value(g, s, a) as f64)
                .fold(0.0, f64::max)
        })
    }

    /// Goal `g`'s Q-learning update (S&B Eq. 6.8) with its own reward, σ_g or φ_g.
    fn update_q(&mut self, g: usize, s: u64, a: usize, success: u64, s2: u64) {
        let (alpha, gamma) = (self.p.dynaq.alpha as f32, self.p.dynaq.gamma as f32);
        let r = if success >> g & 1 == 1 {
            self.sigma[g]
        } else {
            self.phi[g]
        };
        let boot = gamma
            * (0..self.na)
                .map(|b| self.value(g, s2, b))
                .fold(f32::NEG_INFINITY, f32::max);
        let (na, init) = (self.na, self.p.dynaq.q_init as f32);
        let v = &mut self.q[g].entry(s).or_insert_with(|| vec![init; na])[a];
        *v += alpha * (r + boot - *v);
        self.updates += 1;
    }

    /// Goal `g`'s reach update: toward 1 on a success, else `γ_r max P(S', ·)`.
    fn update_reach(&mut self, g: usize, s: u64, a: usize, success: u64, s2: u64) {
        let alpha = self.p.dynaq.alpha as f32;
        let gr = self.p.reach.unwrap() as f32;
        let target = if success >> g & 1 == 1 {
            1.0
        } else {
            gr * (0..self.na)
                .map(|b| self.reach_value(g, s2, b))
                .fold(f32::NEG_INFINITY, f32::max)
        };
        let na = self.na;
        let v = &mut self.reach[g].entry(s).or_insert_with(|| vec![0.0; na])[a];
        *v += alpha * (target - *v);
        self.updates += 1;
    }

    /// One book planning sample (the draws of [`PlainDynaQ::sample`]).
    fn sample(&self, rng: &mut Rng) -> (u64, usize) {
        book_sample(&self.observed, self.na, rng)
    }

    /// `n` planning updates of goal `g`'s Q-table, one sample drawn and applied at a time.
    fn plan(&mut self, g: usize, n: usize, rng: &mut Rng) {
        for _ in 0..n {
            let (s, a) = self.sample(rng);
            let (success, s2) = self.model[&(s, a)];
            self.update_q(g, s, a, success, s2);
        }
    }

    fn learn(&mut self, s: u64, a: usize, success: u64, s2: u64, pursued: usize, rng: &mut Rng) {
        let goals = self.q.len();
        for g in 0..goals {
            self.update_q(g, s, a, success, s2);
        }
        if self.p.reach.is_some() {
            for g in 0..goals {
                self.update_reach(g, s, a, success, s2);
            }
        }
        self.model.insert((s, a), (success, s2));
        match self.position.get(&s) {
            None => {
                self.position.insert(s, self.observed.len());
                self.observed.push((s, BTreeSet::from([a])));
            }
            Some(&i) => {
                self.observed[i].1.insert(a);
            }
        }
        let n = self.p.dynaq.planning_steps as usize;
        match self.p.plan_for {
            PlanFor::Pursued => self.plan(pursued, n, rng),
            PlanFor::Rotating { extra } => {
                self.plan(pursued, n, rng);
                if goals > 1 {
                    self.rotate = (self.rotate + 1) % goals;
                    if self.rotate == pursued {
                        self.rotate = (self.rotate + 1) % goals;
                    }
                    self.plan(self.rotate, extra as usize, rng);
                }
            }
            PlanFor::All => {
                let samples: Vec<(u64, usize)> = (0..n).map(|_| self.sample(rng)).collect();
                for g in 0..goals {
                    for &(ps, pa) in &samples {
                        let (success, s2) = self.model[&(ps, pa)];
                        self.update_q(g, ps, pa, success, s2);
                    }
                }
            }
        }
        if self.p.reach.is_some() {
            self.reach_rotate = (self.reach_rotate + 1) % goals;
            let g = self.reach_rotate;
            for _ in 0..n {
                let (ps, pa) = self.sample(rng);
                let (success, s2) = self.model[&(ps, pa)];
                self.update_reach(g, ps, pa, success, s2);
            }
        }
    }
}

/// `count` goals of every type with rewards of their own (σ and φ differ between goals), for
/// their σ and φ only: the random MDP below draws the successes.
fn goal_set(count: usize) -> GoalSet {
    let space = StateSpace::section4();
    let cat = Catalog::load("paper-table1").unwrap();
    let types = [
        GoalType::Maintenance,
        GoalType::Approach,
        GoalType::Avoidance,
        GoalType::Achievement,
    ];
    let goals = (0..count)
        .map(|i| {
            let params = RewardParams {
                sigma: 1.0 + i as f64 * 0.25,
                phi: -1.0 + (i % 3) as f64 * 0.5,
                ..RewardParams::default()
            };
            let values = cat.goals[i % cat.goals.len()].values.clone();
            Primitive::new(types[i % 4], values, params, &space).unwrap()
        })
        .collect();
    GoalSet::new(goals, &space).unwrap()
}

/// Runs the all-goal learner and [`PlainAllGoal`] on a random MDP whose transitions carry
/// random success bits, pursuing each goal in turn for 300 steps; compares every goal's
/// Q-values (and reach) bit for bit every 97 steps and at the end.
fn all_goal_agrees_on_mdp(mdp: &RandomMdp, p: AllGoalParams, goals: usize, steps: u64, seed: u64) {
    let na = mdp.actions;
    let set = goal_set(goals);
    let mut chunked = AllGoal::new(p, &set, mdp.states, na).unwrap();
    let mut plain = PlainAllGoal::new(p, &set, na);
    let (mut act_rng, mut env_rng) = (rng(seed ^ 0xA5A5), rng(seed ^ 0x5A5A));
    let (mut plan_c, mut plan_p) = (rng(seed), rng(seed));
    let mut s = 0;
    for t in 0..steps {
        let pursued = (t / 300) as usize % goals;
        let a = chunked.act(pursued, s, 0.3, &mut act_rng);
        let (_, s2, _) = mdp.step(s, a, &mut env_rng);
        let success = env_rng.random::<u64>() & ((1u64 << goals) - 1) & env_rng.random::<u64>();
        chunked.learn(s, a, success, s2, pursued, &mut plan_c);
        plain.learn(s, a, success, s2, pursued, &mut plan_p);
        if t % 97 == 0 || t + 1 == steps {
            for g in 0..goals {
                for st in 0..mdp.states {
                    for b in 0..na {
                        let (c, q) = (chunked.q(g, st, b), plain.value(g, st, b) as f64);
                        assert_eq!(
                            c.to_bits(),
                            q.to_bits(),
                            "{na} actions, {p:?}, goal {g}, seed {seed}: after step {t}, Q({st}, {b}) is {c} chunked but {q} one at a time"
                        );
                    }
                    if p.reach.is_some() {
                        let (c, q) = (chunked.reach(g, st).unwrap(), plain.reach_of(g, st));
                        assert_eq!(
                            c.to_bits(),
                            q.to_bits(),
                            "{p:?}, goal {g}: reach of {st} after step {t}"
                        );
                    }
                }
            }
        }
        s = s2;
    }
    assert_eq!(chunked.updates(), plain.updates, "{p:?}");
    assert_eq!(plan_c.next_u64(), plan_p.next_u64(), "{na} actions, {p:?}");
}

#[test]
fn the_all_goal_learner_plans_as_one_sample_at_a_time_for_every_way_of_planning() {
    // The same chunked planner as Dyna-Q's (`learn::model`), driven through the all-goal
    // learner: the pursued goal, every goal on the same samples, a rotating extra goal, and the
    // reach tables; action counts through both action picks, planning lengths across a chunk.
    let mut runs = 0;
    for (k, &na) in [2usize, 3, 5, 9].iter().enumerate() {
        let mdp = RandomMdp::new(30, na, 300 + k as u64);
        for plan_for in [PlanFor::Pursued, PlanFor::All, PlanFor::Rotating { extra: 7 }] {
            for (n, reach) in [(25, None), (70, Some(0.9)), (1, Some(0.5))] {
                let p = AllGoalParams {
                    dynaq: DynaQParams {
                        planning_steps: n,
                        ..DynaQParams::default()
                    },
                    plan_for,
                    reach,
                };
                all_goal_agrees_on_mdp(&mdp, p, 5, 2_000, 40 + runs);
                runs += 1;
            }
        }
    }
    assert_eq!(runs, 36);
}
