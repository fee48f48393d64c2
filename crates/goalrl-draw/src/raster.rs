//! Rasterising the SVG drawings: to PNG files for the reports, and to raw RGB pixels for the
//! Python package's `render()` (an arena and the robot, drawn by [`crate::arena_svg`], as an
//! `H × W × 3` array).
//!
//! Both go through one `Drawing` (the SVG parsed, its picture's size at a scale) and its `rows`:
//! the SVG text is the single source of every picture, so a rendered frame is the same drawing
//! as `goalrl arena draw` writes. Frames are drawn whole; PNGs in strips of rows, encoded as they
//! are drawn, so that a PNG's memory does not grow with its height ([`png_scaled`]).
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
    let d = Drawing::parse(svg, scale)?;
    d.rows(0, d.height)
}

/// A parsed drawing and the size of its picture at `scale`.
struct Drawing {
    tree: usvg::Tree,
    scale: f32,
    width: u32,
    height: u32,
}

impl Drawing {
    /// Parses `svg` (text in the embedded [`fonts`]) for rasterising at `scale`.
    fn parse(svg: &str, scale: f32) -> Result<Self, Error> {
        if !(scale.is_finite() && scale > 0.0) {
            return Err(Error::Scale(scale));
        }
        let opt = usvg::Options {
            fontdb: fonts(),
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
        if w < 1.0 || h < 1.0 {
            return Err(Error::Empty);
        }
        Ok(Drawing {
            tree,
            scale,
            width: w as u32,
            height: h as u32,
        })
    }

    /// The picture's rows `top .. top + rows`: the drawing moved up by `top` device pixels onto
    /// a pixmap `rows` high (from row 0, the whole picture's transform exactly).
    fn rows(&self, top: u32, rows: u32) -> Result<tiny_skia::Pixmap, Error> {
        let mut pixmap = tiny_skia::Pixmap::new(self.width, rows).ok_or(Error::Empty)?;
        let s = self.scale;
        let transform = if top == 0 {
            tiny_skia::Transform::from_scale(s, s)
        } else {
            tiny_skia::Transform::from_row(s, 0.0, 0.0, s, 0.0, -(top as f32))
        };
        resvg::render(&self.tree, transform, &mut pixmap.as_mut());
        Ok(pixmap)
    }
}

/// Rows of a PNG's picture rasterised at a time ([`png_scaled`]).
const STRIP_ROWS: u32 = 256;

/// Rows rasterised above and below a strip and dropped, so that what straddles the strip's
/// edges is drawn as in the whole picture (without them, the anti-aliased rows at each edge
/// differed from the whole picture's by up to 54 of 255 in a learning-curve figure; with 8, not
/// at all in that figure).
const STRIP_MARGIN: u32 = 8;

/// Rasterises an SVG to PNG at `scale` device pixels per SVG pixel (1: the SVG's own size;
/// [`crate::png`] uses [`PRINT_SCALE`]), its text in the embedded DejaVu Sans ([`fonts`]): the
/// same bytes on every machine.
///
/// **In strips.** The picture is rasterised 256 rows at a time (each with 8 rows more above and
/// below, dropped) and each strip's rows are filtered and compressed as they come, so that memory
/// does not grow with the picture. A report's tallest figure at [`PRINT_SCALE`] is 2,596 × 2,480
/// pixels, 25.8 MB as one pixmap; drawn whole and copied once more to be encoded (tiny-skia's
/// `encode_png`), it took a reproduction to 103–121 MB resident (77 MB of heap, heaptrack)
/// against 16–18 MB while its trials ran; in strips the reproduction peaks at 44 MB.
///
/// A picture of at most 256 rows is one strip: tiny-skia's own pixels and bytes. A taller one is
/// drawn with the drawing moved up by each strip's first row, and the shapes' coordinates then
/// round differently in the last bit: of a reproduction's 25 figures, 0.005 % of the pixel bytes
/// differ from the whole picture's (at most 0.12 % of one figure's, a trajectory of many short
/// segments), each by at most 57 of 255, at anti-aliased edges (docs/PERFORMANCE.md).
pub fn png_scaled(svg: &str, scale: f32) -> Result<Vec<u8>, Error> {
    let d = Drawing::parse(svg, scale)?;
    let width = d.width as usize;
    let mut out = Vec::new();
    let mut png = PngRows::new(&mut out, d.width, d.height)?;
    let mut top = 0;
    while top < d.height {
        let rows = STRIP_ROWS.min(d.height - top);
        let above = STRIP_MARGIN.min(top);
        let below = STRIP_MARGIN.min(d.height - top - rows);
        // (A picture of one strip: `above` and `below` are 0, the whole picture's transform.)
        let strip = d.rows(top - above, above + rows + below)?;
        let first = above as usize * width;
        png.write(&strip.pixels()[first..first + rows as usize * width])?;
        top += rows;
    }
    png.finish()?;
    Ok(out)
}

/// A PNG written row by row from tiny-skia's premultiplied pixels: each made straight by
/// tiny-skia's own `PremultipliedColorU8::demultiply` (what its `encode_png` applies to a copy of
/// the whole pixmap), RGBA, 8 bits a channel, each row with the `Sub` filter and
/// compressed by fdeflate into one `IDAT` chunk, which is what the png crate's
/// `Writer::write_image_data` writes with its default options (tiny-skia's `encode_png`), and the
/// same bytes (tested), without holding the image.
///
/// Why not the png crate's own `StreamWriter`: it compresses with flate2 instead of fdeflate,
/// which took 2.1× the time for a reproduction's 25 figures (0.34 s against 0.16 s, AMD EPYC,
/// docs/PERFORMANCE.md), for files 44 % smaller.
struct PngRows<'a> {
    writer: png::Writer<&'a mut Vec<u8>>,
    zlib: fdeflate::Compressor<std::io::Cursor<Vec<u8>>>,
    width: usize,
    /// One row of straight RGBA bytes.
    straight: Vec<u8>,
    /// The filter type byte, then the row filtered.
    filtered: Vec<u8>,
}

impl<'a> PngRows<'a> {
    /// A PNG of `width × height` pixels, its header written to `out`.
    fn new(out: &'a mut Vec<u8>, width: u32, height: u32) -> Result<Self, Error> {
        let mut encoder = png::Encoder::new(out, width, height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        let writer = encoder.write_header().map_err(png_error)?;
        let zlib = fdeflate::Compressor::new(std::io::Cursor::new(Vec::new())).map_err(io_error)?;
        let row_bytes = width as usize * 4;
        Ok(PngRows {
            writer,
            zlib,
            width: width as usize,
            straight: vec![0; row_bytes],
            filtered: vec![0; row_bytes + 1],
        })
    }

    /// Appends whole rows of pixels.
    fn write(&mut self, rows: &[tiny_skia::PremultipliedColorU8]) -> Result<(), Error> {
        for pixels in rows.chunks_exact(self.width) {
            for (px, p) in self.straight.chunks_exact_mut(4).zip(pixels) {
                let c = p.demultiply();
                px.copy_from_slice(&[c.red(), c.green(), c.blue(), c.alpha()]);
            }
            let row = &self.straight;
            // The filter type byte (1: Sub), then each byte less the one a pixel before it.
            self.filtered[0] = 1;
            self.filtered[1..5].copy_from_slice(&row[..4]);
            for (out, (cur, prev)) in self.filtered[5..].iter_mut().zip(row[4..].iter().zip(row)) {
                *out = cur.wrapping_sub(*prev);
            }
            self.zlib.write_data(&self.filtered).map_err(io_error)?;
        }
        Ok(())
    }

    /// Writes the compressed rows and the end of the file.
    fn finish(mut self) -> Result<(), Error> {
        let data = self.zlib.finish().map_err(io_error)?.into_inner();
        self.writer.write_chunk(png::chunk::IDAT, &data).map_err(png_error)?;
        self.writer.finish().map_err(png_error)
    }
}

fn png_error(e: png::EncodingError) -> Error {
    Error::Png(e.to_string())
}

fn io_error(e: std::io::Error) -> Error {
    Error::Png(e.to_string())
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

    /// The maze with a long winding path on it: many short anti-aliased segments.
    fn a_drawing_with_a_long_path() -> String {
        let sim = Simulator::new(Arena::preset("maze").unwrap(), EpuckParams::default()).unwrap();
        let path: Vec<(f64, f64)> = (0..3_000)
            .map(|k| {
                let t = k as f64 * 0.01;
                (
                    0.9 + 0.7 * (3.0 * t).sin() * t.cos(),
                    0.9 + 0.7 * (2.0 * t).cos() * t.sin(),
                )
            })
            .collect();
        crate::arena_svg(&sim, &sim.initial_state(), &path)
    }

    /// A PNG's pixels (straight RGBA) and size.
    fn decode(png: &[u8]) -> (u32, u32, Vec<u8>) {
        let mut r = png::Decoder::new(std::io::Cursor::new(png)).read_info().unwrap();
        let mut buf = vec![0; r.output_buffer_size()];
        let info = r.next_frame(&mut buf).unwrap();
        assert_eq!(
            (info.color_type, info.bit_depth),
            (png::ColorType::Rgba, png::BitDepth::Eight)
        );
        (info.width, info.height, buf)
    }

    #[test]
    fn a_picture_of_one_strip_is_tiny_skias_bytes() {
        // Translucent and transparent pixels (no background) at two scales, and an opaque
        // drawing small enough for one strip: the bytes of tiny-skia's own encoder.
        let translucent = "<svg xmlns='http://www.w3.org/2000/svg' width='60' height='40'>\
            <circle cx='20' cy='20' r='15' fill='#c03' fill-opacity='0.4'/>\
            <rect x='30' y='5' width='25' height='30' fill='#28f' opacity='0.7'/></svg>";
        let alphas: std::collections::BTreeSet<u8> = render(translucent)
            .unwrap()
            .pixels()
            .iter()
            .map(|p| p.alpha())
            .collect();
        assert!(
            alphas.contains(&0) && alphas.iter().any(|&a| a > 0 && a < 255),
            "{alphas:?}"
        );
        let opaque = a_drawing_with_a_long_path();
        for (svg, scale) in [(translucent, 1.0), (translucent, 2.0), (opaque.as_str(), 0.25)] {
            let pixmap = render_scaled(svg, scale).unwrap();
            assert!(pixmap.height() <= STRIP_ROWS);
            assert_eq!(
                png_scaled(svg, scale).unwrap(),
                pixmap.encode_png().unwrap(),
                "scale {scale}"
            );
        }
    }

    #[test]
    fn a_picture_drawn_in_strips_is_the_whole_picture_to_within_rounding() {
        // Many strips: the pixels of the whole picture, but for the last-bit rounding of shapes
        // moved up by a strip's first row (see `png_scaled`): few bytes, never by much.
        let svg = a_drawing_with_a_long_path();
        let whole = render_scaled(&svg, 2.0).unwrap();
        assert!(whole.height() > 4 * STRIP_ROWS, "{} rows", whole.height());
        // Opaque: its premultiplied bytes are the straight ones the PNG holds.
        assert!(whole.pixels().iter().all(|p| p.alpha() == 255));
        let (w, h, strips) = decode(&png_scaled(&svg, 2.0).unwrap());
        assert_eq!((w, h), (whole.width(), whole.height()));
        let differ: Vec<u8> = whole
            .data()
            .iter()
            .zip(&strips)
            .filter(|(a, b)| a != b)
            .map(|(a, b)| a.abs_diff(*b))
            .collect();
        let share = differ.len() as f64 / strips.len() as f64;
        assert!(share < 1e-3, "{} of {} bytes differ", differ.len(), strips.len());
        assert!(differ.iter().all(|&d| d <= 64), "by up to {:?}", differ.iter().max());
    }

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
