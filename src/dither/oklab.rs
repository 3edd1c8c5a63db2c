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

/// Linear sRGB to cone responses (Björn Ottosson's first matrix, as `palette`). Every entry is
/// positive, so over a box of colours each response is smallest at the box's low corner.
const TO_LMS: [[f32; 3]; 3] = [
    [0.412_221_46, 0.536_332_55, 0.051_445_995],
    [0.211_903_5, 0.680_699_5, 0.107_396_96],
    [0.088_302_46, 0.281_718_85, 0.629_978_7],
];

/// Cube-rooted cone responses to Oklab (the second matrix).
const TO_LAB: [[f32; 3]; 3] = [
    [0.210_454_26, 0.793_617_8, -0.004_072_047],
    [1.977_998_5, -2.428_592_2, 0.450_593_7],
    [0.025_904_037, 0.782_771_77, -0.808_675_77],
];

/// A bound on how far [`TO_LAB`] stretches a vector: its Frobenius norm (3.45), rounded up.
const TO_LAB_NORM: f32 = 3.5;

#[inline]
fn apply(m: &[[f32; 3]; 3], v: [f32; 3]) -> [f32; 3] {
    m.map(|row| row[0] * v[0] + row[1] * v[1] + row[2] * v[2])
}

/// Oklab `[L, a, b]` of a linear-light sRGB colour in the unit cube (Björn Ottosson's
/// matrices, as `palette`; negative cone responses, which the cube cannot give, count as 0).
#[inline]
pub fn from_linear(rgb: [f32; 3]) -> [f32; 3] {
    let [l, m, s] = apply(&TO_LMS, rgb);
    let [l, m, s, _] = cbrt4([l, m, s, 0.0].map(|v| v.max(0.0)));
    apply(&TO_LAB, [l, m, s])
}

/// An affine stand-in for [`from_linear`] over the box `lo..=hi` of linear colours: rows
/// `[a, b, c, t]` with `from_linear(q)[i] ≈ a·q₀ + b·q₁ + c·q₂ + t`, and a bound on the
/// Euclidean distance between the two anywhere in the box (in exact arithmetic; the caller
/// adds slack for rounding and for [`cbrt4`]). `None` where a cone response reaches 0 in the
/// box, where the cube root's slope is unbounded.
///
/// The stand-in is the tangent at the box's centre. Per cone response `x`, linear in the colour
/// and so within `w` of its centre value `c` over the box, Taylor's theorem bounds the tangent's
/// error by `½·max|∛''|·w² = ⅑·lo^(−5/3)·w²`, the second derivative being largest in size at
/// the smallest response `lo` (at the box's low corner, the matrix being positive); the second
/// matrix stretches that error vector by at most [`TO_LAB_NORM`].
pub fn tangent(lo: [f32; 3], hi: [f32; 3]) -> Option<([[f32; 4]; 3], f32)> {
    let centre: [f32; 3] = std::array::from_fn(|i| 0.5 * (lo[i] + hi[i]));
    let (low, mid, high) = (
        apply(&TO_LMS, lo),
        apply(&TO_LMS, centre),
        apply(&TO_LMS, hi),
    );
    if low.iter().any(|&x| x <= 0.0) {
        return None;
    }
    let mut error2 = 0.0;
    // d∛x/dx at the centre response, per cone.
    let mut slope = [0.0; 3];
    for k in 0..3 {
        let (x, w) = (mid[k] as f64, 0.5 * (high[k] - low[k]) as f64);
        slope[k] = x.cbrt() / (3.0 * x);
        error2 += ((low[k] as f64).powf(-5.0 / 3.0) * w * w / 9.0).powi(2);
    }
    let root = mid.map(|x| (x as f64).cbrt());
    let value = apply(&TO_LAB, root.map(|r| r as f32));
    let rows = std::array::from_fn(|i| {
        // Row i of TO_LAB · diag(slope) · TO_LMS.
        let a: [f32; 3] = std::array::from_fn(|j| {
            (0..3)
                .map(|k| TO_LAB[i][k] as f64 * slope[k] * TO_LMS[k][j] as f64)
                .sum::<f64>() as f32
        });
        let t = value[i] - (a[0] * centre[0] + a[1] * centre[1] + a[2] * centre[2]);
        [a[0], a[1], a[2], t]
    });
    Some((rows, TO_LAB_NORM * error2.sqrt() as f32))
}

#[cfg(test)]
mod tests {
    use palette::convert::FromColorUnclamped;
    use palette::{LinSrgb, Oklab};
    use rand::{Rng, SeedableRng, rngs::StdRng};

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
    fn the_tangent_stays_within_its_bound() {
        let mut rng = StdRng::seed_from_u64(3);
        let mut tightest: f32 = 0.0;
        for _ in 0..2000 {
            let side = [1.0 / 64.0, 1.0 / 16.0][rng.random_range(0..2)];
            let lo: [f32; 3] = std::array::from_fn(|_| rng.random::<f32>() * (1.0 - side));
            let hi = lo.map(|v| v + side);
            let Some((rows, bound)) = tangent(lo, hi) else {
                continue;
            };
            for _ in 0..20 {
                let q: [f32; 3] = std::array::from_fn(|i| lo[i] + rng.random::<f32>() * side);
                let exact = Oklab::from_color_unclamped(LinSrgb::new(q[0], q[1], q[2]));
                let e = [exact.l, exact.a, exact.b];
                let miss = (0..3)
                    .map(|i| {
                        let r = rows[i];
                        (r[0] * q[0] + r[1] * q[1] + r[2] * q[2] + r[3] - e[i]).powi(2)
                    })
                    .sum::<f32>()
                    .sqrt();
                assert!(miss <= bound + 2e-6, "{lo:?} {q:?}: {miss} > {bound}");
                tightest = tightest.max(miss / (bound + 2e-6));
            }
        }
        // The bound is not wildly loose either: some errors come within 10x of it.
        assert!(tightest > 0.1, "{tightest}");
        assert!(tangent([0.0; 3], [1.0 / 64.0; 3]).is_none());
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
