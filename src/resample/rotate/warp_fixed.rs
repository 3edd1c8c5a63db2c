//! `rotate`'s fixed-point path for 8-bit grey and RGB images onto an opaque background (the
//! photo default, [`Precision::Fixed`](super::super::resize::Precision::Fixed)): the same footprint as
//! `warp.rs`, with `i16` samples and weights and `i32` sums ([`footprint_i16`]).
//!
//! Why a second path: the f32 one spends most of its time in conversions — decoding each patch
//! to four floats a pixel and encoding each output through a float curve — and its footprint
//! is `N² + N` multiply-adds of one 4-lane pixel each. Here a patch pixel is decoded by one
//! table lookup per sample into 14-bit integers ([`Codec8`], resize's tables), a pair of
//! vertical taps of four pixels is one instruction, and the output is one table lookup per
//! sample. The cost in accuracy is stated and tested (`a_photo_stays_within_a_level_of_f32`):
//! outputs differ from the f32 path's by at most one level.
//!
//! Scope: images with alpha, 16-bit and float images, and transparent or translucent
//! backgrounds (where the output's colour is divided by its coverage, which 14 bits cannot
//! resolve near the rim) go through f32.
//!
//! Patches are as in `warp.rs` but in positions rather than source pixels: a patch may extend
//! past the source, and what lies outside is transparent black (all lanes zero), so every
//! footprint reads inside its patch and the rim needs no clipped variant. The coverage lane is
//! `2^14` inside the source; filtered, it says how much of the output pixel the source covers,
//! and the rest is the background: `out = s + (2^14 − coverage) · background / 2^14`.

use std::ops::Range;

use image::{DynamicImage, ImageBuffer, Luma, Pixel, Rgb};
use rayon::prelude::*;

use super::super::filter::Filter;
use super::super::fixed::footprint_i16;
use super::super::fixed::patch::{LANES, MAX_TAPS, Pixels, READS, Spot, Weights};
use super::super::fixed::{Codec8, ONE, decode, quantize};
use super::super::transfer::Colorspace;
use super::canvas::Background;
use super::footprint_f32::{PHASES, PhaseTable, taps_per_axis};
use super::plan::Plan;
use super::warp::{BAND, BLOCK};

/// Rotates `img` along `plan` in fixed point, if it suits: 8-bit grey or RGB, onto an opaque
/// `background` (see the module docs). `None` for everything else.
pub(crate) fn warp(
    img: &DynamicImage,
    plan: &Plan,
    filter: Filter,
    background: Background,
    colorspace: Colorspace,
) -> Option<DynamicImage> {
    if !background.is_opaque() {
        return None;
    }
    let codec = Codec8::get(colorspace);
    Some(match img {
        DynamicImage::ImageLuma8(b) => DynamicImage::ImageLuma8(image::<Luma<u8>>(
            plan,
            by_taps::<1>(b.as_raw(), b.dimensions(), plan, filter, background, codec),
        )),
        DynamicImage::ImageRgb8(b) => DynamicImage::ImageRgb8(image::<Rgb<u8>>(
            plan,
            by_taps::<3>(b.as_raw(), b.dimensions(), plan, filter, background, codec),
        )),
        _ => return None,
    })
}

/// The output image of the plan's size from its samples.
fn image<Q: Pixel<Subpixel = u8>>(plan: &Plan, raw: Vec<u8>) -> ImageBuffer<Q, Vec<u8>> {
    let (w, h) = plan.size;
    ImageBuffer::from_raw(w as u32, h as u32, raw).expect("sized by the plan")
}

/// The phases of an `N`-tap filter as fixed-point weights, zero past `N`: each row the f32
/// table's (which sums to exactly 1) quantised to sum to exactly `2^14`.
fn phase_weights<const N: usize>(filter: Filter) -> Vec<Weights> {
    let table = PhaseTable::<N>::new(filter);
    (0..PHASES)
        .map(|p| {
            let mut w = [0; MAX_TAPS];
            w[..N].copy_from_slice(&quantize(table.at(p)));
            w
        })
        .collect()
}

/// [`Job::run`] for the filter's width.
fn by_taps<const C: usize>(
    samples: &[u8],
    (width, height): (u32, u32),
    plan: &Plan,
    filter: Filter,
    background: Background,
    codec: &'static Codec8,
) -> Vec<u8> {
    let rgba = background.rgba();
    let job = Job::<C> {
        plan,
        samples,
        src: (width as usize, height as usize),
        codec,
        background: std::array::from_fn(|c| {
            let level = codec.decode.samples[usize::from(rgba[c])];
            if c < C { i32::from(level) } else { 0 }
        }),
        stored: std::array::from_fn(|c| rgba[c]),
    };
    match taps_per_axis(filter) {
        2 => job.run::<2>(&phase_weights::<2>(filter)),
        4 => job.run::<4>(&phase_weights::<4>(filter)),
        6 => job.run::<6>(&phase_weights::<6>(filter)),
        _ => job.run::<8>(&phase_weights::<8>(filter)),
    }
}

/// One rotation of a `C`-channel 8-bit image.
struct Job<'a, const C: usize> {
    plan: &'a Plan,
    samples: &'a [u8],
    src: (usize, usize),
    codec: &'static Codec8,
    /// The background in working values, in the lanes of a working pixel (zero coverage).
    background: [i32; LANES],
    /// The background as stored samples.
    stored: [u8; C],
}

/// What one parallel task reuses from band to band.
#[derive(Debug, Default)]
struct Scratch {
    patch: Patch,
    spots: Vec<Spot>,
    sums: Vec<[i32; LANES]>,
}

impl<const C: usize> Job<'_, C> {
    /// Every output row, in parallel bands of [`BAND`] rows, each band block by block.
    fn run<const N: usize>(&self, table: &[Weights]) -> Vec<u8> {
        let (dst_w, dst_h) = self.plan.size;
        let stride = dst_w * C;
        let mut out = vec![0u8; stride * dst_h];
        out.par_chunks_mut(stride * BAND).enumerate().for_each_init(
            Scratch::default,
            |scratch, (b, chunk)| {
                let ys = b * BAND..b * BAND + chunk.len() / stride;
                let spans: Vec<Range<usize>> =
                    ys.clone().map(|y| self.plan.span(y, self.src, N)).collect();
                for (span, row) in spans.iter().zip(chunk.chunks_exact_mut(stride)) {
                    let (left, rest) = row.split_at_mut(span.start * C);
                    let right = &mut rest[span.len() * C..];
                    for px in left.chunks_exact_mut(C).chain(right.chunks_exact_mut(C)) {
                        px.copy_from_slice(&self.stored);
                    }
                }
                for start in (0..dst_w).step_by(BLOCK) {
                    let xs = start..(start + BLOCK).min(dst_w);
                    if spans.iter().all(|s| s.end <= xs.start || s.start >= xs.end) {
                        continue;
                    }
                    let (px, py) = self.plan.bounds(&xs, &ys, N);
                    scratch.patch.fill::<C>(self, px, py);
                    if xs.end < dst_w {
                        let next = xs.end..(xs.end + BLOCK).min(dst_w);
                        self.prefetch(self.plan.reach(&next, &ys, N, self.src));
                    }
                    for (r, (span, row)) in
                        spans.iter().zip(chunk.chunks_exact_mut(stride)).enumerate()
                    {
                        let cols = span.start.max(xs.start)..span.end.min(xs.end);
                        if !cols.is_empty() {
                            self.sample::<N>(scratch, table, ys.start + r, cols, row);
                        }
                    }
                }
            },
        );
        out
    }

    /// Starts loading the stored samples of source pixels `xs × ys` into the cache.
    fn prefetch(&self, (xs, ys): (Range<usize>, Range<usize>)) {
        for y in ys {
            let row = y * self.src.0;
            footprint_i16::prefetch(&self.samples[(row + xs.start) * C..(row + xs.end) * C]);
        }
    }

    /// Columns `cols` of output row `y` into `row` (its stored samples), from the patch.
    fn sample<const N: usize>(
        &self,
        scratch: &mut Scratch,
        table: &[Weights],
        y: usize,
        cols: Range<usize>,
        row: &mut [u8],
    ) {
        let Scratch { patch, spots, sums } = scratch;
        let mut walk = self.plan.walk(y, cols.start);
        let back = 1 - (N / 2) as i64;
        let (left, top) = patch.origin;
        spots.clear();
        spots.extend(cols.clone().map(|_| {
            let ((bx, phase_x), (by, phase_y)) = walk.next_point();
            // Inside the patch by `Plan::bounds` (`footprints` asserts it).
            let (x0, y0) = ((bx + back - left) as usize, (by + back - top) as usize);
            Spot {
                at: (y0 * patch.width + x0) as u32,
                phase_x: phase_x as u16,
                phase_y: phase_y as u16,
            }
        }));
        sums.resize(spots.len(), [0; LANES]);
        footprint_i16::footprints::<N>(patch.pixels(), table, spots, self.background, sums);
        let codec = self.codec;
        for (s, px) in sums
            .iter()
            .zip(row[cols.start * C..cols.end * C].chunks_exact_mut(C))
        {
            for c in 0..C {
                px[c] = codec.encode(s[c]);
            }
        }
    }
}

/// The working pixels one block of output reads, over a rectangle of positions that may extend
/// past the source (zero there), plus the [`READS`] pixels a footprint may read past the end.
#[derive(Debug, Default)]
struct Patch {
    /// The position of the patch's top left.
    origin: (i64, i64),
    /// Pixels per row.
    width: usize,
    pixels: Vec<[i16; LANES]>,
    /// One row's stored samples decoded, before they gain the coverage lane.
    row: Vec<i16>,
}

impl Patch {
    fn pixels(&self) -> Pixels<'_> {
        Pixels::new(&self.pixels, self.width)
    }

    /// Decode positions `xs × ys` of `job`'s source.
    fn fill<const C: usize>(&mut self, job: &Job<'_, C>, xs: Range<i64>, ys: Range<i64>) {
        let width = (xs.end - xs.start).max(0) as usize;
        let height = (ys.end - ys.start).max(0) as usize;
        self.origin = (xs.start, ys.start);
        self.width = width;
        self.pixels.clear();
        self.pixels.resize(width * height + READS, [0; LANES]);
        let (src_w, src_h) = (job.src.0 as i64, job.src.1 as i64);
        let inside = xs.start.max(0)..xs.end.min(src_w);
        if inside.is_empty() {
            return;
        }
        let skip = (inside.start - xs.start) as usize;
        let count = (inside.end - inside.start) as usize;
        self.row.resize(count * C, 0);
        let rows = ys.start.max(0)..ys.end.min(src_h);
        for y in rows {
            let at = (y as usize * job.src.0 + inside.start as usize) * C;
            decode(
                &job.codec.decode,
                &job.samples[at..at + count * C],
                &mut self.row,
            );
            let k = (y - ys.start) as usize * width + skip;
            for (o, px) in self.pixels[k..k + count]
                .iter_mut()
                .zip(self.row.chunks_exact(C))
            {
                o[..C].copy_from_slice(px);
                o[LANES - 1] = ONE as i16;
            }
        }
    }
}
