//! Rasterising the SVG drawings: to PNG files for the reports, and to raw RGB pixels for the
//! Python package's `render()` (an arena and the robot, drawn by [`crate::arena_svg`], as an
//! `H × W × 3` array).
//!
//! Both go through one [`render_scaled`]: the SVG text is the single source of every picture, so
//! a rendered frame is the same drawing as `goalrl arena draw` writes.
//!
//! Scale. An SVG's size is in CSS pixels (a figure 680 to 1,300 wide). PNGs for reports and
//! print are rasterised at [`PRINT_SCALE`] = 2 device pixels per SVG pixel (1,360 to 2,600 px
//! wide: 300 dpi at 11 to 22 cm), the vector shapes and text redrawn at that size, not
//! upsampled; [`crate::png_scaled`] takes any other scale. Frames for `render()` stay at 1:
//! a video frame of 800 px is what Gymnasium's recorders expect, and rasterising four times the
//! pixels would slow every frame.

use resvg::{tiny_skia, usvg};
use std::sync::{Arc, OnceLock};

/// Why a drawing could not be rasterised.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The SVG text did not parse (a bug in the drawing code).
    #[error("the drawing is not valid SVG: {0}")]
    Svg(#[from] usvg::Error),
    /// The drawing has no area.
    #[error("empty figure")]
    Empty,
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Png(String),
    /// A scale that is not a finite number above 0, or one that makes the picture too large.
    #[error(
        "cannot rasterise at scale {0}: give a finite scale above 0 that keeps the picture under {MAX_PIXELS} pixels"
    )]
    Scale(f32),
}

/// Device pixels per SVG pixel of [`crate::png`]: twice the SVG's size (see the module).
pub const PRINT_SCALE: f32 = 2.0;

/// The most pixels one rasterised picture may have (a 2.6 × 1.2 kpx figure at scale 2 has 13 M).
const MAX_PIXELS: u64 = 100_000_000;

/// The fonts every drawing's text is set in: DejaVu Sans, regular and bold, embedded in the
/// binary (the `dejavu` crate, DejaVu Fonts 2.37) and parsed once per process.
///
/// Why embedded: the drawings ask for "DejaVu Sans, Arial, sans-serif", and the system's fonts
/// differ between machines, so PNGs did too. And the system font database (`fontdb`'s
/// `load_system_fonts`) refers to font *files*: every text run re-read its file from disk, 8 % of
/// a reproduction's CPU time in a profile and most of its system time (docs/PERFORMANCE.md). With
/// the fonts in memory, a PNG is the same bytes on every machine (tested) and no file is read.
/// Glyphs DejaVu Sans lacks (emoji, CJK) are not drawn in PNGs; the SVGs keep the text.
pub fn fonts() -> Arc<usvg::fontdb::Database> {
    static FONTS: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    FONTS
        .get_or_init(|| {
            let mut db = usvg::fontdb::Database::new();
            db.load_font_data(dejavu::sans::regular().to_vec());
            db.load_font_data(dejavu::sans::bold().to_vec());
            db.set_sans_serif_family("DejaVu Sans");
            Arc::new(db)
        })
        .clone()
}

/// Renders SVG text to a pixmap at its own size, its text in the embedded [`fonts`].
pub(crate) fn render(svg: &str) -> Result<tiny_skia::Pixmap, Error> {
    render_scaled(svg, 1.0)
}

/// Renders SVG text to a pixmap of `scale` device pixels per SVG pixel (each side rounded up),
/// its text in the embedded [`fonts`].
pub(crate) fn render_scaled(svg: &str, scale: f32) -> Result<tiny_skia::Pixmap, Error> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(Error::Scale(scale));
    }
    let fonts = fonts();
    let opt = usvg::Options {
        fontdb: fonts,
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &opt)?;
    let size = tree.size().to_int_size();
    let (w, h) = (
        (size.width() as f32 * scale).ceil(),
        (size.height() as f32 * scale).ceil(),
    );
    if f64::from(w) * f64::from(h) > MAX_PIXELS as f64 {
        return Err(Error::Scale(scale));
    }
    let mut pixmap = tiny_skia::Pixmap::new(w as u32, h as u32).ok_or(Error::Empty)?;
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    Ok(pixmap)
}

/// Rasterises an SVG to PNG at `scale` device pixels per SVG pixel (1: the SVG's own size;
/// [`crate::png`] uses [`PRINT_SCALE`]), its text in the embedded DejaVu Sans ([`fonts`]): the
/// same bytes on every machine.
pub fn png_scaled(svg: &str, scale: f32) -> Result<Vec<u8>, Error> {
    render_scaled(svg, scale)?
        .encode_png()
        .map_err(|e| Error::Png(e.to_string()))
}

/// Rasterises SVG text to `(height, width, pixels)`, the pixels row by row, three bytes (red,
/// green, blue) each. Every drawing has an opaque background, so dropping alpha loses nothing.
pub fn rgb(svg: &str) -> Result<(usize, usize, Vec<u8>), Error> {
    let pixmap = render(svg)?;
    let (w, h) = (pixmap.width() as usize, pixmap.height() as usize);
    let mut out = Vec::with_capacity(w * h * 3);
    for p in pixmap.pixels() {
        // Opaque pixels: premultiplied and straight colour are the same.
        let c = p.demultiply();
        out.extend_from_slice(&[c.red(), c.green(), c.blue()]);
    }
    Ok((h, w, out))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene_rgb;
    use goalrl_sim::{Arena, EpuckParams, Simulator};

    #[test]
    fn a_scene_is_an_opaque_picture_with_the_robot_on_it() {
        let sim = Simulator::new(Arena::preset("small-25cm").unwrap(), EpuckParams::default()).unwrap();
        let start = sim.initial_state();
        let (h, w, px) = scene_rgb(&sim, &start, &[]).unwrap();
        assert!(h > 100 && w > 100);
        assert_eq!(px.len(), h * w * 3);
        // Moving the robot changes the picture.
        let mut moved = start;
        moved.x += 0.05;
        let (_, _, px2) = scene_rgb(&sim, &moved, &[]).unwrap();
        assert_ne!(px, px2);
    }

    #[test]
    fn text_is_drawn_in_the_embedded_font_whatever_the_system_has() {
        // Two faces, both DejaVu Sans, none from the system; a label changes the picture (its
        // glyphs are drawn), and the same drawing rasterises to the same bytes.
        let db = fonts();
        assert_eq!(db.len(), 2);
        assert!(db
            .faces()
            .all(|f| f.families.iter().any(|(name, _)| name == "DejaVu Sans")));
        let svg = |label: &str| {
            format!(
                r#"<svg xmlns="http://www.w3.org/2000/svg" width="120" height="40" font-family="DejaVu Sans, Arial, sans-serif"><rect width="120" height="40" fill="white"/><text x="5" y="25" font-size="14">{label}</text></svg>"#
            )
        };
        let (a, b) = (render(&svg("M2 = 42")).unwrap(), render(&svg("")).unwrap());
        assert_ne!(a.data(), b.data(), "the text is drawn");
        assert_eq!(render(&svg("M2 = 42")).unwrap().data(), a.data());
        // The bytes of this PNG, pinned: the same on every machine (no system font is read).
        let png = a.encode_png().unwrap();
        let hash = png.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
            (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
        });
        assert_eq!(hash, 0xfa88_9422_981f_e2a5, "PNG hash {hash:#x}");
    }

    #[test]
    fn print_pngs_are_twice_the_svg_s_size_and_the_same_bytes_each_time() {
        let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" width="120" height="41"><rect width="120" height="41" fill="#fff"/><text x="5" y="25" font-size="14">G1</text></svg>"##;
        let size = |png: &[u8]| {
            let n = |i: usize| u32::from_be_bytes(png[i..i + 4].try_into().unwrap());
            (n(16), n(20))
        };
        let print = crate::png(svg).unwrap();
        assert_eq!(size(&print), (240, 82));
        assert_eq!(print, crate::png(svg).unwrap());
        assert_eq!(size(&png_scaled(svg, 1.0).unwrap()), (120, 41));
        assert_eq!(size(&png_scaled(svg, 1.5).unwrap()), (180, 62), "sides rounded up");
        for bad in [0.0, -1.0, f32::NAN, f32::INFINITY, 1e6] {
            assert!(matches!(png_scaled(svg, bad), Err(Error::Scale(_))), "{bad}");
        }
    }
}
