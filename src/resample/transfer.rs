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

/// The conversions between one stored sample type and the working f32 values.
pub(crate) trait Codec<S>: Sync {
    /// A colour sample to its working value.
    fn load(&self, s: S) -> f32;
    /// An alpha sample to coverage in [0, 1].
    fn load_alpha(&self, s: S) -> f32;
    /// A working colour value to a sample.
    fn store(&self, v: f32) -> S;
    /// Coverage to an alpha sample.
    fn store_alpha(&self, a: f32) -> S;
}

/// One transfer curve at one integer depth: the decoding table and the exact quantiser.
#[derive(Debug)]
pub(crate) struct Levels {
    decode: Vec<f32>,
    quantizer: Quantizer,
}

/// 8- or 16-bit samples `S` through a colour and an alpha [`Levels`] of their depth.
#[derive(Debug, Clone, Copy)]
pub(crate) struct IntCodec<S> {
    colour: &'static Levels,
    alpha: &'static Levels,
    depth: PhantomData<S>,
}

impl<S: IntSample> IntCodec<S> {
    /// The codec for `S` samples in `colorspace`.
    pub(crate) fn new(colorspace: Colorspace) -> IntCodec<S> {
        let alpha = levels(S::MAX, Curve::Unit);
        let colour = match colorspace {
            Colorspace::Linear => levels(S::MAX, Curve::Srgb),
            Colorspace::Srgb => alpha,
        };
        IntCodec {
            colour,
            alpha,
            depth: PhantomData,
        }
    }
}

/// Integer sample types: their largest value, an index into the tables, back from a level.
pub(crate) trait IntSample: Copy + Sync {
    const MAX: u32;
    fn index(self) -> usize;
    fn from_level(level: u16) -> Self;
}

impl IntSample for u8 {
    const MAX: u32 = 255;
    fn index(self) -> usize {
        usize::from(self)
    }
    fn from_level(level: u16) -> u8 {
        level as u8
    }
}

impl IntSample for u16 {
    const MAX: u32 = 65535;
    fn index(self) -> usize {
        usize::from(self)
    }
    fn from_level(level: u16) -> u16 {
        level
    }
}

impl<S: IntSample> Codec<S> for IntCodec<S> {
    #[inline]
    fn load(&self, s: S) -> f32 {
        self.colour.decode[s.index()]
    }
    #[inline]
    fn load_alpha(&self, s: S) -> f32 {
        self.alpha.decode[s.index()]
    }
    #[inline]
    fn store(&self, v: f32) -> S {
        S::from_level(self.colour.quantizer.level(v))
    }
    #[inline]
    fn store_alpha(&self, a: f32) -> S {
        S::from_level(self.alpha.quantizer.level(a))
    }
}

/// f32 samples: linear light, filtered as stored or sRGB-encoded around the filter.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FloatCodec {
    pub(crate) colorspace: Colorspace,
}

impl Codec<f32> for FloatCodec {
    fn load(&self, s: f32) -> f32 {
        match self.colorspace {
            Colorspace::Linear => s,
            Colorspace::Srgb => srgb::encode(s),
        }
    }
    fn load_alpha(&self, s: f32) -> f32 {
        s
    }
    fn store(&self, v: f32) -> f32 {
        match self.colorspace {
            Colorspace::Linear => v,
            Colorspace::Srgb => srgb::decode(v),
        }
    }
    fn store_alpha(&self, a: f32) -> f32 {
        a.clamp(0.0, 1.0)
    }
}

/// The curve from working value in [0, 1] to encoded value in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Curve {
    /// Working values are linear light.
    Srgb,
    /// Working values are the stored ones (encoded colour, alpha).
    Unit,
}

impl Curve {
    fn encode(self, v: f32) -> f32 {
        match self {
            Curve::Srgb => srgb::encode(v),
            Curve::Unit => v,
        }
    }

    fn decode(self, v: f32) -> f32 {
        match self {
            Curve::Srgb => srgb::decode(v),
            Curve::Unit => v,
        }
    }
}

/// The shared tables for `max` (255 or 65535) and `curve`, built on first use.
fn levels(max: u32, curve: Curve) -> &'static Levels {
    static TABLES: [OnceLock<Levels>; 4] = [const { OnceLock::new() }; 4];
    let slot = usize::from(max > 255) * 2 + usize::from(curve == Curve::Unit);
    TABLES[slot].get_or_init(|| {
        // 2^12 buckets at 8 bits keep at most one threshold per bucket (the steepest part of
        // the sRGB curve spaces 8-bit levels 3.0e-4 apart in linear light; a bucket is 2.4e-4).
        let buckets = if max > 255 { 1 << 16 } else { 1 << 12 };
        Levels {
            decode: (0..=max)
                .map(|k| curve.decode(k as f32 / max as f32))
                .collect(),
            quantizer: Quantizer::new(max, curve, buckets),
        }
    })
}

/// Exact rounding of working values to `0..=max`: `round(curve(v.clamp(0, 1)) · max)`.
#[derive(Debug)]
pub(crate) struct Quantizer {
    /// `upper[l]` is the smallest value whose level exceeds `l`; `upper[max]` is infinite.
    upper: Vec<f32>,
    /// The level of `i / buckets`.
    coarse: Vec<u16>,
    buckets: f32,
}

impl Quantizer {
    fn new(max: u32, curve: Curve, buckets: usize) -> Quantizer {
        let reference = |v: f32| (curve.encode(v) * max as f32).round() as u32;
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
            coarse.push(level as u16);
        }
        Quantizer {
            upper,
            coarse,
            buckets: buckets as f32,
        }
    }

    /// The level of `v` (clamped to [0, 1]; NaN gives 0).
    #[inline]
    pub(crate) fn level(&self, v: f32) -> u16 {
        let v = v.clamp(0.0, 1.0);
        let bucket = ((v * self.buckets) as usize).min(self.coarse.len() - 1);
        let mut level = usize::from(self.coarse[bucket]);
        while v >= self.upper[level] {
            level += 1;
        }
        level as u16
    }

    /// The most thresholds any bucket holds: the longest walk `level` takes.
    #[cfg(test)]
    fn longest_walk(&self) -> usize {
        let mut longest = 0;
        for (i, &start) in self.coarse.iter().enumerate() {
            let end = self
                .coarse
                .get(i + 1)
                .copied()
                .unwrap_or(self.upper.len() as u16 - 1);
            longest = longest.max(usize::from(end - start));
        }
        longest
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference(curve: Curve, max: u32, v: f32) -> u16 {
        (curve.encode(v.clamp(0.0, 1.0)) * max as f32).round() as u16
    }

    #[test]
    fn every_level_survives_decode_then_encode() {
        for max in [255, 65535] {
            for curve in [Curve::Srgb, Curve::Unit] {
                let levels = levels(max, curve);
                for (k, &v) in levels.decode.iter().enumerate() {
                    assert_eq!(usize::from(levels.quantizer.level(v)), k, "{curve:?} {max}");
                }
            }
        }
    }

    #[test]
    fn quantiser_equals_the_reference_around_every_threshold_and_on_a_sweep() {
        for (max, ulps, sweep) in [(255u32, 64u32, 1u32 << 22), (65535, 3, 1 << 20)] {
            for curve in [Curve::Srgb, Curve::Unit] {
                let q = &levels(max, curve).quantizer;
                for &t in &q.upper[..max as usize] {
                    for d in 0..=2 * ulps {
                        let bits = (t.to_bits() + d).saturating_sub(ulps);
                        let v = f32::from_bits(bits);
                        assert_eq!(q.level(v), reference(curve, max, v), "{curve:?} {max} {v}");
                    }
                }
                for i in 0..=sweep {
                    let v = i as f32 / sweep as f32;
                    assert_eq!(q.level(v), reference(curve, max, v), "{curve:?} {max} {v}");
                }
                for v in [-1.0, -0.0, 1.5, f32::INFINITY, f32::NEG_INFINITY] {
                    assert_eq!(q.level(v), reference(curve, max, v), "{v}");
                }
                assert_eq!(q.level(f32::NAN), 0);
            }
        }
    }

    #[test]
    fn eight_bit_lookups_take_at_most_one_step() {
        assert_eq!(levels(255, Curve::Srgb).quantizer.longest_walk(), 1);
        assert_eq!(levels(255, Curve::Unit).quantizer.longest_walk(), 1);
    }

    #[test]
    fn half_light_is_188_and_half_the_encoded_range_is_128() {
        let linear = IntCodec::<u8>::new(Colorspace::Linear);
        let encoded = IntCodec::<u8>::new(Colorspace::Srgb);
        assert_eq!(linear.store(0.5), 188);
        assert_eq!(encoded.store(0.5), 128);
        assert_eq!(linear.load(188), srgb::decode_table_u8()[188]);
        assert_eq!(
            IntCodec::<u16>::new(Colorspace::Linear).store_alpha(0.5),
            32768
        );
        let float = FloatCodec {
            colorspace: Colorspace::Srgb,
        };
        assert!((float.store(float.load(0.25)) - 0.25).abs() < 1e-6);
        assert_eq!(float.store_alpha(1.5), 1.0);
    }
}
