//! Rendering: the whole data path from a validated scene to a film, with counts and timings.
//!
//! scene → [`Plan`] → [`Bvh`] → camera → tiles of 16×16 pixels traced in parallel (rayon, on a
//! pool of `threads` when given) → [`Film`]. Each pixel is the mean of its samples
//! ([`Sampling`]: the centre alone by default), whose jitter is seeded per pixel; tiles are
//! independent and counted separately, so the image and the counts are the same for any thread
//! count. A [`Region`] renders only part of the image (the film is then that rectangle, with the
//! camera of the full image), and each of its pixels is the same as in the full render.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use arrayvec::ArrayVec;
use glam::DVec3;
use rayon::prelude::*;

use super::bvh::{Bvh, PACKET};
use super::film::Film;
use super::integrator::{Integrator, PacketScratch};
use super::plan::Plan;
use super::real::{Precision, Real};
use super::region::Region;
use super::sampling::Sampling;
use super::scene::{Rgb, Scene, SceneError};
use super::stats::RayCounts;
use crate::project::{Camera, CameraError};

/// Edge of a square tile, in pixels.
const TILE: u32 = 16;

/// Why a scene cannot be rendered.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The scene is inconsistent.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The camera cannot be built.
    #[error("camera: {0}")]
    Camera(#[from] CameraError),
    /// A region outside the film.
    #[error("region {region} does not fit the {width}x{height} film")]
    Region {
        /// The region asked for.
        region: Region,
        /// Film width.
        width: u32,
        /// Film height.
        height: u32,
    },
    /// The thread pool could not start.
    #[error("cannot start {threads} render threads: {message}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// The pool's error.
        message: String,
    },
}

/// How to render.
#[derive(Default)]
pub struct RenderOptions<'a> {
    /// Worker threads; `None` uses rayon's global pool (all cores).
    pub threads: Option<usize>,
    /// Called from worker threads with (pixels done, pixels total) after each tile.
    pub progress: Option<&'a (dyn Fn(u64, u64) + Sync)>,
    /// Samples per pixel and their seed.
    pub sampling: Sampling,
    /// The part of the image to render; `None` is all of it. It must fit the scene's film.
    pub region: Option<Region>,
    /// The floating-point type of the geometry (BVH, intersections, spawned rays).
    pub precision: Precision,
    /// Trace every ray alone instead of camera rays (and their shadow rays) in 4×4-pixel
    /// packets: the same image and ray counts, for comparing the two.
    pub single_rays: bool,
}

impl std::fmt::Debug for RenderOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RenderOptions")
            .field("threads", &self.threads)
            .field("progress", &self.progress.is_some())
            .field("sampling", &self.sampling)
            .field("region", &self.region)
            .field("precision", &self.precision)
            .field("single_rays", &self.single_rays)
            .finish()
    }
}

/// Time spent per phase.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timings {
    /// Deriving the plan.
    pub plan: Duration,
    /// Building the BVH.
    pub bvh: Duration,
    /// Tracing all tiles.
    pub trace: Duration,
}

/// A finished render.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// The linear image.
    pub film: Film,
    /// Rays by kind and BVH work.
    pub counts: RayCounts,
    /// Phase times.
    pub timings: Timings,
    /// The part of the image the film holds.
    pub region: Region,
    /// The plan that was followed.
    pub plan: Plan,
    /// BVH size: (nodes, primitives, zero-area triangles left out).
    pub bvh_size: (usize, usize, usize),
    /// Bytes of the BVH's nodes and primitives.
    pub bvh_bytes: usize,
}

/// Render `scene` in the precision `opts` asks for.
pub fn render(scene: &Scene, opts: &RenderOptions<'_>) -> Result<Rendered, RenderError> {
    match opts.precision {
        Precision::F32 => render_in::<f32>(scene, opts),
        Precision::F64 => render_in::<f64>(scene, opts),
    }
}

fn render_in<R: Real>(scene: &Scene, opts: &RenderOptions<'_>) -> Result<Rendered, RenderError> {
    scene.validate()?;
    let start = Instant::now();
    let plan = Plan::new(scene).with_sampling(opts.sampling);
    let plan_time = start.elapsed();
    let start = Instant::now();
    let bvh = Bvh::<R>::build(scene);
    let bvh_time = start.elapsed();
    let (w, h) = (scene.film.width, scene.film.height);
    let region = match opts.region {
        Some(r) if r.fits(w, h) => r,
        Some(r) => {
            return Err(RenderError::Region {
                region: r,
                width: w,
                height: h,
            });
        }
        None => Region::full(w, h),
    };
    let c = &scene.camera;
    let camera = Camera::course(c.eye, c.view_dir, c.up, c.half_angle_deg, w, h)?;
    let start = Instant::now();
    let integrator = Integrator {
        plan: &plan,
        bvh: &bvh,
    };
    let trace = || {
        trace_tiles(
            &integrator,
            &camera,
            region,
            opts.sampling,
            opts.progress,
            opts.single_rays,
        )
    };
    let (pixels, counts) = match opts.threads {
        None => trace(),
        Some(threads) => rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| RenderError::Threads {
                threads,
                message: e.to_string(),
            })?
            .install(trace),
    };
    let trace_time = start.elapsed();
    Ok(Rendered {
        film: Film::from_pixels(region.width(), region.height(), pixels),
        counts,
        timings: Timings {
            plan: plan_time,
            bvh: bvh_time,
            trace: trace_time,
        },
        region,
        bvh_size: (
            bvh.node_count(),
            bvh.primitive_count(),
            bvh.skipped_degenerate(),
        ),
        bvh_bytes: bvh.memory_bytes(),
        plan,
    })
}

/// Trace every tile of `region` in parallel and assemble its pixels in row-major order.
fn trace_tiles<R: Real>(
    integrator: &Integrator<'_, R>,
    camera: &Camera,
    region: Region,
    sampling: Sampling,
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
    single_rays: bool,
) -> (Vec<[f32; 3]>, RayCounts) {
    let (w, h) = (region.width(), region.height());
    let tiles_x = w.div_ceil(TILE);
    let tiles_y = h.div_ceil(TILE);
    let total = region.area();
    let done = AtomicU64::new(0);
    let tiles: Vec<(u32, u32, Vec<[f32; 3]>, RayCounts)> = (0..tiles_x * tiles_y)
        .into_par_iter()
        .map(|k| {
            let (tx, ty) = (k % tiles_x * TILE, k / tiles_x * TILE);
            let (tw, th) = (TILE.min(w - tx), TILE.min(h - ty));
            let (x0, y0) = (region.x0() + tx, region.y0() + ty);
            let mut counts = RayCounts::default();
            let out = if single_rays {
                let mut out = Vec::with_capacity((tw * th) as usize);
                let mut offsets = Vec::with_capacity(sampling.samples() as usize);
                for y in y0..y0 + th {
                    for x in x0..x0 + tw {
                        let c = pixel(
                            integrator,
                            camera,
                            sampling,
                            x,
                            y,
                            &mut offsets,
                            &mut counts,
                        );
                        out.push(rgb32(c));
                    }
                }
                out
            } else {
                tile_in_packets(integrator, camera, sampling, (x0, y0, tw, th), &mut counts)
            };
            if let Some(report) = progress {
                let now = done.fetch_add((tw * th) as u64, Ordering::Relaxed) + (tw * th) as u64;
                report(now, total);
            }
            (tx, ty, out, counts)
        })
        .collect();
    let mut pixels = vec![[0.0f32; 3]; total as usize];
    let mut counts = RayCounts::default();
    for (tx, ty, out, c) in tiles {
        counts += c;
        let tw = TILE.min(w - tx) as usize;
        for (row, chunk) in out.chunks(tw).enumerate() {
            let start = (ty as usize + row) * w as usize + tx as usize;
            pixels[start..start + tw].copy_from_slice(chunk);
        }
    }
    (pixels, counts)
}

fn rgb32(c: Rgb) -> [f32; 3] {
    [c.x as f32, c.y as f32, c.z as f32]
}

/// The pixels of the tile at full-image `(x0, y0)` of `tw`×`th` pixels, row-major, traced in
/// 4×4 blocks: sample `s` of a block's pixels is one packet. Each pixel's samples are summed in
/// sample order as [`pixel`] sums them, so the colours are its bits.
fn tile_in_packets<R: Real>(
    integrator: &Integrator<'_, R>,
    camera: &Camera,
    sampling: Sampling,
    (x0, y0, tw, th): (u32, u32, u32, u32),
    counts: &mut RayCounts,
) -> Vec<[f32; 3]> {
    const SIDE: u32 = 4;
    let n = sampling.samples() as usize;
    let mut out = vec![[0.0f32; 3]; (tw * th) as usize];
    // Per pixel of a block: its position in `out`, its coordinates and its sample offsets.
    let mut block: ArrayVec<(usize, u32, u32), PACKET> = ArrayVec::new();
    let mut offsets: Vec<Vec<[f64; 2]>> = (0..PACKET).map(|_| Vec::with_capacity(n)).collect();
    let mut rays: ArrayVec<(DVec3, DVec3), PACKET> = ArrayVec::new();
    let mut colors = [Rgb::ZERO; PACKET];
    let mut scratch = PacketScratch::default();
    for by in (0..th).step_by(SIDE as usize) {
        for bx in (0..tw).step_by(SIDE as usize) {
            block.clear();
            for y in by..(by + SIDE).min(th) {
                for x in bx..(bx + SIDE).min(tw) {
                    let (px, py) = (x0 + x, y0 + y);
                    sampling.offsets(px, py, &mut offsets[block.len()]);
                    block.push(((y * tw + x) as usize, px, py));
                }
            }
            let mut sums = [Rgb::ZERO; PACKET];
            for s in 0..n {
                rays.clear();
                for (pixel_offsets, &(_, x, y)) in offsets.iter().zip(&block) {
                    let [dx, dy] = pixel_offsets[s];
                    let ray = camera.ray(f64::from(x) + dx, f64::from(y) + dy);
                    rays.push((ray.origin, ray.dir));
                }
                integrator.primary_packet(&rays, &mut colors, &mut scratch, counts);
                for (sum, &c) in sums.iter_mut().zip(&colors[..block.len()]) {
                    *sum += c;
                }
            }
            for (p, &(i, _, _)) in block.iter().enumerate() {
                out[i] = rgb32(sums[p] / n as f64);
            }
        }
    }
    out
}

/// The colour of full-image pixel (x, y): the mean of its samples, summed in sample order (a box
/// filter in linear light). One sample is the centre ray exactly.
fn pixel<R: Real>(
    integrator: &Integrator<'_, R>,
    camera: &Camera,
    sampling: Sampling,
    x: u32,
    y: u32,
    offsets: &mut Vec<[f64; 2]>,
    counts: &mut RayCounts,
) -> Rgb {
    sampling.offsets(x, y, offsets);
    let mut sum = Rgb::ZERO;
    for &[dx, dy] in offsets.iter() {
        let ray = camera.ray(f64::from(x) + dx, f64::from(y) + dy);
        sum += integrator.primary(ray.origin, ray.dir, counts);
    }
    sum / offsets.len() as f64
}

#[cfg(test)]
#[path = "render_tests.rs"]
mod tests;
