//! Tests of `goalrl_sim::params` (`crates/goalrl-sim/src/params.rs`).

use goalrl_sim::geometry::Vec2;
use goalrl_sim::params::*;
use std::f64::consts::PI;

#[test]
fn lookup_table_interpolates_and_saturates() {
    let ir = IrParams::default();
    assert_eq!(ir.raw_value(0.0), 4095.0);
    assert_eq!(ir.raw_value(0.005), 2133.0);
    assert!((ir.raw_value(0.025) - (384.0 + 235.0) / 2.0).abs() < 1e-9);
    assert_eq!(ir.raw_value(0.07), 67.0);
    assert_eq!(ir.raw_value(1.0), 67.0);
    assert!((ir.max_range() - 0.07).abs() < 1e-12);
}

#[test]
fn the_counted_lookup_is_the_loop_bit_for_bit() {
    // The loop raw_value replaced, kept here as the reference.
    fn by_loop(t: &[(f64, f64)], dist: f64) -> f64 {
        if dist <= t[0].0 {
            return t[0].1;
        }
        for w in t.windows(2) {
            let ((d0, v0), (d1, v1)) = (w[0], w[1]);
            if dist <= d1 {
                return v0 + (v1 - v0) * (dist - d0) / (d1 - d0);
            }
        }
        t[t.len() - 1].1
    }
    use rand::{RngExt, SeedableRng};
    let mut rng = goalrl_sim::SimRng::seed_from_u64(3);
    let short = IrParams {
        lookup: vec![(0.01, 5.0)],
        ..IrParams::default()
    };
    for ir in [IrParams::default(), short] {
        let t = &ir.lookup;
        let mut ds: Vec<f64> = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, -1.0];
        for &(d, _) in t {
            ds.extend([d, f64::from_bits(d.to_bits() + 1), d - 1e-18, d + 1e-18]);
        }
        ds.extend((0..100_000).map(|_| rng.random_range(-0.01..0.09)));
        for d in ds {
            assert_eq!(ir.raw_value(d).to_bits(), by_loop(t, d).to_bits(), "distance {d}");
        }
    }
}

#[test]
fn sensors_must_sit_on_the_body() {
    // Issue 24, item 6: a NaN ground mount and an IR mount at 1e9 m were accepted.
    let mut p = EpuckParams::default();
    p.ground_mounts[1] = Vec2::new(f64::NAN, 0.0);
    assert_eq!(p.check().unwrap_err().0, "ground_mounts[1]");
    let mut p = EpuckParams::default();
    p.ir.mounts[3].pos = Vec2::new(1e9, 0.0);
    let (field, problem) = p.check().unwrap_err();
    assert!(
        field == "ir.mounts[3].pos" && problem.contains("10 body radii"),
        "{field}: {problem}"
    );
    let mut p = EpuckParams::default();
    p.ir.mounts[0].heading = f64::INFINITY;
    assert_eq!(p.check().unwrap_err().0, "ir.mounts[0].heading");
}

#[test]
fn defaults_pass_their_own_check() {
    assert_eq!(EpuckParams::default().check(), Ok(()));
    let p = EpuckParams {
        dt: f64::NAN,
        ..EpuckParams::default()
    };
    assert_eq!(p.check().unwrap_err().0, "dt");
    // A wheel of 10⁸ m made one step billions of sub-moves (a hang found by the fuzzer).
    let p = EpuckParams {
        wheel_radius: 100_000_001.0,
        ..EpuckParams::default()
    };
    let (field, problem) = p.check().unwrap_err();
    assert!(
        field == "wheel_radius" && problem.contains("100 body radii"),
        "{problem}"
    );
    let mut p = EpuckParams::default();
    p.motor.speed_noise_sd = 1e300;
    assert_eq!(p.check().unwrap_err().0, "motor.speed_noise_sd");
}

#[test]
fn max_turn_rate_matches_the_e_puck_geometry() {
    // With wheels limited to π rad/s (Section 4 of the paper) and the e-puck's wheel radius
    // and axle, the robot turns at most ≈ 2.4 rad/s.
    let r = EpuckParams::default().max_turn_rate(PI);
    assert!((r - 2.416).abs() < 0.01, "{r}");
}
