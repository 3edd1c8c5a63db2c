//! Exact rounding of working values to integer samples, written so a row's loop vectorises.
//!
//! * Plain values (`Colorspace::Srgb`, alpha): `round(v.clamp(0, 1) · max)`, halves away from
//!   zero, with float arithmetic only ([`round_unit`]): Rust's saturating `as` casts do not
//!   vectorise and the baseline instruction set has no rounding instruction.
//! * Linear light to sRGB levels ([`Quantizer`]): exactly the reference
//!   `round(encode(v.clamp(0, 1)) · max)` with `encode` from `palette`, or an unchanged pixel
//!   would not survive decode → encode. For each level the quantiser holds the smallest f32 that
//!   rounds to it (bisected on the f32 bit patterns against the reference); a value's level is the
//!   coarse level of its bucket (`v · BUCKETS`, floored) plus `STEPS` branch-free steps up those
//!   thresholds. The tables are fixed-size arrays indexed through `min`, so no index needs a
//!   bounds check and the loop vectorises with gathers. Tests sweep it against the reference.

use crate::color::srgb;

/// `v` clamped to [0, 1], NaN to 0 (`f32::max` returns the other operand for NaN, which
/// `clamp` would keep; the float-to-integer tricks below need a number).
#[inline(always)]
#[allow(clippy::manual_clamp)]
pub(crate) fn unit_clamp(v: f32) -> f32 {
    v.max(0.0).min(1.0)
}

/// `round(v.clamp(0, 1) · max)`, halves away from zero, exactly, for `max` up to 2^22. NaN
/// gives 0.
#[inline(always)]
pub(crate) fn round_unit(v: f32, max: f32) -> u16 {
    round_half_away(unit_clamp(v) * max) as u16
}

/// 2^23: adding it to a float in [0, 2^22] leaves that float rounded to an integer, held in
/// the low mantissa bits.
const MAGIC: f32 = 8_388_608.0;

/// `x.round()` (halves away from zero) as an integer, exactly, for `x` in [0, 2^22]:
/// `(x + 2^23) − 2^23` rounds to nearest with ties to even, a tie that went down (`x − r = 0.5`
/// exactly; the subtraction is exact) goes up, and the integer is read from the bits of
/// `r + 2^23`.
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

/// Exact rounding of linear values to `LEVELS` sRGB levels.
#[derive(Debug)]
pub(crate) struct Quantizer<const LEVELS: usize, const BUCKETS: usize, const STEPS: usize> {
    /// `upper[l]` is the smallest value whose level exceeds `l`; the last is infinite.
    upper: Box<[f32; LEVELS]>,
    /// The level of `i / BUCKETS`.
    coarse: Box<[u16; BUCKETS]>,
}

/// 8 bits: 2^12 buckets hold at most one threshold each (the steepest part of the sRGB curve
/// spaces 8-bit levels 3.0e-4 apart in linear light; a bucket is 2.4e-4): one step, 8 KiB.
pub(crate) type Quantizer8 = Quantizer<256, 4096, 1>;
/// 16 bits: 2^18 buckets, at most four thresholds each.
pub(crate) type Quantizer16 = Quantizer<65536, 262_144, 4>;

impl<const LEVELS: usize, const BUCKETS: usize, const STEPS: usize>
    Quantizer<LEVELS, BUCKETS, STEPS>
{
    /// The tables, checking that `STEPS` steps reach every level.
    pub(crate) fn new() -> Self {
        let max = (LEVELS - 1) as u32;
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
        let mut coarse = Vec::with_capacity(BUCKETS);
        let mut level = 0usize;
        for i in 0..BUCKETS {
            let v = i as f32 / BUCKETS as f32;
            while v >= upper[level] {
                level += 1;
            }
            coarse.push(level as u16);
        }
        let quantizer = Quantizer {
            upper: upper
                .into_boxed_slice()
                .try_into()
                .expect("LEVELS thresholds"),
            coarse: coarse
                .into_boxed_slice()
                .try_into()
                .expect("BUCKETS levels"),
        };
        assert!(
            quantizer.steps() <= STEPS,
            "{} steps needed",
            quantizer.steps()
        );
        quantizer
    }

    /// The most thresholds in one bucket: the steps a lookup needs.
    pub(crate) fn steps(&self) -> usize {
        let last = (LEVELS - 1) as u16;
        let ends = self.coarse[1..].iter().chain([&last]);
        let counts = self
            .coarse
            .iter()
            .zip(ends)
            .map(|(a, b)| usize::from(b - a));
        counts.max().unwrap_or(0)
    }

    /// The level of `v` (clamped to [0, 1]; NaN gives 0).
    #[inline(always)]
    pub(crate) fn level(&self, v: f32) -> u16 {
        let v = unit_clamp(v);
        let bucket = floor_index(v * BUCKETS as f32).min(BUCKETS - 1);
        let mut level = usize::from(self.coarse[bucket]);
        for _ in 0..STEPS {
            level += usize::from(v >= self.upper[level.min(LEVELS - 1)]);
        }
        level.min(LEVELS - 1) as u16
    }

    /// The thresholds, for tests.
    #[cfg(test)]
    pub(crate) fn thresholds(&self) -> &[f32] {
        &self.upper[..LEVELS - 1]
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

    fn sweep<const L: usize, const B: usize, const S: usize>(
        q: &Quantizer<L, B, S>,
        ulps: u32,
        steps: u32,
    ) {
        let max = (L - 1) as u32;
        for &t in q.thresholds() {
            for v in around(t, ulps) {
                assert_eq!(q.level(v), reference(max, v), "{max} {v}");
            }
        }
        for i in 0..=steps {
            let v = i as f32 / steps as f32;
            assert_eq!(q.level(v), reference(max, v), "{max} {v}");
        }
        for v in [-1.0, -0.0, 1.5, f32::INFINITY, f32::NEG_INFINITY] {
            assert_eq!(q.level(v), reference(max, v), "{v}");
        }
        assert_eq!(q.level(f32::NAN), 0);
    }

    #[test]
    fn the_quantisers_equal_the_reference_around_every_threshold_and_on_a_sweep() {
        let q8 = Quantizer8::new();
        assert_eq!(q8.steps(), 1);
        sweep(&q8, 64, 1 << 22);
        let q16 = Quantizer16::new();
        assert_eq!(q16.steps(), 4);
        sweep(&q16, 3, 1 << 20);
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
                // Every level's own value comes back.
                assert_eq!(u32::from(round_unit(k as f32 * (1.0 / m), m)), k);
            }
            [-1.0, 1.5, f32::INFINITY, f32::NEG_INFINITY]
                .into_iter()
                .for_each(check);
            assert_eq!(round_unit(f32::NAN, m), 0);
        }
    }
}
