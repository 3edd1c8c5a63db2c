//! Rendering: the whole data path from a validated scene to a film, with counts and timings.
//!
//! scene → [`Plan`] → [`Bvh`] → camera → tiles of 16×16 pixels traced in parallel (rayon, on a
//! pool of `threads` when given, in bands of 16 rows written straight into the film) → [`Film`]. Each pixel is the mean of its samples
//! ([`Sampling`]: the centre alone by default), whose jitter is seeded per pixel; tiles are
//! independent and counted separately, so the image and the counts are the same for any thread
//! count. A [`Region`] renders only part of the image (the film is then that rectangle, with the
//! camera of the full image), and each of its pixels is the same as in the full render.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use multiversion::multiversion;
use rayon::prelude::*;

use crate::io::DEFAULT_MAX_PIXELS;
use crate::project::{Camera, CameraError};
use crate::trace::bvh::{Bvh, PACKET};
use crate::trace::camera::sampling::{CENTRE, Sampling};
use crate::trace::film::Film;
use crate::trace::film::region::Region;
use crate::trace::plan::Plan;
use crate::trace::precision::{Precision, Real};
use crate::trace::scene::{Rgb, Scene, SceneError};
use crate::trace::shade::integrator::Integrator;
use crate::trace::stats::RayCounts;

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
    /// The image (or the part rendered) has more pixels than allowed.
    #[error(
        "a {width}x{height} image is {} pixels, over the limit of {max_pixels} (raise it with --max-pixels)",
        u64::from(*width) * u64::from(*height)
    )]
    TooManyPixels {
        /// Width of what would be rendered.
        width: u32,
        /// Height of what would be rendered.
        height: u32,
        /// The limit.
        max_pixels: u64,
    },
    /// The BVH over the scene's primitives could need more memory than allowed.
    #[error(
        "{primitives} primitives need up to {} for their BVH, over the limit of {} (raise it with --max-memory)",
        crate::trace::render::bytes_text(*bytes),
        crate::trace::render::bytes_text(*max_memory)
    )]
    TooMuchMemory {
        /// Primitives in the scene.
        primitives: usize,
        /// The bound on the build's peak ([`Bvh::build_bytes_bound`]).
        bytes: u64,
        /// The limit.
        max_memory: u64,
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
    /// Most pixels the rendered region may have (default [`DEFAULT_MAX_PIXELS`], as decoding):
    /// checked before the film is allocated.
    pub max_pixels: u64,
    /// Most bytes the BVH's build may need by [`Bvh::build_bytes_bound`] (default
    /// [`default_max_memory`]): checked before the build starts.
    pub max_memory: u64,
}

impl Default for RenderOptions<'_> {
    fn default() -> Self {
        RenderOptions {
            threads: None,
            progress: None,
            sampling: Sampling::default(),
            region: None,
            precision: Precision::default(),
            single_rays: false,
            max_pixels: DEFAULT_MAX_PIXELS,
            max_memory: default_max_memory(),
        }
    }
}

/// Three quarters of this machine's memory (`MemTotal` in `/proc/meminfo`), or 16 GiB where that
/// cannot be read: the default of [`RenderOptions::max_memory`]. The same on every run of one
/// machine, so whether a scene renders does not depend on what else is running.
pub fn default_max_memory() -> u64 {
    const FALLBACK: u64 = 16 << 30;
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|text| mem_total_bytes(&text))
        .map_or(FALLBACK, |total| total / 4 * 3)
}

/// `MemTotal` of a `/proc/meminfo` text, in bytes.
fn mem_total_bytes(meminfo: &str) -> Option<u64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemTotal:"))?;
    let mut words = line.split_whitespace().skip(1);
    let kib: u64 = words.next()?.parse().ok()?;
    (words.next() == Some("kB")).then_some(kib.saturating_mul(1024))
}

/// Bytes for people: `1.50 GiB`, `820.00 MiB`, or exact below a MiB (`1056 bytes`).
pub fn bytes_text(bytes: u64) -> String {
    const UNITS: [(&str, u64); 3] = [("TiB", 1 << 40), ("GiB", 1 << 30), ("MiB", 1 << 20)];
    for (unit, size) in UNITS {
        if bytes >= size {
            return format!("{:.2} {unit}", bytes as f64 / size as f64);
        }
    }
    format!("{bytes} bytes")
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
            .field("max_pixels", &self.max_pixels)
            .field("max_memory", &self.max_memory)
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
    let region = checked_region(scene, opts)?;
    let primitives = scene.spheres.len() + scene.triangles.len();
    let bytes = Bvh::<R>::build_bytes_bound(primitives);
    if bytes > opts.max_memory {
        return Err(RenderError::TooMuchMemory {
            primitives,
            bytes,
            max_memory: opts.max_memory,
        });
    }
    let start = Instant::now();
    let plan = Plan::new(scene).with_sampling(opts.sampling);
    let plan_time = start.elapsed();
    // The pool first: the BVH is built on it too, so `threads` bounds the whole render.
    let pool = match opts.threads {
        None => None,
        Some(threads) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| RenderError::Threads {
                    threads,
                    message: e.to_string(),
                })?,
        ),
    };
    let start = Instant::now();
    let bvh = on_pool(pool.as_ref(), || Bvh::<R>::build(scene));
    let bvh_time = start.elapsed();
    let (w, h) = (scene.film.width, scene.film.height);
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
    let (pixels, counts) = on_pool(pool.as_ref(), trace);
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

/// The region `opts` asks for, if it fits the film and its pixels are within the limit.
fn checked_region(scene: &Scene, opts: &RenderOptions<'_>) -> Result<Region, RenderError> {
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
    let pixels = u64::from(region.width()) * u64::from(region.height());
    if pixels > opts.max_pixels {
        return Err(RenderError::TooManyPixels {
            width: region.width(),
            height: region.height(),
            max_pixels: opts.max_pixels,
        });
    }
    Ok(region)
}

/// `f` run on `pool`, or on rayon's global pool without one.
fn on_pool<T: Send>(pool: Option<&rayon::ThreadPool>, f: impl FnOnce() -> T + Send) -> T {
    match pool {
        Some(pool) => pool.install(f),
        None => f(),
    }
}

/// Trace every tile of `region` in parallel, straight into the region's row-major pixels: the
/// work is split in bands of [`TILE`] rows (each a disjoint slice of the film, so no tile needs
/// its own buffer to be copied in afterwards), traced tile by tile left to right with one
/// [`TileScratch`] per worker.
fn trace_tiles<R: Real>(
    integrator: &Integrator<'_, R>,
    camera: &Camera,
    region: Region,
    sampling: Sampling,
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
    single_rays: bool,
) -> (Vec<[f32; 3]>, RayCounts) {
    let (w, h) = (region.width(), region.height());
    let total = region.area();
    let done = AtomicU64::new(0);
    let mut pixels = vec![[0.0f32; 3]; total as usize];
    let counts = pixels
        .par_chunks_mut((w * TILE) as usize)
        .enumerate()
        .map_init(TileScratch::default, |scratch, (band, rows)| {
            let ty = band as u32 * TILE;
            let th = TILE.min(h - ty);
            let mut counts = RayCounts::default();
            for tx in (0..w).step_by(TILE as usize) {
                let tw = TILE.min(w - tx);
                let tile = Tile {
                    x0: region.x0() + tx,
                    y0: region.y0() + ty,
                    width: tw,
                    height: th,
                    stride: w as usize,
                };
                let out = &mut rows[tx as usize..];
                if single_rays {
                    for y in 0..th {
                        for x in 0..tw {
                            let (px, py) = (tile.x0 + x, tile.y0 + y);
                            let c = pixel(
                                integrator,
                                camera,
                                sampling,
                                px,
                                py,
                                &mut scratch.offsets[0],
                                &mut counts,
                            );
                            out[tile.index(x, y)] = rgb32(c);
                        }
                    }
                } else {
                    tile_in_packets(
                        integrator,
                        camera,
                        sampling,
                        tile,
                        out,
                        scratch,
                        &mut counts,
                    );
                }
                if let Some(report) = progress {
                    let n = u64::from(tw * th);
                    report(done.fetch_add(n, Ordering::Relaxed) + n, total);
                }
            }
            counts
        })
        .reduce(RayCounts::default, |mut a, b| {
            a += b;
            a
        });
    (pixels, counts)
}

/// A tile of the film: its full-image corner and size, and the row stride of the slice that
/// holds it (starting at its top-left pixel).
#[derive(Debug, Clone, Copy)]
struct Tile {
    x0: u32,
    y0: u32,
    width: u32,
    height: u32,
    stride: usize,
}

impl Tile {
    /// The position of tile pixel (x, y) in the slice.
    fn index(&self, x: u32, y: u32) -> usize {
        y as usize * self.stride + x as usize
    }
}

/// What a worker reuses from tile to tile: per pixel of a 4×4 block its sample offsets (the
/// first also serves single rays).
struct TileScratch {
    offsets: [Vec<[f64; 2]>; PACKET],
}

impl Default for TileScratch {
    fn default() -> Self {
        TileScratch {
            offsets: std::array::from_fn(|_| Vec::new()),
        }
    }
}

fn rgb32(c: Rgb) -> [f32; 3] {
    [c.x as f32, c.y as f32, c.z as f32]
}

/// The pixels of `tile` into `out` (see [`Tile::index`]), traced in 4×4 blocks: sample `s` of a
/// block's pixels is one packet. Each pixel's samples are summed in sample order as [`pixel`]
/// sums them, so the colours are its bits.
///
/// Compiled again for AVX-512 and AVX2 and chosen at run time, with the camera rays and the
/// shading passes inlined, so their work over a packet's lanes is vectorised. No FMA, so every
/// rounding is the portable code's (`render/tests.rs` compares with the recursion, which is
/// not dispatched).
#[multiversion(targets(
    "x86_64+avx512f+avx512bw+avx512vl+avx512dq+avx2+bmi1+bmi2+lzcnt+popcnt",
    "x86_64+avx2+bmi1+bmi2+lzcnt+popcnt"
))]
fn tile_in_packets<R: Real>(
    integrator: &Integrator<'_, R>,
    camera: &Camera,
    sampling: Sampling,
    tile: Tile,
    out: &mut [[f32; 3]],
    scratch: &mut TileScratch,
    counts: &mut RayCounts,
) {
    const SIDE: u32 = 4;
    let n = sampling.samples() as usize;
    let TileScratch { offsets } = scratch;
    let mut colors = [Rgb::ZERO; PACKET];
    for by in (0..tile.height).step_by(SIDE as usize) {
        for bx in (0..tile.width).step_by(SIDE as usize) {
            // The block's pixels row by row, lane p at column p % w and row p / w.
            let (w, h) = (SIDE.min(tile.width - bx), SIDE.min(tile.height - by));
            let len = (w * h) as usize;
            let (x0, y0) = (tile.x0 + bx, tile.y0 + by);
            // Lane p's column and row in the block (lanes past the block's pixels are not
            // traced).
            let (cols, rows) = (&BLOCK_COLUMN[w as usize], &BLOCK_ROW[w as usize]);
            if n > 1 {
                for p in 0..len {
                    sampling.offsets(x0 + cols[p], y0 + rows[p], &mut offsets[p]);
                }
            }
            let mut sums = [Rgb::ZERO; PACKET];
            #[allow(clippy::needless_range_loop)] // sample s of every lane's offsets
            for s in 0..n {
                let rays = if n == 1 {
                    // Pixel centres: their plane coordinates per column and per row (a
                    // division each), then looked up for every lane.
                    let [dx, dy] = CENTRE;
                    let (mut cx, mut cy) = ([0.0; SIDE as usize], [0.0; SIDE as usize]);
                    for (i, (cx, cy)) in cx.iter_mut().zip(&mut cy).enumerate() {
                        let i = i as u32;
                        (*cx, *cy) = (f64::from(x0 + i) + dx, f64::from(y0 + i) + dy);
                    }
                    let (us, vs) = (camera.plane_us(&cx), camera.plane_vs(&cy));
                    let (mut su, mut sv) = ([0.0; PACKET], [0.0; PACKET]);
                    // The mask keeps the lookups in bounds without a check (SIDE is a power of
                    // two; only untraced lanes of a narrow block have rows past it).
                    let last = SIDE as usize - 1;
                    for p in 0..PACKET {
                        su[p] = us[cols[p] as usize & last];
                        sv[p] = vs[rows[p] as usize & last];
                    }
                    camera.rays_through(&su, &sv)
                } else {
                    let (mut xs, mut ys) = ([0.0; PACKET], [0.0; PACKET]);
                    for p in 0..len {
                        let [dx, dy] = offsets[p][s];
                        xs[p] = f64::from(x0 + cols[p]) + dx;
                        ys[p] = f64::from(y0 + rows[p]) + dy;
                    }
                    camera.rays(&xs, &ys)
                };
                integrator.primary_packet(&rays, len, &mut colors, counts);
                for (sum, &c) in sums.iter_mut().zip(&colors[..len]) {
                    *sum += c;
                }
            }
            for (p, &sum) in sums[..len].iter().enumerate() {
                let i = tile.index(bx + cols[p], by + rows[p]);
                // x / 1 is x: one sample skips the division.
                out[i] = rgb32(if n > 1 { sum / n as f64 } else { sum });
            }
        }
    }
}

/// Per block width `w` (1 to 4), lane `p`'s column `p % w` and row `p / w` in its block: looked
/// up rather than divided, since integer division costs more than the lookups' whole rows.
const BLOCK_COLUMN: [[u32; PACKET]; 5] = block_positions(false);
/// See [`BLOCK_COLUMN`].
const BLOCK_ROW: [[u32; PACKET]; 5] = block_positions(true);

const fn block_positions(rows: bool) -> [[u32; PACKET]; 5] {
    let mut out = [[0; PACKET]; 5];
    let mut w = 1;
    while w < 5 {
        let mut p = 0;
        while p < PACKET {
            out[w][p] = if rows { p / w } else { p % w } as u32;
            p += 1;
        }
        w += 1;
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
mod tests;
