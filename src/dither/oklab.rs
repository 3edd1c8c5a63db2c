//! Linear sRGB to Oklab for the nearest-colour search, with a cube root cheaper than `cbrtf`.
//!
//! Error diffusion asks for the nearest colour of a value that was never seen before (the pixel
//! plus its accumulated error), so a query in a grid cell with several candidates needs its
//! Oklab: three cube roots. Most get it from [`from_linear_by_chords`], a table of chords with
//! an error bound; the rest, and the palette colours, convert exactly. libm's `cbrtf` is exact to the last bit, one lane at a time, and
//! cost 20 % of a whole `toolkit dither` run (perf); [`cbrt4`] does the three lanes at once
//! with multiplications only, within 4·10⁻⁷ relative of the exact root on every octave (the
//! tests check it), so it agrees with [`palette`]'s Oklab to 10⁻⁶. The search only needs the
//! same function on both sides: palette colours and queries both use this one.

/// The bit-pattern guess of `x^(-1/3)`: subtracting a third of the bits divides the exponent
/// by −3; the constant (found by search over [1, 8)) puts every guess within 3.5 %.
pub(crate) const INVERSE_CBRT_GUESS: u32 = 0x54a2_3280;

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
pub(crate) const TO_LMS: [[f32; 3]; 3] = [
    [0.412_221_46, 0.536_332_55, 0.051_445_995],
    [0.211_903_5, 0.680_699_5, 0.107_396_96],
    [0.088_302_46, 0.281_718_85, 0.629_978_7],
];

/// Cube-rooted cone responses to Oklab (the second matrix).
pub(crate) const TO_LAB: [[f32; 3]; 3] = [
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

/// Mantissa bits that pick a chord of [`Chords`] within an octave: 32 chords per octave.
const CHORD_BITS: u32 = 5;
/// Octaves of cone response the chords cover, `2^-24 ..= 2` (the unit cube's responses are at
/// most 1); below, one chord from 0; above, none.
const CHORD_OCTAVES: i32 = 25;

/// The cube root as a table of chords, for a cheap Oklab with a known error bound.
///
/// On each interval `[x₀, x₁]` (32 per octave of `x`, so indexed by the float's exponent and
/// top mantissa bits), `∛x ≈ a + b·x` with `b` the chord's slope. The cube root is concave, so
/// it lies above its chord, furthest at `x*` where its slope equals the chord's,
/// `x* = (3b)^(−3/2)`: that distance is the interval's exact error bound (about
/// `3·10⁻⁵·∛x`), kept with each chord.
struct Chords {
    /// Per interval: intercept, slope, and the largest error.
    table: Vec<[f32; 3]>,
}

impl Chords {
    fn new() -> Chords {
        let per = 1usize << CHORD_BITS;
        let low = 2f64.powi(1 - CHORD_OCTAVES);
        let chord = |x0: f64, x1: f64| {
            let (c0, c1) = (x0.cbrt(), x1.cbrt());
            let b = (c1 - c0) / (x1 - x0);
            let a = c0 - b * x0;
            let at = (3.0 * b).powf(-1.5);
            let err = at.cbrt() - (a + b * at);
            [a as f32, b as f32, err as f32 * 1.001 + 1e-9]
        };
        let mut table = vec![chord(0.0, low)];
        for octave in 0..CHORD_OCTAVES {
            let base = low * 2f64.powi(octave);
            for k in 0..per {
                let step = base / per as f64;
                table.push(chord(base + k as f64 * step, base + (k + 1) as f64 * step));
            }
        }
        // Above the covered range: no bound.
        table.push([0.0, 0.0, f32::INFINITY]);
        Chords { table }
    }

    /// The chord for `x ≥ 0`.
    #[inline]
    fn of(&self, x: f32) -> [f32; 3] {
        // The octaves start at 2^(1 - CHORD_OCTAVES): exponent bits 128 - CHORD_OCTAVES.
        let first = ((128 - CHORD_OCTAVES) as u32) << CHORD_BITS;
        let key = x.to_bits() >> (23 - CHORD_BITS);
        let i = (key + 1).saturating_sub(first) as usize;
        self.table[i.min(self.table.len() - 1)]
    }
}

/// [`from_linear`] by chords instead of cube roots, with a bound on its Euclidean distance
/// from the exact Oklab (in exact arithmetic; callers add slack for rounding and for
/// [`cbrt4`]'s error): the chords' errors per cone, stretched by at most [`TO_LAB_NORM`]. The
/// bound is infinite for responses beyond the table.
#[inline]
pub fn from_linear_by_chords(rgb: [f32; 3]) -> ([f32; 3], f32) {
    static CHORDS: std::sync::OnceLock<Chords> = std::sync::OnceLock::new();
    let chords = CHORDS.get_or_init(Chords::new);
    let lms = apply(&TO_LMS, rgb).map(|v| v.max(0.0));
    let [l, m, s] = lms.map(|x| chords.of(x));
    let root = [
        l[0] + l[1] * lms[0],
        m[0] + m[1] * lms[1],
        s[0] + s[1] * lms[2],
    ];
    (apply(&TO_LAB, root), TO_LAB_NORM * (l[2] + m[2] + s[2]))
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
    fn chords_stay_within_their_bound() {
        let mut rng = StdRng::seed_from_u64(3);
        let mut tightest: f32 = 0.0;
        let mut worst_bound: f32 = 0.0;
        for n in 0..200_000 {
            // Dark colours, where the cube root bends hardest, and the whole cube.
            let scale = [1.0, 0.02, 1e-5][n % 3];
            let q: [f32; 3] = std::array::from_fn(|_| rng.random::<f32>() * scale);
            let (near, bound) = from_linear_by_chords(q);
            let exact =
                Oklab::from_color_unclamped(LinSrgb::new(q[0] as f64, q[1] as f64, q[2] as f64));
            let miss = [exact.l, exact.a, exact.b]
                .iter()
                .zip(near)
                .map(|(e, n)| (e - n as f64).powi(2))
                .sum::<f64>()
                .sqrt() as f32;
            assert!(miss <= bound + 1e-6, "{q:?}: {miss} > {bound}");
            tightest = tightest.max(miss / (bound + 1e-6));
            if scale == 1.0 {
                worst_bound = worst_bound.max(bound);
            }
        }
        // The bound is not loose either: some errors come within 4x of it; and over the
        // cube's brighter part it stays small (about 3e-5 per unit of cube root, 3 cones).
        assert!(tightest > 0.25, "{tightest}");
        assert!(worst_bound < 4e-4, "{worst_bound}");
        assert_eq!(from_linear_by_chords([3.0; 3]).1, f32::INFINITY);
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
