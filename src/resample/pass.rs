//! The two separable passes over premultiplied f32 pixels `[f32; C]`, written so the compiler
//! vectorises them on the baseline instruction set (SSE2 on x86-64, no `unsafe`, no intrinsics).
//!
//! * **Vertical**: an output row is `Σ w_k · row_k` over whole contiguous rows. The row is cut
//!   into chunks of [`LANES`] floats held in a fixed-size array (registers) while the taps are
//!   added, so the accumulator never goes to memory between taps.
//! * **Horizontal**: a row's taps are neighbouring pixels, too few channels for a vector. So the
//!   pass works on bands of `B` rows stored transposed, pixel by pixel (`[[f32; C]; B]` per
//!   column): a tap then multiplies a whole column of `B · C` contiguous floats, the same
//!   contiguous multiply-add as the vertical pass. Sources write straight into that layout
//!   ([`Rows::load`] takes a stride), so the transposition costs no extra copy.
//!
//! Both passes add the taps of an output in table order; with the weight tables' exact unit sum
//! ([`super::weights`]) the order does not matter for constancy anyway. Rayon runs bands (or rows)
//! in parallel; each task owns its output rows, so results never depend on the thread count.

use rayon::prelude::*;

use super::weights::AxisWeights;

/// Floats per chunk of the vertical pass: eight SSE registers of accumulators.
const LANES: usize = 32;

/// A source of rows of premultiplied f32 pixels.
pub(crate) trait Rows<const C: usize>: Sync {
    /// Pixels per row.
    fn width(&self) -> usize;
    /// Writes row `y`'s pixel `x` to `out[x * step]`.
    fn load(&self, y: usize, out: &mut [[f32; C]], step: usize);
}

/// Rows `first_row..first_row + data.len() / width` of an f32 image, premultiplied.
#[derive(Debug, Clone)]
pub(crate) struct Plane<const C: usize> {
    pub(crate) width: usize,
    pub(crate) first_row: usize,
    pub(crate) data: Vec<[f32; C]>,
}

impl<const C: usize> Plane<C> {
    /// A zeroed plane of `rows` rows starting at source row `first_row`.
    pub(crate) fn zeroed(width: usize, first_row: usize, rows: usize) -> Plane<C> {
        Plane {
            width,
            first_row,
            data: vec![[0.0; C]; width * rows],
        }
    }

    /// Source row `y` (which must be held).
    pub(crate) fn row(&self, y: usize) -> &[[f32; C]] {
        let start = (y - self.first_row) * self.width;
        &self.data[start..start + self.width]
    }

    /// Rows `range` of `source`, loaded in parallel.
    pub(crate) fn load(source: &impl Rows<C>, range: std::ops::Range<usize>) -> Plane<C> {
        let width = source.width();
        let mut plane = Plane::zeroed(width, range.start, range.len());
        plane
            .data
            .par_chunks_mut(width)
            .enumerate()
            .for_each(|(i, row)| source.load(range.start + i, row, 1));
        plane
    }
}

impl<const C: usize> Rows<C> for Plane<C> {
    fn width(&self) -> usize {
        self.width
    }

    fn load(&self, y: usize, out: &mut [[f32; C]], step: usize) {
        for (x, &px) in self.row(y).iter().enumerate() {
            out[x * step] = px;
        }
    }
}

/// Filters rows `first_row..` of `source` horizontally by `weights`, one output row per source
/// row; `store` turns each filtered row (`weights.dst_len()` pixels) into `stride` elements of
/// `out`.
pub(crate) fn horizontal<const C: usize, const B: usize, T: Send>(
    weights: &AxisWeights,
    source: &impl Rows<C>,
    first_row: usize,
    out: &mut [T],
    stride: usize,
    store: &(impl Fn(&[[f32; C]], &mut [T]) + Sync),
) {
    let (src_w, dst_w) = (weights.src_len(), weights.dst_len());
    debug_assert_eq!(source.width(), src_w);
    let scratch = || {
        (
            vec![[[0f32; C]; B]; src_w],
            vec![[[0f32; C]; B]; dst_w],
            vec![[0f32; C]; dst_w],
        )
    };
    out.par_chunks_mut(stride * B).enumerate().for_each_init(
        scratch,
        |(columns, filtered, row), (band, chunk)| {
            let rows = chunk.len() / stride;
            for r in 0..B {
                let slots = &mut columns.as_flattened_mut()[r..];
                if r < rows {
                    source.load(first_row + band * B + r, slots, B);
                } else {
                    (0..src_w).for_each(|x| slots[x * B] = [0.0; C]);
                }
            }
            for (o, taps) in weights.iter().enumerate() {
                let mut acc = [[0f32; C]; B];
                let columns = &columns[taps.first..taps.first + taps.weights.len()];
                for (&w, column) in taps.weights.iter().zip(columns) {
                    for (a, &v) in acc.as_flattened_mut().iter_mut().zip(column.as_flattened()) {
                        *a += w * v;
                    }
                }
                filtered[o] = acc;
            }
            for (r, out_row) in chunk.chunks_exact_mut(stride).enumerate() {
                for (px, column) in row.iter_mut().zip(filtered.iter()) {
                    *px = column[r];
                }
                store(row, out_row);
            }
        },
    );
}

/// Filters the rows of `input` vertically by `weights` (whose source rows `input` must hold);
/// `store` turns each output row into `stride` elements of `out`.
pub(crate) fn vertical<const C: usize, T: Send>(
    weights: &AxisWeights,
    input: &Plane<C>,
    out: &mut [T],
    stride: usize,
    store: &(impl Fn(&[[f32; C]], &mut [T]) + Sync),
) {
    let width = input.width;
    out.par_chunks_mut(stride).enumerate().for_each_init(
        || vec![[0f32; C]; width],
        |acc, (y, out_row)| {
            let taps = weights.taps(y);
            let rows: Vec<(f32, &[f32])> = (taps.first..)
                .zip(taps.weights)
                .map(|(i, &w)| (w, input.row(i).as_flattened()))
                .collect();
            weighted_sum(acc.as_flattened_mut(), &rows);
            store(acc, out_row);
        },
    );
}

/// `acc[i] = Σ_k w_k · row_k[i]`, taps added in order, in register-sized chunks.
fn weighted_sum(acc: &mut [f32], rows: &[(f32, &[f32])]) {
    let split = acc.len() - acc.len() % LANES;
    let (body, tail) = acc.split_at_mut(split);
    for (chunk, start) in body.chunks_exact_mut(LANES).zip((0..).step_by(LANES)) {
        let mut sum = [0f32; LANES];
        for &(w, row) in rows {
            let row: &[f32; LANES] = row[start..start + LANES].try_into().expect("a chunk");
            for (s, &v) in sum.iter_mut().zip(row) {
                *s += w * v;
            }
        }
        chunk.copy_from_slice(&sum);
    }
    for (i, a) in tail.iter_mut().enumerate() {
        let mut sum = 0f32;
        for &(w, row) in rows {
            sum += w * row[split + i];
        }
        *a = sum;
    }
}
