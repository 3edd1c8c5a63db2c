//! Why an image cannot be rotated as asked: the one error type of `rotate`.

use super::footprint_f32;
use crate::resample::filter::Filter;

/// Why an image cannot be rotated as asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RotateError {
    /// An angle that is infinite or NaN.
    #[error("angle {degrees}: expected a finite number of degrees")]
    Angle {
        /// What was given.
        degrees: f64,
    },
    /// A background that is neither `transparent` nor a hex colour.
    #[error(
        "invalid background '{text}': expected 'transparent' or a colour #rrggbb or #rrggbbaa, \
         like #ffffff"
    )]
    Background {
        /// What was given.
        text: String,
    },
    /// A filter wider than the footprint takes.
    #[error(
        "filter {filter} reaches {support} pixels: rotate takes filters that reach at most {} \
         (every named one, gaussian up to sigma 1); blur with convolve first",
        footprint_f32::MAX_TAPS / 2
    )]
    Filter {
        /// The filter asked for.
        filter: Filter,
        /// Its support radius in pixels.
        support: f64,
    },
    /// An output over the pixel budget.
    #[error(
        "rotated image would be {width}x{height} pixels, over the limit of {max_pixels} \
         (raise it with --max-pixels, or keep the size with --crop)"
    )]
    TooLarge {
        /// Output width.
        width: u64,
        /// Output height.
        height: u64,
        /// The budget.
        max_pixels: u64,
    },
}
