//! The fixed-point 2-D footprint of `rotate` (`warp_fixed.rs` there): at each listed point of a
//! patch, `Σ_i wx_i Σ_j wy_j · pixel(x0 + i, y0 + j)` over `N × N` working pixels, in `i32`
//! sums of `i16` samples and weights, as a portable reference and, where the CPU has AVX-512
//! (the same features as [`super::kernel`]'s), as the vector form in
//! [`super::avx512_footprint`].
//!
//! **Columns first, rounded once between.** Each of the `N` columns under a footprint is
//! summed with the vertical weights in `i32`, rounded half up to `i16` (`(Σ + 2^13) >> 14`, as
//! resize's passes store), then the column sums with the horizontal weights, rounded the same
//! way. With every axis's weights summing to exactly `2^14`, a constant patch comes back exactly.
//! Sums cannot overflow: samples lie in `0..=2^14` and the weights' absolute sum is below 1.3
//! of `2^14` for every filter the footprint takes, so a column sum stays within `±2^29` and
//! its rounded value within `i16`.
//!
//! **Pairs of rows.** `vpdpwssd` multiplies pairs of neighbouring 16-bit samples by a pair of
//! weights; interleaving two rows of the patch (one `vpunpck` each half) makes the pairs, so one
//! instruction applies two vertical taps to four pixels. (Storing the patch pre-interleaved
//! instead doubles it and costs more in the scalar fill than the shuffles do here.)

use super::avx512_footprint;
pub(crate) use super::avx512_footprint::prefetch;
use super::kernel::vectorised;
use super::patch::{LANES, MAX_TAPS, OUTSIDE, Pixels, Spot, Weights, fits};
use super::table::SHIFT;

/// The `N`-tap footprints at `spots` of `patch` into `out` (one per spot, the lanes in the
/// patch's units of `2^14`), with `table`'s weights, composited over `background` by the last
/// lane, the coverage: `v + (2^14 − coverage) · background / 2^14`, coverage clamped to
/// `0..=2^14`, and every lane then clamped to `0..=2^14` (the encoding table's range).
///
/// # Panics
///
/// If `N` is not 2, 4, 6 or 8, if the lengths differ, or if a footprint would read outside
/// the patch (its last row starts at `at + (N − 1) · width` and is read for [`READS`](super::patch::READS) pixels)
/// or a phase is outside `table`.
pub(crate) fn footprints<const N: usize>(
    patch: Pixels<'_>,
    table: &[Weights],
    spots: &[Spot],
    background: [i32; LANES],
    out: &mut [[i32; LANES]],
) {
    assert!(
        N.is_multiple_of(2) && (2..=MAX_TAPS).contains(&N),
        "2 to 8 taps in pairs"
    );
    assert_eq!(spots.len(), out.len(), "one output per spot");
    // Each form checks the bounds once (the vector form must, before its unchecked loads).
    if vectorised() {
        avx512_footprint::footprints::<N>(patch, table, spots, background, out);
    } else {
        assert!(fits::<N>(patch, table, spots), "{OUTSIDE}");
        footprints_reference::<N>(patch, table, spots, background, out);
    }
}

/// `Σ` rounded half up to the `2^14` grid; the column sums keep the low 16 bits, as the vector
/// form's packing does (the bound in the module docs keeps them in range).
fn round(sum: i32) -> i32 {
    (sum + (1 << (SHIFT - 1))) >> SHIFT
}

fn footprints_reference<const N: usize>(
    patch: Pixels<'_>,
    table: &[Weights],
    spots: &[Spot],
    background: [i32; LANES],
    out: &mut [[i32; LANES]],
) {
    for (spot, out) in spots.iter().zip(out) {
        let (wx, wy) = (
            &table[usize::from(spot.phase_x)],
            &table[usize::from(spot.phase_y)],
        );
        let pixel = |i: usize, j: usize| &patch.pixels[spot.at as usize + j * patch.width + i];
        for (c, lane) in out.iter_mut().enumerate() {
            let mut sum = 0;
            for (i, &w) in wx[..N].iter().enumerate() {
                let column: i32 = (0..N)
                    .map(|j| i32::from(wy[j]) * i32::from(pixel(i, j)[c]))
                    .sum();
                sum += i32::from(w) * i32::from(round(column) as i16);
            }
            *lane = round(sum);
        }
        let one = 1 << SHIFT;
        let under = (one - out[LANES - 1]).clamp(0, one);
        for (lane, bg) in out.iter_mut().zip(background) {
            *lane = (*lane + round(under * bg)).clamp(0, one);
        }
    }
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng, rngs::StdRng};

    use super::*;
    use crate::resample::fixed::patch::READS;

    /// Seeded values in `lo..hi`.
    fn values(n: usize, seed: u64, lo: i32, hi: i32) -> Vec<i32> {
        let mut rng = StdRng::seed_from_u64(seed);
        (0..n).map(|_| rng.random_range(lo..hi)).collect()
    }

    /// Weights summing to `2^14` with negative lobes as large as Lanczos 4's, zero past `n`.
    fn table(n: usize, rows: usize, seed: u64) -> Vec<Weights> {
        let lobes = values(rows * n, seed, -1400, 1400);
        (0..rows)
            .map(|r| {
                let mut w = [0i16; MAX_TAPS];
                for k in 0..n {
                    w[k] = lobes[r * n + k] as i16;
                }
                let rest: i32 = w.iter().map(|&v| i32::from(v)).sum();
                w[n / 2 - 1] += ((1 << SHIFT) - rest) as i16;
                w
            })
            .collect()
    }

    fn check<const N: usize>(width: usize, height: usize) {
        let samples = values(width * height * LANES, N as u64 + 5, 0, (1 << SHIFT) + 1);
        let pixels: Vec<[i16; LANES]> = samples
            .chunks_exact(LANES)
            .map(|p| std::array::from_fn(|c| p[c] as i16))
            .collect();
        let patch = Pixels::new(&pixels, width);
        let table = table(N, 37, 11 + N as u64);
        let reach = (N - 1) * width + READS;
        let spots: Vec<Spot> = (0..width * height)
            .filter(|&at| at + reach <= width * height)
            .map(|at| Spot {
                at: at as u32,
                phase_x: (at * 7 % 37) as u16,
                phase_y: (at * 13 % 37) as u16,
            })
            .collect();
        assert!(spots.len() > width, "some spots");
        let mut fast = vec![[0; LANES]; spots.len()];
        let mut reference = fast.clone();
        let background = [5000, 100, 1 << SHIFT, 0];
        footprints::<N>(patch, &table, &spots, background, &mut fast);
        footprints_reference::<N>(patch, &table, &spots, background, &mut reference);
        assert_eq!(fast, reference, "{N} taps, width {width}");
    }

    #[test]
    fn vector_and_reference_forms_agree_bit_for_bit() {
        check::<2>(9, 4);
        check::<4>(9, 6);
        check::<6>(13, 9);
        check::<8>(17, 11);
        check::<6>(100, 12);
    }

    #[test]
    fn a_constant_patch_comes_back_exactly_and_a_ramp_is_interpolated() {
        let (width, height) = (12, 8);
        // Lanes: a constant 1234, a horizontal ramp 100·x, a vertical ramp 100·y, coverage 1.
        let pixels: Vec<[i16; LANES]> = (0..width * height)
            .map(|k| {
                [
                    1234,
                    100 * (k % width) as i16,
                    100 * (k / width) as i16,
                    1 << SHIFT,
                ]
            })
            .collect();
        // Half-way between taps 2 and 3 of six: symmetric weights.
        let half: Weights = [-400, 1600, 6992, 6992, 1600, -400, 0, 0];
        let at_zero: Weights = [0, 0, 1 << SHIFT, 0, 0, 0, 0, 0];
        let table = [half, at_zero];
        let spot = |phase_x, phase_y| Spot {
            at: (width + 1) as u32,
            phase_x,
            phase_y,
        };
        let mut out = [[0; LANES]; 2];
        let patch = Pixels::new(&pixels, width);
        footprints::<6>(
            patch,
            &table,
            &[spot(0, 1), spot(1, 0)],
            [9; LANES],
            &mut out,
        );
        // Top-left (1, 1): x between 3 and 4 at y 3, then x 3 at y between 3 and 4.
        assert_eq!(out[0], [1234, 350, 300, 1 << SHIFT]);
        assert_eq!(out[1], [1234, 300, 350, 1 << SHIFT]);
    }

    #[test]
    #[should_panic(expected = "inside the patch")]
    fn footprints_past_the_patch_are_refused() {
        let pixels = vec![[0i16; LANES]; 8 * 6];
        let spot = Spot {
            at: 1,
            ..Spot::default()
        };
        let mut out = [[0; LANES]];
        let table = [[0; MAX_TAPS]];
        footprints::<6>(
            Pixels::new(&pixels, 8),
            &table,
            &[spot],
            [0; LANES],
            &mut out,
        );
    }
}
