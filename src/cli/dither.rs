//! `toolkit dither IN OUT`: reduce an image to a palette (given or generated) by one of the
//! dithering methods; PNG and GIF outputs are indexed.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;
use clap::ValueEnum;
use toolkit::dither::matrix::{Matrix, read_matrix};
use toolkit::dither::palette::hex;
use toolkit::dither::swatch::swatch;
use toolkit::dither::{
    self, Colorspace, Distance, DitherOptions, IndexedFormat, IndexedImage, Method, Palette,
    PaletteChoice, Quantizer, Space,
};
use toolkit::io::{self, Location, OutputFormat, ReadOptions};
use toolkit::metrics;

use super::common::{InputOptions, OutputOptions};

/// Arguments of `toolkit dither`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Palettes: a built-in name (`toolkit palettes` lists them), a GIMP .gpl \
file, a text file of #rrggbb lines, an image (its distinct colours), or an inline list \
\"#000000,#ff0000,...\". Without --palette, --colors 256 colours are generated from the image.\n\
Methods: none, threshold, random, bayer2|4|8|16, blue-noise, halftone4|6|8, floyd-steinberg, \
false-floyd-steinberg, jarvis-judice-ninke, stucki, burkes, sierra, sierra-2row, sierra-lite, \
atkinson, riemersma; or --matrix FILE (a kernel or threshold matrix, format in README).\n\
Output: .png is an indexed PNG at the smallest bit depth (RGB if the palette has over 256 \
colours), .gif an indexed GIF (256 colours at most), any other format plain RGB(A)."
)]
pub struct Args {
    /// Input image (`-` for standard input).
    input: String,
    /// Output image (`-` for standard output).
    out: String,
    /// The palette: a built-in name, a file, or "#rrggbb,#rrggbb,...".
    #[arg(long, value_name = "SPEC", conflicts_with_all = ["colors", "quantizer"])]
    palette: Option<String>,
    /// Generate a palette of at most N colours (2 to 256) from the image.
    #[arg(long, value_name = "N")]
    colors: Option<usize>,
    /// How --colors chooses the palette.
    #[arg(long, value_enum, default_value_t = QuantizerArg::Kmeans)]
    quantizer: QuantizerArg,
    /// Dithering method (see below).
    #[arg(long, value_parser = parse_method, default_value = "floyd-steinberg")]
    method: Method,
    /// A custom error-diffusion kernel or threshold matrix from a text file (overrides --method).
    #[arg(long, value_name = "FILE", conflicts_with = "method")]
    matrix: Option<String>,
    /// Alternate the direction of error diffusion row by row.
    #[arg(long)]
    serpentine: bool,
    /// Amount of error diffused, or of threshold spread, from 0 to 1.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    strength: f32,
    /// Seed of the random method.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Where error accumulates: linear light (gamma-correct) or the stored sRGB values.
    #[arg(long, value_enum, default_value_t = ColorspaceArg::Linear)]
    colorspace: ColorspaceArg,
    /// How the nearest palette colour is judged.
    #[arg(long, value_enum, default_value_t = DistanceArg::Oklab)]
    distance: DistanceArg,
    /// Pixels with alpha below A (0 to 255) become transparent; 0 keeps every pixel opaque.
    #[arg(long, value_name = "A", default_value_t = 1)]
    alpha_threshold: u8,
    /// Write the palette used: .gpl (GIMP), .png (swatches), anything else #rrggbb lines.
    #[arg(long, value_name = "FILE")]
    palette_out: Option<String>,
    /// Print the palette, each colour's pixel count and the perceptual error (as `compare`).
    #[arg(long)]
    stats: bool,
    #[command(flatten)]
    input_options: InputOptions,
    #[command(flatten)]
    output: OutputOptions,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum QuantizerArg {
    /// Median cut in Oklab, refined by k-means.
    Kmeans,
    /// Median cut in Oklab alone.
    MedianCut,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ColorspaceArg {
    /// Linear light.
    Linear,
    /// Stored sRGB values.
    Srgb,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum DistanceArg {
    /// Oklab (perceptual).
    Oklab,
    /// Linear-light RGB.
    Linear,
    /// Stored sRGB values.
    Rgb,
}

fn parse_method(s: &str) -> Result<Method, String> {
    Method::from_name(s).ok_or_else(|| {
        format!(
            "unknown method '{s}': expected one of {}",
            Method::names().join(", ")
        )
    })
}

/// Default palette size when neither --palette nor --colors is given: what GIF holds.
const DEFAULT_COLORS: usize = 256;

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let read = ReadOptions {
        max_pixels: args.input_options.max_pixels,
    };
    // Everything that can fail before the image is read, is checked first.
    let choice = match &args.palette {
        Some(spec) => PaletteChoice::Given(Palette::resolve(spec, read)?),
        None => PaletteChoice::Generate {
            colors: args.colors.unwrap_or(DEFAULT_COLORS),
            quantizer: match args.quantizer {
                QuantizerArg::Kmeans => Quantizer::KMeans,
                QuantizerArg::MedianCut => Quantizer::MedianCut,
            },
        },
    };
    let method = match &args.matrix {
        Some(path) => match read_matrix(Path::new(path))? {
            Matrix::Diffusion(kernel) => Method::Diffusion(kernel),
            Matrix::Threshold(map) => Method::Ordered(map),
        },
        None => args.method.clone(),
    };
    let location = Location::parse(&args.out);
    let format = output_format(&args.output, &location)?;
    let opts = DitherOptions {
        method,
        space: Space {
            colorspace: match args.colorspace {
                ColorspaceArg::Linear => Colorspace::Linear,
                ColorspaceArg::Srgb => Colorspace::Srgb,
            },
            distance: match args.distance {
                DistanceArg::Oklab => Distance::Oklab,
                DistanceArg::Linear => Distance::Linear,
                DistanceArg::Rgb => Distance::Rgb,
            },
        },
        serpentine: args.serpentine,
        strength: args.strength,
        seed: args.seed,
        alpha_threshold: args.alpha_threshold,
    };
    let img = args.input_options.read(&args.input)?;
    let (palette, out) = dither::dither(&img, &choice, &opts)?;
    write_output(&out, format, &location, &args)?;
    if let Some(path) = &args.palette_out {
        write_palette(&palette, Path::new(path))?;
    }
    if args.stats {
        let report = stats_text(&img, &palette, &out)?;
        // Keep standard output for the image when it goes there.
        if location == Location::Std {
            eprint!("{report}");
        } else {
            print!("{report}");
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn output_format(output: &OutputOptions, location: &Location) -> anyhow::Result<OutputFormat> {
    Ok(match (output.format, location) {
        (Some(f), _) => f,
        (None, Location::Std) => OutputFormat::Png,
        (None, Location::File(path)) => OutputFormat::from_path(path).with_context(|| {
            format!(
                "{}: cannot tell the output format from its extension: expected one of {}",
                path.display(),
                OutputFormat::supported_list()
            )
        })?,
    })
}

/// Indexed PNG or GIF where they apply (PNG falls back to RGB over 256 entries); otherwise the
/// pixels through `io`.
fn write_output(
    out: &IndexedImage,
    format: OutputFormat,
    location: &Location,
    args: &Args,
) -> anyhow::Result<()> {
    let indexed = match format {
        OutputFormat::Gif => Some(IndexedFormat::Gif),
        OutputFormat::Png if out.palette().len() <= 256 => Some(IndexedFormat::Png),
        _ => None,
    };
    let Some(indexed) = indexed else {
        return args.output.write(&out.to_image(), &args.out);
    };
    let bytes = out.encode(indexed).with_context(|| format!("{location}"))?;
    match location {
        Location::File(path) => io::write_atomically(path, &bytes)?,
        Location::Std => {
            let mut stdout = std::io::stdout().lock();
            stdout
                .write_all(&bytes)
                .and_then(|()| stdout.flush())
                .context("cannot write to standard output")?;
        }
    }
    Ok(())
}

fn write_palette(palette: &Palette, path: &Path) -> anyhow::Result<()> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let bytes = match ext.as_deref() {
        Some("gpl") => palette.to_gpl().into_bytes(),
        Some("png") => {
            io::encode_image(&swatch(palette).into(), OutputFormat::Png)
                .with_context(|| format!("{}: cannot encode the swatches", path.display()))?
                .0
        }
        _ => palette.to_hex_lines().into_bytes(),
    };
    io::write_atomically(path, &bytes)?;
    Ok(())
}

/// The palette with use counts, and the perceptual error of the result.
fn stats_text(
    img: &image::DynamicImage,
    palette: &Palette,
    out: &IndexedImage,
) -> anyhow::Result<String> {
    let counts = out.counts();
    let total = (out.width() as u64 * out.height() as u64) as f64;
    let opaque = out.palette().iter().filter(|c| c[3] == 255).count();
    let mut text = format!(
        "palette: {}, {} colours{}\n index  colour    pixels     share\n",
        palette.name(),
        opaque,
        if opaque < out.palette().len() {
            " + transparent"
        } else {
            ""
        }
    );
    for (i, (c, n)) in out.palette().iter().zip(&counts).enumerate() {
        let name = if c[3] == 255 {
            hex(&[c[0], c[1], c[2]])
        } else {
            "transparent".to_string()
        };
        text += &format!(
            "{i:6}  {name:<8} {n:>9}  {:7.3}%\n",
            100.0 * *n as f64 / total
        );
    }
    let sigma = metrics::CompareOptions::default().sigma;
    let de = metrics::perceptual(img, &out.to_image(), sigma)?;
    text += &format!(
        "distinct colours used: {}\nperceptual error (Oklab ΔE after a {sigma}-pixel blur, as `toolkit compare`): mean {:.5}, p95 {:.5}\n",
        counts.iter().filter(|&&n| n > 0).count(),
        de.mean,
        de.p95
    );
    Ok(text)
}
