//! The inverse mapping of a rotation: from each output pixel centre back to its source point,
//! and the parts of the output that can see the source at all.
//!
//! Points are in *index space*, where source pixel `i`'s centre is at `i` (the continuous
//! coordinate minus one half), so a point's pixel and phase are its integer and fractional
//! parts. The map is affine: a point moves by `(cos θ, sin θ)` per output column and
//! `(−sin θ, cos θ)` per output row, which is what lets the sampler step along a row and lets
//! [`Plan::span`] and [`Plan::reach`] bound whole rows and blocks with a few inequalities.

use std::ops::Range;

use image::DynamicImage;

use super::footprint_f32::Fixed;

/// The inverse mapping from output pixels to source points in index space (source pixel `i`'s
/// centre at `i`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Plan {
    /// Output size.
    pub(crate) size: (usize, usize),
    /// The source point of output pixel (0, 0)'s centre.
    origin: (f64, f64),
    /// How far the source point moves per output column.
    pub(crate) step_x: (f64, f64),
    /// How far the source point moves per output row.
    step_y: (f64, f64),
}

impl Plan {
    /// Rotating `img` counter-clockwise by `degrees` into a frame of `size`, centre to centre.
    pub(crate) fn new(img: &DynamicImage, degrees: f64, (w, h): (u32, u32)) -> Plan {
        let (sin, cos) = degrees.to_radians().sin_cos();
        // Output pixel (0, 0)'s centre relative to the output centre, turned back into the source.
        let (dx, dy) = (0.5 - f64::from(w) / 2.0, 0.5 - f64::from(h) / 2.0);
        let (cx, cy) = (f64::from(img.width()) / 2.0, f64::from(img.height()) / 2.0);
        Plan {
            size: (w as usize, h as usize),
            origin: (
                cx - 0.5 + dx * cos - dy * sin,
                cy - 0.5 + dx * sin + dy * cos,
            ),
            step_x: (cos, sin),
            step_y: (-sin, cos),
        }
    }

    /// The source point of output row `y`'s first pixel.
    pub(crate) fn row_start(&self, y: usize) -> (f64, f64) {
        let y = y as f64;
        (
            self.origin.0 + y * self.step_y.0,
            self.origin.1 + y * self.step_y.1,
        )
    }

    /// The source points of output row `y`'s pixels from column `first` on.
    pub(crate) fn walk(&self, y: usize, first: usize) -> Walk {
        let (ax, ay) = self.row_start(y);
        let first = first as f64;
        Walk {
            x: Fixed::position(ax + first * self.step_x.0),
            y: Fixed::position(ay + first * self.step_x.1),
            step: (Fixed::step(self.step_x.0), Fixed::step(self.step_x.1)),
        }
    }

    /// The columns of row `y` whose `taps`-wide footprint may reach a `(width, height)` source
    /// (a superset by a pixel or so: the sampler clips exactly).
    pub(crate) fn span(
        &self,
        y: usize,
        (width, height): (usize, usize),
        taps: usize,
    ) -> Range<usize> {
        let (ax, ay) = self.row_start(y);
        let reach = (taps / 2) as f64 + 1.0;
        let mut lo = 0.0f64;
        let mut hi = self.size.0 as f64;
        for (start, step, len) in [(ax, self.step_x.0, width), (ay, self.step_x.1, height)] {
            let (min, max) = (-reach, len as f64 + reach);
            if step == 0.0 {
                if !(min..=max).contains(&start) {
                    return 0..0;
                }
                continue;
            }
            let (a, b) = ((min - start) / step, (max - start) / step);
            lo = lo.max(a.min(b).floor());
            hi = hi.min(a.max(b).ceil() + 1.0);
        }
        if lo >= hi {
            return 0..0;
        }
        lo as usize..hi as usize
    }

    /// The source pixels that the `taps`-wide footprints of the output pixels `cols × rows` can
    /// read, within a `(width, height)` source: [`Plan::bounds`] clipped to the source.
    pub(crate) fn reach(
        &self,
        cols: &Range<usize>,
        rows: &Range<usize>,
        taps: usize,
        (width, height): (usize, usize),
    ) -> (Range<usize>, Range<usize>) {
        let (xs, ys) = self.bounds(cols, rows, taps);
        let clip = |r: Range<i64>, len: usize| {
            let start = r.start.clamp(0, len as i64) as usize;
            start..(r.end.clamp(0, len as i64) as usize).max(start)
        };
        (clip(xs, width), clip(ys, height))
    }

    /// The pixel positions, inside the source or not, that the `taps`-wide footprints of the
    /// output pixels `cols × rows` can read: the bounding box of the block's four corner points,
    /// grown by the footprint's reach and a pixel for rounding.
    pub(crate) fn bounds(
        &self,
        cols: &Range<usize>,
        rows: &Range<usize>,
        taps: usize,
    ) -> (Range<i64>, Range<i64>) {
        let corners = [
            (cols.start, rows.start),
            (cols.end - 1, rows.start),
            (cols.start, rows.end - 1),
            (cols.end - 1, rows.end - 1),
        ];
        let (mut lo, mut hi) = ((f64::MAX, f64::MAX), (f64::MIN, f64::MIN));
        for (x, y) in corners {
            let (ax, ay) = self.row_start(y);
            let (tx, ty) = (ax + x as f64 * self.step_x.0, ay + x as f64 * self.step_x.1);
            lo = (lo.0.min(tx), lo.1.min(ty));
            hi = (hi.0.max(tx), hi.1.max(ty));
        }
        let half = (taps / 2) as f64;
        let grow = |lo: f64, hi: f64| (lo.floor() - half) as i64..(hi.floor() + half + 2.0) as i64;
        (grow(lo.0, hi.0), grow(lo.1, hi.1))
    }
}

/// The source points of consecutive pixels of an output row, in fixed point: one addition per
/// axis and pixel (see `footprint_f32.rs` on why not floats).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Walk {
    x: Fixed,
    y: Fixed,
    step: (Fixed, Fixed),
}

impl Walk {
    /// The current point's pixel and nearest phase along each axis ([`Fixed::locate`]); then
    /// moves on to the next column.
    #[inline(always)]
    pub(crate) fn next_point(&mut self) -> ((i64, usize), (i64, usize)) {
        let point = (self.x.locate(), self.y.locate());
        (self.x, self.y) = (self.x.advance(self.step.0), self.y.advance(self.step.1));
        point
    }
}
