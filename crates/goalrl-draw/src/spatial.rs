//! What every drawing of the arena shares, and the two figures of recorded runs: a trajectory in
//! its arena ([`trajectory_svg`]) and opportunity maps ([`heatmaps_svg`]).
//!
//! Every spatial figure has axes in metres (the arena's own coordinates, round ticks below and
//! to the left) *and* a scale bar, and a legend of what it draws: walls as lines, solid
//! obstacles (boxes and cylinders alike) filled, dark floor tracks, the markers. Boxes used to
//! be drawn as their four sides only, so that they looked hollow beside filled cylinders; both
//! are solid to the robot, so both are filled now.
//!
//! Long paths. 25,000 steps in the 0.25 m arena drew a tangle in which nothing could be read.
//! A path is drawn with time as colour (light blue at its start to dark blue at its end, a ramp
//! in the legend labelled with its steps); when the path is longer than [`RECENT_WIDTHS`] arena
//! widths, only its last part of that length is coloured and the rest is drawn faint grey under
//! it, so that where the robot went at all stays visible while what it did lately can be
//! followed. The legend says which steps are coloured.

use crate::legend::{Legend, Swatch};
use crate::text::{esc, fit, label, tooltip, Font};
use crate::{header, nice_step, sequential, thousands};
use goalrl::goals::opportunity::Grid;
use goalrl_sim::{RobotState, Simulator, Track, Vec2};
use std::fmt::Write;

/// The colour of walls and obstacles.
pub(crate) const WALL: &str = "#c0562f";
/// The colour of dark floor tracks.
pub(crate) const TRACK: &str = "#333";
/// Room at the left of an arena for the y axis's tick labels and title, pixels.
pub(crate) const AXIS_LEFT: f64 = 56.0;
/// Room below an arena for the x axis's tick labels and title, pixels.
pub(crate) const AXIS_BELOW: f64 = 38.0;
/// A path longer than this many arena widths is coloured over its last part of that length
/// only, the rest drawn faint (see the module).
pub const RECENT_WIDTHS: f64 = 10.0;

/// Maps arena metres to SVG pixels (y up in the arena, down in SVG).
#[derive(Debug, Clone, Copy)]
pub(crate) struct View {
    /// The arena point drawn at `(left, bottom)`.
    pub lo: Vec2,
    /// Pixels per metre.
    pub scale: f64,
    /// Pixels: where `lo` is drawn.
    pub left: f64,
    pub bottom: f64,
    /// When set, only what lies within this window is drawn (lines clipped to it): see
    /// [`Window`].
    pub window: Option<Window>,
}

/// A rectangle of the arena, metres, that a view draws within: an inset's.
///
/// Why the drawing code clips instead of leaving it to an SVG clip path alone: resvg rasterises
/// a clipped group on a layer the size of the group's content, so the 5 m arena's walls at the
/// inset's zoom (some 5,600 px long) made a layer of 5,600 px square and a frame took 300 ms
/// instead of 10. Lines are cut to the window (a margin beyond it, so that their caps stay
/// outside), circles outside it are left out and circular walls and tracks drawn as polylines;
/// the SVG clip path then trims the margin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Window {
    pub lo: Vec2,
    pub hi: Vec2,
}

impl Window {
    /// The part of segment `a`–`b` within the window (Liang–Barsky), if any.
    pub fn clip(&self, a: Vec2, b: Vec2) -> Option<(Vec2, Vec2)> {
        let d = b - a;
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        for (p, q) in [
            (-d.x, a.x - self.lo.x),
            (d.x, self.hi.x - a.x),
            (-d.y, a.y - self.lo.y),
            (d.y, self.hi.y - a.y),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else if p < 0.0 {
                t0 = t0.max(q / p);
            } else {
                t1 = t1.min(q / p);
            }
            if t0 > t1 {
                return None;
            }
        }
        // The ends themselves where they are inside (no rounding).
        let p = if t0 > 0.0 { a + d * t0 } else { a };
        let q = if t1 < 1.0 { a + d * t1 } else { b };
        Some((p, q))
    }

    /// Whether a disc at `c` of radius `r` reaches into the window.
    pub fn touches(&self, c: Vec2, r: f64) -> bool {
        let dx = (self.lo.x - c.x).max(c.x - self.hi.x).max(0.0);
        let dy = (self.lo.y - c.y).max(c.y - self.hi.y).max(0.0);
        dx * dx + dy * dy <= r * r
    }
}

/// Segments of a circle for drawing it within a [`Window`] (chords off it by under 0.01 mm for a
/// radius of a metre).
const CIRCLE_SEGMENTS: usize = 720;

/// The circle at `c` of radius `r` as [`CIRCLE_SEGMENTS`] points, closed.
fn circle_points(c: Vec2, r: f64) -> Vec<(f64, f64)> {
    (0..=CIRCLE_SEGMENTS)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / CIRCLE_SEGMENTS as f64;
            (c.x + r * a.cos(), c.y + r * a.sin())
        })
        .collect()
}

impl View {
    /// A point's pixels.
    pub fn p(&self, v: Vec2) -> (f64, f64) {
        (
            self.left + (v.x - self.lo.x) * self.scale,
            self.bottom - (v.y - self.lo.y) * self.scale,
        )
    }

    /// Segment `a`–`b` as far as the view draws it: whole, or its part within the window.
    pub fn visible(&self, a: Vec2, b: Vec2) -> Option<(Vec2, Vec2)> {
        match &self.window {
            None => Some((a, b)),
            Some(w) => w.clip(a, b),
        }
    }

    /// A view fitting `sim`'s arena in `size` pixels, its top left corner at `(left, top)`;
    /// with the arena's width and height, pixels.
    pub fn fit(sim: &Simulator, size: f64, (left, top): (f64, f64)) -> (Self, f64, f64) {
        let (lo, hi) = sim.arena().bounds;
        let scale = size / (hi.x - lo.x).max(hi.y - lo.y);
        let (w, h) = ((hi.x - lo.x) * scale, (hi.y - lo.y) * scale);
        let v = View {
            lo,
            scale,
            left,
            bottom: top + h,
            window: None,
        };
        (v, w, h)
    }
}

/// Round ticks of `step` within `[a, b]`.
fn ticks_within(a: f64, b: f64, step: f64) -> Vec<f64> {
    let (k0, k1) = ((a / step - 1e-9).ceil() as i64, (b / step + 1e-9).floor() as i64);
    (k0..=k1).map(|k| k as f64 * step).collect()
}

/// Decimals that show a multiple of `step`.
fn decimals(step: f64) -> usize {
    if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    }
}

/// Axes in metres around the arena of view `v` (bounds `lo`–`hi`): round ticks (about five)
/// below and to the left, their values, and the titles `x (m)` and `y (m)`.
pub(crate) fn metre_axes(s: &mut String, v: &View, (lo, hi): (Vec2, Vec2)) {
    let step = nice_step((hi.x - lo.x).max(hi.y - lo.y) / 5.0);
    let d = decimals(step);
    let ((x0, y0), (x1, y1)) = (v.p(lo), v.p(hi));
    s.push_str(r##"<g font-size="10" fill="#444">"##);
    for t in ticks_within(lo.x, hi.x, step) {
        let (px, _) = v.p(Vec2::new(t, lo.y));
        let _ = write!(
            s,
            r##"<line x1="{px:.1}" y1="{:.1}" x2="{px:.1}" y2="{:.1}" stroke="#888"/><text x="{px:.1}" y="{:.1}" text-anchor="middle">{t:.d$}</text>"##,
            y0 + 3.0,
            y0 + 8.0,
            y0 + 19.0
        );
    }
    for t in ticks_within(lo.y, hi.y, step) {
        let (_, py) = v.p(Vec2::new(lo.x, t));
        let _ = write!(
            s,
            r##"<line x1="{:.1}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="#888"/><text x="{:.1}" y="{:.1}" text-anchor="end">{t:.d$}</text>"##,
            x0 - 3.0,
            x0 - 8.0,
            x0 - 10.0,
            py + 3.5
        );
    }
    let _ = writeln!(
        s,
        r##"<text x="{:.1}" y="{:.1}" font-size="11" text-anchor="middle">x (m)</text><text transform="translate({:.1},{:.1}) rotate(-90)" font-size="11" text-anchor="middle">y (m)</text></g>"##,
        (x0 + x1) / 2.0,
        y0 + 33.0,
        x0 - 42.0,
        (y0 + y1) / 2.0
    );
}

/// The length of [`scale_bar`]'s bar for an arena `width_m` wide: a round length near a fifth
/// of it, metres.
pub(crate) fn scale_length(width_m: f64) -> f64 {
    nice_step(width_m / 5.0)
}

/// A scale bar of [`scale_length`] ending at `(right, y)`, pixels, labelled above in cm or m;
/// returns its length, pixels.
pub(crate) fn scale_bar(s: &mut String, v: &View, width_m: f64, right: f64, y: f64) -> f64 {
    let len = scale_length(width_m);
    let px = len * v.scale;
    let x = right - px;
    let label = if len < 1.0 {
        format!("{} cm", (len * 100.0 * 1e6).round() / 1e6)
    } else {
        format!("{len} m")
    };
    let _ = writeln!(
        s,
        r##"<g stroke="#222" stroke-width="2"><line x1="{x:.1}" y1="{y:.1}" x2="{right:.1}" y2="{y:.1}"/><line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}"/><line x1="{right:.1}" y1="{:.1}" x2="{right:.1}" y2="{:.1}"/></g><text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle" fill="#222">{label}</text>"##,
        y - 4.0,
        y + 4.0,
        y - 4.0,
        y + 4.0,
        x + px / 2.0,
        y - 8.0
    );
    px
}

/// The dark floor tracks.
pub(crate) fn tracks(s: &mut String, sim: &Simulator, v: &View) {
    let scale = v.scale;
    for t in &sim.arena().tracks {
        match t {
            Track::Polyline { segments, half_width } => {
                for sg in segments {
                    let Some((p, q)) = v.visible(sg.a, sg.b) else { continue };
                    let ((x1, y1), (x2, y2)) = (v.p(p), v.p(q));
                    let _ = writeln!(
                        s,
                        r##"<line x1="{x1:.2}" y1="{y1:.2}" x2="{x2:.2}" y2="{y2:.2}" stroke="{TRACK}" stroke-width="{:.2}" stroke-linecap="round"/>"##,
                        2.0 * half_width * scale
                    );
                }
            }
            Track::Ring {
                center,
                radius,
                half_width,
            } if v.window.is_some() => {
                path(
                    s,
                    v,
                    &circle_points(*center, *radius),
                    TRACK,
                    2.0 * half_width * scale,
                    1.0,
                );
            }
            Track::Ring {
                center,
                radius,
                half_width,
            } => {
                let (cx, cy) = v.p(*center);
                let _ = writeln!(
                    s,
                    r##"<circle cx="{cx:.2}" cy="{cy:.2}" r="{:.2}" fill="none" stroke="{TRACK}" stroke-width="{:.2}"/>"##,
                    radius * scale,
                    2.0 * half_width * scale
                );
            }
        }
    }
}

/// Walls (lines), boxes and cylinders (filled: solid obstacles) and enclosures (circular walls).
pub(crate) fn walls(s: &mut String, sim: &Simulator, v: &View) {
    let a = sim.arena();
    for sg in &a.segments {
        let Some((p, q)) = v.visible(sg.a, sg.b) else { continue };
        let ((x1, y1), (x2, y2)) = (v.p(p), v.p(q));
        let _ = writeln!(
            s,
            r##"<line x1="{x1:.2}" y1="{y1:.2}" x2="{x2:.2}" y2="{y2:.2}" stroke="{WALL}" stroke-width="3" stroke-linecap="round"/>"##
        );
    }
    for b in &a.spec.boxes {
        let reach = 0.5 * b.size[0].hypot(b.size[1]);
        if v.window
            .is_some_and(|w| !w.touches(Vec2::new(b.center[0], b.center[1]), reach))
        {
            continue;
        }
        let (c, sn) = (b.angle_deg.to_radians().cos(), b.angle_deg.to_radians().sin());
        let (hx, hy) = (b.size[0] / 2.0, b.size[1] / 2.0);
        let centre = Vec2::new(b.center[0], b.center[1]);
        let mut pts = String::new();
        for (x, y) in [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)] {
            let (px, py) = v.p(centre + Vec2::new(x, y).rotate(c, sn));
            let _ = write!(pts, "{px:.2},{py:.2} ");
        }
        let _ = writeln!(s, r##"<polygon points="{}" fill="{WALL}"/>"##, pts.trim_end());
    }
    for c in &a.cylinders {
        if v.window.is_some_and(|w| !w.touches(c.c, c.r)) {
            continue;
        }
        let (cx, cy) = v.p(c.c);
        let _ = writeln!(
            s,
            r##"<circle cx="{cx:.2}" cy="{cy:.2}" r="{:.2}" fill="{WALL}"/>"##,
            c.r * v.scale
        );
    }
    for e in &a.enclosures {
        if v.window.is_some() {
            path(s, v, &circle_points(e.c, e.r), WALL, 3.0, 1.0);
            continue;
        }
        let (cx, cy) = v.p(e.c);
        let _ = writeln!(
            s,
            r##"<circle cx="{cx:.2}" cy="{cy:.2}" r="{:.2}" fill="none" stroke="{WALL}" stroke-width="3"/>"##,
            e.r * v.scale
        );
    }
}

/// The legend entries of what [`walls`] and [`tracks`] draw in `sim`'s arena, the kinds it
/// has only.
pub(crate) fn arena_legend(l: &mut Legend, sim: &Simulator) {
    let a = sim.arena();
    let boxes = a.spec.boxes.len();
    // Box sides are segments too: a wall entry only when there are walls besides them.
    if a.segments.len() > 4 * boxes || !a.enclosures.is_empty() {
        l.add(Swatch::Line(WALL, 3.0, "", 1.0), "wall");
    }
    let solid = match (boxes > 0, !a.cylinders.is_empty()) {
        (true, true) => Some("box, cylinder (solid obstacles)"),
        (true, false) => Some("box (solid obstacle)"),
        (false, true) => Some("cylinder (solid obstacle)"),
        (false, false) => None,
    };
    if let Some(t) = solid {
        l.add(Swatch::Fill(WALL, 1.0, "none"), t);
    }
    if !a.tracks.is_empty() {
        l.add(
            Swatch::Line(TRACK, 6.0, "", 1.0),
            "dark floor track (ground sensors read it)",
        );
    }
}

/// A polyline through arena points, `colour`, `width` pixels, `opacity`.
pub(crate) fn path(s: &mut String, v: &View, pts: &[(f64, f64)], colour: &str, width: f64, opacity: f64) {
    if pts.is_empty() {
        return;
    }
    let mut d = String::with_capacity(pts.len() * 14);
    match v.window {
        None => {
            for (i, &(x, y)) in pts.iter().enumerate() {
                let (px, py) = v.p(Vec2::new(x, y));
                let _ = write!(d, "{}{px:.1},{py:.1} ", if i == 0 { "M" } else { "L" });
            }
        }
        Some(w) => clipped_path(&mut d, v, &w, pts),
    }
    if d.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        r##"<path d="{}" fill="none" stroke="{colour}" stroke-width="{width}" stroke-opacity="{opacity}" stroke-linejoin="round"/>"##,
        d.trim_end()
    );
}

/// The path data of `pts` within window `w`: each piece inside it, a new subpath where the
/// path comes back in.
fn clipped_path(d: &mut String, v: &View, w: &Window, pts: &[(f64, f64)]) {
    let mut last: Option<Vec2> = None;
    for pair in pts.windows(2) {
        let (a, b) = (Vec2::new(pair[0].0, pair[0].1), Vec2::new(pair[1].0, pair[1].1));
        let Some((p, q)) = w.clip(a, b) else {
            last = None;
            continue;
        };
        if last != Some(p) {
            let (px, py) = v.p(p);
            let _ = write!(d, "M{px:.1},{py:.1} ");
        }
        let (qx, qy) = v.p(q);
        let _ = write!(d, "L{qx:.1},{qy:.1} ");
        last = Some(q);
    }
}

/// Time along a path as colour, `t` in [0, 1]: light blue at the start to dark blue at the end
/// (the latest steps the most salient); ordered in lightness, so readable in grey too.
pub(crate) fn time_colour(t: f64) -> (u8, u8, u8) {
    const STOPS: [(f64, f64, f64); 3] = [(150.0, 196.0, 222.0), (50.0, 128.0, 189.0), (8.0, 40.0, 95.0)];
    let t = t.clamp(0.0, 1.0) * 2.0;
    let i = (t.floor() as usize).min(1);
    let f = t - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The most pieces of one colour a path is drawn in.
const TIME_BINS: usize = 64;

/// The path `pts[from..]` with time as colour: at most [`TIME_BINS`] pieces, each in the
/// [`time_colour`] of its middle, joined end to start.
pub(crate) fn time_path(s: &mut String, v: &View, pts: &[(f64, f64)], from: usize) {
    let n = pts.len();
    if n < from + 2 {
        return;
    }
    let span = n - 1 - from;
    let bins = span.min(TIME_BINS);
    for b in 0..bins {
        let (i0, i1) = (from + b * span / bins, from + (b + 1) * span / bins);
        let (r, g, bl) = time_colour((b as f64 + 0.5) / bins as f64);
        path(s, v, &pts[i0..=i1], &format!("rgb({r},{g},{bl})"), 1.3, 1.0);
    }
}

/// Where a path's coloured part starts: 0 when the path is at most `limit` metres long, else
/// the first point of its last `limit` metres.
pub(crate) fn recent_start(pts: &[(f64, f64)], limit: f64) -> usize {
    let mut len = 0.0;
    for i in (1..pts.len()).rev() {
        let (a, b) = (pts[i - 1], pts[i]);
        len += ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        if len >= limit {
            return i - 1;
        }
    }
    0
}

/// The robot's outline at a pose: its body (radius to scale, so that the space it cannot enter
/// beside a wall shows) and a heading tick.
pub(crate) fn robot_outline(s: &mut String, sim: &Simulator, v: &View, r: &RobotState, colour: &str) {
    let (cx, cy) = v.p(r.position());
    let rad = sim.params().body_radius * v.scale;
    let (hx, hy) = v.p(r.position() + Vec2::new(r.theta.cos(), r.theta.sin()) * sim.params().body_radius);
    let _ = writeln!(
        s,
        r##"<circle cx="{cx:.2}" cy="{cy:.2}" r="{:.2}" fill="{colour}" fill-opacity="0.25" stroke="{colour}" stroke-width="2"/><line x1="{cx:.2}" y1="{cy:.2}" x2="{hx:.2}" y2="{hy:.2}" stroke="{colour}" stroke-width="2"/>"##,
        rad.max(3.0)
    );
}

/// A figure's title at the top left: `title` fit to one line of `width` pixels with `suffix`
/// (a note that must show, e.g. that rows were cut) whole after it; the whole text as a
/// tooltip.
pub(crate) fn title_line(s: &mut String, title: &str, suffix: &str, width: f64) {
    let font = Font::regular(14.0);
    let _ = writeln!(
        s,
        r##"<text x="20" y="22" font-size="14" fill="#222">{}{}{}</text>"##,
        tooltip(&format!("{title}{suffix}")),
        esc(&fit(title, (width - font.width(suffix)).max(width / 3.0), font)),
        esc(suffix)
    );
}

/// How [`trajectory_svg_with`] draws a path.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TrajectoryStyle {
    /// The steps the path spans (its points evenly spaced in time from step 0), so that the time
    /// legend reads in steps; `None`: it reads from start to end.
    pub steps: Option<u64>,
}

/// [`trajectory_svg_with`] with the default style (the time legend from start to end).
pub fn trajectory_svg(
    sim: &Simulator,
    points: &[[f32; 2]],
    ends: Option<(&RobotState, &RobotState)>,
    title: &str,
) -> String {
    trajectory_svg_with(sim, points, ends, title, &TrajectoryStyle::default())
}

/// A trajectory in its arena: the path with time as colour (only its last [`RECENT_WIDTHS`]
/// arena widths when it is longer, the rest faint: see the module), the robot's outline at the
/// start (green) and at the end (red), axes in metres, a legend of every mark and a scale bar.
/// `ends` are the robot at the start and at the end when known (otherwise the path's first and
/// last points are marked). The only text is `title`, a short identification: the caption
/// belongs to the report, once.
pub fn trajectory_svg_with(
    sim: &Simulator,
    points: &[[f32; 2]],
    ends: Option<(&RobotState, &RobotState)>,
    title: &str,
    style: &TrajectoryStyle,
) -> String {
    let (lo, hi) = sim.arena().bounds;
    let (v, w, _) = View::fit(sim, 640.0, (AXIS_LEFT, 36.0));
    let width = AXIS_LEFT + w + 20.0;
    let pts: Vec<(f64, f64)> = points.iter().map(|p| (f64::from(p[0]), f64::from(p[1]))).collect();
    let from = recent_start(&pts, RECENT_WIDTHS * (hi.x - lo.x).max(hi.y - lo.y));
    let legend = trajectory_legend(sim, &pts, from, ends.is_some(), style);
    let legend_top = v.bottom + AXIS_BELOW + 8.0;
    let bar_y = legend_top + legend.height(width - 40.0) + 22.0;
    let mut s = String::new();
    header(&mut s, width, bar_y + 12.0);
    title_line(&mut s, title, "", width - 40.0);
    tracks(&mut s, sim, &v);
    if from > 0 {
        path(&mut s, &v, &pts[..=from], "#8a8a8a", 0.8, 0.45);
    }
    time_path(&mut s, &v, &pts, from);
    walls(&mut s, sim, &v);
    end_markers(&mut s, sim, &v, &pts, ends);
    metre_axes(&mut s, &v, (lo, hi));
    legend.draw(&mut s, 20.0, legend_top, width - 40.0);
    scale_bar(&mut s, &v, hi.x - lo.x, width - 20.0, bar_y);
    s.push_str("</svg>\n");
    s
}

/// The start (green) and end (red) marks: the robot's outline at `ends`, or else dots at the
/// path's first and last points.
fn end_markers(
    s: &mut String,
    sim: &Simulator,
    v: &View,
    pts: &[(f64, f64)],
    ends: Option<(&RobotState, &RobotState)>,
) {
    match ends {
        Some((a, b)) => {
            robot_outline(s, sim, v, a, START);
            robot_outline(s, sim, v, b, END);
        }
        None => {
            for (p, col) in [(pts.first(), START), (pts.last(), END)] {
                if let Some(&(x, y)) = p {
                    let (x, y) = v.p(Vec2::new(x, y));
                    let _ = writeln!(s, r##"<circle cx="{x:.1}" cy="{y:.1}" r="5" fill="{col}"/>"##);
                }
            }
        }
    }
}

/// The start and end marks' colours.
const START: &str = "#1a9641";
const END: &str = "#d7191c";

/// The step of point `i` of `n` evenly spaced over `steps`.
fn step_of(i: usize, n: usize, steps: u64) -> u64 {
    if n < 2 {
        return 0;
    }
    (u128::from(steps) * i as u128 / (n - 1) as u128) as u64
}

/// [`trajectory_svg_with`]'s legend: the end marks, the path's colours (which steps), the
/// arena's kinds of shape.
fn trajectory_legend(
    sim: &Simulator,
    pts: &[(f64, f64)],
    from: usize,
    outlines: bool,
    style: &TrajectoryStyle,
) -> Legend {
    let mut l = Legend::default();
    if outlines {
        l.add(Swatch::Circle(START, 0.25, START, 6.0), "start");
        l.add(
            Swatch::Circle(END, 0.25, END, 6.0),
            "end (robot to scale, tick = heading)",
        );
    } else {
        l.add(Swatch::Circle(START, 1.0, "none", 5.0), "start");
        l.add(Swatch::Circle(END, 1.0, "none", 5.0), "end");
    }
    let n = pts.len();
    let span = match (style.steps, from) {
        (Some(st), 0) => format!("step 0 → {}", thousands(st)),
        (Some(st), f) => format!(
            "the last {} steps ({} → {})",
            thousands(st - step_of(f, n, st)),
            thousands(step_of(f, n, st)),
            thousands(st)
        ),
        (None, 0) => "start → end".to_string(),
        (None, f) => format!(
            "the last {:.0} % of the run",
            100.0 * (n - 1 - f) as f64 / (n - 1) as f64
        ),
    };
    l.add(Swatch::Ramp(time_colour), format!("path, colour = time: {span}"));
    if from > 0 {
        l.add(
            Swatch::Line("#8a8a8a", 1.5, "", 0.6),
            format!("earlier path (faint; the path is over {RECENT_WIDTHS:.0} arena widths long)"),
        );
    }
    arena_legend(&mut l, sim);
    l
}

/// One panel of [`heatmaps_svg`].
pub struct MapPanel<'a> {
    /// Heading above the panel.
    pub title: &'a str,
    /// The colour bar's label, with units.
    pub unit: &'a str,
    /// One value per cell of the grid.
    pub values: &'a [f64],
    /// Shown across the panel when no cell has a value above 0.
    pub empty: &'a str,
    /// Decimals of the colour bar's top label.
    pub decimals: usize,
}

/// Two maps of the same grid side by side, each with its own colour bar (0 to its maximum),
/// axes in metres, a legend (walls, obstacles, blank cells) and a scale bar; `note`, when not
/// empty, is a line below them all (an opportunity figure says there how its two maps agree).
/// Cells of 0 are left blank; cells are snapped to whole pixels and drawn with crisp edges, so
/// that neighbouring cells neither overlap nor leave hairline gaps (the moiré of sub-pixel
/// rectangles).
pub fn heatmaps_svg(sim: &Simulator, grid: &Grid, title: &str, panels: [MapPanel; 2], note: &str) -> String {
    let (lo, hi) = sim.arena().bounds;
    let size = 420.0;
    let top = 56.0;
    let (_, w, h) = View::fit(sim, size, (0.0, top));
    let panel_w = AXIS_LEFT + w + 110.0;
    let width = 2.0 * panel_w + 10.0;
    let mut legend = Legend::default();
    arena_legend(&mut legend, sim);
    legend.add(Swatch::Fill("#f2f0ea", 1.0, "#bbb"), "blank cell: 0");
    let legend_top = top + h + AXIS_BELOW + 8.0;
    let bar_y = legend_top + legend.height(width - 200.0) + 10.0;
    let bottom = bar_y.max(legend_top + 28.0) + 12.0;
    let note_h = if note.is_empty() { 0.0 } else { 22.0 };
    let mut s = String::new();
    header(&mut s, width, bottom + note_h);
    title_line(&mut s, title, "", width - 40.0);
    let mut view = None;
    for (k, p) in panels.iter().enumerate() {
        let (v, _, _) = View::fit(sim, size, (k as f64 * panel_w + AXIS_LEFT, top));
        map_panel(&mut s, sim, grid, p, &v, (w, h));
        metre_axes(&mut s, &v, (lo, hi));
        view = Some(v);
    }
    legend.draw(&mut s, 20.0, legend_top, width - 200.0);
    if let Some(v) = view {
        scale_bar(&mut s, &v, hi.x - lo.x, width - 20.0, bar_y.max(legend_top + 28.0));
    }
    if !note.is_empty() {
        let _ = writeln!(
            s,
            r##"<text x="20" y="{:.0}" font-size="12" fill="#222">{}{}</text>"##,
            bottom + 10.0,
            tooltip(note),
            esc(&fit(note, width - 40.0, Font::regular(12.0)))
        );
    }
    s.push_str("</svg>\n");
    s
}

/// One map of [`heatmaps_svg`] in view `v` (the arena `w × h` pixels): its title, the cells,
/// the walls, and its colour bar (or, when no cell is above 0, the panel's `empty` note).
fn map_panel(s: &mut String, sim: &Simulator, grid: &Grid, p: &MapPanel, v: &View, (w, h): (f64, f64)) {
    let max = p.values.iter().cloned().fold(0.0_f64, f64::max);
    let (ax, ay) = v.p(sim.arena().bounds.0);
    let top = ay - h;
    let _ = writeln!(
        s,
        r##"<text x="{ax:.0}" y="{:.0}" font-size="13" fill="#222">{}{}</text>"##,
        top - 10.0,
        tooltip(p.title),
        esc(&fit(p.title, w + 100.0, Font::regular(13.0)))
    );
    let _ = writeln!(
        s,
        r##"<rect x="{ax:.1}" y="{top:.1}" width="{w:.1}" height="{h:.1}" fill="#f2f0ea"/>"##
    );
    map_cells(s, grid, v, p.values, max);
    walls(s, sim, v);
    if max <= 0.0 {
        let (mx, my) = (ax + w / 2.0, ay - h / 2.0);
        let _ = writeln!(
            s,
            r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="28" rx="4" fill="#fff" stroke="#999"/><text x="{mx:.1}" y="{:.1}" font-size="13" text-anchor="middle" fill="#222">{}</text>"##,
            mx - 0.45 * w,
            my - 18.0,
            0.9 * w,
            my + 1.0,
            label(p.empty)
        );
        return;
    }
    colour_bar(s, ax + w + 12.0, top, h, max, p);
}

/// The cells of a map above 0, coloured by their share of `max`, snapped to whole pixels.
fn map_cells(s: &mut String, grid: &Grid, v: &View, values: &[f64], max: f64) {
    s.push_str(r#"<g shape-rendering="crispEdges">"#);
    for (c, &val) in values.iter().enumerate() {
        if val <= 0.0 || max <= 0.0 {
            continue;
        }
        let (cx, cy) = grid.centre(c as u32);
        let half = grid.cell / 2.0;
        let (x0, y0) = v.p(Vec2::new(cx - half, cy + half));
        let (x1, y1) = v.p(Vec2::new(cx + half, cy - half));
        let (x0, y0, x1, y1) = (x0.round(), y0.round(), x1.round(), y1.round());
        let (r, g, b) = sequential(val / max);
        let _ = write!(
            s,
            r##"<rect x="{x0:.0}" y="{y0:.0}" width="{:.0}" height="{:.0}" fill="rgb({r},{g},{b})"/>"##,
            (x1 - x0).max(1.0),
            (y1 - y0).max(1.0)
        );
    }
    s.push_str("</g>\n");
}

/// A map's colour bar at `bx`, from `top` down `h` pixels: 0 at the bottom, `max` at the top,
/// labelled with the panel's unit.
fn colour_bar(s: &mut String, bx: f64, top: f64, h: f64, max: f64, p: &MapPanel) {
    let n = 40;
    for i in 0..n {
        let t = (i as f64 + 0.5) / n as f64;
        let (r, g, b) = sequential(t);
        let y = top + h - (i as f64 + 1.0) * h / n as f64;
        let _ = write!(
            s,
            r##"<rect x="{bx:.1}" y="{y:.2}" width="14" height="{:.2}" fill="rgb({r},{g},{b})" shape-rendering="crispEdges"/>"##,
            h / n as f64 + 0.5
        );
    }
    let d = p.decimals;
    let _ = writeln!(
        s,
        r##"<rect x="{bx:.1}" y="{top:.1}" width="14" height="{h:.1}" fill="none" stroke="#666"/><text x="{:.1}" y="{:.1}" font-size="10" fill="#222">{:.d$}</text><text x="{:.1}" y="{:.1}" font-size="10" fill="#222">0</text><text transform="translate({:.1},{:.1}) rotate(-90)" font-size="11" text-anchor="middle" fill="#444">{}{}</text>"##,
        bx + 18.0,
        top + 8.0,
        max,
        bx + 18.0,
        top + h,
        bx + 48.0,
        top + h / 2.0,
        tooltip(p.unit),
        esc(&fit(p.unit, h, Font::regular(11.0)))
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use goalrl_sim::{Arena, EpuckParams};

    fn sim(preset: &str) -> Simulator {
        Simulator::new(Arena::preset(preset).unwrap(), EpuckParams::default()).unwrap()
    }

    /// The numbers of the first `<tag … name="…">`s in `svg` after `from`.
    fn attr(svg: &str, from: usize, name: &str) -> f64 {
        let at = svg[from..].find(&format!(" {name}=\"")).unwrap() + from + name.len() + 3;
        svg[at..at + svg[at..].find('"').unwrap()].parse().unwrap()
    }

    #[test]
    fn the_scale_bar_is_as_long_as_its_label_at_the_figure_s_scale() {
        for (preset, metres, text) in [
            ("small-25cm", 0.05, "5 cm"),
            ("open-5m", 1.0, "1 m"),
            ("obstacles", 0.2, "20 cm"),
        ] {
            let sim = sim(preset);
            let svg = trajectory_svg(&sim, &[[0.1, 0.1], [0.12, 0.1]], None, "t");
            let (v, _, _) = View::fit(&sim, 640.0, (AXIS_LEFT, 36.0));
            let bar = svg.find(r##"<g stroke="#222" stroke-width="2">"##).unwrap();
            let (x1, x2) = (attr(&svg, bar, "x1"), attr(&svg, bar, "x2"));
            assert!(((x2 - x1) - metres * v.scale).abs() < 0.11, "{preset}: {} px", x2 - x1);
            assert!(svg[bar..].contains(&format!(">{text}</text>")), "{preset}");
        }
    }

    #[test]
    fn the_axes_tick_round_metres_at_their_place() {
        let sim = sim("open-5m");
        let (v, _, _) = View::fit(&sim, 640.0, (AXIS_LEFT, 36.0));
        let mut s = String::new();
        metre_axes(&mut s, &v, sim.arena().bounds);
        for m in 0..=5 {
            let (px, _) = v.p(Vec2::new(m as f64, 0.0));
            assert!(s.contains(&format!(
                r#"x="{px:.1}" y="{:.1}" text-anchor="middle">{m}</text>"#,
                v.bottom + 19.0
            )));
        }
        assert!(s.contains(">x (m)</text>") && s.contains(">y (m)</text>"));
        assert_eq!(ticks_within(0.0, 0.25, 0.05).len(), 6);
        assert_eq!(decimals(0.05), 2);
    }

    #[test]
    fn every_kind_of_shape_has_a_legend_entry_and_boxes_are_filled() {
        let obstacles = sim("obstacles");
        let svg = trajectory_svg(&obstacles, &[[0.1, 0.1], [0.2, 0.2]], None, "fig8a");
        assert!(svg.contains(">wall</text>") && svg.contains(">box, cylinder (solid obstacles)</text>"));
        assert_eq!(svg.matches("<polygon").count(), obstacles.arena().spec.boxes.len());
        assert!(svg.contains(">start</text>") && svg.contains(">end</text>"));
        assert!(svg.contains("path, colour = time: start → end"));
        let svg = trajectory_svg(&sim("circular-track"), &[], None, "t");
        assert!(svg.contains("dark floor track") && !svg.contains("solid obstacle"));
    }

    #[test]
    fn a_long_path_is_coloured_over_its_last_part_only() {
        let sim = sim("small-25cm");
        // Back and forth across the arena: 100 widths of path.
        let pts: Vec<[f32; 2]> = (0..=1000).map(|i| [if i % 2 == 0 { 0.05 } else { 0.2 }, 0.1]).collect();
        let style = TrajectoryStyle { steps: Some(25_000) };
        let svg = trajectory_svg_with(&sim, &pts, None, "small", &style);
        assert!(svg.contains("earlier path (faint"), "the faint part is in the legend");
        // 10 widths of 0.25 m is 16.7 crossings of 0.15 m: the last 17 of 1,000 points.
        let f64pts: Vec<(f64, f64)> = pts.iter().map(|p| (p[0] as f64, p[1] as f64)).collect();
        let from = recent_start(&f64pts, RECENT_WIDTHS * 0.25);
        assert_eq!(from, 1000 - 17);
        assert!(svg.contains(&format!(
            "the last {} steps (24,575 → 25,000)",
            thousands(25_000 - 24_575)
        )));
        // A short path is coloured whole.
        let short = trajectory_svg_with(&sim, &pts[..5], None, "s", &style);
        assert!(short.contains("step 0 → 25,000") && !short.contains("earlier path"));
        assert_eq!(recent_start(&f64pts[..5], 2.5), 0);
    }

    #[test]
    fn a_window_cuts_lines_to_it_and_leaves_out_what_is_outside() {
        let w = Window {
            lo: Vec2::new(0.0, 0.0),
            hi: Vec2::new(1.0, 1.0),
        };
        let (a, b) = w.clip(Vec2::new(-1.0, 0.5), Vec2::new(3.0, 0.5)).unwrap();
        assert_eq!((a.x, a.y, b.x, b.y), (0.0, 0.5, 1.0, 0.5));
        let inside = (Vec2::new(0.2, 0.3), Vec2::new(0.7, 0.9));
        assert_eq!(w.clip(inside.0, inside.1), Some(inside));
        assert_eq!(w.clip(Vec2::new(2.0, 0.0), Vec2::new(2.0, 5.0)), None);
        assert_eq!(
            w.clip(Vec2::new(-1.0, 0.5), Vec2::new(0.5, 3.0)),
            None,
            "passes by a corner"
        );
        assert!(w.touches(Vec2::new(1.5, 0.5), 0.6) && !w.touches(Vec2::new(1.5, 1.5), 0.6));
        // A path leaving and coming back is two pieces.
        let v = View {
            lo: Vec2::new(0.0, 0.0),
            scale: 100.0,
            left: 0.0,
            bottom: 100.0,
            window: Some(w),
        };
        let mut d = String::new();
        clipped_path(&mut d, &v, &w, &[(0.5, 0.5), (2.0, 0.5), (2.0, 0.8), (0.5, 0.8)]);
        assert_eq!(d, "M50.0,50.0 L100.0,50.0 M100.0,20.0 L50.0,20.0 ");
    }

    #[test]
    fn time_runs_light_to_dark() {
        let lum = |t: f64| {
            let (r, g, b) = time_colour(t);
            0.3 * r as f64 + 0.6 * g as f64 + 0.1 * b as f64
        };
        assert!((0..10).all(|i| lum(i as f64 / 10.0) > lum((i + 1) as f64 / 10.0)));
    }

    #[test]
    fn maps_carry_their_note_below_everything_and_grow_to_hold_it() {
        let sim = sim("small-25cm");
        let grid = Grid::of(sim.arena());
        let values = vec![1.0; grid.len()];
        let panel = |values| MapPanel {
            title: "t",
            unit: "u",
            values,
            empty: "none",
            decimals: 0,
        };
        let height = |svg: &str| attr(svg, 0, "height");
        let plain = heatmaps_svg(&sim, &grid, "map", [panel(&values), panel(&values)], "");
        let noted = heatmaps_svg(
            &sim,
            &grid,
            "map",
            [panel(&values), panel(&values)],
            "12 of 20 cells & more",
        );
        assert!(noted.contains(">12 of 20 cells &amp; more</text>") && !plain.contains("12 of 20"));
        assert_eq!(height(&noted), height(&plain) + 22.0);
    }
}
