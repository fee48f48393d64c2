//! Legends: one entry per fill, line and marker style a figure draws, each a small swatch
//! drawn as the figure draws it, and a short text.
//!
//! Entries flow left to right and wrap onto further rows at the figure's width (measured text,
//! [`crate::text`]), so a legend never runs off its figure. A drawing first asks for the
//! legend's [`Legend::height`] at its width (the SVG's size is written first) and then draws it.

use crate::text::{esc, fit, Font};
use std::fmt::Write;

/// How one legend entry's swatch looks.
#[derive(Debug, Clone)]
pub(crate) enum Swatch {
    /// A line segment: colour, width, dash pattern (`""` for solid), opacity.
    Line(&'static str, f64, &'static str, f64),
    /// A filled box: fill, fill opacity, stroke (`"none"`).
    Fill(&'static str, f64, &'static str),
    /// A circle: fill, fill opacity, stroke, radius.
    Circle(&'static str, f64, &'static str, f64),
    /// A horizontal colour ramp, left to right.
    Ramp(fn(f64) -> (u8, u8, u8)),
}

impl Swatch {
    /// The swatch's width, pixels.
    fn width(&self) -> f64 {
        match self {
            Swatch::Ramp(_) => 56.0,
            _ => 24.0,
        }
    }

    /// The swatch with its left edge at `x`, centred on `y`.
    fn draw(&self, s: &mut String, x: f64, y: f64) {
        let _ = match *self {
            Swatch::Line(c, w, dash, op) => write!(
                s,
                r##"<line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{c}" stroke-width="{w}" stroke-opacity="{op}"{}/>"##,
                x + 24.0,
                if dash.is_empty() {
                    String::new()
                } else {
                    format!(r#" stroke-dasharray="{dash}""#)
                }
            ),
            Swatch::Fill(c, op, stroke) => write!(
                s,
                r##"<rect x="{x:.1}" y="{:.1}" width="24" height="12" fill="{c}" fill-opacity="{op}" stroke="{stroke}"/>"##,
                y - 6.0
            ),
            Swatch::Circle(fill, op, stroke, r) => write!(
                s,
                r##"<circle cx="{:.1}" cy="{y:.1}" r="{r}" fill="{fill}" fill-opacity="{op}" stroke="{stroke}" stroke-width="1.5"/>"##,
                x + 12.0
            ),
            Swatch::Ramp(f) => {
                for i in 0..14 {
                    let (r, g, b) = f((f64::from(i) + 0.5) / 14.0);
                    let _ = write!(
                        s,
                        r##"<rect x="{:.1}" y="{:.1}" width="4.3" height="10" fill="rgb({r},{g},{b})"/>"##,
                        x + 4.0 * f64::from(i),
                        y - 5.0
                    );
                }
                Ok(())
            }
        };
    }
}

/// A legend: its entries, in order.
#[derive(Debug, Clone, Default)]
pub(crate) struct Legend {
    entries: Vec<(Swatch, String)>,
}

/// The legend's text.
const FONT: Font = Font::regular(12.0);
/// Height of one row, pixels.
const ROW: f64 = 20.0;
/// Gap between the swatch and its text, pixels.
const GAP: f64 = 6.0;
/// Gap after an entry, pixels.
const AFTER: f64 = 18.0;

impl Legend {
    /// An entry: `swatch`, then `text`.
    pub(crate) fn add(&mut self, swatch: Swatch, text: impl Into<String>) -> &mut Self {
        self.entries.push((swatch, text.into()));
        self
    }

    /// Each entry's row and left edge within `width` pixels, and its text (fit to the row).
    fn layout(&self, width: f64) -> Vec<(usize, f64, String)> {
        let (mut row, mut x) = (0, 0.0);
        let mut out = Vec::with_capacity(self.entries.len());
        for (sw, text) in &self.entries {
            let room = (width - sw.width() - GAP).max(10.0);
            let text = fit(text, room, FONT);
            let w = sw.width() + GAP + FONT.width(&text);
            if x > 0.0 && x + w > width {
                row += 1;
                x = 0.0;
            }
            out.push((row, x, text));
            x += w + AFTER;
        }
        out
    }

    /// The pixels its rows take at `width` (0 when empty).
    pub(crate) fn height(&self, width: f64) -> f64 {
        self.layout(width).last().map_or(0.0, |l| (l.0 + 1) as f64 * ROW)
    }

    /// Draws it from `(x, top)`, within `width` pixels.
    pub(crate) fn draw(&self, s: &mut String, x: f64, top: f64, width: f64) {
        s.push_str(r##"<g font-size="12" fill="#222">"##);
        for ((sw, _), (row, dx, text)) in self.entries.iter().zip(self.layout(width)) {
            let y = top + ROW * row as f64 + ROW / 2.0;
            sw.draw(s, x + dx, y);
            let _ = write!(
                s,
                r#"<text x="{:.1}" y="{:.1}">{}</text>"#,
                x + dx + sw.width() + GAP,
                y + 4.0,
                esc(&text)
            );
        }
        s.push_str("</g>\n");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_legend_wraps_within_its_width_and_draws_every_entry() {
        let mut l = Legend::default();
        for i in 0..12 {
            l.add(Swatch::Line("#000", 2.0, "", 1.0), format!("entry number {i}"));
        }
        let narrow = l.height(300.0);
        assert!(narrow > l.height(2_000.0), "more rows when narrower");
        assert_eq!(l.height(2_000.0), ROW);
        for (row, x, text) in l.layout(300.0) {
            assert!(x + 24.0 + GAP + FONT.width(&text) <= 300.0 + 1e-9, "row {row}");
        }
        let mut s = String::new();
        l.draw(&mut s, 0.0, 0.0, 300.0);
        assert_eq!(s.matches("<text").count(), 12);
        assert!(s.contains("entry number 11"));
        assert_eq!(Legend::default().height(100.0), 0.0);
    }
}
