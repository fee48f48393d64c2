//! Arenas as data: a TOML format, its validation, and the built-in presets.
//!
//! An arena file lists walls (polylines, rectangles, circular enclosures), obstacles (cylinders,
//! boxes), dark floor tracks (polylines with a width, rings) and a start pose:
//!
//! ```toml
//! name = "example"
//! description = "a 1 m box with one cylinder and a ring track"
//! [[rectangle]]          # a walled rectangle outline
//! min = [0.0, 0.0]
//! max = [1.0, 1.0]
//! [[wall]]               # a polyline wall; two points make one segment
//! points = [[0.5, 0.0], [0.5, 0.4]]
//! [[cylinder]]
//! center = [0.25, 0.75]
//! radius = 0.04
//! [[box]]
//! center = [0.75, 0.75]
//! size = [0.1, 0.05]
//! angle_deg = 30.0
//! [[ring]]               # a dark ring on the floor
//! center = [0.5, 0.5]
//! radius = 0.3
//! width = 0.05
//! [start]
//! x = 0.25
//! y = 0.25
//! theta_deg = 0.0
//! ```
//!
//! Every file is parsed into [`ArenaSpec`] (what the user wrote) and then compiled into an
//! [`Arena`] (segments and circles ready for ray casting) after [`ArenaSpec::validate`] has checked
//! every field. Errors name the file, the field and the fix.

use serde::{Deserialize, Serialize};
use std::path::Path;

use crate::error::SimError;
use crate::geometry::{Circle, Segment, Vec2};

/// A polyline wall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Two or more points, metres.
    pub points: Vec<[f64; 2]>,
    /// Join the last point to the first (default false).
    #[serde(default)]
    pub closed: bool,
}

/// A walled, axis-aligned rectangle outline (the robot lives inside or outside it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RectangleSpec {
    /// Lower-left corner `[x, y]`, metres.
    pub min: [f64; 2],
    /// Upper-right corner `[x, y]`, metres.
    pub max: [f64; 2],
}

/// A circular wall enclosing the arena (the robot lives inside).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnclosureSpec {
    /// Centre `[x, y]`, metres.
    pub center: [f64; 2],
    /// Radius of the wall, metres.
    pub radius: f64,
}

/// A solid cylinder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CylinderSpec {
    /// Centre `[x, y]`, metres.
    pub center: [f64; 2],
    /// Radius, metres.
    pub radius: f64,
}

/// A solid box (rectangle seen from above), rotated by `angle_deg` about its centre.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    /// Centre `[x, y]`, metres.
    pub center: [f64; 2],
    /// Full width (along the box's x axis) and height, metres.
    pub size: [f64; 2],
    /// Rotation, degrees counter-clockwise (default 0).
    #[serde(default)]
    pub angle_deg: f64,
}

/// A dark track on the floor along a polyline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackSpec {
    /// Two or more points of the track's centre line, metres.
    pub points: Vec<[f64; 2]>,
    /// Full width of the track, metres.
    pub width: f64,
    /// Join the last point to the first (default false).
    #[serde(default)]
    pub closed: bool,
}

/// A dark ring on the floor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RingSpec {
    /// Centre `[x, y]`, metres.
    pub center: [f64; 2],
    /// Radius of the ring's centre line, metres.
    pub radius: f64,
    /// Full width of the ring, metres.
    pub width: f64,
}

/// The robot's start pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartSpec {
    /// Position x, metres.
    pub x: f64,
    /// Position y, metres.
    pub y: f64,
    /// Heading, degrees counter-clockwise from +x (default 0).
    #[serde(default)]
    pub theta_deg: f64,
}

/// An arena as written in a file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArenaSpec {
    /// The arena's name (a preset's name for the presets).
    pub name: String,
    /// One line on what the arena is for, shown by `goalrl arena list`.
    #[serde(default)]
    pub description: String,
    /// Walled rectangle outlines (`[[rectangle]]`).
    #[serde(default)]
    pub rectangle: Vec<RectangleSpec>,
    /// Polyline walls (`[[wall]]`).
    #[serde(default)]
    pub wall: Vec<WallSpec>,
    /// Circular walls enclosing the arena (`[[enclosure]]`).
    #[serde(default)]
    pub enclosure: Vec<EnclosureSpec>,
    /// Solid cylinders (`[[cylinder]]`).
    #[serde(default)]
    pub cylinder: Vec<CylinderSpec>,
    /// Solid, possibly rotated boxes (`[[box]]`).
    #[serde(default, rename = "box")]
    pub boxes: Vec<BoxSpec>,
    /// Dark floor tracks along polylines (`[[track]]`).
    #[serde(default)]
    pub track: Vec<TrackSpec>,
    /// Dark floor rings (`[[ring]]`).
    #[serde(default)]
    pub ring: Vec<RingSpec>,
    /// The robot's start pose (`[start]`).
    pub start: StartSpec,
}

/// A dark floor region, compiled.
#[derive(Debug, Clone, PartialEq)]
pub enum Track {
    /// Points within `half_width` of any of the segments.
    Polyline {
        /// The track's centre line.
        segments: Vec<Segment>,
        /// Half the track's width, metres.
        half_width: f64,
    },
    /// Points whose distance to `center` is within `half_width` of `radius`.
    Ring {
        /// Centre.
        center: Vec2,
        /// Radius of the centre line, metres.
        radius: f64,
        /// Half the ring's width, metres.
        half_width: f64,
    },
}

impl Track {
    /// Whether the floor at `p` is dark.
    #[inline]
    pub fn contains(&self, p: Vec2) -> bool {
        match self {
            Track::Polyline { segments, half_width } => {
                let hw2 = half_width * half_width;
                segments.iter().any(|s| s.dist2(p) <= hw2)
            }
            Track::Ring {
                center,
                radius,
                half_width,
            } => ((p - *center).norm() - radius).abs() <= *half_width,
        }
    }
}

/// A compiled arena: the geometry the simulator casts rays and collides against.
#[derive(Debug, Clone, PartialEq)]
pub struct Arena {
    /// The arena's name.
    pub name: String,
    /// What the arena is for.
    pub description: String,
    /// All straight walls, including rectangle outlines and box sides.
    pub segments: Vec<Segment>,
    /// Solid discs (cylinders).
    pub cylinders: Vec<Circle>,
    /// Circular walls that enclose the arena.
    pub enclosures: Vec<Circle>,
    /// Dark floor regions, read by the ground sensors.
    pub tracks: Vec<Track>,
    /// Start pose `(x, y, θ)`, θ in radians.
    pub start: (f64, f64, f64),
    /// Bounding box of all geometry `(min, max)`, for drawing and opportunity maps.
    pub bounds: (Vec2, Vec2),
    /// The spec this arena was compiled from.
    pub spec: ArenaSpec,
}

/// The built-in presets: `(name, TOML text)`.
pub const PRESETS: [(&str, &str); 5] = [
    ("open-5m", include_str!("../arenas/open-5m.toml")),
    ("small-25cm", include_str!("../arenas/small-25cm.toml")),
    ("maze", include_str!("../arenas/maze.toml")),
    ("obstacles", include_str!("../arenas/obstacles.toml")),
    ("circular-track", include_str!("../arenas/circular-track.toml")),
];

/// The largest coordinate an arena may use, metres: 200 times the paper's 5 m arena. Larger
/// numbers are refused as such (a ±1e308 rectangle would otherwise overflow to infinite sizes).
pub const MAX_EXTENT: f64 = 1000.0;

fn v(p: [f64; 2]) -> Vec2 {
    Vec2::new(p[0], p[1])
}

/// The most shapes an arena may have ([`Arena::shapes`]). A step costs time by the shapes
/// (each of the 8 rays and the collision test visits every one), and goal screening's
/// opportunity maps more so. Measured on an AMD EPYC core with 1,000 shapes: a 25,000-step trial
/// took 3.8 s and `goals generate` 504 s; at this limit `goals generate` took 59 s (beside a
/// build). 50,000 cylinders made screening hang.
pub const MAX_SHAPES: usize = 200;

/// The shapes of the `maze` preset, quoted in the limit's fix (checked by a test).
#[doc(hidden)] // public for tests/integration/arena.rs only, not part of the API
pub const PAPER_MAZE_SHAPES: usize = 7;

/// The field checks every shape shares, with the file's name for the messages.
struct Check<'a> {
    origin: &'a str,
}

impl Check<'_> {
    fn bad(&self, field: String, problem: String, fix: &str) -> SimError {
        SimError::Invalid {
            origin: self.origin.to_string(),
            field,
            problem,
            fix: fix.to_string(),
        }
    }

    /// Angles in degrees: finite.
    fn finite_angle(&self, field: String, xs: &[f64]) -> Result<(), SimError> {
        if xs.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(self.bad(
                field,
                "is not a finite number".into(),
                "write a finite number of degrees (no nan or inf)",
            ))
        }
    }

    /// Coordinates: finite and within MAX_EXTENT of the origin, so that sizes, rays and grids
    /// computed from them stay finite and small (an absurd size is refused as such, not as an
    /// arena that happens to be open).
    fn finite(&self, field: String, xs: &[f64]) -> Result<(), SimError> {
        match xs.iter().find(|x| !(x.is_finite() && x.abs() <= MAX_EXTENT)) {
            None => Ok(()),
            Some(x) if x.is_finite() => Err(self.bad(
                field,
                format!("is {x:e} m, beyond the ±{MAX_EXTENT} m an arena may span"),
                "give coordinates in metres within ±1000 (the e-puck is 7 cm across)",
            )),
            Some(_) => Err(self.bad(
                field,
                "is not a finite number".into(),
                "write a finite number of metres (no nan or inf)",
            )),
        }
    }

    /// Sizes: finite, positive, at most twice MAX_EXTENT.
    fn positive(&self, field: String, x: f64) -> Result<(), SimError> {
        if x.is_finite() && x > 0.0 && x <= 2.0 * MAX_EXTENT {
            Ok(())
        } else if x.is_finite() && x > 0.0 {
            Err(self.bad(
                field,
                format!("is {x:e} m, beyond the {} m an arena may span", 2.0 * MAX_EXTENT),
                "give a size in metres of at most 2000",
            ))
        } else {
            Err(self.bad(field, format!("must be > 0, got {x}"), "give a positive size in metres"))
        }
    }

    /// A polyline's points: at least two, every coordinate [`finite`](Self::finite).
    fn polyline(&self, field: String, points: &[[f64; 2]], fix: &str) -> Result<(), SimError> {
        if points.len() < 2 {
            return Err(self.bad(field, format!("has {} point(s)", points.len()), fix));
        }
        let flat: Vec<f64> = points.iter().flatten().copied().collect();
        self.finite(field, &flat)
    }
}

/// The segments joining consecutive points, and the last to the first when `closed` (and there
/// are more than two points).
fn polyline(points: &[[f64; 2]], closed: bool) -> Vec<Segment> {
    let mut segs: Vec<Segment> = points.windows(2).map(|p| Segment::new(v(p[0]), v(p[1]))).collect();
    if closed && points.len() > 2 {
        segs.push(Segment::new(v(points[points.len() - 1]), v(points[0])));
    }
    segs
}

/// The four sides of the quadrilateral `corners`, in order.
fn outline(corners: [Vec2; 4]) -> [Segment; 4] {
    std::array::from_fn(|i| Segment::new(corners[i], corners[(i + 1) % 4]))
}

/// Bounds of everything solid, and the start position.
fn bounds<'a>(segments: &[Segment], circles: impl Iterator<Item = &'a Circle>, start: Vec2) -> (Vec2, Vec2) {
    let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    let mut grow = |p: Vec2| {
        lo = Vec2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Vec2::new(hi.x.max(p.x), hi.y.max(p.y));
    };
    for s in segments {
        grow(s.a);
        grow(s.b);
    }
    for c in circles {
        grow(c.c - Vec2::new(c.r, c.r));
        grow(c.c + Vec2::new(c.r, c.r));
    }
    grow(start);
    (lo, hi)
}

impl RectangleSpec {
    /// `rectangle[i]`: finite corners, `max` above `min` on both axes.
    fn check(&self, c: &Check, i: usize) -> Result<(), SimError> {
        let (min, max) = (self.min, self.max);
        c.finite(format!("rectangle[{i}]"), &[min[0], min[1], max[0], max[1]])?;
        if !(max[0] > min[0] && max[1] > min[1]) {
            return Err(c.bad(
                format!("rectangle[{i}].max"),
                "must be greater than min on both axes".into(),
                "swap min and max or fix the corner coordinates",
            ));
        }
        Ok(())
    }

    /// The outline's four walls, counter-clockwise from `min`.
    fn segments(&self) -> [Segment; 4] {
        let (a, b) = (self.min, self.max);
        outline([[a[0], a[1]], [b[0], a[1]], [b[0], b[1]], [a[0], b[1]]].map(v))
    }
}

impl WallSpec {
    /// `wall[i]`: two or more finite points.
    fn check(&self, c: &Check, i: usize) -> Result<(), SimError> {
        c.polyline(
            format!("wall[{i}].points"),
            &self.points,
            "give at least two points, e.g. points = [[0, 0], [1, 0]]",
        )
    }

    /// The polyline's segments.
    fn segments(&self) -> Vec<Segment> {
        polyline(&self.points, self.closed)
    }
}

impl EnclosureSpec {
    /// `enclosure[i]`: a finite centre, a positive radius.
    fn check(&self, c: &Check, i: usize) -> Result<(), SimError> {
        c.finite(format!("enclosure[{i}].center"), &self.center)?;
        c.positive(format!("enclosure[{i}].radius"), self.radius)
    }

    fn circle(&self) -> Circle {
        Circle {
            c: v(self.center),
            r: self.radius,
        }
    }
}

impl CylinderSpec {
    /// `cylinder[i]`: a finite centre, a positive radius.
    fn check(&self, c: &Check, i: usize) -> Result<(), SimError> {
        c.finite(format!("cylinder[{i}].center"), &self.center)?;
        c.positive(format!("cylinder[{i}].radius"), self.radius)
    }

    fn circle(&self) -> Circle {
        Circle {
            c: v(self.center),
            r: self.radius,
        }
    }
}

impl BoxSpec {
    /// `box[i]`: a finite centre and angle, positive sizes.
    fn check(&self, c: &Check, i: usize) -> Result<(), SimError> {
        c.finite(format!("box[{i}].center"), &self.center)?;
        c.finite_angle(format!("box[{i}].angle_deg"), &[self.angle_deg])?;
        c.positive(format!("box[{i}].size[0]"), self.size[0])?;
        c.positive(format!("box[{i}].size[1]"), self.size[1])
    }

    /// The box's four sides, rotated about its centre.
    fn segments(&self) -> [Segment; 4] {
        let (c, s) = (self.angle_deg.to_radians().cos(), self.angle_deg.to_radians().sin());
        let (hx, hy) = (self.size[0] / 2.0, self.size[1] / 2.0);
        outline(
            [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)].map(|(x, y)| v(self.center) + Vec2::new(x, y).rotate(c, s)),
        )
    }
}

impl TrackSpec {
    /// `track[i]`: two or more finite points, a positive width.
    fn check(&self, c: &Check, i: usize) -> Result<(), SimError> {
        c.polyline(format!("track[{i}].points"), &self.points, "give at least two points")?;
        c.positive(format!("track[{i}].width"), self.width)
    }

    fn track(&self) -> Track {
        Track::Polyline {
            segments: polyline(&self.points, self.closed),
            half_width: self.width / 2.0,
        }
    }
}

impl RingSpec {
    /// `ring[i]`: a finite centre, a positive radius and width.
    fn check(&self, c: &Check, i: usize) -> Result<(), SimError> {
        c.finite(format!("ring[{i}].center"), &self.center)?;
        c.positive(format!("ring[{i}].radius"), self.radius)?;
        c.positive(format!("ring[{i}].width"), self.width)
    }

    fn track(&self) -> Track {
        Track::Ring {
            center: v(self.center),
            radius: self.radius,
            half_width: self.width / 2.0,
        }
    }
}

impl StartSpec {
    /// `start`: a finite position and heading (whether the robot fits there is checked on the
    /// compiled geometry, [`ArenaSpec::check_start_pose`]).
    fn check(&self, c: &Check) -> Result<(), SimError> {
        c.finite("start".into(), &[self.x, self.y])?;
        c.finite_angle("start.theta_deg".into(), &[self.theta_deg])
    }

    fn position(&self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }

    /// `(x, y, θ)`, θ in radians.
    fn pose(&self) -> (f64, f64, f64) {
        (self.x, self.y, self.theta_deg.to_radians())
    }
}

impl ArenaSpec {
    /// Parses TOML text; `origin` names the file in error messages.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, SimError> {
        toml::from_str(text).map_err(|e| SimError::Parse {
            origin: origin.to_string(),
            message: crate::input::toml_message(origin, text, &e),
        })
    }

    /// Checks every field: finite numbers, positive sizes, enough points, a start pose that is
    /// free and enclosed. `body_radius` is the robot's, for the start-pose check.
    ///
    /// One step per kind of entry, the first error returned: the texts, then each shape kind
    /// (rectangles, walls, enclosures, cylinders, boxes, tracks, rings: each kind's `check`),
    /// the start pose's numbers, that there are walls at all, and last the start pose against
    /// the compiled geometry (the robot fits there, and the walls enclose it).
    pub fn validate(&self, origin: &str, body_radius: f64) -> Result<(), SimError> {
        let c = Check { origin };
        self.check_texts(&c)?;
        for (i, r) in self.rectangle.iter().enumerate() {
            r.check(&c, i)?;
        }
        for (i, w) in self.wall.iter().enumerate() {
            w.check(&c, i)?;
        }
        for (i, e) in self.enclosure.iter().enumerate() {
            e.check(&c, i)?;
        }
        for (i, cy) in self.cylinder.iter().enumerate() {
            cy.check(&c, i)?;
        }
        for (i, b) in self.boxes.iter().enumerate() {
            b.check(&c, i)?;
        }
        for (i, t) in self.track.iter().enumerate() {
            t.check(&c, i)?;
        }
        for (i, r) in self.ring.iter().enumerate() {
            r.check(&c, i)?;
        }
        self.start.check(&c)?;
        if self.rectangle.is_empty() && self.wall.is_empty() && self.enclosure.is_empty() {
            return Err(c.bad(
                "rectangle".into(),
                "the arena has no walls".into(),
                "add a [[rectangle]] outline, an [[enclosure]] or [[wall]] polylines around the start",
            ));
        }
        // The compiled geometry answers the remaining questions.
        let arena = self.compile_unchecked();
        let shapes = arena.shapes();
        if shapes > MAX_SHAPES {
            return Err(c.bad(
                "wall".into(),
                format!(
                    "the arena has {shapes} shapes (wall segments, box and rectangle sides, cylinders, enclosures, \
                     tracks), more than the {MAX_SHAPES} allowed: every sensor ray and collision test visits each"
                ),
                &format!(
                    "use at most {MAX_SHAPES} shapes (the paper's maze has {})",
                    PAPER_MAZE_SHAPES
                ),
            ));
        }
        self.check_start_pose(&c, &arena, body_radius)
    }

    /// The name is given, and the name and description are printable text.
    fn check_texts(&self, c: &Check) -> Result<(), SimError> {
        if self.name.trim().is_empty() {
            return Err(c.bad("name".into(), "is empty".into(), "give the arena a name"));
        }
        for (field, text) in [("name", &self.name), ("description", &self.description)] {
            crate::input::check_text(text).map_err(|p| c.bad(field.into(), p, crate::input::TEXT_FIX))?;
        }
        Ok(())
    }

    /// The robot fits at the start pose (no wall or obstacle within its radius), and the start
    /// is enclosed: rays in every direction from it hit something.
    fn check_start_pose(&self, c: &Check, arena: &Arena, body_radius: f64) -> Result<(), SimError> {
        let p = Vec2::new(self.start.x, self.start.y);
        if let Some(d) = arena.clearance(p) {
            if d < body_radius {
                return Err(c.bad(
                    "start".into(),
                    format!(
                        "the robot (radius {body_radius} m) at ({}, {}) overlaps a wall or obstacle (clearance {d:.4} m)",
                        self.start.x, self.start.y
                    ),
                    "move the start pose into free space",
                ));
            }
        }
        for k in 0..32 {
            let a = k as f64 * std::f64::consts::TAU / 32.0;
            let dir = Vec2::new(a.cos(), a.sin());
            if arena.ray(p, dir, 1e6).is_none() {
                return Err(c.bad(
                    "start".into(),
                    format!(
                        "the arena is open: a ray from the start at {:.0}° escapes",
                        a.to_degrees()
                    ),
                    "close the walls around the start pose (e.g. with a [[rectangle]])",
                ));
            }
        }
        Ok(())
    }

    /// The geometry, without the checks: one step per shape kind, in a fixed order (straight
    /// walls from rectangles, polylines and boxes; cylinders; enclosures; tracks from polylines
    /// and rings), then the bounds.
    fn compile_unchecked(&self) -> Arena {
        let mut segments = Vec::new();
        for r in &self.rectangle {
            segments.extend(r.segments());
        }
        for w in &self.wall {
            segments.extend(w.segments());
        }
        for b in &self.boxes {
            segments.extend(b.segments());
        }
        let cylinders: Vec<Circle> = self.cylinder.iter().map(CylinderSpec::circle).collect();
        let enclosures: Vec<Circle> = self.enclosure.iter().map(EnclosureSpec::circle).collect();
        let tracks: Vec<Track> = (self.track.iter().map(TrackSpec::track))
            .chain(self.ring.iter().map(RingSpec::track))
            .collect();
        let bounds = bounds(&segments, cylinders.iter().chain(&enclosures), self.start.position());
        Arena {
            name: self.name.clone(),
            description: self.description.clone(),
            segments,
            cylinders,
            enclosures,
            tracks,
            start: self.start.pose(),
            bounds,
            spec: self.clone(),
        }
    }

    /// Validates and compiles.
    pub fn compile(&self, origin: &str, body_radius: f64) -> Result<Arena, SimError> {
        self.validate(origin, body_radius)?;
        Ok(self.compile_unchecked())
    }
}

/// The error for `name`, neither a preset nor a file; with the preset it misspells, if any.
fn unknown_preset(name: &str) -> SimError {
    let presets: Vec<&str> = PRESETS.iter().map(|p| p.0).collect();
    SimError::UnknownPreset {
        name: name.to_string(),
        suggestion: crate::input::misspelt(name, &presets).map(str::to_string),
        known: presets.join(", "),
    }
}

impl Arena {
    /// Its shapes: wall segments (rectangle and box sides included), cylinders, enclosures and
    /// tracks; at most [`MAX_SHAPES`].
    pub fn shapes(&self) -> usize {
        self.segments.len() + self.cylinders.len() + self.enclosures.len() + self.tracks.len()
    }

    /// A built-in preset by name.
    pub fn preset(name: &str) -> Result<Arena, SimError> {
        let (_, text) = PRESETS
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| unknown_preset(name))?;
        let origin = format!("preset {name}");
        ArenaSpec::from_toml(text, &origin)?.compile(&origin, crate::EpuckParams::default().body_radius)
    }

    /// A preset name, or else a path to a TOML file.
    pub fn load(name_or_path: &str, body_radius: f64) -> Result<Arena, SimError> {
        if PRESETS.iter().any(|(n, _)| *n == name_or_path) {
            return Arena::preset(name_or_path);
        }
        let path = Path::new(name_or_path);
        if !path.exists() {
            return Err(unknown_preset(name_or_path));
        }
        let text = crate::input::read_config(path).map_err(|message| SimError::Io {
            file: name_or_path.to_string(),
            message,
        })?;
        ArenaSpec::from_toml(&text, name_or_path)?.compile(name_or_path, body_radius)
    }

    /// Distance from `p` to the nearest solid surface, or `None` when the arena has no geometry.
    pub fn clearance(&self, p: Vec2) -> Option<f64> {
        let mut best = f64::INFINITY;
        for s in &self.segments {
            best = best.min(s.dist2(p).sqrt());
        }
        for c in &self.cylinders {
            best = best.min((p - c.c).norm() - c.r);
        }
        for e in &self.enclosures {
            best = best.min(e.r - (p - e.c).norm());
        }
        best.is_finite().then_some(best)
    }

    /// First hit along a ray over all geometry.
    pub fn ray(&self, o: Vec2, dir: Vec2, max: f64) -> Option<f64> {
        let mut best: Option<f64> = None;
        let mut take = |t: Option<f64>| {
            if let Some(t) = t {
                best = Some(best.map_or(t, |b: f64| b.min(t)));
            }
        };
        for s in &self.segments {
            take(s.ray(o, dir, max));
        }
        for c in &self.cylinders {
            take(c.ray_outside(o, dir, max));
        }
        for e in &self.enclosures {
            take(e.ray_inside(o, dir, max));
        }
        best
    }

    /// Whether the floor at `p` is dark (on any track).
    pub fn is_dark(&self, p: Vec2) -> bool {
        self.tracks.iter().any(|t| t.contains(p))
    }

    /// Whether a disc of `radius` at `p` overlaps no wall or obstacle.
    pub fn is_free(&self, p: Vec2, radius: f64) -> bool {
        self.clearance(p).is_none_or(|d| d >= radius)
    }
}

// The tests of this module: tests/integration/arena.rs.
