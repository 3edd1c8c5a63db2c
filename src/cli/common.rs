//! Arguments and reporting shared by the subcommands that read and write images.

use anyhow::Context;
use clap::Args;
use image::DynamicImage;
use toolkit::io::{self, Location, OutputFormat, ReadOptions};

/// Options for reading input images.
#[derive(Debug, Clone, Args)]
pub struct InputOptions {
    /// Refuse images with more pixels than this (checked before decoding).
    #[arg(long, value_name = "N", default_value_t = io::DEFAULT_MAX_PIXELS)]
    pub max_pixels: u64,
}

impl InputOptions {
    /// Read `arg` (a path, or `-` for standard input).
    pub fn read(&self, arg: &str) -> anyhow::Result<DynamicImage> {
        Ok(io::read_image(
            &Location::parse(arg),
            ReadOptions {
                max_pixels: self.max_pixels,
            },
        )?)
    }
}

/// Options for writing the output image.
#[derive(Debug, Clone, Args)]
pub struct OutputOptions {
    /// Output format, overriding the extension (needed for `-`, standard output; default png).
    #[arg(long, value_name = "FORMAT", value_parser = parse_format)]
    pub format: Option<OutputFormat>,
}

impl OutputOptions {
    /// Write `img` to `arg` (a path, or `-` for standard output), reporting any lossy conversion
    /// on standard error.
    pub fn write(&self, img: &DynamicImage, arg: &str) -> anyhow::Result<()> {
        let report = io::write_image(img, &Location::parse(arg), self.format)?;
        for loss in &report.losses {
            eprintln!("toolkit: note: {arg}: {loss}");
        }
        Ok(())
    }
}

fn parse_format(s: &str) -> Result<OutputFormat, String> {
    OutputFormat::from_name(s).ok_or_else(|| {
        format!(
            "unknown format '{s}': expected one of {}",
            OutputFormat::supported_list()
        )
    })
}

/// Print `value` as pretty JSON on standard output.
pub fn print_json(value: &impl serde::Serialize) -> anyhow::Result<()> {
    write_json(&mut std::io::stdout(), value)
}

/// Write `value` as pretty JSON and a newline to `out`.
pub fn write_json(
    out: &mut dyn std::io::Write,
    value: &impl serde::Serialize,
) -> anyhow::Result<()> {
    let text = serde_json::to_string_pretty(value).context("cannot format JSON")?;
    writeln!(out, "{text}").context("cannot write the report")?;
    Ok(())
}

/// Parse `WxH` (for example `640x480`) into a size of at least 1x1.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("invalid size '{s}': expected WxH with positive integers, like 640x480");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if w == 0 || h == 0 {
        return Err(bad());
    }
    Ok((w, h))
}

/// A `WxH` size argument, printed as it is written, so that a library's default size can be a
/// clap default.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Size(pub (u32, u32));

impl std::fmt::Display for Size {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}x{}", self.0.0, self.0.1)
    }
}

/// [`parse_size`] into a [`Size`].
pub fn parse_size_arg(s: &str) -> Result<Size, String> {
    parse_size(s).map(Size)
}
