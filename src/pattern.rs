//! Analytic test images. Each pattern is a function of continuous image coordinates giving
//! **linear-light** RGB, so a pixel can be point-sampled at its centre or box-filtered by
//! supersampling (the reference a resampler is judged against), and the result is sRGB-encoded
//! only when it is stored.
//!
//! * `zoneplate`: `0.5 + 0.5 cos(π r² / n)`, `n` the shorter side, centred: the local frequency
//!   grows linearly from 0 at the centre to the Nyquist limit (0.5 cycles per pixel) at the middle
//!   of the nearest edge, so any aliasing in a resampler shows as false rings.
//! * `checkerboard`: black and white squares of `cell` pixels; values exactly 0 and 1.
//! * `ramp`: four bands (grey, red, green, blue) ramping evenly in encoded sRGB from 0 to full:
//!   shows banding and quantisation.
//! * `wheel`: a colour wheel (hue by angle, saturation by radius, full value) on mid grey: the
//!   saturated colours that a colour transform has to clamp.

use std::f64::consts::PI;

use image::{DynamicImage, ImageBuffer, Rgb, RgbImage};
use palette::{Hsv, IntoColor, LinSrgb, Srgb};
use rayon::prelude::*;

use crate::color::srgb;

/// Which test image.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pattern {
    /// Concentric rings whose frequency rises to Nyquist at the edge.
    ZonePlate,
    /// Black and white squares.
    Checkerboard,
    /// Grey, red, green and blue ramps.
    Ramp,
    /// Hue around, saturation outward.
    Wheel,
}

impl Pattern {
    /// Every pattern, in documentation order, with its command-line name.
    pub const ALL: [(&'static str, Pattern); 4] = [
        ("zoneplate", Pattern::ZonePlate),
        ("checkerboard", Pattern::Checkerboard),
        ("ramp", Pattern::Ramp),
        ("wheel", Pattern::Wheel),
    ];

    /// The pattern a command-line name stands for.
    pub fn from_name(name: &str) -> Option<Pattern> {
        Pattern::ALL
            .iter()
            .find(|(n, _)| *n == name)
            .map(|&(_, p)| p)
    }
}

/// Size and sampling of a rendered pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PatternOptions {
    /// Width in pixels (at least 1).
    pub width: u32,
    /// Height in pixels (at least 1).
    pub height: u32,
    /// Checkerboard square size in pixels (at least 1).
    pub cell: u32,
    /// Samples per pixel along each axis, box-averaged in linear light (1 = point sample at the
    /// pixel centre).
    pub supersample: u32,
    /// Store 16 bits per channel instead of 8.
    pub sixteen_bit: bool,
}

impl Default for PatternOptions {
    fn default() -> Self {
        PatternOptions {
            width: 512,
            height: 512,
            cell: 8,
            supersample: 1,
            sixteen_bit: false,
        }
    }
}

/// Why a pattern cannot be rendered.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PatternError {
    /// A size, cell or supersampling factor of zero.
    #[error("{what} is 0: expected at least 1")]
    Zero {
        /// Which parameter.
        what: &'static str,
    },
}

/// The linear-light colour of `pattern` at the continuous point `(x, y)` of a `width`×`height`
/// image (pixel `(i, j)` covers `[i, i+1) × [j, j+1)`, its centre is `(i + 0.5, j + 0.5)`).
pub fn linear_rgb(
    pattern: Pattern,
    x: f64,
    y: f64,
    width: u32,
    height: u32,
    cell: u32,
) -> [f64; 3] {
    let (w, h) = (f64::from(width), f64::from(height));
    match pattern {
        Pattern::ZonePlate => {
            let (dx, dy) = (x - w / 2.0, y - h / 2.0);
            let v = 0.5 + 0.5 * (PI * (dx * dx + dy * dy) / w.min(h)).cos();
            [v; 3]
        }
        Pattern::Checkerboard => {
            let c = f64::from(cell);
            let v = f64::from(((x / c).floor() + (y / c).floor()).rem_euclid(2.0) as u8);
            [v; 3]
        }
        Pattern::Ramp => {
            let t = f64::from(srgb::decode((x / w).clamp(0.0, 1.0) as f32));
            match ((4.0 * y / h).floor() as i32).clamp(0, 3) {
                0 => [t; 3],
                1 => [t, 0.0, 0.0],
                2 => [0.0, t, 0.0],
                _ => [0.0, 0.0, t],
            }
        }
        Pattern::Wheel => {
            let (dx, dy) = (x - w / 2.0, y - h / 2.0);
            let radius = w.min(h) / 2.0;
            let r = (dx * dx + dy * dy).sqrt() / radius;
            if r > 1.0 {
                return [f64::from(srgb::decode(0.5)); 3];
            }
            let hue = dy.atan2(dx).to_degrees() as f32;
            let rgb: Srgb<f32> = Hsv::new(hue, r as f32, 1.0).into_color();
            let lin: LinSrgb<f32> = rgb.into_linear();
            [
                f64::from(lin.red),
                f64::from(lin.green),
                f64::from(lin.blue),
            ]
        }
    }
}

/// Render `pattern` into an sRGB-encoded 8- or 16-bit RGB image.
pub fn render(pattern: Pattern, opts: PatternOptions) -> Result<DynamicImage, PatternError> {
    render_reduced(pattern, opts, 1)
}

/// Render `pattern`, defined on a `opts.width`×`opts.height` image, at `factor` times smaller:
/// each output pixel is the box average, in linear light, of `opts.supersample`² samples over the
/// `factor`×`factor` pattern pixels it covers. This is the reference a downsizing filter is
/// measured against (`resample::accuracy`): the light that falls on each output pixel.
/// The output is `⌊width / factor⌋`×`⌊height / factor⌋`, at least 1×1.
pub fn render_reduced(
    pattern: Pattern,
    opts: PatternOptions,
    factor: u32,
) -> Result<DynamicImage, PatternError> {
    for (what, v) in [
        ("width", opts.width),
        ("height", opts.height),
        ("cell", opts.cell),
        ("supersample", opts.supersample),
        ("factor", factor),
    ] {
        if v == 0 {
            return Err(PatternError::Zero { what });
        }
    }
    let (width, height) = ((opts.width / factor).max(1), (opts.height / factor).max(1));
    let (w, h) = (width as usize, height as usize);
    let n = opts.supersample;
    let f = f64::from(factor);
    let mut linear = vec![[0f32; 3]; w * h];
    linear.par_chunks_mut(w).enumerate().for_each(|(j, row)| {
        for (i, px) in row.iter_mut().enumerate() {
            let mut sum = [0f64; 3];
            for sy in 0..n {
                for sx in 0..n {
                    let x = (i as f64 + (f64::from(sx) + 0.5) / f64::from(n)) * f;
                    let y = (j as f64 + (f64::from(sy) + 0.5) / f64::from(n)) * f;
                    let v = linear_rgb(pattern, x, y, opts.width, opts.height, opts.cell);
                    for c in 0..3 {
                        sum[c] += v[c];
                    }
                }
            }
            let samples = f64::from(n * n);
            *px = sum.map(|s| (s / samples) as f32);
        }
    });
    let encode = |v: f32, max: f32| (srgb::encode(v.clamp(0.0, 1.0)) * max).round();
    Ok(if opts.sixteen_bit {
        let raw = linear
            .iter()
            .flat_map(|p| p.map(|v| encode(v, 65535.0) as u16))
            .collect();
        DynamicImage::ImageRgb16(
            ImageBuffer::<Rgb<u16>, _>::from_raw(width, height, raw).expect("size matches"),
        )
    } else {
        let raw = linear
            .iter()
            .flat_map(|p| p.map(|v| encode(v, 255.0) as u8))
            .collect();
        DynamicImage::ImageRgb8(
            ImageBuffer::<Rgb<u8>, _>::from_raw(width, height, raw).expect("size matches"),
        )
    })
}

/// A photo-like RGB8 test image of `side`²: three smooth, differently oriented colour waves plus
/// seeded grain (±8 levels), so kernels meet varied colours, some out of gamut after a colour
/// transform, and no two neighbouring pixels are alike. Deterministic: the built-in input of
/// `toolkit bench` and the criterion benchmarks.
pub fn photo_like(side: u32) -> RgbImage {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut grain = move || {
        // xorshift64*: deterministic, dependency-free grain in [-8, 8).
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        ((state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 60) as f32) - 8.0
    };
    let s = side as f32;
    RgbImage::from_fn(side, side, |x, y| {
        let (u, v) = (x as f32 / s, y as f32 / s);
        let r = 128.0 + 110.0 * (6.0 * u + 2.0 * v).sin();
        let g = 128.0 + 100.0 * (5.0 * v - 3.0 * u).cos();
        let b = 128.0 + 120.0 * (4.0 * (u + v)).sin();
        image::Rgb([r, g, b].map(|c| (c + grain()).clamp(0.0, 255.0) as u8))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts(w: u32, h: u32) -> PatternOptions {
        PatternOptions {
            width: w,
            height: h,
            ..Default::default()
        }
    }

    #[test]
    fn zone_plate_is_white_at_the_centre_and_oscillates_at_nyquist_at_the_edge() {
        let n = 256;
        assert_eq!(
            linear_rgb(Pattern::ZonePlate, 128.0, 128.0, n, n, 8),
            [1.0; 3]
        );
        // Local frequency at radius r is r / n cycles per pixel: 0.5 at r = n / 2.
        let f = |x: f64| linear_rgb(Pattern::ZonePlate, 128.0 + x, 128.0, n, n, 8)[0];
        let phase = |x: f64| PI * x * x / f64::from(n);
        let d = 1e-4;
        let local = (phase(128.0 + d) - phase(128.0 - d)) / (2.0 * d) / (2.0 * PI);
        assert!((local - 0.5).abs() < 1e-9, "{local}");
        assert!((0.0..=1.0).contains(&f(127.0)));
    }

    #[test]
    fn checkerboard_cells_are_exactly_black_and_white() {
        let img = render(
            Pattern::Checkerboard,
            PatternOptions {
                cell: 2,
                ..opts(4, 4)
            },
        )
        .unwrap();
        let img = img.to_rgb8();
        assert_eq!(img.get_pixel(0, 0).0, [0; 3]);
        assert_eq!(img.get_pixel(1, 1).0, [0; 3]);
        assert_eq!(img.get_pixel(2, 0).0, [255; 3]);
        assert_eq!(img.get_pixel(0, 2).0, [255; 3]);
        assert_eq!(img.get_pixel(2, 2).0, [0; 3]);
    }

    #[test]
    fn ramp_rises_evenly_in_encoded_values() {
        let img = render(Pattern::Ramp, opts(256, 4)).unwrap().to_rgb8();
        for x in 0..256 {
            // Pixel centre x + 0.5 of 256: encoded (x + 0.5) / 256 * 255.
            let expect = ((x as f64 + 0.5) / 256.0 * 255.0).round() as u8;
            let got = img.get_pixel(x, 0).0;
            assert!(
                got[0].abs_diff(expect) <= 1 && got[0] == got[1] && got[1] == got[2],
                "{x}: {got:?}"
            );
            assert_eq!(img.get_pixel(x, 1).0[1..], [0, 0]);
        }
    }

    #[test]
    fn wheel_is_saturated_red_on_the_right_edge_and_white_at_centre() {
        let w = linear_rgb(Pattern::Wheel, 255.9, 128.0, 256, 256, 8);
        assert!(w[0] > 0.999 && w[1] < 0.01 && w[2] < 0.01, "{w:?}");
        let c = linear_rgb(Pattern::Wheel, 128.0, 128.0, 256, 256, 8);
        assert!(c.iter().all(|&v| v > 0.999), "{c:?}");
    }

    #[test]
    fn supersampling_box_averages_in_linear_light() {
        // A 1-pixel-wide ramp sampled 2x2: samples at x = 0.25 and 0.75, encoded values 0.25 and
        // 0.75, averaged as linear light, then encoded once.
        let img = render(
            Pattern::Ramp,
            PatternOptions {
                supersample: 2,
                ..opts(1, 4)
            },
        )
        .unwrap();
        let mean = (srgb::decode(0.25) + srgb::decode(0.75)) / 2.0;
        let expect = (srgb::encode(mean) * 255.0).round() as u8;
        assert_eq!(expect, 146);
        assert_eq!(img.to_rgb8().get_pixel(0, 0).0, [146; 3]);
    }

    #[test]
    fn zero_sizes_are_errors() {
        let err = render(Pattern::Ramp, opts(0, 4)).unwrap_err();
        assert_eq!(err.to_string(), "width is 0: expected at least 1");
    }

    #[test]
    fn sixteen_bit_output_keeps_sixteen_bits() {
        let img = render(
            Pattern::Ramp,
            PatternOptions {
                sixteen_bit: true,
                ..opts(1024, 4)
            },
        )
        .unwrap();
        let img = img.as_rgb16().unwrap();
        let distinct: std::collections::BTreeSet<u16> = img.pixels().map(|p| p.0[0]).collect();
        assert!(distinct.len() > 1000, "{}", distinct.len());
    }

    #[test]
    fn a_reduced_pattern_averages_the_light_over_each_output_pixel() {
        let cells = |cell, factor| {
            let o = PatternOptions {
                width: 16,
                height: 16,
                cell,
                supersample: 4,
                ..opts(16, 16)
            };
            render_reduced(Pattern::Checkerboard, o, factor)
                .unwrap()
                .to_rgb8()
        };
        // Cells of 1 pixel reduced twice: half the light, sRGB 188, everywhere.
        let half = cells(1, 2);
        assert_eq!(half.dimensions(), (8, 8));
        assert!(half.pixels().all(|p| p.0 == [188; 3]));
        // Cells of 4 reduced twice: cells of 2, pure black and white.
        let coarse = cells(4, 2);
        assert_eq!(coarse.get_pixel(0, 0).0, [0; 3]);
        assert_eq!(coarse.get_pixel(2, 0).0, [255; 3]);
        assert_eq!(
            render_reduced(Pattern::Ramp, opts(4, 4), 0),
            Err(PatternError::Zero { what: "factor" })
        );
    }
}
