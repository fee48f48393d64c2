//! Rasterising the SVG drawings: to PNG files for the reports, and to raw RGB pixels for the
//! Python package's `render()` (an arena and the robot, drawn by [`crate::arena_svg`], as an
//! `H × W × 3` array).
//!
//! Both go through one [`render`]: the SVG text is the single source of every picture, so a
//! rendered frame is the same drawing as `goalrl arena draw` writes.

use resvg::{tiny_skia, usvg};
use std::sync::{Arc, OnceLock};

use goalrl_sim::{RobotState, Simulator};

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

/// Renders SVG text to a pixmap at its own size. Text uses the system's fonts when there are any
/// (loaded once per process).
pub(crate) fn render(svg: &str) -> Result<tiny_skia::Pixmap, Error> {
    static FONTS: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    let fonts = FONTS.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_system_fonts();
        Arc::new(db)
    });
    let opt = usvg::Options {
        fontdb: fonts.clone(),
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

/// The arena with the robot at `robot` (its outline, IR rays and ground sensors, as
/// [`crate::arena_svg`] draws them) and an optional trail of positions, as RGB pixels ([`rgb`]).
pub fn scene_rgb(sim: &Simulator, robot: &RobotState, trail: &[(f64, f64)]) -> Result<(usize, usize, Vec<u8>), Error> {
    rgb(&crate::arena_svg(sim, robot, trail))
}

#[cfg(test)]
mod tests {
    use super::*;
    use goalrl_sim::{Arena, EpuckParams};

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
}
