//! The fixed-point forms of the weight tables and of the sample conversions.
//!
//! **Weights.** Each output's f32 weights (which sum to exactly 1, see [`super::super::weights`])
//! become integers summing to exactly `2^14` ([`ONE`]) by the same largest-remainder rule, so a
//! constant row stays exactly constant here too. Fourteen bits keep `Σ|w| · max sample` inside
//! an `i32` with room to spare (Lanczos 3 has `Σ|w| < 1.3`).
//!
//! **Samples.** Both colour spaces map the 256 stored levels onto `i16` values where 1.0 is about
//! `2^14`, leaving a factor of two of headroom for the ringing of the sharp kernels between the
//! passes: the stored sRGB values as `level · 64` (exact, 255 → 16320), linear light as
//! `round(linear · 2^14)` (every level distinct: level 1 is 5, level 2 is 10). Encoding is one
//! table over the clamped range: `(v + 32) >> 6` for stored values, and for linear light the
//! nearest sRGB level of `v / 2^14` computed in f64 from `palette`'s curve, so every level comes
//! back unchanged after decoding (tested for all 256).

use std::collections::HashMap;
use std::ops::Range;
use std::sync::OnceLock;

use super::super::transfer::Colorspace;
use super::super::weights::{AxisWeights, give_residue};
use super::kernel::{self, ENCODE_PAD};
use crate::color::srgb;

/// Fraction bits of the weights: the weights of an output sum to `ONE`.
pub(crate) const SHIFT: u32 = 14;
/// The fixed-point 1.0 of weights and of linear samples.
pub(crate) const ONE: i32 = 1 << SHIFT;
/// The stored sRGB values' working samples are `level << LEVEL_SHIFT` (255 → 16320).
pub(crate) const LEVEL_SHIFT: u32 = 6;

/// One axis's weights as integers summing to [`ONE`]: output `o` reads `weights[offsets[o]..]`
/// from source index `firsts[o]`.
#[derive(Debug, Clone)]
pub(crate) struct FixedAxis {
    src_len: usize,
    firsts: Vec<usize>,
    offsets: Vec<usize>,
    weights: Vec<i16>,
}

impl FixedAxis {
    /// The fixed-point form of `table`. Outputs with the same weights as an earlier one (all
    /// the interior outputs of an integer ratio) reuse its integers instead of quantising again.
    pub(crate) fn new(table: &AxisWeights) -> FixedAxis {
        let mut fixed = FixedAxis {
            src_len: table.src_len(),
            firsts: Vec::with_capacity(table.dst_len()),
            offsets: vec![0],
            weights: Vec::with_capacity(table.tap_count()),
        };
        let mut quantized: HashMap<Vec<u32>, Range<usize>> = HashMap::new();
        let mut key = Vec::new();
        for taps in table.iter() {
            fixed.firsts.push(taps.first);
            key.clear();
            key.extend(taps.weights.iter().map(|w| w.to_bits()));
            let from = fixed.weights.len();
            match quantized.get(&key) {
                Some(range) => fixed.weights.extend_from_within(range.clone()),
                None => {
                    fixed.weights.extend(quantize(taps.weights));
                    quantized.insert(key.clone(), from..fixed.weights.len());
                }
            }
            fixed.offsets.push(fixed.weights.len());
        }
        fixed
    }

    /// Samples along the source axis.
    pub(crate) fn src_len(&self) -> usize {
        self.src_len
    }

    /// Samples along the output axis.
    pub(crate) fn dst_len(&self) -> usize {
        self.firsts.len()
    }

    /// The first source index of output `o`.
    #[inline]
    pub(crate) fn first(&self, o: usize) -> usize {
        self.firsts[o]
    }

    /// The first source index and the weights of output `o`.
    pub(crate) fn taps(&self, o: usize) -> (usize, &[i16]) {
        (
            self.firsts[o],
            &self.weights[self.offsets[o]..self.offsets[o + 1]],
        )
    }
}

/// `weights` (summing to exactly 1) as integers summing to [`ONE`]: `floor(w · 2^14)`, plus
/// one for the largest remainders until the sum is reached (ties to the lower index). The f32
/// weights are multiples of `2^-24` summing to exactly 1, so the residue is an integer smaller
/// than the number of weights with a remainder, and a zero weight stays zero.
pub(crate) fn quantize(weights: &[f32]) -> Vec<i16> {
    let exact: Vec<f64> = weights
        .iter()
        .map(|&w| f64::from(w) * f64::from(ONE))
        .collect();
    let mut q: Vec<i64> = exact.iter().map(|x| x.floor() as i64).collect();
    let residue = i64::from(ONE) - q.iter().sum::<i64>();
    give_residue(&exact, &mut q, residue);
    q.iter()
        .map(|&v| i16::try_from(v).expect("a weight of at most 1 fits 14 fraction bits"))
        .collect()
}

/// The working sample of each stored level, also as byte planes for the vector lookup.
#[derive(Debug)]
pub(crate) struct DecodeTable {
    /// The working value of each stored level.
    pub(crate) samples: [i16; 256],
    /// The low bytes of `samples`.
    pub(crate) low: [u8; 256],
    /// The high bytes of `samples`.
    pub(crate) high: [u8; 256],
}

impl DecodeTable {
    /// The table of `samples`.
    pub(crate) fn new(samples: [i16; 256]) -> DecodeTable {
        DecodeTable {
            samples,
            low: samples.map(|v| v.to_le_bytes()[0]),
            high: samples.map(|v| v.to_le_bytes()[1]),
        }
    }
}

/// The conversions between stored 8-bit levels and the fixed-point working samples.
#[derive(Debug)]
pub(crate) struct Codec8 {
    /// The working value of each stored level.
    pub(crate) decode: DecodeTable,
    /// The stored level of each working value in `0..=ENCODE_MAX` (larger ones clamp to it),
    /// then [`ENCODE_PAD`] unused bytes.
    encode: Vec<u8>,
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

/// Table shapes the tests cover: shrinking and enlarging 4x, odd small ratios, and extremes
/// (the fixed-point path refuses the 10000:1 table, but its weights are still exact).
#[cfg(test)]
pub(super) const SHAPES: [(usize, usize); 7] = [
    (4096, 1024),
    (1024, 4096),
    (7, 3),
    (3, 7),
    (1000, 1),
    (10000, 1),
    (1, 9),
];

#[cfg(test)]
mod tests {
    use super::super::super::edge::Edge;
    use super::super::super::filter::Filter;
    use super::*;

    #[test]
    fn every_output_sums_to_one_and_zeros_stay_zero() {
        for filter in [
            Filter::Box,
            Filter::Triangle,
            Filter::Mitchell,
            Filter::CatmullRom,
            Filter::Lanczos3,
            Filter::Lanczos4,
        ] {
            for (src, dst) in SHAPES {
                let table = AxisWeights::new(filter, Edge::Reflect, src, dst);
                let fixed = FixedAxis::new(&table);
                for (o, taps) in table.iter().enumerate() {
                    let (first, w) = fixed.taps(o);
                    assert_eq!(first, taps.first);
                    assert_eq!(w.iter().map(|&v| i32::from(v)).sum::<i32>(), ONE);
                    for (&q, &f) in w.iter().zip(taps.weights) {
                        assert!((f64::from(q) - f64::from(f) * f64::from(ONE)).abs() < 1.0);
                        if f == 0.0 {
                            assert_eq!(q, 0, "{filter:?} {src}->{dst} o={o}");
                        }
                    }
                }
            }
        }
    }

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
