//! Resampling: reconstruction filters, edge modes, per-axis weight tables and `resize`.
//!
//! The pieces are separate because `rotate` and `convolve` reuse them:
//!
//! * [`Filter`] (`filter.rs`): the closed set of 1-D kernels with their support radius,
//!   evaluated at any distance; [`plot_kernels`] (`plot.rs`) draws them.
//! * [`Edge`] (`edge.rs`): what a tap outside the image reads, as an index mapping per axis.
//! * [`AxisWeights`] (`weights.rs`): for each output sample, the first source index and the
//!   normalised weights, edges folded in, summing to exactly 1.0 in f32 in any order; the raw
//!   kernel taps at any point ([`RawTaps`]) and the exact normalisation ([`unit_sum`]) are public
//!   for samplers that are not axis-aligned.
//! * [`resize`] (`resize.rs`; the passes in `pass.rs`, their order, tasks and streaming in
//!   `pipeline.rs` and `ring.rs`, the sample conversions in `transfer.rs` and `rounding.rs`):
//!   separable two-pass resizing in linear light with premultiplied alpha.
//! * [`target`] (`size.rs`): the output size from a width, a height, a box with a [`Fit`], or a
//!   scale.
//! * `fixed/`: the fixed-point kernels (14-bit samples and weights, AVX-512 where the CPU has
//!   it): `resize`'s fixed-point path, and the footprint loop of `rotate`'s fixed-point warp
//!   (`rotate/warp_fixed.rs`, beside the f32 `rotate/warp.rs` and its sampler
//!   `rotate/footprint_f32.rs`; the fixed-point one is `fixed/footprint_i16.rs`).
//!
//! Conventions shared by all of them: pixel `i` covers `[i, i + 1)` with its centre at `i + 0.5`;
//! kernels are functions of the distance in source pixels; shrinking stretches the kernel by the
//! scale factor (antialiasing), enlarging does not (interpolation).

mod accuracy;
mod convolve;
mod edge;
mod filter;
mod fixed;
mod layout;
mod pass;
mod pipeline;
mod plot;
mod resize;
mod ring;
mod rotate;
mod rounding;
mod size;
mod transfer;
mod weights;

pub use accuracy::{FilterStudy, StudyError, filter_tradeoff};
pub use convolve::{
    Convolution, ConvolveError, ConvolveOptions, Kernel, KernelError, MAX_BOX_RADIUS, convolve,
};
pub use edge::Edge;
pub use filter::{Filter, FilterError, Sigma};
pub use plot::plot_kernels;
pub use resize::{Precision, ResizeError, ResizeOptions, resize};
pub use rotate::{
    Background, Canvas, DEFAULT_ROTATE_FILTER, RotateError, RotateOptions, rotate, rotated_size,
};
pub use size::{Fit, Region, SizeError, SizeSpec, Target, target};
pub use transfer::Colorspace;
pub use weights::{AxisWeights, RawTaps, Taps, unit_sum};
