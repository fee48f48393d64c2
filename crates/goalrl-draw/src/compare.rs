//! Charts of the Section 6.2 comparison (`goalrl allgoal`): goals mastered and competence
//! against real steps, one line per goal-selection strategy, and the share of the budget each
//! strategy spent on each goal. Learning curves ([`crate::curves_svg`]) show one learner per
//! panel; these compare several learners in one panel, with the same ticks, escaping, fonts and
//! rasteriser as every other figure.

use std::fmt::Write as _;

use goalrl_repro::allgoal::Comparison;

use crate::{esc, ticks};

/// Colours of the strategies, in order.
pub const COLOURS: [&str; 8] = [
    "#222222", "#1f5fa8", "#6aa7e0", "#8c8c8c", "#d9480f", "#2b8a3e", "#9c36b5", "#e8590c",
];

/// `25k` for a round thousand of steps, else the steps with thousands separators.
pub fn k(steps: u64) -> String {
    if steps >= 1000 && steps % 1000 == 0 {
        format!("{}k", steps / 1000)
    } else {
        crate::thousands(steps)
    }
}

fn svg_header(s: &mut String, w: f64, h: f64) {
    let _ = writeln!(
        s,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif"><rect width="100%" height="100%" fill="#fff"/>"##
    );
}

fn legend(s: &mut String, c: &Comparison, x0: f64, y: f64, random: bool) {
    let mut x = x0;
    for (i, st) in c.strategies.iter().enumerate() {
        let _ = writeln!(
            s,
            r##"<line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{}" stroke-width="2"/><text x="{:.1}" y="{:.1}" font-size="12" fill="#222">{}</text>"##,
            x + 20.0,
            COLOURS[i % COLOURS.len()],
            x + 25.0,
            y + 4.0,
            esc(&st.name)
        );
        x += 35.0 + 7.0 * st.name.len() as f64;
    }
    if random {
        let _ = writeln!(
            s,
            r##"<line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#555" stroke-dasharray="5 3"/><text x="{:.1}" y="{:.1}" font-size="12" fill="#222">random policy</text>"##,
            x + 20.0,
            x + 25.0,
            y + 4.0
        );
    }
}

/// A chart's axes: `(x, y)` mapping closures are built by the caller from the returned frame.
struct Frame {
    ox: f64,
    oy: f64,
    w: f64,
    h: f64,
    xtop: f64,
    ytop: f64,
}

impl Frame {
    fn x(&self, v: f64) -> f64 {
        self.ox + v / self.xtop * self.w
    }
    fn y(&self, v: f64) -> f64 {
        self.oy + self.h - v.clamp(0.0, self.ytop) / self.ytop * self.h
    }
}

#[allow(clippy::too_many_arguments)]
fn axes(s: &mut String, ox: f64, oy: f64, w: f64, h: f64, xmax: f64, ymax: f64, font: f64, xlabels: bool) -> Frame {
    let (xt, xtop) = ticks(xmax.max(1.0), 4);
    let (yt, ytop) = ticks(ymax.max(1e-9), 4);
    let f = Frame {
        ox,
        oy,
        w,
        h,
        xtop,
        ytop,
    };
    let _ = writeln!(
        s,
        r##"<rect x="{ox:.1}" y="{oy:.1}" width="{w:.1}" height="{h:.1}" fill="#fff" stroke="#bbb"/>"##
    );
    for &t in &yt {
        let py = f.y(t);
        let label = if ytop >= 10.0 {
            format!("{t:.0}")
        } else {
            format!("{t:.2}")
        };
        let _ = writeln!(
            s,
            r##"<line x1="{ox:.1}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="#eee"/><text x="{:.1}" y="{:.1}" font-size="{font}" text-anchor="end" fill="#444">{label}</text>"##,
            ox + w,
            ox - 3.0,
            py + 3.5
        );
    }
    for &t in xt.iter().filter(|_| xlabels) {
        let px = f.x(t);
        let label = if t >= 1000.0 {
            format!("{}k", t / 1000.0)
        } else {
            format!("{t:.0}")
        };
        let _ = writeln!(
            s,
            r##"<text x="{px:.1}" y="{:.1}" font-size="{font}" text-anchor="middle" fill="#444">{label}</text>"##,
            oy + h + font + 2.0
        );
    }
    f
}

fn polyline(s: &mut String, f: &Frame, xs: &[u64], ys: &[f64], colour: &str, dash: bool, width: f64) {
    let mut d = String::new();
    for (i, (&x, &y)) in xs.iter().zip(ys).enumerate() {
        let _ = write!(
            d,
            "{}{:.1},{:.1} ",
            if i == 0 { "M" } else { "L" },
            f.x(x as f64),
            f.y(y)
        );
    }
    let dash = if dash { r#" stroke-dasharray="5 3""# } else { "" };
    let _ = writeln!(
        s,
        r##"<path d="{d}" fill="none" stroke="{colour}" stroke-width="{width}"{dash}/>"##
    );
}

/// Goals mastered (on the mean curve, at each test) against real steps, one line per strategy.
pub fn mastered_svg(c: &Comparison) -> String {
    let (w, h) = (760.0, 380.0);
    let mut s = String::new();
    svg_header(&mut s, w, h);
    let _ = writeln!(
        s,
        r##"<text x="20" y="22" font-size="14" fill="#222">Goals mastered (competence at that test passes the mastery level) against real steps</text>"##
    );
    legend(&mut s, c, 20.0, 44.0, false);
    let f = axes(
        &mut s,
        60.0,
        70.0,
        w - 90.0,
        h - 120.0,
        c.total_steps as f64,
        c.goals.len() as f64,
        11.0,
        true,
    );
    for (i, st) in c.strategies.iter().enumerate() {
        let counts: Vec<f64> = st
            .mastered_then
            .iter()
            .map(|row| row.iter().filter(|&&m| m).count() as f64)
            .collect();
        polyline(
            &mut s,
            &f,
            &c.test_steps,
            &counts,
            COLOURS[i % COLOURS.len()],
            false,
            2.0,
        );
    }
    let _ = writeln!(
        s,
        r##"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle" fill="#444">real steps</text><text transform="translate(18,{:.1}) rotate(-90)" font-size="12" text-anchor="middle" fill="#444">goals mastered</text></svg>"##,
        60.0 + (w - 90.0) / 2.0,
        h - 12.0,
        70.0 + (h - 120.0) / 2.0
    );
    s
}

/// Competence against real steps: one panel per goal, a line per strategy, the random policy
/// dashed.
pub fn competence_svg(c: &Comparison) -> String {
    let n = c.goals.len();
    let cols = 6;
    let rows = n.div_ceil(cols);
    let (pw, ph, gx, gy, left, top) = (170.0, 95.0, 40.0, 40.0, 50.0, 70.0);
    let w = left + cols as f64 * (pw + gx);
    let h = top + rows as f64 * (ph + gy) + 10.0;
    let mut s = String::new();
    svg_header(&mut s, w, h);
    let _ = writeln!(
        s,
        r##"<text x="20" y="22" font-size="14" fill="#222">Competence of each goal's greedy policy (its metric per test run) against real steps</text>"##
    );
    legend(&mut s, c, 20.0, 44.0, true);
    for g in 0..n {
        let ox = left + (g % cols) as f64 * (pw + gx);
        let oy = top + (g / cols) as f64 * (ph + gy);
        let ymax = c
            .strategies
            .iter()
            .flat_map(|st| st.competence.iter().map(move |row| row[g]))
            .chain([c.random[g]])
            .fold(0.0, f64::max);
        let info = &c.goals[g];
        let _ = writeln!(
            s,
            r##"<text x="{ox:.1}" y="{:.1}" font-size="11" font-weight="bold" fill="#222">{} ({}, {})</text>"##,
            oy - 5.0,
            esc(&info.id),
            info.metric,
            if info.valid == Some(false) {
                "invalid"
            } else {
                info.reward.as_str()
            }
        );
        let f = axes(&mut s, ox, oy, pw, ph, c.total_steps as f64, ymax.max(1.0), 9.0, true);
        let base = vec![c.random[g]; c.test_steps.len()];
        polyline(&mut s, &f, &c.test_steps, &base, "#555", true, 1.2);
        for (i, st) in c.strategies.iter().enumerate() {
            let ys: Vec<f64> = st.competence.iter().map(|row| row[g]).collect();
            polyline(&mut s, &f, &c.test_steps, &ys, COLOURS[i % COLOURS.len()], false, 1.5);
        }
    }
    s.push_str("</svg>\n");
    s
}

/// Share of the budget pursued per goal, one bar group per goal.
pub fn pursuit_svg(c: &Comparison) -> String {
    let n = c.goals.len();
    let ns = c.strategies.len().max(1);
    let (left, top, ph) = (60.0, 70.0, 220.0);
    let group = 4.0 * ns as f64 + 6.0;
    let w = left + n as f64 * group + 20.0;
    let h = top + ph + 50.0;
    let mut s = String::new();
    svg_header(&mut s, w.max(760.0), h);
    let _ = writeln!(
        s,
        r##"<text x="20" y="22" font-size="14" fill="#222">Share of the budget spent pursuing each goal (invalid goals in red)</text>"##
    );
    legend(&mut s, c, 20.0, 44.0, false);
    let ymax = c
        .strategies
        .iter()
        .flat_map(|st| st.pursued_share.iter().copied())
        .fold(0.0, f64::max);
    let f = axes(
        &mut s,
        left,
        top,
        n as f64 * group,
        ph,
        n as f64,
        ymax.max(0.01),
        10.0,
        false,
    );
    // The x ticks of `axes` are goal counts; the goal ids are the labels that matter.
    for g in 0..n {
        let x0 = left + g as f64 * group + 3.0;
        for (i, st) in c.strategies.iter().enumerate() {
            let v = st.pursued_share[g];
            let y = f.y(v);
            let _ = writeln!(
                s,
                r##"<rect x="{:.1}" y="{y:.1}" width="4" height="{:.1}" fill="{}"/>"##,
                x0 + 4.0 * i as f64,
                top + ph - y,
                COLOURS[i % COLOURS.len()]
            );
        }
        let colour = if c.goals[g].valid == Some(false) {
            "#c92a2a"
        } else {
            "#222"
        };
        let _ = writeln!(
            s,
            r##"<text transform="translate({:.1},{:.1}) rotate(-60)" font-size="10" text-anchor="end" fill="{colour}">{}</text>"##,
            x0 + group / 2.0,
            top + ph + 26.0,
            esc(&c.goals[g].id)
        );
    }
    s.push_str("</svg>\n");
    s
}
