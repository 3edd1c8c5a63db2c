//! The inversion's options and the affine map they resolve to ([`Plan`]): `out = A·rgb + bias`
//! in float and in exact integer units of 10⁻⁶ of a level, with the clamp statistics it reports.

use serde::Serialize;

use crate::color::yuv::{Mat3, Matrix, mat_mul};

/// What happens to Y.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LumaMode {
    /// Set every pixel's Y to this value in [0, 1] (the lecture: 0.5).
    Set(f64),
    /// Keep each pixel's own Y: invert chroma only.
    Keep,
}

/// How out-of-range channels are brought back into [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ClampMode {
    /// Clamp each channel on its own (the lecture).
    #[default]
    Clip,
    /// Move the colour toward the grey of the same luma until it fits, keeping its hue.
    PreserveHue,
}

/// How a value in [0, 1] becomes an integer sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Quantize {
    /// Exact arithmetic, round to nearest, halves up.
    #[default]
    Round,
    /// The lecture's C arithmetic and its float-to-byte truncation, bit for bit.
    Truncate,
}

/// Everything that defines one inversion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InvertOptions {
    /// Which Y'UV matrix pair.
    pub matrix: Matrix,
    /// Set Y to a constant, or keep it.
    pub luma: LumaMode,
    /// Per-channel clip or hue-preserving clamp.
    pub clamp: ClampMode,
    /// Rounding (exact) or the lecture's truncation.
    pub quantize: Quantize,
}

impl InvertOptions {
    /// The Y the lecture sets every pixel to.
    pub const LECTURE_LUMA: f64 = 0.5;
}

impl Default for InvertOptions {
    /// The lecture: its matrices, Y = 0.5, per-channel clamp; rounded to nearest.
    fn default() -> Self {
        InvertOptions {
            matrix: Matrix::Lecture,
            luma: LumaMode::Set(InvertOptions::LECTURE_LUMA),
            clamp: ClampMode::Clip,
            quantize: Quantize::Round,
        }
    }
}

/// Invalid inversion options.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InvertError {
    /// `--luma` outside [0, 1] or not a number.
    #[error("luma {0} is out of range: expected a value in [0, 1]")]
    LumaOutOfRange(f64),
}

/// How many pixels needed clamping, per channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct ClampStats {
    /// Pixels processed.
    pub pixels: u64,
    /// Pixels whose R, G, B value was below 0 before clamping.
    pub below: [u64; 3],
    /// Pixels whose R, G, B value was above 1 before clamping.
    pub above: [u64; 3],
    /// Pixels with at least one channel out of range (the ones `preserve-hue` desaturated).
    pub out_of_gamut: u64,
}

impl ClampStats {
    pub(super) fn merge(mut self, other: ClampStats) -> ClampStats {
        self.pixels += other.pixels;
        for c in 0..3 {
            self.below[c] += other.below[c];
            self.above[c] += other.above[c];
        }
        self.out_of_gamut += other.out_of_gamut;
        self
    }
}

/// Integer units per level in the exact path.
pub(crate) const UNIT: i64 = 1_000_000;

/// The inversion resolved into the affine map it is, in float and in exact integer form.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    pub options: InvertOptions,
    pub forward: Mat3,
    pub inverse: Mat3,
    /// `out = a·rgb + bias`, channels in [0, 1].
    pub a: Mat3,
    pub bias: [f64; 3],
    /// `a` in units of 10⁻⁶ (exact for every supported matrix pair).
    pub a_int: [[i64; 3]; 3],
}

impl Plan {
    pub fn new(options: InvertOptions) -> Result<Plan, InvertError> {
        let (d, l) = match options.luma {
            LumaMode::Set(l) if (0.0..=1.0).contains(&l) => ([0.0, -1.0, -1.0], l),
            LumaMode::Set(l) => return Err(InvertError::LumaOutOfRange(l)),
            LumaMode::Keep => ([1.0, -1.0, -1.0], 0.0),
        };
        let forward = options.matrix.forward();
        let inverse = options.matrix.inverse();
        let dm: Mat3 = std::array::from_fn(|i| forward[i].map(|v| v * d[i]));
        let a = mat_mul(&inverse, &dm);
        let bias = std::array::from_fn(|c| inverse[c][0] * l);
        let a_int = a.map(|row| row.map(|v| (v * UNIT as f64).round() as i64));
        Ok(Plan {
            options,
            forward,
            inverse,
            a,
            bias,
            a_int,
        })
    }

    /// The bias in 10⁻⁶ units of a level for samples whose full scale is `max`.
    pub fn bias_int(&self, max: i64) -> [i64; 3] {
        self.bias.map(|b| (b * (max * UNIT) as f64).round() as i64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::yuv::Matrix;

    #[test]
    fn integer_matrix_is_exact_for_every_pair_and_mode() {
        for matrix in Matrix::ALL {
            for luma in [LumaMode::Set(0.5), LumaMode::Keep] {
                let plan = Plan::new(InvertOptions {
                    matrix,
                    luma,
                    ..Default::default()
                })
                .unwrap();
                for c in 0..3 {
                    for k in 0..3 {
                        let snapped = plan.a_int[c][k] as f64 / UNIT as f64;
                        assert!(
                            (snapped - plan.a[c][k]).abs() < 1e-12,
                            "{matrix:?} {luma:?} a[{c}][{k}] = {} is not on the 1e-6 grid",
                            plan.a[c][k]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn default_is_half_plus_luma_minus_channel_for_exact_pairs() {
        // out_c = 0.5 + Y − C: A = −I + 1·[Kr Kg Kb].
        let plan = Plan::new(InvertOptions {
            matrix: Matrix::Bt601,
            ..Default::default()
        })
        .unwrap();
        let k = [299_000, 587_000, 114_000];
        for (c, row) in plan.a_int.iter().enumerate() {
            for (j, (&got, &kj)) in row.iter().zip(&k).enumerate() {
                assert_eq!(got, kj - if c == j { UNIT } else { 0 });
            }
        }
        assert_eq!(plan.bias_int(255), [127_500_000; 3]);
    }

    #[test]
    fn luma_out_of_range_is_an_error() {
        for bad in [-0.1, 1.5, f64::NAN] {
            let err = Plan::new(InvertOptions {
                luma: LumaMode::Set(bad),
                ..Default::default()
            })
            .unwrap_err();
            assert!(err.to_string().contains("expected a value in [0, 1]"));
        }
    }
}
