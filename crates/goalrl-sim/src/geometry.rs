//! Planar geometry: the few primitives the simulator needs, hand-rolled.
//!
//! The simulator asks three questions per step and per nearby shape: how far is the robot's centre
//! (collision), where does a sensor ray first hit (IR), and is a point on a track (ground sensors).
//! Each is a handful of multiplications for segments and circles, the only shapes arenas are made
//! of (boxes and rectangles are compiled to segments). A general collision library is built for
//! arbitrary shapes, broad phases and contact manifolds; here it would cost more than the work.
//! Measured on this project's machine (`cargo bench -p goalrl-bench --bench sim`, group
//! `geometry`): a ray against four wall segments costs ~9.6 ns and against one circle ~2.5 ns
//! hand-rolled; the project brief's measurement of parry2d 0.31 on the same machine gave
//! ~120–190 ns for the four segments and ~25 ns for the circle. At 8 rays per step and a budget
//! of 200 ns per step (5 M steps/s) the library would not fit.

use serde::{Deserialize, Serialize};

/// A 2D point or vector, in metres.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vec2 {
    /// x, metres.
    pub x: f64,
    /// y, metres.
    pub y: f64,
}

impl Vec2 {
    /// The vector `(x, y)`.
    #[inline]
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }
    /// Dot product.
    #[inline]
    pub fn dot(self, o: Vec2) -> f64 {
        self.x * o.x + self.y * o.y
    }
    /// The z component of the 3D cross product.
    #[inline]
    pub fn cross(self, o: Vec2) -> f64 {
        self.x * o.y - self.y * o.x
    }
    /// Squared length.
    #[inline]
    pub fn norm2(self) -> f64 {
        self.dot(self)
    }
    /// Length.
    #[inline]
    pub fn norm(self) -> f64 {
        self.norm2().sqrt()
    }
    /// Rotates by an angle given as its cosine and sine.
    #[inline]
    pub fn rotate(self, c: f64, s: f64) -> Vec2 {
        Vec2::new(c * self.x - s * self.y, s * self.x + c * self.y)
    }
    /// Whether both coordinates are finite.
    #[inline]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl std::ops::Add for Vec2 {
    type Output = Vec2;
    #[inline]
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}
impl std::ops::Sub for Vec2 {
    type Output = Vec2;
    #[inline]
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}
impl std::ops::Mul<f64> for Vec2 {
    type Output = Vec2;
    #[inline]
    fn mul(self, k: f64) -> Vec2 {
        Vec2::new(self.x * k, self.y * k)
    }
}

/// A wall segment from `a` to `b` (both faces are solid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// One end.
    pub a: Vec2,
    /// The other end.
    pub b: Vec2,
    /// `b - a`, cached.
    d: Vec2,
    /// `1 / |b - a|²`, cached (0 for a degenerate segment).
    inv_len2: f64,
}

impl Segment {
    /// The segment from `a` to `b`.
    pub fn new(a: Vec2, b: Vec2) -> Self {
        let d = b - a;
        let l2 = d.norm2();
        Self {
            a,
            b,
            d,
            inv_len2: if l2 > 0.0 { 1.0 / l2 } else { 0.0 },
        }
    }

    /// The point of the segment closest to `p`.
    #[inline]
    pub fn closest_point(&self, p: Vec2) -> Vec2 {
        let t = ((p - self.a).dot(self.d) * self.inv_len2).clamp(0.0, 1.0);
        self.a + self.d * t
    }

    /// Squared distance from `p` to the segment.
    #[inline]
    pub fn dist2(&self, p: Vec2) -> f64 {
        (p - self.closest_point(p)).norm2()
    }

    /// Distance along the ray `o + t·dir` (`dir` a unit vector) to the first hit in `[0, max]`.
    #[inline]
    pub fn ray(&self, o: Vec2, dir: Vec2, max: f64) -> Option<f64> {
        let denom = dir.cross(self.d);
        if denom.abs() < 1e-15 {
            return None; // parallel: a grazing ray does not see a wall edge-on
        }
        let ao = self.a - o;
        let (nt, ns) = (ao.cross(self.d), ao.cross(dir));
        // Reject before dividing: 0 ≤ ns/denom ≤ 1 and nt/denom ≥ 0, tested on the numerators
        // with denom's sign folded in (division rounds monotonically, so the tests agree with
        // the divided ones but for quotients within half an ulp of a bound; the reproduction's
        // results are byte-identical). Most rays miss most segments: measured with criterion,
        // `sim_step` 3–7% faster in every preset.
        let (nt, ns, den) = if denom > 0.0 {
            (nt, ns, denom)
        } else {
            (-nt, -ns, -denom)
        };
        if ns < 0.0 || ns > den || nt < 0.0 {
            return None;
        }
        let t = nt / den;
        (t <= max).then_some(t)
    }
}

/// A solid disc (a cylinder seen from above).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Centre.
    pub c: Vec2,
    /// Radius, metres.
    pub r: f64,
}

impl Circle {
    /// Distance along the ray to the first hit of the circle's boundary from outside, in `[0, max]`.
    #[inline]
    pub fn ray_outside(&self, o: Vec2, dir: Vec2, max: f64) -> Option<f64> {
        let oc = o - self.c;
        let b = oc.dot(dir);
        let c = oc.norm2() - self.r * self.r;
        if c <= 0.0 {
            return Some(0.0); // origin inside the solid
        }
        let disc = b * b - c;
        if disc < 0.0 || b > 0.0 {
            return None;
        }
        let t = -b - disc.sqrt();
        (t <= max).then_some(t)
    }

    /// Distance along the ray, from inside, to the boundary of a circular wall that encloses the
    /// arena (the solid is everything outside the circle).
    #[inline]
    pub fn ray_inside(&self, o: Vec2, dir: Vec2, max: f64) -> Option<f64> {
        let oc = o - self.c;
        let b = oc.dot(dir);
        let c = oc.norm2() - self.r * self.r;
        if c >= 0.0 {
            return Some(0.0); // origin already in the solid
        }
        let t = -b + (b * b - c).sqrt();
        (t <= max).then_some(t)
    }
}

/// Wraps an angle to `[-π, π]`.
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if (-PI..=PI).contains(&a) {
        return a;
    }
    let w = (a + PI).rem_euclid(TAU) - PI;
    // rem_euclid maps to [0, 2π), so w is in [-π, π).
    w
}

// The tests of this module: tests/integration/geometry.rs.
