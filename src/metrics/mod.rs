//! How different two images are: the instrument every accuracy/time trade-off in this project is
//! measured with (`toolkit compare` is a thin layer over [`compare`]).
//!
//! | metric | on | unit |
//! |---|---|---|
//! | [`rmse`], [`max_abs_diff`] | stored samples in [0, 1]: R, G, B, and alpha when either image has it | fraction of full scale (×255: 8-bit levels) |
//! | [`psnr`] | the same, `20 log10(1 / RMSE)` | dB, peak 1; `+inf` when identical |
//! | [`ssim`] | luma of the stored samples, 11×11 Gaussian window | 1 = identical |
//! | [`perceptual`] | linear light, Gaussian-blurred, then Oklab | ΔE: mean and 95th percentile |
//!
//! Why these choices:
//!
//! * **Stored samples for the signal metrics.** RMSE, PSNR, the maximum and SSIM compare what the
//!   file holds, normalised (8-bit /255, 16-bit /65535, float as is), so an 8-bit and a 16-bit copy
//!   of the same picture compare equal and a one-level error reads as 1/255. Grey images compare as
//!   R = G = B; a missing alpha is opaque (1.0). This crate's float images are linear light (see
//!   [`crate::io`]): two float images compare as stored, but a float image against an integer one
//!   is sRGB-encoded first, so the pair is compared in one encoding rather than silently mixing two.
//! * **A perceptual metric for dithering** ([`perceptual`]): blurring by a Gaussian of `sigma`
//!   pixels stands for viewing distance, so noise that averages out to the right colour costs
//!   little while banding and colour shifts do not.
//! * **Sizes must match.** Images of different sizes are an error ([`MetricsError::SizeMismatch`]),
//!   never a silent crop: a crop would hide an off-by-one in whatever produced the image.
//! * **Deterministic.** Work is parallel over rows, but partial sums are added in row order, so the
//!   numbers do not change with the thread count.
//! * **`f64` throughout**, so the known answers the tests check hold to 1e-12. The price is memory:
//!   SSIM and ΔE keep `f64` planes, about 100 bytes per pixel at their peak (a 2048×2048 pair: SSIM
//!   0.5 s, ΔE 1.3 s of CPU, 0.47 GB); RMSE and the maximum stream rows and need none.
//!
//! The separable [`blur`] is public on its own: resampling builds on its per-axis weights.

pub mod blur;
mod diff;
mod error;
mod perceptual;
mod samples;
mod ssim;

use image::DynamicImage;
use serde::{Serialize, Serializer};

pub use diff::{max_abs_diff, psnr, psnr_from_rmse, rmse};
pub use error::MetricsError;
pub use perceptual::{DeltaE, delta_e, delta_e_map, percentile, perceptual};
pub use ssim::{SSIM_SIGMA, ssim};

/// How to compare.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CompareOptions {
    /// Standard deviation in pixels of the Gaussian blur before the perceptual metric (0: none).
    pub sigma: f64,
}

impl Default for CompareOptions {
    /// Sigma 1 pixel: roughly a screen at arm's length, where single-pixel dither noise fades.
    fn default() -> Self {
        CompareOptions { sigma: 1.0 }
    }
}

/// Every metric of one comparison.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Comparison {
    /// Width in pixels (both images).
    pub width: u32,
    /// Height in pixels (both images).
    pub height: u32,
    /// Channels compared by the sample metrics: 3 (RGB), or 4 when either image has alpha.
    pub channels: usize,
    /// Whether every compared sample is equal (RMSE 0, PSNR infinite).
    pub identical: bool,
    /// Root-mean-square sample difference, in [0, 1].
    pub rmse: f64,
    /// PSNR in dB with peak 1; `+inf` for identical images, serialised as `null`.
    #[serde(serialize_with = "finite_or_null")]
    pub psnr_db: f64,
    /// Largest absolute sample difference, in [0, 1].
    pub max_abs_diff: f64,
    /// The same in 8-bit levels (×255).
    pub max_abs_diff_levels: f64,
    /// Mean SSIM of the luma.
    pub ssim: f64,
    /// The blur's sigma in pixels for the ΔE figures.
    pub sigma: f64,
    /// Mean Oklab ΔE after the blur.
    pub delta_e_mean: f64,
    /// 95th-percentile (nearest rank) Oklab ΔE after the blur.
    pub delta_e_p95: f64,
}

fn finite_or_null<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    if v.is_finite() {
        s.serialize_f64(*v)
    } else {
        s.serialize_none()
    }
}

/// One of the numbers a [`Comparison`] holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    /// [`Comparison::rmse`].
    Rmse,
    /// [`Comparison::psnr_db`].
    Psnr,
    /// [`Comparison::max_abs_diff`].
    Max,
    /// [`Comparison::ssim`].
    Ssim,
    /// [`Comparison::delta_e_mean`].
    DeltaE,
    /// [`Comparison::delta_e_p95`].
    DeltaEP95,
}

impl Metric {
    /// Every metric, in report order.
    pub const ALL: [Metric; 6] = [
        Metric::Rmse,
        Metric::Psnr,
        Metric::Max,
        Metric::Ssim,
        Metric::DeltaE,
        Metric::DeltaEP95,
    ];

    /// The metric's command-line name: `rmse`, `psnr`, `max`, `ssim`, `delta-e`, `delta-e-p95`.
    pub fn name(self) -> &'static str {
        match self {
            Metric::Rmse => "rmse",
            Metric::Psnr => "psnr",
            Metric::Max => "max",
            Metric::Ssim => "ssim",
            Metric::DeltaE => "delta-e",
            Metric::DeltaEP95 => "delta-e-p95",
        }
    }

    /// The metric called `name` (see [`Metric::name`]).
    pub fn from_name(name: &str) -> Option<Metric> {
        Metric::ALL.into_iter().find(|m| m.name() == name)
    }
}

impl Comparison {
    /// The value of `metric`.
    pub fn get(&self, metric: Metric) -> f64 {
        match metric {
            Metric::Rmse => self.rmse,
            Metric::Psnr => self.psnr_db,
            Metric::Max => self.max_abs_diff,
            Metric::Ssim => self.ssim,
            Metric::DeltaE => self.delta_e_mean,
            Metric::DeltaEP95 => self.delta_e_p95,
        }
    }
}

/// Measure every metric of `a` against `b`.
pub fn compare(
    a: &DynamicImage,
    b: &DynamicImage,
    opts: &CompareOptions,
) -> Result<Comparison, MetricsError> {
    // First, as it also checks sigma: a bad option fails before any other work.
    let delta_e = perceptual(a, b, opts.sigma)?;
    let d = diff::differences(a, b)?;
    let rmse = d.rmse();
    Ok(Comparison {
        width: a.width(),
        height: a.height(),
        channels: d.channels,
        identical: rmse == 0.0,
        rmse,
        psnr_db: psnr_from_rmse(rmse),
        max_abs_diff: d.max_abs,
        max_abs_diff_levels: d.max_abs * 255.0,
        ssim: ssim(a, b)?,
        sigma: opts.sigma,
        delta_e_mean: delta_e.mean,
        delta_e_p95: delta_e.p95,
    })
}

/// Measure only `metric` of `a` against `b`: the same number [`compare`] reports, without the cost
/// of the others.
pub fn measure(
    a: &DynamicImage,
    b: &DynamicImage,
    metric: Metric,
    opts: &CompareOptions,
) -> Result<f64, MetricsError> {
    match metric {
        Metric::Rmse => rmse(a, b),
        Metric::Psnr => psnr(a, b),
        Metric::Max => max_abs_diff(a, b),
        Metric::Ssim => ssim(a, b),
        Metric::DeltaE => Ok(perceptual(a, b, opts.sigma)?.mean),
        Metric::DeltaEP95 => Ok(perceptual(a, b, opts.sigma)?.p95),
    }
}

#[cfg(test)]
mod tests;
