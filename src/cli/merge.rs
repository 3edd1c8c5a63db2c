//! `toolkit merge PARTS... -o OUT`: join the part files of `toolkit trace --tile`/`--crop` into
//! the whole image.

use std::path::PathBuf;
use std::process::ExitCode;

use toolkit::io::{self, Location};
use toolkit::trace::film::merge::{self, Part};
use toolkit::trace::film::part;

/// Arguments of `toolkit merge`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Parts may be given in any order. They must agree on the full size, samples, seed,\n\
precision, scene and version, must not overlap, and must cover the image (unless\n\
--allow-missing). The result equals a single `toolkit trace` render of the whole image byte for\n\
byte."
)]
pub struct Args {
    /// Part files written by `toolkit trace --tile K/N` or `--crop`.
    #[arg(required = true, value_name = "PARTS")]
    parts: Vec<PathBuf>,
    /// The merged image (format by extension; `-` for PNG on standard output).
    #[arg(short, long, value_name = "OUT")]
    output: String,
    /// Write the image even if parts are missing: uncovered pixels are transparent (alpha 0).
    #[arg(long)]
    allow_missing: bool,
    /// No "wrote" line.
    #[arg(short, long)]
    quiet: bool,
    /// Most pixels the full image may have; checked from the first part's placement before any
    /// pixels are read.
    #[arg(long, value_name = "N", default_value_t = io::DEFAULT_MAX_PIXELS)]
    max_pixels: u64,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let parts = args
        .parts
        .iter()
        .map(|path| {
            let (placement, pixels) = part::read_part(path, args.max_pixels)?;
            Ok(Part {
                path: path.clone(),
                placement,
                pixels,
            })
        })
        .collect::<anyhow::Result<Vec<Part>>>()?;
    let merged = merge::merge(&parts, args.allow_missing, args.max_pixels)?;
    let location = Location::parse(&args.output);
    let report = io::write_image(&merged.image, &location, None)?;
    for loss in &report.losses {
        eprintln!("toolkit: note: {location}: {loss}");
    }
    if merged.missing > 0 {
        eprintln!(
            "toolkit: warning: {location}: {} pixels are in no part and were left transparent",
            merged.missing
        );
    }
    if !args.quiet {
        let (w, h) = (merged.image.width(), merged.image.height());
        eprintln!(
            "toolkit: wrote {location} ({w}x{h} from {} parts)",
            parts.len()
        );
    }
    Ok(ExitCode::SUCCESS)
}
