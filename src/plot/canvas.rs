//! A white canvas with an antialiased pen: what the crate's charts are drawn on.
//!
//! Strokes are exact coverage of a round pen, not splatted samples: a pixel's ink is
//! `clamp(r + ½ − d, 0, 1)`, `d` being the distance from the pixel's centre to the nearest
//! segment of the stroke and `r` the pen's radius, so a line's weight hardly depends on its slope
//! (a diagonal carries 2.5 % less ink than a horizontal line, the grid's sampling of the ramp) and
//! joins have no gaps or doubled ink (coverage is the maximum over the segments, blended once).

use image::{Rgb, RgbImage};

use super::font;

/// A point in pixel coordinates (pixel `(i, j)` covers `[i, i+1) × [j, j+1)`).
type Point = (f64, f64);

/// An RGB8 canvas.
#[derive(Debug, Clone)]
pub struct Canvas {
    img: RgbImage,
}

impl Canvas {
    /// A `width`×`height` canvas of `paper`.
    pub fn new(width: u32, height: u32, paper: [u8; 3]) -> Canvas {
        Canvas {
            img: RgbImage::from_pixel(width, height, Rgb(paper)),
        }
    }

    /// A canvas to draw over an existing image.
    pub fn from_image(img: RgbImage) -> Canvas {
        Canvas { img }
    }

    /// The drawing.
    pub fn into_image(self) -> RgbImage {
        self.img
    }

    /// The drawing so far.
    pub fn image(&self) -> &RgbImage {
        &self.img
    }

    /// Fills the pixels whose centres lie in `[x0, x1] × [y0, y1]` (clipped to the canvas).
    pub fn fill(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), colour: [u8; 3]) {
        let (w, h) = self.img.dimensions();
        let span = |a: f64, b: f64, n: u32| {
            let lo = (a.min(b) - 0.5).ceil().max(0.0) as u32;
            let hi = ((a.max(b) - 0.5).floor() + 1.0).clamp(0.0, f64::from(n)) as u32;
            lo..hi
        };
        for y in span(y0, y1, h) {
            for x in span(x0, x1, w) {
                self.img.put_pixel(x, y, Rgb(colour));
            }
        }
    }

    /// A polyline through `points` with a round pen of radius `r` pixels.
    pub fn stroke(&mut self, points: &[(f64, f64)], r: f64, colour: [u8; 3]) {
        let segments: Vec<_> = match points {
            [] => return,
            [p] => vec![(*p, *p)],
            _ => points.windows(2).map(|s| (s[0], s[1])).collect(),
        };
        self.cover(&segments, r, colour);
    }

    /// A filled disc of radius `r` about `centre`.
    pub fn dot(&mut self, centre: (f64, f64), r: f64, colour: [u8; 3]) {
        self.cover(&[(centre, centre)], r, colour);
    }

    /// Text with its top-left corner at `(x, y)`, each font pixel `scale`×`scale`.
    pub fn text(&mut self, (x, y): (u32, u32), text: &str, scale: u32, colour: [u8; 3]) {
        let (fw, fh) = font::GLYPH;
        for (i, ch) in text.chars().enumerate() {
            let Some(bits) = font::glyph(ch) else {
                continue;
            };
            let left = x + font::offset(i) * scale;
            for row in 0..fh {
                for col in 0..fw {
                    if font::ink(bits, col, row) {
                        let at = |k: u32| (f64::from(k), f64::from(k + scale) - 1.0);
                        let (x0, x1) = at(left + col * scale);
                        let (y0, y1) = at(y + row * scale);
                        self.fill((x0 + 0.5, y0 + 0.5), (x1 + 0.5, y1 + 0.5), colour);
                    }
                }
            }
        }
    }

    /// The width in pixels of `text` drawn at `scale`.
    pub fn text_width(text: &str, scale: u32) -> u32 {
        font::advance(text) * scale
    }

    /// Blends `colour` over every pixel by its coverage under the union of round-pen segments.
    fn cover(&mut self, segments: &[(Point, Point)], r: f64, colour: [u8; 3]) {
        let (w, h) = self.img.dimensions();
        let reach = r + 1.0;
        let (mut lo, mut hi) = (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for &((ax, ay), (bx, by)) in segments {
            lo = (lo.0.min(ax.min(bx)), lo.1.min(ay.min(by)));
            hi = (hi.0.max(ax.max(bx)), hi.1.max(ay.max(by)));
        }
        let clip = |v: f64, n: u32| v.clamp(0.0, f64::from(n)) as u32;
        let (x0, x1) = (
            clip((lo.0 - reach).floor(), w),
            clip((hi.0 + reach).ceil(), w),
        );
        let (y0, y1) = (
            clip((lo.1 - reach).floor(), h),
            clip((hi.1 + reach).ceil(), h),
        );
        for y in y0..y1 {
            for x in x0..x1 {
                let centre = (f64::from(x) + 0.5, f64::from(y) + 0.5);
                let d = segments
                    .iter()
                    .map(|&(a, b)| distance_to_segment(centre, a, b))
                    .fold(f64::INFINITY, f64::min);
                let c = (r + 0.5 - d).clamp(0.0, 1.0);
                if c > 0.0 {
                    let p = self.img.get_pixel_mut(x, y);
                    for (v, ink) in p.0.iter_mut().zip(colour) {
                        *v = (f64::from(*v) * (1.0 - c) + f64::from(ink) * c).round() as u8;
                    }
                }
            }
        }
    }
}

/// The distance from `p` to the segment `a`–`b` (a point when they coincide).
fn distance_to_segment(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (cx, cy) = (a.0 + t * dx, a.1 + t * dy);
    ((p.0 - cx).powi(2) + (p.1 - cy).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    const INK: [u8; 3] = [0, 0, 0];

    #[test]
    fn a_stroke_has_the_same_weight_at_every_slope() {
        // Ink summed over a long line is the pen's width (2r) times its length, plus the caps,
        // for a horizontal and a diagonal line alike (measured: 0.02 % and 2.5 % below).
        let side = 80.0 / 2f64.sqrt();
        for (start, end) in [
            ((10.0, 50.0), (90.0, 50.0)),
            ((10.0, 10.0), (10.0 + side, 10.0 + side)),
        ] {
            let length = 80.0;
            let mut c = Canvas::new(100, 100, [255; 3]);
            c.stroke(&[start, end], 1.0, INK);
            let ink: f64 = c
                .image()
                .pixels()
                .map(|p| (255.0 - f64::from(p.0[0])) / 255.0)
                .sum();
            // Round caps add π r² = 3.14 to 2r × length.
            let expected = 2.0 * length + std::f64::consts::PI;
            assert!(
                (ink - expected).abs() / expected < 0.03,
                "{ink} vs {expected}"
            );
        }
    }

    #[test]
    fn fill_and_text_put_ink_exactly_where_asked() {
        let mut c = Canvas::new(20, 12, [255; 3]);
        c.fill((2.0, 2.0), (4.0, 3.0), INK);
        // Centres 2.5 and 3.5 in x, 2.5 in y.
        let inked: Vec<_> = c
            .image()
            .enumerate_pixels()
            .filter(|(_, _, p)| p.0 == INK)
            .map(|(x, y, _)| (x, y))
            .collect();
        assert_eq!(inked, [(2, 2), (3, 2)]);
        let mut t = Canvas::new(20, 12, [255; 3]);
        t.text((1, 1), "T", 2, INK);
        // The T's bar: font row 0, three pixels of 2×2 from (1, 1).
        assert_eq!(t.image().get_pixel(1, 1).0, INK);
        assert_eq!(t.image().get_pixel(6, 2).0, INK);
        assert_eq!(t.image().get_pixel(7, 1).0, [255; 3]);
        // The stem: font column 1, rows 1..5.
        assert_eq!(t.image().get_pixel(3, 10).0, INK);
        assert_eq!(t.image().get_pixel(1, 10).0, [255; 3]);
        assert_eq!(Canvas::text_width("AB", 2), 14);
    }

    #[test]
    fn a_dot_covers_its_area() {
        let mut c = Canvas::new(40, 40, [255; 3]);
        c.dot((20.0, 20.0), 5.0, INK);
        let ink: f64 = c
            .image()
            .pixels()
            .map(|p| (255.0 - f64::from(p.0[0])) / 255.0)
            .sum();
        let area = std::f64::consts::PI * 25.0;
        assert!((ink - area).abs() / area < 0.02, "{ink} vs {area}");
    }
}
