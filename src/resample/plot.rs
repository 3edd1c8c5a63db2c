//! `toolkit filters --plot`: the kernels drawn side by side, one labelled panel per filter, all
//! on the same axes so their widths, lobes and peaks compare at a glance.
//!
//! Each panel spans `x` over ±(the widest support, rounded up to a whole pixel) with a grid line
//! at every integer (where an interpolating kernel crosses zero) and at `y = 0` and `y = 1`.
//! The curve is sampled eight times per pixel column and drawn as one antialiased polyline (a
//! box's jumps become vertical strokes), labels in the crate's built-in font ([`crate::plot`]).

use image::RgbImage;

use super::filter::Filter;
use crate::plot::Canvas;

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
    let mut canvas = Canvas::new(PANEL.0 * n.min(COLUMNS), PANEL.1 * rows, PAPER);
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
        axes.draw_grid(&mut canvas);
        axes.draw_curve(&mut canvas, filter);
        let at = ((origin.0 + SIDE) as u32, (origin.1 + 8.0) as u32);
        canvas.text(at, &filter.to_string(), 2, TEXT);
    }
    canvas.into_image()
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

    /// One-pixel lines at every integer `x` (the zero crossings of interpolating kernels) and
    /// at `y = 0` and `y = 1`.
    fn draw_grid(&self, canvas: &mut Canvas) {
        let (top, bottom) = (self.py(self.hi), self.py(self.lo));
        let (left, right) = (self.px(-self.reach), self.px(self.reach));
        let reach = self.reach as i32;
        for i in -reach..=reach {
            let colour = if i == 0 { AXIS } else { GRID };
            let x = self.px(f64::from(i)).round() + 0.5;
            canvas.fill((x, top), (x, bottom), colour);
        }
        for (v, colour) in [(1.0, GRID), (0.0, AXIS)] {
            let y = self.py(v).round() + 0.5;
            canvas.fill((left, y), (right, y), colour);
        }
    }

    /// The curve with a 2-pixel-wide pen.
    fn draw_curve(&self, canvas: &mut Canvas, filter: Filter) {
        let (x0, x1) = (self.px(-self.reach), self.px(self.reach));
        let steps = ((x1 - x0) * 8.0) as u32;
        let points: Vec<_> = (0..=steps)
            .map(|s| {
                let x = -self.reach + 2.0 * self.reach * f64::from(s) / f64::from(steps);
                (self.px(x), self.py(filter.eval(x)))
            })
            .collect();
        canvas.stroke(&points, 1.0, INK);
    }
}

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
        // The label's first stroke: the T of triangle, its top bar at (10..16, 8..10).
        assert_eq!(one.get_pixel(10, 8).0, TEXT);
        assert_eq!(one.get_pixel(15, 9).0, TEXT);
    }
}
