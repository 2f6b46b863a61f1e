//! An RGB raster with the few drawing primitives the figures need, and PNG output.

use std::path::Path;

use super::font::{GLYPH_H, GLYPH_W, glyph};
use crate::error::{RecordError, Result};
use crate::partial::write_atomically;

/// 8-bit RGB colour.
pub type Px = [u8; 3];
pub const WHITE: Px = [255, 255, 255];
pub const BLACK: Px = [0, 0, 0];
pub const GREY: Px = [200, 200, 200];

/// Converts a `[0, 1]` colour to 8-bit.
pub fn px(c: [f64; 3]) -> Px {
    c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8)
}

/// An 8-bit RGB image, row-major from the top-left corner.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<u8>,
}

impl Image {
    /// A white image.
    pub fn new(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            rgb: vec![255; width * height * 3],
        }
    }

    /// Sets one pixel; outside the image does nothing.
    #[inline]
    pub fn set(&mut self, x: i64, y: i64, c: Px) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            let i = 3 * (y as usize * self.width + x as usize);
            self.rgb[i..i + 3].copy_from_slice(&c);
        }
    }

    /// The pixel at `(x, y)`.
    pub fn get(&self, x: usize, y: usize) -> Px {
        let i = 3 * (y * self.width + x);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// Fills the rectangle `[x0, x1) × [y0, y1)`.
    pub fn fill_rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: Px) {
        for y in y0..y1 {
            for x in x0..x1 {
                self.set(x, y, c);
            }
        }
    }

    /// One-pixel outline of `[x0, x1] × [y0, y1]`.
    pub fn rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: Px) {
        for x in x0..=x1 {
            self.set(x, y0, c);
            self.set(x, y1, c);
        }
        for y in y0..=y1 {
            self.set(x0, y, c);
            self.set(x1, y, c);
        }
    }

    /// A line of about `width` pixels (Bresenham, stamped with a square brush).
    pub fn line(&mut self, a: (f64, f64), b: (f64, f64), width: i64, c: Px) {
        let (mut x0, mut y0) = (a.0.round() as i64, a.1.round() as i64);
        let (x1, y1) = (b.0.round() as i64, b.1.round() as i64);
        let (dx, dy) = ((x1 - x0).abs(), -(y1 - y0).abs());
        let (sx, sy) = (if x0 < x1 { 1 } else { -1 }, if y0 < y1 { 1 } else { -1 });
        let mut err = dx + dy;
        let lo = -(width - 1) / 2;
        let hi = width / 2;
        // a bound on the number of steps keeps absurd coordinates from looping for long
        for _ in 0..=(dx - dy).min(1 << 16) {
            for oy in lo..=hi {
                for ox in lo..=hi {
                    self.set(x0 + ox, y0 + oy, c);
                }
            }
            if x0 == x1 && y0 == y1 {
                break;
            }
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x0 += sx;
            }
            if e2 <= dx {
                err += dx;
                y0 += sy;
            }
        }
    }

    /// Width in pixels of `s` at `scale`.
    pub fn text_width(s: &str, scale: usize) -> i64 {
        let n = s.chars().count();
        if n == 0 {
            0
        } else {
            ((n * (GLYPH_W + 1) - 1) * scale) as i64
        }
    }

    /// Height in pixels of one text line at `scale`.
    pub fn text_height(scale: usize) -> i64 {
        (GLYPH_H * scale) as i64
    }

    /// Draws `s` with its top-left corner at `(x, y)`.
    pub fn text(&mut self, x: i64, y: i64, s: &str, scale: usize, c: Px) {
        let sc = scale as i64;
        for (k, ch) in s.chars().enumerate() {
            let rows = glyph(ch);
            let gx = x + (k * (GLYPH_W + 1)) as i64 * sc;
            for (r, bits) in rows.iter().enumerate() {
                for col in 0..GLYPH_W {
                    if bits & (1 << (GLYPH_W - 1 - col)) != 0 {
                        self.fill_rect(
                            gx + col as i64 * sc,
                            y + r as i64 * sc,
                            gx + (col as i64 + 1) * sc,
                            y + (r as i64 + 1) * sc,
                            c,
                        );
                    }
                }
            }
        }
    }

    /// Draws `s` rotated 90° counter-clockwise (reading bottom to top), its bounding box's
    /// top-left corner at `(x, y)`.
    pub fn text_vertical(&mut self, x: i64, y: i64, s: &str, scale: usize, c: Px) {
        let sc = scale as i64;
        let len = Self::text_width(s, scale);
        for (k, ch) in s.chars().enumerate() {
            let rows = glyph(ch);
            for (r, bits) in rows.iter().enumerate() {
                for col in 0..GLYPH_W {
                    if bits & (1 << (GLYPH_W - 1 - col)) != 0 {
                        // horizontal position u along the string, v down the glyph
                        let u = (k * (GLYPH_W + 1) + col) as i64 * sc;
                        let v = r as i64 * sc;
                        let (px, py) = (x + v, y + len - u - sc);
                        self.fill_rect(px, py, px + sc, py + sc, c);
                    }
                }
            }
        }
    }

    /// Encodes as an 8-bit RGB PNG.
    pub fn to_png(&self) -> std::result::Result<Vec<u8>, png::EncodingError> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, self.width as u32, self.height as u32);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            let mut w = enc.write_header()?;
            w.write_image_data(&self.rgb)?;
            w.finish()?;
        }
        Ok(out)
    }

    /// Writes the PNG to `path` (through `path.partial`).
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let bytes = self.to_png().map_err(|e| RecordError::Figure {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        write_atomically(path, &bytes)
    }
}
