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
use image::DynamicImage;
use toolkit::color::invert::{ClampMode, InvertOptions, Quantize, invert_image};
use toolkit::pattern::photo_like;

/// Side of the square input for the fast paths (the size the peers were measured at).
const FULL: u32 = 4096;
/// Side for the slow reference paths (`--truncate`, `--clamp preserve-hue`), so a run stays short.
const SMALL: u32 = 1024;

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
