//! SVG drawings of arenas, the robot, its sensors and trajectories. Plain SVG text: no fonts or
//! system libraries needed, opens in any browser.

use goalrl_sim::{RobotState, Simulator, Track, Vec2};
use std::fmt::Write;

/// Maps arena metres to SVG pixels (y up in the arena, down in SVG).
struct View {
    lo: Vec2,
    scale: f64,
    h: f64,
}

impl View {
    fn p(&self, v: Vec2) -> (f64, f64) {
        (
            (v.x - self.lo.x) * self.scale + 20.0,
            self.h - ((v.y - self.lo.y) * self.scale) + 20.0,
        )
    }
}

/// The arena, the robot at `robot` with its 8 IR rays (solid to the binary range, dotted to the
/// end of the lookup table) and ground sensors, and optional trajectory points.
pub fn arena_svg(sim: &Simulator, robot: &RobotState, trajectory: &[(f64, f64)]) -> String {
    let a = sim.arena();
    let (lo, hi) = a.bounds;
    let size = 760.0;
    let scale = size / (hi.x - lo.x).max(hi.y - lo.y);
    let (w, h) = ((hi.x - lo.x) * scale, (hi.y - lo.y) * scale);
    let v = View { lo, scale, h };
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" viewBox="0 0 {:.0} {:.0}" font-family="sans-serif">"#,
        w + 40.0,
        h + 70.0,
        w + 40.0,
        h + 70.0
    );
    let _ = writeln!(s, r##"<rect x="0" y="0" width="100%" height="100%" fill="#fbfaf5"/>"##);
    for t in &a.tracks {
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
    if !trajectory.is_empty() {
        let mut d = String::new();
        for (i, &(x, y)) in trajectory.iter().enumerate() {
            let (px, py) = v.p(Vec2::new(x, y));
            let _ = write!(d, "{}{px:.1},{py:.1} ", if i == 0 { "M" } else { "L" });
        }
        let _ = writeln!(
            s,
            r##"<path d="{d}" fill="none" stroke="#1f6fb2" stroke-width="1" stroke-opacity="0.8"/>"##
        );
    }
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
        a.name,
        hi.x - lo.x,
        hi.y - lo.y,
        p.ir.binary_range,
        p.ir.max_range()
    );
    s.push_str("</svg>\n");
    s
}
