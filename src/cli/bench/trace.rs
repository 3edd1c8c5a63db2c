//! `toolkit bench trace`: closest-hit rays per second on a scene's 1920x1080 primary rays at
//! each thread count, the BVH's build time and bytes per triangle, and with `--shade` the whole
//! shaded render's samples per second; `--write-rays DIR` saves the rays, the mesh and the camera
//! so `benches/peers/trace.py` can cast the same rays through Embree and render the same mesh
//! with Mitsuba.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use toolkit::io::{ImageSize, write_atomically};
use toolkit::trace::measure::bench::{BenchOptions, bench_trace};
use toolkit::trace::measure::throughput::{self, Casting, RayF32};
use toolkit::trace::parse::{self, Options};
use toolkit::trace::precision::Precision;
use toolkit::trace::scene::{FilmSize, Scene};

use super::super::common::print_json;
use super::super::trace::PrecisionArg;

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

/// `WxH` with sides of at most 16384 pixels.
fn parse_size(s: &str) -> Result<FilmSize, String> {
    let size: ImageSize = s.parse().map_err(|e| format!("{e}"))?;
    for side in [size.width, size.height] {
        if side > 16384 {
            return Err(format!(
                "expected a side of 1 to 16384 pixels, found {side} in `{s}`"
            ));
        }
    }
    Ok(FilmSize {
        width: size.width,
        height: size.height,
    })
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
    let precision = Precision::from(args.precision);
    let opts = BenchOptions {
        threads: args.threads.clone(),
        warmup: args.warmup,
        repeat: args.repeat,
        shade: args.shade,
        direct_only: args.direct_only,
        casting: if args.single_rays {
            Casting::Single
        } else {
            Casting::Packets
        },
        precision,
    };
    opts.validate()?;
    let rays = throughput::primary_rays(&scene)?;
    if let Some(dir) = &args.write_rays {
        write_peer_files(dir, &scene, &rays)?;
    }
    let report = bench_trace(&scene, &rays, &opts)?;
    let (rows, summary) = (&report.rows, report.summary);
    let triangles = report.primitives;
    let json = serde_json::json!({
        "job": "trace",
        "input": name,
        "width": scene.film.width,
        "height": scene.film.height,
        "precision": format!("{precision:?}").to_lowercase(),
        "direct_only": args.direct_only,
        "casting": if args.single_rays { "single" } else { "packets" },
        "triangles": triangles,
        "rays": rays.len(),
        "hits": summary.hits,
        "mean_hit_t": summary.t_sum / summary.hits.max(1) as f64,
        "bvh_nodes": report.bvh_nodes,
        "bvh_build_ms": rows[0].bvh_build_ms,
        "bvh_build_ns_per_triangle": rows[0].bvh_build_ms * 1e6 / triangles.max(1) as f64,
        "bvh_build_threads": rows[0].threads,
        "bvh_bytes_per_triangle": report.bvh_bytes as f64 / triangles.max(1) as f64,
        "rows": rows,
    });
    if args.json {
        print_json(&json)?;
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "{name}: {triangles} triangles, {}x{} primary rays, {} hit (mean t {:.4}); BVH {} nodes, \
         {:.1} bytes/triangle",
        scene.film.width,
        scene.film.height,
        summary.hits,
        json["mean_hit_t"].as_f64().unwrap_or(0.0),
        report.bvh_nodes,
        json["bvh_bytes_per_triangle"].as_f64().unwrap_or(0.0),
    );
    for r in rows {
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

/// The rays, the triangle mesh and the camera and lights, for the peer script.
fn write_peer_files(dir: &Path, scene: &Scene, rays: &[RayF32]) -> anyhow::Result<()> {
    let files = throughput::peer_files(scene, rays).map_err(|spheres| {
        anyhow::anyhow!(
            "--write-rays: the peers get a triangle mesh, but the scene has {spheres} spheres"
        )
    })?;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    for (file, bytes) in files {
        write_atomically(&dir.join(file), &bytes)?;
    }
    Ok(())
}
