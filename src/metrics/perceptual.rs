//! A perceptual difference for dithering and quantisation: blur both images as the eye does at a
//! viewing distance, then measure colour differences in Oklab.
//!
//! Per-pixel metrics punish dithering for the very noise that makes it work: a 50 % checkerboard
//! of black and white is, from a step back, the grey it stands for. So:
//!
//! 1. Both images go to linear light (8-bit through
//!    [`decode_table_u8`](crate::color::srgb::decode_table_u8), 16-bit through
//!    [`decode`](crate::color::srgb::decode), float samples are linear already). Alpha is
//!    composited over white in linear light, so a pixel is compared as it looks on a page and a
//!    fully transparent pixel's hidden colour does not count.
//! 2. Each is blurred by a Gaussian of `sigma` pixels ([`blur`](super::blur), edge pixel repeated);
//!    sigma 0 compares pixel by pixel. Blurring linear light averages what reaches the eye, which
//!    blurring encoded values would not.
//! 3. Each blurred pixel becomes Oklab (`palette`, unclamped so HDR values keep their lightness)
//!    and ΔE is the Euclidean distance; Oklab's lightness runs from 0 (black) to 1 (white), so
//!    black against white is ΔE 1.
//! 4. The report is the mean ΔE and its 95th percentile, nearest rank ([`percentile`]): the mean
//!    says how much, the percentile whether it is concentrated (banding, a wrong patch).

use image::DynamicImage;
use palette::convert::FromColorUnclamped;
use palette::{LinSrgb, Oklab};
use rayon::prelude::*;
use serde::Serialize;

use super::blur::{Edge, Kernel, blur_rows};
use super::error::MetricsError;
use super::samples::{Rgba, Samples, common_size};

/// The perceptual difference of two images.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DeltaE {
    /// Mean Oklab ΔE over all pixels.
    pub mean: f64,
    /// 95th percentile (nearest rank) of the per-pixel ΔE.
    pub p95: f64,
}

/// Mean and 95th-percentile Oklab ΔE of `a` and `b` after a Gaussian blur of `sigma` pixels.
pub fn perceptual(a: &DynamicImage, b: &DynamicImage, sigma: f64) -> Result<DeltaE, MetricsError> {
    let mut map = delta_e_map(a, b, sigma)?;
    let mean = map.iter().sum::<f64>() / map.len() as f64;
    let p95 = percentile(&mut map, 95).expect("common_size refuses empty images");
    Ok(DeltaE { mean, p95 })
}

/// The per-pixel Oklab ΔE of `a` and `b` after a Gaussian blur of `sigma` pixels, row-major.
pub fn delta_e_map(
    a: &DynamicImage,
    b: &DynamicImage,
    sigma: f64,
) -> Result<Vec<f64>, MetricsError> {
    let kernel = Kernel::gaussian(sigma)?;
    let (width, height) = common_size(a, b)?;
    let (sa, sb) = (Samples::new(a), Samples::new(b));
    // Both images in one plane, so one blur pass serves both: [A's RGB, B's RGB].
    let mut linear = vec![[0.0; 6]; width * height];
    linear.par_chunks_mut(width).enumerate().for_each_init(
        || (vec![Rgba::default(); width], vec![Rgba::default(); width]),
        |(ra, rb), (y, row)| {
            sa.linear_row(y, ra);
            sb.linear_row(y, rb);
            for ((out, pa), pb) in row.iter_mut().zip(ra.iter()).zip(rb.iter()) {
                let (ca, cb) = (over_white(pa), over_white(pb));
                *out = [ca[0], ca[1], ca[2], cb[0], cb[1], cb[2]];
            }
        },
    );
    let rows = blur_rows(&linear, width, height, &kernel, Edge::Clamp, |_, row| {
        row.iter()
            .map(|p| delta_e([p[0], p[1], p[2]], [p[3], p[4], p[5]]))
            .collect::<Vec<f64>>()
    });
    Ok(rows.concat())
}

/// Straight-alpha linear RGBA composited over opaque white.
fn over_white(p: &Rgba) -> [f64; 3] {
    let a = p[3];
    [0, 1, 2].map(|c| p[c] * a + (1.0 - a))
}

/// Euclidean distance in Oklab of two linear-light sRGB colours.
pub fn delta_e(a: [f64; 3], b: [f64; 3]) -> f64 {
    let oklab = |[r, g, b]: [f64; 3]| Oklab::from_color_unclamped(LinSrgb::new(r, g, b));
    let (p, q) = (oklab(a), oklab(b));
    ((p.l - q.l).powi(2) + (p.a - q.a).powi(2) + (p.b - q.b).powi(2)).sqrt()
}

/// The `percent`-th percentile of `values` by nearest rank: the smallest value such that at least
/// `percent`% of the values are at most it, i.e. the `ceil(percent·n/100)`-th smallest (at least
/// the 1st). `None` for no values. Reorders `values`; NaN sorts above +inf.
///
/// # Panics
/// If `percent > 100`.
pub fn percentile(values: &mut [f64], percent: u32) -> Option<f64> {
    assert!(percent <= 100, "percentile {percent}: expected 0 to 100");
    if values.is_empty() {
        return None;
    }
    // Integer ceiling, so the rank is exact for any n (0.95 * n in floats can land above an integer).
    let rank = (u128::from(percent) * values.len() as u128)
        .div_ceil(100)
        .max(1) as usize;
    let (_, nth, _) = values.select_nth_unstable_by(rank - 1, f64::total_cmp);
    Some(*nth)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::srgb;
    use image::{GrayImage, Luma, Rgb, Rgb32FImage, RgbImage, Rgba, RgbaImage};

    fn rgb8(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 3]) -> DynamicImage {
        DynamicImage::ImageRgb8(RgbImage::from_fn(w, h, |x, y| Rgb(f(x, y))))
    }

    #[test]
    fn identical_images_have_zero_difference() {
        let a = rgb8(19, 11, |x, y| [(x * 13) as u8, (y * 23) as u8, 77]);
        assert_eq!(
            perceptual(&a, &a, 1.0).unwrap(),
            DeltaE {
                mean: 0.0,
                p95: 0.0
            }
        );
    }

    #[test]
    fn black_against_white_is_the_lightness_range() {
        let black = DynamicImage::ImageLuma8(GrayImage::from_pixel(8, 8, Luma([0])));
        let white = DynamicImage::ImageLuma8(GrayImage::from_pixel(8, 8, Luma([255])));
        let d = perceptual(&black, &white, 1.0).unwrap();
        assert!(
            (d.mean - 1.0).abs() < 1e-4 && (d.p95 - 1.0).abs() < 1e-4,
            "{d:?}"
        );
        let lw: Oklab<f64> = Oklab::from_color_unclamped(LinSrgb::new(1.0, 1.0, 1.0));
        assert!((d.mean - lw.l).abs() < 1e-12, "{d:?} vs L {}", lw.l);
    }

    #[test]
    fn one_changed_pixel_without_blur() {
        let a = rgb8(10, 10, |_, _| [128, 128, 128]);
        let mut b = a.to_rgb8();
        b.put_pixel(4, 6, Rgb([255, 0, 0]));
        let b = DynamicImage::ImageRgb8(b);
        let table = srgb::decode_table_u8();
        let grey = f64::from(table[128]);
        let red = [table[255], table[0], table[0]].map(f64::from);
        let pixel = delta_e(red, [grey; 3]);
        let d = perceptual(&a, &b, 0.0).unwrap();
        // Nearest rank 95 of 100 sorted values, 99 of them 0.
        assert_eq!(d.p95, 0.0);
        assert!((d.mean - pixel / 100.0).abs() < 1e-15, "{d:?}");
        // Grey 128 (Oklab L 0.600) to pure red (L 0.628, a 0.225, b 0.126) is 0.2592.
        assert!((pixel - 0.259_209).abs() < 1e-6, "{pixel}");
    }

    #[test]
    fn a_blurred_checkerboard_is_nearly_its_grey() {
        let (w, h) = (16u32, 16u32);
        let board = Rgb32FImage::from_fn(w, h, |x, y| Rgb([((x + y) % 2) as f32; 3]));
        let board = DynamicImage::ImageRgb32F(board);
        let grey = DynamicImage::ImageRgb32F(Rgb32FImage::from_pixel(w, h, Rgb([0.5; 3])));
        let lightness = |v: f64| Oklab::from_color_unclamped(LinSrgb::new(v, v, v)).l;

        // Pixel by pixel: half the pixels differ by L(0.5), half by L(1) - L(0.5); the mean is L(1)/2.
        let sharp = perceptual(&board, &grey, 0.0).unwrap();
        assert!(
            (sharp.mean - lightness(1.0) / 2.0).abs() < 1e-7,
            "{sharp:?}"
        );

        // Blurred, an interior pixel is 0.5 +- 0.5 s^2 with s the kernel's alternating sum.
        let k = Kernel::gaussian(1.0).unwrap();
        let s: f64 = k
            .weights()
            .iter()
            .enumerate()
            .map(|(i, w)| if i % 2 == 1 { -w } else { *w })
            .sum();
        let map = delta_e_map(&board, &grey, 1.0).unwrap();
        let (x, y) = (8usize, 8usize); // (x + y) even: a black pixel, blurred to 0.5 - 0.5 s^2
        let want = lightness(0.5) - lightness(0.5 - 0.5 * s * s);
        assert!(
            (map[y * w as usize + x] - want).abs() < 1e-9,
            "{} vs {want}",
            map[y * 16 + x]
        );
        // |s| = 0.01412 for sigma 1: from a step back the board is its grey within ΔE 0.00005.
        assert!(
            (s.abs() - 0.014_123).abs() < 1e-6 && want < 6e-5,
            "s {s}, want {want}"
        );
    }

    #[test]
    fn transparent_pixels_show_the_white_behind() {
        let mut a = RgbaImage::from_pixel(4, 4, Rgba([255, 255, 255, 255]));
        a.put_pixel(1, 1, Rgba([0, 0, 0, 0]));
        let white = rgb8(4, 4, |_, _| [255; 3]);
        let d = perceptual(&DynamicImage::ImageRgba8(a), &white, 0.0).unwrap();
        assert_eq!((d.mean, d.p95), (0.0, 0.0));
    }

    #[test]
    fn float_images_are_linear_light() {
        // sRGB 188 is linear 0.502886: the same colour stored two ways.
        let enc = rgb8(3, 3, |_, _| [188; 3]);
        let lin = srgb::decode_table_u8()[188];
        let lin = DynamicImage::ImageRgb32F(Rgb32FImage::from_pixel(3, 3, Rgb([lin; 3])));
        assert!(perceptual(&enc, &lin, 1.0).unwrap().mean < 1e-12);
    }

    #[test]
    fn bad_sigma_is_an_error() {
        let a = rgb8(2, 2, |_, _| [0; 3]);
        assert_eq!(
            perceptual(&a, &a, -1.0),
            Err(MetricsError::InvalidSigma { sigma: -1.0 })
        );
    }

    #[test]
    fn nearest_rank_percentiles() {
        // 1..=100 in a scrambled order.
        let mut v: Vec<f64> = (0..100).map(|i| f64::from((i * 37) % 100 + 1)).collect();
        assert_eq!(percentile(&mut v, 95), Some(95.0));
        assert_eq!(percentile(&mut v, 100), Some(100.0));
        assert_eq!(percentile(&mut v, 0), Some(1.0));
        assert_eq!(percentile(&mut v, 50), Some(50.0));
        let mut v: Vec<f64> = (1..=20).rev().map(f64::from).collect();
        assert_eq!(percentile(&mut v, 95), Some(19.0)); // rank ceil(19) = 19
        let mut v: Vec<f64> = (1..=21).map(f64::from).collect();
        assert_eq!(percentile(&mut v, 95), Some(20.0)); // rank ceil(19.95) = 20
        assert_eq!(percentile(&mut [7.0], 95), Some(7.0));
        assert_eq!(percentile(&mut [], 95), None);
    }
}
