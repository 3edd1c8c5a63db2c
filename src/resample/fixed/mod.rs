//! `resize`'s fixed-point path for shrinking 8-bit grey and RGB images (no alpha): samples
//! as `i16` with 14 fraction bits, weights as `i16` summing to exactly `2^14`, sums in `i32`.
//!
//! Why a second path: the f32 one spends its time converting and spreading floats (a 4096² →
//! 1024² shrink is 2.3x slower than `fast_image_resize`'s 16-bit fixed point). Here a pair of
//! taps of 16 channels is one `vpdpwssd`, decoding is two byte permutes per 64 levels, and the
//! rows stay half the size. The error this costs is measured (the `lanczos3/float` row of
//! `toolkit tradeoff resize`, and tests): outputs differ from the f32 path's by at most a level.
//!
//! The data path is the float one's (`pipeline.rs`): tasks of consecutive output rows, rows
//! streaming through a [`Ring`], one order of passes chosen by an estimate of its cost. The
//! estimate differs: a vertical tap here costs a tenth of a horizontal one (the horizontal
//! pass reduces each output's register to its channels), so shrinking filters columns first.
//! Filtering the stored sRGB values, that first pass reads the source bytes themselves (their
//! working values are `level · 64`, a shift folded into the rounding): the 48 MiB of a 4096²
//! RGB source are read once from memory and never decoded or copied, as `fast_image_resize`
//! does; in linear light they are decoded once into the ring.
//!
//! The files import one way, lowest first: `table.rs` (the integer weights, the sample scales
//! and the layouts both forms of a loop read), `avx512.rs` (the vector forms), `kernel.rs` (the
//! portable loops and the choice between the two), `codec.rs` (the 8-bit conversions); and for
//! `rotate`'s footprint the same three levels, `patch.rs`, `avx512_footprint.rs`,
//! `footprint_i16.rs`.

mod avx512;
mod avx512_footprint;
mod codec;
pub(crate) mod footprint_i16;
mod kernel;
pub(crate) mod patch;
mod table;

use rayon::prelude::*;

use super::pipeline::{Passes, task_rows};
use super::ring::Ring;
use super::transfer::Colorspace;
use super::weights::AxisWeights;
pub(crate) use codec::Codec8;
use kernel::Vertical;
pub(crate) use kernel::decode;
use table::{FixedAxis, Horizontal, PAD};
pub(crate) use table::{ONE, quantize};

/// The most taps an output may have for the fixed-point path. Each weight is within `2^-14`
/// of its exact value, so an output's error is at most `taps · 2^-14` of full scale: 64 taps
/// (Lanczos 3 shrinking 10x, a box 64x) keep that within one level. Wider tables (a 10000:1
/// shrink has 60001 taps per output) go through f32.
const MAX_TAPS: usize = 64;

/// Whether `passes` suit the fixed-point path: no axis enlarges, and no kernel is wider than
/// [`MAX_TAPS`]. Enlarging spends its time storing the many output samples, which this path
/// encodes through a table one at a time: measured on 1024² → 4096² RGB8 Lanczos 3 (whole
/// command, one thread), it was no faster than f32 (0.25–0.35 s against 0.22–0.33 s), while
/// shrinking 4096² → 1024² took 0.13–0.15 s against 0.17–0.18 s.
pub(crate) fn suits(passes: &Passes) -> bool {
    let narrow = |t: &AxisWeights| {
        t.dst_len() <= t.src_len() && t.iter().all(|taps| taps.weights.len() <= MAX_TAPS)
    };
    match passes {
        Passes::Horizontal(x) | Passes::Vertical(x) => narrow(x),
        Passes::Both(x, y, _) => narrow(x) && narrow(y),
    }
}

/// Resizes `src`, `C`-channel rows (`C` = 1 or 3) of `src_w` pixels, as `passes` say, into
/// `out` (`dst_w · C` samples per row).
pub(crate) fn run<const C: usize>(
    passes: &Passes,
    colorspace: Colorspace,
    src: &[u8],
    src_w: usize,
    out: &mut [u8],
) {
    let job = Job::<C> {
        codec: Codec8::get(colorspace),
        src,
        src_w,
    };
    match passes {
        Passes::Horizontal(x) => job.horizontal_only(&Horizontal::new(FixedAxis::new(x)), out),
        Passes::Vertical(y) => job.vertical(None, y, out),
        Passes::Both(x, y, _) => {
            let h = Horizontal::new(FixedAxis::new(x));
            let fy = FixedAxis::new(y);
            if vertical_first(&h, &fy, src_w) {
                job.vertical_first(&h, y, &fy, out);
            } else {
                job.vertical(Some(&h), y, out);
            }
        }
    }
}

/// Whether filtering the columns first costs less: estimated vector operations, a horizontal
/// output costing three per register of taps plus eight to reduce and store it, a vertical tap
/// pair three per 32 samples.
fn vertical_first<const C: usize>(h: &Horizontal<C>, y: &FixedAxis, src_w: usize) -> bool {
    let x = h.axis();
    let per_row = (0..x.dst_len())
        .map(|o| 3.0 * h.groups[o].len() as f64 + 8.0)
        .sum::<f64>();
    let pairs = (0..y.dst_len())
        .map(|o| y.taps(o).1.iter().filter(|&&w| w != 0).count().div_ceil(2) as f64)
        .sum::<f64>();
    let vertical = |samples: usize| pairs * 3.0 * samples as f64 / 32.0;
    let h_first = y.src_len() as f64 * per_row + vertical(x.dst_len() * C);
    let v_first = vertical(src_w * C) + y.dst_len() as f64 * per_row;
    v_first < h_first
}

/// The source and its conversions, shared by the tasks.
struct Job<'a, const C: usize> {
    codec: &'a Codec8,
    src: &'a [u8],
    src_w: usize,
}

/// Source rows produced ahead per step of a ring.
const BAND: usize = 4;

impl<const C: usize> Job<'_, C> {
    /// Source row `y` decoded into `out` (`src_w · C` samples, or more: the rest is untouched).
    fn decode(&self, y: usize, out: &mut [i16]) {
        let n = self.src_w * C;
        kernel::decode(
            &self.codec.decode,
            &self.src[y * n..(y + 1) * n],
            &mut out[..n],
        );
    }

    /// A zeroed row of `src_w` pixels plus the horizontal pass's padding.
    fn padded(&self) -> Vec<i16> {
        vec![0; self.src_w * C + PAD]
    }

    fn horizontal_only(&self, h: &Horizontal<C>, out: &mut [u8]) {
        let stride = h.axis().dst_len() * C;
        out.par_chunks_mut(stride).enumerate().for_each_init(
            || (self.padded(), vec![0; stride]),
            |(row, filtered), (y, out_row)| {
                self.decode(y, row);
                h.filter(row, filtered);
                self.codec.encode_row(filtered, out_row);
            },
        );
    }

    /// The vertical pass last, over source rows decoded (no `h`) or decoded and filtered by `h`
    /// into the ring.
    fn vertical(&self, h: Option<&Horizontal<C>>, y: &AxisWeights, out: &mut [u8]) {
        let fy = FixedAxis::new(y);
        let width = h.map_or(self.src_w, |h| h.axis().dst_len()) * C;
        let task = task_rows(y.dst_len(), 1);
        out.par_chunks_mut(task * width)
            .enumerate()
            .for_each(|(t, chunk)| {
                let outputs = t * task..t * task + chunk.len() / width;
                let mut ring = Ring::new(y, outputs.clone(), staggered(width), 1, BAND, 0i16);
                let mut row = self.padded();
                let mut acc = vec![0; width];
                for (o, out_row) in outputs.zip(chunk.chunks_exact_mut(width)) {
                    while let Some(band) = ring.next_band(o..o + 1, BAND) {
                        for j in band.clone() {
                            let r = ring.source_row(j);
                            match h {
                                Some(h) => {
                                    self.decode(r, &mut row);
                                    h.filter(&row, &mut ring.slot_mut(j)[..width]);
                                }
                                None => self.decode(r, ring.slot_mut(j)),
                            }
                        }
                        ring.mark_ready(band.end);
                    }
                    vertical_taps(&fy, o, &ring).apply(&mut acc, 0..width);
                    self.codec.encode_row(&acc, out_row);
                }
            });
    }

    /// The vertical pass first, [`GROUP`] output rows at a time column block by column block,
    /// each result then filtered by `h`. Its rows are the source's own when the working samples
    /// are the stored levels ([`Codec8::levels`]), decoded source rows in a ring otherwise.
    fn vertical_first(&self, h: &Horizontal<C>, y: &AxisWeights, fy: &FixedAxis, out: &mut [u8]) {
        let stride = h.axis().dst_len() * C;
        let width = self.src_w * C;
        let task = task_rows(y.dst_len(), 1);
        out.par_chunks_mut(task * stride)
            .enumerate()
            .for_each(|(t, chunk)| {
                let outputs = t * task..t * task + chunk.len() / stride;
                let mut ring = (!self.codec.levels)
                    .then(|| Ring::new(y, outputs.clone(), staggered(width), GROUP, BAND, 0i16));
                let mut columns: [Vec<i16>; GROUP] = std::array::from_fn(|_| self.padded());
                let mut filtered: [Vec<i16>; GROUP] = std::array::from_fn(|_| vec![0; stride]);
                for (g, rows) in chunk.chunks_mut(GROUP * stride).enumerate() {
                    let o0 = outputs.start + g * GROUP;
                    let group = o0..o0 + rows.len() / stride;
                    match ring.as_mut() {
                        Some(ring) => {
                            while let Some(band) = ring.next_band(group.clone(), BAND) {
                                for j in band.clone() {
                                    self.decode(ring.source_row(j), ring.slot_mut(j));
                                }
                                ring.mark_ready(band.end);
                            }
                            let ring = &*ring;
                            let sums: Vec<_> = group.map(|o| vertical_taps(fy, o, ring)).collect();
                            by_blocks(&sums, &mut columns, width);
                        }
                        None => {
                            let sums: Vec<_> = group.map(|o| self.level_taps(fy, o)).collect();
                            by_blocks(&sums, &mut columns, width);
                        }
                    }
                    let n = rows.len() / stride;
                    if n == GROUP {
                        h.filter_rows(
                            columns.each_ref().map(|c| &c[..]),
                            filtered.each_mut().map(|f| &mut f[..]),
                        );
                    } else {
                        for (column, out) in columns.iter().zip(&mut filtered).take(n) {
                            h.filter(column, out);
                        }
                    }
                    for (out, out_row) in filtered.iter().zip(rows.chunks_exact_mut(stride)) {
                        self.codec.encode_row(out, out_row);
                    }
                }
            });
    }

    /// The taps of output row `o` of the vertical table `y` over the source rows as stored.
    fn level_taps(&self, y: &FixedAxis, o: usize) -> Vertical<'_, u8> {
        let (first, w) = y.taps(o);
        let n = self.src_w * C;
        Vertical::new(w.iter().enumerate().map(move |(k, &w)| {
            let r = first + k;
            (
                w,
                if w == 0 {
                    &[][..]
                } else {
                    &self.src[r * n..(r + 1) * n]
                },
            )
        }))
    }
}

/// `sums` (one per output row of a group) into `columns`, [`BLOCK`] samples of `width` at a time.
fn by_blocks<T: kernel::Tap>(sums: &[Vertical<'_, T>], columns: &mut [Vec<i16>], width: usize) {
    for x0 in (0..width).step_by(BLOCK) {
        let cols = x0..(x0 + BLOCK).min(width);
        for (sum, column) in sums.iter().zip(columns.iter_mut()) {
            sum.apply(column, cols.clone());
        }
    }
}

/// Output rows the vertical-first pass computes together, and the samples per column block:
/// 4 rows of Lanczos 3 shrinking 4x read 37 source rows, 37 KiB per block of 512 samples,
/// which stay in the 48 KiB L1 cache while the next row reuses 21 of them.
const GROUP: usize = 4;
const BLOCK: usize = 512;

/// The length of a ring slot holding rows of `samples`: a little longer, so that slots do not
/// start a multiple of 4 KiB apart. At such strides (a 4096-pixel RGB row is 24 KiB) the same
/// columns of every row fall in one L1 cache set, and a vertical pass reading 25 of them
/// evicts its own rows.
fn staggered(samples: usize) -> usize {
    let slot = samples + 32;
    if (2 * slot).is_multiple_of(4096) {
        slot + 32
    } else {
        slot
    }
}

/// The taps of output row `o` of the vertical table `y`, over the rows in `ring`.
fn vertical_taps<'r>(y: &FixedAxis, o: usize, ring: &'r Ring<i16>) -> Vertical<'r, i16> {
    let (first, w) = y.taps(o);
    Vertical::new(
        w.iter()
            .enumerate()
            .map(move |(k, &w)| (w, if w == 0 { &[][..] } else { ring.row(first + k) })),
    )
}
