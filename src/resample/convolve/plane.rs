//! The source of a 2-D kernel: a whole image decoded into premultiplied working pixels.

use crate::resample::pass::Rows;

/// A whole image decoded into premultiplied working pixels, row by row.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Plane<const C: usize> {
    pub(crate) width: usize,
    pub(crate) height: usize,
    pub(crate) pixels: Vec<[f32; C]>,
}

impl<const C: usize> Plane<C> {
    /// Row `y`.
    pub(crate) fn row(&self, y: usize) -> &[[f32; C]] {
        &self.pixels[y * self.width..(y + 1) * self.width]
    }
}

impl<const C: usize> Rows<C> for Plane<C> {
    fn load(&self, y: usize, xs: std::ops::Range<usize>, out: &mut [[f32; C]]) {
        out.copy_from_slice(&self.row(y)[xs]);
    }
}
