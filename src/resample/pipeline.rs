//! How the passes are chained and parallelised: the order of the two passes, and tasks of
//! consecutive output rows that stream their rows through a [`Ring`] instead of an
//! intermediate image.
//!
//! * **One axis changes**: one pass, the source decoded on the fly (horizontal: a band at a time;
//!   vertical: into the ring).
//! * **Horizontal first**: each task filters the source rows its outputs need horizontally into
//!   the ring, a band at a time, and the vertical pass reads them from there.
//! * **Vertical first**: each task decodes source rows into the ring, computes `B` output rows of
//!   the vertical pass straight into a horizontal band, and filters that.
//!
//! Which order: both cost the same multiply-adds for a uniform scale, not when the axes scale
//! differently (100x4000 → 400x1000 is four times cheaper vertical-first). [`Order::cheaper`]
//! estimates both from the tables' tap counts.
//!
//! Tasks are contiguous runs of output rows, about four per thread so that a slow core does
//! not hold the others up; each repeats the few source rows it shares with its neighbour
//! (for a 4x Lanczos 3 shrink on two threads, 21 rows of 512: 4 %). Each output row is computed
//! by exactly one task in a fixed order, so results never depend on the thread count.

use rayon::prelude::*;

use super::pass::{Horizontal, Rows, vertical_row};
use super::ring::Ring;
use super::weights::AxisWeights;

/// The passes to run, with the weight tables of the axes that change.
#[derive(Debug)]
pub(crate) enum Passes {
    /// Only the width changes.
    Horizontal(AxisWeights),
    /// Only the height changes.
    Vertical(AxisWeights),
    /// Both change: the horizontal table, the vertical one, and the order.
    Both(AxisWeights, AxisWeights, Order),
}

/// Which pass runs first when both do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Order {
    HorizontalFirst,
    VerticalFirst,
}

/// The cost of copying one vertical result into a horizontal band, relative to a tap. A
/// horizontal tap and a vertical one cost the same here (the band makes both a contiguous
/// multiply-add): forcing each order on 4096² → 1024² and 1024² → 4096² Lanczos 3 RGB8 measured
/// horizontal-first 15 % faster both ways, which this term and the ring's smaller rows explain.
const TRANSPOSE: f64 = 1.0;

impl Order {
    /// The order with the lower estimated cost for tables `x` and `y`.
    pub(crate) fn cheaper(x: &AxisWeights, y: &AxisWeights) -> Order {
        let (src_w, dst_w) = (x.src_len() as f64, x.dst_len() as f64);
        let (rows, dst_h) = (y.used_range().len() as f64, y.dst_len() as f64);
        let (hx, vy) = (x.tap_count() as f64, y.tap_count() as f64);
        let h_first = rows * hx + vy * dst_w;
        let v_first = vy * src_w + dst_h * hx + dst_h * src_w * TRANSPOSE;
        if h_first <= v_first {
            Order::HorizontalFirst
        } else {
            Order::VerticalFirst
        }
    }
}

/// Runs `passes` over `source`, writing rows of `stride` samples into `out` through `store`.
pub(crate) fn run<S: Send, const C: usize, const B: usize>(
    passes: &Passes,
    source: &impl Rows<C>,
    out: &mut [S],
    stride: usize,
    store: &(impl Fn(&[[f32; C]], &mut [S]) + Sync),
) {
    match passes {
        Passes::Horizontal(x) => horizontal_only::<S, C, B>(x, source, out, stride, store),
        Passes::Vertical(y) => vertical_last::<S, C, B>(None, y, source, out, stride, store),
        Passes::Both(x, y, Order::HorizontalFirst) => {
            vertical_last::<S, C, B>(Some(x), y, source, out, stride, store);
        }
        Passes::Both(x, y, Order::VerticalFirst) => {
            vertical_first::<S, C, B>(x, y, source, out, stride, store);
        }
    }
}

/// Rows per task for `rows` output rows, a multiple of `multiple`.
pub(crate) fn task_rows(rows: usize, multiple: usize) -> usize {
    let tasks = 4 * rayon::current_num_threads();
    rows.div_ceil(tasks)
        .next_multiple_of(multiple)
        .max(multiple)
}

fn horizontal_only<S: Send, const C: usize, const B: usize>(
    x: &AxisWeights,
    source: &impl Rows<C>,
    out: &mut [S],
    stride: usize,
    store: &(impl Fn(&[[f32; C]], &mut [S]) + Sync),
) {
    let task = task_rows(out.len() / stride, B);
    out.par_chunks_mut(task * stride)
        .enumerate()
        .for_each(|(t, chunk)| {
            let mut h = Horizontal::<C, B>::new(x);
            let mut rows = vec![[0f32; C]; B * x.dst_len()];
            for (b, band) in chunk.chunks_mut(B * stride).enumerate() {
                let y0 = t * task + b * B;
                let n = band.len() / stride;
                h.load(source, y0..y0 + n);
                h.filter();
                h.rows(n, &mut rows);
                for (row, out_row) in rows
                    .chunks_exact(x.dst_len())
                    .zip(band.chunks_exact_mut(stride))
                {
                    store(row, out_row);
                }
            }
        });
}

/// The vertical pass last, its rows produced into the ring by the horizontal pass (`x`) or by
/// decoding the source (no `x`: the width does not change).
fn vertical_last<S: Send, const C: usize, const B: usize>(
    x: Option<&AxisWeights>,
    y: &AxisWeights,
    source: &impl Rows<C>,
    out: &mut [S],
    stride: usize,
    store: &(impl Fn(&[[f32; C]], &mut [S]) + Sync),
) {
    let width = stride / C;
    let task = task_rows(y.dst_len(), 1);
    out.par_chunks_mut(task * stride)
        .enumerate()
        .for_each(|(t, chunk)| {
            let outputs = t * task..t * task + chunk.len() / stride;
            let mut ring = Ring::new(y, outputs.clone(), width, 1, B, [0f32; C]);
            let mut h = x.map(Horizontal::<C, B>::new);
            let mut acc = vec![[0f32; C]; width];
            let mut rows = vec![[0f32; C]; x.map_or(0, |_| B * width)];
            for (o, out_row) in outputs.zip(chunk.chunks_exact_mut(stride)) {
                while let Some(band) = ring.next_band(o..o + 1, B) {
                    match h.as_mut() {
                        Some(h) => {
                            h.load(source, band.clone().map(|j| ring.source_row(j)));
                            h.filter();
                            h.rows(band.len(), &mut rows);
                            for (row, j) in rows.chunks_exact(width).zip(band.clone()) {
                                ring.slot_mut(j).copy_from_slice(row);
                            }
                        }
                        None => {
                            for j in band.clone() {
                                let r = ring.source_row(j);
                                source.load(r, 0..width, ring.slot_mut(j));
                            }
                        }
                    }
                    ring.mark_ready(band.end);
                }
                vertical_row(y.taps(o), |r| ring.row(r), &mut acc);
                store(&acc, out_row);
            }
        });
}

/// The vertical pass first over decoded source rows in the ring, `B` output rows at a time
/// straight into a horizontal band.
fn vertical_first<S: Send, const C: usize, const B: usize>(
    x: &AxisWeights,
    y: &AxisWeights,
    source: &impl Rows<C>,
    out: &mut [S],
    stride: usize,
    store: &(impl Fn(&[[f32; C]], &mut [S]) + Sync),
) {
    let src_w = x.src_len();
    let task = task_rows(y.dst_len(), B);
    out.par_chunks_mut(task * stride)
        .enumerate()
        .for_each(|(t, chunk)| {
            let first = t * task;
            let mut ring = Ring::new(
                y,
                first..first + chunk.len() / stride,
                src_w,
                B,
                B,
                [0f32; C],
            );
            let mut h = Horizontal::<C, B>::new(x);
            let mut acc = vec![[0f32; C]; src_w];
            let mut rows = vec![[0f32; C]; B * x.dst_len()];
            for (b, band) in chunk.chunks_mut(B * stride).enumerate() {
                let o0 = first + b * B;
                let n = band.len() / stride;
                while let Some(rows) = ring.next_band(o0..o0 + n, B) {
                    for j in rows.clone() {
                        let r = ring.source_row(j);
                        source.load(r, 0..src_w, ring.slot_mut(j));
                    }
                    ring.mark_ready(rows.end);
                }
                for r in 0..n {
                    vertical_row(y.taps(o0 + r), |i| ring.row(i), &mut acc);
                    h.set_row(r, &acc);
                }
                h.filter();
                h.rows(n, &mut rows);
                for (row, out_row) in rows
                    .chunks_exact(x.dst_len())
                    .zip(band.chunks_exact_mut(stride))
                {
                    store(row, out_row);
                }
            }
        });
}
