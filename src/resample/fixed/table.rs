//! The fixed-point forms of the weight tables (per axis, and laid out in registers for the
//! horizontal pass) and the sample scales, with the layouts the portable and the vector loops
//! both read: this file is under `avx512.rs`, which is under `kernel.rs`.
//!
//! **Weights.** Each output's f32 weights (which sum to exactly 1, see [`super::super::weights`])
//! become integers summing to exactly `2^14` ([`ONE`]) by the same largest-remainder rule, so a
//! constant row stays exactly constant here too. Fourteen bits keep `Σ|w| · max sample` inside
//! an `i32` with room to spare (Lanczos 3 has `Σ|w| < 1.3`).
//!
//! **Samples.** Both colour spaces map the 256 stored levels onto `i16` values where 1.0 is about
//! `2^14`, leaving a factor of two of headroom for the ringing of the sharp kernels between the
//! passes: the stored sRGB values as `level · 64` (exact, 255 → 16320), linear light as
//! `round(linear · 2^14)` (every level distinct: level 1 is 5, level 2 is 10); [`DecodeTable`]
//! holds the map. Encoding back (`codec.rs`) is one table over the clamped range: `(v + 32) >> 6`
//! for stored values, and for linear light the nearest sRGB level of `v / 2^14` computed in f64
//! from `palette`'s curve, so every level comes back unchanged after decoding (tested for all
//! 256).

use std::collections::HashMap;
use std::ops::Range;

use super::super::weights::{AxisWeights, give_residue};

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

/// Samples past the end of a row the horizontal pass may read: its vector loads take 32
/// samples from a group's first pixel. They are multiplied by zero weights.
pub(crate) const PAD: usize = 32;

/// Bytes after the last entry of an encoding table (`kernel::encode`): the vector form reads 4
/// bytes per entry.
pub(crate) const ENCODE_PAD: usize = 3;

/// The horizontal pass of one axis for `C`-channel rows (`C` = 1 or 3), its weights also laid
/// out for the vector form.
///
/// The vector form multiplies pairs of neighbouring taps (`vpdpwssd`): a group of taps fills
/// one 512-bit register of 32 samples, permuted so that each 32-bit lane holds the two taps of
/// one channel. For RGB a lane quadruple is (R, G, B, unused) of one tap pair, four pairs (8
/// taps) per group; for grey, 16 pairs (32 taps). `groups[o]` holds output `o`'s weight
/// registers in that order, zero where a lane is unused or past the last tap. The vector form
/// runs four outputs of up to four rows at once ([`Horizontal::filter_rows`]): one output's
/// groups form a single chain of dependent multiply-adds, sixteen of them overlap.
#[derive(Debug)]
pub(crate) struct Horizontal<const C: usize> {
    pub(super) axis: FixedAxis,
    /// Output `o`'s weight registers: `weights[groups[o].clone()]`. Outputs with the same
    /// integer weights share their registers (every interior output of an integer ratio), so
    /// a 4096 → 1024 row reads 256 bytes of weights instead of 256 KiB.
    pub(super) groups: Vec<Range<usize>>,
    pub(super) weights: Vec<Register>,
    /// Which sample (from the group's first pixel) each of the 32 lanes takes.
    pub(super) permute: [i16; 32],
}

/// One 512-bit register of weights, aligned so that loading it never spans two cache lines.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
pub(crate) struct Register(pub(super) [i16; 32]);

impl<const C: usize> Horizontal<C> {
    /// Channels sharing a lane quadruple: 4 for RGB (one lane unused), 1 for grey.
    const SLOTS: usize = if C == 1 { 1 } else { 4 };
    /// Taps per group: two per 32-bit lane.
    pub(super) const TAPS: usize = 2 * 16 / Self::SLOTS;

    /// The pass for `axis`.
    pub(crate) fn new(axis: FixedAxis) -> Horizontal<C> {
        assert!(C == 1 || C == 3, "grey or RGB rows");
        let lane = |j: usize| {
            let (slot, half) = (j / 2, j % 2);
            let (pair, channel) = (slot / Self::SLOTS, slot % Self::SLOTS);
            (2 * pair + half, channel)
        };
        let permute = std::array::from_fn(|j| {
            let (tap, channel) = lane(j);
            if channel < C {
                (tap * C + channel) as i16
            } else {
                0
            }
        });
        let mut groups = Vec::with_capacity(axis.dst_len());
        let mut weights = Vec::new();
        let mut built: HashMap<&[i16], Range<usize>> = HashMap::new();
        for o in 0..axis.dst_len() {
            let (_, w) = axis.taps(o);
            let range = built.entry(w).or_insert_with(|| {
                let from = weights.len();
                for group in 0..w.len().div_ceil(Self::TAPS) {
                    weights.push(Register(std::array::from_fn(|j| {
                        let (tap, channel) = lane(j);
                        let k = group * Self::TAPS + tap;
                        if channel < C {
                            w.get(k).copied().unwrap_or(0)
                        } else {
                            0
                        }
                    })));
                }
                from..weights.len()
            });
            groups.push(range.clone());
        }
        Horizontal {
            axis,
            groups,
            weights,
            permute,
        }
    }

    /// The fixed-point table.
    pub(crate) fn axis(&self) -> &FixedAxis {
        &self.axis
    }

    /// The first source pixel of output `o`.
    #[inline]
    pub(super) fn first(&self, o: usize) -> usize {
        self.axis.first(o)
    }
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
    use super::*;
    use crate::resample::edge::Edge;
    use crate::resample::filter::Filter;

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
}
