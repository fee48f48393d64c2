//! Integration tests of the simulator: containment over long random walks, and determinism.

use goalrl_sim::{Arena, EpuckParams, MotorModel, MotorParams, RobotState, SimRng, Simulator, PRESETS};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};

/// Runs a random walk with new random wheel targets every step; checks after every step that the
/// body overlaps nothing and stays within the arena's bounds.
fn walk_stays_inside(sim: &Simulator, steps: u64, seed: u64) -> Result<RobotState, String> {
    let mut rng = SimRng::seed_from_u64(seed);
    let mut s = sim.initial_state();
    let (lo, hi) = sim.arena().bounds;
    let r = sim.params().body_radius;
    let max = sim.params().motor.max_speed;
    for t in 0..steps {
        let l = rng.random_range(-max..=max);
        let rt = rng.random_range(-max..=max);
        sim.step(&mut s, l, rt, &mut rng);
        if sim.overlaps(s.position()) {
            return Err(format!("{}: step {t}: overlap at ({}, {})", sim.arena().name, s.x, s.y));
        }
        if s.x < lo.x + r - 1e-9 || s.x > hi.x - r + 1e-9 || s.y < lo.y + r - 1e-9 || s.y > hi.y - r + 1e-9 {
            return Err(format!(
                "{}: step {t}: left the arena at ({}, {})",
                sim.arena().name,
                s.x,
                s.y
            ));
        }
    }
    Ok(s)
}

#[test]
fn a_million_step_random_walk_never_leaves_any_preset_or_enters_an_obstacle() {
    for (name, _) in PRESETS {
        let sim = Simulator::new(Arena::preset(name).unwrap(), EpuckParams::default()).unwrap();
        walk_stays_inside(&sim, 1_000_000, 42).unwrap();
    }
}

#[test]
fn same_seed_same_bytes_and_different_seed_different_path() {
    let sim = Simulator::new(Arena::preset("obstacles").unwrap(), EpuckParams::default()).unwrap();
    let a = walk_stays_inside(&sim, 20_000, 3).unwrap();
    let b = walk_stays_inside(&sim, 20_000, 3).unwrap();
    let c = walk_stays_inside(&sim, 20_000, 4).unwrap();
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
    assert_eq!(a.x.to_bits(), b.x.to_bits());
    assert_ne!(a.x.to_bits(), c.x.to_bits());
}

/// The simulator of `arena` and a robot after 500 steps at constant wheel commands.
fn walked(arena: &str, seed: u64, (left, right): (f64, f64)) -> (Simulator, RobotState, SimRng) {
    let sim = Simulator::new(Arena::preset(arena).unwrap(), EpuckParams::default()).unwrap();
    let mut rng = SimRng::seed_from_u64(seed);
    let mut s = sim.initial_state();
    for _ in 0..500 {
        sim.step(&mut s, left, right, &mut rng);
    }
    (sim, s, rng)
}

#[test]
fn a_restored_snapshot_steps_to_the_same_bytes() {
    // State is plain data: serialise mid-run, restore, continue — same result as not stopping.
    let (sim, mut s, mut rng) = walked("maze", 9, (2.0, 3.0));
    let snap = toml::to_string(&s).unwrap();
    let mut restored: RobotState = toml::from_str(&snap).unwrap();
    let mut rng2 = rng.clone();
    for _ in 0..500 {
        sim.step(&mut s, -1.0, 3.0, &mut rng);
        sim.step(&mut restored, -1.0, 3.0, &mut rng2);
    }
    assert_eq!(format!("{s:?}"), format!("{restored:?}"));
}

fn motor_model() -> impl Strategy<Value = MotorModel> {
    prop_oneof![
        Just(MotorModel::Instantaneous),
        (0.01f64..0.5).prop_map(|tau| MotorModel::FirstOrder { tau }),
        (1.0f64..200.0).prop_map(|max_accel| MotorModel::AccelLimited { max_accel }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn random_walks_with_any_motor_and_period_stay_inside(
        preset in 0usize..PRESETS.len(),
        seed in any::<u64>(),
        model in motor_model(),
        dt in 0.016f64..1.0,
        noise in 0.0f64..1.0,
    ) {
        let params = EpuckParams {
            dt,
            motor: MotorParams { model, speed_noise_sd: noise, ..MotorParams::default() },
            ..EpuckParams::default()
        };
        let sim = Simulator::new(Arena::preset(PRESETS[preset].0).unwrap(), params).unwrap();
        prop_assert!(walk_stays_inside(&sim, 20_000, seed).is_ok());
    }
}

#[test]
fn a_state_survives_a_json_round_trip_exactly() {
    // The reproduction journals end poses as JSON; infinite ray distances must come back.
    let (_, s, _) = walked("open-5m", 3, (2.0, 1.0));
    assert!(s.readings.ir_distance.iter().any(|d| d.is_infinite()));
    let back: goalrl_sim::RobotState = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
    assert_eq!(back, s);
}
