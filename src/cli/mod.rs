//! The command-line layer: one file per subcommand, each `run(args) -> anyhow::Result<ExitCode>`.
//! No image maths here: arguments become library options, results become output.

mod bench;
mod common;
mod compare;
mod convolve;
mod dither;
mod filters;
mod fov;
mod gallery;
mod merge;
mod palettes;
mod pattern;
mod project;
mod resize;
mod rotate;
mod trace;
mod tradeoff;
mod yuv;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Sampling and perspective, for real: colour inversion, image comparison, test patterns.
#[derive(Debug, Parser)]
#[command(name = "toolkit", version, about, max_term_width = 100)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Invert colours the lecture's way: to Y'UV, set Y, negate U and V, back, clamp.
    YuvInvert(yuv::InvertArgs),
    /// Print the Y'UV matrix pairs and their measured RGB→YUV→RGB round-trip error.
    YuvMatrices(yuv::MatricesArgs),
    /// Measure how different two images are: RMSE, PSNR, max difference, SSIM, blurred Oklab.
    Compare(compare::Args),
    /// Render an analytic test image: zone plate, checkerboard, ramp, colour wheel.
    Pattern(pattern::Args),
    /// Time a library kernel in memory (no I/O), for side-by-side runs with peers.
    Bench(bench::Args),
    /// Resize an image: antialiased, in linear light, with premultiplied alpha.
    Resize(resize::Args),
    /// List the resampling filters with their support; --plot draws them.
    Filters(filters::Args),
    /// Rotate by any angle about the centre, filtered; multiples of 90 degrees exactly.
    Rotate(rotate::Args),
    /// Filter with a kernel, a Gaussian, a box or an unsharp mask.
    Convolve(convolve::Args),
    /// Measure what accuracy costs in time for one knob: a table, and a chart with --plot.
    Tradeoff(tradeoff::Args),
    /// Field of view from a focal length and sensor, or the focal length for an angle.
    Fov(fov::Args),
    /// Project points through a camera (perspective, shifted, orthographic, oblique,
    /// axonometric); --draw draws a wireframe, --sheet the nine classical views.
    Project(Box<project::Args>),
    /// Ray-trace a course scene file (or, with no file, the built-in demo scene).
    Trace(trace::Args),
    /// Join the part files of `trace --tile`/`--crop` into the whole image.
    Merge(merge::Args),
    /// Reduce an image to a palette with error diffusion, ordered or noise dithering.
    Dither(dither::Args),
    /// List the built-in palettes with swatches; --plot draws them.
    Palettes(palettes::Args),
    /// Regenerate the README's gallery pictures (samples/gallery) into a directory.
    Gallery(gallery::Args),
}

/// Parse the command line and run the chosen subcommand.
pub fn run() -> anyhow::Result<ExitCode> {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            // Help and version are not errors; bad arguments exit 2 like every other error.
            let code = if err.use_stderr() { 2 } else { 0 };
            let _ = err.print();
            return Ok(ExitCode::from(code));
        }
    };
    match cli.command {
        Command::YuvInvert(args) => yuv::run_invert(args),
        Command::YuvMatrices(args) => yuv::run_matrices(args),
        Command::Compare(args) => compare::run(args),
        Command::Pattern(args) => pattern::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Resize(args) => resize::run(args),
        Command::Filters(args) => filters::run(args),
        Command::Rotate(args) => rotate::run(args),
        Command::Convolve(args) => convolve::run(args),
        Command::Tradeoff(args) => tradeoff::run(args),
        Command::Fov(args) => fov::run(args),
        Command::Project(args) => project::run(*args),
        Command::Trace(args) => trace::run(args),
        Command::Merge(args) => merge::run(args),
        Command::Dither(args) => dither::run(args),
        Command::Palettes(args) => palettes::run(args),
        Command::Gallery(args) => gallery::run(args),
    }
}
