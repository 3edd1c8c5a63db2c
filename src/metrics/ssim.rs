//! SSIM (Wang, Bovik, Sheikh and Simoncelli 2004) on luma, with their constants.
//!
//! * Luma `Y = 0.299 R + 0.587 G + 0.114 B` of the stored samples in [0, 1] (as for RMSE, a float
//!   image compared with an integer one is sRGB-encoded first); alpha is ignored.
//! * Gaussian window, sigma 1.5: [`Kernel::gaussian`] cuts it at radius ceil(4.5) = 5, the
//!   paper's 11×11 window. `K1 = 0.01`, `K2 = 0.03`, dynamic range `L = 1`.
//! * Borders: the window is clipped to the image and renormalised ([`Edge::Clip`]), and the SSIM
//!   map is averaged over every pixel. Cropping to the "valid" region instead would ignore a 5-pixel
//!   frame and leave nothing of an image smaller than 11×11; clipping gives every image a value.
//! * Local statistics are `E[x²] − E[x]²` etc. in `f64`. The expression is symmetric enough that
//!   two identical images give each pixel exactly 1, so their mean SSIM is exactly 1.

use image::DynamicImage;
use rayon::prelude::*;

use super::blur::{Edge, Kernel, blur_rows};
use super::error::MetricsError;
use super::samples::{Rgba, Samples, common_size};

/// The Gaussian window's standard deviation in pixels.
pub const SSIM_SIGMA: f64 = 1.5;
/// `C1 = (K1 L)²` with `K1 = 0.01`, `L = 1`.
const C1: f64 = 0.01 * 0.01;
/// `C2 = (K2 L)²` with `K2 = 0.03`, `L = 1`.
const C2: f64 = 0.03 * 0.03;

/// Luma of encoded RGB, BT.601 weights as in the SSIM paper's reference code.
fn luma(p: &Rgba) -> f64 {
    0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]
}

/// Mean SSIM of the luma of `a` and `b`: 1 for identical images, lower the more their local
/// means, contrasts and structures differ (it can be negative for anti-correlated images).
pub fn ssim(a: &DynamicImage, b: &DynamicImage) -> Result<f64, MetricsError> {
    let (width, height) = common_size(a, b)?;
    let (sa, sb) = (Samples::new(a), Samples::new(b));
    let encode_float = sa.is_float() != sb.is_float();
    // Per pixel: x, y, x², y², xy. Their window means are E[x], E[y], E[x²], E[y²], E[xy].
    let mut moments = vec![[0.0; 5]; width * height];
    moments.par_chunks_mut(width).enumerate().for_each_init(
        || (vec![Rgba::default(); width], vec![Rgba::default(); width]),
        |(ra, rb), (y, row)| {
            sa.encoded_row(y, encode_float, ra);
            sb.encoded_row(y, encode_float, rb);
            for ((m, pa), pb) in row.iter_mut().zip(ra.iter()).zip(rb.iter()) {
                let (x, y) = (luma(pa), luma(pb));
                *m = [x, y, x * x, y * y, x * y];
            }
        },
    );
    let window = Kernel::gaussian(SSIM_SIGMA).expect("1.5 is within the accepted sigmas");
    let row_sums = blur_rows(&moments, width, height, &window, Edge::Clip, |_, row| {
        row.iter().map(local_ssim).sum::<f64>()
    });
    Ok(row_sums.iter().sum::<f64>() / (width * height) as f64)
}

/// SSIM at one pixel from the window means `[E x, E y, E x², E y², E xy]`.
///
/// Written so that `x == y` gives exactly 1: then `2·μx·μy == μx² + μy²` and `2·σxy == σx² + σy²`
/// hold bit for bit (doubling is exact in binary floating point).
pub(crate) fn local_ssim(m: &[f64; 5]) -> f64 {
    let [mx, my, exx, eyy, exy] = *m;
    let (vx, vy, cxy) = (exx - mx * mx, eyy - my * my, exy - mx * my);
    ((2.0 * mx * my + C1) * (2.0 * cxy + C2)) / ((mx * mx + my * my + C1) * (vx + vy + C2))
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{Rgb, RgbImage};

    fn image(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 3]) -> DynamicImage {
        DynamicImage::ImageRgb8(RgbImage::from_fn(w, h, |x, y| Rgb(f(x, y))))
    }

    /// A scrambled but deterministic texture (a linear congruential sequence).
    fn texture(w: u32, h: u32, offset: u8) -> DynamicImage {
        image(w, h, |x, y| {
            let v = (x.wrapping_mul(2_654_435_761u32.wrapping_mul(y + 1)) >> 13) % 200;
            [
                v as u8 + offset,
                (v as u8 / 2) + offset,
                (200 - v) as u8 + offset,
            ]
        })
    }

    #[test]
    fn identical_images_give_exactly_one() {
        for (w, h) in [(40, 30), (3, 2), (1, 1)] {
            let a = texture(w, h, 0);
            assert_eq!(ssim(&a, &a).unwrap(), 1.0, "{w}x{h}");
        }
    }

    #[test]
    fn flat_images_match_the_luminance_term() {
        // Flat images: no variance, so contrast and structure terms are C2 / C2 = 1.
        let a = image(16, 12, |_, _| [100, 150, 200]);
        let b = image(16, 12, |_, _| [120, 170, 220]);
        let mu = |p: [f64; 3]| luma(&[p[0] / 255.0, p[1] / 255.0, p[2] / 255.0, 1.0]);
        let (mx, my) = (mu([100.0, 150.0, 200.0]), mu([120.0, 170.0, 220.0]));
        let want = (2.0 * mx * my + C1) / (mx * mx + my * my + C1);
        let got = ssim(&a, &b).unwrap();
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        // Luma 0.55196 vs 0.63039: the luminance term alone is 0.991239.
        assert!((got - 0.991_239_141_8).abs() < 1e-9, "{got}");
    }

    #[test]
    fn matches_a_direct_two_dimensional_window() {
        // The reference: for each pixel, the clipped 11x11 Gaussian window summed directly.
        let (w, h) = (23usize, 17usize);
        let (a, b) = (
            texture(w as u32, h as u32, 0),
            texture(w as u32, h as u32, 40),
        );
        let ya: Vec<f64> = a.to_rgb8().pixels().map(|p| luma(&px(p))).collect();
        let yb: Vec<f64> = b.to_rgb8().pixels().map(|p| luma(&px(p))).collect();
        let g = |d: i64| (-((d * d) as f64) / (2.0 * SSIM_SIGMA * SSIM_SIGMA)).exp();
        let mut total = 0.0;
        for y in 0..h as i64 {
            for x in 0..w as i64 {
                let mut m = [0.0; 5];
                let mut wsum = 0.0;
                for v in (y - 5).max(0)..=(y + 5).min(h as i64 - 1) {
                    for u in (x - 5).max(0)..=(x + 5).min(w as i64 - 1) {
                        let wt = g(u - x) * g(v - y);
                        let i = v as usize * w + u as usize;
                        let (p, q) = (ya[i], yb[i]);
                        for (mk, s) in m.iter_mut().zip([p, q, p * p, q * q, p * q]) {
                            *mk += wt * s;
                        }
                        wsum += wt;
                    }
                }
                total += local_ssim(&m.map(|s| s / wsum));
            }
        }
        let want = total / (w * h) as f64;
        let got = ssim(&a, &b).unwrap();
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        assert!(got > 0.0 && got < 1.0, "{got}");
    }

    fn px(p: &Rgb<u8>) -> Rgba {
        let [r, g, b] = p.0.map(|v| f64::from(v) / 255.0);
        [r, g, b, 1.0]
    }

    #[test]
    fn inverted_structure_scores_below_zero() {
        let a = image(24, 24, |x, y| [((x + y) % 2 * 255) as u8; 3]);
        let b = image(24, 24, |x, y| [((x + y + 1) % 2 * 255) as u8; 3]);
        let s = ssim(&a, &b).unwrap();
        assert!(s < -0.9, "{s}");
    }
}
