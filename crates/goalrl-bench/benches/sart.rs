//! SART clustering speed: 10⁶ experience vectors of Section 4's 9 attributes, gathered by the
//! random policy in `open-5m` (the goal-generation workload), at two vigilances.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use goalrl::goals::generate::gather;
use goalrl::goals::sart::{Sart, SartParams};
use goalrl::learn::env::{ActionSet, EpuckEnv};
use goalrl::learn::space::StateSpace;
use goalrl_sim::{Arena, EpuckParams, Simulator};

fn sart(c: &mut Criterion) {
    const N: u64 = 1_000_000;
    let space = StateSpace::section4();
    let sim = Simulator::new(Arena::preset("open-5m").unwrap(), EpuckParams::default()).unwrap();
    let mut env = EpuckEnv::new(sim, space.clone(), ActionSet::section4(), 1).unwrap();
    let exp = gather(&mut env, N, 1);
    let pi = std::f64::consts::PI;
    let ranges: Vec<(f64, f64)> = (0..9).map(|i| if i < 3 { (-pi, pi) } else { (0.0, 1.0) }).collect();
    let mut grp = c.benchmark_group("sart");
    grp.throughput(Throughput::Elements(N));
    grp.sample_size(10);
    for v in [0.85, 0.93] {
        let params = SartParams {
            vigilance: v,
            ..SartParams::default()
        };
        let mut probe = Sart::new(params.clone(), &ranges).unwrap();
        probe.fit(&exp.states);
        eprintln!("vigilance {v}: {} clusters over {N} states", probe.len());
        grp.bench_function(format!("fit_1e6x9_states_vigilance_{v}"), |b| {
            b.iter(|| {
                let mut s = Sart::new(params.clone(), &ranges).unwrap();
                s.fit(&exp.states);
                s.len()
            })
        });
    }
    grp.finish();
}

criterion_group!(benches, sart);
criterion_main!(benches);
