//! `convolve`: filter an image with a kernel written out, a Gaussian, a box or an unsharp mask,
//! under the same rules as `resize`: linear light by default ([`Colorspace::Srgb`] filters the
//! stored values), colour premultiplied by alpha before filtering and divided after, 8- and
//! 16-bit and float images in their own depth, f32 inside, rows in parallel, and the four
//! [`Edge`] modes for taps beyond the border.
//!
//! * **A kernel** ([`Kernel`], `kernel_text.rs`) is laid over the image as written: the weight in
//!   row 1, column 1 multiplies the neighbour up and to the left (correlation, as OpenCV's
//!   `filter2D`; for the symmetric kernels of blurs and sharpeners it is the same as convolution).
//!   Normalised by its sum unless asked not to; a zero-sum kernel (an edge detector) cannot be
//!   normalised and is refused rather than silently used as written. Direct, `w·h` taps per pixel
//!   (`direct.rs`).
//! * **A Gaussian** is the resampling filter at scale 1 ([`Filter::Gaussian`], cut at 4σ) in
//!   `resize`'s separable passes, with the same exact per-axis weight tables and edge folding
//!   ([`AxisWeights`], [`super::pipeline`]).
//! * **A box** of radius `r` averages the `(2r + 1)²` pixels around each one with running sums
//!   (`boxsum.rs`): a constant cost per pixel whatever the radius.
//! * **An unsharp mask** is `original + amount·(original − gaussian)`, per premultiplied channel.
//!
//! A constant image stays exactly constant under every normalised kernel and every edge mode
//! (with [`Edge::Transparent`] the colour does, while the alpha fades at the border).

mod boxsum;
mod direct;
mod kernel_text;
mod plane;

use image::{DynamicImage, ImageBuffer, Pixel};
use rayon::prelude::*;

use super::edge::Edge;
use super::filter::{Filter, Sigma};
use super::layout::with_alpha;
use super::pipeline::{self, Order, Passes};
use super::transfer::{Codec, Colorspace, FloatCodec, IntCodec};
use super::weights::AxisWeights;
use plane::Plane;

pub use kernel_text::{Kernel, KernelError};

/// The largest box radius: `(2r + 1)²` stays far below 2^29, so the box's f64 running sums of a
/// constant are exact (see `boxsum.rs`).
pub const MAX_BOX_RADIUS: u32 = 4096;

/// One filtering operation, checked when made.
#[derive(Debug, Clone, PartialEq)]
pub struct Convolution(Operation);

#[derive(Debug, Clone, PartialEq)]
enum Operation {
    Kernel { kernel: Kernel, sum: f64 },
    Gaussian(Sigma),
    Box(usize),
    Unsharp { sigma: Sigma, amount: f32 },
}

/// Why a convolution cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConvolveError {
    /// A kernel that cannot be used.
    #[error(transparent)]
    Kernel(#[from] KernelError),
    /// A Gaussian sigma out of range.
    #[error(
        "gaussian sigma {value}: expected a number of pixels from {} to {}",
        Sigma::MIN,
        Sigma::MAX
    )]
    Sigma {
        /// What was given.
        value: f64,
    },
    /// A box radius out of range.
    #[error("box radius {value}: expected a whole number of pixels from 1 to {MAX_BOX_RADIUS}")]
    Radius {
        /// What was given.
        value: i64,
    },
    /// An unsharp amount that is negative or not finite.
    #[error("unsharp amount {value}: expected a finite number of at least 0 (0 changes nothing)")]
    Amount {
        /// What was given.
        value: f64,
    },
}

fn sigma(value: f64) -> Result<Sigma, ConvolveError> {
    Sigma::new(value).map_err(|_| ConvolveError::Sigma { value })
}

impl Convolution {
    /// The kernel, divided by its sum if `normalize` (refused for a zero-sum kernel).
    pub fn kernel(kernel: Kernel, normalize: bool) -> Result<Convolution, ConvolveError> {
        let kernel = if normalize {
            kernel.normalized()?
        } else {
            kernel
        };
        // A normalised kernel sums to 1 by construction; its f64 sum may be off by rounding.
        let sum = if normalize { 1.0 } else { kernel.sum() };
        Ok(Convolution(Operation::Kernel { kernel, sum }))
    }

    /// A separable Gaussian of standard deviation `sigma` pixels ([`Sigma::MIN`] to
    /// [`Sigma::MAX`]).
    pub fn gaussian(sigma_px: f64) -> Result<Convolution, ConvolveError> {
        Ok(Convolution(Operation::Gaussian(sigma(sigma_px)?)))
    }

    /// The mean of the `(2·radius + 1)²` pixels around each pixel, radius 1 to
    /// [`MAX_BOX_RADIUS`].
    pub fn box_blur(radius: i64) -> Result<Convolution, ConvolveError> {
        match usize::try_from(radius) {
            Ok(r) if (1..=MAX_BOX_RADIUS as usize).contains(&r) => {
                Ok(Convolution(Operation::Box(r)))
            }
            _ => Err(ConvolveError::Radius { value: radius }),
        }
    }

    /// `original + amount·(original − gaussian(sigma))`: sharpening by `amount` (0 changes
    /// nothing, 1 doubles the detail finer than about `sigma` pixels).
    pub fn unsharp(sigma_px: f64, amount: f64) -> Result<Convolution, ConvolveError> {
        if !(amount.is_finite() && amount >= 0.0) {
            return Err(ConvolveError::Amount { value: amount });
        }
        Ok(Convolution(Operation::Unsharp {
            sigma: sigma(sigma_px)?,
            amount: amount as f32,
        }))
    }
}

/// What to filter with and how.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvolveOptions {
    /// The operation.
    pub convolution: Convolution,
    /// What taps beyond the image read.
    pub edge: Edge,
    /// Filter linear light (default) or the stored sRGB values.
    pub colorspace: Colorspace,
}

impl ConvolveOptions {
    /// `convolution` with clamped edges in linear light.
    pub fn new(convolution: Convolution) -> ConvolveOptions {
        ConvolveOptions {
            convolution,
            edge: Edge::Clamp,
            colorspace: Colorspace::Linear,
        }
    }
}

/// Filter `img` as `opts` says. The output has the input's size, layout and depth, plus alpha
/// for [`Edge::Transparent`].
pub fn convolve(img: &DynamicImage, opts: &ConvolveOptions) -> DynamicImage {
    use DynamicImage as I;
    let img = if opts.edge.is_transparent() {
        with_alpha(img)
    } else {
        img.clone()
    };
    let c8 = || IntCodec::<u8>::new(opts.colorspace);
    let c16 = || IntCodec::<u16>::new(opts.colorspace);
    let cf = FloatCodec {
        colorspace: opts.colorspace,
    };
    // Per layout: <sample, codec, channels, horizontal band rows (as in resize)>.
    match &img {
        I::ImageLuma8(b) => I::ImageLuma8(run::<_, _, _, 1, 32>(b, &c8(), opts)),
        I::ImageLumaA8(b) => I::ImageLumaA8(run::<_, _, _, 2, 16>(b, &c8(), opts)),
        I::ImageRgb8(b) => I::ImageRgb8(run::<_, _, _, 3, 8>(b, &c8(), opts)),
        I::ImageRgba8(b) => I::ImageRgba8(run::<_, _, _, 4, 8>(b, &c8(), opts)),
        I::ImageLuma16(b) => I::ImageLuma16(run::<_, _, _, 1, 32>(b, &c16(), opts)),
        I::ImageLumaA16(b) => I::ImageLumaA16(run::<_, _, _, 2, 16>(b, &c16(), opts)),
        I::ImageRgb16(b) => I::ImageRgb16(run::<_, _, _, 3, 8>(b, &c16(), opts)),
        I::ImageRgba16(b) => I::ImageRgba16(run::<_, _, _, 4, 8>(b, &c16(), opts)),
        I::ImageRgb32F(b) => I::ImageRgb32F(run::<_, _, _, 3, 8>(b, &cf, opts)),
        I::ImageRgba32F(b) => I::ImageRgba32F(run::<_, _, _, 4, 8>(b, &cf, opts)),
        // A layout added to `image` later: filter it as float RGBA.
        other => I::ImageRgba32F(run::<_, _, _, 4, 8>(&other.to_rgba32f(), &cf, opts)),
    }
}

/// The separable Gaussian of `sigma` over a `width`×`height` image, as `resize`'s passes.
fn gaussian_passes(sigma: Sigma, edge: Edge, (width, height): (usize, usize)) -> Passes {
    let x = AxisWeights::new(Filter::Gaussian(sigma), edge, width, width);
    let y = AxisWeights::new(Filter::Gaussian(sigma), edge, height, height);
    let order = Order::cheaper(&x, &y);
    Passes::Both(x, y, order)
}

/// Filters the samples of a `C`-channel image (horizontal passes in bands of `B` rows).
fn run<P, S, K, const C: usize, const B: usize>(
    img: &ImageBuffer<P, Vec<S>>,
    codec: &K,
    opts: &ConvolveOptions,
) -> ImageBuffer<P, Vec<S>>
where
    P: Pixel<Subpixel = S>,
    S: Copy + Default + Send + Sync,
    K: Codec<S>,
{
    let (width, height) = (img.width() as usize, img.height() as usize);
    let mut plane = Plane {
        width,
        height,
        pixels: vec![[0f32; C]; width * height],
    };
    plane
        .pixels
        .par_chunks_mut(width)
        .zip(img.as_raw().par_chunks(width * C))
        .for_each(|(out, row)| codec.load_row(row, out));
    let stride = width * C;
    let mut out = vec![S::default(); stride * height];
    let store = |row: &[[f32; C]], out: &mut [S]| codec.store_row(row, out);
    match &opts.convolution.0 {
        Operation::Kernel { kernel, sum } => {
            direct::correlate(
                &plane,
                (kernel, *sum),
                opts.edge,
                (&mut out, stride),
                &store,
            );
        }
        Operation::Box(radius) => {
            boxsum::box_mean(&plane, *radius, opts.edge, (&mut out, stride), &store);
        }
        Operation::Gaussian(sigma) => {
            let passes = gaussian_passes(*sigma, opts.edge, (width, height));
            pipeline::run::<S, C, B>(&passes, &plane, &mut out, stride, &store);
        }
        Operation::Unsharp { sigma, amount } => {
            let passes = gaussian_passes(*sigma, opts.edge, (width, height));
            // The passes write samples, `C` floats per pixel.
            let mut blurred = vec![0f32; stride * height];
            let copy = |row: &[[f32; C]], out: &mut [f32]| out.copy_from_slice(row.as_flattened());
            pipeline::run::<f32, C, B>(&passes, &plane, &mut blurred, stride, &copy);
            out.par_chunks_mut(stride)
                .zip(blurred.par_chunks_mut(stride))
                .enumerate()
                .for_each(|(y, (out, blurred))| {
                    let (blurred, _) = blurred.as_chunks_mut::<C>();
                    for (b, o) in blurred.iter_mut().zip(plane.row(y)) {
                        for c in 0..C {
                            b[c] = o[c] + amount * (o[c] - b[c]);
                        }
                    }
                    codec.store_row(blurred, out);
                });
        }
    }
    ImageBuffer::from_raw(width as u32, height as u32, out).expect("sized like the input")
}
