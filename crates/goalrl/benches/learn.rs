//! Learning speed: Dyna-Q (n = 25) on Section 4's space driving the e-puck in `open-5m` with a
//! maintenance goal — the inner loop of every experiment.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use goalrl::dynaq::{DynaQ, DynaQParams};
use goalrl::env::{ActionSet, EpuckEnv};
use goalrl::goal::Catalog;
use goalrl::reward::{GoalType, Primitive, RewardParams};
use goalrl::space::StateSpace;
use goalrl::trial::run_trial;
use goalrl_sim::{Arena, EpuckParams, Simulator};

fn learn(c: &mut Criterion) {
    let space = StateSpace::section4();
    let g = Catalog::load("paper-table1").unwrap().get("G1").unwrap().values.clone();
    let reward = Primitive::new(GoalType::Maintenance, g, RewardParams::default(), &space).unwrap();
    let sim = Simulator::new(Arena::preset("open-5m").unwrap(), EpuckParams::default()).unwrap();
    const T: u64 = 25_000;
    let mut grp = c.benchmark_group("dyna_q");
    grp.throughput(Throughput::Elements(T));
    grp.sample_size(20);
    let mut agent = DynaQ::new(DynaQParams::default(), space.num_states(), 5).unwrap();
    grp.bench_function("trial_25k_open5m_maintenance", |b| {
        b.iter(|| {
            let mut env = EpuckEnv::new(sim.clone(), space.clone(), ActionSet::section4(), 1).unwrap();
            agent.reset();
            let mut rng = goalrl::rng::rng(1);
            run_trial(&mut env, &reward, &mut agent, T, 1000, &mut rng, |_, _, _| {})
        })
    });
    grp.finish();
}

criterion_group!(benches, learn);
criterion_main!(benches);
