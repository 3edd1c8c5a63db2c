//! The two separable passes over premultiplied f32 pixels `[f32; C]`, written so the compiler
//! vectorises them on the baseline instruction set (SSE2 on x86-64, no `unsafe`, no intrinsics).
//!
//! * **Vertical** ([`vertical_row`]): an output row is `Σ w_k · row_k` over whole contiguous
//!   rows. The row is cut into chunks of [`LANES`] floats held in a fixed-size array (registers)
//!   while the taps are added, so the accumulator never goes to memory between taps.
//! * **Horizontal** ([`Horizontal`]): a row's taps are neighbouring pixels, too few channels for
//!   a vector. So the pass filters bands of `B` rows stored transposed, pixel by pixel
//!   (`[[f32; C]; B]` per column): a tap then multiplies a whole column of `B · C` contiguous
//!   floats, the same contiguous multiply-add as the vertical pass. Rows are decoded a block of
//!   pixels at a time and spread into that layout while the block's columns are in L1 cache.
//!
//! Both add the taps of an output in table order; with the weight tables' exact unit sum
//! ([`super::weights`]) a constant stays constant whatever the order.

use std::ops::Range;

use multiversion::multiversion;

use super::weights::{AxisWeights, Taps};

/// Floats per chunk of the vertical pass: eight SSE registers of accumulators.
const LANES: usize = 32;

/// A source of rows of premultiplied f32 pixels.
pub(crate) trait Rows<const C: usize>: Sync {
    /// Writes pixels `xs` of row `y` to `out` (`xs.len()` pixels).
    fn load(&self, y: usize, xs: Range<usize>, out: &mut [[f32; C]]);
}

/// Pixels per column block when loading a band: decoded contiguously into a scratch row, then
/// spread into the block's columns, which for all `B` rows (6 KiB for RGB) stay in the L1 cache.
const BLOCK: usize = 64;

/// The horizontal filter of one axis table, with the scratch for one band of `B` rows.
#[derive(Debug)]
pub(crate) struct Horizontal<'w, const C: usize, const B: usize> {
    weights: &'w AxisWeights,
    /// The band's source pixels, transposed: `columns[x][r]` is pixel `x` of band row `r`.
    columns: Vec<[[f32; C]; B]>,
    /// The filtered band, transposed the same way.
    filtered: Vec<[[f32; C]; B]>,
    /// One block of one row, decoded.
    block: Vec<[f32; C]>,
}

impl<'w, const C: usize, const B: usize> Horizontal<'w, C, B> {
    /// Scratch for filtering rows by `weights`.
    pub(crate) fn new(weights: &'w AxisWeights) -> Self {
        Horizontal {
            weights,
            columns: vec![[[0.0; C]; B]; weights.src_len()],
            filtered: vec![[[0.0; C]; B]; weights.dst_len()],
            block: vec![[0.0; C]; BLOCK],
        }
    }

    /// Loads source rows `ys` (at most `B`) of `source` into the band. Rows of a short band
    /// that are not loaded hold stale values; their results are never read.
    pub(crate) fn load(&mut self, source: &impl Rows<C>, ys: impl Iterator<Item = usize> + Clone) {
        let width = self.columns.len();
        for x0 in (0..width).step_by(BLOCK) {
            let xs = x0..(x0 + BLOCK).min(width);
            let block = &mut self.block[..xs.len()];
            for (r, y) in ys.clone().enumerate() {
                source.load(y, xs.clone(), block);
                spread(block, &mut self.columns[xs.clone()], r);
            }
        }
    }

    /// Sets band row `r` to `row` (`weights.src_len()` pixels).
    pub(crate) fn set_row(&mut self, r: usize, row: &[[f32; C]]) {
        spread(row, &mut self.columns, r);
    }

    /// Filters the loaded band.
    pub(crate) fn filter(&mut self) {
        filter_band(self.weights, &self.columns, &mut self.filtered);
    }

    /// The first `n` filtered band rows into `out`, one after another (`weights.dst_len()`
    /// pixels each): the filtered columns are read once, in order.
    pub(crate) fn rows(&self, n: usize, out: &mut [[f32; C]]) {
        let width = self.filtered.len();
        for (o, column) in self.filtered.iter().enumerate() {
            for (r, &px) in column[..n].iter().enumerate() {
                out[r * width + o] = px;
            }
        }
    }
}

/// One output row of the vertical pass: `acc = Σ w_k · row(first + k)` over the non-zero taps
/// (`row` need only hold the rows with a non-zero weight).
pub(crate) fn vertical_row<'r, const C: usize>(
    taps: Taps<'_>,
    row: impl Fn(usize) -> &'r [[f32; C]],
    acc: &mut [[f32; C]],
) {
    let rows: Vec<(f32, &[f32])> = (taps.first..)
        .zip(taps.weights)
        .filter(|&(_, &w)| w != 0.0)
        .map(|(i, &w)| (w, row(i).as_flattened()))
        .collect();
    weighted_sum(acc.as_flattened_mut(), &rows);
}

/// Pixel `x` of `row` into slot `r` of column `x`.
#[multiversion(targets(
    "x86_64+avx512f+avx512bw+avx512vl+avx512dq+avx2+fma+bmi1+bmi2",
    "x86_64+avx2+fma+bmi1+bmi2",
))]
fn spread<const C: usize, const B: usize>(
    row: &[[f32; C]],
    columns: &mut [[[f32; C]; B]],
    r: usize,
) {
    for (column, &px) in columns.iter_mut().zip(row) {
        column[r] = px;
    }
}

/// One band through the horizontal table: `filtered[o] = Σ_k w_k · columns[first_o + k]`.
#[multiversion(targets(
    "x86_64+avx512f+avx512bw+avx512vl+avx512dq+avx2+fma+bmi1+bmi2",
    "x86_64+avx2+fma+bmi1+bmi2",
))]
fn filter_band<const C: usize, const B: usize>(
    weights: &AxisWeights,
    columns: &[[[f32; C]; B]],
    filtered: &mut [[[f32; C]; B]],
) {
    for (out, taps) in filtered.iter_mut().zip(weights.iter()) {
        let columns = &columns[taps.first..taps.first + taps.weights.len()];
        let mut acc = [[0f32; C]; B];
        for (&w, column) in taps.weights.iter().zip(columns) {
            for (a, &v) in acc.as_flattened_mut().iter_mut().zip(column.as_flattened()) {
                *a += w * v;
            }
        }
        *out = acc;
    }
}

/// `acc[i] = Σ_k w_k · row_k[i]`, taps added in order, in register-sized chunks.
#[multiversion(targets(
    "x86_64+avx512f+avx512bw+avx512vl+avx512dq+avx2+fma+bmi1+bmi2",
    "x86_64+avx2+fma+bmi1+bmi2",
))]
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
