//! Tests of `goalrl_sim::geometry` (`crates/goalrl-sim/src/geometry.rs`).

use goalrl_sim::geometry::*;

#[test]
fn segment_ray_hits_at_the_expected_distance() {
    let s = Segment::new(Vec2::new(1.0, -1.0), Vec2::new(1.0, 1.0));
    let t = s.ray(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), 2.0).unwrap();
    assert!((t - 1.0).abs() < 1e-12);
    assert_eq!(s.ray(Vec2::new(0.0, 0.0), Vec2::new(-1.0, 0.0), 2.0), None);
    assert_eq!(s.ray(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), 0.5), None);
    // Misses past the end of the segment.
    let d = Vec2::new(1.0, 2.0) * (1.0 / 5f64.sqrt());
    assert_eq!(s.ray(Vec2::new(0.0, 0.0), d, 10.0), None);
}

#[test]
fn circle_rays_from_outside_and_inside() {
    let c = Circle {
        c: Vec2::new(2.0, 0.0),
        r: 0.5,
    };
    let t = c.ray_outside(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), 5.0).unwrap();
    assert!((t - 1.5).abs() < 1e-12);
    let t = c.ray_inside(Vec2::new(2.0, 0.0), Vec2::new(0.0, 1.0), 5.0).unwrap();
    assert!((t - 0.5).abs() < 1e-12);
}

#[test]
fn closest_point_clamps_to_the_ends() {
    let s = Segment::new(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0));
    assert_eq!(s.closest_point(Vec2::new(2.0, 1.0)), Vec2::new(1.0, 0.0));
    assert!((s.dist2(Vec2::new(0.5, 0.3)) - 0.09).abs() < 1e-12);
}

#[test]
fn wrap_angle_stays_in_range() {
    use std::f64::consts::PI;
    for k in -20..20 {
        let a = k as f64 * 0.77;
        let w = wrap_angle(a);
        assert!((-PI..=PI).contains(&w), "{a} -> {w}");
        assert!(((a - w) / (2.0 * PI)).round() * 2.0 * PI - (a - w) < 1e-9);
    }
    assert_eq!(wrap_angle(1.0), 1.0);
}
