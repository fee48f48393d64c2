//! SVG drawings of arenas, the robot, its sensors, trajectories, opportunity maps, learning
//! curves and sweeps. Plain SVG text: no fonts or system libraries needed, opens in any
//! browser; [`png()`] rasterises the same text (at [`PRINT_SCALE`], for print), [`rgb`] the frames
//! of the Python environments.
//!
//! What a reviewer should read off each figure without the text around it decides the design:
//! every mark, fill and line style has a legend entry (module `legend`: drawn with the same
//! swatches the figure uses); spatial figures (`spatial`, `scene`) carry axes in metres, a
//! scale bar and the robot's outline to scale, and draw long paths with time as colour; maps
//! carry a colour bar with units and say so when a map is empty; learning curves (`curves`) are
//! small multiples (one row per panel, so never more than three marks in a panel) in the units of
//! the paper's metrics — the share of steps on which the goal was rewarded — with the spread
//! over trials as a band (clipped to [0, 1], as the legend says) and the random-policy baseline
//! dashed. Text is measured in the embedded font (`text`): titles wrap or are shortened at a
//! word to fit their panel, their whole text kept as the SVG's tooltip. Captions are the
//! report's, written once below each figure; inside a drawing there is only a short
//! identifying title.
//!
//! The same inputs give the same SVG text and PNG bytes on every machine (no system font, no
//! clock, no randomness).

#![warn(missing_docs)]

pub mod compare;
mod curves;
mod legend;
mod raster;
pub mod replay;
mod scene;
mod spatial;
mod sweep;
mod text;

pub use replay::{replay_html, replay_page, replay_svg};

pub use curves::{curves_svg, CurvePanel, BAND_LEGEND, MAX_CURVE_PANELS};
pub use raster::{fonts, png_scaled, rgb, Error, PRINT_SCALE};
pub use scene::{arena_svg, scene_rgb, scene_rgb_with, scene_svg, GoalTable, SceneOptions, MIN_ROBOT_PX};
pub use spatial::{heatmaps_svg, trajectory_svg, trajectory_svg_with, MapPanel, TrajectoryStyle, RECENT_WIDTHS};
pub use sweep::{sweep_svg, SweepChart, MAX_SWEEP_SERIES};
pub use text::{esc, fit, label, text_width, wrap, Font, MAX_LABEL_CHARS};

use std::fmt::Write;

fn header(s: &mut String, w: f64, h: f64) {
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="DejaVu Sans, Arial, sans-serif">"#
    );
    let _ = writeln!(s, r##"<rect x="0" y="0" width="100%" height="100%" fill="#fbfaf5"/>"##);
}

/// `12,345` (the prose's and the report's one way to write a count).
pub use goalrl_repro::prose::thousands;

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

/// Rasterises an SVG to PNG at [`PRINT_SCALE`] (twice the SVG's size in pixels, for print), its
/// text in the embedded DejaVu Sans ([`fonts`]): the same bytes on every machine.
/// [`png_scaled`] takes another scale.
pub fn png(svg: &str) -> Result<Vec<u8>, Error> {
    png_scaled(svg, PRINT_SCALE)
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
    fn a_sweep_chart_stays_bounded() {
        let values: Vec<String> = (0..100_000).map(|i| i.to_string()).collect();
        let chart = SweepChart {
            field: "seed".into(),
            values,
            metric: "M2".into(),
            axis: "M2, mean over the points".into(),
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
