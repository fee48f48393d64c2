//! Simulator speed: one robot, new random wheel speeds every step, all sensors read every step.
//! Also the geometry primitives the hand-rolled ray casts are justified by (see `geometry.rs`).

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use goalrl_sim::{Arena, Circle, EpuckParams, Segment, SimRng, Simulator, Vec2};
use rand::{RngExt, SeedableRng};
use std::hint::black_box;

fn steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("sim_step");
    const N: u64 = 10_000;
    g.throughput(Throughput::Elements(N));
    for name in ["open-5m", "obstacles", "maze", "circular-track"] {
        let sim = Simulator::new(Arena::preset(name).unwrap(), EpuckParams::default()).unwrap();
        g.bench_function(name, |b| {
            b.iter_batched(
                || (sim.initial_state(), SimRng::seed_from_u64(1)),
                |(mut s, mut rng)| {
                    for _ in 0..N {
                        let l = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
                        let r = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
                        sim.step(&mut s, l, r, &mut rng);
                    }
                    s
                },
                BatchSize::SmallInput,
            )
        });
    }
    g.finish();
}

fn geometry(c: &mut Criterion) {
    let mut g = c.benchmark_group("geometry");
    let walls = [
        Segment::new(Vec2::new(0.0, 0.0), Vec2::new(5.0, 0.0)),
        Segment::new(Vec2::new(5.0, 0.0), Vec2::new(5.0, 5.0)),
        Segment::new(Vec2::new(5.0, 5.0), Vec2::new(0.0, 5.0)),
        Segment::new(Vec2::new(0.0, 5.0), Vec2::new(0.0, 0.0)),
    ];
    let o = Vec2::new(4.95, 2.5);
    let d = Vec2::new(0.0f64.cos(), 0.3f64.sin()) * (1.0 / (1.0 + 0.3f64.sin().powi(2)).sqrt());
    g.bench_function("ray_vs_4_segments", |b| {
        b.iter(|| {
            let mut best = f64::INFINITY;
            for w in &walls {
                if let Some(t) = black_box(w).ray(black_box(o), black_box(d), 0.07) {
                    best = best.min(t);
                }
            }
            best
        })
    });
    let circle = Circle {
        c: Vec2::new(5.0, 2.5),
        r: 0.04,
    };
    g.bench_function("ray_vs_circle", |b| {
        b.iter(|| black_box(circle).ray_outside(black_box(o), black_box(d), 0.07))
    });
    g.finish();
}

criterion_group!(benches, steps, geometry);
criterion_main!(benches);
