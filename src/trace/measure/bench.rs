//! `toolkit bench trace`'s measurement: at each thread count, the BVH built three times, the
//! closest-hit cast of a fixed batch of rays timed, and optionally the whole shaded render.
//!
//! The numbers are what the peer comparison (`benches/peers/trace.py`) sets beside Embree's and
//! Mitsuba's: wall-clock medians of `repeat` runs after `warmup` untimed ones, and the worker
//! threads' CPU time, which shows when a run waited for a core on a shared machine.

use std::time::Instant;

use serde::Serialize;

use super::throughput::{self, CastSummary, Casting, RayF32};
use crate::timing::{Timing, median, median_cpu_ms, worker_cpu_ms_since, worker_cpu_seconds};
use crate::trace::bvh::Bvh;
use crate::trace::precision::{Precision, Real};
use crate::trace::render::{RenderError, RenderOptions, render};
use crate::trace::scene::Scene;

/// What to measure.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchOptions {
    /// Thread counts, in order (each at least 1; at least one).
    pub threads: Vec<usize>,
    /// Untimed runs before the timed ones.
    pub warmup: usize,
    /// Timed runs per thread count (at least 1).
    pub repeat: usize,
    /// Also time the whole shaded render at one sample per pixel.
    pub shade: bool,
    /// With `shade`: direct lighting only (`max_depth` 0), the work of Mitsuba's `direct`
    /// integrator.
    pub direct_only: bool,
    /// One ray at a time, or 4×4-tile packets.
    pub casting: Casting,
    /// The BVH's float type.
    pub precision: Precision,
}

impl BenchOptions {
    /// Whether the options can be measured: at least one thread count, none 0, and a timed run.
    pub fn validate(&self) -> Result<(), BenchError> {
        if self.threads.is_empty() || self.threads.contains(&0) {
            return Err(BenchError::Threads);
        }
        if self.repeat == 0 {
            return Err(BenchError::Repeat);
        }
        Ok(())
    }
}

/// One thread count's figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThreadRow {
    /// Worker threads.
    pub threads: usize,
    /// Median of three BVH builds on this many threads (the same tree on any).
    pub bvh_build_ms: f64,
    /// The closest-hit cast of the whole batch.
    pub closest_hit: Timing,
    /// Rays per second of the median cast, in millions.
    pub mrays_per_s: f64,
    /// Median CPU milliseconds of the worker threads per timed cast: on a machine shared with
    /// other work, what the cast costs however often it waited for a core.
    pub cpu_ms: Option<f64>,
    /// The shaded render, when asked for.
    pub shade: Option<ShadeRow>,
}

/// The shaded render at one thread count.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShadeRow {
    /// Trace time only (the BVH build is reported apart, as Mitsuba's scene load is).
    pub trace: Timing,
    /// Samples (pixels) per second of the median trace, in millions.
    pub msamples_per_s: f64,
    /// Median CPU milliseconds of the render's worker threads per timed render, less a BVH
    /// build's on as many threads: the trace phase's.
    pub cpu_ms: Option<f64>,
    /// Rays of every kind per sample.
    pub rays_per_sample: f64,
}

/// Everything measured.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchReport {
    /// Per thread count, in the order asked.
    pub rows: Vec<ThreadRow>,
    /// What the last cast found (the same on every thread count).
    pub summary: CastSummary,
    /// Primitives in the BVH.
    pub primitives: usize,
    /// Wide nodes in the BVH.
    pub bvh_nodes: usize,
    /// Bytes the BVH holds.
    pub bvh_bytes: usize,
}

/// Why a measurement could not run.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// No thread counts, or a count of 0.
    #[error("--threads: expected thread counts of at least 1")]
    Threads,
    /// No timed runs.
    #[error("--repeat 0: expected at least 1 run")]
    Repeat,
    /// The thread pool could not start.
    #[error("cannot start {threads} threads: {message}")]
    Pool {
        /// Threads asked for.
        threads: usize,
        /// The reason.
        message: String,
    },
    /// The shaded render failed.
    #[error(transparent)]
    Render(#[from] RenderError),
}

/// Measure `scene` with the batch `rays` (as [`throughput::primary_rays`] makes them).
pub fn bench_trace(
    scene: &Scene,
    rays: &[RayF32],
    opts: &BenchOptions,
) -> Result<BenchReport, BenchError> {
    opts.validate()?;
    match opts.precision {
        Precision::F32 => measure::<f32>(scene, rays, opts),
        Precision::F64 => measure::<f64>(scene, rays, opts),
    }
}

fn measure<R: Real>(
    scene: &Scene,
    rays: &[RayF32],
    opts: &BenchOptions,
) -> Result<BenchReport, BenchError> {
    let mut last_bvh = None;
    let mut summary = CastSummary::default();
    let mut rows = Vec::new();
    let width = scene.film.width as usize;
    for &threads in &opts.threads {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| BenchError::Pool {
                threads,
                message: e.to_string(),
            })?;
        // Build time on this pool: the median of three builds, and their CPU time. The last
        // build is the one cast against (the tree is the same on any pool).
        let (mut build_ms, mut build_cpu, mut built) = (Vec::new(), Vec::new(), None);
        for _ in 0..3 {
            let (start, before) = (Instant::now(), worker_cpu_seconds());
            built = Some(pool.install(|| Bvh::<R>::build(scene)));
            build_ms.push(start.elapsed().as_secs_f64() * 1e3);
            build_cpu.push(worker_cpu_ms_since(before));
        }
        build_ms.sort_by(f64::total_cmp);
        let bvh = built.expect("three builds");
        let mut cpu = Vec::new();
        let (closest_hit, s) = Timing::measure(
            opts.warmup,
            opts.repeat,
            &mut (),
            |_| (),
            |_| {
                let before = worker_cpu_seconds();
                let s = pool.install(|| throughput::cast(&bvh, rays, width, opts.casting));
                cpu.push(worker_cpu_ms_since(before));
                Ok::<_, BenchError>(s)
            },
        )?;
        summary = s;
        let shade = if opts.shade {
            Some(shade_row(scene, opts, threads, median_cpu_ms(&build_cpu))?)
        } else {
            None
        };
        rows.push(ThreadRow {
            threads,
            bvh_build_ms: median(&build_ms),
            mrays_per_s: rays.len() as f64 / closest_hit.median_ms / 1e3,
            cpu_ms: median_cpu_ms(&cpu[opts.warmup..]),
            closest_hit,
            shade,
        });
        last_bvh = Some(bvh);
    }
    let bvh = last_bvh.expect("at least one thread count");
    Ok(BenchReport {
        rows,
        summary,
        primitives: bvh.primitive_count(),
        bvh_nodes: bvh.node_count(),
        bvh_bytes: bvh.memory_bytes(),
    })
}

/// The whole render at one sample per pixel, timed by the renderer's own trace phase. The
/// render builds its BVH on its worker threads, so `build_cpu_ms` (a build's CPU time on this
/// many threads) is taken off each render's CPU time to leave the trace phase's.
fn shade_row(
    scene: &Scene,
    opts: &BenchOptions,
    threads: usize,
    build_cpu_ms: Option<f64>,
) -> Result<ShadeRow, BenchError> {
    let direct;
    let scene = if opts.direct_only {
        direct = Scene {
            max_depth: 0,
            ..scene.clone()
        };
        &direct
    } else {
        scene
    };
    let render_opts = RenderOptions {
        threads: Some(threads),
        precision: opts.precision,
        ..RenderOptions::default()
    };
    let mut samples_ms = Vec::new();
    let mut cpu = Vec::new();
    let mut rays = 0;
    for run in 0..opts.warmup + opts.repeat {
        let before = worker_cpu_seconds();
        let r = render(scene, &render_opts)?;
        if run >= opts.warmup {
            samples_ms.push(r.timings.trace.as_secs_f64() * 1e3);
            cpu.push(
                worker_cpu_ms_since(before)
                    .zip(build_cpu_ms)
                    .map(|(c, b)| c - b),
            );
        }
        rays = r.counts.total();
    }
    let pixels = f64::from(scene.film.width) * f64::from(scene.film.height);
    let trace = Timing::from_samples(samples_ms);
    Ok(ShadeRow {
        msamples_per_s: pixels / trace.median_ms / 1e3,
        rays_per_sample: rays as f64 / pixels,
        cpu_ms: median_cpu_ms(&cpu),
        trace,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::measure::throughput::{icosphere_scene, primary_rays};
    use crate::trace::scene::FilmSize;

    #[test]
    fn a_row_per_thread_count_with_the_batch_s_hits() {
        let scene = icosphere_scene(
            2,
            FilmSize {
                width: 64,
                height: 36,
            },
        );
        let rays = primary_rays(&scene).unwrap();
        let opts = BenchOptions {
            threads: vec![1, 2],
            warmup: 0,
            repeat: 2,
            shade: true,
            direct_only: true,
            casting: Casting::Packets,
            precision: Precision::F32,
        };
        let report = bench_trace(&scene, &rays, &opts).unwrap();
        assert_eq!(report.rows.len(), 2);
        assert_eq!(report.primitives, 20 * 16);
        // The same hits one ray at a time.
        let single = bench_trace(
            &scene,
            &rays,
            &BenchOptions {
                casting: Casting::Single,
                shade: false,
                ..opts.clone()
            },
        )
        .unwrap();
        assert_eq!(single.summary.hits, report.summary.hits);
        assert!(report.summary.hits > 0 && report.summary.hits < rays.len() as u64);
        for row in &report.rows {
            assert_eq!(row.closest_hit.samples_ms.len(), 2);
            // Direct lighting under one directional light: a primary ray per pixel, and a
            // shadow ray from each hit that faces the light (at most one per hit).
            let shade = row.shade.as_ref().unwrap();
            let pixels = (64 * 36) as f64;
            let most = (pixels + report.summary.hits as f64) / pixels;
            assert!(
                shade.rays_per_sample > 1.0 && shade.rays_per_sample <= most,
                "{} rays per sample, at most {most}",
                shade.rays_per_sample
            );
        }
        for bad in [
            BenchOptions {
                threads: vec![],
                ..opts.clone()
            },
            BenchOptions {
                threads: vec![1, 0],
                ..opts.clone()
            },
        ] {
            assert!(matches!(
                bench_trace(&scene, &rays, &bad),
                Err(BenchError::Threads)
            ));
        }
        assert!(matches!(
            bench_trace(&scene, &rays, &BenchOptions { repeat: 0, ..opts }),
            Err(BenchError::Repeat)
        ));
    }
}
