//! `toolkit trace [SCENE]`: render a course scene file, or the built-in demo scene.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use toolkit::io::{self, Location, OutputFormat};
use toolkit::trace::parse::{self, Options};
use toolkit::trace::real::Precision;
use toolkit::trace::render::{self, RenderOptions, Rendered};
use toolkit::trace::{demo, plan::Plan, scene::Scene};

/// Arguments of `toolkit trace`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Without SCENE, renders the built-in demo scene to trace.png.\n\
Scene files: the course format, 2017 (`sphere x y z r`) or colon (`sphere: x y z r`) syntax.\n\
The output format follows the extension; .exr and .hdr keep unclamped linear values."
)]
pub struct Args {
    /// Scene file (.scn or .txt); omit for the built-in demo.
    scene: Option<PathBuf>,
    /// Output image, overriding the scene's output_image.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Render threads (default: all cores).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1024))]
    threads: Option<u32>,
    /// No progress bar and no "wrote" line.
    #[arg(short, long)]
    quiet: bool,
    /// Print the plan (the effects the scene calls for); render only if --stats is also given.
    #[arg(long)]
    explain: bool,
    /// Print rays cast by kind, intersection tests and the time of each phase.
    #[arg(long)]
    stats: bool,
    /// Make every scene-file warning (unknown command, extra arguments, ...) an error.
    #[arg(long)]
    strict: bool,
    /// Floating-point type of the geometry: f32 (fast, the default) or f64 (for scenes whose
    /// detail is far smaller than their extent; `toolkit tradeoff precision` measures both).
    #[arg(long, value_enum, default_value_t = PrecisionArg::F32)]
    precision: PrecisionArg,
}

/// `--precision` values.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum PrecisionArg {
    /// Single precision.
    F32,
    /// Double precision.
    F64,
}

impl From<PrecisionArg> for Precision {
    fn from(p: PrecisionArg) -> Precision {
        match p {
            PrecisionArg::F32 => Precision::F32,
            PrecisionArg::F64 => Precision::F64,
        }
    }
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let start = Instant::now();
    let scene = load(&args)?;
    let parse_time = start.elapsed();
    if args.explain {
        print!("{}", Plan::new(&scene));
        if !args.stats {
            return Ok(ExitCode::SUCCESS);
        }
    }
    let out = args.output.clone().unwrap_or_else(|| scene.output_path());
    let format = OutputFormat::from_path(&out).with_context(|| {
        format!(
            "{}: cannot tell the image format from the extension (expected one of {})",
            out.display(),
            OutputFormat::supported_list()
        )
    })?;
    let bar = progress_bar(args.quiet);
    let report = |done: u64, total: u64| {
        if let Some(bar) = &bar {
            bar.set_length(total);
            bar.set_position(done);
        }
    };
    let rendered = render::render(
        &scene,
        &RenderOptions {
            threads: args.threads.map(|t| t as usize),
            progress: bar.as_ref().map(|_| &report as &(dyn Fn(u64, u64) + Sync)),
            precision: args.precision.into(),
        },
    )?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let start = Instant::now();
    let img = rendered.film.to_image(format.holds_float());
    let write = io::write_image(&img, &Location::File(out.clone()), Some(format))?;
    let write_time = start.elapsed();
    for loss in &write.losses {
        eprintln!("toolkit: note: {}: {loss}", out.display());
    }
    if args.stats {
        print_stats(&rendered, parse_time, write_time);
    }
    if !args.quiet {
        eprintln!(
            "toolkit: wrote {} ({}x{})",
            out.display(),
            scene.film.width,
            scene.film.height
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The scene file's scene (warnings on stderr), or the demo.
fn load(args: &Args) -> anyhow::Result<Scene> {
    let Some(path) = &args.scene else {
        return Ok(demo::scene());
    };
    let parsed = parse::read_scene(
        path,
        Options {
            strict: args.strict,
        },
    )?;
    for w in &parsed.warnings {
        eprintln!("toolkit: warning: {w}");
    }
    Ok(parsed.scene)
}

/// A progress bar on stderr when it is a terminal and not silenced.
fn progress_bar(quiet: bool) -> Option<ProgressBar> {
    if quiet || !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {percent:>3}% {pos}/{len} pixels, {eta} left")
            .expect("valid template"),
    );
    Some(bar)
}

fn print_stats(r: &Rendered, parse: Duration, write: Duration) {
    let c = &r.counts;
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let trace_s = r.timings.trace.as_secs_f64();
    println!("rays:");
    println!("  primary     {:>12}", c.primary);
    println!("  shadow      {:>12}", c.shadow);
    println!("  reflection  {:>12}", c.reflection);
    println!("  refraction  {:>12}", c.refraction);
    println!("  total       {:>12}", c.total());
    println!("intersection tests:");
    println!("  primitives  {:>12}", c.traversal.primitive_tests);
    println!("  BVH nodes   {:>12}", c.traversal.node_tests);
    let (nodes, prims, skipped) = r.bvh_size;
    println!("bvh: {nodes} nodes over {prims} primitives ({skipped} zero-area triangles left out)");
    let per = |v: f64| v / prims.max(1) as f64;
    println!(
        "bvh memory: {:.1} MiB, {:.0} bytes per primitive; build {:.0} ns per primitive",
        r.bvh_bytes as f64 / (1 << 20) as f64,
        per(r.bvh_bytes as f64),
        per(r.timings.bvh.as_secs_f64() * 1e9)
    );
    println!("time (ms):");
    println!("  parse       {:>10.2}", ms(parse));
    println!("  plan        {:>10.2}", ms(r.timings.plan));
    println!("  bvh build   {:>10.2}", ms(r.timings.bvh));
    println!("  trace       {:>10.2}", ms(r.timings.trace));
    println!("  write       {:>10.2}", ms(write));
    if trace_s > 0.0 {
        println!(
            "throughput: {:.2} Mrays/s",
            c.total() as f64 / trace_s / 1e6
        );
    }
}
