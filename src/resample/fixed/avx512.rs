//! The vector forms of `kernel.rs`'s loops, with AVX-512 intrinsics: with its sibling
//! `avx512_footprint.rs`, one of the few files allowed `unsafe` code (the list is in
//! `src/lib.rs`; as tiny-skia keeps its own in `wide/`).
//!
//! Why intrinsics: the speed of this path is two instructions LLVM does not reach from scalar
//! code, `vpdpwssd` (a multiply of 16-bit pairs added into 32-bit lanes: 32 taps per
//! instruction) and the 16/8-bit permutes `vpermw`/`vpermi2b`.
//!
//! Safety rests on two things, both local to each function: the public wrappers run the
//! `#[target_feature]` bodies only after [`available`] saw the features, and every load and
//! store is bounded by slice lengths asserted at the top (or masked to the slice's end).
//! `kernel.rs`'s tests compare every function with its portable reference.

#![allow(unsafe_code)]

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;
use std::ops::Range;

use super::table::{DecodeTable, ENCODE_PAD, Horizontal, LEVEL_SHIFT, PAD, SHIFT};

/// Whether the CPU has what these forms use.
pub(super) fn available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        is_x86_feature_detected!("avx512f")
            && is_x86_feature_detected!("avx512bw")
            && is_x86_feature_detected!("avx512vl")
            && is_x86_feature_detected!("avx512vnni")
            && is_x86_feature_detected!("avx512vbmi")
    }
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// `kernel::decode`; only called when [`available`].
pub(super) fn decode(table: &DecodeTable, src: &[u8], out: &mut [i16]) {
    assert!(available() && src.len() == out.len());
    #[cfg(target_arch = "x86_64")]
    // SAFETY: the features were checked; lengths are equal (asserted).
    unsafe {
        decode_avx512(table, src, out)
    }
}

/// `kernel::encode`; only called when [`available`].
pub(super) fn encode(table: &[u8], src: &[i16], out: &mut [u8]) {
    assert!(available() && src.len() == out.len() && table.len() > ENCODE_PAD);
    #[cfg(target_arch = "x86_64")]
    // SAFETY: the features were checked; lengths are equal and the table padded (asserted).
    unsafe {
        encode_avx512(table, src, out)
    }
}

/// `kernel::Vertical::apply` on taps packed in pairs; only called when [`available`].
pub(super) fn vertical(pairs: &[(i32, &[i16], &[i16])], out: &mut [i16], cols: Range<usize>) {
    check_vertical(pairs, out, &cols);
    #[cfg(target_arch = "x86_64")]
    // SAFETY: the features were checked; every row and `out` cover `cols` (asserted).
    unsafe {
        vertical_avx512(pairs, &mut out[cols.start..cols.end], cols.start)
    }
}

/// The vertical pass over rows of stored levels (`u8` `kernel::Tap`); only called
/// when [`available`].
pub(super) fn vertical_levels(pairs: &[(i32, &[u8], &[u8])], out: &mut [i16], cols: Range<usize>) {
    check_vertical(pairs, out, &cols);
    #[cfg(target_arch = "x86_64")]
    // SAFETY: the features were checked; every row and `out` cover `cols` (asserted).
    unsafe {
        vertical_levels_avx512(pairs, &mut out[cols.start..cols.end], cols.start)
    }
}

/// What the vertical forms' safety rests on: the features, and `out` and every row covering
/// `cols`.
fn check_vertical<T>(pairs: &[(i32, &[T], &[T])], out: &[i16], cols: &Range<usize>) {
    assert!(available());
    assert!(cols.end <= out.len());
    assert!(
        pairs
            .iter()
            .all(|(_, a, b)| a.len() >= cols.end && b.len() >= cols.end)
    );
}

/// [`Horizontal::filter_rows`]; only called when [`available`].
pub(super) fn horizontal<const C: usize, const R: usize>(
    h: &Horizontal<C>,
    src: [&[i16]; R],
    out: [&mut [i16]; R],
) {
    assert!(available());
    assert!(
        src.iter()
            .all(|row| row.len() >= h.axis().src_len() * C + PAD)
    );
    assert!(out.iter().all(|row| row.len() == h.axis().dst_len() * C));
    #[cfg(target_arch = "x86_64")]
    // SAFETY: the features were checked; a group's load starts at a pixel inside a row and
    // reads 32 samples, which the padding covers (asserted).
    unsafe {
        horizontal_avx512(h, src, out)
    }
}

/// How far ahead of the bytes it decodes [`decode_avx512`] prefetches.
#[cfg(target_arch = "x86_64")]
const PREFETCH: usize = 2048;

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bw,avx512vbmi")]
unsafe fn decode_avx512(table: &DecodeTable, src: &[u8], out: &mut [i16]) {
    // SAFETY (all loads and stores below): `x + 64 <= n` bounds every access; the byte planes
    // are 256 bytes, read 64 at a time.
    unsafe {
        let planes = |plane: &[u8; 256]| -> [__m512i; 4] {
            std::array::from_fn(|r| _mm512_loadu_si512(plane.as_ptr().add(64 * r).cast()))
        };
        let (lo, hi) = (planes(&table.low), planes(&table.high));
        let first = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11);
        let second = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
        let n = src.len();
        let mut x = 0;
        while x + 64 <= n {
            // The source comes from memory, and the hardware prefetcher restarts at every 4 KiB
            // page: ask for the bytes `PREFETCH` ahead (past the row's end, the next row's, which
            // is decoded next). A hint, which never faults: the address is only computed.
            _mm_prefetch::<_MM_HINT_T0>(src.as_ptr().wrapping_add(x + PREFETCH).cast());
            let v = _mm512_loadu_si512(src.as_ptr().add(x).cast());
            let top = _mm512_movepi8_mask(v);
            let pick = |t: &[__m512i; 4]| {
                let a = _mm512_permutex2var_epi8(t[0], v, t[1]);
                let b = _mm512_permutex2var_epi8(t[2], v, t[3]);
                _mm512_mask_blend_epi8(top, a, b)
            };
            let (l, h) = (pick(&lo), pick(&hi));
            let (w0, w1) = (_mm512_unpacklo_epi8(l, h), _mm512_unpackhi_epi8(l, h));
            let dst = out.as_mut_ptr().add(x);
            _mm512_storeu_si512(dst.cast(), _mm512_permutex2var_epi64(w0, first, w1));
            _mm512_storeu_si512(
                dst.add(32).cast(),
                _mm512_permutex2var_epi64(w0, second, w1),
            );
            x += 64;
        }
        for (o, &s) in out[x..].iter_mut().zip(&src[x..]) {
            *o = table.samples[usize::from(s)];
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bw,avx512vl")]
unsafe fn encode_avx512(table: &[u8], src: &[i16], out: &mut [u8]) {
    let top = _mm512_set1_epi32((table.len() - 1 - ENCODE_PAD) as i32);
    let zero = _mm512_setzero_si512();
    let n = src.len();
    // SAFETY (all loads and stores below): loads and stores are masked to the `left` samples
    // from `x < n`; the gather's indices are clamped to `0..=top`, and it reads 4 bytes from
    // each, which the table's padding covers.
    unsafe {
        let mut x = 0;
        while x < n {
            let left = n - x;
            let mask: __mmask16 = if left >= 16 { !0 } else { (1u16 << left) - 1 };
            let v = _mm512_cvtepi16_epi32(_mm256_maskz_loadu_epi16(mask, src.as_ptr().add(x)));
            let v = _mm512_min_epi32(_mm512_max_epi32(v, zero), top);
            let g = _mm512_mask_i32gather_epi32::<1>(zero, mask, v, table.as_ptr().cast());
            _mm_mask_storeu_epi8(
                out.as_mut_ptr().add(x).cast(),
                mask,
                _mm512_cvtepi32_epi8(g),
            );
            x += 16;
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bw,avx512vnni")]
unsafe fn vertical_avx512(pairs: &[(i32, &[i16], &[i16])], out: &mut [i16], start: usize) {
    let n = out.len();
    let round = _mm512_set1_epi32(1 << (SHIFT - 1));
    let pack = |lo: __m512i, hi: __m512i| {
        _mm512_packs_epi32(
            _mm512_srai_epi32::<{ SHIFT }>(lo),
            _mm512_srai_epi32::<{ SHIFT }>(hi),
        )
    };
    // SAFETY (all loads and stores below): full loads and stores stay below `x + 64 <= n` or
    // `x + 32 <= n`; the last chunk is masked to `n`; rows are read from `start`, and every row
    // is at least `start + n` long.
    unsafe {
        let mut x = 0;
        // 64 samples at a time: four independent accumulator chains.
        while x + 64 <= n {
            let (mut a0, mut a1, mut a2, mut a3) = (round, round, round, round);
            for &(w, r0, r1) in pairs {
                let w = _mm512_set1_epi32(w);
                let (p0, p1) = (r0.as_ptr().add(start + x), r1.as_ptr().add(start + x));
                let (u0, v0) = (_mm512_loadu_si512(p0.cast()), _mm512_loadu_si512(p1.cast()));
                let (u1, v1) = (
                    _mm512_loadu_si512(p0.add(32).cast()),
                    _mm512_loadu_si512(p1.add(32).cast()),
                );
                a0 = _mm512_dpwssd_epi32(a0, _mm512_unpacklo_epi16(u0, v0), w);
                a1 = _mm512_dpwssd_epi32(a1, _mm512_unpackhi_epi16(u0, v0), w);
                a2 = _mm512_dpwssd_epi32(a2, _mm512_unpacklo_epi16(u1, v1), w);
                a3 = _mm512_dpwssd_epi32(a3, _mm512_unpackhi_epi16(u1, v1), w);
            }
            let dst = out.as_mut_ptr().add(x);
            _mm512_storeu_si512(dst.cast(), pack(a0, a1));
            _mm512_storeu_si512(dst.add(32).cast(), pack(a2, a3));
            x += 64;
        }
        while x < n {
            let left = n - x;
            let mask: __mmask32 = if left >= 32 { !0 } else { (1u32 << left) - 1 };
            let (mut lo, mut hi) = (round, round);
            for &(w, r0, r1) in pairs {
                let w = _mm512_set1_epi32(w);
                let u = _mm512_maskz_loadu_epi16(mask, r0.as_ptr().add(start + x));
                let v = _mm512_maskz_loadu_epi16(mask, r1.as_ptr().add(start + x));
                lo = _mm512_dpwssd_epi32(lo, _mm512_unpacklo_epi16(u, v), w);
                hi = _mm512_dpwssd_epi32(hi, _mm512_unpackhi_epi16(u, v), w);
            }
            _mm512_mask_storeu_epi16(out.as_mut_ptr().add(x), mask, pack(lo, hi));
            x += 32;
        }
    }
}

/// 64 levels of two rows at a time: the bytes of the two rows interleaved (`vpunpck*bw`), then
/// widened with zeros into the 16-bit pairs `vpdpwssd` multiplies, six permutes per 64 samples
/// of a tap pair where decoded rows need four, but half the bytes to load and no decoding.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bw,avx512vnni")]
unsafe fn vertical_levels_avx512(pairs: &[(i32, &[u8], &[u8])], out: &mut [i16], start: usize) {
    const BITS: u32 = SHIFT - LEVEL_SHIFT;
    let n = out.len();
    let round = _mm512_set1_epi32(1 << (BITS - 1));
    let zero = _mm512_setzero_si512();
    let pack = |lo: __m512i, hi: __m512i| {
        _mm512_packs_epi32(
            _mm512_srai_epi32::<{ BITS }>(lo),
            _mm512_srai_epi32::<{ BITS }>(hi),
        )
    };
    // 128-bit lane `l` of `pack(a0, a1)` holds samples 16l..16l+8, of `pack(a2, a3)` the next 8.
    let first = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11);
    let second = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
    // SAFETY (all loads and stores below): every access is masked to the `left` samples from
    // `x < n`; rows are read from `start`, and every row is at least `start + n` long.
    unsafe {
        let mut x = 0;
        while x < n {
            let left = n - x;
            let mask: __mmask64 = if left >= 64 { !0 } else { (1u64 << left) - 1 };
            let mut a = [round; 4];
            for &(w, r0, r1) in pairs {
                let w = _mm512_set1_epi32(w);
                let u = _mm512_maskz_loadu_epi8(mask, r0.as_ptr().add(start + x).cast());
                let v = _mm512_maskz_loadu_epi8(mask, r1.as_ptr().add(start + x).cast());
                let (lo, hi) = (_mm512_unpacklo_epi8(u, v), _mm512_unpackhi_epi8(u, v));
                a[0] = _mm512_dpwssd_epi32(a[0], _mm512_unpacklo_epi8(lo, zero), w);
                a[1] = _mm512_dpwssd_epi32(a[1], _mm512_unpackhi_epi8(lo, zero), w);
                a[2] = _mm512_dpwssd_epi32(a[2], _mm512_unpacklo_epi8(hi, zero), w);
                a[3] = _mm512_dpwssd_epi32(a[3], _mm512_unpackhi_epi8(hi, zero), w);
            }
            let (p0, p1) = (pack(a[0], a[1]), pack(a[2], a[3]));
            let dst = out.as_mut_ptr().add(x);
            let low: __mmask32 = if left >= 32 { !0 } else { (1u32 << left) - 1 };
            _mm512_mask_storeu_epi16(dst, low, _mm512_permutex2var_epi64(p0, first, p1));
            if left > 32 {
                let high: __mmask32 = if left >= 64 {
                    !0
                } else {
                    (1u32 << (left - 32)) - 1
                };
                let v = _mm512_permutex2var_epi64(p0, second, p1);
                _mm512_mask_storeu_epi16(dst.add(32), high, v);
            }
            x += 64;
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bw,avx512vl,avx512vnni")]
unsafe fn horizontal_avx512<const C: usize, const R: usize>(
    h: &Horizontal<C>,
    src: [&[i16]; R],
    mut out: [&mut [i16]; R],
) {
    let taps = Horizontal::<C>::TAPS;
    // SAFETY (all loads and stores below): the permute and weight registers are 32-sample
    // arrays (the weights 64-byte aligned, output `o`'s the `groups[o]` of them); a group
    // starts at a pixel of a row (the table reads only inside it) and its 32 samples end
    // within the padding; the stores of four RGB outputs are masked to their 12 samples,
    // which `o + 4 <= dst_len` keeps inside each row of `out`.
    unsafe {
        let permute = _mm512_loadu_si512(h.permute.as_ptr().cast());
        let round = _mm_set1_epi32(1 << (SHIFT - 1));
        let sum = |src: &[i16], o: usize| {
            let first = h.first(o);
            let mut acc = _mm512_setzero_si512();
            for (g, w) in h.weights[h.groups[o].clone()].iter().enumerate() {
                let v = _mm512_loadu_si512(src.as_ptr().add((first + g * taps) * C).cast());
                let v = _mm512_permutexvar_epi16(permute, v);
                acc = _mm512_dpwssd_epi32(acc, v, _mm512_load_si512(w.0.as_ptr().cast()));
            }
            acc
        };
        let dst_len = h.axis().dst_len();
        let mut o = 0;
        if C == 3 {
            // Four outputs of every row at a time: 4·R independent accumulator chains (one
            // output alone waits on each multiply-add's latency), each weight register loaded
            // once for the R rows, and each row's four lane quadruples reduced together (six
            // 128-bit lane shuffles and three adds for four outputs, where one alone takes two
            // and two), stored as one masked store of 12 samples.
            let round = _mm512_set1_epi32(1 << (SHIFT - 1));
            // (R, G, B, unused) of four pixels → their 12 samples first.
            let rgb = _mm256_setr_epi16(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 3, 7, 11, 15);
            let w = h.weights.as_ptr();
            let rows = src.map(|row| row.as_ptr());
            while o + 4 <= dst_len {
                let outputs = [o, o + 1, o + 2, o + 3];
                let starts = outputs.map(|o| h.groups[o].start);
                let counts = outputs.map(|o| h.groups[o].len());
                let firsts = outputs.map(|o| h.first(o) * C);
                let shared = counts.into_iter().min().unwrap_or(0);
                let mut acc = [[_mm512_setzero_si512(); 4]; R];
                let group = |acc: &mut [[__m512i; 4]; R], k: usize, g: usize| {
                    let weights = _mm512_load_si512(w.add(starts[k] + g).cast());
                    for (a, row) in acc.iter_mut().zip(rows) {
                        let v = _mm512_loadu_si512(row.add(firsts[k] + g * taps * C).cast());
                        let v = _mm512_permutexvar_epi16(permute, v);
                        a[k] = _mm512_dpwssd_epi32(a[k], v, weights);
                    }
                };
                for g in 0..shared {
                    for k in 0..4 {
                        group(&mut acc, k, g);
                    }
                }
                for (k, &count) in counts.iter().enumerate() {
                    for g in shared..count {
                        group(&mut acc, k, g);
                    }
                }
                for ([a0, a1, a2, a3], row) in acc.into_iter().zip(out.iter_mut()) {
                    let pairs = |p: __m512i, q: __m512i| {
                        _mm512_add_epi32(
                            _mm512_shuffle_i64x2::<0x44>(p, q),
                            _mm512_shuffle_i64x2::<0xEE>(p, q),
                        )
                    };
                    let (s01, s23) = (pairs(a0, a1), pairs(a2, a3));
                    let total = _mm512_add_epi32(
                        _mm512_shuffle_i64x2::<0x88>(s01, s23),
                        _mm512_shuffle_i64x2::<0xDD>(s01, s23),
                    );
                    let r = _mm512_srai_epi32::<{ SHIFT }>(_mm512_add_epi32(total, round));
                    let v = _mm256_permutexvar_epi16(rgb, _mm512_cvtsepi32_epi16(r));
                    _mm256_mask_storeu_epi16(row.as_mut_ptr().add(o * C), 0x0fff, v);
                }
                o += 4;
            }
        }
        for (src, out) in src.into_iter().zip(out.iter_mut()) {
            for (o, px) in out.chunks_exact_mut(C).enumerate().skip(o) {
                let acc = sum(src, o);
                if C == 1 {
                    let sum = _mm512_reduce_add_epi32(acc);
                    let v = _mm_cvtsi128_si32(_mm_packs_epi32(
                        _mm_srai_epi32::<{ SHIFT as i32 }>(_mm_add_epi32(
                            _mm_cvtsi32_si128(sum),
                            round,
                        )),
                        round,
                    ));
                    px[0] = v as i16;
                } else {
                    // Lane quadruples (R, G, B, unused) of the four pairs, summed.
                    let quarter = sum_quarters(acc);
                    let r = _mm_srai_epi32::<{ SHIFT as i32 }>(_mm_add_epi32(quarter, round));
                    let bits = _mm_cvtsi128_si64(_mm_packs_epi32(r, r)) as u64;
                    for (c, v) in px.iter_mut().enumerate() {
                        *v = (bits >> (16 * c)) as i16;
                    }
                }
            }
        }
    }
}

/// The four 128-bit quarters of `acc` added lane by lane: per lane quadruple, the sum over the
/// four groups a 512-bit multiply-accumulate spread it across.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
pub(super) fn sum_quarters(acc: __m512i) -> __m128i {
    let half = _mm256_add_epi32(
        _mm512_castsi512_si256(acc),
        _mm512_extracti64x4_epi64::<1>(acc),
    );
    _mm_add_epi32(
        _mm256_castsi256_si128(half),
        _mm256_extracti128_si256::<1>(half),
    )
}
