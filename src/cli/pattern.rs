//! `toolkit pattern KIND OUT`: render an analytic test image.

use std::process::ExitCode;

use toolkit::pattern::{self, Pattern, PatternOptions};

use super::common::OutputOptions;
use toolkit::io::ImageSize;

/// Arguments of `toolkit pattern`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Which pattern: zoneplate, checkerboard, ramp or wheel.
    #[arg(value_parser = parse_pattern)]
    kind: Pattern,
    /// Output image (`-` for standard output).
    out: String,
    /// Size in pixels.
    #[arg(long, value_name = "WxH", default_value_t = ImageSize { width: PatternOptions::default().width, height: PatternOptions::default().height })]
    size: ImageSize,
    /// Checkerboard square size in pixels.
    #[arg(long, default_value_t = PatternOptions::default().cell)]
    cell: u32,
    /// Samples per pixel along each axis, box-averaged in linear light (1 = pixel centre only).
    #[arg(long, default_value_t = PatternOptions::default().supersample)]
    supersample: u32,
    /// Store 16 bits per channel (PNG, TIFF, PNM) instead of 8.
    #[arg(long)]
    sixteen_bit: bool,
    #[command(flatten)]
    output: OutputOptions,
}

fn parse_pattern(s: &str) -> Result<Pattern, String> {
    Pattern::from_name(s).ok_or_else(|| {
        let names: Vec<_> = Pattern::ALL.iter().map(|(n, _)| *n).collect();
        format!(
            "unknown pattern '{s}': expected one of {}",
            names.join(", ")
        )
    })
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let ImageSize { width, height } = args.size;
    let img = pattern::render(
        args.kind,
        PatternOptions {
            width,
            height,
            cell: args.cell,
            supersample: args.supersample,
            sixteen_bit: args.sixteen_bit,
        },
    )?;
    args.output.write(&img, &args.out)?;
    Ok(ExitCode::SUCCESS)
}
