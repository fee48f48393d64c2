//! Replays: one recorded trial ([`goalrl_repro::replay::Recording`]) animated — the arena, the
//! robot's pose over time, its IR sensors lit by what they sense, and each step's reward as
//! colour — as an HTML fragment with play/pause and a time slider ([`replay_html`]), a page of
//! its own ([`replay_page`]), or an animated SVG for slides ([`replay_svg`]).
//!
//! Design decisions:
//!
//! - **Self-contained.** The fragment is a `<div>` holding an inline `<svg>` and an inline
//!   `<script>` with the frames as JSON: no network, no library, no external file; it works
//!   from `file://`. Every element id starts with the fragment's id, and the script is a
//!   function called with that prefix and its data, so any number of replays share a page.
//! - **What is drawn.** The arena to scale (walls, cylinders, dark tracks) with a metre scale
//!   bar, the whole path faint and the last [`TRAIL`] frames dark, the robot with its heading,
//!   its eight IR rays drawn to where each hits (red: within the binary range, the learner's
//!   bit; orange, brighter when nearer: sensed beyond it; grey: nothing in range) and, where
//!   they matter, its ground sensors (black: on a dark track). In a large arena the robot is
//!   drawn at least [`MIN_ROBOT_PX`] pixels in radius, and the legend says by how much it was
//!   enlarged.
//! - **Reward as colour.** The robot is filled by its step's reward on a grey (φ) to green (σ)
//!   scale; under the arena a strip shows, across the whole trial, the share of steps rewarded
//!   σ (from [`Frame::share`](goalrl_repro::replay::Frame::share), so every step counts
//!   whatever the sampling), with a cursor at the current frame.
//! - **Small.** Positions and angles go as pixels and degrees with one decimal, each sensor as
//!   one digit (its distance in ninths of the ray), rewards as an index into their few
//!   distinct values: 40–60 bytes a frame, 105–145 kB for the default (at most 2,000) frames
//!   of a 25,000-step trial with the drawing. The animated SVG encodes colours and rays only where they change (SMIL
//!   `keyTimes`), the pose at every frame.
//! - **Time.** [`FPS`] frames a second (×1, faster with the speed menu); the SVG loops at the
//!   same rate. Output is a pure function of the recording: the same bytes every time.

use std::fmt::Write;

use goalrl_repro::experiment::Policy;
use goalrl_repro::replay::{Recording, TrackShape};

use crate::{esc, label, nice_step, thousands};

/// Frames shown a second at speed ×1 (HTML) and in the animated SVG.
pub const FPS: f64 = 30.0;
/// The smallest radius the robot is drawn with, pixels (enlarged, and said so, below it).
pub const MIN_ROBOT_PX: f64 = 9.0;
/// Frames of the dark trail behind the robot (HTML).
pub const TRAIL: usize = 40;
/// The view zooms to where the robot went when that spans less than this share of the arena.
pub const ZOOM_BELOW: f64 = 0.6;
/// The margin around where the robot went, as a share of its extent.
const ZOOM_MARGIN: f64 = 0.15;
/// The arena's box and the reward strip's width, pixels.
const PANEL: f64 = 560.0;
const PAD: f64 = 20.0;
const STRIP_H: f64 = 14.0;
/// Grey (φ) to green (σ): the colour of a reward level 0..=10.
const PALETTE: [&str; 11] = [
    "#c4c4c4", "#b5c9b4", "#a5cda4", "#96d094", "#86c985", "#75c076", "#61b566", "#4caa57", "#389e48", "#25923b",
    "#14862f",
];

/// Where everything goes, pixels.
struct Layout {
    /// The part of the arena drawn, metres: lower left and upper right.
    lo: (f64, f64),
    hi: (f64, f64),
    scale: f64,
    /// Top-left of the arena's box.
    ox: f64,
    /// Height of the arena drawing.
    h: f64,
    /// How much the robot is enlarged (1: to scale).
    glyph: f64,
    /// Top of the reward strip.
    strip_y: f64,
    /// The drawing's size.
    width: f64,
    height: f64,
}

impl Layout {
    fn of(rec: &Recording) -> Self {
        let [x0, y0, x1, y1] = view(rec);
        let span = (x1 - x0).max(y1 - y0).max(1e-9);
        let scale = PANEL / span;
        let (w, h) = ((x1 - x0) * scale, (y1 - y0) * scale);
        let glyph = (MIN_ROBOT_PX / (rec.robot.body_radius * scale)).max(1.0);
        let strip_y = PAD + h + 26.0;
        Layout {
            lo: (x0, y0),
            hi: (x1, y1),
            scale,
            ox: PAD + (PANEL - w) / 2.0,
            h,
            glyph,
            strip_y,
            width: PANEL + 2.0 * PAD,
            height: strip_y + STRIP_H + 22.0,
        }
    }

    /// Whether the view is a part of the arena (see [`view`]).
    fn zoomed(&self, rec: &Recording) -> bool {
        let [x0, y0, x1, y1] = rec.arena.bounds;
        (self.lo, self.hi) != ((x0, y0), (x1, y1))
    }

    /// Arena metres to pixels.
    fn p(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.ox + (x - self.lo.0) * self.scale,
            PAD + self.h - (y - self.lo.1) * self.scale,
        )
    }

    /// Robot-frame metres to the robot glyph's pixels (x forward, y left; SVG's y is down).
    fn g(&self, x: f64, y: f64) -> (f64, f64) {
        let k = self.scale * self.glyph;
        (x * k, -y * k)
    }
}

/// The part of the arena drawn `[x0, y0, x1, y1]`: where the robot went, with a margin of
/// [`ZOOM_MARGIN`] of its extent (at least the robot's reach), when that is less than
/// [`ZOOM_BELOW`] of the arena's span; otherwise the whole arena. A learner that stays in a
/// corner of the 5 m arena is then watched at a size where its sensors show.
fn view(rec: &Recording) -> [f64; 4] {
    let a = rec.arena.bounds;
    let Some(f) = rec.frames.first() else { return a };
    let start = [f64::from(f.x), f64::from(f.y), f64::from(f.x), f64::from(f.y)];
    let [px0, py0, px1, py1] = rec.frames.iter().fold(start, |b, f| {
        let (x, y) = (f64::from(f.x), f64::from(f.y));
        [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)]
    });
    let reach = 2.0 * (rec.robot.body_radius + rec.robot.ir_max_range);
    let pad = (ZOOM_MARGIN * (px1 - px0).max(py1 - py0)).max(reach);
    let v = [
        (px0 - pad).max(a[0]),
        (py0 - pad).max(a[1]),
        (px1 + pad).min(a[2]),
        (py1 + pad).min(a[3]),
    ];
    let span = |b: &[f64; 4]| (b[2] - b[0]).max(b[3] - b[1]);
    if span(&v) < ZOOM_BELOW * span(&a) {
        v
    } else {
        a
    }
}

/// Safe as an HTML id and a JavaScript string: letters, digits, `-` and `_` (others become
/// `_`), starting with a letter.
fn plain_id(id: &str) -> String {
    let mut s: String = id
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !s.starts_with(|c: char| c.is_ascii_alphabetic()) {
        s.insert(0, 'r');
    }
    s
}

/// The reward range coloured: φ to σ, widened to every recorded reward.
fn reward_range(rec: &Recording) -> (f64, f64) {
    rec.frames
        .iter()
        .fold((rec.phi.min(rec.sigma), rec.sigma.max(rec.phi)), |(lo, hi), f| {
            (lo.min(f64::from(f.reward)), hi.max(f64::from(f.reward)))
        })
}

/// A value of `lo..=hi` as a palette level.
fn level(v: f64, (lo, hi): (f64, f64)) -> usize {
    if hi > lo {
        (((v - lo) / (hi - lo)).clamp(0.0, 1.0) * 10.0).round() as usize
    } else {
        10
    }
}

/// A sensor's distance as a digit: ninths of the ray's length (9: nothing in range).
fn ray_level(d: f32, max: f64) -> u8 {
    ((f64::from(d) / max).clamp(0.0, 1.0) * 9.0).round() as u8
}

/// The arena: dark tracks, walls and cylinders, clipped to the view (`{p}clip`), and a scale
/// bar under it.
fn arena(s: &mut String, rec: &Recording, l: &Layout, p: &str) {
    let a = &rec.arena;
    let k = l.scale;
    let ((cx0, cy0), (cx1, cy1)) = (l.p(l.lo.0, l.hi.1), l.p(l.hi.0, l.lo.1));
    let _ = writeln!(
        s,
        r#"<clipPath id="{p}clip"><rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}"/></clipPath><g clip-path="url(#{p}clip)">"#,
        cx0 - 3.0,
        cy0 - 3.0,
        cx1 - cx0 + 6.0,
        cy1 - cy0 + 6.0
    );
    for t in &a.tracks {
        match t {
            TrackShape::Polyline { segments, half_width } => {
                for w in segments {
                    let ((x1, y1), (x2, y2)) = (l.p(w[0], w[1]), l.p(w[2], w[3]));
                    let _ = writeln!(
                        s,
                        r##"<line x1="{x1:.1}" y1="{y1:.1}" x2="{x2:.1}" y2="{y2:.1}" stroke="#555" stroke-width="{:.1}" stroke-linecap="round"/>"##,
                        2.0 * half_width * k
                    );
                }
            }
            TrackShape::Ring {
                center,
                radius,
                half_width,
            } => {
                let (cx, cy) = l.p(center[0], center[1]);
                let _ = writeln!(
                    s,
                    r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="{:.1}" fill="none" stroke="#555" stroke-width="{:.1}"/>"##,
                    radius * k,
                    2.0 * half_width * k
                );
            }
        }
    }
    for w in &a.walls {
        let ((x1, y1), (x2, y2)) = (l.p(w[0], w[1]), l.p(w[2], w[3]));
        let _ = writeln!(
            s,
            r##"<line x1="{x1:.1}" y1="{y1:.1}" x2="{x2:.1}" y2="{y2:.1}" stroke="#c0562f" stroke-width="3" stroke-linecap="round"/>"##
        );
    }
    for (c, fill) in a
        .cylinders
        .iter()
        .map(|c| (c, "#c0562f"))
        .chain(a.enclosures.iter().map(|c| (c, "none")))
    {
        let (cx, cy) = l.p(c[0], c[1]);
        let _ = writeln!(
            s,
            r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="{:.1}" fill="{fill}" stroke="#c0562f" stroke-width="3"/>"##,
            c[2] * k
        );
    }
    s.push_str("</g>\n");
    scale_bar(s, l, l.hi.0 - l.lo.0);
}

/// A bar of a round length, about a fifth of the arena's width, under its right corner.
fn scale_bar(s: &mut String, l: &Layout, width_m: f64) {
    let len = nice_step(width_m / 5.0);
    let right = l.ox + width_m * l.scale;
    let (x, y) = (right - len * l.scale, PAD + l.h + 12.0);
    let text = if len < 1.0 {
        format!("{:.0} cm", len * 100.0)
    } else {
        format!("{len} m")
    };
    let _ = writeln!(
        s,
        r##"<path d="M{x:.1},{:.1}V{y:.1}H{right:.1}V{:.1}" fill="none" stroke="#222" stroke-width="1.5"/><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end" fill="#222">{text}</text>"##,
        y - 4.0,
        y - 4.0,
        x - 6.0,
        y + 1.0
    );
}

/// The whole path, faint: where the robot went over the frames.
fn path(s: &mut String, rec: &Recording, l: &Layout) {
    let mut d = String::with_capacity(rec.frames.len() * 12);
    for (i, f) in rec.frames.iter().enumerate() {
        let (x, y) = l.p(f64::from(f.x), f64::from(f.y));
        let _ = write!(d, "{}{x:.1},{y:.1}", if i == 0 { "M" } else { " " });
    }
    let _ = writeln!(
        s,
        r##"<path d="{d}" fill="none" stroke="#1f6fb2" stroke-width="1" stroke-opacity="0.25" stroke-linejoin="round"/>"##
    );
}

/// The strip of shares rewarded over the trial: one rectangle per run of equal colour, the
/// frames binned to the strip's pixels; then step labels, and the cursor (with id `cursor`,
/// or moved by `animate`).
fn strip(s: &mut String, rec: &Recording, l: &Layout, cursor_id: &str, animate: &str) {
    let n = rec.frames.len().max(1);
    let bins = n.min(PANEL as usize);
    let levels: Vec<usize> = (0..bins)
        .map(|b| {
            let fs = &rec.frames[b * n / bins..((b + 1) * n / bins).max(b * n / bins + 1).min(rec.frames.len())];
            let share = fs.iter().map(|f| f64::from(f.share)).sum::<f64>() / fs.len().max(1) as f64;
            level(share, (0.0, 1.0))
        })
        .collect();
    let (x0, y) = (PAD, l.strip_y);
    let _ = writeln!(
        s,
        r##"<rect x="{x0}" y="{y:.1}" width="{PANEL}" height="{STRIP_H}" fill="{}"/>"##,
        PALETTE[0]
    );
    let mut b = 0;
    while b < bins {
        let e = (b..bins).find(|&e| levels[e] != levels[b]).unwrap_or(bins);
        if levels[b] != 0 {
            let (xa, xb) = (x0 + PANEL * b as f64 / bins as f64, x0 + PANEL * e as f64 / bins as f64);
            let _ = writeln!(
                s,
                r##"<rect x="{xa:.1}" y="{y:.1}" width="{:.1}" height="{STRIP_H}" fill="{}"/>"##,
                xb - xa,
                PALETTE[levels[b]]
            );
        }
        b = e;
    }
    let first = rec.frames.first().map_or(0, |f| f.step);
    let _ = writeln!(
        s,
        r##"<g font-size="10" fill="#444"><text x="{x0}" y="{:.1}">step {}</text><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text></g>"##,
        y + STRIP_H + 12.0,
        thousands(first),
        x0 + PANEL,
        y + STRIP_H + 12.0,
        thousands(rec.steps)
    );
    let _ = writeln!(
        s,
        r##"<g id="{cursor_id}"><line x1="{x0}" y1="{:.1}" x2="{x0}" y2="{:.1}" stroke="#222" stroke-width="2"/>{animate}</g>"##,
        y - 3.0,
        y + STRIP_H + 3.0
    );
}

/// Each IR ray in the glyph's pixels: `[x0, y0, angle, length]`, the angle in SVG degrees
/// (clockwise on screen), the length the ray's full length.
fn ray_mounts(rec: &Recording, l: &Layout) -> [[f64; 4]; 8] {
    std::array::from_fn(|i| {
        let [mx, my, h] = rec.robot.ir_mounts[i];
        let (x0, y0) = l.g(mx, my);
        [x0, y0, -h.to_degrees(), rec.robot.ir_max_range * l.scale * l.glyph]
    })
}

/// The robot glyph at the origin, facing +x: rays `{p}ir0..7` (each holding `rays[i]`, e.g.
/// SMIL animations), ground sensors `{p}gs0..2` when used, the body `{p}body` (holding
/// `fill_anim`) and a heading tick. Returns nothing; the caller wraps it in the pose's group.
fn glyph(s: &mut String, rec: &Recording, l: &Layout, p: &str, rays: &[String; 8], fill_anim: &str) {
    let m = ray_mounts(rec, l);
    for (i, [x0, y0, angle, len]) in m.iter().enumerate() {
        let _ = writeln!(
            s,
            r##"<g transform="translate({x0:.1},{y0:.1}) rotate({angle:.1})"><line id="{p}ir{i}" x1="0" y1="0" x2="{len:.1}" y2="0" stroke="#999" stroke-width="2" stroke-opacity="0.4" stroke-linecap="round">{}</line></g>"##,
            rays[i]
        );
    }
    let r = rec.robot.body_radius * l.scale * l.glyph;
    let _ = writeln!(
        s,
        r##"<circle id="{p}body" r="{r:.1}" fill="{}" stroke="#222" stroke-width="1.2">{fill_anim}</circle><line x1="0" y1="0" x2="{r:.1}" y2="0" stroke="#222" stroke-width="2"/>"##,
        PALETTE[0]
    );
    if rec.robot.ground_used {
        for (i, [gx, gy]) in rec.robot.ground_mounts.iter().enumerate() {
            let (x, y) = l.g(*gx, *gy);
            let _ = writeln!(
                s,
                r##"<circle id="{p}gs{i}" cx="{x:.1}" cy="{y:.1}" r="{:.1}" fill="#fff" stroke="#444" stroke-width="0.6"/>"##,
                (r / 6.0).max(1.5)
            );
        }
    }
}

/// The drawing's text under the strip: what is shown and how to read it.
fn legend(rec: &Recording, l: &Layout) -> String {
    let who = match rec.policy {
        Policy::Learner => "the learner",
        Policy::Random => "the random policy",
    };
    let sampled = if rec.every == 1 {
        "every step".to_string()
    } else {
        format!("every {} steps", thousands(rec.every))
    };
    let [x0, y0, x1, y1] = rec.arena.bounds;
    let zoom = if l.zoomed(rec) {
        format!(
            " Zoomed to where the robot went: {:.2} m × {:.2} m of the {:.2} m × {:.2} m arena.",
            l.hi.0 - l.lo.0,
            l.hi.1 - l.lo.1,
            x1 - x0,
            y1 - y0
        )
    } else {
        String::new()
    };
    let enlarged = if l.glyph > 1.01 {
        format!("; robot and rays drawn ×{:.1}", l.glyph)
    } else {
        String::new()
    };
    format!(
        "{} of {}, {} row {} ({}), {} reward, {} frames ({sampled}) of {} steps. Robot colour: its step's \
         reward, grey φ = {} to green σ = {}; strip: share of steps rewarded σ over time. IR rays to \
         what they hit: red within the binary range ({} m), orange beyond it{enlarged}.{zoom}",
        capitalised(&label(&rec.trial_label())),
        who,
        label(&rec.experiment),
        label(&rec.row),
        label(&rec.label),
        label(&rec.reward),
        thousands(rec.frames.len() as u64),
        thousands(rec.steps),
        rec.phi,
        rec.sigma,
        rec.robot.ir_binary_range
    )
}

/// `t` with its first letter in capitals.
fn capitalised(t: &str) -> String {
    let mut c = t.chars();
    c.next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}

/// The frames as the script reads them (see `replay.js`): JSON, column by column.
fn frames_json(rec: &Recording, l: &Layout) -> String {
    let fs = &rec.frames;
    let range = reward_range(rec);
    let mut values: Vec<f32> = fs.iter().map(|f| f.reward).collect();
    values.sort_by(f32::total_cmp);
    values.dedup();
    let col = |f: &dyn Fn(&goalrl_repro::replay::Frame) -> String| fs.iter().map(f).collect::<Vec<_>>().join(",");
    let pos: Vec<(f64, f64)> = fs.iter().map(|f| l.p(f64::from(f.x), f64::from(f.y))).collect();
    let max = rec.robot.ir_max_range;
    let mounts: Vec<String> = ray_mounts(rec, l).iter().map(|m| format!("{:.1}", m[3])).collect();
    let names: Vec<String> = rec.actions.iter().map(|a| json_string(a)).collect();
    format!(
        r#"{{"first":{},"every":{},"steps":{},"dt":{},"fps":{FPS},"sw":{PANEL},"trail":{TRAIL},"pal":[{}],"names":[{}],"rv":[{}],"m":[{}],"x":[{}],"y":[{}],"t":[{}],"c":[{}],"ir":[{}],"b":[{}],"g":[{}],"a":[{}],"r":[{}],"ok":"{}"}}"#,
        fs.first().map_or(1, |f| f.step),
        rec.every,
        rec.steps,
        rec.dt,
        PALETTE.map(|c| format!("\"{c}\"")).join(","),
        names.join(","),
        values
            .iter()
            .map(|v| json_string(&v.to_string()))
            .collect::<Vec<_>>()
            .join(","),
        mounts.join(","),
        pos.iter().map(|p| format!("{:.1}", p.0)).collect::<Vec<_>>().join(","),
        pos.iter().map(|p| format!("{:.1}", p.1)).collect::<Vec<_>>().join(","),
        col(&|f| format!("{:.1}", f64::from(f.theta).to_degrees())),
        col(&|f| level(f64::from(f.reward), range).to_string()),
        col(&|f| format!(
            "\"{}\"",
            f.ir_distance
                .map(|d| (b'0' + ray_level(d, max)) as char)
                .iter()
                .collect::<String>()
        )),
        col(&|f| f.ir.to_string()),
        if rec.robot.ground_used {
            col(&|f| f.ground.to_string())
        } else {
            String::new()
        },
        col(&|f| f.action.to_string()),
        col(&|f| values.partition_point(|v| *v < f.reward).to_string()),
        fs.iter().map(|f| if f.success { '1' } else { '0' }).collect::<String>(),
    )
}

/// A JSON string literal that is also safe inside an HTML `<script>` (no `<`, `>` or `&`).
fn json_string(t: &str) -> String {
    let mut s = String::from("\"");
    for c in t.chars() {
        match c {
            '"' => s.push_str("\\\""),
            '\\' => s.push_str("\\\\"),
            c if (c as u32) < 0x20 || matches!(c, '<' | '>' | '&' | '\u{2028}' | '\u{2029}') => {
                let _ = write!(s, "\\u{:04x}", c as u32);
            }
            c => s.push(c),
        }
    }
    s.push('"');
    s
}

/// The SVG's opening tag and background.
fn svg_open(s: &mut String, l: &Layout, extra_h: f64, attrs: &str) {
    let (w, h) = (l.width, l.height + extra_h);
    let _ = writeln!(
        s,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="DejaVu Sans, Arial, sans-serif"{attrs}><rect width="100%" height="100%" fill="#fbfaf5"/>"##
    );
}

/// The replay as an HTML fragment: a `<div id="{id}">` with the drawing, play/pause, a time
/// slider, a speed menu, the current step's action and reward, a legend, and the script that
/// animates them (see the module docs). `id` should be unique on the page; characters other
/// than letters, digits, `-` and `_` are replaced by `_` (and an `r` put first unless it
/// starts with a letter), so give ids that differ in those.
pub fn replay_html(rec: &Recording, id: &str) -> String {
    let id = plain_id(id);
    let p = format!("{id}-");
    let l = Layout::of(rec);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<div class="goalrl-replay" id="{id}" style="font:13px DejaVu Sans, Arial, sans-serif;max-width:{:.0}px">"#,
        l.width
    );
    svg_open(
        &mut s,
        &l,
        0.0,
        &format!(r#" id="{p}svg" role="img" aria-label="replay of {}""#, esc(&rec.row)),
    );
    arena(&mut s, rec, &l, &p);
    path(&mut s, rec, &l);
    let _ = writeln!(
        s,
        r##"<polyline id="{p}trail" points="" fill="none" stroke="#1f6fb2" stroke-width="1.8" stroke-linejoin="round"/>"##
    );
    let _ = writeln!(s, r#"<g id="{p}robot">"#);
    glyph(&mut s, rec, &l, &p, &Default::default(), "");
    s.push_str("</g>\n");
    strip(&mut s, rec, &l, &format!("{p}cursor"), "");
    s.push_str("</svg>\n");
    let n = rec.frames.len().max(1);
    let _ = writeln!(
        s,
        r#"<div style="display:flex;gap:8px;align-items:center;flex-wrap:wrap;margin:4px 0"><button type="button" id="{p}play">Play</button><input type="range" id="{p}slider" min="0" max="{}" value="0" step="1" style="flex:1;min-width:160px" aria-label="time"><select id="{p}speed" aria-label="speed"><option value="1">×1</option><option value="4">×4</option><option value="16">×16</option></select><span id="{p}time"></span></div>"#,
        n - 1
    );
    let _ = writeln!(s, r#"<div id="{p}info" style="color:#333"></div>"#);
    let _ = writeln!(
        s,
        r#"<div style="color:#555;font-size:12px;margin-top:2px">{}</div>"#,
        legend(rec, &l)
    );
    let _ = writeln!(
        s,
        "<script>({})(\"{p}\",{});</script>\n</div>",
        include_str!("replay.js").trim_end(),
        frames_json(rec, &l)
    );
    s
}

/// The replay as a standalone HTML page (what `goalrl replay --out x.html` writes).
pub fn replay_page(rec: &Recording) -> String {
    let title = format!("{} {} — {}", rec.experiment, rec.row, rec.trial_label());
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width\">\n<title>{}</title>\n</head>\n<body style=\"margin:16px;background:#fff\">\n<h1 style=\"font:600 17px DejaVu Sans, Arial, sans-serif\">{}</h1>\n{}</body>\n</html>\n",
        esc(&title),
        esc(&title),
        replay_html(rec, "replay")
    )
}

/// Characters of a legend line in the animated SVG (11 px text across the panel).
const LEGEND_CHARS: usize = 92;

/// `t` in lines of at most `width` characters, broken at spaces.
fn wrap(t: &str, width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in t.split(' ') {
        match lines.last_mut() {
            Some(l) if l.chars().count() + 1 + word.chars().count() <= width => {
                l.push(' ');
                l.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

/// Discrete SMIL keyframes of `values` (one per frame, shown for `1/n` of the loop each):
/// only where the value changes. Returns `(values, keyTimes)`.
fn changes<T: PartialEq + std::fmt::Display>(values: impl Iterator<Item = T>, n: usize) -> (String, String) {
    let (mut vs, mut ks) = (String::new(), String::new());
    let mut last: Option<T> = None;
    for (i, v) in values.enumerate() {
        if last.as_ref() == Some(&v) {
            continue;
        }
        let sep = if last.is_none() { "" } else { ";" };
        let _ = write!(vs, "{sep}{v}");
        let _ = write!(ks, "{sep}{:.6}", i as f64 / n as f64);
        last = Some(v);
    }
    (vs, ks)
}

/// A discrete SMIL `<animate>` of `attr` over the loop of `dur` seconds.
fn animate(attr: &str, (values, times): (String, String), dur: f64) -> String {
    format!(
        r#"<animate attributeName="{attr}" values="{values}" keyTimes="{times}" calcMode="discrete" dur="{dur:.3}s" repeatCount="indefinite"/>"#
    )
}

/// The replay as an animated SVG (SMIL), for slides: it loops by itself in a browser, [`FPS`]
/// frames a second, with the pose moving smoothly between frames; colours and rays as in
/// [`replay_html`], a legend under the drawing. No script.
pub fn replay_svg(rec: &Recording) -> String {
    let l = Layout::of(rec);
    let n = rec.frames.len().max(1);
    let dur = n as f64 / FPS;
    let mut s = String::new();
    let lines = wrap(&legend(rec, &l), LEGEND_CHARS).len();
    svg_open(&mut s, &l, 13.0 * lines as f64 + 6.0, "");
    arena(&mut s, rec, &l, "");
    path(&mut s, rec, &l);
    let range = reward_range(rec);
    let fill = animate(
        "fill",
        changes(rec.frames.iter().map(|f| PALETTE[level(f64::from(f.reward), range)]), n),
        dur,
    );
    let m = ray_mounts(rec, &l);
    let max = rec.robot.ir_max_range;
    let rays: [String; 8] = std::array::from_fn(|i| {
        let lv = || rec.frames.iter().map(|f| ray_level(f.ir_distance[i], max));
        let bit = |f: &goalrl_repro::replay::Frame| f.ir >> i & 1 == 1;
        let colour = rec.frames.iter().zip(lv()).map(|(f, v)| match (bit(f), v < 9) {
            (true, _) => "#d62728",
            (false, true) => "#ff7f0e",
            (false, false) => "#999",
        });
        let len = m[i][3];
        let x2 = lv().map(|v| format!("{:.1}", len * f64::from(v) / 9.0));
        animate("x2", changes(x2, n), dur) + &animate("stroke", changes(colour, n), dur)
    });
    pose(&mut s, rec, &l, dur);
    glyph(&mut s, rec, &l, "", &rays, &fill);
    s.push_str("</g></g>\n");
    let cursor = format!(
        r#"<animateTransform attributeName="transform" type="translate" from="0 0" to="{PANEL} 0" dur="{dur:.3}s" repeatCount="indefinite"/>"#
    );
    strip(&mut s, rec, &l, "cursor", &cursor);
    let _ = write!(s, r##"<text font-size="11" fill="#444">"##);
    for (i, line) in wrap(&legend(rec, &l), LEGEND_CHARS).iter().enumerate() {
        let _ = write!(
            s,
            r#"<tspan x="{PAD}" y="{:.1}">{line}</tspan>"#,
            l.height + 4.0 + 13.0 * i as f64
        );
    }
    s.push_str("</text>\n");
    s.push_str("</svg>\n");
    s
}

/// Opens the robot's two pose groups (translate, then rotate), each animated linearly over the
/// frames; the angle unwrapped so that the robot never spins the long way round.
fn pose(s: &mut String, rec: &Recording, l: &Layout, dur: f64) {
    let (mut xy, mut rot) = (String::new(), String::new());
    let mut angle: Option<f64> = None;
    for (i, f) in rec.frames.iter().enumerate() {
        let (x, y) = l.p(f64::from(f.x), f64::from(f.y));
        let deg = -f64::from(f.theta).to_degrees();
        let a = match angle {
            Some(prev) => prev + (deg - prev + 180.0).rem_euclid(360.0) - 180.0,
            None => deg,
        };
        angle = Some(a);
        let sep = if i == 0 { "" } else { ";" };
        let _ = write!(xy, "{sep}{x:.1},{y:.1}");
        let _ = write!(rot, "{sep}{a:.1}");
    }
    let _ = writeln!(
        s,
        r#"<g><animateTransform attributeName="transform" type="translate" values="{xy}" dur="{dur:.3}s" repeatCount="indefinite"/><g><animateTransform attributeName="transform" type="rotate" values="{rot}" dur="{dur:.3}s" repeatCount="indefinite"/>"#
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use goalrl_repro::experiment::{BudgetOverrides, Experiment};
    use goalrl_repro::replay::{record, Keep, ReplayOptions};

    /// A short trial of the 5 m arena (the robot stays near its start: a zoomed view) and one
    /// of the 25 cm arena (the whole arena), every step kept.
    fn recordings() -> [Recording; 2] {
        let budget = BudgetOverrides {
            trials: Some(1),
            steps: Some(400),
            long_steps: None,
        };
        let opts = ReplayOptions {
            keep: Keep {
                max_frames: 300,
                ..Keep::default()
            },
            ..ReplayOptions::default()
        };
        let open = Experiment::load("table1-maintenance").unwrap();
        let small = Experiment::load("small-arena").unwrap();
        [
            record(&open, "G1", &budget, &opts).unwrap(),
            record(&small, "G5", &budget, &opts).unwrap(),
        ]
    }

    /// Every `id="…"` of `text`.
    fn ids(text: &str) -> Vec<&str> {
        text.split(" id=\"")
            .skip(1)
            .map(|s| &s[..s.find('"').unwrap()])
            .collect()
    }

    /// The numbers of the script's column `name`.
    fn column<'a>(html: &'a str, name: &str) -> Vec<&'a str> {
        let from = html.find(&format!("\"{name}\":[")).unwrap() + name.len() + 4;
        html[from..from + html[from..].find(']').unwrap()].split(',').collect()
    }

    #[test]
    fn fragments_have_their_own_ids_and_embed_every_frame() {
        let [open, small] = recordings();
        let (a, b) = (replay_html(&open, "fig2a"), replay_html(&small, "small-G5"));
        for (html, id, rec) in [(&a, "fig2a", &open), (&b, "small-G5", &small)] {
            let ids = ids(html);
            assert!(ids.len() >= 20 && ids.iter().all(|i| *i == id || i.starts_with(&format!("{id}-"))));
            let mut unique = ids.clone();
            unique.sort();
            unique.dedup();
            assert_eq!(unique.len(), ids.len(), "{ids:?}");
            assert!(html.starts_with(&format!("<div class=\"goalrl-replay\" id=\"{id}\"")));
            assert!(
                html.contains(&format!("(\"{id}-\",{{")),
                "the script is called with the prefix"
            );
            for col in ["x", "y", "t", "c", "b", "a", "r"] {
                assert_eq!(column(html, col).len(), rec.frames.len(), "{col}");
            }
            assert_eq!(rec.frames.len(), 200, "400 steps, every 2nd");
            assert!(html.contains(r#"max="199""#), "the slider spans the frames");
        }
        assert!(ids(&a).iter().all(|i| !ids(&b).contains(i)), "two replays on one page");
        assert_eq!(plain_id("fig 2a"), "fig_2a");
        assert_eq!(plain_id("2a"), "r2a");
        assert_eq!(ids(&replay_html(&open, "2a</div>"))[0], "r2a__div_");
    }

    #[test]
    fn a_fragment_is_self_contained_and_the_same_bytes_every_time() {
        let [open, small] = recordings();
        for rec in [&open, &small] {
            let html = replay_html(rec, "r");
            assert_eq!(html, replay_html(rec, "r"));
            assert_eq!(html.matches("http").count(), 1, "only the SVG namespace");
            for external in ["src=", "href=", "@import", "url(http", "fetch(", "XMLHttpRequest"] {
                assert!(!html.contains(external), "{external}");
            }
            let script = &html[html.find("<script>").unwrap() + 8..html.find("</script>").unwrap()];
            for tag in ["</", "<!--", "<script"] {
                assert!(
                    !script.contains(tag),
                    "nothing in the script that HTML would read as a tag: {tag}"
                );
            }
            assert!(html.contains("<button") && html.contains(r#"type="range""#));
        }
        assert_eq!(json_string("</script>\"&\n"), r#""\u003c/script\u003e\"\u0026\u000a""#);
        let page = replay_page(&open);
        assert!(page.starts_with("<!DOCTYPE html>") && page.contains("<title>table1-maintenance G1 — trial 1</title>"));
    }

    #[test]
    fn the_svg_animates_pose_colour_and_sensors_and_renders() {
        let [open, small] = recordings();
        for rec in [&open, &small] {
            let svg = replay_svg(rec);
            assert_eq!(svg, replay_svg(rec));
            assert!(svg.contains(r#"type="translate" values=""#) && svg.contains(r#"type="rotate" values=""#));
            assert_eq!(svg.matches(r#"attributeName="x2""#).count(), 8, "one length per IR ray");
            assert_eq!(svg.matches(r#"attributeName="fill""#).count(), 1);
            assert!(
                svg.contains(r#"dur="6.667s" repeatCount="indefinite""#),
                "200 frames at 30 a second"
            );
            for times in svg.split("keyTimes=\"").skip(1).map(|s| &s[..s.find('"').unwrap()]) {
                let t: Vec<f64> = times.split(';').map(|t| t.parse().unwrap()).collect();
                assert!(
                    t[0] == 0.0 && t.windows(2).all(|w| w[0] < w[1]) && t[t.len() - 1] < 1.0,
                    "{times}"
                );
            }
            assert!(!svg.contains("<script"));
            crate::png(&svg).expect("a valid SVG");
        }
    }

    #[test]
    fn a_small_path_in_a_large_arena_is_zoomed_and_said_so() {
        let [open, small] = recordings();
        let (lo, hi) = (Layout::of(&open), Layout::of(&small));
        assert!(lo.zoomed(&open) && !hi.zoomed(&small));
        assert!(legend(&open, &lo).contains("Zoomed to where the robot went"));
        assert!(!legend(&small, &hi).contains("Zoomed"));
        assert!(legend(&open, &lo).starts_with("Trial 1 of the learner"));
        // Every frame is inside the view.
        for f in &open.frames {
            let (x, y) = (f64::from(f.x), f64::from(f.y));
            assert!((lo.lo.0..=lo.hi.0).contains(&x) && (lo.lo.1..=lo.hi.1).contains(&y));
        }
        assert!(lo.glyph >= 1.0 && open.robot.body_radius * lo.scale * lo.glyph >= MIN_ROBOT_PX - 1e-9);
    }
}
