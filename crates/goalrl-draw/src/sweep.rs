//! A sweep's chart ([`sweep_svg`]): one line per row over the swept values, the rows named in a
//! legend at the right (each name fit to the legend's width, whole as a tooltip).

use crate::text::{esc, fit, label, tooltip, Font};
use crate::{header, tick_label, ticks};
use std::fmt::Write;

/// The most rows one sweep chart draws (eight colours, each solid, dashed and dotted).
pub const MAX_SWEEP_SERIES: usize = 24;

/// The width of the legend at the right, pixels.
const LEGEND_W: f64 = 150.0;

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
    let width = left + pw + 24.0 + LEGEND_W;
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
    crate::spatial::title_line(&mut s, title, &cut, width - 40.0);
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
        r##"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle" fill="#444">{}</text><text transform="translate(18,{:.1}) rotate(-90)" font-size="12" text-anchor="middle" fill="#444">{}</text>"##,
        left + pw / 2.0,
        top + ph + 40.0,
        label(&chart.field),
        top + ph / 2.0,
        label(&chart.axis)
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
        r##"<line x1="{lx:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="2"{dash}/><circle cx="{:.1}" cy="{ly:.1}" r="3.5" fill="{colour}"/><text x="{:.1}" y="{:.1}" font-size="12" fill="#222">{}{}</text>"##,
        lx + 22.0,
        lx + 11.0,
        lx + 28.0,
        ly + 4.0,
        tooltip(row),
        esc(&fit(row, LEGEND_W - 32.0, Font::regular(12.0)))
    );
}
