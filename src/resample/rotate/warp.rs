//! The filtered path of `rotate`: the source patches and the output rows, sampled in parallel for
//! each pixel layout.
//!
//! **Working pixels carry coverage.** Source pixels are decoded into premultiplied f32 pixels of
//! `P` lanes, the last one alpha: an image with alpha keeps its channels (`P = C`), an opaque one
//! gets a lane of 1.0 (`P = C + 1`: grey becomes 2 lanes, RGB 4, one SSE register). Filtered like
//! the colour, that lane is the coverage of the output pixel by the source, exactly 1 where the
//! footprint lies inside (each axis's weights sum to 1 exactly) and falling off across the rim,
//! so the background blend needs no separate bookkeeping.
//!
//! **Blocks and patches.** A rotated output row walks the source diagonally, a new cache line and
//! often a new page every pixel, which no prefetcher follows: sampled straight from a decoded
//! image, 30° on 4096² took 1.4 s, nearly all of it waiting for memory. So the output goes in
//! bands of [`BAND`] rows (the unit of parallel work), each band in blocks of [`BLOCK`] columns,
//! and each block first decodes the source rectangle its footprints reach (its *patch*) from the
//! stored samples, row segment by row segment, into a buffer that stays in the first-level cache.
//! The source is never held in f32 as a whole; neighbouring patches overlap by the footprint's
//! reach, so at 30° about 2.2 times the source is decoded in all.
//!
//! Each row is clipped to the columns whose footprint can touch the source ([`Plan::span`]); the
//! rest of the row is the background, encoded once and copied in. The background is composited
//! in the working space, `out = src + (1 − coverage)·background`, premultiplied, so the
//! antialiased rim blends into it as it would be seen. Coverage is clamped to [0, 1] for the blend
//! (Lanczos lobes overshoot it by a few percent at the rim), so where the footprint lies inside
//! the source the output is the filtered source alone.

use std::ops::Range;

use image::{DynamicImage, ImageBuffer, Pixel};
use multiversion::multiversion;
use multiversion::target::target_cfg_f;
use rayon::prelude::*;

use super::super::filter::Filter;
use super::super::transfer::{Codec, Colorspace, FloatCodec, IntCodec};
use super::canvas::Background;
use super::canvas::{FromByte, background_samples};
use super::footprint_f32::{PhaseTable, clipped, inside, mul_add, taps_per_axis};
use super::plan::Plan;

/// Output rows per parallel task, sampled together block by block.
pub(super) const BAND: usize = 64;
/// Output columns per block: a 64×64 block at 30° with Lanczos 3 reads a source patch of about
/// 95×95 pixels, 140 KiB of 4-lane floats, which stays in the second-level cache while the
/// footprint's rows pass through the first; larger blocks decode less overlap (2.2 times the
/// source at 30°, 2.6 for 32×32 blocks) but leave the cache.
pub(super) const BLOCK: usize = 64;

/// Rotate `img` along `plan` with `filter` (at most [`super::footprint_f32::MAX_TAPS`] taps), over
/// `background`. The output has the input's layout, plus alpha if the background is not opaque.
pub(crate) fn warp(
    img: &DynamicImage,
    plan: &Plan,
    filter: Filter,
    background: Background,
    colorspace: Colorspace,
) -> DynamicImage {
    use DynamicImage as I;
    let alpha = !background.is_opaque();
    let (c8, c16) = (
        IntCodec::<u8>::new(colorspace),
        IntCodec::<u16>::new(colorspace),
    );
    let cf = FloatCodec { colorspace };
    let job = Job {
        plan,
        filter,
        background,
        src: (img.width() as usize, img.height() as usize),
    };
    // Layout by layout: <sample, codec, stored channels C, working lanes P, output channels D>.
    match img {
        I::ImageLuma8(b) if alpha => I::ImageLumaA8(job.image(job.run::<_, _, 1, 2, 2>(b, &c8))),
        I::ImageLuma8(b) => I::ImageLuma8(job.image(job.run::<_, _, 1, 2, 1>(b, &c8))),
        I::ImageLumaA8(b) => I::ImageLumaA8(job.image(job.run::<_, _, 2, 2, 2>(b, &c8))),
        I::ImageRgb8(b) if alpha => I::ImageRgba8(job.image(job.run::<_, _, 3, 4, 4>(b, &c8))),
        I::ImageRgb8(b) => I::ImageRgb8(job.image(job.run::<_, _, 3, 4, 3>(b, &c8))),
        I::ImageRgba8(b) => I::ImageRgba8(job.image(job.run::<_, _, 4, 4, 4>(b, &c8))),
        I::ImageLuma16(b) if alpha => I::ImageLumaA16(job.image(job.run::<_, _, 1, 2, 2>(b, &c16))),
        I::ImageLuma16(b) => I::ImageLuma16(job.image(job.run::<_, _, 1, 2, 1>(b, &c16))),
        I::ImageLumaA16(b) => I::ImageLumaA16(job.image(job.run::<_, _, 2, 2, 2>(b, &c16))),
        I::ImageRgb16(b) if alpha => I::ImageRgba16(job.image(job.run::<_, _, 3, 4, 4>(b, &c16))),
        I::ImageRgb16(b) => I::ImageRgb16(job.image(job.run::<_, _, 3, 4, 3>(b, &c16))),
        I::ImageRgba16(b) => I::ImageRgba16(job.image(job.run::<_, _, 4, 4, 4>(b, &c16))),
        I::ImageRgb32F(b) if alpha => I::ImageRgba32F(job.image(job.run::<_, _, 3, 4, 4>(b, &cf))),
        I::ImageRgb32F(b) => I::ImageRgb32F(job.image(job.run::<_, _, 3, 4, 3>(b, &cf))),
        I::ImageRgba32F(b) => I::ImageRgba32F(job.image(job.run::<_, _, 4, 4, 4>(b, &cf))),
        // A layout added to `image` later: rotate it as float RGBA.
        other => {
            let rgba = other.to_rgba32f();
            I::ImageRgba32F(job.image(job.run::<_, _, 4, 4, 4>(&rgba, &cf)))
        }
    }
}

/// One rotation, before the layout is known.
#[derive(Debug, Clone, Copy)]
struct Job<'a> {
    plan: &'a Plan,
    filter: Filter,
    background: Background,
    src: (usize, usize),
}

/// What every row of one rotation shares.
struct Rows<'a, const P: usize, const N: usize> {
    plan: &'a Plan,
    src: (usize, usize),
    table: PhaseTable<N>,
    /// The background in working values, premultiplied, with its alpha in the last lane.
    background: [f32; P],
}

impl Job<'_> {
    /// The output image of the plan's size from its samples.
    fn image<Q: Pixel>(&self, raw: Vec<Q::Subpixel>) -> ImageBuffer<Q, Vec<Q::Subpixel>> {
        let (w, h) = self.plan.size;
        ImageBuffer::from_raw(w as u32, h as u32, raw).expect("sized by the plan")
    }

    /// Rotate the samples of a `C`-channel image through `P`-lane working pixels into a
    /// `D`-channel output.
    fn run<S, K, const C: usize, const P: usize, const D: usize>(
        &self,
        img: &ImageBuffer<impl Pixel<Subpixel = S>, Vec<S>>,
        codec: &K,
    ) -> Vec<S>
    where
        S: Copy + Default + Send + Sync + FromByte,
        K: Codec<S>,
    {
        match taps_per_axis(self.filter) {
            2 => self.run_taps::<S, K, C, P, D, 2>(img.as_raw(), codec),
            4 => self.run_taps::<S, K, C, P, D, 4>(img.as_raw(), codec),
            6 => self.run_taps::<S, K, C, P, D, 6>(img.as_raw(), codec),
            _ => self.run_taps::<S, K, C, P, D, 8>(img.as_raw(), codec),
        }
    }

    /// [`Job::run`] with an `N`-tap filter.
    fn run_taps<S, K, const C: usize, const P: usize, const D: usize, const N: usize>(
        &self,
        samples: &[S],
        codec: &K,
    ) -> Vec<S>
    where
        S: Copy + Default + Send + Sync + FromByte,
        K: Codec<S>,
    {
        let mut stored = [[0f32; D]];
        codec.load_row(&background_samples::<S>(self.background, D), &mut stored);
        let mut encoded = [S::default(); D];
        codec.store_row(&stored, &mut encoded);
        // An opaque output has an opaque background: its alpha lane is 1.
        let mut background = [1f32; P];
        background[..D].copy_from_slice(&stored[0]);
        let rows = Rows::<P, N> {
            plan: self.plan,
            src: self.src,
            table: PhaseTable::new(self.filter),
            background,
        };
        let (dst_w, dst_h) = self.plan.size;
        let mut out = vec![S::default(); dst_w * dst_h * D];
        let scratch = || {
            let band = vec![[0f32; P]; dst_w * BAND];
            (band, vec![[0f32; D]; dst_w], Patch::<C, P>::new())
        };
        out.par_chunks_mut(dst_w * D * BAND)
            .enumerate()
            .for_each_init(scratch, |(band, narrow, patch), (b, chunk)| {
                let ys = b * BAND..b * BAND + chunk.len() / (dst_w * D);
                let spans: Vec<Range<usize>> =
                    ys.clone().map(|y| self.plan.span(y, self.src, N)).collect();
                for start in (0..dst_w).step_by(BLOCK) {
                    let xs = start..(start + BLOCK).min(dst_w);
                    if spans.iter().all(|s| s.end <= xs.start || s.start >= xs.end) {
                        continue;
                    }
                    let (px, py) = self.plan.reach(&xs, &ys, N, self.src);
                    patch.fill(codec, (samples, self.src.0), px, py);
                    for (r, span) in spans.iter().enumerate() {
                        let cols = span.start.max(xs.start)..span.end.min(xs.end);
                        let row = &mut band[r * dst_w..(r + 1) * dst_w];
                        sample(&rows, patch, ys.start + r, cols, row);
                    }
                }
                for ((span, out_row), row) in spans
                    .iter()
                    .zip(chunk.chunks_exact_mut(dst_w * D))
                    .zip(band.chunks(dst_w))
                {
                    let (left, rest) = out_row.split_at_mut(span.start * D);
                    let (middle, right) = rest.split_at_mut(span.len() * D);
                    if D == P {
                        codec.store_row(&row[span.clone()], middle);
                    } else {
                        // Drop the alpha lane of an opaque output.
                        let narrow = &mut narrow[..span.len()];
                        for (n, px) in narrow.iter_mut().zip(&row[span.clone()]) {
                            n.copy_from_slice(&px[..D]);
                        }
                        codec.store_row(narrow, middle);
                    }
                    for px in left.chunks_exact_mut(D).chain(right.chunks_exact_mut(D)) {
                        px.copy_from_slice(&encoded);
                    }
                }
            });
        out
    }
}

/// The source pixels one block of output reads, decoded into `P`-lane working pixels (see the
/// module docs) from a `C`-channel image.
#[derive(Debug)]
struct Patch<const C: usize, const P: usize> {
    /// The source pixel at the patch's top left.
    origin: (usize, usize),
    /// Width and height in pixels.
    size: (usize, usize),
    pixels: Vec<[f32; P]>,
    /// One decoded row of an opaque image before it gains its coverage lane.
    row: Vec<[f32; C]>,
}

impl<const C: usize, const P: usize> Patch<C, P> {
    fn new() -> Patch<C, P> {
        Patch {
            origin: (0, 0),
            size: (0, 0),
            pixels: Vec::new(),
            row: Vec::new(),
        }
    }

    /// Decode `xs × ys` of the stored samples of an image `width` pixels wide.
    fn fill<S: Copy, K: Codec<S>>(
        &mut self,
        codec: &K,
        (samples, width): (&[S], usize),
        xs: Range<usize>,
        ys: Range<usize>,
    ) {
        self.origin = (xs.start, ys.start);
        self.size = (xs.len(), ys.len());
        self.pixels.resize(xs.len() * ys.len(), [0.0; P]);
        self.row.resize(xs.len(), [0.0; C]);
        if xs.is_empty() {
            return;
        }
        for (y, out) in ys.zip(self.pixels.chunks_exact_mut(xs.len())) {
            let stored = &samples[(y * width + xs.start) * C..(y * width + xs.end) * C];
            codec.load_row(stored, &mut self.row);
            for (o, px) in out.iter_mut().zip(&self.row) {
                *o = [1.0; P];
                o[..C].copy_from_slice(px);
            }
        }
    }
}

/// Samples columns `cols` of output row `y` into `row` (working values, composited over the
/// background), reading `patch`, which holds every source pixel they reach. Compiled for AVX2 and
/// AVX-512 too, chosen at run time (the footprint's multiply-adds become fused ones).
#[multiversion(targets(
    "x86_64+avx512f+avx512bw+avx512vl+avx512dq+avx2+fma",
    "x86_64+avx2+fma",
))]
fn sample<const C: usize, const P: usize, const N: usize>(
    rows: &Rows<P, N>,
    patch: &Patch<C, P>,
    y: usize,
    cols: Range<usize>,
    row: &mut [[f32; P]],
) {
    const FUSED: bool = target_cfg_f!(target_feature = "fma");
    if cols.is_empty() {
        return;
    }
    let (src_w, src_h) = rows.src;
    let plan = rows.plan;
    let mut walk = plan.walk(y, cols.start);
    let back = 1 - (N / 2) as i64;
    let (last_x, last_y) = (src_w as i64 - N as i64, src_h as i64 - N as i64);
    let (left, top) = (patch.origin.0 as i64, patch.origin.1 as i64);
    let pixels = &patch.pixels[..];
    for out in &mut row[cols] {
        let ((bx, px), (by, py)) = walk.next_point();
        let (x0, y0) = (bx + back, by + back);
        let (wx, wy) = (rows.table.at(px), rows.table.at(py));
        let s = if (0..=last_x).contains(&x0) && (0..=last_y).contains(&y0) {
            let at = ((x0 - left) as usize, (y0 - top) as usize);
            inside::<P, N, FUSED>(pixels, patch.size.0, at, wx, wy)
        } else {
            clipped::<P, N, FUSED>(pixels, patch.size, (x0 - left, y0 - top), wx, wy)
        };
        let under = (1.0 - s[P - 1]).clamp(0.0, 1.0);
        for c in 0..P {
            out[c] = mul_add::<FUSED>(under, rows.background[c], s[c]);
        }
    }
}
