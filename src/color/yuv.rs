//! Y'UV matrix pairs: the lecture's rounded coefficients, and the exact BT.601 and BT.709 pairs.
//!
//! The lecture (its formulas: the README's `toolkit yuv-invert` section) gives both directions
//! to three decimals; rounded that way they are not inverses of each other, so RGB → YUV → RGB
//! moves colours slightly. The BT.601 and BT.709 pairs here are built from their luma weights
//! (Kr, Kb) and the lecture's chroma ranges (Umax = 0.436, Vmax = 0.615), with the inverse
//! derived exactly, so their round trip is the identity up to floating-point rounding.
//! [`round_trip_error`] measures each pair over every 8-bit colour.

use rayon::prelude::*;
use serde::Serialize;

/// A 3x3 matrix as rows, acting on column vectors (R, G, B) or (Y, U, V).
pub type Mat3 = [[f64; 3]; 3];

/// Which Y'UV matrix pair to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Matrix {
    /// The lecture's coefficients exactly as printed (three decimals, not exact inverses).
    #[default]
    Lecture,
    /// BT.601 luma weights (Kr = 0.299, Kb = 0.114) with an exact inverse.
    Bt601,
    /// BT.709 luma weights (Kr = 0.2126, Kb = 0.0722) with an exact inverse.
    Bt709,
}

/// The lecture's chroma range for U (the maximum of |U| over the RGB cube).
const U_MAX: f64 = 0.436;
/// The lecture's chroma range for V.
const V_MAX: f64 = 0.615;

impl Matrix {
    /// Every matrix pair, in documentation order.
    pub const ALL: [Matrix; 3] = [Matrix::Lecture, Matrix::Bt601, Matrix::Bt709];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Matrix::Lecture => "lecture",
            Matrix::Bt601 => "bt601",
            Matrix::Bt709 => "bt709",
        }
    }

    /// RGB → YUV.
    pub fn forward(self) -> Mat3 {
        match self {
            Matrix::Lecture => [
                [0.299, 0.587, 0.114],
                [-0.147, -0.289, 0.436],
                [0.615, -0.515, -0.100],
            ],
            Matrix::Bt601 => exact_forward(0.299, 0.114),
            Matrix::Bt709 => exact_forward(0.2126, 0.0722),
        }
    }

    /// YUV → RGB.
    pub fn inverse(self) -> Mat3 {
        match self {
            Matrix::Lecture => [[1.0, 0.0, 1.140], [1.0, -0.395, -0.581], [1.0, 2.032, 0.0]],
            Matrix::Bt601 => exact_inverse(0.299, 0.114),
            Matrix::Bt709 => exact_inverse(0.2126, 0.0722),
        }
    }
}

/// Y = Kr R + Kg G + Kb B, U = Umax (B − Y)/(1 − Kb), V = Vmax (R − Y)/(1 − Kr).
fn exact_forward(kr: f64, kb: f64) -> Mat3 {
    let kg = 1.0 - kr - kb;
    let su = U_MAX / (1.0 - kb);
    let sv = V_MAX / (1.0 - kr);
    [
        [kr, kg, kb],
        [-su * kr, -su * kg, su * (1.0 - kb)],
        [sv * (1.0 - kr), -sv * kg, -sv * kb],
    ]
}

/// The inverse of [`exact_forward`], solved by hand: R = Y + V (1 − Kr)/Vmax,
/// B = Y + U (1 − Kb)/Umax, G = (Y − Kr R − Kb B)/Kg.
fn exact_inverse(kr: f64, kb: f64) -> Mat3 {
    let kg = 1.0 - kr - kb;
    let ru = (1.0 - kb) / U_MAX;
    let rv = (1.0 - kr) / V_MAX;
    [
        [1.0, 0.0, rv],
        [1.0, -kb * ru / kg, -kr * rv / kg],
        [1.0, ru, 0.0],
    ]
}

/// `a · b`.
pub fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

/// `m · v`.
pub fn mat_vec(m: &Mat3, v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

/// How far RGB → YUV → RGB moves colours, measured over all 2^24 8-bit colours.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RoundTrip {
    /// The matrix pair measured.
    pub matrix: Matrix,
    /// Largest |out − in| of any channel, in 8-bit levels, before quantisation.
    pub max_abs_levels: f64,
    /// Root-mean-square of out − in over all channels, in 8-bit levels.
    pub rms_levels: f64,
    /// Colours whose round trip, rounded to 8 bits, is not the input colour.
    pub changed_colours: u64,
}

/// Measure the round trip of `matrix` over every 8-bit RGB colour (exhaustive, 16.7M colours).
pub fn round_trip_error(matrix: Matrix) -> RoundTrip {
    let m = mat_mul(&matrix.inverse(), &matrix.forward());
    let (max, sum_sq, changed) = (0u32..256)
        .into_par_iter()
        .map(|r| {
            let mut acc = (0.0f64, 0.0f64, 0u64);
            for g in 0..256u32 {
                for b in 0..256u32 {
                    let input = [r, g, b].map(f64::from);
                    let out = mat_vec(&m, input);
                    let mut moved = false;
                    for c in 0..3 {
                        let d = out[c] - input[c];
                        acc.0 = acc.0.max(d.abs());
                        acc.1 += d * d;
                        moved |= out[c].round().clamp(0.0, 255.0) != input[c];
                    }
                    acc.2 += u64::from(moved);
                }
            }
            acc
        })
        .reduce(
            || (0.0, 0.0, 0),
            |a, b| (a.0.max(b.0), a.1 + b.1, a.2 + b.2),
        );
    RoundTrip {
        matrix,
        max_abs_levels: max,
        rms_levels: (sum_sq / (3.0 * 16_777_216.0)).sqrt(),
        changed_colours: changed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn max_off_identity(m: &Mat3) -> f64 {
        let mut worst = 0.0f64;
        for (i, row) in m.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                worst = worst.max((v - f64::from(u8::from(i == j))).abs());
            }
        }
        worst
    }

    #[test]
    fn exact_pairs_are_inverses() {
        for m in [Matrix::Bt601, Matrix::Bt709] {
            let p = mat_mul(&m.inverse(), &m.forward());
            assert!(max_off_identity(&p) < 1e-14, "{m:?}: {p:?}");
        }
    }

    #[test]
    fn lecture_pair_is_not_an_exact_inverse() {
        let p = mat_mul(&Matrix::Lecture.inverse(), &Matrix::Lecture.forward());
        let off = max_off_identity(&p);
        assert!(off > 1e-4 && off < 2e-3, "{off}");
    }

    #[test]
    fn bt601_forward_matches_the_lecture_to_three_decimals() {
        let (a, b) = (Matrix::Bt601.forward(), Matrix::Lecture.forward());
        for i in 0..3 {
            for j in 0..3 {
                assert!((a[i][j] - b[i][j]).abs() < 5e-4, "{i}{j}");
            }
        }
    }

    #[test]
    fn grey_has_zero_chroma_in_every_pair() {
        for m in Matrix::ALL {
            let f = m.forward();
            assert!((f[0].iter().sum::<f64>() - 1.0).abs() < 1e-15);
            assert!(f[1].iter().sum::<f64>().abs() < 1e-15);
            assert!(f[2].iter().sum::<f64>().abs() < 1e-15);
        }
    }

    #[test]
    fn round_trip_of_exact_pairs_changes_no_colour() {
        let r = round_trip_error(Matrix::Bt709);
        assert_eq!(r.changed_colours, 0);
        assert!(r.max_abs_levels < 1e-9, "{r:?}");
    }

    #[test]
    fn round_trip_of_lecture_pair_is_measured() {
        let r = round_trip_error(Matrix::Lecture);
        // The exhaustive measurement documented in the README: the lecture's rounded pair moves
        // colours by up to 0.094 of an 8-bit level (24 levels at 16 bits), never enough to change
        // an 8-bit colour after rounding.
        assert!((r.max_abs_levels - 0.09435).abs() < 1e-6, "{r:?}");
        assert!((r.rms_levels - 0.02648).abs() < 1e-4, "{r:?}");
        assert_eq!(r.changed_colours, 0, "{r:?}");
    }
}
