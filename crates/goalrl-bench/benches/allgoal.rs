//! All-goal learning speed and memory (Section 6.2 extension): the 34 goals of Tables 1
//! (maintenance) and 4 (achievement) on Section 4's space, the e-puck in `open-5m`, every goal's
//! reward judged and every goal updated directly on every real step, planning n = 25 for the
//! pursued goal (a different goal every 1,000 steps), or for all 34; and the parts alone.
//! Each iteration is a fresh learner over 25,000 real steps; the throughput is real steps.
//! The tables' memory after the 25,000 steps is printed once per case. With rewards on the
//! learning state a step's successes are recalled from the model when it already holds the
//! step (`AllGoal::recall`), as the comparison does; one case judges every step instead.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use goalrl::learn::allgoal::{AllGoal, AllGoalParams, GoalSet, PlanFor};
use goalrl::learn::dynaq::DynaQParams;
use goalrl::learn::env::{ActionSet, Environment, EpuckEnv};
use goalrl::learn::goal::Catalog;
use goalrl::learn::reward::{GoalType, Primitive, RewardParams};
use goalrl::learn::space::StateSpace;
use goalrl_sim::{Arena, EpuckParams, Simulator};

const T: u64 = 25_000;

fn goals(space: &StateSpace) -> GoalSet {
    let mut v = Vec::new();
    for (cat, ty) in [
        ("paper-table1", GoalType::Maintenance),
        ("paper-table4", GoalType::Achievement),
    ] {
        for g in Catalog::load(cat).unwrap().goals {
            v.push(Primitive::new(ty, g.values, RewardParams::default(), space).unwrap());
        }
    }
    assert_eq!(v.len(), 34);
    GoalSet::new(v, space).unwrap()
}

/// One trial of `T` steps: ε-greedy (0.15) for the pursued goal, all goals judged and learned.
fn trial(env: &mut EpuckEnv, set: &GoalSet, learner: &mut AllGoal, learn: bool, recall: bool) -> u64 {
    let n = env.space().len();
    let (mut prev, mut cur) = (vec![0.0; n], vec![0.0; n]);
    let mut rng = goalrl::rng::rng(1);
    set.read(env.observation(), &mut prev);
    let mut s = env.state_index();
    let mut hits = 0;
    for t in 0..T {
        let g = (t / 1000) as usize % set.len();
        let a = learner.act(g, s, 0.15, &mut rng);
        env.step(a);
        set.read(env.observation(), &mut cur);
        let s2 = env.state_index();
        let succ = match learner.recall(s, a, s2) {
            Some(bits) if recall => bits,
            _ => set.judge(&prev, &cur).0,
        };
        if learn {
            learner.learn(s, a, succ, s2, g, &mut rng);
        }
        hits += succ.count_ones() as u64;
        std::mem::swap(&mut prev, &mut cur);
        s = s2;
    }
    hits
}

fn allgoal(c: &mut Criterion) {
    let space = StateSpace::section4();
    let set = goals(&space);
    let sim = Simulator::new(Arena::preset("open-5m").unwrap(), EpuckParams::default()).unwrap();
    let mut grp = c.benchmark_group("all_goal_34");
    grp.throughput(Throughput::Elements(T));
    grp.sample_size(10);
    // (name, planning, n, learn, recall the successes from the model when it holds the step)
    let cases = [
        ("judge_only", PlanFor::Pursued, 25, false, false),
        ("direct_34_no_planning", PlanFor::Pursued, 0, true, true),
        (
            "direct_34_plan_pursued_n25_judge_every_step",
            PlanFor::Pursued,
            25,
            true,
            false,
        ),
        ("direct_34_plan_pursued_n25", PlanFor::Pursued, 25, true, true),
        ("direct_34_plan_all_n25", PlanFor::All, 25, true, true),
    ];
    for (name, plan_for, n, learn, recall) in cases {
        let params = AllGoalParams {
            dynaq: DynaQParams {
                planning_steps: n,
                ..DynaQParams::default()
            },
            plan_for,
            reach: None,
        };
        let mut learner = AllGoal::new(params, &set, space.num_states(), 5).unwrap();
        {
            let mut env = EpuckEnv::new(sim.clone(), space.clone(), ActionSet::section4(), 1).unwrap();
            trial(&mut env, &set, &mut learner, learn, recall);
            eprintln!(
                "{name}: {} states seen, {} updates per real step, tables {:.2} MB in use ({:.2} MB reserved)",
                learner.states_seen(),
                learner.updates() as f64 / T as f64,
                learner.used_bytes() as f64 / 1e6,
                learner.memory_bytes() as f64 / 1e6
            );
        }
        grp.bench_function(name, |b| {
            b.iter(|| {
                let mut env = EpuckEnv::new(sim.clone(), space.clone(), ActionSet::section4(), 1).unwrap();
                learner.reset();
                trial(&mut env, &set, &mut learner, learn, recall)
            })
        });
    }
    grp.finish();
}

criterion_group!(benches, allgoal);
criterion_main!(benches);
