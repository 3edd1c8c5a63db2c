//! `toolkit bench yuv-invert`: time the library's inversion kernel in memory (no decoding, no
//! encoding) so it can be run side by side with a peer in one script (`benches/peers/`), on the
//! same input and thread count. The criterion benchmark (`benches/yuv.rs`) measures the same
//! kernel but cannot be interleaved with another program's timings.

use std::process::ExitCode;
use std::time::Instant;

use clap::{Subcommand, ValueEnum};
use image::{DynamicImage, RgbImage};
use serde::Serialize;
use toolkit::color::invert::{self, ClampMode, ClampStats, InvertOptions, LumaMode, Quantize};

use super::common::{InputOptions, print_json};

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
    median_ms: f64,
    min_ms: f64,
    max_ms: f64,
    mpixel_per_s: f64,
    samples_ms: Vec<f64>,
    stats: ClampStats,
}

/// Run `toolkit bench JOB`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    match args.job {
        Job::YuvInvert(args) => run_invert(args),
    }
}

fn run_invert(args: InvertArgs) -> anyhow::Result<ExitCode> {
    anyhow::ensure!(args.repeat > 0, "--repeat 0: expected at least 1 run");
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
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(t) = args.threads {
        anyhow::ensure!(t > 0, "--threads 0: expected at least 1 thread");
        builder = builder.num_threads(t);
    }
    let pool = builder.build()?;
    let mut samples_ms = Vec::with_capacity(args.repeat);
    let mut stats = ClampStats::default();
    // One work buffer, refilled by copying: no allocation or page fault inside the timed region.
    let mut work = src.clone();
    for run in 0..args.warmup + args.repeat {
        copy_pixels(&src, &mut work);
        let start = Instant::now();
        stats = pool.install(|| invert::invert_image(&mut work, &options))?;
        let ms = start.elapsed().as_secs_f64() * 1e3;
        if run >= args.warmup {
            samples_ms.push(ms);
        }
    }
    let mut sorted = samples_ms.clone();
    sorted.sort_by(f64::total_cmp);
    let median_ms = median(&sorted);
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
        median_ms,
        min_ms: sorted[0],
        max_ms: sorted[sorted.len() - 1],
        mpixel_per_s: pixels / median_ms / 1e3,
        samples_ms,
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
            report.median_ms,
            report.mpixel_per_s,
            report.min_ms,
            report.max_ms,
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

fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0
    }
}

/// A photo-like RGB8 image: three smooth, differently oriented colour waves plus seeded grain
/// (the same generator as `benches/yuv.rs`).
fn photo_like(side: u32) -> RgbImage {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut grain = move || {
        // xorshift64*: deterministic, dependency-free grain in [-8, 8).
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        ((state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 60) as f32) - 8.0
    };
    let s = side as f32;
    RgbImage::from_fn(side, side, |x, y| {
        let (u, v) = (x as f32 / s, y as f32 / s);
        let r = 128.0 + 110.0 * (6.0 * u + 2.0 * v).sin();
        let g = 128.0 + 100.0 * (5.0 * v - 3.0 * u).cos();
        let b = 128.0 + 120.0 * (4.0 * (u + v)).sin();
        image::Rgb([r, g, b].map(|c| (c + grain()).clamp(0.0, 255.0) as u8))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(&[1.0, 2.0, 9.0]), 2.0);
        assert_eq!(median(&[1.0, 2.0, 4.0, 9.0]), 3.0);
    }
}
