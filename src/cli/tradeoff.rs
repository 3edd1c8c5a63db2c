//! `toolkit tradeoff KNOB`: what accuracy costs in time, measured by the program itself — a
//! table of each setting's time and error, and with `--plot` the error-vs-time chart.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Subcommand;
use image::DynamicImage;
use toolkit::io::{self, Location};
use toolkit::resample::{FilterStudy, filter_tradeoff};
use toolkit::trace::measure::bvh::bvh_tradeoff;
use toolkit::trace::measure::precision::{far_scene, precision_tradeoff};
use toolkit::trace::measure::samples::{SamplesStudy, samples_tradeoff};
use toolkit::trace::parse::{self, Options};
use toolkit::trace::scene::demo;
use toolkit::tradeoff::{Table, chart};

use super::common::write_json;

/// Arguments of `toolkit tradeoff`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    knob: Knob,
    #[command(flatten)]
    report: Report,
}

/// The knobs measured.
#[derive(Debug, Subcommand)]
enum Knob {
    /// Resampling filters: a zone plate downsized with each, against the ideal low-pass
    /// (aliasing above Nyquist, detail below it) and the area-averaged zone plate.
    Resize(ResizeArgs),
    /// Antialiasing in `toolkit trace`: a scene (the demo by default) rendered with each number
    /// of samples per pixel, against a render with many more.
    Samples(SamplesArgs),
    /// Tracer precision: f32 vs f64 render time and pixel difference (against f64) on the
    /// built-in demo, the given scene files and generated far-from-origin scenes.
    Precision(PrecisionArgs),
    /// BVH vs brute-force closest-hit time per ray as the triangle count grows (icospheres of
    /// 20·4ⁿ triangles), with the log-log slopes.
    Bvh(BvhArgs),
}

/// Arguments of `toolkit tradeoff samples`.
#[derive(Debug, clap::Args)]
struct SamplesArgs {
    /// Scene file; omit for the built-in demo.
    scene: Option<PathBuf>,
    /// Samples per pixel to measure, comma-separated.
    #[arg(long, value_name = "N,N,...", value_delimiter = ',', default_values_t = SamplesStudy::default().counts)]
    counts: Vec<u32>,
    /// Samples per pixel of the reference render.
    #[arg(long, value_name = "N", default_value_t = SamplesStudy::default().reference)]
    reference: u32,
    /// Film width to render at (the height keeps the aspect ratio); 0 keeps the scene's size.
    #[arg(long, value_name = "PIXELS", default_value_t = 160)]
    width: u32,
    /// Timed runs per setting (the median is reported).
    #[arg(long, value_name = "N", default_value_t = SamplesStudy::default().runs)]
    runs: usize,
    /// Render threads (default: all cores).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1024))]
    threads: Option<u32>,
    /// Jitter seed of the measured renders (the reference uses the next one).
    #[arg(long, value_name = "S", default_value_t = 0)]
    seed: u64,
}

/// Arguments of `toolkit tradeoff precision`.
#[derive(Debug, clap::Args)]
struct PrecisionArgs {
    /// Course scene files to measure besides the demo and the generated scenes.
    scenes: Vec<std::path::PathBuf>,
    /// Timed renders per scene and precision (the median is reported).
    #[arg(long, value_name = "N", default_value_t = 3)]
    runs: usize,
}

/// Arguments of `toolkit tradeoff bvh`.
#[derive(Debug, clap::Args)]
struct BvhArgs {
    /// Largest mesh, in triangles (icospheres of 20·4ⁿ up to this).
    #[arg(long, value_name = "N", default_value_t = 1_310_720)]
    max_triangles: usize,
    /// Rays per mesh size.
    #[arg(long, value_name = "N", default_value_t = 2000)]
    rays: usize,
    /// Brute force stops before a size whose rays would take longer than this (seconds).
    #[arg(long, value_name = "S", default_value_t = 20.0)]
    brute_limit: f64,
}

/// Arguments of `toolkit tradeoff resize`.
#[derive(Debug, clap::Args)]
struct ResizeArgs {
    /// Side of the source zone plate in pixels.
    #[arg(long, value_name = "N", default_value_t = FilterStudy::default().size)]
    size: u32,
    /// How many times smaller the output is.
    #[arg(long, value_name = "K", default_value_t = FilterStudy::default().factor)]
    factor: u32,
    /// Timed runs per setting (the median is reported).
    #[arg(long, value_name = "N", default_value_t = FilterStudy::default().runs)]
    runs: usize,
}

/// How the table is reported.
#[derive(Debug, clap::Args)]
struct Report {
    /// Print the table as JSON instead of text.
    #[arg(long, global = true)]
    json: bool,
    /// Also draw the error-vs-time chart as a PNG (`-` for standard output).
    #[arg(long, value_name = "PNG", global = true)]
    plot: Option<String>,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let table = match args.knob {
        Knob::Resize(a) => filter_tradeoff(&FilterStudy {
            size: a.size,
            factor: a.factor,
            runs: a.runs,
        })?,
        Knob::Samples(a) => {
            let (scene, name) = match &a.scene {
                None => (demo::scene(), "the demo scene".to_string()),
                Some(path) => {
                    let parsed = parse::read_scene(path, Options::default())?;
                    for w in &parsed.warnings {
                        eprintln!("toolkit: warning: {w}");
                    }
                    (parsed.scene, path.display().to_string())
                }
            };
            samples_tradeoff(
                &scene,
                &name,
                &SamplesStudy {
                    counts: a.counts,
                    reference: a.reference,
                    runs: a.runs,
                    width: (a.width > 0).then_some(a.width),
                    threads: a.threads.map(|t| t as usize),
                    seed: a.seed,
                },
            )?
        }
        Knob::Precision(a) => {
            let mut scenes = vec![("demo".to_string(), demo::scene())];
            for path in &a.scenes {
                let parsed = parse::read_scene(path, parse::Options::default())?;
                let name = path.file_name().map_or_else(
                    || path.display().to_string(),
                    |n| n.to_string_lossy().into_owned(),
                );
                scenes.push((name, parsed.scene));
            }
            for offset in [0.0, 1e3, 1e5] {
                scenes.push((format!("far@{offset:e}"), far_scene(offset)));
            }
            precision_tradeoff(&scenes, a.runs)?
        }
        Knob::Bvh(a) => bvh_tradeoff(a.max_triangles, a.rays.max(1), a.brute_limit),
    };
    report(&table, &args.report)?;
    Ok(ExitCode::SUCCESS)
}

/// Prints `table` (to standard error when the chart goes to standard output) and draws it.
fn report(table: &Table, report: &Report) -> anyhow::Result<()> {
    let plot = report.plot.as_deref().map(Location::parse);
    let mut out: Box<dyn Write> = match plot {
        Some(Location::Std) => Box::new(std::io::stderr()),
        _ => Box::new(std::io::stdout()),
    };
    if report.json {
        write_json(&mut out, &table.json())?;
    } else {
        let front: Vec<&str> = table
            .frontier()
            .iter()
            .map(|r| r.setting.as_str())
            .collect();
        let charted = &table.measures[table.charted].name;
        let text = format!(
            "{}\nfrontier ({charted} vs time, fastest first): {}\n",
            table.text(),
            front.join(", ")
        );
        out.write_all(text.as_bytes())
            .context("cannot write the table")?;
    }
    if let Some(location) = plot {
        io::write_image(&DynamicImage::ImageRgb8(chart(table)), &location, None)?;
    }
    Ok(())
}
