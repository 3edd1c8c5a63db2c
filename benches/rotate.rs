//! Throughput of `rotate`'s kernel, in memory (no decoding, no encoding), in output pixels per
//! second: criterion prints `Melem/s`, one element being one output pixel.
//!
//! ```text
//! CARGO_TARGET_DIR=/work/target-rotate cargo bench --bench rotate
//! CARGO_TARGET_DIR=/work/target-rotate cargo bench --bench rotate -- crop/catmull-rom   # one case
//! ```
//!
//! The case is the issue's: 30° on a 4096x4096 RGB8 image, in linear light. `crop` keeps the
//! 4096x4096 frame, as OpenCV's `warpAffine` (174 ms bicubic on this machine) does; `expand`
//! writes the 5596x5596 bounding box, 46 % of it background. The default filter (Catmull–Rom,
//! 4×4 taps) and Lanczos 3 (6×6). The input is the zone plate, whose rings reach Nyquist at the
//! edges, so no footprint sees a flat region.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use toolkit::pattern::{self, Pattern, PatternOptions};
use toolkit::resample::{
    Canvas, DEFAULT_ROTATE_FILTER, Filter, RotateOptions, rotate, rotated_size,
};

fn bench(c: &mut Criterion) {
    let img = pattern::render(
        Pattern::ZonePlate,
        PatternOptions {
            width: 4096,
            height: 4096,
            ..Default::default()
        },
    )
    .expect("a valid pattern");
    let mut group = c.benchmark_group("rotate_rgb8_30deg");
    group.sample_size(10);
    for (name, canvas) in [("crop", Canvas::Crop), ("expand", Canvas::Expand)] {
        let (w, h) = rotated_size((4096, 4096), 30.0, canvas).expect("a finite angle");
        group.throughput(Throughput::Elements(w * h));
        for filter in [DEFAULT_ROTATE_FILTER, Filter::Lanczos3] {
            let opts = RotateOptions {
                canvas,
                filter: Some(filter),
                ..RotateOptions::new(30.0)
            };
            group.bench_function(format!("{name}/{filter}"), |b| {
                b.iter(|| rotate(black_box(&img), black_box(&opts)).expect("rotates"))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
