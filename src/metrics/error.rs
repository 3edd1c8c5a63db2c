//! The one error type of the metrics: images that cannot be compared, or a blur out of range.

/// The widest blur accepted, in pixels: wider is no viewing distance any more, and its kernel
/// would cost time and memory for nothing (public as `blur::Kernel::MAX_SIGMA`).
pub(crate) const MAX_SIGMA: f64 = 100.0;

/// Why two images could not be compared.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MetricsError {
    /// The images have different sizes.
    #[error(
        "images differ in size: A is {}x{}, B is {}x{}: expected equal sizes (resize first)",
        a.0, a.1, b.0, b.1
    )]
    SizeMismatch {
        /// Width and height of the first image.
        a: (u32, u32),
        /// Width and height of the second image.
        b: (u32, u32),
    },
    /// The images have no pixels.
    #[error("images are {width}x{height}: expected at least 1x1 pixels")]
    Empty {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    /// The blur's standard deviation is out of range.
    #[error("blur sigma is {sigma}: expected a number of pixels from 0 to {max}", max = MAX_SIGMA)]
    InvalidSigma {
        /// The sigma given.
        sigma: f64,
    },
}
