//! SVG drawings of arenas, the robot, its sensors, trajectories, opportunity maps and learning
//! curves. Plain SVG text: no fonts or system libraries needed, opens in any browser; [`png`]
//! rasterises the same text.
//!
//! What a reviewer should read off each figure without the text around it decides the design:
//! trajectories carry a metre scale bar, a start/end legend and the robot's outline to scale;
//! maps carry a colour bar with units and say so when a map is empty; learning curves are small
//! multiples (one row per panel, so never more than three marks in a panel) in the units of the
//! paper's metrics — the share of steps on which the goal was rewarded — with the spread over
//! trials as a band and the random-policy baseline dashed. Captions are the report's, written
//! once below each figure; inside a drawing there is only a short identifying title.

#![warn(missing_docs)]

pub mod compare;
mod raster;
pub use raster::{fonts, rgb, Error};
pub mod replay;
pub use replay::{replay_html, replay_page, replay_svg};

/// The arena with the robot at `robot` (its outline, IR rays and ground sensors, as
/// [`arena_svg`] draws them) and an optional trail of positions, as RGB pixels ([`rgb`]).
pub fn scene_rgb(
    sim: &goalrl_sim::Simulator,
    robot: &goalrl_sim::RobotState,
    trail: &[(f64, f64)],
) -> Result<(usize, usize, Vec<u8>), Error> {
    rgb(&arena_svg(sim, robot, trail))
}

use goalrl::goals::opportunity::Grid;
use goalrl_sim::{RobotState, Simulator, Track, Vec2};
use std::fmt::Write;

/// Maps arena metres to SVG pixels (y up in the arena, down in SVG).
struct View {
    lo: Vec2,
    scale: f64,
    h: f64,
    /// Left edge of the panel, pixels.
    ox: f64,
    /// Top edge of the drawing area, pixels.
    top: f64,
}

impl View {
    fn p(&self, v: Vec2) -> (f64, f64) {
        (
            (v.x - self.lo.x) * self.scale + 20.0 + self.ox,
            self.h - ((v.y - self.lo.y) * self.scale) + self.top,
        )
    }

    /// A view fitting `sim`'s arena in `size` pixels, its panel starting at `ox`.
    fn fit(sim: &Simulator, size: f64, ox: f64) -> (Self, f64, f64) {
        let (lo, hi) = sim.arena().bounds;
        let scale = size / (hi.x - lo.x).max(hi.y - lo.y);
        let (w, h) = ((hi.x - lo.x) * scale, (hi.y - lo.y) * scale);
        (
            View {
                lo,
                scale,
                h,
                ox,
                top: 20.0,
            },
            w,
            h,
        )
    }
}

fn header(s: &mut String, w: f64, h: f64) {
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="DejaVu Sans, Arial, sans-serif">"#
    );
    let _ = writeln!(s, r##"<rect x="0" y="0" width="100%" height="100%" fill="#fbfaf5"/>"##);
}

/// `12,345`.
pub fn thousands(n: u64) -> String {
    let d = n.to_string();
    let mut s = String::new();
    for (i, c) in d.chars().enumerate() {
        if i > 0 && (d.len() - i) % 3 == 0 {
            s.push(',');
        }
        s.push(c);
    }
    s
}

/// The most characters of one text run drawn into a figure: a figure line holds about 120, so
/// longer titles and labels are cut (ending in `…`). Rasterising text costs time by its length
/// (a title of 65,536 characters took 45 s); files keep their words whole elsewhere (the report).
pub const MAX_LABEL_CHARS: usize = 200;

/// [`esc`] of `t` cut to [`MAX_LABEL_CHARS`]: for text drawn into a figure.
pub fn label(t: &str) -> String {
    match t.char_indices().nth(MAX_LABEL_CHARS - 1) {
        Some((cut, _)) if t[cut..].chars().nth(1).is_some() => esc(&format!("{}…", &t[..cut])),
        _ => esc(t),
    }
}

/// XML-escapes text. Characters XML cannot hold are refused at load (`goalrl_repro::validate`); any
/// that reach here anyway (from a caller that did not validate) are dropped, so the SVG parses.
pub fn esc(t: &str) -> String {
    let t: std::borrow::Cow<str> = if t.chars().all(goalrl_sim::input::is_xml_char) {
        t.into()
    } else {
        t.chars()
            .filter(|c| goalrl_sim::input::is_xml_char(*c))
            .collect::<String>()
            .into()
    };
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The arena, the robot at `robot` with its 8 IR rays (solid to the binary range, dotted to the
/// end of the lookup table) and ground sensors, and optional trajectory points.
pub fn arena_svg(sim: &Simulator, robot: &RobotState, trajectory: &[(f64, f64)]) -> String {
    let a = sim.arena();
    let (lo, hi) = a.bounds;
    let (v, w, h) = View::fit(sim, 760.0, 0.0);
    let scale = v.scale;
    let mut s = String::new();
    header(&mut s, w + 40.0, h + 94.0);
    tracks(&mut s, sim, &v);
    if !trajectory.is_empty() {
        path(&mut s, &v, trajectory.iter().map(|&(x, y)| (x, y)), "#1f6fb2");
    }
    walls(&mut s, sim, &v);
    // The robot, its rays and ground sensors.
    let p = sim.params();
    let (sn, cs) = robot.theta.sin_cos();
    let centre = robot.position();
    let (cx, cy) = v.p(centre);
    let _ = writeln!(
        s,
        r##"<circle cx="{cx:.2}" cy="{cy:.2}" r="{:.2}" fill="#e8e2c8" stroke="#222" stroke-width="1"/>"##,
        p.body_radius * scale
    );
    for (i, m) in p.ir.mounts.iter().enumerate() {
        let o = centre + m.pos.rotate(cs, sn);
        let dir = Vec2::new((robot.theta + m.heading).cos(), (robot.theta + m.heading).sin());
        let near = o + dir * p.ir.binary_range.min(robot.readings.ir_distance[i]);
        let far = o + dir * p.ir.max_range();
        let (ox, oy) = v.p(o);
        let (nx, ny) = v.p(near);
        let (fx, fy) = v.p(far);
        let col = if robot.readings.ir(i) { "#d62728" } else { "#2ca02c" };
        let _ = writeln!(
            s,
            r##"<line x1="{ox:.2}" y1="{oy:.2}" x2="{fx:.2}" y2="{fy:.2}" stroke="{col}" stroke-width="0.8" stroke-dasharray="2,2"/>"##
        );
        let _ = writeln!(
            s,
            r##"<line x1="{ox:.2}" y1="{oy:.2}" x2="{nx:.2}" y2="{ny:.2}" stroke="{col}" stroke-width="1.5"/>"##
        );
        let _ = writeln!(
            s,
            r##"<text x="{fx:.1}" y="{fy:.1}" font-size="9" fill="#555">ps{i}</text>"##
        );
    }
    for (i, g) in p.ground_mounts.iter().enumerate() {
        let (gx, gy) = v.p(centre + g.rotate(cs, sn));
        let fill = if robot.readings.dark(i) { "#000" } else { "#fff" };
        let _ = writeln!(
            s,
            r##"<circle cx="{gx:.2}" cy="{gy:.2}" r="2" fill="{fill}" stroke="#444" stroke-width="0.5"/>"##
        );
    }
    let hx = centre + Vec2::new(cs, sn) * p.body_radius;
    let (hx, hy) = v.p(hx);
    let _ = writeln!(
        s,
        r##"<line x1="{cx:.2}" y1="{cy:.2}" x2="{hx:.2}" y2="{hy:.2}" stroke="#222" stroke-width="1.5"/>"##
    );
    let _ = writeln!(
        s,
        r##"<text x="20" y="{:.0}" font-size="13" fill="#222">{} — {:.2} m × {:.2} m; IR rays: solid to the binary range ({} m), dotted to {} m; red = obstacle sensed</text>"##,
        h + 50.0,
        label(&a.name),
        hi.x - lo.x,
        hi.y - lo.y,
        p.ir.binary_range,
        p.ir.max_range()
    );
    scale_bar(&mut s, &v, hi.x - lo.x, w + 20.0, h + 78.0);
    s.push_str("</svg>\n");
    s
}

fn tracks(s: &mut String, sim: &Simulator, v: &View) {
    let scale = v.scale;
    for t in &sim.arena().tracks {
        match t {
            Track::Polyline { segments, half_width } => {
                for sg in segments {
                    let (x1, y1) = v.p(sg.a);
                    let (x2, y2) = v.p(sg.b);
                    let _ = writeln!(
                        s,
                        r##"<line x1="{x1:.2}" y1="{y1:.2}" x2="{x2:.2}" y2="{y2:.2}" stroke="#333" stroke-width="{:.2}" stroke-linecap="round"/>"##,
                        2.0 * half_width * scale
                    );
                }
            }
            Track::Ring {
                center,
                radius,
                half_width,
            } => {
                let (cx, cy) = v.p(*center);
                let _ = writeln!(
                    s,
                    r##"<circle cx="{cx:.2}" cy="{cy:.2}" r="{:.2}" fill="none" stroke="#333" stroke-width="{:.2}"/>"##,
                    radius * scale,
                    2.0 * half_width * scale
                );
            }
        }
    }
}

fn walls(s: &mut String, sim: &Simulator, v: &View) {
    let a = sim.arena();
    let scale = v.scale;
    for sg in &a.segments {
        let (x1, y1) = v.p(sg.a);
        let (x2, y2) = v.p(sg.b);
        let _ = writeln!(
            s,
            r##"<line x1="{x1:.2}" y1="{y1:.2}" x2="{x2:.2}" y2="{y2:.2}" stroke="#c0562f" stroke-width="3" stroke-linecap="round"/>"##
        );
    }
    for c in &a.cylinders {
        let (cx, cy) = v.p(c.c);
        let _ = writeln!(
            s,
            r##"<circle cx="{cx:.2}" cy="{cy:.2}" r="{:.2}" fill="#c0562f"/>"##,
            c.r * scale
        );
    }
    for e in &a.enclosures {
        let (cx, cy) = v.p(e.c);
        let _ = writeln!(
            s,
            r##"<circle cx="{cx:.2}" cy="{cy:.2}" r="{:.2}" fill="none" stroke="#c0562f" stroke-width="3"/>"##,
            e.r * scale
        );
    }
}

/// A polyline through arena points.
fn path(s: &mut String, v: &View, pts: impl Iterator<Item = (f64, f64)>, colour: &str) {
    let mut d = String::new();
    for (i, (x, y)) in pts.enumerate() {
        let (px, py) = v.p(Vec2::new(x, y));
        let _ = write!(d, "{}{px:.1},{py:.1} ", if i == 0 { "M" } else { "L" });
    }
    let _ = writeln!(
        s,
        r##"<path d="{d}" fill="none" stroke="{colour}" stroke-width="1" stroke-opacity="0.8" stroke-linejoin="round"/>"##
    );
}

/// The robot's outline at a pose: its body (radius to scale, so that the space it cannot enter
/// beside a wall shows) and a heading tick.
fn robot_outline(s: &mut String, sim: &Simulator, v: &View, r: &RobotState, colour: &str) {
    let (cx, cy) = v.p(r.position());
    let rad = sim.params().body_radius * v.scale;
    let (hx, hy) = v.p(r.position() + Vec2::new(r.theta.cos(), r.theta.sin()) * sim.params().body_radius);
    let _ = writeln!(
        s,
        r##"<circle cx="{cx:.2}" cy="{cy:.2}" r="{:.2}" fill="{colour}" fill-opacity="0.25" stroke="{colour}" stroke-width="2"/><line x1="{cx:.2}" y1="{cy:.2}" x2="{hx:.2}" y2="{hy:.2}" stroke="{colour}" stroke-width="2"/>"##,
        rad.max(3.0)
    );
}

/// A scale bar of a round length (about a fifth of the arena's width) ending at `(x, y)`,
/// pixels.
fn scale_bar(s: &mut String, v: &View, width_m: f64, right: f64, y: f64) {
    let len = nice_step(width_m / 5.0);
    let px = len * v.scale;
    let x = right - px;
    let label = if len < 1.0 {
        format!("{:.0} cm", len * 100.0)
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
}

/// A trajectory in its arena: the path, the robot's outline at the start (green) and at the end
/// (red), a legend and a metre scale bar. `ends` are the robot at the start and at the end when
/// known (otherwise the path's first and last points are marked). The only text is `title`, a
/// short identification: the caption belongs to the report, once.
pub fn trajectory_svg(
    sim: &Simulator,
    points: &[[f32; 2]],
    ends: Option<(&RobotState, &RobotState)>,
    title: &str,
) -> String {
    let (lo, hi) = sim.arena().bounds;
    let (mut v, w, h) = View::fit(sim, 640.0, 0.0);
    v.top = 36.0;
    let mut s = String::new();
    header(&mut s, w + 40.0, h + 36.0 + 70.0);
    let _ = writeln!(
        s,
        r##"<text x="20" y="22" font-size="14" fill="#222">{}</text>"##,
        label(title)
    );
    tracks(&mut s, sim, &v);
    path(&mut s, &v, points.iter().map(|p| (p[0] as f64, p[1] as f64)), "#1f6fb2");
    walls(&mut s, sim, &v);
    let (green, red) = ("#1a9641", "#d7191c");
    match ends {
        Some((a, b)) => {
            robot_outline(&mut s, sim, &v, a, green);
            robot_outline(&mut s, sim, &v, b, red);
        }
        None => {
            for (p, col) in [(points.first(), green), (points.last(), red)] {
                if let Some(p) = p {
                    let (x, y) = v.p(Vec2::new(p[0] as f64, p[1] as f64));
                    let _ = writeln!(s, r##"<circle cx="{x:.1}" cy="{y:.1}" r="5" fill="{col}"/>"##);
                }
            }
        }
    }
    // Legend and scale bar below the arena.
    let y = 36.0 + h + 48.0;
    let _ = writeln!(
        s,
        r##"<g font-size="12" fill="#222"><circle cx="28" cy="{:.1}" r="6" fill="{green}" fill-opacity="0.25" stroke="{green}" stroke-width="2"/><text x="40" y="{y:.1}">start</text><circle cx="90" cy="{:.1}" r="6" fill="{red}" fill-opacity="0.25" stroke="{red}" stroke-width="2"/><text x="102" y="{y:.1}">end</text><text x="140" y="{y:.1}" fill="#555">(robot to scale, tick = heading)</text><line x1="340" y1="{:.1}" x2="364" y2="{:.1}" stroke="#1f6fb2" stroke-width="2"/><text x="370" y="{y:.1}">path</text></g>"##,
        y - 4.0,
        y - 4.0,
        y - 4.0,
        y - 4.0
    );
    scale_bar(&mut s, &v, hi.x - lo.x, w + 20.0, y - 4.0);
    s.push_str("</svg>\n");
    s
}

/// A point of a sequential colour scale (viridis-like: dark blue, teal, green, yellow) at
/// `t` in [0, 1]; perceptually ordered and readable in grey.
fn sequential(t: f64) -> (u8, u8, u8) {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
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

/// Two maps of the same grid side by side, each with its own colour bar (0 to its maximum).
/// Cells of 0 are left blank; cells are snapped to whole pixels and drawn with crisp edges, so
/// that neighbouring cells neither overlap nor leave hairline gaps (the moiré of sub-pixel
/// rectangles).
pub fn heatmaps_svg(sim: &Simulator, grid: &Grid, title: &str, panels: [MapPanel; 2]) -> String {
    let size = 420.0;
    let (_, w, h) = View::fit(sim, size, 0.0);
    let panel_w = w + 110.0;
    let top = 56.0;
    let mut s = String::new();
    header(&mut s, 2.0 * panel_w + 10.0, top + h + 40.0);
    let _ = writeln!(
        s,
        r##"<text x="20" y="22" font-size="14" fill="#222">{}</text>"##,
        label(title)
    );
    for (k, p) in panels.iter().enumerate() {
        let (mut v, _, _) = View::fit(sim, size, k as f64 * panel_w);
        v.top = top;
        map_panel(&mut s, sim, grid, p, &v, (w, h));
    }
    s.push_str("</svg>\n");
    s
}

/// One map of [`heatmaps_svg`] in view `v` (the arena `w × h` pixels): its title, the cells,
/// the walls, and its colour bar (or, when no cell is above 0, the panel's `empty` note).
fn map_panel(s: &mut String, sim: &Simulator, grid: &Grid, p: &MapPanel, v: &View, (w, h): (f64, f64)) {
    let top = v.top;
    let max = p.values.iter().cloned().fold(0.0_f64, f64::max);
    let _ = writeln!(
        s,
        r##"<text x="{:.0}" y="{:.0}" font-size="13" fill="#222">{}</text>"##,
        20.0 + v.ox,
        top - 10.0,
        label(p.title)
    );
    let (ax, ay) = v.p(sim.arena().bounds.0);
    let _ = writeln!(
        s,
        r##"<rect x="{ax:.1}" y="{:.1}" width="{w:.1}" height="{h:.1}" fill="#f2f0ea"/>"##,
        ay - h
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
    colour_bar(s, v.ox + w + 32.0, top, h, max, p);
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
        r##"<rect x="{bx:.1}" y="{top:.1}" width="14" height="{h:.1}" fill="none" stroke="#666"/><text x="{:.1}" y="{:.1}" font-size="10" fill="#222">{:.d$}</text><text x="{:.1}" y="{:.1}" font-size="10" fill="#222">0</text><text transform="translate({:.1},{:.1}) rotate(-90)" font-size="11" text-anchor="middle" fill="#444">{}</text>"##,
        bx + 18.0,
        top + 8.0,
        max,
        bx + 18.0,
        top + h,
        bx + 48.0,
        top + h / 2.0,
        label(p.unit)
    );
}

/// A round step (1, 2 or 5 times a power of ten) near `raw`.
pub fn nice_step(raw: f64) -> f64 {
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(raw.log10().floor());
    let f = raw / p;
    let m = if f < 1.5 {
        1.0
    } else if f < 3.5 {
        2.0
    } else if f < 7.5 {
        5.0
    } else {
        10.0
    };
    m * p
}

/// Round ticks from 0 covering `[0, max]`, about `n` of them: `(ticks, top of the axis)`.
pub fn ticks(max: f64, n: usize) -> (Vec<f64>, f64) {
    let step = nice_step(max.max(1e-12) / n.max(1) as f64);
    let k = (max / step - 1e-9).ceil().max(1.0) as usize;
    ((0..=k).map(|i| i as f64 * step).collect(), k as f64 * step)
}

/// A tick label: `0.25`, `5k`, `100k`.
fn tick_label(v: f64, step: f64) -> String {
    if v >= 1000.0 && step >= 1000.0 && (v / 1000.0).fract().abs() < 1e-9 {
        format!("{}k", v / 1000.0)
    } else {
        let d = if step >= 1.0 {
            0
        } else {
            (-step.log10().floor()) as usize
        };
        format!("{v:.d$}")
    }
}

pub use goalrl_repro::figures::CurvePanel;

/// The most rows one sweep chart draws (eight colours, each solid, dashed and dotted).
pub const MAX_SWEEP_SERIES: usize = 24;

/// The most panels of one learning-curve chart (the paper's largest table has 22 rows): 3,000
/// rows drew a PNG of 1.9 GB in 155 s.
pub const MAX_CURVE_PANELS: usize = 64;

/// Learning curves as small multiples: one panel per row (a grid of up to 4 columns), each with
/// the learner's mean (line), ± one sd over the trials (band) and the random baseline (dashed),
/// on round ticks. The y-axis is the share of steps rewarded (σ) in each window of `window`
/// steps; each panel has its own y scale so that rare goals stay readable. At most
/// [`MAX_CURVE_PANELS`] panels are drawn, the title saying so.
pub fn curves_svg(title: &str, window: u64, steps: u64, trials: u32, panels: &[CurvePanel]) -> String {
    let all = panels.len();
    let panels = &panels[..all.min(MAX_CURVE_PANELS)];
    let cut = if panels.len() < all {
        format!(
            " — the first {} of {all} rows (every row is in the tables)",
            panels.len()
        )
    } else {
        String::new()
    };
    let g = CurveGrid::new(panels.len());
    let mut s = String::new();
    header(&mut s, g.width, g.height);
    let _ = writeln!(
        s,
        r##"<text x="20" y="22" font-size="14" fill="#222">{}{}</text>"##,
        label(title),
        esc(&cut)
    );
    let _ = writeln!(
        s,
        r##"<g font-size="12" fill="#222"><line x1="20" y1="44" x2="44" y2="44" stroke="#1f5fa8" stroke-width="2"/><text x="50" y="48">learner, mean of {trials} trials</text><rect x="230" y="38" width="24" height="12" fill="#1f5fa8" fill-opacity="0.2"/><text x="260" y="48">± 1 sd over the trials</text><line x1="420" y1="44" x2="444" y2="44" stroke="#555" stroke-width="1.5" stroke-dasharray="5 3"/><text x="450" y="48">random policy (baseline)</text></g>"##
    );
    let (xt, xtop) = ticks(steps.max(1) as f64, 4);
    let axis = StepAxis {
        window,
        steps,
        ticks: xt,
        top: xtop,
    };
    for (k, p) in panels.iter().enumerate() {
        let (ox, oy) = (
            g.left + (k % g.cols) as f64 * (g.pw + g.gap_x),
            g.top + (k / g.cols) as f64 * (g.ph + g.gap_y),
        );
        curve_panel(&mut s, p, (ox, oy), &g, &axis);
    }
    let _ = writeln!(
        s,
        r##"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle" fill="#444">step of the trial (each point: a window of {} steps)</text><text transform="translate(16,{:.1}) rotate(-90)" font-size="12" text-anchor="middle" fill="#444">share of steps rewarded</text>"##,
        g.left + (g.cols as f64 * (g.pw + g.gap_x)) / 2.0,
        g.height - 6.0,
        thousands(window),
        g.top + (g.rows as f64 * (g.ph + g.gap_y)) / 2.0
    );
    s.push_str("</svg>\n");
    s
}

/// The layout of [`curves_svg`]'s panels: columns and rows, a panel's size, the margins and
/// gaps, and the drawing's size.
struct CurveGrid {
    cols: usize,
    rows: usize,
    pw: f64,
    ph: f64,
    left: f64,
    gap_x: f64,
    gap_y: f64,
    top: f64,
    width: f64,
    height: f64,
}

impl CurveGrid {
    /// The layout of `panels` panels: up to 4 columns, larger panels when there are fewer.
    fn new(panels: usize) -> Self {
        let n = panels.max(1);
        let cols = n.min(4);
        let rows = n.div_ceil(cols);
        let (pw, ph) = match n {
            1 => (640.0, 300.0),
            2 => (420.0, 220.0),
            3 => (330.0, 190.0),
            _ => (250.0, 130.0),
        };
        let (left, gap_x, gap_y, top) = (64.0, 56.0, 50.0, 76.0);
        let width = left + cols as f64 * (pw + gap_x) + 10.0;
        let height = top + rows as f64 * (ph + gap_y) + 4.0;
        CurveGrid {
            cols,
            rows,
            pw,
            ph,
            left,
            gap_x,
            gap_y,
            top,
            width,
            height,
        }
    }
}

/// The step axis every panel shares: windows of `window` steps over a trial of `steps`, ticks
/// `ticks` up to `top`.
struct StepAxis {
    window: u64,
    steps: u64,
    ticks: Vec<f64>,
    top: f64,
}

/// One panel's plot area: its corner `(ox, oy)`, size, the step axis and the top of its own
/// share axis.
struct CurvePlot<'a> {
    ox: f64,
    oy: f64,
    pw: f64,
    ph: f64,
    axis: &'a StepAxis,
    ytop: f64,
}

impl CurvePlot<'_> {
    /// Window `i`'s x, pixels: each window's value is drawn at its centre (the last window may
    /// be shorter).
    fn x(&self, i: usize) -> f64 {
        let (window, steps) = (self.axis.window as f64, self.axis.steps as f64);
        let (a, b) = (i as f64 * window, ((i + 1) as f64 * window).min(steps));
        self.ox + (a + b) / 2.0 / self.axis.top * self.pw
    }

    /// A share's y, pixels (clamped to the axis).
    fn y(&self, v: f64) -> f64 {
        self.oy + self.ph - (v.clamp(0.0, self.ytop) / self.ytop) * self.ph
    }

    /// The path `M x,y L x,y …` through the values `v`, one per window.
    fn line(&self, v: &[f64]) -> String {
        let mut d = String::new();
        for (i, &val) in v.iter().enumerate() {
            let _ = write!(
                d,
                "{}{:.1},{:.1} ",
                if i == 0 { "M" } else { "L" },
                self.x(i),
                self.y(val)
            );
        }
        d
    }
}

/// One panel of [`curves_svg`] at `(ox, oy)`: its title and frame, the ticks (the shared step
/// axis on x, its own scale on y), the band, the baseline and the mean.
fn curve_panel(s: &mut String, p: &CurvePanel, (ox, oy): (f64, f64), g: &CurveGrid, axis: &StepAxis) {
    let (pw, ph) = (g.pw, g.ph);
    let ymax = p
        .mean
        .iter()
        .zip(p.sd.iter().chain(std::iter::repeat(&0.0)))
        .map(|(m, s)| m + s)
        .chain(p.baseline.iter().copied())
        .fold(0.0_f64, f64::max)
        .min(1.0);
    let (yt, ytop) = ticks(ymax.max(0.01), 4);
    let plot = CurvePlot {
        ox,
        oy,
        pw,
        ph,
        axis,
        ytop,
    };
    let _ = writeln!(
        s,
        r##"<text x="{ox:.1}" y="{:.1}" font-size="12" font-weight="bold" fill="#222">{}</text><rect x="{ox:.1}" y="{oy:.1}" width="{pw}" height="{ph}" fill="#fff" stroke="#bbb"/>"##,
        oy - 6.0,
        label(&panel_name(p, pw))
    );
    curve_ticks(s, &plot, &yt);
    curve_lines(s, &plot, p);
    if ymax <= 0.0 {
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" font-size="11" text-anchor="middle" fill="#777">never rewarded, learner or random</text>"##,
            ox + pw / 2.0,
            oy + ph / 2.0
        );
    }
}

/// A panel's title: the row's name and label, cut to the panel's width `pw`.
fn panel_name(p: &CurvePanel, pw: f64) -> String {
    let name = if p.label.is_empty() || p.label == p.name {
        p.name.clone()
    } else {
        format!("{}: {}", p.name, p.label)
    };
    // About 7 px per character of the bold 12 px title.
    let limit = (pw / 7.0) as usize;
    if name.chars().count() > limit {
        name.chars().take(limit - 1).collect::<String>() + "…"
    } else {
        name
    }
}

/// A panel's ticks: grid lines and labels at `yt` (shares), ticks and labels at the step
/// axis's.
fn curve_ticks(s: &mut String, plot: &CurvePlot, yt: &[f64]) {
    let (ox, oy, pw, ph) = (plot.ox, plot.oy, plot.pw, plot.ph);
    let xt = &plot.axis.ticks;
    let ystep = yt.get(1).copied().unwrap_or(1.0);
    let xstep = xt.get(1).copied().unwrap_or(1.0);
    for &t in yt {
        let py = plot.y(t);
        let _ = writeln!(
            s,
            r##"<line x1="{ox:.1}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="#eee"/><text x="{:.1}" y="{:.1}" font-size="10" text-anchor="end" fill="#444">{}</text>"##,
            ox + pw,
            ox - 4.0,
            py + 3.5,
            tick_label(t, ystep)
        );
    }
    for &t in xt {
        let px = ox + t / plot.axis.top * pw;
        let _ = writeln!(
            s,
            r##"<line x1="{px:.1}" y1="{:.1}" x2="{px:.1}" y2="{:.1}" stroke="#888"/><text x="{px:.1}" y="{:.1}" font-size="10" text-anchor="middle" fill="#444">{}</text>"##,
            oy + ph,
            oy + ph + 4.0,
            oy + ph + 15.0,
            tick_label(t, xstep)
        );
    }
}

/// A panel's curves: the ± sd band (when every window has an sd), the random baseline
/// (dashed) and the learner's mean.
fn curve_lines(s: &mut String, plot: &CurvePlot, p: &CurvePanel) {
    if !p.mean.is_empty() && p.sd.len() == p.mean.len() {
        let mut band = String::new();
        for (i, (&m, &sd)) in p.mean.iter().zip(&p.sd).enumerate() {
            let _ = write!(
                band,
                "{}{:.1},{:.1} ",
                if i == 0 { "M" } else { "L" },
                plot.x(i),
                plot.y(m + sd)
            );
        }
        for (i, (&m, &sd)) in p.mean.iter().zip(&p.sd).enumerate().rev() {
            let _ = write!(band, "L{:.1},{:.1} ", plot.x(i), plot.y(m - sd));
        }
        let _ = writeln!(
            s,
            r##"<path d="{band}Z" fill="#1f5fa8" fill-opacity="0.2" stroke="none"/>"##
        );
    }
    if !p.baseline.is_empty() {
        let _ = writeln!(
            s,
            r##"<path d="{}" fill="none" stroke="#555" stroke-width="1.5" stroke-dasharray="5 3"/>"##,
            plot.line(&p.baseline)
        );
    }
    let _ = writeln!(
        s,
        r##"<path d="{}" fill="none" stroke="#1f5fa8" stroke-width="2"/>"##,
        plot.line(&p.mean)
    );
}

pub use goalrl_repro::sweep::SweepChart;

/// Colours of a chart's lines, one per row (cycled beyond eight).
const PALETTE: [&str; 8] = [
    "#1f5fa8", "#d6604d", "#2a9d8f", "#8c6bb1", "#e9a23b", "#4d4d4d", "#b8336a", "#6a994e",
];

/// A sweep's chart: the rows' mean of one metric (y, on round ticks from 0) at each value of
/// one swept field (x, the values evenly spaced in the sweep's order, so that numbers and names
/// alike can be swept), a line and dots per row, the rows named in a legend at the right. A
/// value no point reached leaves a gap in its row's line.
///
/// Bounded whatever the sweep: at most [`MAX_SWEEP_SERIES`] rows are drawn (the title says how
/// many of how many), at most 20 values are labelled (every k-th), and the dots are left out
/// beyond 50 values.
pub fn sweep_svg(title: &str, chart: &SweepChart) -> String {
    let (left, top, pw, ph): (f64, f64, f64, f64) = (70.0, 44.0, 520.0, 280.0);
    let legend_w = 150.0;
    let width = left + pw + 24.0 + legend_w;
    let all = chart.series.len();
    let series = &chart.series[..all.min(MAX_SWEEP_SERIES)];
    let cut = if series.len() < all {
        format!(" — the first {} of {all} rows", series.len())
    } else {
        String::new()
    };
    let rows_h = 18.0 * series.len() as f64;
    let height = (top + ph + 56.0).max(top + rows_h + 20.0);
    let mut s = String::new();
    header(&mut s, width, height);
    let _ = writeln!(
        s,
        r##"<text x="20" y="24" font-size="14" fill="#222">{}{}</text>"##,
        label(title),
        esc(&cut)
    );
    let ymax = series
        .iter()
        .flat_map(|(_, ys)| ys.iter().flatten().copied())
        .fold(0.0_f64, f64::max);
    let (yt, ytop) = ticks(ymax.max(1e-9), 5);
    let plot = SweepPlot {
        left,
        top,
        pw,
        ph,
        n: chart.values.len().max(1),
        ytop,
    };
    sweep_axes(&mut s, &plot, &yt, &chart.values);
    let dots = plot.n <= 50;
    for (k, (row, ys)) in series.iter().enumerate() {
        sweep_series(&mut s, &plot, k, row, ys, dots);
    }
    let _ = writeln!(
        s,
        r##"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle" fill="#444">{}</text><text transform="translate(18,{:.1}) rotate(-90)" font-size="12" text-anchor="middle" fill="#444">{}, mean over the points</text>"##,
        left + pw / 2.0,
        top + ph + 40.0,
        label(&chart.field),
        top + ph / 2.0,
        label(&chart.metric)
    );
    s.push_str("</svg>\n");
    s
}

/// [`sweep_svg`]'s plot area: its corner, size, the number of values on x and the top of y.
struct SweepPlot {
    left: f64,
    top: f64,
    pw: f64,
    ph: f64,
    n: usize,
    ytop: f64,
}

impl SweepPlot {
    /// Value `i`'s x, pixels (the values evenly spaced).
    fn x(&self, i: usize) -> f64 {
        self.left + self.pw * (i as f64 + 0.5) / self.n as f64
    }

    /// A mean's y, pixels (clamped to the axis).
    fn y(&self, v: f64) -> f64 {
        self.top + self.ph - (v.clamp(0.0, self.ytop) / self.ytop) * self.ph
    }
}

/// The sweep chart's frame and axes: grid lines and labels at `yt`, and at most 20 of the
/// swept `values` labelled (every k-th).
fn sweep_axes(s: &mut String, plot: &SweepPlot, yt: &[f64], values: &[String]) {
    let (left, top, pw, ph) = (plot.left, plot.top, plot.pw, plot.ph);
    let ystep = yt.get(1).copied().unwrap_or(1.0);
    let _ = writeln!(
        s,
        r##"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="#fff" stroke="#bbb"/>"##
    );
    for &t in yt {
        let py = plot.y(t);
        let _ = writeln!(
            s,
            r##"<line x1="{left}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="#eee"/><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end" fill="#444">{}</text>"##,
            left + pw,
            left - 5.0,
            py + 4.0,
            tick_label(t, ystep)
        );
    }
    let stride = plot.n.div_ceil(20);
    for (i, v) in values.iter().enumerate().step_by(stride) {
        let _ = writeln!(
            s,
            r##"<line x1="{0:.1}" y1="{1:.1}" x2="{0:.1}" y2="{2:.1}" stroke="#888"/><text x="{0:.1}" y="{3:.1}" font-size="11" text-anchor="middle" fill="#444">{4}</text>"##,
            plot.x(i),
            top + ph,
            top + ph + 4.0,
            top + ph + 17.0,
            label(v)
        );
    }
}

/// Row `k` of the sweep chart, `row` with its means `ys` per value: its line (a gap where a
/// value has none), its dots (when `dots`), and its legend entry.
fn sweep_series(s: &mut String, plot: &SweepPlot, k: usize, row: &str, ys: &[Option<f64>], dots: bool) {
    let colour = PALETTE[k % PALETTE.len()];
    // Beyond eight rows the colours repeat, dashed the second time round, dotted the third.
    let dash = ["", r#" stroke-dasharray="6 3""#, r#" stroke-dasharray="2 3""#][(k / PALETTE.len()) % 3];
    let mut d = String::new();
    let mut pen_up = true;
    for (i, v) in ys.iter().enumerate() {
        match v {
            Some(v) => {
                let _ = write!(
                    d,
                    "{}{:.1},{:.1} ",
                    if pen_up { "M" } else { "L" },
                    plot.x(i),
                    plot.y(*v)
                );
                if dots {
                    let _ = writeln!(
                        s,
                        r##"<circle cx="{:.1}" cy="{:.1}" r="3.5" fill="{colour}"/>"##,
                        plot.x(i),
                        plot.y(*v)
                    );
                }
                pen_up = false;
            }
            None => pen_up = true,
        }
    }
    let _ = writeln!(
        s,
        r##"<path d="{d}" fill="none" stroke="{colour}" stroke-width="2"{dash}/>"##
    );
    let ly = plot.top + 8.0 + 18.0 * k as f64;
    let lx = plot.left + plot.pw + 24.0;
    let _ = writeln!(
        s,
        r##"<line x1="{lx:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="2"{dash}/><circle cx="{:.1}" cy="{ly:.1}" r="3.5" fill="{colour}"/><text x="{:.1}" y="{:.1}" font-size="12" fill="#222">{}</text>"##,
        lx + 22.0,
        lx + 11.0,
        lx + 28.0,
        ly + 4.0,
        label(row)
    );
}

/// Rasterises an SVG to PNG, its text in the embedded DejaVu Sans ([`fonts`]): the same
/// bytes on every machine.
pub fn png(svg: &str) -> Result<Vec<u8>, Error> {
    raster::render(svg)?.encode_png().map_err(|e| Error::Png(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        assert_eq!(
            ticks(25_000.0, 4),
            (vec![0.0, 5_000.0, 10_000.0, 15_000.0, 20_000.0, 25_000.0], 25_000.0)
        );
        let (t, top) = ticks(0.37, 4);
        assert_eq!(top, 0.4);
        assert_eq!(t.len(), 5);
        assert!((t[1] - 0.1).abs() < 1e-12);
        assert_eq!(tick_label(10_000.0, 5_000.0), "10k");
        assert_eq!(tick_label(0.25, 0.05), "0.25");
        assert_eq!(nice_step(0.9), 1.0);
        assert_eq!(nice_step(0.024), 0.02);
    }

    #[test]
    fn long_labels_and_many_panels_are_cut_and_say_so() {
        let long = "é".repeat(65_536);
        let l = label(&long);
        assert_eq!(l.chars().count(), MAX_LABEL_CHARS);
        assert!(l.ends_with('…'));
        assert_eq!(label("G1 <x>"), "G1 &lt;x&gt;");
        assert_eq!(label(&"a".repeat(MAX_LABEL_CHARS)), "a".repeat(MAX_LABEL_CHARS));
        let panel = |i: usize| CurvePanel {
            name: format!("G{i}"),
            label: String::new(),
            mean: vec![0.5; 4],
            sd: vec![0.1; 4],
            baseline: vec![0.2; 4],
        };
        let panels: Vec<CurvePanel> = (0..3000).map(panel).collect();
        let svg = curves_svg(&long, 10, 40, 2, &panels);
        assert!(
            svg.contains(&format!("G{}<", MAX_CURVE_PANELS - 1)) && !svg.contains(&format!(">G{}<", MAX_CURVE_PANELS))
        );
        assert!(svg.contains("first 64 of 3000 rows"), "the cut is said");
        assert!(svg.len() < 400_000, "{} bytes", svg.len());
    }

    #[test]
    fn a_sweep_chart_stays_bounded() {
        let values: Vec<String> = (0..100_000).map(|i| i.to_string()).collect();
        let chart = SweepChart {
            field: "seed".into(),
            values,
            metric: "M2".into(),
            series: (0..30).map(|r| (format!("G{r}"), vec![Some(1.0); 100_000])).collect(),
        };
        let svg = sweep_svg("t", &chart);
        assert!(svg.contains("the first 24 of 30 rows"));
        assert_eq!(
            svg.matches("<circle").count(),
            24,
            "the legend's dots only: none beyond 50 values"
        );
        assert_eq!(
            svg.matches("text-anchor=\"middle\" fill=\"#444\">").count(),
            20 + 2,
            "20 value labels and the two axes'"
        );
        assert!(svg.len() < 40_000_000, "{} bytes", svg.len());
    }

    #[test]
    fn the_colour_scale_runs_dark_to_light() {
        let lum = |t: f64| {
            let (r, g, b) = sequential(t);
            0.3 * r as f64 + 0.6 * g as f64 + 0.1 * b as f64
        };
        assert!((0..10).all(|i| lum(i as f64 / 10.0) < lum((i + 1) as f64 / 10.0)));
    }
}
