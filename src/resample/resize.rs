//! `resize`: two separable passes with precomputed weight tables, in linear light by default,
//! with premultiplied alpha, for 8-bit, 16-bit and float images of 1 to 4 channels.
//!
//! The data path: stored samples → working f32 (sRGB-decoded unless `Colorspace::Srgb`, colour
//! multiplied by alpha) → first pass → second pass → un-premultiplied, encoded and rounded
//! exactly ([`super::transfer`]). Decoding happens as the first pass reads a row and encoding as
//! the last pass writes one; between the passes rows stream through a small ring buffer
//! (`pipeline.rs`, `ring.rs`), so the image is never held in f32.
//!
//! An axis whose size and window do not change is not filtered at all: resizing to the same
//! width copies each row (as Pillow and fast_image_resize do), so scale 1 is the identity for
//! every filter, including the blurring ones (a blur is `convolve`'s job).
//!
//! **Alpha.** Colour is premultiplied before filtering and divided by the filtered alpha after,
//! so transparent pixels contribute nothing, whatever colour they store; a pixel whose alpha
//! rounds to 0 is stored as all zeros. [`Edge::Transparent`] on an image without alpha adds an
//! alpha channel first, so the output always has one.

use std::borrow::Cow;

use image::{DynamicImage, ImageBuffer, Pixel};

use super::edge::Edge;
use super::filter::Filter;
use super::fixed;
use super::pass::Rows;
use super::pipeline::{self, Order, Passes};
use super::size::Region;
use super::transfer::{Codec, Colorspace, FloatCodec, IntCodec};
use super::weights::AxisWeights;

/// What to resize to and how.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResizeOptions {
    /// Output width in pixels (at least 1).
    pub width: u32,
    /// Output height in pixels (at least 1).
    pub height: u32,
    /// The source region shown (a `--fit cover` crop); `None` for the whole image.
    pub source: Option<Region>,
    /// The filter for both axes; `None` picks per axis ([`Filter::default_for`]).
    pub filter: Option<Filter>,
    /// What taps beyond the image read.
    pub edge: Edge,
    /// Filter linear light (default) or the stored sRGB values.
    pub colorspace: Colorspace,
    /// The arithmetic of 8-bit grey and RGB images (others are always filtered in f32).
    pub precision: Precision,
}

/// The arithmetic `resize` filters 8-bit grey and RGB images in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Precision {
    /// 14-bit fixed point (`i16` samples and weights, `i32` sums): several times faster, within
    /// one level of [`Precision::Float`] (the default). Shrinking only: enlargements, images
    /// with alpha or more than 8 bits, and kernels wider than 64 taps (shrinking more than
    /// about 10x) use f32 whatever this says.
    #[default]
    Fixed,
    /// f32 samples and weights with exact rounding, as for every other layout.
    Float,
}

impl ResizeOptions {
    /// Resize the whole image to `width`×`height` with the defaults: per-axis filter, clamped
    /// edges, linear light.
    pub fn new(width: u32, height: u32) -> ResizeOptions {
        ResizeOptions {
            width,
            height,
            source: None,
            filter: None,
            edge: Edge::Clamp,
            colorspace: Colorspace::Linear,
            precision: Precision::Fixed,
        }
    }
}

/// Why an image cannot be resized as asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ResizeError {
    /// An output dimension of 0.
    #[error("output size {width}x{height}: expected at least 1x1 pixels")]
    ZeroSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// A source region that is empty or reaches outside the image.
    #[error(
        "source region {}x{} at ({}, {}) is not inside the {width}x{height} image: expected a \
         non-empty rectangle within it",
        region.width,
        region.height,
        region.x,
        region.y
    )]
    Region {
        /// The region asked for.
        region: Region,
        /// Source width.
        width: u32,
        /// Source height.
        height: u32,
    },
}

/// Resize `img` as `opts` says. The output has the input's layout and depth (plus alpha for
/// [`Edge::Transparent`]).
pub fn resize(img: &DynamicImage, opts: &ResizeOptions) -> Result<DynamicImage, ResizeError> {
    let (img, plan) = prepare(img, opts)?;
    Ok(match plan {
        Some(plan) => execute(&img, &plan),
        None => img.into_owned(),
    })
}

/// The image to filter (borrowed, or with alpha added for a transparent edge) and the plan, or
/// no plan when nothing changes.
fn prepare<'a>(
    img: &'a DynamicImage,
    opts: &ResizeOptions,
) -> Result<(Cow<'a, DynamicImage>, Option<Plan>), ResizeError> {
    let (w, h) = (img.width(), img.height());
    if opts.width == 0 || opts.height == 0 {
        return Err(ResizeError::ZeroSize {
            width: opts.width,
            height: opts.height,
        });
    }
    let region = opts.source.unwrap_or(Region {
        x: 0.0,
        y: 0.0,
        width: f64::from(w),
        height: f64::from(h),
    });
    let inside = |start: f64, extent: f64, len: u32| {
        start >= 0.0 && extent > 0.0 && start + extent <= f64::from(len)
    };
    if !(inside(region.x, region.width, w) && inside(region.y, region.height, h)) {
        return Err(ResizeError::Region {
            region,
            width: w,
            height: h,
        });
    }
    let axis = |src: u32, dst: u32, start: f64, extent: f64| {
        let (src, dst) = (src as usize, dst as usize);
        let filter = opts.filter.unwrap_or(Filter::default_for(src, dst));
        (src != dst || start != 0.0 || extent != src as f64)
            .then(|| AxisWeights::for_window(filter, opts.edge, src, (start, extent), dst))
    };
    let x = axis(w, opts.width, region.x, region.width);
    let y = axis(h, opts.height, region.y, region.height);
    let transparent = opts.edge.is_transparent();
    let img: Cow<'a, DynamicImage> = match img {
        DynamicImage::ImageLuma8(_) if transparent => Cow::Owned(img.to_luma_alpha8().into()),
        DynamicImage::ImageRgb8(_) if transparent => Cow::Owned(img.to_rgba8().into()),
        DynamicImage::ImageLuma16(_) if transparent => Cow::Owned(img.to_luma_alpha16().into()),
        DynamicImage::ImageRgb16(_) if transparent => Cow::Owned(img.to_rgba16().into()),
        DynamicImage::ImageRgb32F(_) if transparent => Cow::Owned(img.to_rgba32f().into()),
        _ => Cow::Borrowed(img),
    };
    let passes = match (x, y) {
        (Some(x), Some(y)) => {
            let order = Order::cheaper(&x, &y);
            Passes::Both(x, y, order)
        }
        (Some(x), None) => Passes::Horizontal(x),
        (None, Some(y)) => Passes::Vertical(y),
        (None, None) => return Ok((img, None)),
    };
    let plan = Plan {
        passes,
        width: opts.width,
        height: opts.height,
        colorspace: opts.colorspace,
        precision: opts.precision,
    };
    Ok((img, Some(plan)))
}

/// What to run and the output size.
#[derive(Debug)]
struct Plan {
    passes: Passes,
    width: u32,
    height: u32,
    colorspace: Colorspace,
    precision: Precision,
}

/// Runs `plan` over `img` in the layout's own depth and channel count.
fn execute(img: &DynamicImage, plan: &Plan) -> DynamicImage {
    // Each depth's tables are built on first use only (16-bit ones take a few milliseconds).
    let c8 = || IntCodec::<u8>::new(plan.colorspace);
    let c16 = || IntCodec::<u16>::new(plan.colorspace);
    let cf = FloatCodec {
        colorspace: plan.colorspace,
    };
    let fixed = plan.precision == Precision::Fixed && fixed::suits(&plan.passes);
    match img {
        DynamicImage::ImageLuma8(b) if fixed => run_fixed::<_, 1>(b, plan).into(),
        DynamicImage::ImageRgb8(b) if fixed => run_fixed::<_, 3>(b, plan).into(),
        DynamicImage::ImageLuma8(b) => run::<_, _, _, 1, 32>(b, &c8(), plan).into(),
        DynamicImage::ImageLumaA8(b) => run::<_, _, _, 2, 16>(b, &c8(), plan).into(),
        DynamicImage::ImageRgb8(b) => run::<_, _, _, 3, 8>(b, &c8(), plan).into(),
        DynamicImage::ImageRgba8(b) => run::<_, _, _, 4, 8>(b, &c8(), plan).into(),
        DynamicImage::ImageLuma16(b) => run::<_, _, _, 1, 32>(b, &c16(), plan).into(),
        DynamicImage::ImageLumaA16(b) => run::<_, _, _, 2, 16>(b, &c16(), plan).into(),
        DynamicImage::ImageRgb16(b) => run::<_, _, _, 3, 8>(b, &c16(), plan).into(),
        DynamicImage::ImageRgba16(b) => run::<_, _, _, 4, 8>(b, &c16(), plan).into(),
        DynamicImage::ImageRgb32F(b) => run::<_, _, _, 3, 8>(b, &cf, plan).into(),
        DynamicImage::ImageRgba32F(b) => run::<_, _, _, 4, 8>(b, &cf, plan).into(),
        // A layout added to `image` later: resize it as float RGBA.
        other => run::<_, _, _, 4, 8>(&other.to_rgba32f(), &cf, plan).into(),
    }
}

/// Sample types the passes read and write.
trait Sample: Copy + Default + PartialEq + Send + Sync {}
impl Sample for u8 {}
impl Sample for u16 {}
impl Sample for f32 {}

/// The rows of a stored image as premultiplied working values.
struct ImageRows<'a, S, K> {
    samples: &'a [S],
    width: usize,
    codec: &'a K,
}

impl<S: Sample, K: Codec<S>, const C: usize> Rows<C> for ImageRows<'_, S, K> {
    fn load(&self, y: usize, xs: std::ops::Range<usize>, out: &mut [[f32; C]]) {
        let row = y * self.width * C;
        let span = &self.samples[row + xs.start * C..row + xs.end * C];
        self.codec.load_row(span, out);
    }
}

/// Runs the plan over a `C`-channel image, horizontal bands of `B` rows.
fn run<P, S, K, const C: usize, const B: usize>(
    img: &ImageBuffer<P, Vec<S>>,
    codec: &K,
    plan: &Plan,
) -> ImageBuffer<P, Vec<S>>
where
    P: Pixel<Subpixel = S>,
    S: Sample,
    K: Codec<S>,
{
    let source = ImageRows {
        samples: img.as_raw(),
        width: img.width() as usize,
        codec,
    };
    let stride = plan.width as usize * C;
    let mut out = vec![S::default(); stride * plan.height as usize];
    let store = |row: &[[f32; C]], out: &mut [S]| codec.store_row(row, out);
    pipeline::run::<S, C, B>(&plan.passes, &source, &mut out, stride, &store);
    ImageBuffer::from_raw(plan.width, plan.height, out).expect("sized by the plan")
}

/// Runs the plan over an 8-bit `C`-channel image in fixed point ([`super::fixed`]).
fn run_fixed<P, const C: usize>(
    img: &ImageBuffer<P, Vec<u8>>,
    plan: &Plan,
) -> ImageBuffer<P, Vec<u8>>
where
    P: Pixel<Subpixel = u8>,
{
    let stride = plan.width as usize * C;
    let mut out = vec![0; stride * plan.height as usize];
    fixed::run::<C>(
        &plan.passes,
        plan.colorspace,
        img.as_raw(),
        img.width() as usize,
        &mut out,
    );
    ImageBuffer::from_raw(plan.width, plan.height, out).expect("sized by the plan")
}

#[cfg(test)]
#[path = "resize_tests.rs"]
mod tests;
