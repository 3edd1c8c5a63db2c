//! `toolkit bench trace`: closest-hit rays per second on a scene's 1920x1080 primary rays at
//! each thread count, the BVH's build time and bytes per triangle, and with `--shade` the whole
//! shaded render's samples per second; `--write-rays DIR` saves the rays, the mesh and the camera
//! so `benches/peers/trace.py` can cast the same rays through Embree and render the same mesh
//! with Mitsuba.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use toolkit::io::write_atomically;
use toolkit::trace::bvh::Bvh;
use toolkit::trace::measure::throughput::{self, CastSummary, Casting, RayF32};
use toolkit::trace::parse::{self, Options};
use toolkit::trace::precision::{Precision, Real};
use toolkit::trace::render::{RenderOptions, render};
use toolkit::trace::scene::{FilmSize, Light, Scene};

use super::super::common::print_json;
use super::super::trace::PrecisionArg;
use super::{Timing, median, pool};

/// Arguments of `toolkit bench trace`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Either a scene file (its camera and lights; its film size is replaced by \
--size) or --icosphere N (a generated unit icosphere of 20·4^N triangles: N = 8 is 1 310 720).\n\
Rays per second count closest-hit queries of the primary rays only (no shading); --shade adds \
the whole render (primary, shadow and any secondary rays, film) in samples (pixels) per second."
)]
pub struct TraceArgs {
    /// Scene file (.scn or .txt).
    #[arg(required_unless_present = "icosphere", conflicts_with = "icosphere")]
    scene: Option<PathBuf>,
    /// Use a generated icosphere of 20·4^N triangles instead of a scene file.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(0..=9))]
    icosphere: Option<u32>,
    /// Image size, replacing the scene's film_resolution.
    #[arg(long, value_name = "WxH", default_value = "1920x1080", value_parser = parse_size)]
    size: FilmSize,
    /// Thread counts to measure, in order.
    #[arg(
        long,
        value_name = "T,...",
        value_delimiter = ',',
        default_value = "1,2"
    )]
    threads: Vec<usize>,
    /// Timed runs per thread count (the median is reported).
    #[arg(long, value_name = "N", default_value_t = 5)]
    repeat: usize,
    /// Untimed runs first.
    #[arg(long, value_name = "N", default_value_t = 1)]
    warmup: usize,
    /// Also time the whole shaded render (1 sample per pixel) at each thread count.
    #[arg(long)]
    shade: bool,
    /// With --shade: direct lighting only (max_depth 0, no mirror or refraction rays), the work
    /// of Mitsuba's `direct` integrator that benches/peers/trace.py compares with.
    #[arg(long, requires = "shade")]
    direct_only: bool,
    /// Cast the closest-hit batch one ray at a time instead of in 4x4-tile packets (the same
    /// hits; for comparing the two traversals).
    #[arg(long)]
    single_rays: bool,
    /// Floating-point type of the BVH and the intersections.
    #[arg(long, value_enum, default_value_t = PrecisionArg::F32)]
    precision: PrecisionArg,
    /// Write rays.npy (N x 6 f32: origin, direction), vertices.npy (f32), faces.npy (i32) and
    /// camera.json into DIR for benches/peers/trace.py.
    #[arg(long, value_name = "DIR")]
    write_rays: Option<PathBuf>,
    /// Print the result as JSON.
    #[arg(long)]
    json: bool,
}

fn parse_size(s: &str) -> Result<FilmSize, String> {
    let (w, h) = s
        .split_once('x')
        .ok_or_else(|| format!("expected WIDTHxHEIGHT (like 1920x1080), found `{s}`"))?;
    let side = |v: &str| match v.parse::<u32>() {
        Ok(n) if (1..=16384).contains(&n) => Ok(n),
        _ => Err(format!(
            "expected a side of 1 to 16384 pixels, found `{v}` in `{s}`"
        )),
    };
    Ok(FilmSize {
        width: side(w)?,
        height: side(h)?,
    })
}

/// One thread count's figures.
#[derive(Debug, serde::Serialize)]
struct ThreadRow {
    threads: usize,
    /// Median of three BVH builds on this many threads (the same tree on any).
    bvh_build_ms: f64,
    closest_hit: Timing,
    mrays_per_s: f64,
    /// Median CPU milliseconds of the worker threads per timed cast: on a machine shared with
    /// other work, what the cast costs however often it waited for a core.
    cpu_ms: Option<f64>,
    shade: Option<ShadeRow>,
}

#[derive(Debug, serde::Serialize)]
struct ShadeRow {
    /// Trace time only (the BVH build is reported apart, as Mitsuba's scene load is).
    trace: Timing,
    msamples_per_s: f64,
    /// Median CPU milliseconds of the render's worker threads per timed render, less a BVH
    /// build's on as many threads: the trace phase's.
    cpu_ms: Option<f64>,
    rays_per_sample: f64,
}

/// Run `toolkit bench trace`.
pub fn run(args: TraceArgs) -> anyhow::Result<ExitCode> {
    let (name, mut scene) = match (&args.scene, args.icosphere) {
        (_, Some(n)) => (
            format!("icosphere {n}"),
            throughput::icosphere_scene(n, args.size),
        ),
        (Some(path), None) => {
            let parsed = parse::read_scene(path, Options { strict: false })?;
            (path.display().to_string(), parsed.scene)
        }
        (None, None) => unreachable!("clap requires SCENE or --icosphere"),
    };
    scene.film = args.size;
    scene.validate()?;
    anyhow::ensure!(
        !args.threads.is_empty() && !args.threads.contains(&0),
        "--threads: expected thread counts of at least 1"
    );
    let rays = throughput::primary_rays(&scene)?;
    if let Some(dir) = &args.write_rays {
        write_peer_files(dir, &scene, &rays)?;
    }
    match Precision::from(args.precision) {
        Precision::F32 => measure::<f32>(&args, &name, &scene, &rays),
        Precision::F64 => measure::<f64>(&args, &name, &scene, &rays),
    }
}

fn measure<R: Real>(
    args: &TraceArgs,
    name: &str,
    scene: &Scene,
    rays: &[RayF32],
) -> anyhow::Result<ExitCode> {
    let mut last_bvh = None;
    let mut summary = CastSummary::default();
    let mut rows = Vec::new();
    let width = scene.film.width as usize;
    let casting = if args.single_rays {
        Casting::Single
    } else {
        Casting::Packets
    };
    for &threads in &args.threads {
        let pool = pool(Some(threads))?;
        // Build time on this pool: the median of three builds, and their CPU time. The last
        // build is the one cast against (the tree is the same on any pool).
        let (mut build_ms, mut build_cpu, mut built) = (Vec::new(), Vec::new(), None);
        for _ in 0..3 {
            let (start, before) = (Instant::now(), process_cpu_s());
            built = Some(pool.install(|| Bvh::<R>::build(scene)));
            build_ms.push(start.elapsed().as_secs_f64() * 1e3);
            build_cpu.push(cpu_ms_since(before));
        }
        build_ms.sort_by(f64::total_cmp);
        let bvh = built.expect("three builds");
        let mut cpu = Vec::new();
        let (closest_hit, s) = Timing::measure(
            args.warmup,
            args.repeat,
            &mut (),
            |_| (),
            |_| {
                let before = process_cpu_s();
                let s = pool.install(|| throughput::cast(&bvh, rays, width, casting));
                cpu.push(cpu_ms_since(before));
                Ok(s)
            },
        )?;
        summary = s;
        let shade = if args.shade {
            Some(shade_row(args, scene, threads, median_cpu(&build_cpu))?)
        } else {
            None
        };
        rows.push(ThreadRow {
            threads,
            bvh_build_ms: median(&build_ms),
            mrays_per_s: rays.len() as f64 / closest_hit.median_ms / 1e3,
            cpu_ms: median_cpu(&cpu[args.warmup..]),
            closest_hit,
            shade,
        });
        last_bvh = Some(bvh);
    }
    let bvh = last_bvh.context("--threads: expected at least one thread count")?;
    let triangles = bvh.primitive_count();
    let report = serde_json::json!({
        "job": "trace",
        "input": name,
        "width": scene.film.width,
        "height": scene.film.height,
        "precision": format!("{:?}", Precision::from(args.precision)).to_lowercase(),
        "direct_only": args.direct_only,
        "casting": if args.single_rays { "single" } else { "packets" },
        "triangles": triangles,
        "rays": rays.len(),
        "hits": summary.hits,
        "mean_hit_t": summary.t_sum / summary.hits.max(1) as f64,
        "bvh_nodes": bvh.node_count(),
        "bvh_build_ms": rows[0].bvh_build_ms,
        "bvh_build_ns_per_triangle": rows[0].bvh_build_ms * 1e6 / triangles.max(1) as f64,
        "bvh_build_threads": rows[0].threads,
        "bvh_bytes_per_triangle": bvh.memory_bytes() as f64 / triangles.max(1) as f64,
        "rows": rows,
    });
    if args.json {
        print_json(&report)?;
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "{name}: {triangles} triangles, {}x{} primary rays, {} hit (mean t {:.4}); BVH {} nodes, \
         {:.1} bytes/triangle",
        scene.film.width,
        scene.film.height,
        summary.hits,
        report["mean_hit_t"].as_f64().unwrap_or(0.0),
        bvh.node_count(),
        report["bvh_bytes_per_triangle"].as_f64().unwrap_or(0.0),
    );
    for r in &rows {
        print!(
            "  threads {}: BVH build {:.1} ms ({:.0} ns/triangle); closest hit {:.2} Mrays/s \
             (median {:.1} ms of {})",
            r.threads,
            r.bvh_build_ms,
            r.bvh_build_ms * 1e6 / triangles.max(1) as f64,
            r.mrays_per_s,
            r.closest_hit.median_ms,
            args.repeat
        );
        if let Some(s) = &r.shade {
            print!(
                "; shaded {:.2} M samples/s (trace {:.1} ms, {:.2} rays/sample)",
                s.msamples_per_s, s.trace.median_ms, s.rays_per_sample
            );
        }
        println!();
    }
    Ok(ExitCode::SUCCESS)
}

/// The whole render at one sample per pixel, timed by the renderer's own trace phase. The
/// render builds its BVH on its worker threads, so `build_cpu_ms` (a build's CPU time on this
/// many threads) is taken off each render's CPU time to leave the trace phase's.
fn shade_row(
    args: &TraceArgs,
    scene: &Scene,
    threads: usize,
    build_cpu_ms: Option<f64>,
) -> anyhow::Result<ShadeRow> {
    let direct;
    let scene = if args.direct_only {
        direct = Scene {
            max_depth: 0,
            ..scene.clone()
        };
        &direct
    } else {
        scene
    };
    let opts = RenderOptions {
        threads: Some(threads),
        precision: args.precision.into(),
        ..RenderOptions::default()
    };
    let mut samples_ms = Vec::new();
    let mut cpu = Vec::new();
    let mut rays = 0;
    for run in 0..args.warmup + args.repeat {
        let before = process_cpu_s();
        let r = render(scene, &opts)?;
        if run >= args.warmup {
            samples_ms.push(r.timings.trace.as_secs_f64() * 1e3);
            cpu.push(cpu_ms_since(before).zip(build_cpu_ms).map(|(c, b)| c - b));
        }
        rays = r.counts.total();
    }
    let mut sorted = samples_ms.clone();
    sorted.sort_by(f64::total_cmp);
    let pixels = f64::from(scene.film.width) * f64::from(scene.film.height);
    let trace = Timing {
        median_ms: median(&sorted),
        min_ms: sorted[0],
        max_ms: sorted[sorted.len() - 1],
        samples_ms,
    };
    Ok(ShadeRow {
        msamples_per_s: pixels / trace.median_ms / 1e3,
        rays_per_sample: rays as f64 / pixels,
        cpu_ms: median_cpu(&cpu),
        trace,
    })
}

/// CPU seconds the worker threads have used, user and system: the process's (every thread,
/// exited ones too) less the calling thread's, which only waits for the pool. From Linux's
/// `/proc` in its fixed 100 Hz ticks; `None` where there is no such file.
fn process_cpu_s() -> Option<f64> {
    Some(cpu_s("/proc/self/stat")? - cpu_s("/proc/thread-self/stat")?)
}

/// utime + stime of a `/proc` `stat` file, in seconds.
fn cpu_s(path: &str) -> Option<f64> {
    let stat = std::fs::read_to_string(path).ok()?;
    // After the parenthesised command name come field 3 (state) onward: utime is field 14,
    // stime field 15.
    let fields: Vec<&str> = stat
        .get(stat.rfind(')')? + 1..)?
        .split_whitespace()
        .collect();
    let ticks = |i: usize| fields.get(i)?.parse::<u64>().ok();
    Some((ticks(11)? + ticks(12)?) as f64 / 100.0)
}

/// CPU milliseconds since `before` (from [`process_cpu_s`]).
fn cpu_ms_since(before: Option<f64>) -> Option<f64> {
    Some((process_cpu_s()? - before?) * 1e3)
}

/// The median of per-run CPU times, when every run had one.
fn median_cpu(runs: &[Option<f64>]) -> Option<f64> {
    let mut ms: Vec<f64> = runs.iter().copied().collect::<Option<_>>()?;
    ms.sort_by(f64::total_cmp);
    (!ms.is_empty()).then(|| median(&ms))
}

/// The rays, the triangle mesh and the camera and lights, for the peer script.
fn write_peer_files(dir: &Path, scene: &Scene, rays: &[RayF32]) -> anyhow::Result<()> {
    anyhow::ensure!(
        scene.spheres.is_empty(),
        "--write-rays: the peers get a triangle mesh, but the scene has {} spheres",
        scene.spheres.len()
    );
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let write = |file: &str, bytes: Vec<u8>| -> anyhow::Result<()> {
        Ok(write_atomically(&dir.join(file), &bytes)?)
    };
    write(
        "rays.npy",
        throughput::npy(
            "<f4",
            &[rays.len(), 6],
            &throughput::f32_bytes(rays.iter().flatten().copied()),
        ),
    )?;
    let verts = scene.vertices.iter().flat_map(|v| v.as_vec3().to_array());
    write(
        "vertices.npy",
        throughput::npy(
            "<f4",
            &[scene.vertices.len(), 3],
            &throughput::f32_bytes(verts),
        ),
    )?;
    let faces: Vec<u8> = scene
        .triangles
        .iter()
        .flat_map(|t| t.vertices)
        .flat_map(|i| (i as i32).to_le_bytes())
        .collect();
    write(
        "faces.npy",
        throughput::npy("<i4", &[scene.triangles.len(), 3], &faces),
    )?;
    let c = &scene.camera;
    let directional: Vec<_> = scene
        .lights
        .iter()
        .filter_map(|l| match l {
            Light::Directional { color, direction } => Some(serde_json::json!({
                "color": [color.x, color.y, color.z],
                "direction": direction.to_array(),
            })),
            _ => None,
        })
        .collect();
    let camera = serde_json::json!({
        "eye": c.eye.to_array(),
        "target": (c.eye + c.view_dir.normalize()).to_array(),
        "up": c.up.to_array(),
        "fov_y_deg": 2.0 * c.half_angle_deg,
        "width": scene.film.width,
        "height": scene.film.height,
        "directional_lights": directional,
    });
    write("camera.json", serde_json::to_vec_pretty(&camera)?)
}
