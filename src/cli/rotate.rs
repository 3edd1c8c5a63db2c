//! `toolkit rotate IN OUT --degrees A`: turn an image by any angle about its centre.

use std::process::ExitCode;

use clap::ArgGroup;
use toolkit::resample::{self, Background, Canvas, Colorspace, Filter, Precision, RotateOptions};

use super::common::{InputOptions, OutputOptions};
use super::filters::parse_filter;
use super::resize::PrecisionArg;

/// Arguments of `toolkit rotate`.
#[derive(Debug, clap::Args)]
#[command(
    group(ArgGroup::new("canvas").args(["expand", "crop"])),
    after_help = "Positive angles turn counter-clockwise. Multiples of 90 degrees (after reduction \
modulo 360) move pixels without filtering: lossless.\nOther angles sample each output pixel with a \
2-D footprint of the filter (default catmull-rom, which rings less than lanczos3 on hard edges), \
in linear light unless --colorspace srgb.\nDefault background: transparent if the input has alpha, \
black otherwise."
)]
pub struct Args {
    /// Input image (`-` for standard input).
    input: String,
    /// Output image (`-` for standard output).
    out: String,
    /// The angle in degrees, counter-clockwise; any finite number.
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    degrees: f64,
    /// Grow the canvas to the turned image's bounding box (the default).
    #[arg(long)]
    expand: bool,
    /// Keep the input's size: the corners are cut.
    #[arg(long)]
    crop: bool,
    /// What the uncovered area shows: `transparent` or a colour #rrggbb / #rrggbbaa.
    #[arg(long, value_name = "COLOUR", value_parser = parse_background)]
    background: Option<Background>,
    /// Resampling filter, reaching at most 4 pixels (`toolkit filters` lists them).
    #[arg(long, value_parser = parse_filter)]
    filter: Option<Filter>,
    /// Filter linear light (`linear`, physically right) or the stored sRGB values (`srgb`).
    #[arg(long, value_name = "SPACE", default_value = Colorspace::default().name(), value_parser = parse_colorspace)]
    colorspace: Colorspace,
    /// Arithmetic for 8-bit grey and RGB images onto an opaque background (others always use
    /// f32).
    #[arg(long, value_enum, default_value_t = Precision::default().into())]
    precision: PrecisionArg,
    #[command(flatten)]
    input_options: InputOptions,
    #[command(flatten)]
    output: OutputOptions,
}

fn parse_background(s: &str) -> Result<Background, String> {
    Background::parse(s).map_err(|e| e.to_string())
}

/// `linear` or `srgb`, for every subcommand that filters.
pub fn parse_colorspace(s: &str) -> Result<Colorspace, String> {
    Colorspace::from_name(s)
        .ok_or_else(|| format!("unknown colour space '{s}': expected linear or srgb"))
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let img = args.input_options.read(&args.input)?;
    let opts = RotateOptions {
        degrees: args.degrees,
        canvas: if args.crop {
            Canvas::Crop
        } else {
            Canvas::Expand
        },
        background: args.background,
        filter: args.filter,
        colorspace: args.colorspace,
        precision: args.precision.into(),
        max_pixels: args.input_options.max_pixels,
    };
    let out = resample::rotate(&img, &opts)?;
    args.output.write(&out, &args.out)?;
    Ok(ExitCode::SUCCESS)
}
