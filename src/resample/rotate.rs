//! `rotate`: turn an image by any angle about its centre, each output pixel a properly filtered
//! average of the source pixels around its inverse-mapped position, not a nearest or bilinear
//! lookup.
//!
//! **Geometry.** Positive angles turn counter-clockwise as seen on screen (the mathematical sense,
//! as in OpenCV and Pillow; ImageMagick's `-rotate` turns the other way). Pixel `(i, j)` covers
//! `[i, i+1) × [j, j+1)`; the centre `(w/2, h/2)` of the source maps to the centre of the output.
//! [`Canvas::Expand`] makes the output the bounding box of the turned rectangle, rounded up to
//! whole pixels with the parity of the nearest quarter turn's size, so that near 0° (or 90°) the
//! output grid lines up with the source grid and a tiny angle does not shift everything by half a
//! pixel; [`Canvas::Crop`] keeps the source size.
//!
//! **Filtering.** The output pixel centre is mapped back into the source and the chosen
//! [`Filter`] is evaluated there as a 2-D footprint in the *source* axes, `w(dx)·w(dy)` over
//! the pixels within its support, normalised per pixel (`footprint_f32.rs`), in linear light with
//! premultiplied alpha like `resize` (`transfer.rs`). Outside the source is transparent black:
//! the weight that falls there becomes transparency, which is then composited over the
//! [`Background`], so the rotated edges are antialiased against it.
//!
//! **Default filter: Catmull–Rom.** Rotation is interpolation at scale 1 on every pass, so the
//! filter's overshoot at a hard edge is what shows: at half-pixel phases Catmull–Rom overshoots
//! a step by 6 % where Lanczos 3 reaches 11 %, and repeated rotations compound it. Lanczos 3
//! keeps more of the finest detail (a higher PSNR after seven rotations round the circle, see
//! `tests/rotate.rs`) at 2.25 times the taps; `--filter lanczos3` asks for it.
//!
//! **Quarter turns are exact.** An angle that is a multiple of 90° after reduction modulo 360
//! (exactly: `-90`, `450` and `1e6` qualify, `90.0000001` does not) permutes the pixels instead
//! ([`image::imageops`]): lossless for every layout and depth, whatever the filter. With
//! [`Canvas::Crop`] on a non-square image the turned image is centred in the old frame, offset
//! rounded down when the sizes differ by an odd number.

mod canvas;
mod error;
mod footprint_f32;
mod plan;
mod warp;
mod warp_fixed;

use std::borrow::Cow;

use image::DynamicImage;

use super::filter::Filter;
use super::resize::Precision;
use super::transfer::Colorspace;
pub use canvas::Background;
pub use error::RotateError;

/// The filter used when none is chosen (see the module docs).
pub const DEFAULT_ROTATE_FILTER: Filter = Filter::CatmullRom;

/// The output frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Canvas {
    /// Grow the frame to the bounding box of the turned image: nothing is cut.
    #[default]
    Expand,
    /// Keep the source size: the corners are cut, the uncovered corners get the background.
    Crop,
}

/// How to rotate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotateOptions {
    /// The angle, counter-clockwise on screen; any finite number.
    pub degrees: f64,
    /// Grow the frame or keep it.
    pub canvas: Canvas,
    /// What the uncovered area shows; `None` for [`Background::default_for`] the input.
    pub background: Option<Background>,
    /// The reconstruction filter, reaching at most 4 pixels (every named filter, a Gaussian up to
    /// sigma 1); `None` for [`DEFAULT_ROTATE_FILTER`]. Quarter turns do not use it.
    pub filter: Option<Filter>,
    /// Filter linear light (default) or the stored sRGB values.
    pub colorspace: Colorspace,
    /// The arithmetic of 8-bit grey and RGB images onto an opaque background (others are always
    /// filtered in f32): fixed point by default, within one level of f32.
    pub precision: Precision,
    /// Refuse outputs with more pixels than this (an expanded thin strip at 45° is huge).
    pub max_pixels: u64,
}

impl RotateOptions {
    /// Rotate by `degrees` with the defaults: expand, default background and filter, linear
    /// light, the reader's default pixel budget.
    pub fn new(degrees: f64) -> RotateOptions {
        RotateOptions {
            degrees,
            canvas: Canvas::Expand,
            background: None,
            filter: None,
            colorspace: Colorspace::Linear,
            precision: Precision::Fixed,
            max_pixels: crate::io::DEFAULT_MAX_PIXELS,
        }
    }
}

/// The angle reduced to `[0, 360)` exactly, and its number of quarter turns if it is a
/// multiple of 90°.
fn reduce(degrees: f64) -> Result<(f64, Option<u8>), RotateError> {
    if !degrees.is_finite() {
        return Err(RotateError::Angle { degrees });
    }
    // `rem_euclid` is exact for floats (like `fmod`), so 450 and -270 both become exactly 90.
    let reduced = degrees.rem_euclid(360.0);
    let quarters = (reduced % 90.0 == 0.0).then_some((reduced / 90.0) as u8);
    Ok((reduced, quarters))
}

/// The output size of a `width`×`height` image rotated by `degrees` into `canvas`.
pub fn rotated_size(
    (width, height): (u32, u32),
    degrees: f64,
    canvas: Canvas,
) -> Result<(u64, u64), RotateError> {
    let (reduced, quarters) = reduce(degrees)?;
    let (w, h) = (u64::from(width), u64::from(height));
    if canvas == Canvas::Crop {
        return Ok((w, h));
    }
    if let Some(q) = quarters {
        return Ok(if q % 2 == 1 { (h, w) } else { (w, h) });
    }
    // The nearest quarter turn's size sets the parity (see the module docs); at an odd multiple
    // of 45° the unturned one.
    let odd_quarter = (reduced / 90.0).round_ties_even() as u64 % 2 == 1;
    let (pw, ph) = if odd_quarter { (h, w) } else { (w, h) };
    let (sin, cos) = reduced.to_radians().sin_cos();
    let (fw, fh) = (w as f64, h as f64);
    let bbox = (
        fw * cos.abs() + fh * sin.abs(),
        fw * sin.abs() + fh * cos.abs(),
    );
    let fit = |extent: f64, parity: u64| {
        let grow = ((extent - parity as f64) / 2.0).ceil();
        (parity as f64 + 2.0 * grow).max(1.0) as u64
    };
    Ok((fit(bbox.0, pw), fit(bbox.1, ph)))
}

/// Rotate `img` as `opts` says. The output keeps the input's depth and layout, plus alpha when
/// the background is not opaque and part of the frame is uncovered, and promoted from grey to
/// RGB when the background has a colour.
pub fn rotate(img: &DynamicImage, opts: &RotateOptions) -> Result<DynamicImage, RotateError> {
    let (reduced, quarters) = reduce(opts.degrees)?;
    let (width, height) = rotated_size((img.width(), img.height()), opts.degrees, opts.canvas)?;
    if width.saturating_mul(height) > opts.max_pixels || width > u64::from(u32::MAX) {
        return Err(RotateError::TooLarge {
            width,
            height,
            max_pixels: opts.max_pixels,
        });
    }
    let size = (width as u32, height as u32);
    let filter = opts.filter.unwrap_or(DEFAULT_ROTATE_FILTER);
    if footprint_f32::taps_per_axis(filter) > footprint_f32::MAX_TAPS {
        return Err(RotateError::Filter {
            filter,
            support: filter.support(),
        });
    }
    let background = opts
        .background
        .unwrap_or(Background::default_for(img.color().has_alpha()));
    let [r, g, b, _] = background.rgba();
    let img = if (r != g || g != b) && !img.color().has_color() {
        Cow::Owned(super::layout::promote_to_rgb(img))
    } else {
        Cow::Borrowed(img)
    };
    Ok(match quarters {
        Some(q) => canvas::quarter_turns(&img, q, size, background),
        None => {
            let plan = plan::Plan::new(&img, reduced, size);
            let fixed = match opts.precision {
                Precision::Fixed => {
                    warp_fixed::warp(&img, &plan, filter, background, opts.colorspace)
                }
                Precision::Float => None,
            };
            fixed.unwrap_or_else(|| warp::warp(&img, &plan, filter, background, opts.colorspace))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pattern::photo_like;

    #[test]
    fn angles_reduce_exactly_and_quarter_turns_are_detected_exactly() {
        assert_eq!(reduce(-90.0), Ok((270.0, Some(3))));
        assert_eq!(reduce(450.0), Ok((90.0, Some(1))));
        assert_eq!(reduce(1e6), Ok((280.0, None)));
        assert_eq!(reduce(-720.0), Ok((0.0, Some(0))));
        assert_eq!(reduce(90.000_000_1).unwrap().1, None);
        assert_eq!(reduce(360.0 / 7.0).unwrap().1, None);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let err = reduce(bad).unwrap_err().to_string();
            assert_eq!(
                err,
                format!("angle {bad}: expected a finite number of degrees")
            );
        }
    }

    #[test]
    fn expanded_frames_are_the_bounding_box_with_the_quarter_turns_parity() {
        let size = |w, h, d| rotated_size((w, h), d, Canvas::Expand).unwrap();
        assert_eq!(size(640, 480, 90.0), (480, 640));
        assert_eq!(size(640, 480, -180.0), (640, 480));
        // 4096 (cos 30° + sin 30°) = 5595.4: up to the even 5596.
        assert_eq!(size(4096, 4096, 30.0), (5596, 5596));
        // 101 (cos 45° + sin 45°) = 142.8: up to the odd 143; the odd-by-even 101x50 at 80°
        // is near a quarter turn, so its width takes the parity of 50 and its height of 101.
        assert_eq!(size(101, 101, 45.0), (143, 143));
        assert_eq!(size(101, 50, 80.0), (68, 109));
        // A tiny angle grows each side by the two pixels its corners need, keeping parity; a
        // thin strip grows a lot: 1001 / √2 = 707.8, to the even 708 and the odd 709.
        assert_eq!(size(640, 480, 0.001), (642, 482));
        assert_eq!(size(1000, 1, 45.0), (708, 709));
        assert_eq!(rotated_size((640, 480), 30.0, Canvas::Crop), Ok((640, 480)));
    }

    #[test]
    fn backgrounds_parse_and_print() {
        assert_eq!(
            Background::parse("transparent"),
            Ok(Background::Transparent)
        );
        assert_eq!(
            Background::parse("#ff8000"),
            Ok(Background::Color([255, 128, 0, 255]))
        );
        assert_eq!(
            Background::parse("00000080"),
            Ok(Background::Color([0, 0, 0, 128]))
        );
        assert_eq!(Background::Color([255, 128, 0, 255]).to_string(), "#ff8000");
        assert_eq!(Background::Color([1, 2, 3, 4]).to_string(), "#01020304");
        for bad in ["#fff", "white", "#gg0000", "#ff00000", ""] {
            assert_eq!(
                Background::parse(bad).unwrap_err().to_string(),
                format!(
                    "invalid background '{bad}': expected 'transparent' or a colour #rrggbb or \
                     #rrggbbaa, like #ffffff"
                )
            );
        }
        assert!(!Background::Transparent.is_opaque());
        assert_eq!(
            Background::default_for(false),
            Background::Color([0, 0, 0, 255])
        );
    }

    #[test]
    fn filters_wider_than_the_footprint_are_refused() {
        let img = DynamicImage::new_rgb8(4, 4);
        let wide = Filter::from_name("gaussian:1.5").unwrap();
        let opts = RotateOptions {
            filter: Some(wide),
            ..RotateOptions::new(30.0)
        };
        assert_eq!(
            rotate(&img, &opts).unwrap_err().to_string(),
            "filter gaussian:1.5 reaches 6 pixels: rotate takes filters that reach at most 4 \
             (every named one, gaussian up to sigma 1); blur with convolve first"
        );
        let widest = Filter::from_name("gaussian:1").unwrap();
        let opts = RotateOptions {
            filter: Some(widest),
            ..RotateOptions::new(30.0)
        };
        // 4 (cos 30° + sin 30°) = 5.5: up to the even 6.
        assert_eq!(rotate(&img, &opts).unwrap().width(), 6);
    }

    #[test]
    fn outputs_over_the_budget_are_refused() {
        let img = DynamicImage::new_rgb8(1000, 1);
        let opts = RotateOptions {
            max_pixels: 1 << 16,
            ..RotateOptions::new(45.0)
        };
        assert_eq!(
            rotate(&img, &opts).unwrap_err().to_string(),
            "rotated image would be 708x709 pixels, over the limit of 65536 (raise it with \
             --max-pixels, or keep the size with --crop)"
        );
    }

    #[test]
    fn a_photo_stays_within_a_level_of_f32() {
        let rgb = DynamicImage::ImageRgb8(photo_like(160));
        let grey = DynamicImage::ImageLuma8(rgb.to_luma8());
        let (mut samples, mut differ, mut worst) = (0usize, 0usize, 0u8);
        for img in [&rgb, &grey] {
            for colorspace in [Colorspace::Linear, Colorspace::Srgb] {
                for filter in [
                    Filter::Lanczos3,
                    Filter::CatmullRom,
                    Filter::Triangle,
                    Filter::Lanczos4,
                ] {
                    for (degrees, canvas, background) in [
                        (30.0, Canvas::Expand, Background::Color([0, 0, 0, 255])),
                        (7.5, Canvas::Crop, Background::Color([255, 255, 255, 255])),
                        (
                            -100.3,
                            Canvas::Expand,
                            Background::Color([200, 200, 200, 255]),
                        ),
                    ] {
                        let at = |precision| {
                            let opts = RotateOptions {
                                canvas,
                                background: Some(background),
                                filter: Some(filter),
                                colorspace,
                                precision,
                                ..RotateOptions::new(degrees)
                            };
                            rotate(img, &opts).unwrap().into_bytes()
                        };
                        let (fixed, float) = (at(Precision::Fixed), at(Precision::Float));
                        assert_eq!(fixed.len(), float.len());
                        for (a, b) in fixed.iter().zip(&float) {
                            worst = worst.max(a.abs_diff(*b));
                            differ += usize::from(a != b);
                        }
                        samples += fixed.len();
                    }
                }
            }
        }
        eprintln!("worst {worst}, {differ} of {samples} differ");
        assert!(worst <= 1, "worst difference {worst} levels");
        assert!(
            differ * 100 < samples,
            "{differ} of {samples} samples differ"
        );
    }
}
