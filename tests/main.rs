//! The project's own integration tests: one binary, one module per area. Nothing here reads
//! ../shared (those checks are the `shared_corpus` target).

mod bench_trace;
mod compare;
mod convolve;
mod dither;
mod gallery;
mod io;
mod pattern;
mod project;
mod resize;
mod rotate;
mod tile;
mod trace;
mod trace_limits;
mod tradeoff;
mod util;
mod yuv;

/// The committed samples and the `toolkit` arguments that make each (output path appended).
const SAMPLES: &[(&str, &[&str])] = &[
    (
        "zoneplate.png",
        &["pattern", "zoneplate", "--size", "256x256"],
    ),
    (
        "checkerboard.png",
        &[
            "pattern",
            "checkerboard",
            "--size",
            "256x256",
            "--cell",
            "16",
        ],
    ),
    ("ramp.png", &["pattern", "ramp", "--size", "256x128"]),
    ("wheel.png", &["pattern", "wheel", "--size", "256x256"]),
];
