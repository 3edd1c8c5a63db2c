//! How stored samples become the f32 values the filter works on, and back: sRGB decoding to
//! linear light (or not, for `Colorspace::Srgb`), and exact rounding to 8 or 16 bits.
//!
//! Decoding is a table per depth (256 or 65536 entries) built from `palette` through
//! [`crate::color::srgb`]. Encoding must be as exact as the reference `round(encode(v) · max)`,
//! or an unchanged pixel would not survive the round trip: a [`Quantizer`] holds, for each level,
//! the smallest f32 that rounds to it (found by bisection on the f32 bit patterns against the
//! reference), and finds a value's level from a coarse table indexed by `v · 2^k` plus a short
//! walk up those thresholds (at most one step at 8 bits). Its result equals the reference for
//! every f32 (tests sweep it), so every 8- and 16-bit level survives decode → encode unchanged.
//!
//! Float images hold linear light already: they are filtered as they are (or sRGB-encoded first
//! for `Colorspace::Srgb`), stored unclamped except alpha.

use std::marker::PhantomData;
use std::sync::OnceLock;

use multiversion::multiversion;

use crate::color::srgb;

/// Which values the filter averages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Colorspace {
    /// Linear light: samples are sRGB-decoded, filtered, encoded. Averages are physical: a
    /// black/white checkerboard shrinks to the grey of half the light (sRGB 188).
    #[default]
    Linear,
    /// The stored (sRGB-encoded) values, as most resizers do: faster to explain, darkens fine
    /// bright detail (the checkerboard becomes 128).
    Srgb,
}

/// The conversions between one stored sample type `S` and the working f32 values, a row at a
/// time (so each codec's loop is compiled for its own tables).
pub(crate) trait Codec<S>: Sync {
    /// Decodes the `C`-channel pixels `src` into `out`, colour premultiplied by alpha when there
    /// is one (`C` = 2 or 4).
    fn load_row<const C: usize>(&self, src: &[S], out: &mut [[f32; C]]);
    /// Un-premultiplies and encodes `row` into `out`; a pixel whose alpha stores as 0 is stored
    /// as all zeros.
    fn store_row<const C: usize>(&self, row: &[[f32; C]], out: &mut [S]);
}

/// 8- or 16-bit samples `S`: colour through the sRGB tables of their depth (linear light) or
/// plain scaling (`Colorspace::Srgb`); alpha always plain scaling.
#[derive(Debug, Clone, Copy)]
pub(crate) struct IntCodec<S> {
    srgb: Option<&'static SrgbLevels>,
    depth: PhantomData<S>,
}

impl<S: IntSample> IntCodec<S> {
    /// The codec for `S` samples in `colorspace`.
    pub(crate) fn new(colorspace: Colorspace) -> IntCodec<S> {
        IntCodec {
            srgb: match colorspace {
                Colorspace::Linear => {
                    let levels = srgb_levels(S::MAX);
                    assert!(levels.quantizer.steps <= S::STEPS, "quantiser steps");
                    Some(levels)
                }
                Colorspace::Srgb => None,
            },
            depth: PhantomData,
        }
    }
}

/// Integer sample types: their largest value, an index into the tables, back from a level.
pub(crate) trait IntSample: Copy + Default + PartialEq + Sync {
    const MAX: u32;
    /// The quantiser's steps at this depth (checked when the tables are built).
    const STEPS: usize;
    /// `q.level` with this depth's steps.
    fn quantize(q: &Quantizer, v: f32) -> Self;
    fn index(self) -> usize;
    fn from_level(level: u16) -> Self;
}

impl IntSample for u8 {
    const MAX: u32 = 255;
    const STEPS: usize = 1;
    #[inline(always)]
    fn quantize(q: &Quantizer, v: f32) -> u8 {
        q.level::<1>(v) as u8
    }
    fn index(self) -> usize {
        usize::from(self)
    }
    fn from_level(level: u16) -> u8 {
        level as u8
    }
}

impl IntSample for u16 {
    const MAX: u32 = 65535;
    const STEPS: usize = 4;
    #[inline(always)]
    fn quantize(q: &Quantizer, v: f32) -> u16 {
        q.level::<4>(v)
    }
    fn index(self) -> usize {
        usize::from(self)
    }
    fn from_level(level: u16) -> u16 {
        level
    }
}

impl<S: IntSample> Codec<S> for IntCodec<S> {
    fn load_row<const C: usize>(&self, src: &[S], out: &mut [[f32; C]]) {
        let unit = |s: S| s.index() as f32 * (1.0 / S::MAX as f32);
        match self.srgb {
            Some(levels) => {
                // A table of exactly MAX + 1 entries: the index needs no bounds check.
                let table = &levels.decode[..=S::MAX as usize];
                load_pixels(src, out, |s| table[s.index()], unit);
            }
            None => load_pixels(src, out, unit, unit),
        }
    }

    fn store_row<const C: usize>(&self, row: &[[f32; C]], out: &mut [S]) {
        let unit = |v: f32| S::from_level(round_unit(v, S::MAX as f32));
        match self.srgb {
            Some(levels) => {
                let q = &levels.quantizer;
                store_pixels(row, out, |v| S::quantize(q, v), unit);
            }
            None => store_pixels(row, out, unit, unit),
        }
    }
}

/// f32 samples: linear light, filtered as stored or sRGB-encoded around the filter.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FloatCodec {
    pub(crate) colorspace: Colorspace,
}

impl Codec<f32> for FloatCodec {
    fn load_row<const C: usize>(&self, src: &[f32], out: &mut [[f32; C]]) {
        match self.colorspace {
            Colorspace::Linear => load_pixels(src, out, |s| s, |a| a),
            Colorspace::Srgb => load_pixels(src, out, srgb::encode, |a| a),
        }
    }

    fn store_row<const C: usize>(&self, row: &[[f32; C]], out: &mut [f32]) {
        let alpha = |a: f32| a.clamp(0.0, 1.0);
        match self.colorspace {
            Colorspace::Linear => store_pixels(row, out, |v| v, alpha),
            Colorspace::Srgb => store_pixels(row, out, srgb::decode, alpha),
        }
    }
}

/// The shared decode loop: `colour` and `alpha` decode one sample each. All samples go
/// through `colour` in one contiguous loop (which vectorises, with gathers for the tables on
/// AVX2), then alpha is decoded and multiplied in.
#[multiversion(targets(
    "x86_64+avx512f+avx512bw+avx512vl+avx512dq+avx2+fma+bmi1+bmi2",
    "x86_64+avx2+fma+bmi1+bmi2",
))]
fn load_pixels<S: Copy, const C: usize>(
    src: &[S],
    out: &mut [[f32; C]],
    colour: impl Fn(S) -> f32,
    alpha: impl Fn(S) -> f32,
) {
    for (d, &s) in out.as_flattened_mut().iter_mut().zip(src) {
        *d = colour(s);
    }
    if C.is_multiple_of(2) {
        for (px, stored) in out.iter_mut().zip(src.chunks_exact(C)) {
            let a = alpha(stored[C - 1]);
            for v in &mut px[..C - 1] {
                *v *= a;
            }
            px[C - 1] = a;
        }
    }
}

/// The shared encode loop: `colour` and `alpha` encode one working value each. Without alpha
/// it is one contiguous loop over the samples.
#[multiversion(targets(
    "x86_64+avx512f+avx512bw+avx512vl+avx512dq+avx2+fma+bmi1+bmi2",
    "x86_64+avx2+fma+bmi1+bmi2",
))]
fn store_pixels<S: Copy + Default + PartialEq, const C: usize>(
    row: &[[f32; C]],
    out: &mut [S],
    colour: impl Fn(f32) -> S,
    alpha: impl Fn(f32) -> S,
) {
    if !C.is_multiple_of(2) {
        for (o, &v) in out.iter_mut().zip(row.as_flattened()) {
            *o = colour(v);
        }
        return;
    }
    for (px, o) in row.iter().zip(out.chunks_exact_mut(C)) {
        let a = px[C - 1];
        let stored = alpha(a);
        if stored == S::default() || a.is_nan() || a <= 0.0 {
            o.fill(S::default());
            continue;
        }
        let inv = 1.0 / a;
        for c in 0..C - 1 {
            o[c] = colour(px[c] * inv);
        }
        o[C - 1] = stored;
    }
}

/// `round(v.clamp(0, 1) · max)`, halves away from zero, exactly. NaN gives 0.
#[inline(always)]
fn round_unit(v: f32, max: f32) -> u16 {
    round_half_away(unit_clamp(v) * max) as u16
}

/// `v` clamped to [0, 1], NaN to 0 (`f32::max` returns the other operand for NaN, which
/// `clamp` would keep; the float-to-integer tricks below need a number).
#[inline(always)]
#[allow(clippy::manual_clamp)]
fn unit_clamp(v: f32) -> f32 {
    v.max(0.0).min(1.0)
}

/// 2^23: adding it to a float in [0, 2^22] leaves that float rounded to an integer, held in
/// the low mantissa bits.
const MAGIC: f32 = 8_388_608.0;

/// `x.round()` (halves away from zero) as an integer, exactly, for `x` in [0, 2^22]. Written
/// without a float-to-integer cast (Rust's saturating `as` does not vectorise, and the baseline
/// instruction set has no rounding instruction): `(x + 2^23) − 2^23` rounds to nearest with ties
/// to even, a tie that went down (`x − r = 0.5` exactly, the subtraction is exact) goes up, and
/// the integer is read from the bits of `r + 2^23`.
#[inline(always)]
fn round_half_away(x: f32) -> u32 {
    let r = (x + MAGIC) - MAGIC;
    let r = if x - r == 0.5 { r + 1.0 } else { r };
    (r + MAGIC).to_bits() - MAGIC.to_bits()
}

/// `x.floor()` as an integer, exactly, for `x` in [0, 2^22], the same way.
#[inline(always)]
fn floor_index(x: f32) -> usize {
    let r = (x + MAGIC) - MAGIC;
    let r = if r > x { r - 1.0 } else { r };
    ((r + MAGIC).to_bits() - MAGIC.to_bits()) as usize
}

/// The sRGB tables of one depth: decoding every level, and the exact quantiser.
#[derive(Debug)]
struct SrgbLevels {
    decode: Vec<f32>,
    quantizer: Quantizer,
}

/// The shared sRGB tables for `max` (255 or 65535), built on first use.
fn srgb_levels(max: u32) -> &'static SrgbLevels {
    static TABLES: [OnceLock<SrgbLevels>; 2] = [const { OnceLock::new() }; 2];
    TABLES[usize::from(max > 255)].get_or_init(|| {
        // 2^12 buckets at 8 bits keep at most one threshold per bucket (the steepest part of
        // the sRGB curve spaces 8-bit levels 3.0e-4 apart in linear light; a bucket is 2.4e-4);
        // 2^18 at 16 bits, at most four.
        let buckets = if max > 255 { 1 << 18 } else { 1 << 12 };
        SrgbLevels {
            decode: (0..=max)
                .map(|k| srgb::decode(k as f32 / max as f32))
                .collect(),
            quantizer: Quantizer::new(max, buckets),
        }
    })
}

/// Exact rounding of linear values to `0..=max` sRGB levels: `round(encode(v.clamp(0, 1)) · max)`.
#[derive(Debug)]
pub(crate) struct Quantizer {
    /// `upper[l]` is the smallest value whose level exceeds `l`; `upper[max]` is infinite.
    upper: Vec<f32>,
    /// The level of `i / buckets` (32-bit, for vector gathers).
    coarse: Vec<u32>,
    buckets: f32,
    /// The most thresholds in one bucket: the steps `level` takes from the coarse level.
    steps: usize,
}

impl Quantizer {
    fn new(max: u32, buckets: usize) -> Quantizer {
        let reference = |v: f32| (srgb::encode(v) * max as f32).round() as u32;
        let one = 1.0f32.to_bits();
        let mut upper: Vec<f32> = (1..=max)
            .map(|level| {
                // Bisect the bit patterns of [0, 1] (ordered like the values) for the first
                // value the reference rounds to `level` or more.
                let (mut lo, mut hi) = (0u32, one);
                while lo < hi {
                    let mid = lo + (hi - lo) / 2;
                    if reference(f32::from_bits(mid)) >= level {
                        hi = mid;
                    } else {
                        lo = mid + 1;
                    }
                }
                f32::from_bits(lo)
            })
            .collect();
        upper.push(f32::INFINITY);
        let mut coarse = Vec::with_capacity(buckets);
        let mut level = 0usize;
        for i in 0..buckets {
            let v = i as f32 / buckets as f32;
            while v >= upper[level] {
                level += 1;
            }
            coarse.push(level as u32);
        }
        let steps = (0..buckets)
            .map(|i| {
                let end = coarse.get(i + 1).copied().unwrap_or(max);
                (end - coarse[i]) as usize
            })
            .max()
            .unwrap_or(0);
        Quantizer {
            upper,
            coarse,
            buckets: buckets as f32,
            steps,
        }
    }

    /// The level of `v` (clamped to [0, 1]; NaN gives 0): the coarse level of its bucket, then
    /// `STEPS` branch-free steps up the thresholds (a constant count, so a row's loop
    /// vectorises, with gathers); `STEPS` must be at least [`Quantizer::steps`].
    #[inline(always)]
    pub(crate) fn level<const STEPS: usize>(&self, v: f32) -> u16 {
        debug_assert!(self.steps <= STEPS);
        let v = unit_clamp(v);
        let last = self.coarse.len() - 1;
        let mut level = self.coarse[floor_index(v * self.buckets).min(last)] as usize;
        let top = self.upper.len() - 1;
        for _ in 0..STEPS {
            level += usize::from(v >= self.upper[level.min(top)]);
        }
        level.min(top) as u16
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference(max: u32, v: f32) -> u16 {
        (srgb::encode(v.clamp(0.0, 1.0)) * max as f32).round() as u16
    }

    /// The f32 values within `ulps` of `t`, and `t`.
    fn around(t: f32, ulps: u32) -> impl Iterator<Item = f32> {
        (0..=2 * ulps).map(move |d| f32::from_bits((t.to_bits() + d).saturating_sub(ulps)))
    }

    #[test]
    fn every_level_survives_decode_then_encode() {
        for max in [255u32, 65535] {
            let levels = srgb_levels(max);
            for (k, &v) in levels.decode.iter().enumerate() {
                let q = &levels.quantizer;
                let level = if max == 255 {
                    u16::from(u8::quantize(q, v))
                } else {
                    u16::quantize(q, v)
                };
                assert_eq!(usize::from(level), k, "sRGB {max}");
                let plain = k as f32 * (1.0 / max as f32);
                assert_eq!(usize::from(round_unit(plain, max as f32)), k, "plain {max}");
            }
        }
    }

    #[test]
    fn quantiser_equals_the_reference_around_every_threshold_and_on_a_sweep() {
        for (max, ulps, sweep) in [(255u32, 64u32, 1u32 << 22), (65535, 3, 1 << 20)] {
            let quantizer = &srgb_levels(max).quantizer;
            let q = |v: f32| {
                if max == 255 {
                    u16::from(u8::quantize(quantizer, v))
                } else {
                    u16::quantize(quantizer, v)
                }
            };
            for &t in &quantizer.upper[..max as usize] {
                for v in around(t, ulps) {
                    assert_eq!(q(v), reference(max, v), "{max} {v}");
                }
            }
            for i in 0..=sweep {
                let v = i as f32 / sweep as f32;
                assert_eq!(q(v), reference(max, v), "{max} {v}");
            }
            for v in [-1.0, -0.0, 1.5, f32::INFINITY, f32::NEG_INFINITY] {
                assert_eq!(q(v), reference(max, v), "{v}");
            }
            assert_eq!(q(f32::NAN), 0);
        }
    }

    #[test]
    fn plain_rounding_equals_round_half_away_everywhere_it_could_differ() {
        for x in [
            0.0f32,
            0.5,
            1.5,
            2.5,
            0.499_999_97,
            4_194_303.5,
            4_194_304.0,
        ] {
            assert_eq!(round_half_away(x), x.round() as u32, "{x}");
            assert_eq!(floor_index(x), x.floor() as usize, "{x}");
        }
        for max in [255u32, 65535] {
            let m = max as f32;
            let check = |v: f32| {
                let want = (v.clamp(0.0, 1.0) * m).round() as u16;
                assert_eq!(round_unit(v, m), want, "{max} {v}");
            };
            for k in 0..max {
                // Around each half level, where the rounding flips.
                around((k as f32 + 0.5) / m, 8).for_each(check);
            }
            [-1.0, 1.5, f32::INFINITY, f32::NEG_INFINITY]
                .into_iter()
                .for_each(check);
            assert_eq!(round_unit(f32::NAN, m), 0);
        }
    }

    #[test]
    fn lookups_take_one_step_at_8_bits_and_four_at_16() {
        assert_eq!(srgb_levels(255).quantizer.steps, 1);
        assert_eq!(srgb_levels(65535).quantizer.steps, 4);
    }

    #[test]
    fn rows_premultiply_and_come_back_exactly() {
        let linear = IntCodec::<u8>::new(Colorspace::Linear);
        let plain = IntCodec::<u8>::new(Colorspace::Srgb);
        let src = [188u8, 0, 255, 128];
        let mut row = [[0f32; 4]; 1];
        linear.load_row(&src, &mut row);
        let a = 128.0 / 255.0;
        assert_eq!(row[0], [srgb::decode_table_u8()[188] * a, 0.0, a, a]);
        let mut back = [0u8; 4];
        linear.store_row(&row, &mut back);
        assert_eq!(back, src);
        // Half light is 188 in sRGB; half the encoded range is 128.
        linear.store_row(&[[0.5f32; 3]], &mut back[..3]);
        plain.store_row(&[[0.5f32; 3]], &mut back[1..]);
        assert_eq!(back, [188, 128, 128, 128]);
        // Alpha that rounds to 0 stores a transparent black pixel, whatever the colour.
        linear.store_row(&[[0.3, 0.2, 0.1, 0.5 / 255.0 - 1e-6]], &mut back);
        assert_eq!(back, [0; 4]);
        let mut wide = [0u16; 2];
        IntCodec::<u16>::new(Colorspace::Linear).store_row(&[[0.25f32, 0.5]], &mut wide);
        assert_eq!(wide, [48192, 32768]); // round(encode(0.5) · 65535) = round(48191.6)
        let float = FloatCodec {
            colorspace: Colorspace::Srgb,
        };
        let mut f = [[0f32; 2]; 1];
        float.load_row(&[0.25f32, 1.0], &mut f);
        let mut out = [0f32; 2];
        float.store_row(&f, &mut out);
        assert!((out[0] - 0.25).abs() < 1e-6 && out[1] == 1.0, "{out:?}");
    }
}
