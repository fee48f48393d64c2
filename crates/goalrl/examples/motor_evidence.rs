//! Evidence for the default motor model (docs/REPRODUCTION.md): under Section 4's random policy,
//! how many distinct measured wheel speeds appear, how often the measured speed is near the
//! paper's G1 speed (2.5 rad/s), and how often one step raises both wheels by > 0.3 rad/s (the
//! paper's event aG5 = (0.9, 0.6, ...)), for several motor models.
//!
//! `cargo run --release -p goalrl --example motor_evidence`

use goalrl::learn::env::{ActionSet, Environment, EpuckEnv};
use goalrl::learn::space::StateSpace;
use goalrl_sim::{Arena, EpuckParams, MotorModel, MotorParams, Simulator};
use rand::RngExt;

fn main() {
    let models = [
        ("instantaneous", MotorModel::Instantaneous, 0),
        ("first-order tau=0.05", MotorModel::FirstOrder { tau: 0.05 }, 1000),
        (
            "first-order tau=0.1 (default)",
            MotorModel::FirstOrder { tau: 0.1 },
            1000,
        ),
        ("first-order tau=0.2", MotorModel::FirstOrder { tau: 0.2 }, 1000),
        (
            "accel-limited 20 rad/s^2",
            MotorModel::AccelLimited { max_accel: 20.0 },
            1000,
        ),
    ];
    println!("| motor model | distinct wR values | steps with wR in 2.5±0.2 | steps raising both wheels > 0.3 | max |dwR| in one step |");
    println!("|---|---|---|---|---|");
    for (name, model, enc) in models {
        let params = EpuckParams {
            motor: MotorParams {
                model,
                encoder_steps_per_rev: enc,
                ..MotorParams::default()
            },
            ..EpuckParams::default()
        };
        let sim = Simulator::new(Arena::preset("open-5m").unwrap(), params).unwrap();
        let mut env = EpuckEnv::new(sim, StateSpace::section4(), ActionSet::section4(), 1).unwrap();
        let mut rng = goalrl::rng::rng(3);
        let n = 100_000;
        let mut values = std::collections::BTreeSet::new();
        let (mut near_g1, mut both_up, mut max_jump) = (0, 0, 0.0f64);
        let mut prev = env.observation().to_vec();
        for _ in 0..n {
            env.step(rng.random_range(0..5));
            let o = env.observation();
            values.insert((o[0] * 1e6).round() as i64);
            if (o[0] - 2.5).abs() < 0.2 {
                near_g1 += 1;
            }
            if o[0] - prev[0] > 0.3 && o[1] - prev[1] > 0.3 {
                both_up += 1;
            }
            max_jump = max_jump.max((o[0] - prev[0]).abs());
            prev.copy_from_slice(o);
        }
        println!(
            "| {name} | {} | {:.2}% | {:.2}% | {:.2} |",
            values.len(),
            100.0 * near_g1 as f64 / n as f64,
            100.0 * both_up as f64 / n as f64,
            max_jump
        );
    }
}
