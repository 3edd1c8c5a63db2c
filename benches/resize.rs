//! Throughput of `resize`'s kernel, in memory (no decoding, no encoding), in output pixels per
//! second: criterion prints `Melem/s`, one element being one output pixel.
//!
//! ```text
//! CARGO_TARGET_DIR=/work/target-bench cargo bench --bench resize
//! CARGO_TARGET_DIR=/work/target-bench cargo bench --bench resize -- down/linear   # one case
//! RAYON_NUM_THREADS=1 CARGO_TARGET_DIR=/work/target-bench cargo bench --bench resize
//! ```
//!
//! The cases are the peers' (../shared/docs/peers.md): 4096x4096 RGB8 → 1024x1024 and
//! 1024x1024 → 4096x4096, Lanczos 3, in linear light (the default) and on the stored sRGB
//! values (`--colorspace srgb`, what fast_image_resize's 27 ms and libvips' 32 ms measure).
//! The input is the zone plate supersampled 2x2 (rings up to Nyquist: every tap matters, nothing
//! is flat) with seeded grain so neighbouring rows differ.
//!
//! `fir/...` runs the peer, the `fast_image_resize` crate (Lanczos 3 convolution, its AVX2 path,
//! its rayon feature, so it uses the same pool and thread count), in the same run on the same
//! input: `fir/*/srgb` on the stored values; `fir/*/linear` through its sRGB mapper (to 16-bit
//! linear, resize, back), its way of resizing in linear light.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use fast_image_resize as fir;
use image::{DynamicImage, RgbImage};
use toolkit::pattern::{self, Pattern, PatternOptions};
use toolkit::resample::{Colorspace, Filter, ResizeOptions, resize};

/// A zone plate of `side`² pixels with ±4 levels of seeded grain.
fn input(side: u32) -> DynamicImage {
    let plate = pattern::render(
        Pattern::ZonePlate,
        PatternOptions {
            width: side,
            height: side,
            supersample: 2,
            ..Default::default()
        },
    )
    .expect("a valid pattern")
    .to_rgb8();
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut grain = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % 9) as i16 - 4
    };
    let grainy = RgbImage::from_fn(side, side, |x, y| {
        let p = plate.get_pixel(x, y).0;
        image::Rgb(p.map(|v| (i16::from(v) + grain()).clamp(0, 255) as u8))
    });
    DynamicImage::ImageRgb8(grainy)
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("resize_rgb8_lanczos3");
    group.sample_size(20);
    for (name, from, to) in [("down", 4096, 1024), ("up", 1024, 4096)] {
        let img = input(from);
        group.throughput(Throughput::Elements(u64::from(to) * u64::from(to)));
        for colorspace in [Colorspace::Linear, Colorspace::Srgb] {
            let opts = ResizeOptions {
                filter: Some(Filter::Lanczos3),
                colorspace,
                ..ResizeOptions::new(to, to)
            };
            let space = match colorspace {
                Colorspace::Linear => "linear",
                Colorspace::Srgb => "srgb",
            };
            group.bench_function(format!("{name}/{space}"), |b| {
                b.iter(|| resize(black_box(&img), &opts).expect("a valid resize"))
            });
        }
        let src = fir::images::Image::from_vec_u8(
            from,
            from,
            img.to_rgb8().into_raw(),
            fir::PixelType::U8x3,
        )
        .expect("a valid buffer");
        let lanczos3 = fir::ResizeOptions::new()
            .resize_alg(fir::ResizeAlg::Convolution(fir::FilterType::Lanczos3));
        let mut resizer = fir::Resizer::new();
        group.bench_function(format!("fir/{name}/srgb"), |b| {
            b.iter(|| {
                let mut dst = fir::images::Image::new(to, to, fir::PixelType::U8x3);
                resizer
                    .resize(black_box(&src), &mut dst, &lanczos3)
                    .expect("a valid resize");
                dst
            })
        });
        let mapper = fir::create_srgb_mapper();
        group.bench_function(format!("fir/{name}/linear"), |b| {
            b.iter(|| {
                let mut linear = fir::images::Image::new(from, from, fir::PixelType::U16x3);
                mapper
                    .forward_map(black_box(&src), &mut linear)
                    .expect("maps");
                let mut small = fir::images::Image::new(to, to, fir::PixelType::U16x3);
                resizer
                    .resize(&linear, &mut small, &lanczos3)
                    .expect("a valid resize");
                let mut dst = fir::images::Image::new(to, to, fir::PixelType::U8x3);
                mapper.backward_map(&small, &mut dst).expect("maps");
                dst
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
