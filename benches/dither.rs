//! Dithering, in memory (no decoding, no encoding).
//!
//! ```text
//! CARGO_TARGET_DIR=/work/target-dither2 cargo bench --bench dither
//! CARGO_TARGET_DIR=/work/target-dither2 cargo bench --bench dither -- nearest   # one group
//! ```
//!
//! * `nearest`: the grid search against the linear scan it replaces, on one million seeded
//!   random working-space colours (the values error diffusion queries), 16 and 256 colours.
//! * `dither_4096`: the issue's case, a 4096x4096 photo-like input (`~/peers/data/photo4k.png`
//!   when present, else the colour-wheel pattern) to 16 colours: Floyd–Steinberg with the palette
//!   generated (histogram, median cut, k-means, included in the time) and given, and bayer8 with
//!   a given palette; and the first on a one-thread pool (error diffusion runs as a wavefront
//!   of rows on `rayon::current_num_threads()` threads).

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::{Rng, SeedableRng, rngs::StdRng};
use toolkit::dither::{
    self, DitherOptions, Method, NearestSearch, Palette, PaletteChoice, Quantizer, Space,
};
use toolkit::pattern::{self, Pattern, PatternOptions};

fn input() -> image::DynamicImage {
    let photo = std::env::var_os("HOME").map(|h| PathBuf::from(h).join("peers/data/photo4k.png"));
    if let Some(img) = photo.and_then(|p| image::open(p).ok()) {
        return img;
    }
    pattern::render(
        Pattern::Wheel,
        PatternOptions {
            width: 4096,
            height: 4096,
            ..Default::default()
        },
    )
    .expect("a valid pattern")
}

fn nearest(c: &mut Criterion) {
    let mut rng = StdRng::seed_from_u64(1);
    let queries: Vec<[f32; 3]> = (0..1_000_000).map(|_| rng.random()).collect();
    let mut group = c.benchmark_group("nearest");
    group.sample_size(10);
    group.throughput(Throughput::Elements(queries.len() as u64));
    for n in [16, 256] {
        let palette = Palette::new("random", (0..n).map(|_| rng.random()).collect()).unwrap();
        let search = NearestSearch::new(&palette, Space::default());
        group.bench_function(format!("grid/{n}"), |b| {
            b.iter(|| {
                queries
                    .iter()
                    .map(|&q| search.nearest(q) as u64)
                    .sum::<u64>()
            })
        });
        group.bench_function(format!("linear_scan/{n}"), |b| {
            b.iter(|| {
                queries
                    .iter()
                    .map(|&q| search.linear_scan(q) as u64)
                    .sum::<u64>()
            })
        });
        group.bench_function(format!("build/{n}"), |b| {
            b.iter(|| NearestSearch::new(black_box(&palette), Space::default()))
        });
    }
    group.finish();
}

fn dither_4096(c: &mut Criterion) {
    let img = input();
    let generate = PaletteChoice::Generate {
        colors: 16,
        quantizer: Quantizer::KMeans,
    };
    let (palette, _) = dither::dither(&img, &generate, &DitherOptions::default()).unwrap();
    let given = PaletteChoice::Given(palette);
    let mut group = c.benchmark_group("dither_4096");
    group.sample_size(10);
    group.throughput(Throughput::Elements(
        img.width() as u64 * img.height() as u64,
    ));
    let fs = DitherOptions::default();
    let bayer8 = DitherOptions {
        method: Method::from_name("bayer8").unwrap(),
        ..DitherOptions::default()
    };
    for (name, choice, opts) in [
        ("floyd-steinberg/generated16", &generate, &fs),
        ("floyd-steinberg/given16", &given, &fs),
        ("bayer8/given16", &given, &bayer8),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| dither::dither(black_box(&img), choice, opts).unwrap())
        });
    }
    // The wavefront's gain: the same call with every stage on one thread.
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    group.bench_function("floyd-steinberg/generated16/1-thread", |b| {
        b.iter(|| one.install(|| dither::dither(black_box(&img), &generate, &fs).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, nearest, dither_4096);
criterion_main!(benches);
