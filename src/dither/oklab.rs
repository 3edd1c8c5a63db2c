//! Linear sRGB to Oklab for the nearest-colour search, with a cube root cheaper than `cbrtf`.
//!
//! Error diffusion asks for the nearest colour of a value that was never seen before (the pixel
//! plus its accumulated error), so every query in a grid cell with several candidates converts
//! to Oklab: three cube roots. libm's `cbrtf` is exact to the last bit, one lane at a time, and
//! cost 20 % of a whole `toolkit dither` run (perf); [`cbrt4`] does the three lanes at once
//! with multiplications only, within 4·10⁻⁷ relative of the exact root on every octave (the
//! tests check it), so it agrees with [`palette`]'s Oklab to 10⁻⁶. The search only needs the
//! same function on both sides: palette colours and queries both use this one.

/// The bit-pattern guess of `x^(-1/3)`: subtracting a third of the bits divides the exponent
/// by −3; the constant (found by search over [1, 8)) puts every guess within 3.5 %.
const INVERSE_CBRT_GUESS: u32 = 0x54a2_3280;

/// Cube roots of four non-negative lanes (within 4·10⁻⁷ relative of the exact root; 0 for 0).
///
/// Newton's iteration for `y = x^(-1/3)`, `y ← y·(4 − x·y³)/3`, needs no division and squares
/// the error each step (3.5 % → 2·10⁻³ → 7·10⁻⁶ → f32 rounding); then `∛x = x·y²`. Written on
/// four lanes of plain arrays so the compiler keeps them in one SIMD register.
#[inline]
pub fn cbrt4(x: [f32; 4]) -> [f32; 4] {
    // A third of the bits through f32 (exact to 2⁻²³ relative, far below the guess's 3.5 %),
    // so all four lanes stay in one vector register: integer division by 3 does not vectorise.
    let mut y = x.map(|v| {
        let third = (v.to_bits() as i32 as f32 * (1.0 / 3.0)) as i32;
        f32::from_bits((INVERSE_CBRT_GUESS as i32).wrapping_sub(third) as u32)
    });
    for _ in 0..3 {
        y = std::array::from_fn(|i| y[i] * (4.0 - x[i] * y[i] * y[i] * y[i]) * (1.0 / 3.0));
    }
    std::array::from_fn(|i| x[i] * y[i] * y[i])
}

/// Cube root, odd like `f32::cbrt` (one lane of [`cbrt4`]).
pub fn cbrt(v: f32) -> f32 {
    cbrt4([v.abs(), 0.0, 0.0, 0.0])[0].copysign(v)
}

/// Oklab `[L, a, b]` of a linear-light sRGB colour in the unit cube (Björn Ottosson's
/// matrices, as `palette`; negative cone responses, which the cube cannot give, count as 0).
#[inline]
pub fn from_linear([r, g, b]: [f32; 3]) -> [f32; 3] {
    let lms = [
        0.412_221_46 * r + 0.536_332_55 * g + 0.051_445_995 * b,
        0.211_903_5 * r + 0.680_699_5 * g + 0.107_396_96 * b,
        0.088_302_46 * r + 0.281_718_85 * g + 0.629_978_7 * b,
        0.0,
    ];
    let [l, m, s, _] = cbrt4(lms.map(|v| v.max(0.0)));
    [
        0.210_454_26 * l + 0.793_617_8 * m - 0.004_072_047 * s,
        1.977_998_5 * l - 2.428_592_2 * m + 0.450_593_7 * s,
        0.025_904_037 * l + 0.782_771_77 * m - 0.808_675_77 * s,
    ]
}

#[cfg(test)]
mod tests {
    use palette::convert::FromColorUnclamped;
    use palette::{LinSrgb, Oklab};

    use super::*;

    #[test]
    fn cube_root_is_within_4e_7_relative_on_every_octave() {
        let mut worst: f64 = 0.0;
        // 2^-40 .. 2^8, 4096 mantissas per octave.
        for e in -40..8 {
            for k in 0..4096 {
                let x = (1.0 + k as f32 / 4096.0) * 2f32.powi(e);
                let exact = (x as f64).cbrt();
                worst = worst.max((cbrt(x) as f64 / exact - 1.0).abs());
            }
        }
        assert!(worst < 4e-7, "worst {worst}");
        assert_eq!(cbrt(0.0), 0.0);
        assert!((cbrt(-8.0) + 2.0).abs() < 1e-6);
    }

    #[test]
    fn oklab_matches_the_palette_crate() {
        let mut worst: f32 = 0.0;
        for i in 0..=16 {
            for j in 0..=16 {
                for k in 0..=16 {
                    let c = [i, j, k].map(|v| v as f32 / 16.0);
                    let ours = from_linear(c);
                    let theirs = Oklab::from_color_unclamped(LinSrgb::new(c[0], c[1], c[2]));
                    let d = [theirs.l, theirs.a, theirs.b];
                    for a in 0..3 {
                        worst = worst.max((ours[a] - d[a]).abs());
                    }
                }
            }
        }
        assert!(worst < 2e-6, "worst {worst}");
    }
}
