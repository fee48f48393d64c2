//! The arena with the robot and its sensors: `goalrl arena draw` ([`arena_svg`]) and the frames
//! of the Python environments' `render()` ([`scene_rgb`], [`scene_rgb_with`]).
//!
//! Legible at any arena size. An arena is fit to the frame, so in the 5 m arena the robot was
//! about 12 pixels across with its eight sensor labels piled on it. When the robot's body would
//! be drawn smaller than [`MIN_ROBOT_PX`] in radius, the frame gets an inset beside the arena:
//! the robot's surroundings zoomed so that the body, rays, labels and ground sensors read, with
//! a scale bar of its own; the arena shows the robot as a marker of at least a few pixels and
//! a square where the inset looks. Whether there is an inset depends on the arena and the
//! robot's parameters only, so every frame of an episode has the same size.
//!
//! Rays end where they hit. Each IR ray is drawn from its sensor to the first surface along it
//! (the simulator's measured `ir_distance`) or to the end of the sensor's lookup table,
//! whichever is nearer: solid up to the binary range, dotted beyond it, a dot at a hit. (A
//! ray's dotted part used to run to the table's end whatever it hit, through the wall.)
//!
//! A goal. The goal-conditioned environment shows its desired goal under the arena
//! ([`GoalTable`]): one column per attribute, the desired values and the achieved ones.

use crate::legend::{Legend, Swatch};
use crate::spatial::{arena_legend, metre_axes, path, scale_bar, tracks, walls, View, Window, AXIS_BELOW, AXIS_LEFT};
use crate::text::{esc, fit, label, Font};
use crate::{header, rgb, Error};
use goalrl_sim::{RobotState, Simulator, Vec2};
use std::fmt::Write;

/// The smallest radius, pixels, at which the robot is drawn in the arena with its rays and
/// labels; below it the frame gets an inset (see the module).
pub const MIN_ROBOT_PX: f64 = 30.0;
/// The inset's side, pixels.
const INSET_PX: f64 = 300.0;
/// The arena's size in a frame without an inset, and with one, pixels.
const ARENA_PX: (f64, f64) = (760.0, 600.0);
/// The colour of a ray that senses nothing within the binary range.
const CLEAR: &str = "#2ca02c";
/// The colour of a ray that senses an obstacle within the binary range (the sensor reads 1).
const SENSED: &str = "#d62728";

/// What a frame shows besides the arena and the robot.
#[derive(Debug, Clone, Copy, Default)]
pub struct SceneOptions<'a> {
    /// The desired goal, drawn as a table under the arena.
    pub goal: Option<GoalTable<'a>>,
}

/// A goal as a table: one column per attribute, a row of desired values and one of achieved
/// values.
#[derive(Debug, Clone, Copy)]
pub struct GoalTable<'a> {
    /// The line above the table, e.g. `desired goal G (maintenance)`.
    pub heading: &'a str,
    /// The attributes' names.
    pub names: &'a [String],
    /// The desired goal, one value per attribute; `None`: the attribute is free (shown `any`).
    pub desired: &'a [Option<f64>],
    /// The achieved goal, one value per attribute, when there is one.
    pub achieved: Option<&'a [f64]>,
}

/// The arena, the robot at `robot` (its outline, IR rays and ground sensors, as [`arena_svg`]
/// draws them) and an optional trail of positions, as RGB pixels ([`rgb`]).
pub fn scene_rgb(sim: &Simulator, robot: &RobotState, trail: &[(f64, f64)]) -> Result<(usize, usize, Vec<u8>), Error> {
    scene_rgb_with(sim, robot, trail, &SceneOptions::default())
}

/// [`scene_rgb`] with `opts` (a goal table): [`scene_svg`] as RGB pixels.
pub fn scene_rgb_with(
    sim: &Simulator,
    robot: &RobotState,
    trail: &[(f64, f64)],
    opts: &SceneOptions,
) -> Result<(usize, usize, Vec<u8>), Error> {
    rgb(&scene_svg(sim, robot, trail, opts))
}

/// [`scene_svg`] without options: the arena, the robot at `robot` with its 8 IR rays and
/// ground sensors, and optional trajectory points.
pub fn arena_svg(sim: &Simulator, robot: &RobotState, trajectory: &[(f64, f64)]) -> String {
    scene_svg(sim, robot, trajectory, &SceneOptions::default())
}

/// Whether a frame of `sim` needs an inset: the robot's radius in the arena drawn
/// [`ARENA_PX`]`.0` wide, below [`MIN_ROBOT_PX`].
fn needs_inset(sim: &Simulator) -> bool {
    let (lo, hi) = sim.arena().bounds;
    sim.params().body_radius * ARENA_PX.0 / (hi.x - lo.x).max(hi.y - lo.y) < MIN_ROBOT_PX
}

/// The arena with the robot (its rays, ground sensors and labels, in an inset when the arena
/// is too large for them: see the module), axes in metres, a legend, a scale bar, the arena's
/// name and size, and `opts`' goal table.
pub fn scene_svg(sim: &Simulator, robot: &RobotState, trail: &[(f64, f64)], opts: &SceneOptions) -> String {
    let (lo, hi) = sim.arena().bounds;
    let inset = needs_inset(sim);
    let (v, w, _) = View::fit(sim, if inset { ARENA_PX.1 } else { ARENA_PX.0 }, (AXIS_LEFT, 30.0));
    let width = AXIS_LEFT + w + if inset { 24.0 + INSET_PX } else { 0.0 } + 20.0;
    let legend = scene_legend(sim, !trail.is_empty(), inset);
    let legend_top = v.bottom.max(if inset { 30.0 + INSET_PX + 40.0 } else { 0.0 }) + AXIS_BELOW + 8.0;
    let line_y = legend_top + legend.height(width - 40.0) + 22.0;
    let table_h = opts.goal.map_or(0.0, |g| goal_table_height(&g, width - 40.0));
    let mut s = String::new();
    header(&mut s, width, line_y + 14.0 + table_h);
    tracks(&mut s, sim, &v);
    path(&mut s, &v, trail, "#1f6fb2", 1.0, 0.8);
    walls(&mut s, sim, &v);
    if inset {
        let zoom = inset_view(sim, robot, (AXIS_LEFT + w + 24.0, 30.0));
        robot_marker(&mut s, sim, &v, robot, &zoom);
        inset_panel(&mut s, sim, robot, trail, &zoom);
    } else {
        robot_full(&mut s, sim, &v, robot);
    }
    metre_axes(&mut s, &v, (lo, hi));
    legend.draw(&mut s, 20.0, legend_top, width - 40.0);
    let _ = writeln!(
        s,
        r##"<text x="20" y="{line_y:.0}" font-size="13" fill="#222">{} — {:.2} m × {:.2} m</text>"##,
        label(&sim.arena().name),
        hi.x - lo.x,
        hi.y - lo.y,
    );
    scale_bar(&mut s, &v, hi.x - lo.x, width - 20.0, line_y);
    if let Some(g) = &opts.goal {
        goal_table(&mut s, g, 20.0, line_y + 14.0, width - 40.0);
    }
    s.push_str("</svg>\n");
    s
}

/// A frame's legend: the robot, its rays and sensors, the trail, the inset's square, the
/// arena's kinds of shape.
fn scene_legend(sim: &Simulator, trail: bool, inset: bool) -> Legend {
    let ir = &sim.params().ir;
    let mut l = Legend::default();
    l.add(Swatch::Circle("#e8e2c8", 1.0, "#222", 6.0), "robot (tick = heading)");
    l.add(
        Swatch::Line(CLEAR, 1.5, "", 1.0),
        "IR ray, nothing within the binary range",
    );
    l.add(
        Swatch::Line(SENSED, 1.5, "", 1.0),
        format!("IR ray, obstacle within {} m (reads 1)", ir.binary_range),
    );
    l.add(
        Swatch::Line("#555", 1.0, "2,2", 1.0),
        format!("ray beyond the binary range, to {} m", ir.max_range()),
    );
    l.add(Swatch::Circle("#555", 1.0, "none", 2.5), "ray's hit point");
    l.add(Swatch::Circle("#fff", 1.0, "#444", 3.0), "ground sensor: light floor");
    l.add(Swatch::Circle("#000", 1.0, "#444", 3.0), "dark floor");
    if trail {
        l.add(Swatch::Line("#1f6fb2", 1.5, "", 0.8), "trail (this episode)");
    }
    if inset {
        l.add(Swatch::Fill("none", 0.0, "#555"), "area of the zoomed inset");
    }
    arena_legend(&mut l, sim);
    l
}

/// A ray of sensor `i` at the robot's pose, metres: its origin, the end of its solid part (the
/// binary range, or the hit when nearer), its end (the hit, or the end of the lookup table when
/// nothing is nearer), and whether it hit something.
pub(crate) fn ray(sim: &Simulator, robot: &RobotState, i: usize) -> (Vec2, Vec2, Vec2, bool) {
    let ir = &sim.params().ir;
    let m = &ir.mounts[i];
    let (sn, cs) = robot.theta.sin_cos();
    let o = robot.position() + m.pos.rotate(cs, sn);
    let dir = Vec2::new((robot.theta + m.heading).cos(), (robot.theta + m.heading).sin());
    let d = robot.readings.ir_distance[i];
    let hit = d <= ir.max_range();
    let end = if hit { d } else { ir.max_range() };
    (o, o + dir * ir.binary_range.min(end), o + dir * end, hit)
}

/// The robot drawn in full in view `v`: body, rays (ended at their hits), labels, ground
/// sensors, heading.
fn robot_full(s: &mut String, sim: &Simulator, v: &View, robot: &RobotState) {
    let p = sim.params();
    let (sn, cs) = robot.theta.sin_cos();
    let centre = robot.position();
    let (cx, cy) = v.p(centre);
    let rad = p.body_radius * v.scale;
    let _ = writeln!(
        s,
        r##"<circle cx="{cx:.2}" cy="{cy:.2}" r="{rad:.2}" fill="#e8e2c8" stroke="#222" stroke-width="1"/>"##
    );
    for i in 0..p.ir.mounts.len() {
        let (o, near, end, hit) = ray(sim, robot, i);
        let ((ox, oy), (nx, ny), (ex, ey)) = (v.p(o), v.p(near), v.p(end));
        let col = if robot.readings.ir(i) { SENSED } else { CLEAR };
        let _ = writeln!(
            s,
            r##"<line x1="{nx:.2}" y1="{ny:.2}" x2="{ex:.2}" y2="{ey:.2}" stroke="{col}" stroke-width="1" stroke-dasharray="2,2"/><line x1="{ox:.2}" y1="{oy:.2}" x2="{nx:.2}" y2="{ny:.2}" stroke="{col}" stroke-width="1.5"/>"##
        );
        if hit {
            let _ = writeln!(s, r##"<circle cx="{ex:.2}" cy="{ey:.2}" r="2.5" fill="{col}"/>"##);
        }
        // The label just beyond the ray's end, where rays are far apart, on a halo.
        let a = robot.theta + p.ir.mounts[i].heading;
        let (lx, ly) = (ex + 11.0 * a.cos(), ey - 11.0 * a.sin());
        let _ = writeln!(
            s,
            r##"<text x="{lx:.1}" y="{:.1}" font-size="10" text-anchor="middle" fill="#333" stroke="#fbfaf5" stroke-width="3" paint-order="stroke">ps{i}</text>"##,
            ly + 3.5
        );
    }
    for (i, g) in p.ground_mounts.iter().enumerate() {
        let (gx, gy) = v.p(centre + g.rotate(cs, sn));
        let fill = if robot.readings.dark(i) { "#000" } else { "#fff" };
        let _ = writeln!(
            s,
            r##"<circle cx="{gx:.2}" cy="{gy:.2}" r="3" fill="{fill}" stroke="#444" stroke-width="0.5"/>"##
        );
    }
    let (hx, hy) = v.p(centre + Vec2::new(cs, sn) * p.body_radius);
    let _ = writeln!(
        s,
        r##"<line x1="{cx:.2}" y1="{cy:.2}" x2="{hx:.2}" y2="{hy:.2}" stroke="#222" stroke-width="1.5"/>"##
    );
}

/// The inset's view: a square of [`INSET_PX`] at `(left, top)` centred on the robot, wide
/// enough for the body and its rays' full length (with a margin).
fn inset_view(sim: &Simulator, robot: &RobotState, (left, top): (f64, f64)) -> View {
    let p = sim.params();
    let reach = p.ir.mounts.iter().map(|m| m.pos.norm()).fold(p.body_radius, f64::max) + p.ir.max_range();
    // A quarter more: room beyond the rays' ends for their labels (30 px).
    let half = 1.25 * reach;
    let lo = robot.position() - Vec2::new(half, half);
    let scale = INSET_PX / (2.0 * half);
    // What is drawn: the square and 10 px beyond it (the clip path trims those).
    let margin = 10.0 / scale;
    View {
        lo,
        scale,
        left,
        bottom: top + INSET_PX,
        window: Some(Window {
            lo: lo - Vec2::new(margin, margin),
            hi: lo + Vec2::new(2.0 * half + margin, 2.0 * half + margin),
        }),
    }
}

/// The robot in the arena's view when the inset shows it in full: a marker of at least 6 px
/// radius with its heading, and the square the inset `zoom` looks at.
fn robot_marker(s: &mut String, sim: &Simulator, v: &View, robot: &RobotState, zoom: &View) {
    let (cx, cy) = v.p(robot.position());
    let rad = (sim.params().body_radius * v.scale).max(6.0);
    let (hx, hy) = (cx + 1.6 * rad * robot.theta.cos(), cy - 1.6 * rad * robot.theta.sin());
    let side = INSET_PX / zoom.scale;
    let (x0, y0) = v.p(zoom.lo + Vec2::new(0.0, side));
    let _ = writeln!(
        s,
        r##"<rect x="{x0:.2}" y="{y0:.2}" width="{0:.2}" height="{0:.2}" fill="none" stroke="#555" stroke-width="1"/><circle cx="{cx:.2}" cy="{cy:.2}" r="{rad:.2}" fill="#e8e2c8" stroke="#222" stroke-width="1.5"/><line x1="{cx:.2}" y1="{cy:.2}" x2="{hx:.2}" y2="{hy:.2}" stroke="#222" stroke-width="2"/>"##,
        side * v.scale
    );
}

/// The inset: the arena around the robot in view `zoom`, clipped to its square, the robot in
/// full, a frame, a title and a scale bar of its own.
fn inset_panel(s: &mut String, sim: &Simulator, robot: &RobotState, trail: &[(f64, f64)], zoom: &View) {
    let (left, top) = (zoom.left, zoom.bottom - INSET_PX);
    let _ = writeln!(
        s,
        r##"<clipPath id="inset"><rect x="{left:.1}" y="{top:.1}" width="{INSET_PX}" height="{INSET_PX}"/></clipPath><text x="{left:.1}" y="{:.1}" font-size="12" fill="#222">around the robot (zoomed)</text><g clip-path="url(#inset)"><rect x="{left:.1}" y="{top:.1}" width="{INSET_PX}" height="{INSET_PX}" fill="#fff"/>"##,
        top - 8.0
    );
    tracks(s, sim, zoom);
    path(s, zoom, trail, "#1f6fb2", 1.5, 0.8);
    walls(s, sim, zoom);
    robot_full(s, sim, zoom, robot);
    let _ = writeln!(
        s,
        r##"</g><rect x="{left:.1}" y="{top:.1}" width="{INSET_PX}" height="{INSET_PX}" fill="none" stroke="#555"/>"##
    );
    scale_bar(
        s,
        zoom,
        INSET_PX / zoom.scale,
        left + INSET_PX - 10.0,
        zoom.bottom + 22.0,
    );
}

/// The text of one value in a goal table: up to three decimals, trailing zeros dropped.
fn value_text(v: Option<f64>) -> String {
    let Some(v) = v else { return "any".into() };
    if !v.is_finite() {
        return format!("{v}");
    }
    let t = if v.abs() >= 1000.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.3}")
    };
    let t = if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    };
    if t == "-0" {
        "0".into()
    } else {
        t
    }
}

/// A goal table's font.
const TABLE_FONT: Font = Font::regular(11.0);
/// The width of a goal table's column of row labels, pixels.
const LABEL_W: f64 = 70.0;
/// The height of a goal table's row, pixels.
const ROW_H: f64 = 15.0;

/// A column's width: its widest name or the widest value text (fixed, so that a frame's size
/// does not depend on the values).
fn column_width(g: &GoalTable) -> f64 {
    let widest = g.names.iter().map(|n| TABLE_FONT.width(n)).fold(0.0, f64::max);
    widest.max(TABLE_FONT.width("-999.999")).min(160.0) + 12.0
}

/// How many columns fit a band of `width` pixels, and how many bands the table takes.
fn table_layout(g: &GoalTable, width: f64) -> (usize, usize) {
    let per = (((width - LABEL_W) / column_width(g)).floor() as usize).max(1);
    (per, g.names.len().div_ceil(per).max(1))
}

/// The pixels a goal table takes at `width`.
fn goal_table_height(g: &GoalTable, width: f64) -> f64 {
    let rows = 2.0 + f64::from(u8::from(g.achieved.is_some()));
    let (_, bands) = table_layout(g, width);
    24.0 + bands as f64 * (rows * ROW_H + 8.0)
}

/// The goal table at `(x, top)` within `width`: the heading, then bands of columns (name,
/// desired, achieved).
fn goal_table(s: &mut String, g: &GoalTable, x: f64, top: f64, width: f64) {
    let (per, bands) = table_layout(g, width);
    let cw = column_width(g);
    let rows = 2 + usize::from(g.achieved.is_some());
    let _ = writeln!(
        s,
        r##"<text x="{x:.1}" y="{:.1}" font-size="12" font-weight="bold" fill="#222">{}</text>"##,
        top + 16.0,
        esc(&fit(g.heading, width, Font::bold(12.0)))
    );
    s.push_str(r##"<g font-size="11" fill="#222">"##);
    for b in 0..bands {
        let y0 = top + 24.0 + b as f64 * (rows as f64 * ROW_H + 8.0);
        let heads = ["attribute", "desired", "achieved"];
        for (r, head) in heads.iter().take(rows).enumerate() {
            let _ = write!(
                s,
                r##"<text x="{x:.1}" y="{:.1}" fill="#666">{head}</text>"##,
                y0 + (r as f64 + 0.8) * ROW_H
            );
        }
        for c in (b * per)..(((b + 1) * per).min(g.names.len())) {
            let cx = x + LABEL_W + (c - b * per) as f64 * cw;
            let cells = [
                g.names[c].clone(),
                value_text(g.desired.get(c).copied().flatten()),
                g.achieved.map(|a| value_text(a.get(c).copied())).unwrap_or_default(),
            ];
            for (r, t) in cells.iter().take(rows).enumerate() {
                let weight = if r == 1 { r#" font-weight="bold""# } else { "" };
                let _ = write!(
                    s,
                    r##"<text x="{cx:.1}" y="{:.1}"{weight}>{}</text>"##,
                    y0 + (r as f64 + 0.8) * ROW_H,
                    esc(&fit(t, cw - 8.0, TABLE_FONT))
                );
            }
        }
    }
    s.push_str("</g>\n");
}

#[cfg(test)]
mod tests {
    use super::*;
    use goalrl_sim::{Arena, EpuckParams};

    fn sim(preset: &str) -> Simulator {
        Simulator::new(Arena::preset(preset).unwrap(), EpuckParams::default()).unwrap()
    }

    /// The robot `d` metres from the small arena's right wall, facing it, its readings taken.
    fn facing_wall(sim: &Simulator, d: f64) -> RobotState {
        let mut r = sim.initial_state();
        r.x = 0.25 - d;
        r.theta = 0.0;
        sim.sense(&mut r, &mut goalrl::rng::rng(0));
        r
    }

    #[test]
    fn a_ray_ends_at_its_hit_point() {
        let sim = sim("small-25cm");
        let robot = facing_wall(&sim, 0.037 + 0.03);
        // ps0 and ps7 look forward at about ±17°: both hit the wall x = 0.25.
        for i in [0, 7] {
            let (o, near, end, hit) = ray(&sim, &robot, i);
            assert!(hit && robot.readings.ir(i));
            assert!(
                (end.x - 0.25).abs() < 1e-9,
                "ps{i} ends at the wall, not past it: {end:?}"
            );
            assert!(((end - o).norm() - robot.readings.ir_distance[i]).abs() < 1e-12);
            assert_eq!(near, end, "within the binary range the solid part is the whole ray");
        }
        // The drawn line ends there too.
        let svg = arena_svg(&sim, &robot, &[]);
        let (v, _, _) = View::fit(&sim, ARENA_PX.0, (AXIS_LEFT, 30.0));
        let (ex, ey) = v.p(ray(&sim, &robot, 0).2);
        assert!(svg.contains(&format!(
            r#"x2="{ex:.2}" y2="{ey:.2}" stroke="{SENSED}" stroke-width="1" stroke-dasharray"#
        )));
        assert!(
            svg.contains(&format!(r#"<circle cx="{ex:.2}" cy="{ey:.2}" r="2.5""#)),
            "the hit is marked"
        );
        // A ray that meets nothing runs to the end of the table.
        let (o, _, end, hit) = ray(&sim, &robot, 4);
        assert!(!hit || robot.readings.ir_distance[4] <= sim.params().ir.max_range());
        if !hit {
            assert!(((end - o).norm() - sim.params().ir.max_range()).abs() < 1e-12);
        }
    }

    #[test]
    fn the_robot_is_legible_in_a_large_arena() {
        let big = sim("open-5m");
        assert!(needs_inset(&big) && !needs_inset(&sim("small-25cm")));
        let svg = arena_svg(&big, &big.initial_state(), &[]);
        assert!(svg.contains("around the robot (zoomed)") && svg.contains(">area of the zoomed inset</text>"));
        // In the inset the body is at least MIN_ROBOT_PX in radius, and every label is drawn once.
        let zoom = inset_view(&big, &big.initial_state(), (0.0, 0.0));
        assert!(big.params().body_radius * zoom.scale >= MIN_ROBOT_PX);
        assert_eq!(svg.matches(">ps0</text>").count(), 1);
        // A frame has the same size wherever the robot is.
        let mut moved = big.initial_state();
        moved.x = 0.2;
        let head = |s: &str| s[..s.find('>').unwrap()].to_string();
        assert_eq!(head(&svg), head(&arena_svg(&big, &moved, &[(0.2, 0.2)])));
    }

    #[test]
    fn the_inset_draws_only_what_it_shows() {
        // The 5 m walls and a long trail at the inset's zoom stay within its square and 10 px
        // (else resvg rasterises a layer the size of the whole zoomed arena: 300 ms a frame).
        let big = sim("circular-track");
        let trail: Vec<(f64, f64)> = (0..500)
            .map(|i| (0.5 + 0.3 * (i as f64 / 40.0).cos(), 0.5 + 0.3 * (i as f64 / 40.0).sin()))
            .collect();
        for sim in [sim("open-5m"), big] {
            let svg = arena_svg(&sim, &sim.initial_state(), &trail);
            let inset = &svg[svg.find(r#"<g clip-path="url(#inset)">"#).unwrap()..];
            let inset = &inset[..inset.find("</g>").unwrap()];
            let zoom = inset_view(&sim, &sim.initial_state(), (0.0, 0.0));
            let left = svg[svg.find(r#"<clipPath id="inset"><rect x=""#).unwrap() + 30..]
                .split('"')
                .next()
                .unwrap();
            let left: f64 = left.parse().unwrap();
            for num in inset
                .split(['"', ' ', ',', 'M', 'L'])
                .filter_map(|t| t.parse::<f64>().ok())
            {
                assert!(num.abs() < left + INSET_PX + 12.0 + 1000.0, "{num}");
            }
            for x in ["x1", "x2"] {
                for part in inset.split(&format!(" {x}=\"")).skip(1) {
                    let v: f64 = part.split('"').next().unwrap().parse().unwrap();
                    assert!(v >= left - 10.5 && v <= left + INSET_PX + 10.5, "{x} = {v}");
                }
            }
            assert!(zoom.window.is_some());
        }
    }

    #[test]
    fn the_goal_table_shows_the_desired_and_achieved_values() {
        let sim = sim("small-25cm");
        let names: Vec<String> = ["v_l", "v_r", "theta"].iter().map(|s| s.to_string()).collect();
        let g = GoalTable {
            heading: "desired goal G (maintenance)",
            names: &names,
            desired: &[Some(6.5), None, Some(-0.0)],
            achieved: Some(&[1.25, 0.5, 2.71234]),
        };
        let opts = SceneOptions { goal: Some(g) };
        let svg = scene_svg(&sim, &sim.initial_state(), &[], &opts);
        for t in [
            ">desired goal G (maintenance)<",
            ">6.5<",
            ">any<",
            ">0<",
            ">1.25<",
            ">2.712<",
            ">theta<",
        ] {
            assert!(svg.contains(t), "{t}");
        }
        // Its size does not depend on the values.
        let other = SceneOptions {
            goal: Some(GoalTable {
                achieved: Some(&[-123.456, 0.0, 0.0]),
                ..g
            }),
        };
        let head = |s: &str| s[..s.find('>').unwrap()].to_string();
        assert_eq!(head(&svg), head(&scene_svg(&sim, &sim.initial_state(), &[], &other)));
        assert_eq!(value_text(Some(1.0)), "1");
        assert_eq!(value_text(Some(-0.0004)), "0");
    }
}
