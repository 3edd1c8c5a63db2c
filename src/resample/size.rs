//! The output size of a resize: from a width, a height, both (with a fit), or a scale factor.
//!
//! One dimension given keeps the aspect ratio (the other rounds to nearest, at least 1). Both
//! given (`--width` and `--height`, or `WxH`) are a box, and the fit says how the image goes in:
//!
//! * `contain` (the default): the largest size that fits inside the box keeping the aspect ratio,
//!   so nothing is cropped or distorted (ImageMagick's `-resize WxH`, libvips' thumbnail);
//! * `cover`: exactly the box, scaled to cover it and the overflow cropped equally from both sides.
//!   The crop is a [`Region`] of the source in continuous coordinates, which the weight tables
//!   sample directly: no rounding to whole pixels, no second resampling;
//! * `fill`: exactly the box, each axis scaled on its own (distorts unless the ratios agree).
//!
//! A scale multiplies both dimensions (rounded, at least 1). Every result is checked against a
//! pixel budget before anything is allocated.

use std::fmt;

/// How an image goes into a `WxH` box.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Fit {
    /// Inside the box, aspect kept.
    #[default]
    Contain,
    /// Covering the box, aspect kept, overflow cropped from the centre.
    Cover,
    /// Exactly the box, aspect not kept.
    Fill,
}

impl Fit {
    /// Every fit with its command-line name.
    pub const ALL: [Fit; 3] = [Fit::Contain, Fit::Cover, Fit::Fill];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Fit::Contain => "contain",
            Fit::Cover => "cover",
            Fit::Fill => "fill",
        }
    }
}

impl fmt::Display for Fit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What the user asked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SizeSpec {
    /// This width, the height keeping the aspect ratio.
    Width(u32),
    /// This height, the width keeping the aspect ratio.
    Height(u32),
    /// A box, filled according to a [`Fit`].
    Box {
        /// Box width in pixels.
        width: u32,
        /// Box height in pixels.
        height: u32,
    },
    /// Both dimensions multiplied by this factor.
    Scale(f64),
}

/// A rectangle of the source in continuous pixel coordinates (pixel `(i, j)` covers
/// `[i, i+1) × [j, j+1)`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Region {
    /// Left edge.
    pub x: f64,
    /// Top edge.
    pub y: f64,
    /// Width in source pixels.
    pub width: f64,
    /// Height in source pixels.
    pub height: f64,
}

/// The resolved output: its size and, for `cover`, the part of the source it shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// Output width in pixels.
    pub width: u32,
    /// Output height in pixels.
    pub height: u32,
    /// The source region mapped onto the output; `None` for the whole image.
    pub source: Option<Region>,
}

/// Why a target size cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SizeError {
    /// A requested dimension of 0.
    #[error("{what} is 0: expected at least 1 pixel")]
    Zero {
        /// Which dimension.
        what: &'static str,
    },
    /// A scale factor that is not a positive finite number.
    #[error("invalid scale {value}: expected a finite number greater than 0")]
    Scale {
        /// What was given.
        value: f64,
    },
    /// An output over the pixel budget (or past 2^32 - 1 on a side).
    #[error(
        "output would be {width}x{height} pixels, over the limit of {max_pixels} pixels and \
         4294967295 per side (raise it with --max-pixels)"
    )]
    TooLarge {
        /// Output width.
        width: f64,
        /// Output height.
        height: f64,
        /// The budget.
        max_pixels: u64,
    },
}

/// The output for a `src_width`×`src_height` image (both at least 1), refusing more than
/// `max_pixels` output pixels.
pub fn target(
    (src_width, src_height): (u32, u32),
    spec: SizeSpec,
    fit: Fit,
    max_pixels: u64,
) -> Result<Target, SizeError> {
    let (sw, sh) = (f64::from(src_width), f64::from(src_height));
    let nonzero = |v: u32, what| {
        if v == 0 {
            Err(SizeError::Zero { what })
        } else {
            Ok(f64::from(v))
        }
    };
    let keep = |len: f64, factor: f64| (len * factor).round().max(1.0);
    let mut source = None;
    let (width, height) = match spec {
        SizeSpec::Width(w) => {
            let w = nonzero(w, "width")?;
            (w, keep(sh, w / sw))
        }
        SizeSpec::Height(h) => {
            let h = nonzero(h, "height")?;
            (keep(sw, h / sh), h)
        }
        SizeSpec::Box { width, height } => {
            let (w, h) = (nonzero(width, "width")?, nonzero(height, "height")?);
            // Which side binds, compared exactly: w/sw against h/sh as w·sh against h·sw.
            let by_width = u64::from(width) * u64::from(src_height)
                <= u64::from(height) * u64::from(src_width);
            match fit {
                Fit::Fill => (w, h),
                Fit::Contain if by_width => (w, keep(sh, w / sw)),
                Fit::Contain => (keep(sw, h / sh), h),
                Fit::Cover => {
                    // The other side binds: it spans the whole source, this one is cropped.
                    let (rw, rh) = if by_width {
                        (w * sh / h, sh)
                    } else {
                        (sw, h * sw / w)
                    };
                    if (rw, rh) != (sw, sh) {
                        source = Some(Region {
                            x: (sw - rw) / 2.0,
                            y: (sh - rh) / 2.0,
                            width: rw,
                            height: rh,
                        });
                    }
                    (w, h)
                }
            }
        }
        SizeSpec::Scale(s) => {
            if !(s.is_finite() && s > 0.0) {
                return Err(SizeError::Scale { value: s });
            }
            (keep(sw, s), keep(sh, s))
        }
    };
    let side = f64::from(u32::MAX);
    if width > side || height > side || width * height > max_pixels as f64 {
        return Err(SizeError::TooLarge {
            width,
            height,
            max_pixels,
        });
    }
    Ok(Target {
        width: width as u32,
        height: height as u32,
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const BIG: u64 = 1 << 40;

    fn size(src: (u32, u32), spec: SizeSpec, fit: Fit) -> (u32, u32) {
        let t = target(src, spec, fit, BIG).unwrap();
        (t.width, t.height)
    }

    #[test]
    fn one_dimension_keeps_the_aspect_ratio_rounded_to_nearest() {
        // 1000x333 at width 100: height 33.3 → 33; at height 100: width 300.3 → 300.
        assert_eq!(
            size((1000, 333), SizeSpec::Width(100), Fit::Contain),
            (100, 33)
        );
        assert_eq!(
            size((1000, 333), SizeSpec::Height(100), Fit::Contain),
            (300, 100)
        );
        // 3x2 at width 3 → 2 exactly; 10000x1 at width 10 → 0.001 → at least 1.
        assert_eq!(size((3, 2), SizeSpec::Width(3), Fit::Contain), (3, 2));
        assert_eq!(size((10000, 1), SizeSpec::Width(10), Fit::Contain), (10, 1));
    }

    #[test]
    fn a_box_is_contained_covered_or_filled() {
        let b = SizeSpec::Box {
            width: 100,
            height: 100,
        };
        assert_eq!(size((400, 200), b, Fit::Contain), (100, 50));
        assert_eq!(size((200, 400), b, Fit::Contain), (50, 100));
        assert_eq!(size((400, 200), b, Fit::Fill), (100, 100));
        let cover = target((400, 200), b, Fit::Cover, BIG).unwrap();
        // Height binds: scale 0.5, so the 100-wide output shows 200 of the 400 source columns.
        assert_eq!((cover.width, cover.height), (100, 100));
        assert_eq!(
            cover.source,
            Some(Region {
                x: 100.0,
                y: 0.0,
                width: 200.0,
                height: 200.0
            })
        );
        // The same aspect ratio needs no crop.
        let same = target(
            (400, 200),
            SizeSpec::Box {
                width: 40,
                height: 20,
            },
            Fit::Cover,
            BIG,
        );
        assert_eq!(same.unwrap().source, None);
    }

    #[test]
    fn scale_multiplies_and_rounds() {
        assert_eq!(
            size((640, 480), SizeSpec::Scale(0.5), Fit::Contain),
            (320, 240)
        );
        assert_eq!(size((3, 3), SizeSpec::Scale(0.5), Fit::Contain), (2, 2)); // 1.5 → 2
        assert_eq!(size((1, 1), SizeSpec::Scale(1e-9), Fit::Contain), (1, 1));
        assert_eq!(
            size((1, 1), SizeSpec::Scale(10000.0), Fit::Contain),
            (10000, 10000)
        );
    }

    #[test]
    fn bad_sizes_are_errors_that_say_what_was_expected() {
        let err = |spec| {
            target((10, 10), spec, Fit::Contain, 1 << 28)
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            err(SizeSpec::Width(0)),
            "width is 0: expected at least 1 pixel"
        );
        assert_eq!(
            err(SizeSpec::Box {
                width: 5,
                height: 0
            }),
            "height is 0: expected at least 1 pixel"
        );
        for bad in [f64::NAN, 0.0, -2.0, f64::INFINITY] {
            assert_eq!(
                err(SizeSpec::Scale(bad)),
                format!("invalid scale {bad}: expected a finite number greater than 0")
            );
        }
        assert_eq!(
            err(SizeSpec::Scale(1e6)),
            "output would be 10000000x10000000 pixels, over the limit of 268435456 pixels and \
             4294967295 per side (raise it with --max-pixels)"
        );
    }
}
