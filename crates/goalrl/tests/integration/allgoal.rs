//! The all-goal learner and the goal-selection strategies (Section 6.2 extension): equality with
//! one Dyna-Q per goal, the strategies on a toy world whose feasible goals are known, and
//! thread-count independence of the comparison.

use goalrl::learn::allgoal::select::{LearningProgress, Opportunity, RoundRobin, Situation, UniformRandom};
use goalrl::learn::allgoal::{AllGoal, AllGoalParams, GoalSelector, GoalSet, PlanFor};
use goalrl::learn::dynaq::{DynaQ, DynaQParams, Epsilon};
use goalrl::learn::env::{ActionSet, Environment, EpuckEnv};
use goalrl::learn::goal::Catalog;
use goalrl::learn::reward::{GoalType, Primitive, RewardOn, RewardParams};
use goalrl::learn::space::{Attribute, Binning, StateSpace};
use goalrl::learn::trial::run_trial;
use goalrl_sim::{Arena, EpuckParams, Simulator};

fn epuck() -> EpuckEnv {
    let sim = Simulator::new(Arena::preset("open-5m").unwrap(), EpuckParams::default()).unwrap();
    EpuckEnv::new(sim, StateSpace::section4(), ActionSet::section4(), 1).unwrap()
}

fn paper_goals(space: &StateSpace) -> Vec<Primitive> {
    let mut v = Vec::new();
    for (cat, ty) in [
        ("paper-table1", GoalType::Maintenance),
        ("paper-table4", GoalType::Achievement),
    ] {
        for g in Catalog::load(cat).unwrap().goals {
            v.push(Primitive::new(ty, g.values, RewardParams::default(), space).unwrap());
        }
    }
    v
}

/// All 34 goals in one learner, pursuing goal `g` with the learner's own ε-greedy policy, give
/// goal `g` exactly the Q-table (and the trajectory) of one Dyna-Q learning `g` alone: the
/// other goals' updates draw no random numbers and the planning samples are drawn alike.
#[test]
fn all_goal_learning_equals_separate_learning_for_the_pursued_goal() {
    let space = StateSpace::section4();
    let goals = paper_goals(&space);
    let set = GoalSet::new(goals.clone(), &space).unwrap();
    const T: u64 = 4_000;
    for g in [3usize, 16] {
        // G4 (maintenance, stop) and aG5 (achievement, both wheels up).
        let p = DynaQParams::default();
        let mut dq = DynaQ::new(p, space.num_states(), 5).unwrap();
        let mut env = epuck();
        let mut rng = goalrl::rng::rng(11);
        let mut path_dq = Vec::new();
        let res = run_trial(&mut env, &goals[g], &mut dq, T, T, &mut rng, |_, e, _| {
            path_dq.push(e.state_index())
        });

        let params = AllGoalParams {
            dynaq: p,
            plan_for: PlanFor::Pursued,
            reach: None,
        };
        let mut ag = AllGoal::new(params, &set, space.num_states(), 5).unwrap();
        let mut env = epuck();
        let mut rng = goalrl::rng::rng(11);
        let (mut prev, mut cur) = (vec![0.0; 9], vec![0.0; 9]);
        set.read(env.observation(), &mut prev);
        let mut s = env.state_index();
        let mut path = Vec::new();
        let mut hits = 0u64;
        for t in 0..T {
            let a = ag.act(g, s, p.epsilon.at(t, T), &mut rng);
            env.step(a);
            set.read(env.observation(), &mut cur);
            let (succ, _) = set.judge(&prev, &cur);
            let s2 = env.state_index();
            ag.learn(s, a, succ, s2, g, &mut rng);
            hits += succ >> g & 1;
            std::mem::swap(&mut prev, &mut cur);
            s = s2;
            path.push(s);
        }
        assert_eq!(path, path_dq, "goal {g}: the same trajectory");
        assert_eq!(hits as f64, res.metrics.m2, "goal {g}: the same rewards");
        let mut states: Vec<u64> = path.clone();
        states.sort_unstable();
        states.dedup();
        assert!(states.len() > 50, "a real walk: {} states", states.len());
        for &st in &states {
            for a in 0..5 {
                assert_eq!(
                    ag.q(g, st, a).to_bits(),
                    dq.q(st, a).to_bits(),
                    "goal {g}, Q({st}, {a})"
                );
            }
        }
        // The other goals learned too, off-policy (some Q-values moved).
        let other = if g == 3 { 0 } else { 3 };
        assert!(states.iter().any(|&st| (0..5).any(|a| ag.q(other, st, a) != 0.0)));
    }
}

/// A ten-cell corridor: the robot is a position 0..9, actions left, stay, right.
#[derive(Clone)]
struct Corridor {
    space: StateSpace,
    x: [f64; 1],
}

impl Corridor {
    fn new() -> Self {
        Self {
            space: StateSpace {
                name: "corridor".into(),
                attributes: vec![Attribute {
                    name: "x".into(),
                    binning: Binning::Uniform {
                        min: -0.5,
                        max: 9.5,
                        bins: 10,
                    },
                    angle: false,
                }],
            },
            x: [5.0],
        }
    }
}

impl Environment for Corridor {
    fn num_actions(&self) -> usize {
        3
    }
    fn space(&self) -> &StateSpace {
        &self.space
    }
    fn observation(&self) -> &[f64] {
        &self.x
    }
    fn step(&mut self, action: usize) {
        self.x[0] = (self.x[0] + action as f64 - 1.0).clamp(0.0, 9.0);
    }
    fn reset(&mut self) {
        self.x = [5.0];
    }
}

/// The corridor's goals: feasible `maintain x = 1`, `maintain x = 8`, `achieve +1`; impossible
/// `maintain x = 30` (outside the corridor) and `achieve +4` (a step moves one cell).
fn corridor_goals(space: &StateSpace) -> (GoalSet, Vec<bool>) {
    let rp = RewardParams {
        rho: 0.5,
        on: RewardOn::LearningState,
        ..RewardParams::default()
    };
    let p = |ty, v: f64| Primitive::new(ty, vec![v], rp.clone(), space).unwrap();
    let goals = vec![
        p(GoalType::Maintenance, 1.0),
        p(GoalType::Maintenance, 30.0),
        p(GoalType::Maintenance, 8.0),
        p(GoalType::Achievement, 4.0),
        p(GoalType::Achievement, 1.0),
    ];
    (
        GoalSet::new(goals, space).unwrap(),
        vec![true, false, true, false, true],
    )
}

/// Runs `steps` steps of the corridor under `sel`, returning the learner and the steps pursued
/// per goal.
fn corridor_run(
    sel: &mut dyn GoalSelector,
    reach: Option<f64>,
    steps: u64,
    seed: u64,
) -> (AllGoal, Vec<u64>, Corridor) {
    let mut env = Corridor::new();
    let (set, _) = corridor_goals(&env.space);
    let params = AllGoalParams {
        dynaq: DynaQParams {
            planning_steps: 5,
            ..DynaQParams::default()
        },
        plan_for: PlanFor::Pursued,
        reach,
    };
    let mut ag = AllGoal::new(params, &set, 10, 3).unwrap();
    let mut rng = goalrl::rng::rng(seed);
    let (mut prev, mut cur) = (vec![0.0], vec![0.0]);
    set.read(env.observation(), &mut prev);
    let mut s = env.state_index();
    let mut pursued = vec![0u64; set.len()];
    let (mut goal, mut start, mut end, mut succ_n) = (0, 0, 0, 0);
    for t in 0..steps {
        if t == end {
            if t > 0 {
                sel.record(goal, succ_n, t - start);
            }
            goal = sel.choose(
                &Situation {
                    t,
                    state: s,
                    learner: &ag,
                    pursued: &pursued,
                },
                &mut rng,
            );
            start = t;
            end = t + sel.period();
            succ_n = 0;
        }
        let a = ag.act(goal, s, 0.2, &mut rng);
        env.step(a);
        set.read(env.observation(), &mut cur);
        let (succ, _) = set.judge(&prev, &cur);
        let s2 = env.state_index();
        ag.learn(s, a, succ, s2, goal, &mut rng);
        succ_n += succ >> goal & 1;
        pursued[goal] += 1;
        std::mem::swap(&mut prev, &mut cur);
        s = s2;
    }
    (ag, pursued, env)
}

#[test]
fn opportunity_never_pursues_the_impossible_goals_and_sees_where_goals_are_feasible() {
    let (_, feasible) = corridor_goals(&Corridor::new().space);
    let mut sel = Opportunity::new(5, 20, 0.3);
    let (ag, pursued, _) = corridor_run(&mut sel, Some(0.9), 20_000, 3);
    // Impossible goals were never met, so their reach is exactly 0 everywhere.
    for x in 0..10u64 {
        assert_eq!(ag.reach(1, x), Some(0.0));
        assert_eq!(ag.reach(3, x), Some(0.0));
    }
    // The reach of `maintain x = 1` is high next to cell 1 and falls with the distance.
    let near = ag.reach(0, 2).unwrap();
    let far = ag.reach(0, 9).unwrap();
    assert!(near > 0.8 && far < near * 0.6, "near {near}, far {far}");
    // Only fallbacks (no goal eligible) could pick an impossible goal; once the feasible goals
    // are known, some goal is always eligible (achieve +1 anywhere).
    let impossible: u64 = (0..5).filter(|&g| !feasible[g]).map(|g| pursued[g]).sum();
    assert!(
        impossible <= sel.fallbacks * 20,
        "{impossible} steps on impossible goals, {} fallbacks",
        sel.fallbacks
    );
    assert!(
        impossible < 20_000 / 50,
        "{impossible} steps of 20,000 on impossible goals"
    );
    for g in (0..5).filter(|&g| feasible[g]) {
        assert!(pursued[g] > 2_000, "feasible goal {g} pursued {} steps", pursued[g]);
    }
}

#[test]
fn learning_progress_spends_little_on_goals_without_progress() {
    let (_, feasible) = corridor_goals(&Corridor::new().space);
    let mut sel = LearningProgress::new(5, 50, 4, 0.2);
    let (_, pursued, _) = corridor_run(&mut sel, None, 40_000, 5);
    // The impossible goals never progress (competence 0 always): after their 4 bootstrap
    // attempts each, only the random share picks them, 2 of 5 goals × 20%.
    let impossible: u64 = (0..5).filter(|&g| !feasible[g]).map(|g| pursued[g]).sum();
    let share = impossible as f64 / 40_000.0;
    assert!(share < 0.2 * 2.0 / 5.0 + 0.05, "share on impossible goals {share}");
    assert_eq!(sel.interest(1), Some(0.0));
    // Uniform random spends about 2/5 there: learning progress clearly less.
    let mut uni = UniformRandom::new(5, 50);
    let (_, pu, _) = corridor_run(&mut uni, None, 40_000, 5);
    let uni_share = (pu[1] + pu[3]) as f64 / 40_000.0;
    assert!((0.3..0.5).contains(&uni_share), "{uni_share}");
    assert!(share < uni_share / 2.0);
}

#[test]
fn round_robin_cycles_through_the_goals_in_order() {
    let mut sel = RoundRobin::new(5, 100);
    let (_, pursued, _) = corridor_run(&mut sel, None, 1_000, 1);
    assert_eq!(pursued, vec![200; 5]);
}

#[test]
fn planning_every_goal_costs_n_updates_per_goal() {
    let space = StateSpace::section4();
    let set = GoalSet::new(paper_goals(&space), &space).unwrap();
    let count = |plan_for| {
        let params = AllGoalParams {
            dynaq: DynaQParams {
                planning_steps: 25,
                epsilon: Epsilon::Constant { value: 0.5 },
                ..DynaQParams::default()
            },
            plan_for,
            reach: None,
        };
        let mut ag = AllGoal::new(params, &set, space.num_states(), 5).unwrap();
        let mut env = epuck();
        let mut rng = goalrl::rng::rng(2);
        let mut s = env.state_index();
        for _ in 0..100 {
            let a = ag.act(0, s, 0.5, &mut rng);
            env.step(a);
            let s2 = env.state_index();
            ag.learn(s, a, 0, s2, 0, &mut rng);
            s = s2;
        }
        ag.updates()
    };
    assert_eq!(count(PlanFor::Pursued), 100 * (34 + 25));
    assert_eq!(count(PlanFor::All), 100 * (34 + 25 * 34));
    assert_eq!(count(PlanFor::Rotating { extra: 5 }), 100 * (34 + 25 + 5));
}
