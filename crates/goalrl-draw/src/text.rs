//! Text in figures: escaping, a bound on length, and measuring, wrapping and fitting to a width.
//!
//! Widths are measured with the embedded DejaVu Sans's own advance widths (`ttf-parser`, in the
//! tree already under resvg's font database), so that a title is wrapped or shortened where it
//! really ends in the PNG, not by a guessed width per character (seven pixels per character of
//! a bold 12 px title cut "aG3: Turn left to avoid obstacle o…" mid-word, with room to spare).
//! Kerning is left out: it only narrows DejaVu text, so a measured width errs on the wide side
//! (a test holds it within a few per cent of resvg's own layout).
//!
//! What is wrapped or shortened keeps its whole text in the SVG as a `<title>` (a tooltip in a
//! browser); the report's tables carry every row's full label.

use std::sync::OnceLock;
use ttf_parser::{Face, GlyphId};

/// The most characters of one text run drawn into a figure: a figure line holds about 120, so
/// longer titles and labels are cut (ending in `…`). Rasterising text costs time by its length
/// (a title of 65,536 characters took 45 s); files keep their words whole elsewhere (the report).
pub const MAX_LABEL_CHARS: usize = 200;

/// [`esc`] of `t` cut to [`MAX_LABEL_CHARS`]: for text drawn into a figure.
pub fn label(t: &str) -> String {
    esc(&bounded(t))
}

/// `t` cut to [`MAX_LABEL_CHARS`] characters (the last one `…`), unescaped.
fn bounded(t: &str) -> String {
    match t.char_indices().nth(MAX_LABEL_CHARS - 1) {
        Some((cut, _)) if t[cut..].chars().nth(1).is_some() => format!("{}…", &t[..cut]),
        _ => t.to_string(),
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

/// The two faces every drawing's text is set in, parsed once.
fn faces() -> &'static [Face<'static>; 2] {
    static FACES: OnceLock<[Face<'static>; 2]> = OnceLock::new();
    FACES.get_or_init(|| {
        [dejavu::sans::regular(), dejavu::sans::bold()]
            .map(|data| Face::parse(data, 0).expect("the embedded DejaVu Sans parses"))
    })
}

/// The width of `t` set in DejaVu Sans at `size` pixels (`bold` or regular), pixels. A
/// character the font lacks counts as its missing-glyph box.
pub fn text_width(t: &str, size: f64, bold: bool) -> f64 {
    let face = &faces()[usize::from(bold)];
    let units: u32 = t
        .chars()
        .map(|c| {
            let g = face.glyph_index(c).unwrap_or(GlyphId(0));
            u32::from(face.glyph_hor_advance(g).unwrap_or(0))
        })
        .sum();
    f64::from(units) * size / f64::from(face.units_per_em())
}

/// A font for [`wrap`] and [`fit`]: its size, pixels, and weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Font {
    /// Size, pixels.
    pub size: f64,
    /// Bold (else regular).
    pub bold: bool,
}

impl Font {
    /// Regular, `size` pixels.
    pub const fn regular(size: f64) -> Self {
        Font { size, bold: false }
    }

    /// Bold, `size` pixels.
    pub const fn bold(size: f64) -> Self {
        Font { size, bold: true }
    }

    /// [`text_width`] in this font.
    pub fn width(&self, t: &str) -> f64 {
        text_width(t, self.size, self.bold)
    }
}

/// `t` on one line of at most `width` pixels: whole when it fits, else shortened with `…` —
/// at the last space when that keeps at least half of the line, so that a word is not cut in
/// two, else mid-word. Unescaped; the text is first bounded to [`MAX_LABEL_CHARS`].
pub fn fit(t: &str, width: f64, font: Font) -> String {
    let t = bounded(t);
    if font.width(&t) <= width {
        return t;
    }
    // The longest prefix that fits with the ellipsis (widths add up: no kerning).
    let room = width - font.width("…");
    let mut used = 0.0;
    let mut end = 0;
    for (i, c) in t.char_indices() {
        let w = font.width(c.encode_utf8(&mut [0; 4]));
        if used + w > room {
            break;
        }
        used += w;
        end = i + c.len_utf8();
    }
    let head = &t[..end];
    let head = match head.rfind(' ') {
        Some(sp) if font.width(&head[..sp]) >= room / 2.0 => &head[..sp],
        _ => head,
    };
    format!("{}…", head.trim_end())
}

/// `t` wrapped at spaces onto at most `lines` lines of at most `width` pixels each; the last
/// line [`fit`] (shortened with `…`) when the text does not end on it. A word wider than a line
/// is cut there too. Unescaped; never empty (one empty line for empty text).
pub fn wrap(t: &str, width: f64, font: Font, lines: usize) -> Vec<String> {
    let t = bounded(t);
    let mut out: Vec<String> = Vec::new();
    let mut rest = t.trim();
    while out.len() + 1 < lines.max(1) && font.width(rest) > width {
        // The longest run of whole words that fits; at least one (cut) word.
        let mut end = 0;
        for (i, _) in rest.match_indices(' ') {
            if font.width(&rest[..i]) > width {
                break;
            }
            end = i;
        }
        if end == 0 {
            break;
        }
        out.push(rest[..end].to_string());
        rest = rest[end..].trim_start();
    }
    out.push(fit(rest, width, font));
    out
}

/// An SVG `<title>` holding `t` whole (escaped, bounded): the tooltip of the element it opens.
pub fn tooltip(t: &str) -> String {
    format!("<title>{}</title>", label(t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measured_widths_match_what_resvg_lays_out() {
        // resvg's own layout of each text (kerning included) against the advance widths.
        for (t, font) in [
            ("aG10: Turn left to detect obstacle on the right", Font::bold(12.0)),
            ("share of steps rewarded", Font::regular(12.0)),
            ("WWW iii 0.25 m", Font::regular(10.0)),
        ] {
            let svg = format!(
                r#"<svg xmlns="http://www.w3.org/2000/svg" width="900" height="40" font-family="DejaVu Sans"><text x="0" y="30" font-size="{}" font-weight="{}">{}</text></svg>"#,
                font.size,
                if font.bold { "bold" } else { "normal" },
                esc(t)
            );
            let opt = resvg::usvg::Options {
                fontdb: crate::fonts(),
                ..Default::default()
            };
            let tree = resvg::usvg::Tree::from_str(&svg, &opt).unwrap();
            let drawn = tree.root().bounding_box().right();
            let w = font.width(t) as f32;
            assert!(
                w >= drawn - 1.0 && w <= drawn * 1.04,
                "{t}: measured {w}, drawn {drawn}"
            );
        }
    }

    #[test]
    fn wrapping_keeps_words_whole_and_fits_the_width() {
        let f = Font::bold(12.0);
        let t = "aG3: Turn left to avoid obstacle on the right";
        let full = f.width(t);
        let lines = wrap(t, full * 0.7, f, 2);
        assert_eq!(lines.len(), 2);
        assert_eq!(lines.join(" "), t, "nothing lost when two lines hold it");
        assert!(lines.iter().all(|l| f.width(l) <= full * 0.7));
        // One line: shortened at a space, the ellipsis inside the width.
        let one = wrap(t, full * 0.7, f, 1);
        assert_eq!(one.len(), 1);
        assert!(one[0].ends_with('…') && f.width(&one[0]) <= full * 0.7, "{one:?}");
        assert!(t.starts_with(one[0].trim_end_matches('…')));
        assert!(
            t[one[0].len() - '…'.len_utf8()..].starts_with(' '),
            "cut at a space: {one:?}"
        );
        // Text that fits is untouched; a single long word is cut.
        assert_eq!(wrap("G1", 100.0, f, 2), ["G1"]);
        let w = wrap(&"x".repeat(500), 100.0, f, 2);
        assert!(w.len() == 1 && f.width(&w[0]) <= 100.0 && w[0].ends_with('…'));
        assert_eq!(wrap("", 100.0, f, 3), [""]);
    }

    #[test]
    fn labels_are_bounded_and_escaped() {
        let long = "é".repeat(65_536);
        let l = label(&long);
        assert_eq!(l.chars().count(), MAX_LABEL_CHARS);
        assert!(l.ends_with('…'));
        assert_eq!(label("G1 <x>"), "G1 &lt;x&gt;");
        assert_eq!(label(&"a".repeat(MAX_LABEL_CHARS)), "a".repeat(MAX_LABEL_CHARS));
        assert_eq!(tooltip("a & b"), "<title>a &amp; b</title>");
    }
}
