//! Sample-wise differences: RMSE, PSNR and the maximum absolute difference.
//!
//! All three come from one pass ([`differences`]) over the stored samples normalised to [0, 1],
//! R, G, B and alpha when either image has one. Row sums are added in row order, not by rayon's
//! reduction tree, so the result does not depend on the thread count.

use image::DynamicImage;
use rayon::prelude::*;

use super::error::MetricsError;
use super::samples::{Rgba, Samples, common_size};

/// What one pass over both images' samples measures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Differences {
    /// Sum of squared sample differences.
    pub sum_squares: f64,
    /// How many samples were compared: pixels times `channels`.
    pub samples: u64,
    /// Channels compared per pixel: 3 (RGB) or 4 (RGBA, when either image has alpha).
    pub channels: usize,
    /// The largest absolute sample difference.
    pub max_abs: f64,
}

impl Differences {
    pub fn rmse(&self) -> f64 {
        (self.sum_squares / self.samples as f64).sqrt()
    }
}

/// Compare every sample of `a` and `b`.
pub(crate) fn differences(a: &DynamicImage, b: &DynamicImage) -> Result<Differences, MetricsError> {
    let (width, height) = common_size(a, b)?;
    let (sa, sb) = (Samples::new(a), Samples::new(b));
    let channels = if sa.has_alpha() || sb.has_alpha() {
        4
    } else {
        3
    };
    // Floats are linear light and integers sRGB-encoded: compare a mixed pair in the encoding.
    let encode_float = sa.is_float() != sb.is_float();
    let rows: Vec<(f64, f64)> = (0..height)
        .into_par_iter()
        .map_init(
            || (vec![Rgba::default(); width], vec![Rgba::default(); width]),
            |(ra, rb), y| {
                sa.encoded_row(y, encode_float, ra);
                sb.encoded_row(y, encode_float, rb);
                let (mut sum, mut max) = (0.0, 0.0f64);
                for (pa, pb) in ra.iter().zip(rb.iter()) {
                    for c in 0..channels {
                        let d = pa[c] - pb[c];
                        sum += d * d;
                        max = max.max(d.abs());
                    }
                }
                (sum, max)
            },
        )
        .collect();
    Ok(Differences {
        sum_squares: rows.iter().map(|r| r.0).sum(),
        samples: (width * height * channels) as u64,
        channels,
        max_abs: rows.iter().map(|r| r.1).fold(0.0, f64::max),
    })
}

/// Root-mean-square difference of the normalised samples, in [0, 1].
pub fn rmse(a: &DynamicImage, b: &DynamicImage) -> Result<f64, MetricsError> {
    Ok(differences(a, b)?.rmse())
}

/// Peak signal-to-noise ratio in dB with peak 1: `20 log10(1 / rmse)`, `+inf` for identical images.
pub fn psnr(a: &DynamicImage, b: &DynamicImage) -> Result<f64, MetricsError> {
    Ok(psnr_from_rmse(rmse(a, b)?))
}

/// PSNR in dB (peak 1) from an RMSE; `+inf` when `rmse` is 0.
pub fn psnr_from_rmse(rmse: f64) -> f64 {
    20.0 * (1.0 / rmse).log10()
}

/// The largest absolute difference of any normalised sample, in [0, 1] (×255 for 8-bit levels).
pub fn max_abs_diff(a: &DynamicImage, b: &DynamicImage) -> Result<f64, MetricsError> {
    Ok(differences(a, b)?.max_abs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{GrayImage, ImageBuffer, Luma, Rgb, RgbImage, Rgba, RgbaImage};

    fn gradient(w: u32, h: u32) -> RgbImage {
        RgbImage::from_fn(w, h, |x, y| {
            Rgb([(x * 7) as u8, (y * 11) as u8, ((x + y) * 3) as u8])
        })
    }

    #[test]
    fn identical_images() {
        let a = DynamicImage::ImageRgb8(gradient(17, 9));
        let d = differences(&a, &a).unwrap();
        assert_eq!((d.rmse(), d.max_abs, d.channels), (0.0, 0.0, 3));
        assert_eq!(psnr(&a, &a).unwrap(), f64::INFINITY);
    }

    #[test]
    fn constant_offset_on_every_channel() {
        let img = gradient(31, 13);
        let mut shifted = img.clone();
        shifted
            .pixels_mut()
            .for_each(|p| p.0.iter_mut().for_each(|v| *v += 10));
        let (a, b) = (
            DynamicImage::ImageRgb8(img),
            DynamicImage::ImageRgb8(shifted),
        );
        let d = 10.0 / 255.0;
        assert!((rmse(&a, &b).unwrap() - d).abs() < 1e-12);
        assert!((max_abs_diff(&a, &b).unwrap() - d).abs() < 1e-15);
        // 20 log10(255 / 10) = 28.1308 dB.
        let p = psnr(&a, &b).unwrap();
        assert!((p - 20.0 * (1.0 / d).log10()).abs() < 1e-10);
        assert!((p - 28.130_803_6).abs() < 1e-6, "{p}");
    }

    #[test]
    fn one_changed_pixel() {
        let a = gradient(20, 10);
        let mut b = a.clone();
        b.put_pixel(3, 4, Rgb([255, 0, 0]));
        let diffs = a.get_pixel(3, 4).0.map(f64::from);
        let sum_sq: f64 = [diffs[0] - 255.0, diffs[1], diffs[2]]
            .iter()
            .map(|d| (d / 255.0).powi(2))
            .sum();
        let (a, b) = (DynamicImage::ImageRgb8(a), DynamicImage::ImageRgb8(b));
        let want = (sum_sq / (3.0 * 200.0)).sqrt();
        assert!((rmse(&a, &b).unwrap() - want).abs() < 1e-15);
        // Pixel (3, 4) is (21, 44, 21): red moved 234 levels, the most.
        assert!((max_abs_diff(&a, &b).unwrap() * 255.0 - 234.0).abs() < 1e-12);
    }

    #[test]
    fn alpha_counts_when_either_image_has_it() {
        let opaque = DynamicImage::ImageRgb8(RgbImage::from_pixel(2, 2, Rgb([9, 9, 9])));
        let mut half = RgbaImage::from_pixel(2, 2, Rgba([9, 9, 9, 255]));
        half.put_pixel(0, 0, Rgba([9, 9, 9, 0]));
        let d = differences(&opaque, &DynamicImage::ImageRgba8(half)).unwrap();
        assert_eq!((d.channels, d.samples, d.max_abs), (4, 16, 1.0));
        assert_eq!(d.rmse(), 0.25); // sqrt(1 / 16)
    }

    #[test]
    fn grey_equals_rgb_and_bit_depths_normalise() {
        let grey = DynamicImage::ImageLuma8(GrayImage::from_pixel(3, 2, Luma([51])));
        let rgb = DynamicImage::ImageRgb8(RgbImage::from_pixel(3, 2, Rgb([51, 51, 51])));
        let deep = DynamicImage::ImageRgb16(ImageBuffer::from_pixel(3, 2, Rgb([13107u16; 3])));
        assert_eq!(rmse(&grey, &rgb).unwrap(), 0.0);
        assert_eq!(rmse(&grey, &deep).unwrap(), 0.0); // 51/255 = 13107/65535 = 0.2
    }

    #[test]
    fn psnr_of_known_rmse() {
        assert!((psnr_from_rmse(0.1) - 20.0).abs() < 1e-12);
        assert!((psnr_from_rmse(0.5) - 6.020_599_913_279_624).abs() < 1e-12);
        assert_eq!(psnr_from_rmse(1.0), 0.0);
        assert_eq!(psnr_from_rmse(0.0), f64::INFINITY);
    }
}
