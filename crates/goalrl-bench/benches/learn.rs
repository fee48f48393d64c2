//! Learning speed: Dyna-Q (n = 25) on Section 4's space driving the e-puck in `open-5m` with a
//! maintenance goal — the inner loop of every experiment. The workload is the library's
//! [`goalrl::check::bench::LearnBench`], which `goalrl bench learn` runs too; one trial of the
//! paper's 25,000 steps per iteration.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use goalrl::check::bench::LearnBench;
use goalrl_sim::{Arena, EpuckParams, Simulator};

fn learn(c: &mut Criterion) {
    const T: u64 = 25_000;
    let sim = Simulator::new(Arena::preset("open-5m").unwrap(), EpuckParams::default()).unwrap();
    let mut bench = LearnBench::new(sim, T).unwrap();
    let mut grp = c.benchmark_group("dyna_q");
    grp.throughput(Throughput::Elements(T));
    grp.sample_size(20);
    grp.bench_function("trial_25k_open5m_maintenance", |b| b.iter(|| bench.run(1)));
    grp.finish();
}

criterion_group!(benches, learn);
criterion_main!(benches);
