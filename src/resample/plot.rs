//! `toolkit filters --plot`: the kernels drawn side by side, one labelled panel per filter, all
//! on the same axes so their widths, lobes and peaks compare at a glance.
//!
//! Each panel spans `x` over ±(the widest support, rounded up to a whole pixel) with a grid line
//! at every integer (where an interpolating kernel crosses zero) and at `y = 0` and `y = 1`.
//! The curve is sampled eight times per pixel column (jumps joined by vertical strokes) and
//! splatted with coverage (a 2-pixel pen), so it is antialiased without a rasteriser. Labels use a built-in 3×5 pixel font, upper case.

use image::{Rgb, RgbImage};

use super::filter::Filter;

/// Panel size in pixels, and panels per row.
const PANEL: (u32, u32) = (240, 160);
const COLUMNS: u32 = 4;
/// Margins inside a panel: left/right, top (the label), bottom.
const SIDE: f64 = 10.0;
const TOP: f64 = 26.0;
const BOTTOM: f64 = 10.0;

const PAPER: [u8; 3] = [255, 255, 255];
const GRID: [u8; 3] = [228, 228, 228];
const AXIS: [u8; 3] = [140, 140, 140];
const INK: [u8; 3] = [30, 80, 200];
const TEXT: [u8; 3] = [20, 20, 20];

/// One panel per filter, four to a row.
pub fn plot_kernels(filters: &[Filter]) -> RgbImage {
    let n = filters.len().max(1) as u32;
    let rows = n.div_ceil(COLUMNS);
    let mut img = RgbImage::from_pixel(PANEL.0 * n.min(COLUMNS), PANEL.1 * rows, Rgb(PAPER));
    let reach = filters
        .iter()
        .map(|f| f.support().ceil())
        .fold(1.0, f64::max);
    // The value range over every plotted kernel, with a little room.
    let samples =
        |&f: &Filter| (0..=400).map(move |i| f.eval(reach * (f64::from(i) / 200.0 - 1.0)));
    let (lo, hi) = filters
        .iter()
        .flat_map(samples)
        .fold((-0.25f64, 1.05f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let (lo, hi) = (lo - 0.05, hi + 0.05);
    for (k, &filter) in filters.iter().enumerate() {
        let k = k as u32;
        let origin = (
            f64::from(k % COLUMNS * PANEL.0),
            f64::from(k / COLUMNS * PANEL.1),
        );
        let axes = Axes {
            origin,
            reach,
            lo,
            hi,
        };
        axes.draw_grid(&mut img);
        axes.draw_curve(&mut img, filter);
        let label = filter.to_string().to_uppercase();
        draw_text(
            &mut img,
            &label,
            (origin.0 + SIDE) as u32,
            (origin.1 + 8.0) as u32,
        );
    }
    img
}

/// The mapping from kernel coordinates to the pixels of one panel.
struct Axes {
    origin: (f64, f64),
    reach: f64,
    lo: f64,
    hi: f64,
}

impl Axes {
    fn px(&self, x: f64) -> f64 {
        let width = f64::from(PANEL.0) - 2.0 * SIDE;
        self.origin.0 + SIDE + (x + self.reach) / (2.0 * self.reach) * width
    }

    fn py(&self, y: f64) -> f64 {
        let height = f64::from(PANEL.1) - TOP - BOTTOM;
        self.origin.1 + TOP + (self.hi - y) / (self.hi - self.lo) * height
    }

    fn draw_grid(&self, img: &mut RgbImage) {
        let (top, bottom) = (self.py(self.hi) as u32, self.py(self.lo) as u32);
        let (left, right) = (self.px(-self.reach) as u32, self.px(self.reach) as u32);
        let reach = self.reach as i32;
        for i in -reach..=reach {
            let colour = if i == 0 { AXIS } else { GRID };
            let x = self.px(f64::from(i)).round() as u32;
            (top..=bottom).for_each(|y| img.put_pixel(x, y, Rgb(colour)));
        }
        for (v, colour) in [(1.0, GRID), (0.0, AXIS)] {
            let y = self.py(v).round() as u32;
            (left..=right).for_each(|x| img.put_pixel(x, y, Rgb(colour)));
        }
    }

    /// The curve with a 2-pixel pen: each sample adds coverage to the pixels it overlaps.
    fn draw_curve(&self, img: &mut RgbImage, filter: Filter) {
        let (x0, x1) = (self.px(-self.reach), self.px(self.reach));
        let steps = ((x1 - x0) * 8.0) as u32;
        let mut coverage = vec![0f64; (PANEL.0 * PANEL.1) as usize];
        let (ox, oy) = (self.origin.0 as i64, self.origin.1 as i64);
        let mut previous = None;
        let mut points = Vec::new();
        for s in 0..=steps {
            let t = f64::from(s) / f64::from(steps);
            let x = -self.reach + 2.0 * self.reach * t;
            let (cx, cy) = (self.px(x), self.py(filter.eval(x)));
            // A jump (the box's edges) is drawn as a vertical stroke from the previous sample.
            let from = previous.unwrap_or(cy);
            let n = ((cy - from).abs() * 2.0).ceil().max(1.0) as u32;
            points.extend((1..=n).map(|k| (cx, from + (cy - from) * f64::from(k) / f64::from(n))));
            previous = Some(cy);
        }
        for (cx, cy) in points {
            for dy in -2..=2i64 {
                for dx in -2..=2i64 {
                    let (px, py) = (cx.floor() as i64 + dx, cy.floor() as i64 + dy);
                    let d =
                        ((px as f64 + 0.5 - cx).powi(2) + (py as f64 + 0.5 - cy).powi(2)).sqrt();
                    let (lx, ly) = (px - ox, py - oy);
                    if (0..i64::from(PANEL.0)).contains(&lx)
                        && (0..i64::from(PANEL.1)).contains(&ly)
                    {
                        let c = &mut coverage[(ly * i64::from(PANEL.0) + lx) as usize];
                        *c = c.max((1.5 - d).clamp(0.0, 1.0));
                    }
                }
            }
        }
        for (i, &c) in coverage.iter().enumerate() {
            if c > 0.0 {
                let (x, y) = (
                    ox as u32 + i as u32 % PANEL.0,
                    oy as u32 + i as u32 / PANEL.0,
                );
                let p = img.get_pixel_mut(x, y);
                for (v, ink) in p.0.iter_mut().zip(INK) {
                    *v = (f64::from(*v) * (1.0 - c) + f64::from(ink) * c).round() as u8;
                }
            }
        }
    }
}

/// Draws `text` at `(x, y)` in the 3×5 font, each font pixel 2×2.
fn draw_text(img: &mut RgbImage, text: &str, x: u32, y: u32) {
    for (i, ch) in text.chars().enumerate() {
        let Some(&(_, bits)) = FONT.iter().find(|(c, _)| *c == ch) else {
            continue;
        };
        let left = x + i as u32 * 8;
        for row in 0..5 {
            for col in 0..3 {
                if bits >> (14 - (row * 3 + col)) & 1 == 1 {
                    for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        let (px, py) = (left + col * 2 + dx, y + row * 2 + dy);
                        if px < img.width() && py < img.height() {
                            img.put_pixel(px, py, Rgb(TEXT));
                        }
                    }
                }
            }
        }
    }
}

/// A 3×5 pixel font: five rows of three bits, top row first, left pixel the high bit.
const FONT: [(char, u16); 39] = [
    ('A', 0b010_101_111_101_101),
    ('B', 0b110_101_110_101_110),
    ('C', 0b011_100_100_100_011),
    ('D', 0b110_101_101_101_110),
    ('E', 0b111_100_110_100_111),
    ('F', 0b111_100_110_100_100),
    ('G', 0b011_100_101_101_011),
    ('H', 0b101_101_111_101_101),
    ('I', 0b111_010_010_010_111),
    ('J', 0b001_001_001_101_010),
    ('K', 0b101_101_110_101_101),
    ('L', 0b100_100_100_100_111),
    ('M', 0b101_111_111_101_101),
    ('N', 0b110_101_101_101_101),
    ('O', 0b010_101_101_101_010),
    ('P', 0b110_101_110_100_100),
    ('Q', 0b010_101_101_110_011),
    ('R', 0b110_101_110_101_101),
    ('S', 0b011_100_010_001_110),
    ('T', 0b111_010_010_010_010),
    ('U', 0b101_101_101_101_111),
    ('V', 0b101_101_101_101_010),
    ('W', 0b101_101_111_111_101),
    ('X', 0b101_101_010_101_101),
    ('Y', 0b101_101_010_010_010),
    ('Z', 0b111_001_010_100_111),
    ('0', 0b111_101_101_101_111),
    ('1', 0b010_110_010_010_111),
    ('2', 0b110_001_010_100_111),
    ('3', 0b110_001_010_001_110),
    ('4', 0b101_101_111_001_001),
    ('5', 0b111_100_110_001_110),
    ('6', 0b011_100_111_101_111),
    ('7', 0b111_001_010_010_010),
    ('8', 0b111_101_111_101_111),
    ('9', 0b111_101_111_001_110),
    (':', 0b000_010_000_010_000),
    ('.', 0b000_000_000_000_010),
    ('-', 0b000_000_111_000_000),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_are_laid_out_four_to_a_row_with_the_curve_through_its_peak() {
        let img = plot_kernels(&Filter::ALL);
        assert_eq!(img.dimensions(), (960, 480));
        let one = plot_kernels(&[Filter::Triangle]);
        assert_eq!(one.dimensions(), (240, 160));
        // The tent's peak (0, 1) is on the curve: the pixel there is at least 90 % ink.
        let axes = Axes {
            origin: (0.0, 0.0),
            reach: 1.0,
            lo: -0.3,
            hi: 1.1,
        };
        let (x, y) = (axes.px(0.0) as u32, axes.py(1.0) as u32);
        let ink = |p: [u8; 3]| (255.0 - f64::from(p[0])) / (255.0 - f64::from(INK[0]));
        assert!(
            ink(one.get_pixel(x, y).0) >= 0.9,
            "{:?}",
            one.get_pixel(x, y)
        );
        // Far from the curve, above the peak and off the grid: paper.
        assert_eq!(one.get_pixel(x + 40, axes.py(1.08) as u32).0, PAPER);
        // The label's first stroke: the T of TRIANGLE, its top bar at (10..16, 8..10).
        assert_eq!(one.get_pixel(10, 8).0, TEXT);
        assert_eq!(one.get_pixel(15, 9).0, TEXT);
    }
}
