//! `footprint_i16.rs`'s loop with AVX-512 intrinsics, following [`super::avx512`]'s rules:
//! the wrapper runs the `#[target_feature]` body only after the features were seen
//! ([`super::kernel::vectorised`]) and asserts every bound the loads rely on first;
//! `footprint_i16.rs`'s tests compare it with the portable reference bit for bit.
//!
//! Per footprint and pair of rows: eight pixels of each row are loaded, interleaved sample by
//! sample (`vpunpcklwd`/`vpunpckhwd`: the even and the odd pixels), and one `vpdpwssd` each
//! applies the two vertical taps. The column sums are rounded and paired as pixels `(2k, 2k + 1)`
//! in each 32-bit lane by one shift and one blend, one more `vpdpwssd` applies the horizontal
//! weights (spread to that pairing by one `vpermw`), three additions reduce the four pairs, and
//! the background blend and clamp are six 128-bit operations.

#![allow(unsafe_code)]

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

#[cfg(target_arch = "x86_64")]
use super::avx512::sum_quarters;
use super::patch::{LANES, OUTSIDE, Pixels, Spot, Weights, fits};
#[cfg(target_arch = "x86_64")]
use super::table::SHIFT;

/// `footprint_i16::footprints`; only called when [`super::kernel::vectorised`].
pub(super) fn footprints<const N: usize>(
    patch: Pixels<'_>,
    table: &[Weights],
    spots: &[Spot],
    background: [i32; LANES],
    out: &mut [[i32; LANES]],
) {
    assert!(super::kernel::vectorised());
    assert_eq!(spots.len(), out.len());
    assert!(fits::<N>(patch, table, spots), "{OUTSIDE}");
    #[cfg(target_arch = "x86_64")]
    // SAFETY: the features were checked; every footprint's loads and every phase lie inside
    // the slices (asserted).
    unsafe {
        footprints_avx512::<N>(patch, table, spots, background, out)
    }
}

/// Asks the CPU to bring `bytes` into the second-level cache ahead of use: the callers read the
/// source in short row segments at scattered places, which the hardware prefetcher does not
/// foresee. A hint only; on other architectures nothing.
pub(crate) fn prefetch(bytes: &[u8]) {
    #[cfg(target_arch = "x86_64")]
    for line in bytes.chunks(64) {
        // SAFETY: a prefetch reads no memory architecturally and cannot fault; SSE is part of
        // x86_64.
        unsafe { _mm_prefetch::<_MM_HINT_T1>(line.as_ptr().cast()) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = bytes;
}

/// Word `j` of the horizontal weight register: 32-bit lane `j / 2` pairs pixel `2 (j / 8)`
/// (low half) with the next one (high half), as the column sums are paired.
const SPREAD: [i16; 32] = {
    let mut spread = [0i16; 32];
    let mut j = 0;
    while j < 32 {
        spread[j] = (2 * (j / 8) + j % 2) as i16;
        j += 1;
    }
    spread
};

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bw,avx512vnni")]
unsafe fn footprints_avx512<const N: usize>(
    patch: Pixels<'_>,
    table: &[Weights],
    spots: &[Spot],
    background: [i32; LANES],
    out: &mut [[i32; LANES]],
) {
    let base = patch.pixels().as_ptr().cast::<i16>();
    let stride = patch.width() * LANES;
    // SAFETY (all loads below): a footprint's row `j < N` starts at pixel `at + j · width` and
    // is read for 8 pixels (32 samples): inside the patch by `fits`. A table row is 8 samples,
    // read as 16 bytes or as its first `N / 2` pairs.
    unsafe {
        let spread = _mm512_loadu_si512(SPREAD.as_ptr().cast());
        let round = _mm512_set1_epi32(1 << (SHIFT - 1));
        let (zero, one) = (_mm_setzero_si128(), _mm_set1_epi32(1 << SHIFT));
        let background = _mm_loadu_si128(background.as_ptr().cast());
        for (spot, out) in spots.iter().zip(out) {
            let wx = table.as_ptr().add(usize::from(spot.phase_x));
            let wy = table.as_ptr().add(usize::from(spot.phase_y)).cast::<i32>();
            let first = base.add(spot.at as usize * LANES);
            // 32-bit lane (k, c): channel c of pixel 2k (even) and 2k + 1 (odd).
            let (mut even, mut odd) = (_mm512_setzero_si512(), _mm512_setzero_si512());
            for m in 0..N / 2 {
                let w = _mm512_set1_epi32(wy.add(m).read_unaligned());
                let upper = _mm512_loadu_si512(first.add(2 * m * stride).cast());
                let lower = _mm512_loadu_si512(first.add((2 * m + 1) * stride).cast());
                even = _mm512_dpwssd_epi32(even, _mm512_unpacklo_epi16(upper, lower), w);
                odd = _mm512_dpwssd_epi32(odd, _mm512_unpackhi_epi16(upper, lower), w);
            }
            // Rounded column sums: pixel 2k in the low half of lane (k, c), pixel 2k + 1 (the
            // bits 14..29 of its sum, shifted up) in the high half.
            let even = _mm512_srai_epi32::<{ SHIFT }>(_mm512_add_epi32(even, round));
            let odd = _mm512_slli_epi32::<{ 16 - SHIFT }>(_mm512_add_epi32(odd, round));
            let columns = _mm512_mask_blend_epi16(0xAAAA_AAAA, even, odd);
            let wx = _mm512_castsi128_si512(_mm_loadu_si128(wx.cast()));
            let acc = _mm512_dpwssd_epi32(
                _mm512_setzero_si512(),
                columns,
                _mm512_permutexvar_epi16(spread, wx),
            );
            let quarter = sum_quarters(acc);
            let half = _mm512_castsi512_si128(round);
            let lanes = _mm_srai_epi32::<{ SHIFT as i32 }>(_mm_add_epi32(quarter, half));
            // Over the background by the coverage (lane 3), then clamped.
            let coverage = _mm_shuffle_epi32::<0xFF>(lanes);
            let under = _mm_min_epi32(_mm_max_epi32(_mm_sub_epi32(one, coverage), zero), one);
            let fill = _mm_srai_epi32::<{ SHIFT as i32 }>(_mm_add_epi32(
                _mm_mullo_epi32(under, background),
                half,
            ));
            let lanes = _mm_min_epi32(_mm_max_epi32(_mm_add_epi32(lanes, fill), zero), one);
            _mm_storeu_si128(out.as_mut_ptr().cast(), lanes);
        }
    }
}
