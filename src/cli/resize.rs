//! `toolkit resize IN OUT`: resize by a width, a height, a box with a fit, or a scale.

use std::process::ExitCode;

use clap::{ArgGroup, ValueEnum};
use toolkit::resample::{self, Colorspace, Edge, Filter, Fit, Precision, ResizeOptions, SizeSpec};

use super::common::{InputOptions, OutputOptions};
use super::filters::parse_filter;
use toolkit::io::parse_size;

/// Arguments of `toolkit resize`.
#[derive(Debug, clap::Args)]
#[command(
    group(ArgGroup::new("target").required(true).multiple(true)
        .args(["width", "height", "size", "scale"])),
    after_help = "One of --width or --height keeps the aspect ratio; both (or --size) make a box \
filled by --fit.\nDefault filter: lanczos3 on an axis that shrinks, mitchell on one that grows \
(`toolkit filters` lists them all).\nFiltering is in linear light unless --colorspace srgb."
)]
pub struct Args {
    /// Input image (`-` for standard input).
    input: String,
    /// Output image (`-` for standard output).
    out: String,
    /// Output width in pixels.
    #[arg(long, value_name = "N", value_parser = parse_pixels, allow_hyphen_values = true)]
    width: Option<u32>,
    /// Output height in pixels.
    #[arg(long, value_name = "N", value_parser = parse_pixels, allow_hyphen_values = true)]
    height: Option<u32>,
    /// Output box, like 640x480 (the same as --width and --height).
    #[arg(long, value_name = "WxH", value_parser = parse_size, conflicts_with_all = ["width", "height"])]
    size: Option<(u32, u32)>,
    /// Multiply both dimensions by this factor.
    #[arg(long, value_name = "FACTOR", allow_hyphen_values = true,
          conflicts_with_all = ["width", "height", "size"])]
    scale: Option<f64>,
    /// How the image fills a box (default contain).
    #[arg(long, value_enum)]
    fit: Option<FitArg>,
    /// Resampling filter, or gaussian:SIGMA (default: per axis, see below).
    #[arg(long, value_parser = parse_filter)]
    filter: Option<Filter>,
    /// What filter taps read beyond the image.
    #[arg(long, value_enum, default_value_t = Edge::default().into())]
    edge: EdgeArg,
    /// Filter linear light (physically right) or the stored sRGB values.
    #[arg(long, value_enum, default_value_t = Colorspace::default().into())]
    colorspace: ColorspaceArg,
    /// Arithmetic for 8-bit grey and RGB images (others always use f32).
    #[arg(long, value_enum, default_value_t = Precision::default().into())]
    precision: PrecisionArg,
    #[command(flatten)]
    input_options: InputOptions,
    #[command(flatten)]
    output: OutputOptions,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum FitArg {
    /// The largest size inside the box, aspect kept: nothing cropped or distorted.
    Contain,
    /// Exactly the box, aspect kept, the overflow cropped equally from both sides.
    Cover,
    /// Exactly the box, each axis scaled on its own.
    Fill,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum EdgeArg {
    /// Repeat the edge pixels.
    Clamp,
    /// Mirror the image about its border.
    Reflect,
    /// Tile the image.
    Wrap,
    /// Transparent black: the output gains alpha and fades at the borders.
    Transparent,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ColorspaceArg {
    /// Decode sRGB to linear light, filter, encode.
    Linear,
    /// Filter the stored values.
    Srgb,
}

/// `--precision` of the resampling subcommands.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum PrecisionArg {
    /// 14-bit fixed point: several times faster, within one level of f32.
    Fixed,
    /// f32 samples and weights, exactly rounded.
    Float,
}

impl From<Fit> for FitArg {
    fn from(f: Fit) -> FitArg {
        match f {
            Fit::Contain => FitArg::Contain,
            Fit::Cover => FitArg::Cover,
            Fit::Fill => FitArg::Fill,
        }
    }
}

impl From<FitArg> for Fit {
    fn from(f: FitArg) -> Fit {
        match f {
            FitArg::Contain => Fit::Contain,
            FitArg::Cover => Fit::Cover,
            FitArg::Fill => Fit::Fill,
        }
    }
}

impl From<Edge> for EdgeArg {
    fn from(e: Edge) -> EdgeArg {
        match e {
            Edge::Clamp => EdgeArg::Clamp,
            Edge::Reflect => EdgeArg::Reflect,
            Edge::Wrap => EdgeArg::Wrap,
            Edge::Transparent => EdgeArg::Transparent,
        }
    }
}

impl From<EdgeArg> for Edge {
    fn from(e: EdgeArg) -> Edge {
        match e {
            EdgeArg::Clamp => Edge::Clamp,
            EdgeArg::Reflect => Edge::Reflect,
            EdgeArg::Wrap => Edge::Wrap,
            EdgeArg::Transparent => Edge::Transparent,
        }
    }
}

impl From<Colorspace> for ColorspaceArg {
    fn from(c: Colorspace) -> ColorspaceArg {
        match c {
            Colorspace::Linear => ColorspaceArg::Linear,
            Colorspace::Srgb => ColorspaceArg::Srgb,
        }
    }
}

impl From<ColorspaceArg> for Colorspace {
    fn from(c: ColorspaceArg) -> Colorspace {
        match c {
            ColorspaceArg::Linear => Colorspace::Linear,
            ColorspaceArg::Srgb => Colorspace::Srgb,
        }
    }
}

impl From<Precision> for PrecisionArg {
    fn from(p: Precision) -> PrecisionArg {
        match p {
            Precision::Fixed => PrecisionArg::Fixed,
            Precision::Float => PrecisionArg::Float,
        }
    }
}

impl From<PrecisionArg> for Precision {
    fn from(p: PrecisionArg) -> Precision {
        match p {
            PrecisionArg::Fixed => Precision::Fixed,
            PrecisionArg::Float => Precision::Float,
        }
    }
}

fn parse_pixels(s: &str) -> Result<u32, String> {
    match s.trim().parse::<u32>() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err("expected a whole number of pixels, at least 1".to_string()),
    }
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let spec = match (args.width, args.height, args.size, args.scale) {
        (Some(width), Some(height), ..) | (_, _, Some((width, height)), _) => {
            SizeSpec::Box { width, height }
        }
        (Some(w), None, ..) => SizeSpec::Width(w),
        (None, Some(h), ..) => SizeSpec::Height(h),
        (.., Some(s)) => SizeSpec::Scale(s),
        (None, None, None, None) => unreachable!("clap requires one of them"),
    };
    if args.fit.is_some() && !matches!(spec, SizeSpec::Box { .. }) {
        anyhow::bail!("--fit applies to a box: give both --width and --height, or --size WxH");
    }
    let fit = args.fit.map_or(Fit::default(), Fit::from);
    let img = args.input_options.read(&args.input)?;
    let target = resample::target(
        (img.width(), img.height()),
        spec,
        fit,
        args.input_options.max_pixels,
    )?;
    let opts = ResizeOptions {
        width: target.width,
        height: target.height,
        source: target.source,
        filter: args.filter,
        edge: args.edge.into(),
        colorspace: args.colorspace.into(),
        precision: args.precision.into(),
    };
    let out = resample::resize(&img, &opts)?;
    args.output.write(&out, &args.out)?;
    Ok(ExitCode::SUCCESS)
}
