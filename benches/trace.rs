//! Rays per second of `toolkit trace` on the course mesh scenes, whole render (plan, BVH build,
//! every ray, film; no parsing or writing), at each scene's own resolution, on all cores.
//! Criterion's `elem/s` is rays per second: one element is one ray of any kind (the count is
//! taken from a first render of the scene, so it is exact).
//!
//! ```text
//! CARGO_TARGET_DIR=/work/target-trace cargo bench --bench trace
//! CARGO_TARGET_DIR=/work/target-trace cargo bench --bench trace -- dragon   # one scene
//! ```
//!
//! The scenes come from the course corpus (`../shared/scenes/guy2017`); without it the bench
//! says so and measures nothing.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use toolkit::trace::parse::{Options, read_scene};
use toolkit::trace::render::{RenderOptions, render};

const SCENES: &[&str] = &[
    "dragon.scn",
    "arm-reach.txt",
    "arm-top.txt",
    "gear.txt",
    "plant-h.txt",
];

fn bench(c: &mut Criterion) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/scenes/guy2017");
    if !dir.is_dir() {
        eprintln!("{} not found: no trace benchmark", dir.display());
        return;
    }
    let mut group = c.benchmark_group("trace");
    group.sample_size(10);
    for name in SCENES {
        let scene = read_scene(dir.join(name), Options::default())
            .expect("official scene")
            .scene;
        let rays = render(&scene, &RenderOptions::default())
            .expect("renders")
            .counts
            .total();
        group.throughput(Throughput::Elements(rays));
        group.bench_function(name.split('.').next().unwrap(), |b| {
            b.iter(|| render(black_box(&scene), &RenderOptions::default()).expect("renders"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
