//! Tests of `goalrl_sim::sim` (`crates/goalrl-sim/src/sim.rs`).

use goalrl_sim::arena::Arena;
use goalrl_sim::arena::ArenaSpec;
use goalrl_sim::broad::FreeGrid;
use goalrl_sim::geometry::{wrap_angle, Vec2};
use goalrl_sim::params::MotorParams;
use goalrl_sim::params::{EpuckParams, MotorModel};
use goalrl_sim::sim::*;
use goalrl_sim::SimRng;
use rand::{RngExt, SeedableRng};
use std::f64::consts::PI;

fn instant() -> EpuckParams {
    EpuckParams {
        motor: MotorParams {
            model: MotorModel::Instantaneous,
            encoder_steps_per_rev: 0,
            ..MotorParams::default()
        },
        ..EpuckParams::default()
    }
}

fn sim_in(toml: &str, params: EpuckParams) -> Simulator {
    let spec = ArenaSpec::from_toml(toml, "test").unwrap();
    Simulator::new(spec.compile("test", params.body_radius).unwrap(), params).unwrap()
}

#[test]
fn the_inline_floor_and_ceil_are_the_library_ones() {
    let mut rng = SimRng::seed_from_u64(9);
    let mut xs = vec![
        0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 2.5e15, -2.5e15, 9.3e18, -9.3e18, 1e300, -1e300,
    ];
    xs.extend([
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MIN_POSITIVE,
        -f64::MIN_POSITIVE,
    ]);
    xs.extend((0..100_000).map(|_| rng.random_range(-1e6..1e6)));
    xs.extend((0..100_000).map(|_| rng.random_range(-3i32..3) as f64 * 0.25));
    for x in xs {
        assert_eq!(floor_i64(x), x.floor() as i64, "floor {x:e}");
        assert_eq!(ceil_usize(x), x.ceil() as usize, "ceil {x:e}");
    }
}

#[test]
fn the_broad_phase_changes_no_byte_of_any_run() {
    // Every preset, noise on, a robot that drives into the walls and along them: each step's
    // whole state (pose, wheels, every reading) with the grid equals the state without it.
    for (name, _) in goalrl_sim::arena::PRESETS {
        let mut params = EpuckParams::default();
        params.ir.noise_rel_sd = 0.05;
        params.motor.speed_noise_sd = 0.2;
        let fast = Simulator::new(Arena::preset(name).unwrap(), params.clone()).unwrap();
        let mut slow = fast.clone();
        slow.grid = FreeGrid::nothing();
        let (mut a, mut b) = (fast.initial_state(), slow.initial_state());
        let (mut ra, mut rb) = (SimRng::seed_from_u64(3), SimRng::seed_from_u64(3));
        let mut policy = SimRng::seed_from_u64(4);
        let (mut skipped, mut contacts) = (0, 0);
        let top = params.motor.max_speed;
        for t in 0..60_000 {
            let (l, r) = if policy.random_bool(0.6) {
                (top, top)
            } else {
                (policy.random_range(-top..top), policy.random_range(-top..top))
            };
            skipped += fast.grid.sense_free(a.position()) as u32;
            fast.step(&mut a, l, r, &mut ra);
            slow.step(&mut b, l, r, &mut rb);
            contacts += a.blocked as u32;
            assert_eq!(a, b, "{name}: step {t} differs");
        }
        assert!(
            contacts > 100,
            "{name}: the test never reached a wall ({contacts} contacts)"
        );
        // The 25 cm arena has no free cell; the maze's corridors and the obstacles' gaps are
        // narrow (seen: 20,468 steps skipped in the open arena, 667 in the maze, 197 among
        // the obstacles).
        let least = match name {
            "small-25cm" => 0,
            "open-5m" => 10_000,
            _ => 100,
        };
        assert!(skipped >= least, "{name}: the grid skipped only {skipped} steps");
    }
}

#[test]
fn arc_matches_the_closed_form_circle() {
    // Constant v, w: the centre of rotation is fixed and the radius is v / w.
    let (v, w, dt) = (0.05, 0.8, 0.3);
    let (x0, y0, th0): (f64, f64, f64) = (1.0, 2.0, 0.4);
    let (cx, cy) = (x0 - v / w * th0.sin(), y0 + v / w * th0.cos());
    let (x, y, th) = arc(x0, y0, th0, v, w, dt);
    let r = ((x - cx).powi(2) + (y - cy).powi(2)).sqrt();
    assert!((r - v / w).abs() < 1e-12);
    assert!((th - (th0 + w * dt)).abs() < 1e-15);
    // Composition: two half steps equal one step.
    let (xa, ya, tha) = arc(x0, y0, th0, v, w, dt / 2.0);
    let (xb, yb, thb) = arc(xa, ya, tha, v, w, dt / 2.0);
    assert!((xb - x).abs() < 1e-12 && (yb - y).abs() < 1e-12 && (thb - th).abs() < 1e-12);
    // Straight line.
    let (x, y, th) = arc(0.0, 0.0, PI / 2.0, 0.1, 0.0, 2.0);
    assert!(x.abs() < 1e-12 && (y - 0.2).abs() < 1e-12 && th == PI / 2.0);
}

#[test]
fn the_rotated_heading_arc_matches_the_exact_arc() {
    // Every turn the stepper can take in one sub-move, small and large (the series below
    // |φ| = 0.5, sin_cos above): one arc against the two-sin_cos reference.
    let mut rng = goalrl_sim::SimRng::seed_from_u64(11);
    let mut worst: f64 = 0.0;
    for _ in 0..1_000_000 {
        let th: f64 = rng.random_range(-PI..PI);
        let v: f64 = rng.random_range(-0.15..0.15);
        let w: f64 = rng.random_range(-6.0..6.0) * if rng.random_bool(0.1) { 1e-10 } else { 1.0 };
        let h: f64 = rng.random_range(0.001..0.2);
        let (x, y, nth) = arc(1.0, -2.0, th, v, w, h);
        let (nx, ny, nc, ns) = ArcTurn::new(w * h).apply(1.0, -2.0, th.cos(), th.sin(), v * h);
        worst = worst.max((nx - x).abs()).max((ny - y).abs());
        worst = worst.max((nc - nth.cos()).abs()).max((ns - nth.sin()).abs());
    }
    assert!(worst < 1e-12, "largest difference {worst:e}");
}

#[test]
fn a_million_steps_stay_on_the_exact_arc() {
    // A free robot (no walls: the kinematics alone) driven by random wheel speeds for 10⁶
    // steps of 64 ms: the pose integrated as Simulator::step does (the heading's unit vector
    // carried from step to step and rotated per sub-move, no sin_cos) against the exact arc
    // (two sin_cos per sub-move, of θ). Rounding accumulates only slowly: under 1e-8 m after
    // 10⁶ steps (~1.6 km), and the carried vector within 1e-12 of (sin θ, cos θ) and of
    // unit length.
    let mut rng = goalrl_sim::SimRng::seed_from_u64(5);
    let (mut xa, mut ya, mut ta) = (0.0f64, 0.0f64, 0.0f64);
    let (mut xb, mut yb, mut tb) = (0.0f64, 0.0f64, 0.0f64);
    let (mut s, mut c) = tb.sin_cos();
    let (dt, n_sub) = (0.064, 2);
    let h = dt / n_sub as f64;
    let mut off_unit: f64 = 0.0;
    let mut off_theta: f64 = 0.0;
    for _ in 0..1_000_000 {
        let (l, r): (f64, f64) = (rng.random_range(-PI..PI), rng.random_range(-PI..PI));
        let v = 0.02 * (l + r) / 2.0;
        let w = 0.02 * (r - l) / 0.052;
        for _ in 0..n_sub {
            (xa, ya, ta) = arc(xa, ya, ta, v, w, h);
        }
        ta = wrap_angle(ta);
        let turn = ArcTurn::new(w * h);
        for _ in 0..n_sub {
            (xb, yb, c, s) = turn.apply(xb, yb, c, s, v * h);
        }
        tb = wrap_angle(tb + w * h * n_sub as f64);
        off_unit = off_unit.max((s.hypot(c) - 1.0).abs());
        off_theta = off_theta.max((s - tb.sin()).abs()).max((c - tb.cos()).abs());
    }
    let err = (xa - xb).abs().max((ya - yb).abs());
    assert!(err < 1e-8, "pose differs by {err:e} m after 10^6 steps");
    assert!((ta - tb).abs() < 1e-8 || (ta - tb).abs() > 2.0 * PI - 1e-8);
    assert!(off_unit < 1e-12, "the carried heading's length is off by {off_unit:e}");
    assert!(
        off_theta < 1e-12,
        "the carried heading is off (sin θ, cos θ) by {off_theta:e}"
    );
}

#[test]
fn the_carried_heading_is_used_only_for_its_own_theta() {
    // A walk in the open arena, stepped twice: as the simulator does (the heading carried),
    // and with the carried heading dropped before every step (so sin_cos(θ) each time, the
    // stepper before the heading was carried). They agree to rounding; a state whose θ was
    // set by hand steps as one that never carried a heading.
    let sim = Simulator::new(Arena::preset("open-5m").unwrap(), EpuckParams::default()).unwrap();
    let mut rng = SimRng::seed_from_u64(21);
    let (mut a, mut b) = (sim.initial_state(), sim.initial_state());
    let mut worst: f64 = 0.0;
    for _ in 0..100_000 {
        let (l, r) = (rng.random_range(-6.0..6.3), rng.random_range(-6.0..6.3));
        sim.step(&mut a, l, r, &mut rng.clone());
        b.heading = None;
        sim.step(&mut b, l, r, &mut rng.clone());
        worst = worst.max((a.x - b.x).abs()).max((a.y - b.y).abs());
        (b.x, b.y, b.theta) = (a.x, a.y, a.theta); // compare single steps, not drift
    }
    assert!(
        worst < 1e-12,
        "one step with and without the carried heading: {worst:e} m"
    );
    let (mut placed, mut fresh) = (a, a);
    placed.theta = 1.0;
    fresh.theta = 1.0;
    fresh.heading = None;
    sim.step(&mut placed, 3.0, 2.0, &mut rng.clone());
    sim.step(&mut fresh, 3.0, 2.0, &mut rng.clone());
    assert_eq!(placed, fresh, "θ set by hand: the carried heading is not used");
    let back: RobotState = serde_json::from_str(&serde_json::to_string(&a).unwrap()).unwrap();
    assert_eq!(back, a, "the carried heading survives JSON");
}

#[test]
fn a_placed_robot_senses_and_steps_as_one_set_by_hand() {
    // `place` keeps the heading's vector computed once; the state then reads and steps bit
    // for bit as one whose θ was set by hand (which computes sin_cos itself), near walls
    // and obstacles, at headings all round the circle.
    let sim = Simulator::new(Arena::preset("obstacles").unwrap(), EpuckParams::default()).unwrap();
    let (lo, hi) = sim.arena().bounds;
    let mut rng = SimRng::seed_from_u64(5);
    for k in 0..2_000 {
        let theta = -PI + 2.0 * PI * (k as f64 + 0.5) / 2_000.0;
        let h = Heading::at(theta);
        assert_eq!(h.theta().to_bits(), theta.to_bits());
        let (x, y) = (rng.random_range(lo.x..hi.x), rng.random_range(lo.y..hi.y));
        let (mut placed, mut by_hand) = (sim.initial_state(), sim.initial_state());
        placed.place(x, y, h);
        (by_hand.x, by_hand.y, by_hand.theta) = (x, y, theta);
        sim.sense(&mut placed, &mut rng.clone());
        sim.sense(&mut by_hand, &mut rng.clone());
        assert_eq!(placed.readings, by_hand.readings, "at ({x}, {y}, {theta})");
        sim.step(&mut placed, 2.0, -1.0, &mut rng.clone());
        sim.step(&mut by_hand, 2.0, -1.0, &mut rng.clone());
        assert_eq!(placed, by_hand, "a step from ({x}, {y}, {theta})");
    }
}

#[test]
fn a_wheel_at_a_simple_fraction_of_pi_turns_whole_counts() {
    // π/2 rad/s for 64 ms is exactly 16 counts of 2π/1000: the encoder divides (an inverse
    // multiplied gave 15).
    let sim = Simulator::new(Arena::preset("open-5m").unwrap(), instant_encoded()).unwrap();
    let mut s = sim.initial_state();
    sim.step(&mut s, PI / 2.0, PI, &mut SimRng::seed_from_u64(1));
    assert_eq!((s.wheels[LEFT].counts, s.wheels[RIGHT].counts), (16, 32));
    assert_eq!(s.wheels[LEFT].measured, 16.0 * (std::f64::consts::TAU / 1000.0) / 0.064);
}

fn instant_encoded() -> EpuckParams {
    EpuckParams {
        motor: MotorParams {
            model: MotorModel::Instantaneous,
            ..MotorParams::default()
        },
        ..EpuckParams::default()
    }
}

#[test]
fn the_steps_constants_give_the_motor_models_and_the_encoder() {
    // The step's wheels against motor_response (whose formulas the next test checks against
    // closed forms) and the encoder's counts and measured speed as written: every model,
    // random speeds and targets, the same to rounding.
    let mut rng = SimRng::seed_from_u64(8);
    for model in [
        MotorModel::Instantaneous,
        MotorModel::FirstOrder { tau: 0.1 },
        MotorModel::FirstOrder { tau: 0.37 },
        MotorModel::AccelLimited { max_accel: 40.0 },
    ] {
        let params = EpuckParams {
            motor: MotorParams {
                model,
                ..MotorParams::default()
            },
            ..EpuckParams::default()
        };
        let sim = Simulator::new(Arena::preset("open-5m").unwrap(), params.clone()).unwrap();
        let res = std::f64::consts::TAU / params.motor.encoder_steps_per_rev as f64;
        let mut s = sim.initial_state();
        for _ in 0..20_000 {
            let max = params.motor.max_speed;
            let (l, r) = (rng.random_range(-max..max), rng.random_range(-max..max));
            let before = s.wheels;
            sim.step(&mut s, l, r, &mut rng);
            for (i, u) in [l, r].into_iter().enumerate() {
                let (mean, end) = motor_response(model, before[i].speed, u, params.dt);
                let w = s.wheels[i];
                assert!((w.speed - end).abs() < 1e-12, "{model:?}: end {} vs {end}", w.speed);
                assert!((w.angle - (before[i].angle + mean * params.dt)).abs() < 1e-12);
                let counts = (w.angle / res).floor() as i64;
                assert_eq!(w.counts, counts, "{model:?}: encoder counts");
                let measured = (w.counts - before[i].counts) as f64 * res / params.dt;
                assert!((w.measured - measured).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn motor_models_reach_and_average_correctly() {
    let (m, e) = motor_response(MotorModel::Instantaneous, 0.0, 2.0, 0.1);
    assert_eq!((m, e), (2.0, 2.0));
    let (m, e) = motor_response(MotorModel::FirstOrder { tau: 0.1 }, 0.0, 1.0, 0.1);
    assert!((e - (1.0 - (-1f64).exp())).abs() < 1e-12);
    assert!((m - (-1f64).exp()).abs() < 1e-12); // 1 − (1 − e^-1) = e^-1
    let (m, e) = motor_response(MotorModel::AccelLimited { max_accel: 10.0 }, 0.0, 3.0, 0.1);
    assert!((e - 1.0).abs() < 1e-12 && (m - 0.5).abs() < 1e-12);
    let (m, e) = motor_response(MotorModel::AccelLimited { max_accel: 100.0 }, 0.0, 5.0, 0.1);
    // Reaches 5 at t = 0.05: mean = (2.5·0.05 + 5·0.05)/0.1 = 3.75.
    assert!((e - 5.0).abs() < 1e-12 && (m - 3.75).abs() < 1e-12);
}

const BOX: &str = "name='t'\n[[rectangle]]\nmin=[0,0]\nmax=[1,1]\n[start]\nx=0.5\ny=0.5\n";

#[test]
fn ir_reads_the_lookup_table_at_known_distances_from_a_wall() {
    // Facing the right wall (x = 1) head on: ps0 and ps7 look 17° off the axis.
    let sim = sim_in(BOX, instant());
    for gap in [0.0, 0.004, 0.01, 0.025, 0.05, 0.065] {
        let mut s = sim.initial_state();
        // Place the robot so that sensor ps7's mount is `gap` from the wall along its ray.
        let m = sim.params().ir.mounts[7];
        let along = gap * m.heading.cos(); // x-distance for a ray at 17.1°
        s.x = 1.0 - m.pos.x - along;
        s.y = 0.5;
        s.theta = 0.0;
        sim.sense_noiseless(&mut s);
        let d = s.readings.ir_distance[7];
        assert!((d - gap).abs() < 1e-9, "gap {gap}: distance {d}");
        let want = sim.params().ir.raw_value(gap);
        assert!((s.readings.ir_raw[7] - want).abs() < 1e-9);
        assert_eq!(s.readings.ir(7), gap < 0.06);
        // The rear and side sensors see nothing.
        assert!(!s.readings.ir(3) && !s.readings.ir(4) && !s.readings.ir(2) && !s.readings.ir(5));
    }
}

#[test]
fn ir_reads_the_lookup_table_from_a_cylinder_at_several_headings() {
    let t = "name='t'\n[[rectangle]]\nmin=[0,0]\nmax=[2,2]\n[[cylinder]]\ncenter=[1.0,1.0]\nradius=0.05\n[start]\nx=0.5\ny=0.5\n";
    let sim = sim_in(t, instant());
    let ir = sim.params().ir.clone();
    for ps in 0..8 {
        for gap in [0.003, 0.02, 0.045] {
            // Put the sensor's ray straight at the cylinder's centre, `gap` from its surface.
            let m = ir.mounts[ps];
            for theta in [-2.0f64, 0.0, 1.3] {
                let h = theta + m.heading;
                let dir = Vec2::new(h.cos(), h.sin());
                let origin = Vec2::new(1.0, 1.0) - dir * (0.05 + gap);
                let mount = m.pos.rotate(theta.cos(), theta.sin());
                let mut s = sim.initial_state();
                s.x = origin.x - mount.x;
                s.y = origin.y - mount.y;
                s.theta = theta;
                if sim.overlaps(s.position()) {
                    continue;
                }
                sim.sense_noiseless(&mut s);
                let d = s.readings.ir_distance[ps];
                assert!((d - gap).abs() < 1e-9, "ps{ps} θ {theta} gap {gap}: {d}");
                assert!((s.readings.ir_raw[ps] - ir.raw_value(gap)).abs() < 1e-9);
                assert!(s.readings.ir(ps));
            }
        }
    }
}

#[test]
fn ground_sensors_see_the_track_under_them() {
    let t = "name='t'\n[[rectangle]]\nmin=[0,0]\nmax=[1,1]\n[[track]]\npoints=[[0.5,0.1],[0.5,0.9]]\nwidth=0.01\n[start]\nx=0.2\ny=0.2\n";
    let sim = sim_in(t, instant());
    let mut s = sim.initial_state();
    assert_eq!(s.readings.ground, 0);
    // Facing +y at x such that gs1 (0.03 ahead) is on the track line x = 0.5: heading +y
    // maps robot-frame +x to world +y and robot-frame +y (left) to world −x.
    s.theta = PI / 2.0;
    s.x = 0.5;
    s.y = 0.5;
    sim.sense_noiseless(&mut s);
    assert_eq!(s.readings.ground, 0b010, "only the centre sensor on a 1 cm track");
    s.x = 0.5 + 0.010; // gs0 (left, world −x) now over the line
    sim.sense_noiseless(&mut s);
    assert_eq!(s.readings.ground, 0b001);
    s.x = 0.5 - 0.010;
    sim.sense_noiseless(&mut s);
    assert_eq!(s.readings.ground, 0b100);
    s.x = 0.3;
    sim.sense_noiseless(&mut s);
    assert_eq!(s.readings.ground, 0);
}

#[test]
fn pushing_into_a_wall_keeps_the_robot_in_place_with_wheels_turning() {
    let sim = sim_in(BOX, instant());
    let mut rng = SimRng::seed_from_u64(1);
    let mut s = sim.initial_state();
    s.theta = 0.0;
    for _ in 0..2000 {
        sim.step(&mut s, PI, PI, &mut rng);
    }
    assert!((s.x - (1.0 - 0.037)).abs() < 1e-9, "x {}", s.x);
    assert!((s.y - 0.5).abs() < 1e-9);
    assert!(s.blocked);
    assert!((s.wheels[0].measured - PI).abs() < 1e-12);
    // Turning in place against the wall still works.
    let th = s.theta;
    sim.step(&mut s, -PI, PI, &mut rng);
    assert!(s.theta > th + 0.1);
    assert!((s.x - (1.0 - 0.037)).abs() < 1e-6);
}

#[test]
fn the_robot_slides_along_a_wall() {
    let sim = sim_in(BOX, instant());
    let mut rng = SimRng::seed_from_u64(1);
    let mut s = sim.initial_state();
    s.x = 1.0 - 0.037;
    s.theta = 0.3; // into the wall at an angle
    let y0 = s.y;
    for _ in 0..50 {
        sim.step(&mut s, PI, PI, &mut rng);
        // Cancel the small turn the collision does not cause (wheels equal: no turn).
        assert!((s.theta - 0.3).abs() < 1e-12);
    }
    assert!(s.y > y0 + 0.02, "slid {}", s.y - y0);
    assert!(s.x <= 1.0 - 0.037 + 1e-12);
}
