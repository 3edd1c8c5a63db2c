//! `toolkit dither IN OUT`: reduce an image to a palette (given or generated) by one of the
//! dithering methods; PNG and GIF outputs are indexed.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;
use clap::ValueEnum;
use toolkit::dither::matrix::read_matrix;
use toolkit::dither::palettes::hex;
use toolkit::dither::{
    self, Colorspace, DEFAULT_COLORS, Distance, DitherOptions, IndexedImage, Method, Palette,
    PaletteChoice, PaletteFormat, Quantizer, Space,
};
use toolkit::io::{self, Location, OutputFormat, ReadOptions};
use toolkit::metrics;

use serde::Serialize;

use super::common::{InputOptions, OutputOptions, write_json};

/// Arguments of `toolkit dither`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Palettes: a built-in name (`toolkit palettes` lists them), a GIMP .gpl \
file, a text file of #rrggbb lines, an image (its distinct colours), or an inline list \
\"#000000,#ff0000,...\". Without --palette, --colors 256 colours are generated from the image.\n\
Methods: none, threshold, random, bayer2|4|8|16, blue-noise, halftone4|6|8, floyd-steinberg, \
false-floyd-steinberg, jarvis-judice-ninke, stucki, burkes, sierra, sierra-2row, sierra-lite, \
atkinson, riemersma; or --matrix FILE, a kernel or threshold matrix in a text format:\n  \
diffusion 16      # divisor; '#' starts a comment\n  \
- * 7             # '*' this pixel, '-' nothing; rows below follow\n  \
3 5 1\n  \
threshold 4       # levels (default: largest rank + 1); ranks tile the image\n  \
0 2\n  \
3 1\n\
or the same as JSON (\"kind\" first): {\"kind\": \"diffusion\", \"divisor\": 16, \"rows\": \
[[\"-\", \"*\", 7], [3, 5, 1]]} or {\"kind\": \"threshold\", \"levels\": 4, \"rows\": [[0, 2], [3, 1]]}. \
Errors name the file, line and column.\n\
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
    #[arg(long, value_enum, default_value_t = Quantizer::default().into())]
    quantizer: QuantizerArg,
    /// Dithering method (see below).
    #[arg(long, value_parser = parse_method, default_value = "floyd-steinberg")]
    method: Method,
    /// A custom error-diffusion kernel or threshold matrix, text or JSON (see below).
    #[arg(long, value_name = "FILE", conflicts_with = "method")]
    matrix: Option<String>,
    /// Alternate the direction of error diffusion row by row.
    #[arg(long)]
    serpentine: bool,
    /// Amount of error diffused, or of threshold spread, from 0 to 1.
    #[arg(
        long,
        value_name = "S",
        default_value_t = DitherOptions::default().strength,
        allow_negative_numbers = true
    )]
    strength: f32,
    /// Seed of the random method.
    #[arg(long, default_value_t = DitherOptions::default().seed)]
    seed: u64,
    /// Where error accumulates: linear light (gamma-correct) or the stored sRGB values.
    #[arg(long, value_enum, default_value_t = Colorspace::default().into())]
    colorspace: ColorspaceArg,
    /// How the nearest palette colour is judged.
    #[arg(long, value_enum, default_value_t = Distance::default().into())]
    distance: DistanceArg,
    /// Pixels with alpha below A (0 to 255) become transparent; 0 keeps every pixel opaque.
    #[arg(long, value_name = "A", default_value_t = DitherOptions::default().alpha_threshold)]
    alpha_threshold: u8,
    /// Write the palette used: .gpl (GIMP), .png (swatches), anything else #rrggbb lines.
    #[arg(long, value_name = "FILE")]
    palette_out: Option<String>,
    /// Print the palette, each colour's pixel count and the perceptual error (as `compare`).
    #[arg(long)]
    stats: bool,
    /// With --stats: print them as JSON.
    #[arg(long, requires = "stats")]
    json: bool,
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

impl From<Quantizer> for QuantizerArg {
    fn from(q: Quantizer) -> QuantizerArg {
        match q {
            Quantizer::KMeans => QuantizerArg::Kmeans,
            Quantizer::MedianCut => QuantizerArg::MedianCut,
        }
    }
}

impl From<QuantizerArg> for Quantizer {
    fn from(q: QuantizerArg) -> Quantizer {
        match q {
            QuantizerArg::Kmeans => Quantizer::KMeans,
            QuantizerArg::MedianCut => Quantizer::MedianCut,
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

impl From<Distance> for DistanceArg {
    fn from(d: Distance) -> DistanceArg {
        match d {
            Distance::Oklab => DistanceArg::Oklab,
            Distance::Linear => DistanceArg::Linear,
            Distance::Rgb => DistanceArg::Rgb,
        }
    }
}

impl From<DistanceArg> for Distance {
    fn from(d: DistanceArg) -> Distance {
        match d {
            DistanceArg::Oklab => Distance::Oklab,
            DistanceArg::Linear => Distance::Linear,
            DistanceArg::Rgb => Distance::Rgb,
        }
    }
}

fn parse_method(s: &str) -> Result<Method, String> {
    Method::from_name(s).ok_or_else(|| {
        format!(
            "unknown method '{s}': expected one of {}",
            Method::names().join(", ")
        )
    })
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let read = ReadOptions {
        max_pixels: args.input_options.max_pixels,
    };
    // Everything that can fail before the image is read, is checked first.
    let choice = match &args.palette {
        Some(spec) => PaletteChoice::Given(Palette::resolve(spec, read)?),
        None => PaletteChoice::Generate {
            colors: args.colors.unwrap_or(DEFAULT_COLORS),
            quantizer: args.quantizer.into(),
        },
    };
    let method = match &args.matrix {
        Some(path) => Method::from(read_matrix(Path::new(path))?),
        None => args.method.clone(),
    };
    let location = Location::parse(&args.out);
    let format = output_format(&args.output, &location)?;
    let opts = DitherOptions {
        method,
        space: Space {
            colorspace: args.colorspace.into(),
            distance: args.distance.into(),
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
        let stats = Stats::new(&img, &palette, &out)?;
        // Keep standard output for the image when it goes there.
        let mut sink: Box<dyn Write> = if location == Location::Std {
            Box::new(std::io::stderr())
        } else {
            Box::new(std::io::stdout())
        };
        if args.json {
            write_json(&mut sink, &stats)?;
        } else {
            write!(sink, "{}", stats.text())?;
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
    let Some(indexed) = out.indexed_format(format) else {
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
    // Only the swatches' encoding can fail.
    let bytes = PaletteFormat::from_path(path)
        .encode(palette)
        .with_context(|| format!("{}: cannot encode the swatches", path.display()))?;
    io::write_atomically(path, &bytes)?;
    Ok(())
}

/// What `--stats` reports: the palette with use counts, and the perceptual error.
#[derive(Debug, Serialize)]
struct Stats {
    /// The palette's name.
    palette: String,
    /// Every entry of the output's palette, in index order.
    entries: Vec<StatsEntry>,
    /// Entries used by at least one pixel.
    distinct_colors_used: usize,
    /// Blur of the error measure, in pixels.
    sigma: f64,
    /// Mean and 95th percentile of the blurred Oklab ΔE (as `toolkit compare`).
    delta_e_mean: f64,
    delta_e_p95: f64,
}

#[derive(Debug, Serialize)]
struct StatsEntry {
    index: usize,
    /// `#rrggbb`, or `transparent`.
    color: String,
    pixels: u64,
    share: f64,
}

impl Stats {
    fn new(
        img: &image::DynamicImage,
        palette: &Palette,
        out: &IndexedImage,
    ) -> anyhow::Result<Stats> {
        let counts = out.counts();
        let total = (out.width() as u64 * out.height() as u64) as f64;
        let entries = out
            .palette()
            .iter()
            .zip(&counts)
            .enumerate()
            .map(|(index, (c, &pixels))| StatsEntry {
                index,
                color: if c[3] == 255 {
                    hex(&[c[0], c[1], c[2]])
                } else {
                    "transparent".to_string()
                },
                pixels,
                share: pixels as f64 / total,
            })
            .collect();
        let sigma = metrics::CompareOptions::default().sigma;
        let de = metrics::perceptual(img, &out.to_image(), sigma)?;
        Ok(Stats {
            palette: palette.name().to_string(),
            entries,
            distinct_colors_used: counts.iter().filter(|&&n| n > 0).count(),
            sigma,
            delta_e_mean: de.mean,
            delta_e_p95: de.p95,
        })
    }

    fn text(&self) -> String {
        let opaque = self
            .entries
            .iter()
            .filter(|e| e.color != "transparent")
            .count();
        let mut text = format!(
            "palette: {}, {} colours{}\n index  colour    pixels     share\n",
            self.palette,
            opaque,
            if opaque < self.entries.len() {
                " + transparent"
            } else {
                ""
            }
        );
        for e in &self.entries {
            text += &format!(
                "{:6}  {:<8} {:>9}  {:7.3}%\n",
                e.index,
                e.color,
                e.pixels,
                100.0 * e.share
            );
        }
        text += &format!(
            "distinct colours used: {}\nperceptual error (Oklab ΔE after a {}-pixel blur, as `toolkit compare`): mean {:.5}, p95 {:.5}\n",
            self.distinct_colors_used, self.sigma, self.delta_e_mean, self.delta_e_p95
        );
        text
    }
}
