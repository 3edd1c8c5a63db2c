//! Error diffusion sixteen rows at a time, with AVX-512 intrinsics: the vector form of
//! `diffusion.rs`'s loop for kernels that reach one column either side and one row down
//! (Floyd–Steinberg, its 3-tap form, Sierra Lite), palettes of up to
//! [`LANE_COLORS`] colours and no transparency. Its 16-lane nearest-colour query also serves
//! [`choose_row`]: plain nearest colour and the ordered methods' two-colour choice, sixteen
//! pixels at a time.
//!
//! Why: one row of error diffusion is a chain in which each pixel's colour choice waits for
//! the previous pixel's error, and a nearest-colour query is a few dependent table reads and,
//! in a cell with several candidates, an Oklab conversion; a thread doing one row at a time
//! spends most of its time waiting (BENCHMARKS.md). But row `y + 1` can work on pixel `x` as
//! soon as row `y` is past `x + 1`, so a band of 16 rows, each two columns behind the one
//! above, forms 16 independent chains: lane `k` diffuses row `y0 + k` at column `t − 2k` at
//! step `t`. The error a lane hands down reaches the lane below through a one-lane rotation
//! of the registers (a systolic array), and the band's last row hands its error to the next
//! band through a row buffer. Each lane runs the scalar loop's arithmetic in the same order
//! (the row above's three taps in scan order, then the pixel to the left, then the pixel's
//! own colour; the exact Oklab conversion of [`super::oklab::from_linear`]; ties to the lowest
//! index), so the indices are the scalar loop's, bit for bit (tested).
//!
//! Safety rests on two things, local to each function: [`diffuse`] runs the
//! `#[target_feature]` body only after [`available`] saw the features, and every gather's
//! indices are clamped or masked into their table (asserted lengths), every store bounded by
//! an asserted slice length.

#![allow(unsafe_code)]

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

use std::sync::atomic::{AtomicU32, AtomicUsize, Ordering};

use super::carry::{DAMPING, OVERSHOOT, wait_until};
use super::nearest::{AXIS_BITS, LANE_COLORS, LaneTables, NearestSearch};
use super::oklab::{INVERSE_CBRT_GUESS, TO_LAB, TO_LMS};
use super::space::{Pixels, Working};

/// Rows diffused together: the lanes of one register.
const LANES: usize = 16;
/// Columns each lane trails the one above it: row `y + 1` needs row `y`'s error up to `x + 1`.
const LAG: usize = 2;

/// Whether the CPU has what this form uses.
pub(crate) fn available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("avx512cd")
    }
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// The spaces whose map to the distance space the vector forms compute (Oklab of linear
/// light, and the two identities): the tests compare the forms in each.
#[cfg(test)]
pub(crate) const SPACES: [super::space::Space; 3] = {
    use super::space::{Colorspace, Distance, Space};
    [
        Space {
            colorspace: Colorspace::Linear,
            distance: Distance::Oklab,
        },
        Space {
            colorspace: Colorspace::Linear,
            distance: Distance::Linear,
        },
        Space {
            colorspace: Colorspace::Srgb,
            distance: Distance::Rgb,
        },
    ]
};

/// The tables of the vector forms, when the CPU, the image (opaque, small enough for 32-bit
/// gather offsets), the palette and the spaces allow them.
pub(crate) fn tables_for(work: &Working, search: &NearestSearch) -> Option<LaneTables> {
    let pixels = work.width * work.height;
    let fits = work.opaque.is_none() && (2..i32::MAX as usize / 4).contains(&pixels);
    if fits && available() {
        search.lane_tables()
    } else {
        None
    }
}

/// A kernel that reaches one column either side and one row down: the weights (scaled by the
/// strength) of the pixel to the right and of the three below it, left to right.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Taps {
    /// To the next pixel of the row.
    pub ahead: f32,
    /// To the pixels below-left, below and below-right.
    pub below: [f32; 3],
}

/// What the band loop reads besides the pixels.
struct Band<'a> {
    tables: &'a LaneTables,
    taps: Taps,
    /// Per colour, the squared error beyond which it is damped (padded with infinity).
    payback: [f32; LANE_COLORS],
    width: usize,
    height: usize,
}

/// Diffuse every row of the image whose pixels are `pixels` (`width × height`, all opaque)
/// into `out`, on `threads` threads: the same indices as `diffusion.rs`'s loop with
/// these taps, `payback` that loop's limits on large errors (per colour).
///
/// Bands run as a wavefront, band `b` on thread `b % threads`: a band works on step `t` once
/// the band above has handed down its last row's error up to column `t + 1`, and reports its
/// progress every [`BLOCK`] steps. Band `b` hands its error on in row buffer
/// `b % (threads + 1)`, which band `b + 1` reads; the next band to write that buffer runs on
/// `b + 1`'s thread after it.
///
/// Panics unless [`available`], or if the image is too large for 32-bit gather offsets.
pub(crate) fn diffuse(
    tables: &LaneTables,
    pixels: &Pixels,
    (width, height): (usize, usize),
    taps: Taps,
    payback: &[f32],
    threads: usize,
    out: &mut [u16],
) {
    assert!(available() && out.len() == width * height && payback.len() == tables.len);
    check(tables, pixels, width, height);
    let mut limits = [f32::INFINITY; LANE_COLORS];
    limits[..payback.len()].copy_from_slice(payback);
    let band = Band {
        tables,
        taps,
        payback: limits,
        width,
        height,
    };
    let bands = height.div_ceil(LANES);
    let threads = threads.clamp(1, bands);
    let error_row = || -> Vec<AtomicU32> { (0..3 * width).map(|_| AtomicU32::new(0)).collect() };
    let buffers: Vec<Vec<AtomicU32>> = (0..threads + 1).map(|_| error_row()).collect();
    let none = error_row();
    let progress: Vec<AtomicUsize> = (0..bands).map(|_| AtomicUsize::new(0)).collect();
    let mut mine: Vec<Vec<(usize, &mut [u16])>> = (0..threads).map(|_| Vec::new()).collect();
    for (b, rows) in out.chunks_mut(width * LANES).enumerate() {
        mine[b % threads].push((b, rows));
    }
    let run = |mine: Vec<(usize, &mut [u16])>| {
        let steps = width + LAG * (LANES - 1);
        let mut skew = vec![0u8; steps * LANES];
        for (b, rows) in mine {
            let flow = Flow {
                above: if b == 0 {
                    &none
                } else {
                    &buffers[(b - 1) % buffers.len()]
                },
                handed: &buffers[b % buffers.len()],
                ready: b.checked_sub(1).map(|a| &progress[a]),
                done: &progress[b],
            };
            #[cfg(target_arch = "x86_64")]
            // SAFETY: the features were checked; the lengths the gathers rely on are asserted
            // above and in `band_avx512`.
            unsafe {
                band_avx512(&band, pixels, b * LANES, &flow, &mut skew)
            };
            for (k, row) in rows.chunks_mut(width).enumerate() {
                for (x, o) in row.iter_mut().enumerate() {
                    *o = skew[(x + LAG * k) * LANES + k] as u16;
                }
            }
        }
    };
    if threads == 1 {
        run(mine.pop().expect("one thread's bands"));
    } else {
        std::thread::scope(|scope| {
            for bands in mine {
                scope.spawn(|| run(bands));
            }
        });
    }
}

/// Row `y` of an opaque `width × height` image into `out`, sixteen pixels at a time: each
/// pixel's nearest colour ([`super::nearest::NearestSearch::nearest`]), or, given a threshold
/// per pixel, the colour `choose` in `ordered.rs` picks at it. The same indices as those
/// functions (tested).
///
/// Panics unless [`available`], or if the image is too large for 32-bit gather offsets.
pub(crate) fn choose_row(
    tables: &LaneTables,
    pixels: &Pixels,
    (width, height, y): (usize, usize, usize),
    thresholds: Option<&[f32]>,
    out: &mut [u16],
) {
    assert!(available() && out.len() == width && y < height);
    assert!(thresholds.is_none_or(|t| t.len() == width));
    check(tables, pixels, width, height);
    #[cfg(target_arch = "x86_64")]
    // SAFETY: the features were checked; the lengths the gathers rely on are asserted.
    unsafe {
        row_avx512(tables, pixels, width * y, thresholds, out)
    }
}

/// What the gathers' safety rests on: the tables' lengths, and the pixels covering the image
/// within 32-bit offsets.
fn check(tables: &LaneTables, pixels: &Pixels, width: usize, height: usize) {
    assert!(width * height * 4 < i32::MAX as usize && width * height >= 2);
    assert!(tables.axis.len() == 1 << AXIS_BITS && tables.masks.len() == 1 << (3 * tables.shift));
    match pixels {
        Pixels::Levels { raw, step, .. } => assert!(raw.len() == width * height * step),
        Pixels::Converted(p) => assert!(p.len() == width * height),
    }
}

/// [`choose_row`] from pixel number `first` on.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512cd")]
fn row_avx512(
    t: &LaneTables,
    pixels: &Pixels,
    first: usize,
    thresholds: Option<&[f32]>,
    out: &mut [u16],
) {
    let lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    let w = t.colors.map(|c| halves(&c));
    let (zero, two) = (_mm512_setzero_ps(), _mm512_set1_ps(2.0));
    for (x0, out) in (0..).step_by(LANES).zip(out.chunks_mut(LANES)) {
        let n = out.len();
        let active: __mmask16 = if n == LANES { !0 } else { (1 << n) - 1 };
        let v = load(
            pixels,
            active,
            _mm512_add_epi32(_mm512_set1_epi32((first + x0) as i32), lane),
        );
        let a = nearest(t, v, active);
        let index = match thresholds {
            None => a,
            Some(thresholds) => {
                let mut at = [0.0; LANES];
                at[..n].copy_from_slice(&thresholds[x0..x0 + n]);
                // SAFETY: `at` holds 16 floats.
                let threshold = unsafe { _mm512_loadu_ps(at.as_ptr()) };
                // `choose`: the colour on the other side of `v` from `a`, and the share of the
                // way from `a` to it where `v` lies, against the threshold.
                let ca = w.map(|(lo, hi)| _mm512_permutex2var_ps(lo, a, hi));
                let on_a = (0..3).fold(active, |m, c| {
                    _mm512_mask_cmp_ps_mask::<_CMP_EQ_OQ>(m, v[c], ca[c])
                });
                let reflected = [0, 1, 2].map(|c| _mm512_sub_ps(_mm512_mul_ps(two, v[c]), ca[c]));
                let b = nearest(t, reflected, active & !on_a);
                let cb = w.map(|(lo, hi)| _mm512_permutex2var_ps(lo, b, hi));
                let d = [0, 1, 2].map(|c| _mm512_sub_ps(cb[c], ca[c]));
                let from_a = [0, 1, 2].map(|c| _mm512_sub_ps(v[c], ca[c]));
                let dot = |p: [__m512; 3], q: [__m512; 3]| {
                    _mm512_add_ps(
                        _mm512_add_ps(_mm512_mul_ps(p[0], q[0]), _mm512_mul_ps(p[1], q[1])),
                        _mm512_mul_ps(p[2], q[2]),
                    )
                };
                // `clamp(0, 1)` of a NaN (a colour listed twice) stays NaN and loses the
                // comparison; `max` makes it 0, which loses it too.
                let ratio = _mm512_min_ps(
                    _mm512_max_ps(_mm512_div_ps(dot(from_a, d), dot(d, d)), zero),
                    _mm512_set1_ps(1.0),
                );
                let take_b = _mm512_mask_cmp_ps_mask::<_CMP_GT_OQ>(
                    active & !on_a & _mm512_cmpneq_epi32_mask(a, b),
                    ratio,
                    threshold,
                );
                _mm512_mask_mov_epi32(a, take_b, b)
            }
        };
        let mut lanes = [0u16; LANES];
        // SAFETY: `lanes` holds 16 u16s.
        unsafe { _mm256_storeu_si256(lanes.as_mut_ptr().cast(), _mm512_cvtepi32_epi16(index)) };
        out.copy_from_slice(&lanes[..n]);
    }
}

/// Steps a band does between two reports of its progress to the band below.
const BLOCK: usize = 64;

/// How one band's error comes in and goes out: row buffers of three channels of `width` f32s
/// (as bits, channel-major), and the progress counters (steps done) of the band above and of
/// this one. Relaxed loads and stores of the buffers are ordered by the counters'
/// release/acquire.
struct Flow<'a> {
    above: &'a [AtomicU32],
    handed: &'a [AtomicU32],
    ready: Option<&'a AtomicUsize>,
    done: &'a AtomicUsize,
}

/// Rows `y0 .. y0 + 16` of the image: `flow.above` holds the error row `y0 − 1` handed down
/// (zero for the first band), `flow.handed` receives row `y0 + 15`'s, and `skew[t·16 + k]` the
/// index of lane `k` at step `t`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512cd")]
fn band_avx512(band: &Band, pixels: &Pixels, y0: usize, flow: &Flow, skew: &mut [u8]) {
    let (width, t) = (band.width, band.tables);
    let steps = width + LAG * (LANES - 1);
    assert!(skew.len() == steps * LANES);
    assert!(flow.above.len() == 3 * width && flow.handed.len() == 3 * width);
    let (above, handed) = (flow.above, flow.handed);
    let lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    // Lanes whose row is in the image.
    let rows = (band.height - y0).min(LANES);
    let in_image: __mmask16 = if rows == LANES { !0 } else { (1 << rows) - 1 };
    // Per lane, the pixel number of its step 0 (its column there is −2k).
    let start = _mm512_sub_epi32(
        _mm512_mullo_epi32(
            _mm512_add_epi32(_mm512_set1_epi32(y0 as i32), lane),
            _mm512_set1_epi32(width as i32),
        ),
        _mm512_slli_epi32::<1>(lane),
    );
    let lag = _mm512_slli_epi32::<1>(lane);
    let zero = _mm512_setzero_ps();
    let w = t.colors.map(|c| halves(&c));
    let pay = halves(&band.payback);
    let [ahead, b_left, b_mid, b_right] = [
        band.taps.ahead,
        band.taps.below[0],
        band.taps.below[1],
        band.taps.below[2],
    ]
    .map(|v| _mm512_set1_ps(v));
    let (low, high) = (_mm512_set1_ps(-OVERSHOOT), _mm512_set1_ps(1.0 + OVERSHOOT));
    let damping = _mm512_set1_ps(DAMPING);
    // The error handed down, by the step it was made at: `s1` the last step's, shifted down one
    // lane (lane 0 takes the row above the band), then the two before.
    let above_at = |x: usize| -> [f32; 3] {
        if x < width {
            [0, 1, 2].map(|c| f32::from_bits(above[c * width + x].load(Ordering::Relaxed)))
        } else {
            [0.0; 3]
        }
    };
    // Up to a block's last read of the row above, `above[step + BLOCK]`: made at its step
    // + 30.
    let wait = |step: usize| {
        if let Some(ready) = flow.ready {
            wait_until(ready, (step + BLOCK + 1 + LAG * (LANES - 1)).min(steps));
        }
    };
    wait(0);
    let first = above_at(0);
    let mut s1 = first.map(|v| _mm512_mask_mov_ps(zero, 1, _mm512_set1_ps(v)));
    let mut s2 = [zero; 3];
    let mut s3;
    let mut last = [zero; 3];
    for step in 0..steps {
        if step % BLOCK == 0 {
            if step > 0 {
                flow.done.store(step, Ordering::Release);
            }
            wait(step);
        }
        let x = _mm512_sub_epi32(_mm512_set1_epi32(step as i32), lag);
        let active = _mm512_mask_cmplt_epu32_mask(in_image, x, _mm512_set1_epi32(width as i32));
        let pixel = _mm512_add_epi32(start, _mm512_set1_epi32(step as i32));
        let p = load(pixels, active, pixel);
        // The row above's three taps for this lane's column, in scan order, then the left
        // pixel's: the scalar loop's order of additions.
        let next = above_at(step + 1);
        s3 = s2;
        s2 = s1;
        s1 = [0, 1, 2].map(|c| {
            _mm512_castsi512_ps(_mm512_alignr_epi32::<15>(
                _mm512_castps_si512(last[c]),
                _mm512_castps_si512(_mm512_set1_ps(next[c])),
            ))
        });
        let v = [0, 1, 2].map(|c| {
            let from_above = _mm512_add_ps(
                _mm512_add_ps(_mm512_mul_ps(s3[c], b_right), _mm512_mul_ps(s2[c], b_mid)),
                _mm512_mul_ps(s1[c], b_left),
            );
            let e = _mm512_add_ps(from_above, _mm512_mul_ps(last[c], ahead));
            _mm512_min_ps(_mm512_max_ps(_mm512_add_ps(p[c], e), low), high)
        });
        let index = nearest(t, v, active);
        // The error, damped where the palette cannot pay it back.
        let mut err =
            [0, 1, 2].map(|c| _mm512_sub_ps(v[c], _mm512_permutex2var_ps(w[c].0, index, w[c].1)));
        let size = dist2(err, [zero; 3]);
        let limit = _mm512_permutex2var_ps(pay.0, index, pay.1);
        let damp = _mm512_cmp_ps_mask::<_CMP_GT_OQ>(size, limit);
        err = err.map(|e| _mm512_maskz_mov_ps(active, _mm512_mask_mul_ps(e, damp, e, damping)));
        last = err;
        // The band's last row hands its error on to the next band.
        if let Some(x) = step.checked_sub(LAG * (LANES - 1)).filter(|&x| x < width) {
            let last_lane = _mm512_set1_epi32(LANES as i32 - 1);
            for (c, e) in err.into_iter().enumerate() {
                let e = _mm_cvtss_f32(_mm512_castps512_ps128(_mm512_permutexvar_ps(last_lane, e)));
                handed[c * width + x].store(e.to_bits(), Ordering::Relaxed);
            }
        }
        // SAFETY: `skew` holds `steps · LANES` bytes (asserted) and `step < steps`.
        unsafe {
            _mm_storeu_si128(
                skew.as_mut_ptr().add(step * LANES).cast(),
                _mm512_cvtepi32_epi8(index),
            )
        };
    }
    flow.done.store(steps, Ordering::Release);
}

/// The palette index nearest to each active lane's working-space colour `v` (clamped to the
/// unit cube), 0 in the others: [`super::nearest::NearestSearch::nearest`] lane by lane. The
/// cell's candidate mask, then, if any lane has several candidates, the exact ranking.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512cd")]
fn nearest(t: &LaneTables, v: [__m512; 3], active: __mmask16) -> __m512i {
    let zero = _mm512_setzero_ps();
    let (one, top) = (_mm512_set1_ps(1.0), _mm512_set1_ps(1.0 - 1e-7));
    let q = v.map(|c| _mm512_min_ps(_mm512_max_ps(c, zero), one));
    let at = q.map(|c| {
        let bits = _mm512_castps_si512(_mm512_add_ps(one, _mm512_min_ps(c, top)));
        let i = _mm512_and_si512(
            _mm512_srli_epi32::<{ 23 - AXIS_BITS }>(bits),
            _mm512_set1_epi32((1 << AXIS_BITS) - 1),
        );
        // SAFETY: `i` is masked to the table's length (asserted by the callers).
        unsafe { _mm512_i32gather_epi32::<4>(i, t.axis.as_ptr().cast()) }
    });
    let (shift, shift2) = (
        _mm_cvtsi32_si128(t.shift as i32),
        _mm_cvtsi32_si128(2 * t.shift as i32),
    );
    let cell = _mm512_and_si512(
        _mm512_or_si512(
            _mm512_or_si512(
                _mm512_sll_epi32(at[0], shift2),
                _mm512_sll_epi32(at[1], shift),
            ),
            at[2],
        ),
        _mm512_set1_epi32(((1u32 << (3 * t.shift)) - 1) as i32),
    );
    // SAFETY: `cell` is masked to the table's length (asserted by the callers); inactive lanes
    // read nothing and get colour 0's bit.
    let mask = unsafe {
        _mm512_mask_i32gather_epi32::<4>(
            _mm512_set1_epi32(1),
            active,
            cell,
            t.masks.as_ptr().cast(),
        )
    };
    let several = _mm512_test_epi32_mask(mask, _mm512_sub_epi32(mask, _mm512_set1_epi32(1)));
    let index = _mm512_sub_epi32(_mm512_set1_epi32(31), _mm512_lzcnt_epi32(mask));
    if several == 0 {
        return index;
    }
    let d = if t.oklab { oklab(q) } else { q };
    let mut union = _mm512_mask_reduce_or_epi32(several, mask) as u32;
    let mut best = _mm512_set1_ps(f32::INFINITY);
    let mut best_index = _mm512_setzero_si512();
    while union != 0 {
        let c = union.trailing_zeros() as usize;
        union &= union - 1;
        let d2 = dist2(d, [0, 1, 2].map(|a| _mm512_set1_ps(t.points[a][c])));
        let candidate = _mm512_mask_test_epi32_mask(several, mask, _mm512_set1_epi32(1 << c));
        let better = _mm512_mask_cmp_ps_mask::<_CMP_LT_OQ>(candidate, d2, best);
        best = _mm512_mask_mov_ps(best, better, d2);
        best_index = _mm512_mask_mov_epi32(best_index, better, _mm512_set1_epi32(c as i32));
    }
    _mm512_mask_mov_epi32(index, several, best_index)
}

/// A 32-entry table as the two registers `vpermt2ps` looks it up in.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn halves(table: &[f32; LANE_COLORS]) -> (__m512, __m512) {
    // SAFETY: both loads read 16 of the table's 32 entries.
    unsafe {
        (
            _mm512_loadu_ps(table.as_ptr()),
            _mm512_loadu_ps(table.as_ptr().add(16)),
        )
    }
}

/// The working-space colours of the pixels numbered `pixel` in the `active` lanes (0 in the
/// others).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn load(pixels: &Pixels, active: __mmask16, pixel: __m512i) -> [__m512; 3] {
    let zero = _mm512_setzero_ps();
    match *pixels {
        Pixels::Levels { raw, step, table } => {
            // Four bytes from the pixel's first, or from one byte before it for the last
            // pixel of the image (shifted back), so no lane reads past the end.
            let at = _mm512_mullo_epi32(pixel, _mm512_set1_epi32(step as i32));
            let top = _mm512_set1_epi32(raw.len() as i32 - 4);
            let from = _mm512_min_epi32(_mm512_max_epi32(at, _mm512_setzero_si512()), top);
            // SAFETY: `from` is clamped to `0..=len − 4`, so each lane's four bytes are inside
            // `raw` (the caller asserted `len ≥ 4` through the image's size).
            let word = unsafe {
                _mm512_mask_i32gather_epi32::<1>(
                    _mm512_setzero_si512(),
                    active,
                    from,
                    raw.as_ptr().cast(),
                )
            };
            let word = _mm512_srlv_epi32(word, _mm512_slli_epi32::<3>(_mm512_sub_epi32(at, from)));
            let byte = _mm512_set1_epi32(0xff);
            [0, 8, 16].map(|s| {
                let level = _mm512_and_si512(_mm512_srlv_epi32(word, _mm512_set1_epi32(s)), byte);
                // SAFETY: `level` is a byte, `table` has 256 entries.
                unsafe { _mm512_mask_i32gather_ps::<4>(zero, active, level, table.as_ptr()) }
            })
        }
        Pixels::Converted(ref all) => {
            let top = _mm512_set1_epi32(all.len() as i32 - 1);
            let i = _mm512_min_epi32(_mm512_max_epi32(pixel, _mm512_setzero_si512()), top);
            let i = _mm512_mullo_epi32(i, _mm512_set1_epi32(3));
            [0, 1, 2].map(|c| {
                // SAFETY: `i` is clamped to a pixel of `all`, and `c < 3` a channel of it.
                unsafe {
                    _mm512_mask_i32gather_ps::<4>(
                        zero,
                        active,
                        _mm512_add_epi32(i, _mm512_set1_epi32(c)),
                        all.as_ptr().cast(),
                    )
                }
            })
        }
    }
}

/// `|a − b|²`, summed in the scalar code's order.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn dist2(a: [__m512; 3], b: [__m512; 3]) -> __m512 {
    let [x, y, z] = [0, 1, 2].map(|c| {
        let d = _mm512_sub_ps(a[c], b[c]);
        _mm512_mul_ps(d, d)
    });
    _mm512_add_ps(_mm512_add_ps(x, y), z)
}

/// [`super::oklab::from_linear`] on 16 lanes, operation for operation (no fused
/// multiply-adds), so each lane gets the scalar function's bits.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn oklab(rgb: [__m512; 3]) -> [__m512; 3] {
    let apply = |m: &[[f32; 3]; 3], v: [__m512; 3]| {
        m.map(|row| {
            _mm512_add_ps(
                _mm512_add_ps(
                    _mm512_mul_ps(_mm512_set1_ps(row[0]), v[0]),
                    _mm512_mul_ps(_mm512_set1_ps(row[1]), v[1]),
                ),
                _mm512_mul_ps(_mm512_set1_ps(row[2]), v[2]),
            )
        })
    };
    let lms = apply(&TO_LMS, rgb).map(|v| _mm512_max_ps(v, _mm512_setzero_ps()));
    let third = _mm512_set1_ps(1.0 / 3.0);
    let four = _mm512_set1_ps(4.0);
    let roots = lms.map(|x| {
        let bits = _mm512_cvtepi32_ps(_mm512_castps_si512(x));
        let guess = _mm512_sub_epi32(
            _mm512_set1_epi32(INVERSE_CBRT_GUESS as i32),
            _mm512_cvttps_epi32(_mm512_mul_ps(bits, third)),
        );
        let mut y = _mm512_castsi512_ps(guess);
        for _ in 0..3 {
            let xy3 = _mm512_mul_ps(_mm512_mul_ps(_mm512_mul_ps(x, y), y), y);
            y = _mm512_mul_ps(_mm512_mul_ps(y, _mm512_sub_ps(four, xy3)), third);
        }
        _mm512_mul_ps(_mm512_mul_ps(x, y), y)
    });
    apply(&TO_LAB, roots)
}
