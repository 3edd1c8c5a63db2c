//! Throughput of the `yuv-invert` kernel, in memory (no decoding, no encoding), in pixels per
//! second: criterion prints `Melem/s`, one element being one pixel.
//!
//! ```text
//! CARGO_TARGET_DIR=/work/target-bench cargo bench --bench yuv
//! CARGO_TARGET_DIR=/work/target-bench cargo bench --bench yuv -- rgb8/default   # one case
//! RAYON_NUM_THREADS=1 CARGO_TARGET_DIR=/work/target-bench cargo bench --bench yuv
//! ```
//!
//! The input is a built-in photo-like image (smooth colour fields plus seeded grain, so the clamp
//! paths see a realistic mix) unless `TOOLKIT_BENCH_IMAGE` names an image file, such as the
//! shared 4096x4096 photo (`PEERS=~/peers ~/peers/venv/bin/python
//! ../shared/tools/make_bench_images.py` writes `~/peers/data/photo4k.ppm`).
//!
//! Each iteration inverts a fresh copy of the input: the copy is made outside the timed region
//! (`iter_batched_ref`), so only the kernel is measured. Side-by-side comparisons with OpenCV are
//! made by `toolkit bench yuv-invert` and `benches/peers/yuv_invert.py` (see BENCHMARKS.md): a
//! criterion run cannot be interleaved with another program's timings.

use std::hint::black_box;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use image::{DynamicImage, RgbImage};
use toolkit::color::invert::{ClampMode, InvertOptions, Quantize, invert_image};

/// Side of the square input for the fast paths (the size the peers were measured at).
const FULL: u32 = 4096;
/// Side for the slow reference paths (`--truncate`, `--clamp preserve-hue`), so a run stays short.
const SMALL: u32 = 1024;

/// A photo-like RGB8 image: three smooth, differently oriented colour waves plus seeded grain.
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

fn input(side: u32) -> DynamicImage {
    match std::env::var_os("TOOLKIT_BENCH_IMAGE") {
        Some(path) => {
            let img = image::open(&path)
                .unwrap_or_else(|e| panic!("TOOLKIT_BENCH_IMAGE={path:?}: {e}"))
                .to_rgb8();
            let side = side.min(img.width()).min(img.height());
            DynamicImage::ImageRgb8(image::imageops::crop_imm(&img, 0, 0, side, side).to_image())
        }
        None => DynamicImage::ImageRgb8(photo_like(side)),
    }
}

fn bench_case(c: &mut Criterion, name: &str, img: &DynamicImage, options: InvertOptions) {
    let mut group = c.benchmark_group("yuv_invert");
    group.throughput(Throughput::Elements(
        u64::from(img.width()) * u64::from(img.height()),
    ));
    group.sample_size(20);
    group.bench_function(name, |b| {
        b.iter_batched_ref(
            || img.clone(),
            |work| black_box(invert_image(work, &options).expect("valid options")),
            BatchSize::LargeInput,
        )
    });
    group.finish();
}

fn kernels(c: &mut Criterion) {
    let full = input(FULL);
    let small = input(SMALL);
    let default = InvertOptions::default();
    let truncate = InvertOptions {
        quantize: Quantize::Truncate,
        ..default
    };
    let preserve_hue = InvertOptions {
        clamp: ClampMode::PreserveHue,
        ..default
    };
    bench_case(c, "rgb8/default/4096", &full, default);
    bench_case(
        c,
        "rgba8/default/4096",
        &DynamicImage::ImageRgba8(full.to_rgba8()),
        default,
    );
    bench_case(
        c,
        "rgb16/default/1024",
        &DynamicImage::ImageRgb16(small.to_rgb16()),
        default,
    );
    bench_case(c, "rgb8/truncate/1024", &small, truncate);
    bench_case(c, "rgb8/preserve-hue/1024", &small, preserve_hue);
}

criterion_group!(benches, kernels);
criterion_main!(benches);
