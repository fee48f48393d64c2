//! Rasterising the SVG drawings: to PNG files for the reports, and to raw RGB pixels for the
//! Python package's `render()` (an arena and the robot, drawn by [`crate::arena_svg`], as an
//! `H × W × 3` array).
//!
//! Both go through one [`render`]: the SVG text is the single source of every picture, so a
//! rendered frame is the same drawing as `goalrl arena draw` writes.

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
}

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
    let fonts = fonts();
    let opt = usvg::Options {
        fontdb: fonts,
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &opt)?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).ok_or(Error::Empty)?;
    resvg::render(&tree, tiny_skia::Transform::identity(), &mut pixmap.as_mut());
    Ok(pixmap)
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
}
