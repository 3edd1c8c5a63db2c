//! `toolkit filters [FILTER...] [--plot PNG]`: list the resampling filters, optionally plot them.

use std::io::Write;
use std::process::ExitCode;

use anyhow::Context;
use image::DynamicImage;
use toolkit::io::{self, Location};
use toolkit::resample::{Filter, plot_kernels};

/// Arguments of `toolkit filters`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Defaults for resize: lanczos3 on an axis that shrinks, mitchell on one that grows.\n\
A Gaussian takes its sigma in source pixels: gaussian:0.8 (plain gaussian is 0.5)."
)]
pub struct Args {
    /// Filters to list and plot (default: all), e.g. `lanczos3 gaussian:0.8`.
    #[arg(value_name = "FILTER", value_parser = parse_filter)]
    filters: Vec<Filter>,
    /// Also write a PNG of the kernels, one labelled panel each, on shared axes.
    #[arg(long, value_name = "PNG")]
    plot: Option<String>,
}

/// Parse a filter name for clap.
pub fn parse_filter(s: &str) -> Result<Filter, String> {
    Filter::from_name(s).map_err(|e| e.to_string())
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let filters = if args.filters.is_empty() {
        Filter::ALL.to_vec()
    } else {
        args.filters
    };
    let plot = args.plot.as_deref().map(Location::parse);
    // The table goes to standard error when the plot goes to standard output.
    let mut out: Box<dyn Write> = match plot {
        Some(Location::Std) => Box::new(std::io::stderr()),
        _ => Box::new(std::io::stdout()),
    };
    let table = table(&filters);
    out.write_all(table.as_bytes())
        .context("cannot write the list")?;
    if let Some(location) = plot {
        let img = DynamicImage::ImageRgb8(plot_kernels(&filters));
        io::write_image(&img, &location, None)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The listing: name, support radius, description.
fn table(filters: &[Filter]) -> String {
    let width = filters
        .iter()
        .map(|f| f.to_string().len())
        .max()
        .unwrap_or(0)
        .max(6);
    let mut text = format!("{:width$}  support  description\n", "filter");
    for f in filters {
        let name = f.to_string();
        text += &format!("{name:width$}  {:>7}  {}\n", f.support(), f.description());
    }
    text
}
