//! The conversions between stored 8-bit levels and the fixed-point working samples, both
//! directions, for each colour space ([`Codec8`]): decoding through [`DecodeTable`], encoding
//! through a table over the clamped range run by [`kernel::encode`] (see [`super::table`] on the
//! sample scales).

use std::sync::OnceLock;

use super::kernel;
use super::table::{DecodeTable, ENCODE_PAD, LEVEL_SHIFT, ONE};
use crate::color::srgb;
use crate::resample::transfer::Colorspace;

/// The conversions between stored 8-bit levels and the fixed-point working samples.
#[derive(Debug)]
pub(crate) struct Codec8 {
    /// The working value of each stored level.
    pub(crate) decode: DecodeTable,
    /// The stored level of each working value in `0..=ENCODE_MAX` (larger ones clamp to it),
    /// then [`ENCODE_PAD`] unused bytes.
    pub(super) encode: Vec<u8>,
    /// Whether the working samples are the stored levels `level << LEVEL_SHIFT` (filtering
    /// the stored sRGB values): rows can then be read as levels, and encoding is arithmetic.
    pub(crate) levels: bool,
}

/// The largest working value the encoding table holds: 1.0 for linear light (and above every
/// stored value's `level · 64`).
const ENCODE_MAX: i16 = ONE as i16;

impl Codec8 {
    /// The tables for `colorspace`, built on first use (the linear encoding table is 16385
    /// conversions in f64) and shared by every resize after.
    pub(crate) fn get(colorspace: Colorspace) -> &'static Codec8 {
        static SRGB: OnceLock<Codec8> = OnceLock::new();
        static LINEAR: OnceLock<Codec8> = OnceLock::new();
        match colorspace {
            Colorspace::Srgb => SRGB.get_or_init(|| Codec8::new(colorspace)),
            Colorspace::Linear => LINEAR.get_or_init(|| Codec8::new(colorspace)),
        }
    }

    /// The tables for `colorspace`.
    fn new(colorspace: Colorspace) -> Codec8 {
        let top = usize::from(ENCODE_MAX.unsigned_abs());
        match colorspace {
            Colorspace::Srgb => Codec8 {
                decode: DecodeTable::new(std::array::from_fn(|k| (k as i16) << LEVEL_SHIFT)),
                encode: (0..=top as i32).map(level).chain([0; ENCODE_PAD]).collect(),
                levels: true,
            },
            Colorspace::Linear => Codec8 {
                decode: DecodeTable::new(std::array::from_fn(|k| {
                    (srgb::decode64(k as f64 / 255.0) * f64::from(ONE)).round() as i16
                })),
                encode: (0..=top)
                    .map(|v| (srgb::encode64(v as f64 / f64::from(ONE)) * 255.0).round() as u8)
                    .chain([0; ENCODE_PAD])
                    .collect(),
                levels: false,
            },
        }
    }

    /// The stored level of working values `src` into `out`, clamped to `0..=255`.
    pub(crate) fn encode_row(&self, src: &[i16], out: &mut [u8]) {
        if self.levels {
            // The table's arithmetic, which the compiler vectorises (a table lookup it cannot).
            for (o, &v) in out.iter_mut().zip(src) {
                *o = level(i32::from(v).clamp(0, i32::from(ENCODE_MAX)));
            }
        } else {
            kernel::encode(&self.encode, src, out);
        }
    }

    /// The stored level of the working value `v`, clamped to `0..=255`.
    #[inline(always)]
    pub(crate) fn encode(&self, v: i32) -> u8 {
        self.encode[v.clamp(0, i32::from(ENCODE_MAX)) as usize]
    }
}

/// The nearest stored level of the working sample `v` (`0..=ENCODE_MAX`) of a stored value.
#[inline(always)]
fn level(v: i32) -> u8 {
    ((v + (1 << (LEVEL_SHIFT - 1))) >> LEVEL_SHIFT).min(255) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_level_comes_back_in_both_colour_spaces() {
        for colorspace in [Colorspace::Srgb, Colorspace::Linear] {
            let codec = Codec8::new(colorspace);
            let levels: Vec<u8> = (0..=255).collect();
            let working: Vec<i16> = levels
                .iter()
                .map(|&k| codec.decode.samples[k as usize])
                .collect();
            let mut back = vec![0u8; 256];
            codec.encode_row(&working, &mut back);
            assert_eq!(back, levels, "{colorspace:?}");
            assert!(
                working.windows(2).all(|p| p[0] < p[1]),
                "levels stay distinct"
            );
        }
        let linear = Codec8::new(Colorspace::Linear);
        assert_eq!(&linear.decode.samples[..3], &[0, 5, 10]);
        assert_eq!(linear.decode.samples[255], ENCODE_MAX);
        // Half the light is sRGB 187.5…: 188, as the f32 path gives.
        let mut mid = [0u8];
        linear.encode_row(&[(ONE / 2) as i16], &mut mid);
        assert_eq!(mid[0], 188);
        // Out-of-range values clamp.
        let mut ends = [0u8; 2];
        linear.encode_row(&[-300, 32000], &mut ends);
        assert_eq!(ends, [0, 255]);
    }
}
