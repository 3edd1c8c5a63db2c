//! The reconstruction filters: a closed set of 1-D kernels, each a function of the distance `x`
//! (in source pixels at scale 1) with a support radius outside which it is exactly 0.
//!
//! The kernels are the textbook ones, unnormalised except the Gaussian (given with its
//! `1 / (σ√(2π))` factor so that, like every other kernel here, it has unit area and can be
//! compared with the others on a plot). Weight tables normalise whatever they sample
//! (`weights.rs`), so a kernel's absolute scale never reaches the pixels.
//!
//! The cubics are the Mitchell–Netravali family `k(B, C)` (Mitchell & Netravali, *Reconstruction
//! Filters in Computer Graphics*, 1988): Hermite (0, 0), B-spline (1, 0), Mitchell (1/3, 1/3),
//! Catmull–Rom (0, 1/2). Every member sums to 1 over integer shifts, which is why their upsampled
//! impulse responses are the curves themselves.
//!
//! A Gaussian carries its standard deviation: `gaussian:0.8` on the command line (plain `gaussian`
//! is σ = 0.5, ImageMagick's default), cut at 4σ where the curve is 0.03 % of its peak. One
//! spelling, in the filter's own name, so every place that takes a filter (`resize --filter`,
//! `filters --plot`, later `rotate`) takes a Gaussian the same way.

use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

/// A 1-D reconstruction kernel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Filter {
    /// Point sampling: the nearest source pixel, never stretched, so shrinking aliases.
    Nearest,
    /// The unit box: an area average when shrinking.
    Box,
    /// The tent `1 − |x|`: bilinear interpolation.
    Triangle,
    /// The cubic with zero slope at the samples, `B = C = 0`.
    Hermite,
    /// The cubic B-spline, `B = 1, C = 0`.
    BSpline,
    /// Mitchell–Netravali, `B = C = 1/3`.
    Mitchell,
    /// The interpolating cubic, `B = 0, C = 1/2`.
    CatmullRom,
    /// Sinc windowed by sinc, 2 lobes.
    Lanczos2,
    /// Sinc windowed by sinc, 3 lobes.
    Lanczos3,
    /// Sinc windowed by sinc, 4 lobes.
    Lanczos4,
    /// The unit-area Gaussian of a standard deviation, cut at 4σ.
    Gaussian(Sigma),
}

/// The standard deviation of a [`Filter::Gaussian`], in source pixels: a finite number from
/// [`Sigma::MIN`] to [`Sigma::MAX`].
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct Sigma(f64);

impl Sigma {
    /// The smallest sigma: its 4σ support, 0.8, still reaches the nearest source pixel of any
    /// point, so no output pixel can be left without a tap.
    pub const MIN: f64 = 0.2;
    /// The largest sigma: a resize filter, not a blur (blurring is `convolve`'s job).
    pub const MAX: f64 = 64.0;
    /// The sigma of a plain `gaussian`, as in ImageMagick.
    pub const DEFAULT: Sigma = Sigma(0.5);

    /// A sigma, if `value` is a finite number in [`Sigma::MIN`, `Sigma::MAX`].
    pub fn new(value: f64) -> Result<Sigma, FilterError> {
        if (Sigma::MIN..=Sigma::MAX).contains(&value) {
            Ok(Sigma(value))
        } else {
            Err(FilterError::Sigma {
                text: value.to_string(),
            })
        }
    }

    /// The standard deviation in source pixels.
    pub fn get(self) -> f64 {
        self.0
    }
}

/// Why a filter name was not understood.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FilterError {
    /// Not a filter name.
    #[error("unknown filter '{name}': expected one of {}", Filter::names())]
    Unknown {
        /// What was given.
        name: String,
    },
    /// A Gaussian sigma that is not a number in range.
    #[error(
        "invalid gaussian sigma '{text}': expected a number from {} to {}, like gaussian:0.8",
        Sigma::MIN,
        Sigma::MAX
    )]
    Sigma {
        /// What was given.
        text: String,
    },
}

impl Filter {
    /// Every filter in documentation order, the Gaussian at its default sigma.
    pub const ALL: [Filter; 11] = [
        Filter::Nearest,
        Filter::Box,
        Filter::Triangle,
        Filter::Hermite,
        Filter::BSpline,
        Filter::Mitchell,
        Filter::CatmullRom,
        Filter::Lanczos2,
        Filter::Lanczos3,
        Filter::Lanczos4,
        Filter::Gaussian(Sigma::DEFAULT),
    ];

    /// The filter for an axis going from `src_len` to `dst_len` samples when none is chosen:
    /// Lanczos 3 when shrinking (sharp, and antialiased because the kernel is stretched),
    /// Mitchell when enlarging (Mitchell and Netravali's own recommendation for reconstruction and
    /// ImageMagick's default there: Lanczos and Catmull–Rom ring visibly at magnified edges).
    pub fn default_for(src_len: usize, dst_len: usize) -> Filter {
        if dst_len > src_len {
            Filter::Mitchell
        } else {
            Filter::Lanczos3
        }
    }

    /// The command-line name of the family (`gaussian` without its sigma; [`fmt::Display`]
    /// gives the full spelling).
    pub fn name(self) -> &'static str {
        match self {
            Filter::Nearest => "nearest",
            Filter::Box => "box",
            Filter::Triangle => "triangle",
            Filter::Hermite => "hermite",
            Filter::BSpline => "bspline",
            Filter::Mitchell => "mitchell",
            Filter::CatmullRom => "catmull-rom",
            Filter::Lanczos2 => "lanczos2",
            Filter::Lanczos3 => "lanczos3",
            Filter::Lanczos4 => "lanczos4",
            Filter::Gaussian(_) => "gaussian",
        }
    }

    /// One line on what the filter does and when to use it.
    pub fn description(self) -> &'static str {
        match self {
            Filter::Nearest => "point sampling: copies the nearest pixel; aliases when shrinking",
            Filter::Box => "area average when shrinking; blocky when enlarging",
            Filter::Triangle => "bilinear: soft, never rings",
            Filter::Hermite => "smooth cubic (B = C = 0), flat at the samples; never rings",
            Filter::BSpline => "cubic B-spline (B = 1, C = 0): very smooth and blurry; never rings",
            Filter::Mitchell => {
                "Mitchell-Netravali (B = C = 1/3): blur and ringing balanced; default when enlarging"
            }
            Filter::CatmullRom => "interpolating cubic (B = 0, C = 1/2): sharper, rings a little",
            Filter::Lanczos2 => "windowed sinc, 2 lobes: sharp, mild ringing",
            Filter::Lanczos3 => {
                "windowed sinc, 3 lobes: sharp, keeps detail; default when shrinking"
            }
            Filter::Lanczos4 => "windowed sinc, 4 lobes: sharpest, rings most",
            Filter::Gaussian(_) => "Gaussian, sigma in pixels (gaussian:SIGMA), cut at 4 sigma",
        }
    }

    /// The support radius at scale 1: `eval(x)` is 0 for every `|x| > support()`.
    pub fn support(self) -> f64 {
        match self {
            Filter::Nearest | Filter::Box => 0.5,
            Filter::Triangle | Filter::Hermite => 1.0,
            Filter::BSpline | Filter::Mitchell | Filter::CatmullRom | Filter::Lanczos2 => 2.0,
            Filter::Lanczos3 => 3.0,
            Filter::Lanczos4 => 4.0,
            Filter::Gaussian(sigma) => 4.0 * sigma.0,
        }
    }

    /// Whether the filter is point sampling: a weight table gives each output pixel the one
    /// source pixel under its centre and never stretches the kernel when shrinking.
    pub fn is_point_sampling(self) -> bool {
        self == Filter::Nearest
    }

    /// The kernel at distance `x` (in source pixels at scale 1). The box and nearest kernels are
    /// half-open, `[-0.5, 0.5)`, so a point halfway between two pixels belongs to one of them.
    pub fn eval(self, x: f64) -> f64 {
        let ax = x.abs();
        match self {
            Filter::Nearest | Filter::Box => f64::from(u8::from((-0.5..0.5).contains(&x))),
            Filter::Triangle => (1.0 - ax).max(0.0),
            Filter::Hermite => cubic(0.0, 0.0, ax),
            Filter::BSpline => cubic(1.0, 0.0, ax),
            Filter::Mitchell => cubic(1.0 / 3.0, 1.0 / 3.0, ax),
            Filter::CatmullRom => cubic(0.0, 0.5, ax),
            Filter::Lanczos2 => lanczos(2.0, ax),
            Filter::Lanczos3 => lanczos(3.0, ax),
            Filter::Lanczos4 => lanczos(4.0, ax),
            Filter::Gaussian(Sigma(s)) if ax < 4.0 * s => {
                (-0.5 * (x / s).powi(2)).exp() / (s * (2.0 * PI).sqrt())
            }
            Filter::Gaussian(_) => 0.0,
        }
    }

    /// The filter a command-line name stands for: one of [`Filter::ALL`]'s names, or
    /// `gaussian:SIGMA`.
    pub fn from_name(name: &str) -> Result<Filter, FilterError> {
        if let Some(text) = name.strip_prefix("gaussian:") {
            let value: f64 = text.trim().parse().map_err(|_| FilterError::Sigma {
                text: text.to_string(),
            })?;
            return Sigma::new(value)
                .map(Filter::Gaussian)
                .map_err(|_| FilterError::Sigma {
                    text: text.to_string(),
                });
        }
        Filter::ALL
            .into_iter()
            .find(|f| f.name() == name)
            .ok_or_else(|| FilterError::Unknown {
                name: name.to_string(),
            })
    }

    /// The accepted names, comma-separated, for error messages and help.
    pub fn names() -> String {
        let names: Vec<&str> = Filter::ALL.iter().map(|f| f.name()).collect();
        format!("{}[:SIGMA]", names.join(", "))
    }
}

impl fmt::Display for Filter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Filter::Gaussian(sigma) => write!(f, "gaussian:{}", sigma.0),
            other => f.write_str(other.name()),
        }
    }
}

impl FromStr for Filter {
    type Err = FilterError;

    fn from_str(s: &str) -> Result<Filter, FilterError> {
        Filter::from_name(s)
    }
}

/// The Mitchell–Netravali cubic `k(B, C)` at `x >= 0`.
fn cubic(b: f64, c: f64, x: f64) -> f64 {
    let (x2, x3) = (x * x, x * x * x);
    let v = if x < 1.0 {
        (12.0 - 9.0 * b - 6.0 * c) * x3 + (-18.0 + 12.0 * b + 6.0 * c) * x2 + (6.0 - 2.0 * b)
    } else if x < 2.0 {
        (-b - 6.0 * c) * x3
            + (6.0 * b + 30.0 * c) * x2
            + (-12.0 * b - 48.0 * c) * x
            + (8.0 * b + 24.0 * c)
    } else {
        0.0
    };
    v / 6.0
}

/// `sinc(x) · sinc(x / a)` for `x >= 0`, 0 from `a` on.
fn lanczos(a: f64, x: f64) -> f64 {
    if x >= a {
        return 0.0;
    }
    sinc(x) * sinc(x / a)
}

/// The normalised sinc, `sin(πx) / (πx)`, 1 at 0.
fn sinc(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else {
        (PI * x).sin() / (PI * x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Σ_j k(x + j) over integer shifts.
    fn shifted_sum(f: Filter, x: f64) -> f64 {
        (-10..=10).map(|j| f.eval(x + f64::from(j))).sum()
    }

    #[test]
    fn every_kernel_vanishes_at_and_beyond_its_support() {
        for f in Filter::ALL {
            let s = f.support();
            for k in 0..100 {
                let x = s + f64::from(k) * 0.05;
                assert_eq!((f.eval(x), f.eval(-x - 1e-9)), (0.0, 0.0), "{f} at ±{x}");
            }
        }
    }

    #[test]
    fn centre_values_are_the_textbook_ones() {
        let at0: Vec<f64> = Filter::ALL.iter().map(|f| f.eval(0.0)).collect();
        let gauss = 1.0 / (0.5 * (2.0 * PI).sqrt());
        let expect = [
            1.0,
            1.0,
            1.0,
            1.0,
            2.0 / 3.0,
            8.0 / 9.0,
            1.0,
            1.0,
            1.0,
            1.0,
            gauss,
        ];
        for ((f, got), want) in Filter::ALL.iter().zip(&at0).zip(expect) {
            assert!((got - want).abs() < 1e-15, "{f}: {got} vs {want}");
        }
        // Catmull–Rom and Lanczos interpolate: zero at every other integer.
        for f in [
            Filter::CatmullRom,
            Filter::Lanczos2,
            Filter::Lanczos3,
            Filter::Lanczos4,
        ] {
            for j in 1..5 {
                assert!(f.eval(f64::from(j)).abs() < 1e-15, "{f} at {j}");
            }
        }
        // Mitchell at 1: (-B - 6C + 6B + 30C - 12B - 48C + 8B + 24C) / 6 = (B / 6) = 1/18.
        assert!((Filter::Mitchell.eval(1.0) - 1.0 / 18.0).abs() < 1e-15);
        // Lanczos 3 at 1.5: sinc(1.5)·sinc(0.5) = (-2/(3π))·(2/π).
        let l = -2.0 / (3.0 * PI) * (2.0 / PI);
        assert!((Filter::Lanczos3.eval(1.5) - l).abs() < 1e-15);
    }

    #[test]
    fn the_cubics_box_and_tent_sum_to_one_over_integer_shifts() {
        let exact = [
            Filter::Box,
            Filter::Triangle,
            Filter::Hermite,
            Filter::BSpline,
            Filter::Mitchell,
            Filter::CatmullRom,
        ];
        for f in exact {
            for k in 0..100 {
                let x = f64::from(k) / 100.0;
                assert!((shifted_sum(f, x) - 1.0).abs() < 1e-12, "{f} at {x}");
            }
        }
        // Lanczos only nearly (the weight tables normalise it): between the samples the shifted
        // sum strays by up to 1.9 %, 0.57 % and 0.24 % for 2, 3 and 4 lobes.
        for (f, stray) in [
            (Filter::Lanczos2, 0.018_95),
            (Filter::Lanczos3, 0.005_70),
            (Filter::Lanczos4, 0.002_43),
        ] {
            let worst = (0..100)
                .map(|k| (shifted_sum(f, f64::from(k) / 100.0) - 1.0).abs())
                .fold(0.0, f64::max);
            assert!((worst - stray).abs() < 1e-5, "{f}: {worst}");
        }
    }

    #[test]
    fn every_kernel_has_unit_area() {
        for f in Filter::ALL {
            let n = 200_000;
            let s = f.support();
            let h = 2.0 * s / f64::from(n);
            let area: f64 = (0..n)
                .map(|i| f.eval(-s + (f64::from(i) + 0.5) * h) * h)
                .sum();
            // The Gaussian loses erfc(4/√2) = 6.3e-5 beyond 4σ; the windowed sincs are off by
            // +0.98 %, -0.29 % and +0.13 % (2, 3, 4 lobes).
            let expect = match f {
                Filter::Lanczos2 => 1.009_790,
                Filter::Lanczos3 => 0.997_055,
                Filter::Lanczos4 => 1.001_256,
                Filter::Gaussian(_) => 1.0 - 6.3e-5,
                _ => 1.0,
            };
            assert!((area - expect).abs() < 2e-6, "{f}: {area}");
        }
    }

    #[test]
    fn names_parse_back_and_bad_names_say_what_was_expected() {
        for f in Filter::ALL {
            assert_eq!(Filter::from_name(&f.to_string()), Ok(f));
            assert_eq!(f.name().parse::<Filter>(), Ok(f));
        }
        let g = Filter::from_name("gaussian:0.8").unwrap();
        assert_eq!(
            (g.to_string(), g.support()),
            ("gaussian:0.8".to_string(), 3.2)
        );
        assert_eq!(
            Filter::from_name("bicubic").unwrap_err().to_string(),
            "unknown filter 'bicubic': expected one of nearest, box, triangle, hermite, bspline, \
             mitchell, catmull-rom, lanczos2, lanczos3, lanczos4, gaussian[:SIGMA]"
        );
        for bad in ["x", "0", "-1", "NaN", "inf", "100"] {
            assert_eq!(
                Filter::from_name(&format!("gaussian:{bad}"))
                    .unwrap_err()
                    .to_string(),
                format!(
                    "invalid gaussian sigma '{bad}': expected a number from 0.2 to 64, like \
                     gaussian:0.8"
                )
            );
        }
    }

    #[test]
    fn defaults_shrink_with_lanczos3_and_enlarge_with_mitchell() {
        assert_eq!(Filter::default_for(100, 50), Filter::Lanczos3);
        assert_eq!(Filter::default_for(100, 100), Filter::Lanczos3);
        assert_eq!(Filter::default_for(100, 101), Filter::Mitchell);
    }
}
