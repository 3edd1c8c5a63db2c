//! `toolkit trace [SCENE]`: render a course scene file, or the built-in demo scene.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use toolkit::io::{self, Location, OutputFormat};
use toolkit::trace::camera::sampling::{MAX_SAMPLES, Sampling};
use toolkit::trace::film::part::{self, Placement};
use toolkit::trace::film::region::Region;
use toolkit::trace::film::tiling::TileSpec;
use toolkit::trace::parse::{self, Options, Position};
use toolkit::trace::precision::Precision;
use toolkit::trace::render::{self, RenderError, RenderOptions, Rendered};
use toolkit::trace::{plan::Plan, scene::Scene, scene::demo};

/// Arguments of `toolkit trace`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Without SCENE, renders the built-in demo scene to trace.png.\n\
Scene files: the course format, 2017 (`sphere x y z r`) or colon (`sphere: x y z r`) syntax.\n\
The output format follows the extension; .exr and .hdr keep unclamped linear values.\n\
--tile and --crop write a PNG part file that records where it belongs; `toolkit merge` joins\n\
parts into the image a single render makes, byte for byte."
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
    /// Samples per pixel: 1 is the pixel centre (as the course renders); more antialias, jittered
    /// in a stratified grid and averaged in linear light.
    #[arg(long, value_name = "N", default_value_t = 1,
          value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_SAMPLES)))]
    samples: u32,
    /// Seed of the sample jitter; a pixel's samples depend only on it, the pixel and N.
    #[arg(long, value_name = "S", default_value_t = 0)]
    seed: u64,
    /// Render only tile K of N (0-based; bands of rows) as a part file for `toolkit merge`.
    /// K and N may be `env`: K from TOOLKIT_TILE_INDEX, JOB_COMPLETION_INDEX or
    /// SLURM_ARRAY_TASK_ID, N from TOOLKIT_TILE_COUNT or SLURM_ARRAY_TASK_COUNT.
    #[arg(long, value_name = "K/N", conflicts_with = "crop")]
    tile: Option<TileSpec>,
    /// Render only the rectangle x0,y0,x1,y1 (pixels, x1 and y1 exclusive) as a part file.
    #[arg(long, value_name = "X0,Y0,X1,Y1")]
    crop: Option<String>,
    /// Floating-point type of the geometry: f32 (fast, the default) or f64 (for scenes whose
    /// detail is far smaller than their extent; `toolkit tradeoff precision` measures both).
    #[arg(long, value_enum, default_value_t = PrecisionArg::F32)]
    precision: PrecisionArg,
    /// Most pixels the image (or the --tile/--crop part) may have; checked before rendering.
    #[arg(long, value_name = "N", default_value_t = io::DEFAULT_MAX_PIXELS)]
    max_pixels: u64,
    /// Most memory the BVH may need (by its worst-case bound, checked before it is built), e.g.
    /// 32GiB [default: three quarters of this machine's memory]
    #[arg(long, value_name = "BYTES", value_parser = io::parse_byte_count)]
    max_memory: Option<u64>,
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
    let (scene, bytes, film_at) = load(&args)?;
    let parse_time = start.elapsed();
    let sampling = Sampling::new(args.samples, args.seed)?;
    if args.explain {
        print!("{}", Plan::new(&scene).with_sampling(sampling));
        if !args.stats {
            return Ok(ExitCode::SUCCESS);
        }
    }
    let part = part_region(&args, &scene)?;
    let out = match (&args.output, &part) {
        (Some(out), _) => out.clone(),
        (None, None) => scene.output_path(),
        (None, Some((_, name))) => {
            let full = scene.output_path();
            let stem = full.file_stem().unwrap_or_default().to_string_lossy();
            full.with_file_name(format!("{stem}.{name}.png"))
        }
    };
    if part.is_some() && OutputFormat::from_path(&out) != Some(OutputFormat::Png) {
        anyhow::bail!(
            "{}: part files are PNG (they carry their placement in a tEXt chunk): expected a .png output",
            out.display()
        );
    }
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
            sampling,
            region: part.as_ref().map(|p| p.0),
            precision: args.precision.into(),
            max_pixels: args.max_pixels,
            max_memory: args.max_memory.unwrap_or_else(render::default_max_memory),
            ..RenderOptions::default()
        },
    )
    .map_err(|e| match (&e, &film_at) {
        // The whole film is too large, and its size came from the file: say where.
        (RenderError::TooManyPixels { .. }, Some(at)) if part.is_none() => {
            anyhow::anyhow!("{at}: film_resolution: {e}")
        }
        _ => e.into(),
    })?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let start = Instant::now();
    if let Some((region, _)) = part {
        let full = (scene.film.width, scene.film.height);
        let placement = Placement::new(
            full,
            region,
            sampling,
            args.precision.into(),
            scene_fingerprint(bytes.as_deref()),
        );
        part::write_part(&out, &rendered.film.to_rgb8(), &placement)?;
    } else {
        let img = rendered.film.to_image(format.holds_float());
        let write = io::write_image(&img, &Location::File(out.clone()), Some(format))?;
        for loss in &write.losses {
            eprintln!("toolkit: note: {}: {loss}", out.display());
        }
    }
    let write_time = start.elapsed();
    if args.stats {
        print_stats(&rendered, parse_time, write_time);
    }
    if !args.quiet {
        let r = rendered.region;
        let part = if (r.width(), r.height()) == (scene.film.width, scene.film.height) {
            String::new()
        } else {
            format!(", pixels {r} of {}x{}", scene.film.width, scene.film.height)
        };
        eprintln!(
            "toolkit: wrote {} ({}x{}{part})",
            out.display(),
            r.width(),
            r.height()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The scene file's scene (warnings on stderr) and the bytes it was read from (a part file's
/// fingerprint is taken from them), or the demo (no bytes).
fn load(args: &Args) -> anyhow::Result<(Scene, Option<Vec<u8>>, Option<Position>)> {
    let Some(path) = &args.scene else {
        return Ok((demo::scene(), None, None));
    };
    let bytes = parse::read_bytes(path)?;
    let parsed = parse::parse_bytes(
        &bytes,
        &path.display().to_string(),
        Options {
            strict: args.strict,
        },
    )?;
    for w in &parsed.warnings {
        eprintln!("toolkit: warning: {w}");
    }
    Ok((parsed.scene, Some(bytes), parsed.film_at))
}

/// What identifies the scene in a part file: the scene file's bytes, or the demo.
fn scene_fingerprint(bytes: Option<&[u8]>) -> String {
    match bytes {
        Some(bytes) => part::fingerprint(bytes),
        None => format!("demo-{}", env!("CARGO_PKG_VERSION")),
    }
}

/// The rectangle of a `--tile` or `--crop` render and the name it adds to the default output
/// (`part-K-of-N`, `crop-X0-Y0-X1-Y1`); `None` for a whole render.
fn part_region(args: &Args, scene: &Scene) -> anyhow::Result<Option<(Region, String)>> {
    let (w, h) = (scene.film.width, scene.film.height);
    if let Some(spec) = &args.tile {
        let tile = spec.resolve(|k| std::env::var(k).ok())?;
        let region = Region::tile(tile.index, tile.count, w, h)?;
        if !args.quiet {
            eprintln!(
                "toolkit: tile {}/{} ({}): rows {}..{} of {h}",
                tile.index,
                tile.count,
                tile.origin,
                region.y0(),
                region.y1()
            );
        }
        return Ok(Some((
            region,
            format!("part-{}-of-{}", tile.index, tile.count),
        )));
    }
    let Some(crop) = &args.crop else {
        return Ok(None);
    };
    let region = Region::parse_crop(crop, w, h)?;
    let name = format!("crop-{}", region.to_string().replace(',', "-"));
    Ok(Some((region, name)))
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
