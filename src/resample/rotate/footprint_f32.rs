//! The rotation's sampler: a 2-D filter footprint at an arbitrary point of a patch of
//! premultiplied f32 pixels, laid out in the *source* axes, so the separable kernel is a tensor product
//! `w(x)·w(y)` over the `N × N` pixels around the point (`N = 2·⌈support⌉`, at most
//! [`MAX_TAPS`]).
//!
//! **Phases, not per-pixel kernels.** The weights depend only on the fractional part of the
//! source position, so they are tabulated once for [`PHASES`] evenly spaced phases per axis, each
//! row normalised exactly by [`unit_sum`] (the N weights sum to 1.0 in f32 in any order). A
//! position is rounded to the nearest phase: at most `1 / (2·PHASES)` of a pixel off, 32 times
//! finer than OpenCV's 32 interpolation steps and far below what an 8- or 16-bit result shows.
//!
//! **Fixed-point positions.** Along an output row the source point advances by a constant step,
//! so positions are held as integers in units of `2^-32` pixel and stepped by one addition per
//! axis; the pixel is the integer part and the phase the next [`PHASE_BITS`] bits. (Float floors
//! and saturating float-to-integer casts cost more than the 16 multiply-adds of a cubic
//! footprint.) Rounding the step to `2^-32` moves the point by less than `10^-5` pixel over the
//! widest row an image can have here.
//!
//! **Row by row inside the footprint.** Each of the N rows under a footprint is combined with the
//! horizontal weights, then the row sums with the vertical ones (one table serves both axes, 24
//! KiB for Lanczos 3, so it stays in the first-level cache next to the patch): `N·N + N` multiply-adds of whole pixels, one vector operation each for 4-lane
//! pixels once the loops over the constant `N` and lane count are unrolled. (The callers keep
//! every lane of the result together: using three lanes one way and the fourth another makes the
//! compiler split the pixels into pairs and doubles the work.) Taps outside the image read
//! transparent black ([`clipped`]).

use super::super::filter::Filter;
use super::super::weights::{RawTaps, unit_sum};

/// The widest footprint, in taps per axis: Lanczos 4, or a Gaussian of sigma 1.
pub(crate) const MAX_TAPS: usize = 8;

/// Bits of phase: [`PHASES`] = 2^10 phases per source pixel.
pub(crate) const PHASE_BITS: u32 = 10;
/// Phases tabulated per source pixel.
pub(crate) const PHASES: usize = 1 << PHASE_BITS;
/// Fractional bits of a fixed-point position.
const FRACTION_BITS: u32 = 32;

/// Taps per axis for `filter`: `2·⌈support⌉`, which covers the support at every phase (the taps
/// with a non-zero weight are the pixels from `1 − N/2` to `N/2` relative to the pixel at or
/// before the point).
pub(crate) fn taps_per_axis(filter: Filter) -> usize {
    2 * (filter.support().ceil() as usize).max(1)
}

/// The normalised weights of one `N`-tap filter at every phase: the same table serves both axes.
#[derive(Debug, Clone)]
pub(crate) struct PhaseTable<const N: usize> {
    weights: Box<[[f32; N]; PHASES]>,
}

impl<const N: usize> PhaseTable<N> {
    /// The table of `filter` at scale 1 (rotation neither shrinks nor enlarges).
    ///
    /// # Panics
    ///
    /// If `N` is not [`taps_per_axis`] of the filter.
    pub(crate) fn new(filter: Filter) -> PhaseTable<N> {
        assert_eq!(
            taps_per_axis(filter),
            N,
            "the table's width is the filter's"
        );
        let first = 1 - (N / 2) as i64;
        let mut table = Vec::with_capacity(PHASES);
        for p in 0..PHASES {
            // Index space: pixel i's centre is at i, the point is at phase f past pixel 0.
            let f = p as f64 / PHASES as f64;
            let mut raw = [0.0; N];
            for (i, w) in RawTaps::new(filter, f + 0.5, 1.0) {
                match usize::try_from(i - first).ok().filter(|&k| k < N) {
                    Some(k) => raw[k] = w,
                    None => assert_eq!(w, 0.0, "only zero taps fall outside the window"),
                }
            }
            let weights = unit_sum(&raw).expect("every window has a positive sum");
            table.push(<[f32; N]>::try_from(weights).expect("N weights"));
        }
        PhaseTable {
            weights: table.into_boxed_slice().try_into().expect("PHASES rows"),
        }
    }

    /// The weights of phase `p` (any `p`; taken modulo [`PHASES`]).
    #[inline(always)]
    pub(crate) fn at(&self, p: usize) -> &[f32; N] {
        &self.weights[p % PHASES]
    }
}

/// A position along one axis in index space (pixel `i`'s centre at `i`), in fixed point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Fixed(i64);

impl Fixed {
    /// The fixed-point form of `t`, biased by half a phase so that truncating to a phase rounds
    /// to the nearest one.
    pub(crate) fn position(t: f64) -> Fixed {
        let half_phase = 1i64 << (FRACTION_BITS - PHASE_BITS - 1);
        Fixed(Fixed::step(t).0 + half_phase)
    }

    /// The fixed-point form of a step `dt` (no bias).
    pub(crate) fn step(dt: f64) -> Fixed {
        Fixed((dt * (1u64 << FRACTION_BITS) as f64).round() as i64)
    }

    /// Moved by `step`.
    #[inline(always)]
    pub(crate) fn advance(self, step: Fixed) -> Fixed {
        Fixed(self.0 + step.0)
    }

    /// The pixel at or before the point and the nearest phase (0 to `PHASES − 1`; a point within
    /// half a phase below a pixel centre is that pixel at phase 0).
    #[inline(always)]
    pub(crate) fn locate(self) -> (i64, usize) {
        let pixel = self.0 >> FRACTION_BITS;
        let phase = (self.0 >> (FRACTION_BITS - PHASE_BITS)) as usize % PHASES;
        (pixel, phase)
    }
}

/// `a·b + c`, fused into one instruction (and one rounding) when `FUSED`: the callers pass
/// whether the version of them being compiled targets FMA, where `f32::mul_add` is an
/// instruction rather than a slow library call.
#[inline(always)]
pub(crate) fn mul_add<const FUSED: bool>(a: f32, b: f32, c: f32) -> f32 {
    if FUSED { a.mul_add(b, c) } else { a * b + c }
}

/// The footprint whose top-left tap is pixel `(x0, y0)` of a patch `width` pixels wide, all
/// `N × N` pixels inside it: `Σ_j wy_j Σ_i wx_i · pixel(i, j)`, every step a whole-pixel
/// operation (one vector instruction for 4 lanes).
#[inline(always)]
pub(crate) fn inside<const C: usize, const N: usize, const FUSED: bool>(
    patch: &[[f32; C]],
    width: usize,
    (x0, y0): (usize, usize),
    wx: &[f32; N],
    wy: &[f32; N],
) -> [f32; C] {
    let mut out = [0f32; C];
    for (j, &w) in wy.iter().enumerate() {
        let start = (y0 + j) * width + x0;
        let row: &[[f32; C]; N] = patch[start..start + N].try_into().expect("N pixels");
        let mut sum = [0f32; C];
        for (px, &w) in row.iter().zip(wx) {
            for c in 0..C {
                sum[c] = mul_add::<FUSED>(w, px[c], sum[c]);
            }
        }
        for c in 0..C {
            out[c] = mul_add::<FUSED>(w, sum[c], out[c]);
        }
    }
    out
}

/// The footprint whose top-left tap is pixel `(x0, y0)` (possibly outside) of a
/// `width × height` patch when part of it is outside: taps outside read transparent black, so
/// the coverage lane sums only the kept weights.
#[inline(always)]
pub(crate) fn clipped<const C: usize, const N: usize, const FUSED: bool>(
    patch: &[[f32; C]],
    (width, height): (usize, usize),
    (x0, y0): (i64, i64),
    wx: &[f32; N],
    wy: &[f32; N],
) -> [f32; C] {
    let inside = |i: i64, len: usize| usize::try_from(i).ok().filter(|&i| i < len);
    let xs: [Option<usize>; N] = std::array::from_fn(|i| inside(x0 + i as i64, width));
    let mut out = [0f32; C];
    for (j, &w_row) in wy.iter().enumerate() {
        let Some(y) = inside(y0 + j as i64, height) else {
            continue;
        };
        let row = &patch[y * width..(y + 1) * width];
        let mut sum = [0f32; C];
        for (x, &w) in xs.iter().zip(wx) {
            if let Some(x) = *x {
                for c in 0..C {
                    sum[c] = mul_add::<FUSED>(w, row[x][c], sum[c]);
                }
            }
        }
        for c in 0..C {
            out[c] = mul_add::<FUSED>(w_row, sum[c], out[c]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tap_counts_cover_the_support_at_every_phase() {
        assert_eq!(taps_per_axis(Filter::Nearest), 2);
        assert_eq!(taps_per_axis(Filter::Triangle), 2);
        assert_eq!(taps_per_axis(Filter::CatmullRom), 4);
        assert_eq!(taps_per_axis(Filter::Lanczos3), 6);
        assert_eq!(taps_per_axis(Filter::Lanczos4), 8);
        // Building a table asserts that no non-zero tap falls outside the window.
        for filter in Filter::ALL {
            match taps_per_axis(filter) {
                2 => drop(PhaseTable::<2>::new(filter)),
                4 => drop(PhaseTable::<4>::new(filter)),
                6 => drop(PhaseTable::<6>::new(filter)),
                n => assert_eq!(n, MAX_TAPS, "{filter}"),
            }
        }
        drop(PhaseTable::<8>::new(Filter::Lanczos4));
    }

    #[test]
    fn phase_weights_sum_to_one_exactly_and_interpolate_at_phase_zero() {
        let t = PhaseTable::<6>::new(Filter::Lanczos3);
        for p in [0, 1, 333, 512, PHASES - 1] {
            assert_eq!(t.at(p).iter().sum::<f32>(), 1.0, "phase {p}");
            assert_eq!(t.at(p).iter().rev().sum::<f32>(), 1.0, "phase {p}");
        }
        // Phase 0 is the pixel itself: tap 2 of 6, the one at offset 0.
        assert_eq!(t.at(0), &[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
        // Halfway, the triangle is the average of the two pixels.
        let tri = PhaseTable::<2>::new(Filter::Triangle);
        assert_eq!(tri.at(PHASES / 2), &[0.5, 0.5]);
    }

    #[test]
    fn fixed_point_positions_round_to_the_nearest_phase() {
        let at = |t: f64| Fixed::position(t).locate();
        assert_eq!(at(2.25), (2, 256));
        assert_eq!(at(-0.75), (-1, 256));
        // Within half a phase below pixel 4: pixel 4, phase 0.
        assert_eq!(at(3.9999), (4, 0));
        assert_eq!(at(3.999), (3, 1023));
        // 4096 steps of 1/3 from 0.1 land on 1365.4333…: pixel 1365, phase 0.4333·1024 = 443.7.
        let step = Fixed::step(1.0 / 3.0);
        let mut p = Fixed::position(0.1);
        for _ in 0..4096 {
            p = p.advance(step);
        }
        assert_eq!(p.locate(), (1365, 444));
    }

    #[test]
    fn inside_and_clipped_footprints_agree_and_clipping_drops_outside_taps() {
        // A 6x6 patch of values x + 10 y with a coverage lane of 1: the triangle filter at phase
        // (0.25, 0.5) between pixels (2, 3) and (3, 4) gives 2.25 + 35 = 37.25 exactly.
        let patch: Vec<[f32; 2]> = (0..36)
            .map(|i| [(i % 6) as f32 + 10.0 * (i / 6) as f32, 1.0])
            .collect();
        let t = PhaseTable::<2>::new(Filter::Triangle);
        let (wx, wy) = (t.at(256), t.at(512));
        assert_eq!(
            inside::<2, 2, false>(&patch, 6, (2, 3), wx, wy),
            [37.25, 1.0]
        );
        assert_eq!(
            inside::<2, 2, true>(&patch, 6, (2, 3), wx, wy),
            [37.25, 1.0]
        );
        assert_eq!(
            clipped::<2, 2, false>(&patch, (6, 6), (2, 3), wx, wy),
            [37.25, 1.0]
        );
        // Straddling the left edge at x = -0.75: only pixel 0 is kept, weight 0.25.
        let v = clipped::<2, 2, true>(&patch, (6, 6), (-1, 3), wx, wy);
        assert_eq!(v, [0.25 * (0.5 * 30.0 + 0.5 * 40.0), 0.25]);
    }
}
