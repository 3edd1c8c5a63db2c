//! `toolkit convolve IN OUT`: filter with a kernel written out, a Gaussian, a box or an unsharp
//! mask.

use std::process::ExitCode;

use clap::ArgGroup;
use toolkit::resample::{
    self, Colorspace, Convolution, ConvolveError, ConvolveOptions, Edge, Kernel, KernelError,
};

use super::common::{InputOptions, OutputOptions};
use super::rotate::parse_colorspace;

/// Arguments of `toolkit convolve`.
#[derive(Debug, clap::Args)]
#[command(
    group(ArgGroup::new("operation").required(true)
        .args(["kernel", "gaussian", "box_radius", "unsharp"])),
    after_help = "A --kernel is laid over the image as written (its top-left weight multiplies the \
neighbour up and to the left) and divided by its sum unless --no-normalize.\nFiltering is in \
linear light with premultiplied alpha unless --colorspace srgb; --edge transparent adds alpha."
)]
pub struct Args {
    /// Input image (`-` for standard input).
    input: String,
    /// Output image (`-` for standard output).
    out: String,
    /// A kernel: rows separated by `;`, numbers by spaces or commas, odd width and height, like
    /// "1 2 1; 2 4 2; 1 2 1".
    #[arg(long, value_name = "ROWS", allow_hyphen_values = true)]
    kernel: Option<String>,
    /// Use the --kernel as written instead of dividing it by its sum (edge detectors).
    #[arg(long, requires = "kernel")]
    no_normalize: bool,
    /// Gaussian blur of this standard deviation in pixels (separable, cut at 4 sigma).
    #[arg(long, value_name = "SIGMA", allow_negative_numbers = true)]
    gaussian: Option<f64>,
    /// Box blur: the mean of the (2 RADIUS + 1)² pixels around each (constant time per pixel).
    #[arg(long = "box", value_name = "RADIUS", allow_negative_numbers = true)]
    box_radius: Option<i64>,
    /// Unsharp mask: original + AMOUNT (original - gaussian(SIGMA)).
    #[arg(long, value_name = "SIGMA,AMOUNT", value_parser = parse_unsharp, allow_hyphen_values = true)]
    unsharp: Option<(f64, f64)>,
    /// What taps beyond the image read: clamp, reflect, wrap or transparent.
    #[arg(long, value_name = "MODE", default_value = Edge::default().name(), value_parser = parse_edge)]
    edge: Edge,
    /// Filter linear light (`linear`, physically right) or the stored sRGB values (`srgb`).
    #[arg(long, value_name = "SPACE", default_value = Colorspace::default().name(), value_parser = parse_colorspace)]
    colorspace: Colorspace,
    #[command(flatten)]
    input_options: InputOptions,
    #[command(flatten)]
    output: OutputOptions,
}

fn parse_edge(s: &str) -> Result<Edge, String> {
    Edge::from_name(s)
        .ok_or_else(|| format!("unknown edge mode '{s}': expected one of {}", Edge::names()))
}

fn parse_unsharp(s: &str) -> Result<(f64, f64), String> {
    let bad = || format!("invalid unsharp mask '{s}': expected SIGMA,AMOUNT like 1.5,0.8");
    let (sigma, amount) = s.split_once(',').ok_or_else(bad)?;
    let number = |t: &str| t.trim().parse::<f64>().map_err(|_| bad());
    Ok((number(sigma)?, number(amount)?))
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let convolution = match (&args.kernel, args.gaussian, args.box_radius, args.unsharp) {
        (Some(text), ..) => {
            Convolution::kernel(Kernel::parse(text)?, !args.no_normalize).map_err(|e| match e {
                ConvolveError::Kernel(KernelError::ZeroSum) => {
                    anyhow::anyhow!("{e}: pass --no-normalize to use it as written")
                }
                e => e.into(),
            })?
        }
        (_, Some(sigma), ..) => Convolution::gaussian(sigma)?,
        (_, _, Some(radius), _) => Convolution::box_blur(radius)?,
        (.., Some((sigma, amount))) => Convolution::unsharp(sigma, amount)?,
        (None, None, None, None) => unreachable!("clap requires one operation"),
    };
    let img = args.input_options.read(&args.input)?;
    let opts = ConvolveOptions {
        convolution,
        edge: args.edge,
        colorspace: args.colorspace,
    };
    let out = resample::convolve(&img, &opts);
    args.output.write(&out, &args.out)?;
    Ok(ExitCode::SUCCESS)
}
