//! `resize`: two separable passes with precomputed weight tables, in linear light by default,
//! with premultiplied alpha, for 8-bit, 16-bit and float images of 1 to 4 channels.
//!
//! The data path: stored samples → working f32 (sRGB-decoded unless `Colorspace::Srgb`, colour
//! multiplied by alpha) → first pass → f32 intermediate → second pass → un-premultiplied,
//! encoded and rounded exactly ([`super::transfer`]). Decoding is fused into whichever pass
//! reads the image first when that is the horizontal one, and encoding into the last pass, so
//! the image is never held in f32 except the one intermediate.
//!
//! An axis whose size and window do not change is not filtered at all: resizing to the same
//! width copies each row (as Pillow and fast_image_resize do), so scale 1 is the identity for
//! every filter, including the blurring ones (a blur is `convolve`'s job).
//!
//! **Pass order.** Both orders cost the same multiply-adds for uniform scaling, but not when the
//! axes scale differently (100x4000 → 400x1000 is four times cheaper vertical-first), and the
//! horizontal pass costs more per tap than the vertical one (it transposes its bands). The plan
//! estimates both from the weight tables' tap counts and takes the cheaper ([`cost`]).
//!
//! **Alpha.** Colour is premultiplied before filtering and divided by the filtered alpha after,
//! so transparent pixels contribute nothing, whatever colour they store; a pixel whose alpha
//! rounds to 0 is stored as all zeros. [`Edge::Transparent`] on an image without alpha adds an
//! alpha channel first, so the output always has one.

use image::{DynamicImage, ImageBuffer, Pixel};

use super::edge::Edge;
use super::filter::Filter;
use super::pass::{Plane, Rows, horizontal, vertical};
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
        "source region {region:?} is not inside the {width}x{height} image: expected a \
         non-empty rectangle within it"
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
    let img = match img {
        DynamicImage::ImageLuma8(_) if opts.edge.is_transparent() => img.to_luma_alpha8().into(),
        DynamicImage::ImageRgb8(_) if opts.edge.is_transparent() => img.to_rgba8().into(),
        DynamicImage::ImageLuma16(_) if opts.edge.is_transparent() => img.to_luma_alpha16().into(),
        DynamicImage::ImageRgb16(_) if opts.edge.is_transparent() => img.to_rgba16().into(),
        DynamicImage::ImageRgb32F(_) if opts.edge.is_transparent() => img.to_rgba32f().into(),
        _ => img.clone(),
    };
    let passes = match (x, y) {
        (Some(x), Some(y)) => Passes::Both(x, y),
        (Some(x), None) => Passes::Horizontal(x),
        (None, Some(y)) => Passes::Vertical(y),
        (None, None) => return Ok(img),
    };
    let plan = Plan {
        passes,
        width: opts.width,
        height: opts.height,
    };
    // Each depth's tables are built on first use only (16-bit ones take a few milliseconds).
    let c8 = || IntCodec::<u8>::new(opts.colorspace);
    let c16 = || IntCodec::<u16>::new(opts.colorspace);
    let cf = FloatCodec {
        colorspace: opts.colorspace,
    };
    Ok(match &img {
        DynamicImage::ImageLuma8(b) => run::<_, _, _, 1, 32>(b, &c8(), &plan).into(),
        DynamicImage::ImageLumaA8(b) => run::<_, _, _, 2, 16>(b, &c8(), &plan).into(),
        DynamicImage::ImageRgb8(b) => run::<_, _, _, 3, 8>(b, &c8(), &plan).into(),
        DynamicImage::ImageRgba8(b) => run::<_, _, _, 4, 8>(b, &c8(), &plan).into(),
        DynamicImage::ImageLuma16(b) => run::<_, _, _, 1, 32>(b, &c16(), &plan).into(),
        DynamicImage::ImageLumaA16(b) => run::<_, _, _, 2, 16>(b, &c16(), &plan).into(),
        DynamicImage::ImageRgb16(b) => run::<_, _, _, 3, 8>(b, &c16(), &plan).into(),
        DynamicImage::ImageRgba16(b) => run::<_, _, _, 4, 8>(b, &c16(), &plan).into(),
        DynamicImage::ImageRgb32F(b) => run::<_, _, _, 3, 8>(b, &cf, &plan).into(),
        DynamicImage::ImageRgba32F(b) => run::<_, _, _, 4, 8>(b, &cf, &plan).into(),
        // A layout added to `image` later: resize it as float RGBA.
        other => run::<_, _, _, 4, 8>(&other.to_rgba32f(), &cf, &plan).into(),
    })
}

/// The passes to run, with the weight tables of the axes that change.
#[derive(Debug)]
enum Passes {
    Horizontal(AxisWeights),
    Vertical(AxisWeights),
    Both(AxisWeights, AxisWeights),
}

/// The passes and the output size.
#[derive(Debug)]
struct Plan {
    passes: Passes,
    width: u32,
    height: u32,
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
    fn width(&self) -> usize {
        self.width
    }

    #[inline]
    fn load(&self, y: usize, out: &mut [[f32; C]], step: usize) {
        let row = &self.samples[y * self.width * C..(y + 1) * self.width * C];
        for (x, px) in row.chunks_exact(C).enumerate() {
            let mut v = [0f32; C];
            if C % 2 == 0 {
                // Grey+alpha and RGBA: premultiply.
                let a = self.codec.load_alpha(px[C - 1]);
                for c in 0..C - 1 {
                    v[c] = self.codec.load(px[c]) * a;
                }
                v[C - 1] = a;
            } else {
                for c in 0..C {
                    v[c] = self.codec.load(px[c]);
                }
            }
            out[x * step] = v;
        }
    }
}

/// Un-premultiplies and encodes one row of working values into stored samples.
#[inline]
fn encode_row<S: Sample, K: Codec<S>, const C: usize>(codec: &K, row: &[[f32; C]], out: &mut [S]) {
    for (px, o) in row.iter().zip(out.chunks_exact_mut(C)) {
        if C % 2 == 0 {
            let a = px[C - 1];
            let alpha = codec.store_alpha(a);
            if alpha == S::default() || a <= 0.0 {
                o.fill(S::default());
            } else {
                let inv = 1.0 / a;
                for c in 0..C - 1 {
                    o[c] = codec.store(px[c] * inv);
                }
                o[C - 1] = alpha;
            }
        } else {
            for c in 0..C {
                o[c] = codec.store(px[c]);
            }
        }
    }
}

/// The relative cost of one horizontal tap to one vertical tap (the band transposition and the
/// shorter runs), measured with `benches/resize.rs`.
const HORIZONTAL_TAP: f64 = 1.5;
/// The relative cost of decoding one pixel into a separate plane (the vertical-first path cannot
/// fuse it) to one vertical tap.
const DECODE: f64 = 8.0;

/// Estimated cost of each order, `(horizontal first, vertical first)`, in vertical taps.
fn cost(x: &AxisWeights, y: &AxisWeights) -> (f64, f64) {
    let rows = y.used_range().len() as f64;
    let (src_w, dst_w) = (x.src_len() as f64, x.dst_len() as f64);
    let dst_h = y.dst_len() as f64;
    let (hx, vy) = (x.tap_count() as f64 * HORIZONTAL_TAP, y.tap_count() as f64);
    (
        rows * hx + vy * dst_w,
        DECODE * rows * src_w + vy * src_w + dst_h * hx,
    )
}

/// Runs the plan over the samples of a `C`-channel image, horizontal bands of `B` rows.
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
    let (src_w, dst_w, dst_h) = (
        img.width() as usize,
        plan.width as usize,
        plan.height as usize,
    );
    let mut out = vec![S::default(); dst_w * dst_h * C];
    let encode = |row: &[[f32; C]], out: &mut [S]| encode_row(codec, row, out);
    let copy = |row: &[[f32; C]], out: &mut [[f32; C]]| out.copy_from_slice(row);
    match &plan.passes {
        Passes::Horizontal(x) => {
            horizontal::<C, B, _>(x, &source, 0, &mut out, dst_w * C, &encode);
        }
        Passes::Vertical(y) => {
            let plane = Plane::load(&source, y.used_range());
            vertical(y, &plane, &mut out, dst_w * C, &encode);
        }
        Passes::Both(x, y) => {
            let (h_first, v_first) = cost(x, y);
            let rows = y.used_range();
            if h_first <= v_first {
                let mut mid = Plane::zeroed(dst_w, rows.start, rows.len());
                horizontal::<C, B, _>(x, &source, rows.start, &mut mid.data, dst_w, &copy);
                vertical(y, &mid, &mut out, dst_w * C, &encode);
            } else {
                let plane = Plane::load(&source, rows);
                let mut mid = Plane::zeroed(src_w, 0, dst_h);
                vertical(y, &plane, &mut mid.data, src_w, &copy);
                horizontal::<C, B, _>(x, &mid, 0, &mut out, dst_w * C, &encode);
            }
        }
    }
    ImageBuffer::from_raw(plan.width, plan.height, out).expect("sized by the plan")
}
