//! Learning curves as small multiples ([`curves_svg`]): one panel per row, never more than
//! three marks in a panel (the learner's mean, its spread, the random baseline), in the units
//! of the paper's metrics — the share of steps on which the goal was rewarded.
//!
//! Panel titles are the row's name and label, wrapped onto two lines at the panel's measured
//! width (cut at a word with `…` only when two lines do not hold it); the whole title stays in
//! the SVG as the panel's tooltip, and the report's tables carry every label in full. The band
//! of ± 1 sd over the trials is clipped to the axis, [0, 1] at most, and the legend says so (a
//! share below 0 or above 1 cannot happen; the band's edges are drawn at the limit instead).

use crate::legend::{Legend, Swatch};
use crate::text::{esc, tooltip, wrap, Font};
use crate::{header, thousands, tick_label, ticks};
use std::fmt::Write;

pub use goalrl_repro::figures::CurvePanel;

/// The most panels of one learning-curve chart (the paper's largest table has 22 rows): 3,000
/// rows drew a PNG of 1.9 GB in 155 s.
pub const MAX_CURVE_PANELS: usize = 64;

/// The lines a panel's title may take.
const TITLE_LINES: usize = 2;
/// The font of a panel's title.
const TITLE_FONT: Font = Font::bold(12.0);
/// The learner's colour.
const LEARNER: &str = "#1f5fa8";
/// What the band's legend entry says.
pub const BAND_LEGEND: &str = "± 1 sd over the trials (band clipped to [0, 1])";

/// Learning curves as small multiples: one panel per row (a grid of up to 4 columns), each with
/// the learner's mean (line), ± one sd over the trials (band, clipped to [0, 1]) and the random
/// baseline (dashed), on round ticks, under a legend of the three. The y-axis is the share of
/// steps rewarded (σ) in each window of `window` steps; each panel has its own y scale so that
/// rare goals stay readable. At most [`MAX_CURVE_PANELS`] panels are drawn, the title saying
/// so. Titles wrap at the panel's width (see the module).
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
    let mut legend = Legend::default();
    legend
        .add(
            Swatch::Line(LEARNER, 2.0, "", 1.0),
            format!("learner, mean of {trials} trials"),
        )
        .add(Swatch::Fill(LEARNER, 0.2, "none"), BAND_LEGEND)
        .add(Swatch::Line("#555", 1.5, "5 3", 1.0), "random policy (baseline)");
    let mut g = CurveGrid::new(panels.len());
    let legend_h = legend.height(g.width - 40.0);
    g.set_top(32.0 + legend_h + 16.0 + 14.0 * TITLE_LINES as f64);
    let mut s = String::new();
    header(&mut s, g.width, g.height);
    crate::spatial::title_line(&mut s, title, &cut, g.width - 40.0);
    legend.draw(&mut s, 20.0, 32.0, g.width - 40.0);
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
    /// The layout of `panels` panels: up to 4 columns, larger panels when there are fewer; the
    /// panels' top at 0 until [`CurveGrid::set_top`].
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
        // gap_y: the tick labels of the panel above, then two lines of title.
        let (left, gap_x, gap_y) = (64.0, 56.0, 26.0 + 14.0 * TITLE_LINES as f64 + 6.0);
        let width = left + cols as f64 * (pw + gap_x) + 10.0;
        CurveGrid {
            cols,
            rows,
            pw,
            ph,
            left,
            gap_x,
            gap_y,
            top: 0.0,
            width,
            height: rows as f64 * (ph + gap_y) + 4.0,
        }
    }

    /// Moves the panels' top to `top` pixels (below the title and legend).
    fn set_top(&mut self, top: f64) {
        self.height += top - self.top;
        self.top = top;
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

/// One panel of [`curves_svg`] at `(ox, oy)`: its title (wrapped, the whole of it a tooltip) and
/// frame, the ticks (the shared step axis on x, its own scale on y), the band, the baseline and
/// the mean.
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
    let name = panel_name(p);
    let _ = write!(s, "<g>{}", tooltip(&name));
    panel_title(s, &name, (ox, oy), pw);
    let _ = writeln!(
        s,
        r##"<rect x="{ox:.1}" y="{oy:.1}" width="{pw}" height="{ph}" fill="#fff" stroke="#bbb"/>"##
    );
    curve_ticks(s, &plot, &yt);
    curve_lines(s, &plot, p);
    // The frame again over the grid lines, so that its top edge shows.
    let _ = writeln!(
        s,
        r##"<rect x="{ox:.1}" y="{oy:.1}" width="{pw}" height="{ph}" fill="none" stroke="#bbb"/>"##
    );
    if ymax <= 0.0 {
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" font-size="11" text-anchor="middle" fill="#777">never rewarded, learner or random</text>"##,
            ox + pw / 2.0,
            oy + ph / 2.0
        );
    }
    s.push_str("</g>\n");
}

/// A panel's whole title: the row's name and label.
fn panel_name(p: &CurvePanel) -> String {
    if p.label.is_empty() || p.label == p.name {
        p.name.clone()
    } else {
        format!("{}: {}", p.name, p.label)
    }
}

/// A panel's title above its frame at `(ox, oy)`: [`wrap`]ped to `pw`, the last line just above
/// the frame.
fn panel_title(s: &mut String, name: &str, (ox, oy): (f64, f64), pw: f64) {
    let lines = wrap(name, pw, TITLE_FONT, TITLE_LINES);
    let first = oy - 6.0 - 14.0 * (lines.len() - 1) as f64;
    let _ = write!(
        s,
        r##"<text x="{ox:.1}" y="{first:.1}" font-size="12" font-weight="bold" fill="#222">"##
    );
    for (i, l) in lines.iter().enumerate() {
        let _ = write!(
            s,
            r#"<tspan x="{ox:.1}" y="{:.1}">{}</tspan>"#,
            first + 14.0 * i as f64,
            esc(l)
        );
    }
    s.push_str("</text>");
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

/// A panel's curves: the ± sd band (when every window has an sd; clipped to the axis, so to
/// [0, 1] at most), the random baseline (dashed) and the learner's mean.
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
            r##"<path d="{band}Z" fill="{LEARNER}" fill-opacity="0.2" stroke="none"/>"##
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
        r##"<path d="{}" fill="none" stroke="{LEARNER}" stroke-width="2"/>"##,
        plot.line(&p.mean)
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panel(name: &str, label: &str) -> CurvePanel {
        CurvePanel {
            name: name.into(),
            label: label.into(),
            mean: vec![0.02, 0.5, 0.97],
            sd: vec![0.1, 0.1, 0.1],
            baseline: vec![0.2; 3],
        }
    }

    /// Every `<tspan …>line</tspan>` of a panel title in `svg`.
    fn title_lines(svg: &str) -> Vec<String> {
        svg.split("<tspan ")
            .skip(1)
            .map(|t| t[t.find('>').unwrap() + 1..t.find("</tspan>").unwrap()].to_string())
            .collect()
    }

    #[test]
    fn panel_titles_fit_their_panel_and_keep_the_whole_text_as_a_tooltip() {
        let long = "Turn left to avoid obstacle on the right";
        for n in [1, 3, 22] {
            let panels: Vec<CurvePanel> = (0..n).map(|i| panel(&format!("aG{}", i + 1), long)).collect();
            let svg = curves_svg("table4", 1000, 25_000, 10, &panels);
            let pw = CurveGrid::new(n).pw;
            let lines = title_lines(&svg);
            assert!(lines.len() >= n);
            for l in &lines {
                assert!(TITLE_FONT.width(l) <= pw, "{l:?} is wider than {pw}");
            }
            // Two lines hold these titles: nothing is cut, and the tooltip has it whole.
            assert!(lines.iter().all(|l| !l.ends_with('…')), "{lines:?}");
            assert!(svg.contains(&format!("<title>aG{n}: {long}</title>")));
        }
    }

    #[test]
    fn the_legend_says_the_band_is_clipped() {
        let svg = curves_svg("t", 1000, 3000, 2, &[panel("G1", "x")]);
        assert!(svg.contains(BAND_LEGEND) && BAND_LEGEND.contains("clipped to [0, 1]"));
        assert!(svg.contains(">random policy (baseline)</text>") && svg.contains(">learner, mean of 2 trials</text>"));
        // mean ± sd runs from -0.08 to 1.07: the band's edges stop at the frame, 0 and 1.
        let at = svg.find(r##"Z" fill="#1f5fa8" fill-opacity="0.2""##).unwrap();
        let d = &svg[svg[..at].rfind("d=\"").unwrap() + 3..at];
        let ys: Vec<f64> = d
            .split([' ', 'Z'])
            .filter_map(|p| p.trim_start_matches(['M', 'L']).split_once(','))
            .map(|(_, y)| y.parse().unwrap())
            .collect();
        let frame = svg.find(r##"fill="#fff" stroke="#bbb""##).unwrap();
        let (oy, ph) = (attr_before(&svg, frame, "y"), CurveGrid::new(1).ph);
        assert_eq!(ys.iter().cloned().fold(f64::INFINITY, f64::min), oy, "clipped at 1");
        assert_eq!(ys.iter().cloned().fold(0.0, f64::max), oy + ph, "clipped at 0");
    }

    /// The value of attribute `name` of the element that ends at `at`.
    fn attr_before(svg: &str, at: usize, name: &str) -> f64 {
        let start = svg[..at].rfind('<').unwrap();
        let el = &svg[start..at];
        let k = el.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        el[k..k + el[k..].find('"').unwrap()].parse().unwrap()
    }

    #[test]
    fn many_panels_are_cut_and_say_so() {
        let long = "é".repeat(65_536);
        let panels: Vec<CurvePanel> = (0..3000).map(|i| panel(&format!("G{i}"), "")).collect();
        let svg = curves_svg(&long, 10, 40, 2, &panels);
        assert!(
            svg.contains(&format!(">G{}<", MAX_CURVE_PANELS - 1)) && !svg.contains(&format!(">G{}<", MAX_CURVE_PANELS))
        );
        assert!(svg.contains("first 64 of 3000 rows"), "the cut is said");
        assert!(svg.len() < 400_000, "{} bytes", svg.len());
    }
}
