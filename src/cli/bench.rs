//! `toolkit bench JOB`: time a library kernel in memory (no decoding, no encoding) so it can be
//! run side by side with a peer in one script (`benches/peers/`), on the same input and thread
//! count. The criterion benchmarks (`benches/`) measure the same kernels but cannot be
//! interleaved with another program's timings.

use std::process::ExitCode;

use clap::{Subcommand, ValueEnum};
use image::DynamicImage;
use serde::Serialize;
use toolkit::color::invert::{self, ClampMode, ClampStats, InvertOptions, LumaMode, Quantize};
use toolkit::pattern::photo_like;
use toolkit::resample::{Colorspace, Filter, RotateOptions, rotate};

use toolkit::timing::Timing;

use super::common::{InputOptions, print_json};
use super::resize::PrecisionArg;

mod trace;

/// Arguments of `toolkit bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    job: Job,
}

#[derive(Debug, Subcommand)]
enum Job {
    /// Time the `yuv-invert` kernel on an image held in memory; print median ms and Mpixel/s.
    YuvInvert(InvertArgs),
    /// Time `rotate` on an image held in memory; print median ms and output Mpixel/s.
    Rotate(RotateArgs),
    /// Closest-hit rays/s of a scene's primary rays (1920x1080) at 1 and 2 threads, BVH build
    /// time and bytes per triangle; --shade the shaded render's samples/s.
    Trace(trace::TraceArgs),
}

/// Arguments of `toolkit bench rotate`.
#[derive(Debug, clap::Args)]
struct RotateArgs {
    /// Input image (converted to 8-bit RGB).
    image: String,
    /// The angle in degrees.
    #[arg(
        long,
        value_name = "A",
        default_value_t = 30.0,
        allow_negative_numbers = true
    )]
    degrees: f64,
    /// Resampling filter.
    #[arg(long, default_value = "lanczos3", value_parser = super::filters::parse_filter)]
    filter: Filter,
    /// Filter the stored sRGB values instead of linear light.
    #[arg(long)]
    srgb: bool,
    /// Arithmetic of the filtered path.
    #[arg(long, value_enum, default_value_t = PrecisionArg::Fixed)]
    precision: PrecisionArg,
    /// Timed runs (the median is reported).
    #[arg(long, value_name = "N", default_value_t = 9)]
    repeat: usize,
    /// Untimed runs first.
    #[arg(long, value_name = "N", default_value_t = 1)]
    warmup: usize,
    /// Worker threads (default: one per logical CPU).
    #[arg(long, value_name = "T")]
    threads: Option<usize>,
    /// Print the result as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    input: InputOptions,
}

/// A pool of `threads` workers (default: one per logical CPU).
fn pool(threads: Option<usize>) -> anyhow::Result<rayon::ThreadPool> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        anyhow::ensure!(t > 0, "--threads 0: expected at least 1 thread");
        builder = builder.num_threads(t);
    }
    Ok(builder.build()?)
}

/// Arguments of `toolkit bench yuv-invert`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Each repeat inverts a fresh copy of the input (the copy is not timed). With no IMAGE, a \
built-in photo-like image of --size pixels is used (smooth colour waves plus seeded grain)."
)]
struct InvertArgs {
    /// Input image (any format `toolkit yuv-invert` reads); default: the built-in image.
    image: Option<String>,
    /// Side of the built-in square image, in pixels.
    #[arg(long, value_name = "PIXELS", default_value_t = 4096)]
    size: u32,
    /// Pixel layout the input is converted to before timing.
    #[arg(long, value_enum, default_value_t = Layout::Rgb8)]
    layout: Layout,
    /// Timed runs (the median is reported).
    #[arg(long, value_name = "N", default_value_t = 15)]
    repeat: usize,
    /// Untimed runs first (page faults, frequency ramp-up).
    #[arg(long, value_name = "N", default_value_t = 2)]
    warmup: usize,
    /// Worker threads (default: one per logical CPU).
    #[arg(long, value_name = "T")]
    threads: Option<usize>,
    /// Time the lecture's C-compatible truncating path instead of exact rounding.
    #[arg(long)]
    truncate: bool,
    /// Time the hue-preserving clamp instead of the per-channel clip.
    #[arg(long)]
    preserve_hue: bool,
    /// Print the result as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    input: InputOptions,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
enum Layout {
    /// 8-bit RGB.
    Rgb8,
    /// 8-bit RGB with alpha.
    Rgba8,
    /// 16-bit RGB.
    Rgb16,
    /// 16-bit RGB with alpha.
    Rgba16,
}

#[derive(Serialize)]
struct Report<'a> {
    job: &'static str,
    input: &'a str,
    width: u32,
    height: u32,
    layout: Layout,
    threads: usize,
    options: InvertOptions,
    repeat: usize,
    mpixel_per_s: f64,
    #[serde(flatten)]
    timing: Timing,
    stats: ClampStats,
}

/// Run `toolkit bench JOB`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    match args.job {
        Job::YuvInvert(args) => run_invert(args),
        Job::Rotate(args) => run_rotate(args),
        Job::Trace(args) => trace::run(args),
    }
}

fn run_rotate(args: RotateArgs) -> anyhow::Result<ExitCode> {
    let src = DynamicImage::ImageRgb8(args.input.read(&args.image)?.to_rgb8());
    let options = RotateOptions {
        filter: Some(args.filter),
        colorspace: if args.srgb {
            Colorspace::Srgb
        } else {
            Colorspace::Linear
        },
        precision: args.precision.into(),
        ..RotateOptions::new(args.degrees)
    };
    anyhow::ensure!(args.repeat > 0, "--repeat 0: expected at least 1 run");
    let pool = pool(args.threads)?;
    let (timing, out) = Timing::measure(
        args.warmup,
        args.repeat,
        &mut (),
        |_| (),
        |_| Ok::<_, anyhow::Error>(pool.install(|| rotate(&src, &options))?),
    )?;
    let pixels = f64::from(out.width()) * f64::from(out.height());
    let report = serde_json::json!({
        "job": "rotate",
        "input": args.image,
        "width": out.width(),
        "height": out.height(),
        "degrees": args.degrees,
        "filter": args.filter.to_string(),
        "colorspace": if args.srgb { "srgb" } else { "linear" },
        "precision": format!("{:?}", args.precision).to_lowercase(),
        "threads": pool.current_num_threads(),
        "repeat": args.repeat,
        "mpixel_per_s": pixels / timing.median_ms / 1e3,
        "timing": timing,
    });
    if args.json {
        print_json(&report)?;
    } else {
        println!(
            "rotate {} by {}° with {} ({:?}) to {}x{}, threads {}: median {:.2} ms, min {:.2} ms, max {:.2} ms over {} runs",
            args.image,
            args.degrees,
            args.filter,
            args.precision,
            out.width(),
            out.height(),
            pool.current_num_threads(),
            timing.median_ms,
            timing.min_ms,
            timing.max_ms,
            args.repeat
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn run_invert(args: InvertArgs) -> anyhow::Result<ExitCode> {
    anyhow::ensure!(args.size > 0, "--size 0: expected at least 1 pixel");
    let options = InvertOptions {
        luma: LumaMode::Set(0.5),
        clamp: if args.preserve_hue {
            ClampMode::PreserveHue
        } else {
            ClampMode::Clip
        },
        quantize: if args.truncate {
            Quantize::Truncate
        } else {
            Quantize::Round
        },
        ..InvertOptions::default()
    };
    let (name, src) = match &args.image {
        Some(path) => (path.as_str(), args.input.read(path)?),
        None => (
            "<built-in photo-like image>",
            DynamicImage::ImageRgb8(photo_like(args.size)),
        ),
    };
    let src = match args.layout {
        Layout::Rgb8 => DynamicImage::ImageRgb8(src.to_rgb8()),
        Layout::Rgba8 => DynamicImage::ImageRgba8(src.to_rgba8()),
        Layout::Rgb16 => DynamicImage::ImageRgb16(src.to_rgb16()),
        Layout::Rgba16 => DynamicImage::ImageRgba16(src.to_rgba16()),
    };
    anyhow::ensure!(args.repeat > 0, "--repeat 0: expected at least 1 run");
    let pool = pool(args.threads)?;
    // One work buffer, refilled by copying: no allocation or page fault inside the timed region.
    let (timing, stats) = Timing::measure(
        args.warmup,
        args.repeat,
        &mut src.clone(),
        |work| copy_pixels(&src, work),
        |work| Ok::<_, anyhow::Error>(pool.install(|| invert::invert_image(work, &options))?),
    )?;
    let pixels = f64::from(src.width()) * f64::from(src.height());
    let report = Report {
        job: "yuv-invert",
        input: name,
        width: src.width(),
        height: src.height(),
        layout: args.layout,
        threads: pool.current_num_threads(),
        options,
        repeat: args.repeat,
        mpixel_per_s: pixels / timing.median_ms / 1e3,
        timing,
        stats,
    };
    if args.json {
        print_json(&report)?;
    } else {
        println!(
            "yuv-invert {}x{} {:?} threads {}: median {:.2} ms ({:.0} Mpixel/s), min {:.2} ms, max {:.2} ms over {} runs",
            report.width,
            report.height,
            report.layout,
            report.threads,
            report.timing.median_ms,
            report.mpixel_per_s,
            report.timing.min_ms,
            report.timing.max_ms,
            report.repeat
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// Overwrite `dst`'s samples with `src`'s (same layout and size).
fn copy_pixels(src: &DynamicImage, dst: &mut DynamicImage) {
    match (src, dst) {
        (DynamicImage::ImageRgb8(s), DynamicImage::ImageRgb8(d)) => d.copy_from_slice(s),
        (DynamicImage::ImageRgba8(s), DynamicImage::ImageRgba8(d)) => d.copy_from_slice(s),
        (DynamicImage::ImageRgb16(s), DynamicImage::ImageRgb16(d)) => d.copy_from_slice(s),
        (DynamicImage::ImageRgba16(s), DynamicImage::ImageRgba16(d)) => d.copy_from_slice(s),
        (s, d) => *d = s.clone(),
    }
}
