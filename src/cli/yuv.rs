//! `toolkit yuv-invert` and `toolkit yuv-matrices`.

use std::io::Write;
use std::process::ExitCode;

use clap::ValueEnum;
use serde::Serialize;
use toolkit::color::invert::{self, ClampMode, ClampStats, InvertOptions, LumaMode, Quantize};
use toolkit::color::yuv::{self, Matrix};
use toolkit::pattern::{self, Pattern, PatternOptions};

use super::common::{InputOptions, OutputOptions, print_json, write_json};

/// Arguments of `toolkit yuv-invert`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "With no IN and OUT, inverts the built-in 512x512 colour wheel into yuv-invert.png.\n\
Quantisation rounds to nearest (halves up) on exact arithmetic; --truncate reproduces the lecture's C bit for bit."
)]
pub struct InvertArgs {
    /// Input image and output image (`-` for standard input/output).
    #[arg(value_name = "IN OUT", num_args = 0..=2)]
    paths: Vec<String>,
    /// Set every pixel's Y to this value (the lecture: 0.5).
    #[arg(
        long,
        value_name = "VALUE",
        default_value_t = InvertOptions::LECTURE_LUMA,
        conflicts_with = "keep_luma"
    )]
    luma: f64,
    /// Keep each pixel's own Y: invert chroma only.
    #[arg(long)]
    keep_luma: bool,
    /// Y'UV matrix pair: the lecture's rounded coefficients or an exact pair.
    #[arg(long, value_enum, default_value_t = InvertOptions::default().matrix.into())]
    matrix: MatrixArg,
    /// How out-of-range colours come back into [0, 1].
    #[arg(long, value_enum, default_value_t = InvertOptions::default().clamp.into())]
    clamp: ClampArg,
    /// Truncate like the lecture's C (`p.r = r*255`), bit for bit, instead of rounding.
    #[arg(long)]
    truncate: bool,
    /// Print how many pixels were clamped, per channel.
    #[arg(long)]
    stats: bool,
    /// Print the statistics as JSON (implies --stats).
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    input: InputOptions,
    #[command(flatten)]
    output: OutputOptions,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum MatrixArg {
    /// The lecture's three-decimal coefficients (not exact inverses).
    Lecture,
    /// BT.601 luma weights with an exact inverse.
    Bt601,
    /// BT.709 luma weights with an exact inverse.
    Bt709,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ClampArg {
    /// Clamp each channel on its own (the lecture).
    Clip,
    /// Pull toward the grey of the same luma, keeping hue.
    PreserveHue,
}

impl From<Matrix> for MatrixArg {
    fn from(m: Matrix) -> MatrixArg {
        match m {
            Matrix::Lecture => MatrixArg::Lecture,
            Matrix::Bt601 => MatrixArg::Bt601,
            Matrix::Bt709 => MatrixArg::Bt709,
        }
    }
}

impl From<MatrixArg> for Matrix {
    fn from(m: MatrixArg) -> Matrix {
        match m {
            MatrixArg::Lecture => Matrix::Lecture,
            MatrixArg::Bt601 => Matrix::Bt601,
            MatrixArg::Bt709 => Matrix::Bt709,
        }
    }
}

impl From<ClampMode> for ClampArg {
    fn from(c: ClampMode) -> ClampArg {
        match c {
            ClampMode::Clip => ClampArg::Clip,
            ClampMode::PreserveHue => ClampArg::PreserveHue,
        }
    }
}

impl From<ClampArg> for ClampMode {
    fn from(c: ClampArg) -> ClampMode {
        match c {
            ClampArg::Clip => ClampMode::Clip,
            ClampArg::PreserveHue => ClampMode::PreserveHue,
        }
    }
}

/// The size of the built-in demo input.
const DEMO_SIZE: u32 = 512;
/// Where the demo writes.
const DEMO_OUT: &str = "yuv-invert.png";

#[derive(Serialize)]
struct Report<'a> {
    input: &'a str,
    output: &'a str,
    options: InvertOptions,
    stats: ClampStats,
}

pub fn run_invert(args: InvertArgs) -> anyhow::Result<ExitCode> {
    let options = InvertOptions {
        matrix: args.matrix.into(),
        luma: if args.keep_luma {
            LumaMode::Keep
        } else {
            LumaMode::Set(args.luma)
        },
        clamp: args.clamp.into(),
        quantize: if args.truncate {
            Quantize::Truncate
        } else {
            Quantize::Round
        },
    };
    let (input, output) = match args.paths.as_slice() {
        [] => ("<built-in colour wheel>", DEMO_OUT),
        [input, output] => (input.as_str(), output.as_str()),
        [input] => {
            anyhow::bail!("missing OUT after IN '{input}': expected `toolkit yuv-invert IN OUT`")
        }
        _ => unreachable!("clap allows at most two paths"),
    };
    let mut img = if args.paths.is_empty() {
        pattern::render(
            Pattern::Wheel,
            PatternOptions {
                width: DEMO_SIZE,
                height: DEMO_SIZE,
                ..Default::default()
            },
        )?
    } else {
        args.input.read(input)?
    };
    let stats = invert::invert_image(&mut img, &options)?;
    args.output.write(&img, output)?;
    // When the image goes to standard output, the report goes to standard error.
    let mut report: Box<dyn Write> = if output == "-" {
        Box::new(std::io::stderr())
    } else {
        Box::new(std::io::stdout())
    };
    if args.json {
        write_json(
            &mut report,
            &Report {
                input,
                output,
                options,
                stats,
            },
        )?;
    } else if args.stats {
        print_stats(&mut report, &stats)?;
    }
    if args.paths.is_empty() {
        eprintln!("toolkit: inverted the built-in colour wheel into {output}");
    }
    Ok(ExitCode::SUCCESS)
}

fn print_stats(out: &mut dyn Write, s: &ClampStats) -> std::io::Result<()> {
    let pct = |n: u64| 100.0 * n as f64 / s.pixels.max(1) as f64;
    writeln!(out, "pixels          {}", s.pixels)?;
    for (label, counts) in [("clamped below 0", &s.below), ("clamped above 1", &s.above)] {
        write!(out, "{label}")?;
        for (name, &n) in ["R", "G", "B"].iter().zip(counts.iter()) {
            write!(out, "  {name} {n} ({:.2}%)", pct(n))?;
        }
        writeln!(out)?;
    }
    writeln!(
        out,
        "out of gamut    {} ({:.2}%)",
        s.out_of_gamut,
        pct(s.out_of_gamut)
    )
}

/// Arguments of `toolkit yuv-matrices`.
#[derive(Debug, clap::Args)]
pub struct MatricesArgs {
    /// Print as JSON.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct MatrixReport {
    name: &'static str,
    forward: yuv::Mat3,
    inverse: yuv::Mat3,
    round_trip: yuv::RoundTrip,
}

pub fn run_matrices(args: MatricesArgs) -> anyhow::Result<ExitCode> {
    let reports: Vec<MatrixReport> = Matrix::ALL
        .iter()
        .map(|&m| MatrixReport {
            name: m.name(),
            forward: m.forward(),
            inverse: m.inverse(),
            round_trip: yuv::round_trip_error(m),
        })
        .collect();
    if args.json {
        print_json(&reports)?;
        return Ok(ExitCode::SUCCESS);
    }
    println!("RGB -> YUV -> RGB over all 16,777,216 8-bit colours (errors in 8-bit levels):");
    println!(
        "{:<8} {:>14} {:>14} {:>18}",
        "matrix", "max |error|", "rms error", "colours changed"
    );
    for r in &reports {
        let t = &r.round_trip;
        println!(
            "{:<8} {:>14.3e} {:>14.3e} {:>18}",
            r.name, t.max_abs_levels, t.rms_levels, t.changed_colours
        );
    }
    for r in &reports {
        println!("\n{}: forward (RGB -> YUV) | inverse (YUV -> RGB)", r.name);
        for i in 0..3 {
            let f = r.forward[i];
            let v = r.inverse[i];
            println!(
                "  [{:>9.6} {:>9.6} {:>9.6}] | [{:>9.6} {:>9.6} {:>9.6}]",
                f[0], f[1], f[2], v[0], v[1], v[2]
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
