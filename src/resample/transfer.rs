//! How stored samples become the f32 values the filter works on, and back: sRGB decoding to
//! linear light (or not, for `Colorspace::Srgb`), premultiplied alpha, and exact rounding to 8
//! or 16 bits ([`super::rounding`]).
//!
//! Decoding is a table per depth (256 or 65536 entries) built from `palette` through
//! [`crate::color::srgb`]; encoding is the exact quantiser built from the same curve, so every 8-
//! and 16-bit level survives decode → encode unchanged (tested for all of them), which is what
//! makes an unchanged axis and a constant image come out exactly.
//!
//! Float images hold linear light already: they are filtered as they are (or sRGB-encoded first
//! for `Colorspace::Srgb`), stored unclamped except alpha.

use std::sync::OnceLock;

use multiversion::multiversion;

use super::rounding::{Quantizer, Quantizer8, Quantizer16, round_unit};
use crate::color::srgb;

/// Which values the filter averages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Colorspace {
    /// Linear light: samples are sRGB-decoded, filtered, encoded. Averages are physical: a
    /// black/white checkerboard shrinks to the grey of half the light (sRGB 188).
    #[default]
    Linear,
    /// The stored (sRGB-encoded) values, as most resizers do: darkens fine bright detail (the
    /// checkerboard becomes 128).
    Srgb,
}

impl Colorspace {
    /// Both spaces, in documentation order.
    pub const ALL: [Colorspace; 2] = [Colorspace::Linear, Colorspace::Srgb];

    /// The command-line name: `linear` or `srgb`.
    pub fn name(self) -> &'static str {
        match self {
            Colorspace::Linear => "linear",
            Colorspace::Srgb => "srgb",
        }
    }

    /// The space a command-line name stands for.
    pub fn from_name(name: &str) -> Option<Colorspace> {
        Colorspace::ALL.into_iter().find(|c| c.name() == name)
    }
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

/// The sRGB tables of one depth: every level decoded, and the exact quantiser.
#[derive(Debug)]
pub(crate) struct SrgbTables<const LEVELS: usize, const BUCKETS: usize, const STEPS: usize> {
    decode: Box<[f32; LEVELS]>,
    quantizer: Quantizer<LEVELS, BUCKETS, STEPS>,
}

impl<const LEVELS: usize, const BUCKETS: usize, const STEPS: usize>
    SrgbTables<LEVELS, BUCKETS, STEPS>
{
    fn new() -> Self {
        let max = (LEVELS - 1) as f32;
        let decode: Vec<f32> = (0..LEVELS).map(|k| srgb::decode(k as f32 / max)).collect();
        SrgbTables {
            decode: decode
                .into_boxed_slice()
                .try_into()
                .expect("LEVELS entries"),
            quantizer: Quantizer::new(),
        }
    }
}

/// Integer sample types and their sRGB tables.
pub(crate) trait IntSample: Copy + Default + PartialEq + Sync + 'static {
    /// This depth's sRGB tables.
    type Tables: Sync + 'static;
    /// The tables, built on first use (the 16-bit ones take a moment).
    fn tables() -> &'static Self::Tables;
    /// A sample through the decoding table.
    fn decode(tables: &Self::Tables, s: Self) -> f32;
    /// A linear value through the quantiser.
    fn quantize(tables: &Self::Tables, v: f32) -> Self;
    /// A sample as a plain value in [0, 1].
    fn unit(self) -> f32;
    /// A plain value in [0, 1] rounded to a sample.
    fn from_unit(v: f32) -> Self;
}

impl IntSample for u8 {
    type Tables = SrgbTables<256, 4096, 1>;
    fn tables() -> &'static Self::Tables {
        static TABLES: OnceLock<SrgbTables<256, 4096, 1>> = OnceLock::new();
        TABLES.get_or_init(SrgbTables::new)
    }
    #[inline(always)]
    fn decode(tables: &Self::Tables, s: u8) -> f32 {
        tables.decode[usize::from(s)]
    }
    #[inline(always)]
    fn quantize(tables: &Self::Tables, v: f32) -> u8 {
        let q: &Quantizer8 = &tables.quantizer;
        q.level(v) as u8
    }
    #[inline(always)]
    fn unit(self) -> f32 {
        f32::from(self) * (1.0 / 255.0)
    }
    #[inline(always)]
    fn from_unit(v: f32) -> u8 {
        round_unit(v, 255.0) as u8
    }
}

impl IntSample for u16 {
    type Tables = SrgbTables<65536, 262_144, 4>;
    fn tables() -> &'static Self::Tables {
        static TABLES: OnceLock<SrgbTables<65536, 262_144, 4>> = OnceLock::new();
        TABLES.get_or_init(SrgbTables::new)
    }
    #[inline(always)]
    fn decode(tables: &Self::Tables, s: u16) -> f32 {
        tables.decode[usize::from(s)]
    }
    #[inline(always)]
    fn quantize(tables: &Self::Tables, v: f32) -> u16 {
        let q: &Quantizer16 = &tables.quantizer;
        q.level(v)
    }
    #[inline(always)]
    fn unit(self) -> f32 {
        f32::from(self) * (1.0 / 65535.0)
    }
    #[inline(always)]
    fn from_unit(v: f32) -> u16 {
        round_unit(v, 65535.0)
    }
}

/// 8- or 16-bit samples `S`: colour through the sRGB tables of their depth (linear light) or
/// plain scaling (`Colorspace::Srgb`); alpha always plain scaling.
#[derive(Debug, Clone, Copy)]
pub(crate) struct IntCodec<S: IntSample> {
    srgb: Option<&'static S::Tables>,
}

impl<S: IntSample> IntCodec<S> {
    /// The codec for `S` samples in `colorspace`.
    pub(crate) fn new(colorspace: Colorspace) -> IntCodec<S> {
        IntCodec {
            srgb: match colorspace {
                Colorspace::Linear => Some(S::tables()),
                Colorspace::Srgb => None,
            },
        }
    }
}

impl<S: IntSample> Codec<S> for IntCodec<S> {
    fn load_row<const C: usize>(&self, src: &[S], out: &mut [[f32; C]]) {
        match self.srgb {
            Some(tables) => load_pixels(src, out, |s| S::decode(tables, s), S::unit),
            None => load_pixels(src, out, S::unit, S::unit),
        }
    }

    fn store_row<const C: usize>(&self, row: &[[f32; C]], out: &mut [S]) {
        match self.srgb {
            Some(tables) => store_pixels(row, out, |v| S::quantize(tables, v), S::from_unit),
            None => store_pixels(row, out, S::from_unit, S::from_unit),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_level_survives_decode_then_encode() {
        let t8 = u8::tables();
        for k in 0..=255u8 {
            assert_eq!(u8::quantize(t8, u8::decode(t8, k)), k);
            assert_eq!(u8::decode(t8, k), srgb::decode_table_u8()[usize::from(k)]);
        }
        let t16 = u16::tables();
        for k in 0..=65535u16 {
            assert_eq!(u16::quantize(t16, u16::decode(t16, k)), k);
        }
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
