//! `toolkit`: what a graphics course's "sampling and perspective" lectures teach, built for real use.
//!
//! The library is the product; the `toolkit` binary only parses arguments, calls it and prints.
//!
//! * [`io`]: read every common image format under a pixel budget, write by extension, atomically.
//! * [`color`]: the sRGB transfer function, Y'UV matrices and the lecture's colour inversion.
//! * [`metrics`]: RMSE, PSNR, maximum difference, SSIM and a blurred-Oklab perceptual error: the
//!   instrument every accuracy/time trade-off in this project is measured with.
//! * [`pattern`]: analytic test images (zone plate, checkerboard, ramps, colour wheel) that show
//!   aliasing, banding and gamut problems.
//! * [`resample`]: reconstruction filters, edge modes, exact weight tables and `resize` (linear
//!   light, premultiplied alpha, 8/16-bit and float).
//! * [`project`]: the lecture's projections and the one camera that projects points and generates
//!   eye rays (shared with the ray tracer).
#![forbid(unsafe_code)]
#![warn(missing_docs, missing_debug_implementations)]

pub mod color;
pub mod io;
pub mod metrics;
pub mod pattern;
pub mod plot;
pub mod project;
pub mod resample;
pub mod trace;
pub mod tradeoff;
