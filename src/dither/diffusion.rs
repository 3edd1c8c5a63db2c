//! Error diffusion: each pixel takes the nearest palette colour and hands the difference on to
//! pixels not yet done, by a kernel of offsets and weights. Kernels are data (written in the
//! `--matrix` text format, [`super::matrix`]); the loop is one, for all of them.
//!
//! Error lives in the working space (linear light by default, so the light of an area is kept),
//! in f32. While a row is diffused, the error it hands on stays in registers: a window per
//! kernel row of the columns the current pixel reaches, which slides one column per pixel. A
//! column enters the window from a ring of error rows (the rows below, padded by the kernel's
//! reach, so the loop has no edge cases: error pushed past the left or right edge falls into
//! the padding and is dropped, as in every classic implementation) and leaves it back to the
//! ring, so each pixel makes one load and one store per kernel row instead of a load, an add
//! and a store per tap and channel, and its successor's error comes from a register instead of
//! a store and reload on the loop's critical path (0.88–0.94× the old loop's time on the
//! 4096² photo, on one and two threads; BENCHMARKS.md). Kernels are fixed-size arrays per reach
//! ([`Window`]), so the windows unroll. The accumulated value is clamped to one unit around
//! the cube ([`OVERSHOOT`]), so error cannot run away where the palette does not reach.
//!
//! On a CPU with AVX-512, kernels of reach 1 (Floyd–Steinberg and the 3-tap kernels) over
//! palettes of up to 32 colours, on opaque images, run in [`super::avx512`] instead: sixteen
//! rows at a time, with the same indices and several times faster (BENCHMARKS.md). The loop
//! here is the reference it is tested against, and the form for everything else.
//!
//! `serpentine` runs odd rows right to left with the kernel mirrored, which breaks up the
//! diagonal "worms" of a fixed scan direction; `strength` scales the error handed on (0 is
//! nearest colour, 1 the full kernel). Transparent pixels neither take nor give error. An error
//! larger than the palette can pay back near the chosen colour is damped ([`payback_limits`]).

use std::sync::atomic::{AtomicU32, AtomicUsize, Ordering};

use super::avx512;
use super::carry::{DAMPING, OVERSHOOT, wait_until};
use super::kernel::{Kernel, MAX_REACH};
use super::nearest::NearestSearch;
use super::space::{TRANSPARENT, Working};

/// Per palette colour, the squared working-space distance to the nearest other (distinct)
/// colour: the largest error a mix of that colour with its neighbour needs to carry. An error
/// beyond it means the value lies where no mix of nearby palette colours reaches (outside the
/// palette's hull, or far across it), so handing it all on makes streaks of wrong colour
/// ("error bleeding") instead of reproducing the area; such errors are damped to [`DAMPING`],
/// as libimagequant damps its large errors. Inside the hull nothing changes: dithering grey to
/// black and white never carries more than the black–white distance, so the tests' averages
/// hold. On the 4096² photo to 16 colours this lowers the blurred-Oklab error from 0.0233 to
/// 0.0183 (measured; a limit of 2× the distance gave 0.0182, ½× 0.0185; one limit for all
/// colours, the largest such distance, 0.0195).
fn payback_limits(colors: &[[f32; 3]]) -> Vec<f32> {
    colors
        .iter()
        .map(|a| {
            colors
                .iter()
                .filter(|b| *b != a)
                .map(|b| (0..3).map(|c| (a[c] - b[c]).powi(2)).sum::<f32>())
                .fold(f32::INFINITY, f32::min)
        })
        .collect()
}

/// Pixels a row does between two reports of its progress to the row below.
const BLOCK: usize = 64;
/// Images smaller than this are diffused on one thread (the threads would cost more).
const PARALLEL_PIXELS: usize = 1 << 16;

/// Diffuse `work` over the palette of `search` into `out` (palette indices, or
/// [`TRANSPARENT`]).
///
/// Rows run as a wavefront on `rayon::current_num_threads()` threads, row `y` on thread
/// `y % threads`: row `y` may work on pixel `x` once row `y - 1` is past `x + 2·reach` (its
/// last write to any column row `y` is about to touch). Every error cell then receives its
/// additions in the serial order (all of row `y - 1`'s before any of row `y`'s, each row in
/// scan order), so the result is bit-identical to one thread's, for any thread count. Cells
/// are `AtomicU32`s holding f32 bits, read and written with relaxed loads and stores (plain
/// moves on x86): the release/acquire of the row progress counters orders them.
/// Serpentine rows run on one thread: a right-to-left row needs the whole row above first.
pub(crate) fn diffuse(
    work: &Working,
    search: &NearestSearch,
    kernel: &Kernel,
    serpentine: bool,
    strength: f32,
    out: &mut [u16],
) {
    let threads = if serpentine || work.width * work.height < PARALLEL_PIXELS {
        1
    } else {
        rayon::current_num_threads().clamp(1, work.height.max(1))
    };
    if !serpentine && diffuse_in_lanes(work, search, kernel, strength, threads, out) {
        return;
    }
    diffuse_on(work, search, kernel, serpentine, strength, threads, out);
}

/// [`diffuse`] by the vector form ([`super::avx512`]: sixteen rows at a time, the same
/// indices), when the CPU, the kernel, the palette, the spaces and the image allow it; whether
/// it did.
fn diffuse_in_lanes(
    work: &Working,
    search: &NearestSearch,
    kernel: &Kernel,
    strength: f32,
    threads: usize,
    out: &mut [u16],
) -> bool {
    if !kernel.taps().iter().all(|t| t.dx.abs() <= 1 && t.dy <= 1) {
        return false;
    }
    let Some(tables) = avx512::tables_for(work, search) else {
        return false;
    };
    let window = Window::<3, 2>::weights(kernel, strength);
    let taps = avx512::Taps {
        ahead: window.weights[0][2],
        below: window.weights[1],
    };
    let payback = payback_limits(search.colors());
    avx512::diffuse(
        &tables,
        work.pixels(),
        (work.width, work.height),
        taps,
        &payback,
        threads,
        out,
    );
    true
}

/// [`diffuse`] on exactly `threads` threads (1: the calling thread), through the smallest
/// [`Window`] that holds the kernel.
fn diffuse_on(
    work: &Working,
    search: &NearestSearch,
    kernel: &Kernel,
    serpentine: bool,
    strength: f32,
    threads: usize,
    out: &mut [u16],
) {
    let reach = kernel
        .taps()
        .iter()
        .map(|t| t.dx.unsigned_abs() as usize)
        .max()
        .unwrap_or(0);
    let below = kernel
        .taps()
        .iter()
        .map(|t| t.dy as usize)
        .max()
        .unwrap_or(0);
    let run = Run {
        work,
        search,
        serpentine,
        threads,
    };
    match (reach, below) {
        (0..=1, 0..=1) => run.go(&Window::<3, 2>::weights(kernel, strength), out),
        (0..=2, 0..=2) => run.go(&Window::<5, 3>::weights(kernel, strength), out),
        _ => run.go(
            &Window::<{ 2 * MAX_REACH + 1 }, { MAX_REACH + 1 }>::weights(kernel, strength),
            out,
        ),
    }
}

/// A kernel's weights laid out densely, `W` columns (reach `W / 2` either side) by `R` rows
/// (the pixel's own and `R - 1` below): `weights[dy][dx + W / 2]`.
struct Window<const W: usize, const R: usize> {
    weights: [[f32; W]; R],
}

impl<const W: usize, const R: usize> Window<W, R> {
    /// The weights of `kernel` scaled by `strength` (the kernel must fit).
    fn weights(kernel: &Kernel, strength: f32) -> Window<W, R> {
        let mut weights = [[0.0; W]; R];
        for t in kernel.taps() {
            weights[t.dy as usize][(t.dx + (W / 2) as i32) as usize] += t.weight * strength;
        }
        Window { weights }
    }
}

/// What every row of one [`diffuse_on`] shares.
struct Run<'a> {
    work: &'a Working<'a>,
    search: &'a NearestSearch,
    serpentine: bool,
    threads: usize,
}

impl Run<'_> {
    fn go<const W: usize, const R: usize>(&self, window: &Window<W, R>, out: &mut [u16]) {
        let (width, height) = (self.work.width, self.work.height);
        if width == 0 || height == 0 {
            return;
        }
        let (pad, below) = (W / 2, R - 1);
        let ring = self.threads + below;
        let stride = width + 2 * pad;
        let grid = ErrorRing {
            cells: (0..ring * stride * 3).map(|_| AtomicU32::new(0)).collect(),
            progress: (0..height).map(|_| AtomicUsize::new(0)).collect(),
            ring,
            stride,
            pad,
            lag: 2 * pad,
            payback: payback_limits(self.search.colors()),
        };
        let mut rows: Vec<Vec<(usize, &mut [u16])>> =
            (0..self.threads).map(|_| Vec::new()).collect();
        for (y, row) in out.chunks_mut(width).enumerate() {
            rows[y % self.threads].push((y, row));
        }
        let run = |mine: Vec<(usize, &mut [u16])>| {
            for (y, row) in mine {
                let reverse = self.serpentine && y % 2 == 1;
                self.row(window, &grid, y, reverse, row);
            }
        };
        if self.threads == 1 {
            run(rows.pop().expect("one thread's rows"));
        } else {
            std::thread::scope(|scope| {
                for mine in rows {
                    scope.spawn(|| run(mine));
                }
            });
        }
    }

    /// Diffuse image row `y` into `out` (that row of the result).
    ///
    /// Before the pixel at scan step `s`, `win[dy][j]` holds the error so far of column
    /// `s + j - W / 2` (in scan order) of row `y + dy`. A column enters the windows from the
    /// ring as the pixel `W / 2` before it is reached (by then the row above has handed it all
    /// its error: it is `2·W/2` pixels ahead), gathers this row's error, and goes back to the
    /// ring as the pixel `W / 2` after it is done; row 0's column is the pixel's own. Every
    /// cell thus receives its additions in exactly the order of the plain loop that adds each
    /// tap to memory (the rows above, then this row, each in scan order): the same bits.
    fn row<const W: usize, const R: usize>(
        &self,
        window: &Window<W, R>,
        grid: &ErrorRing,
        y: usize,
        reverse: bool,
        out: &mut [u16],
    ) {
        let (work, search) = (self.work, self.search);
        let (width, reach) = (work.width, W / 2);
        // Row y is the first to write row y + R - 1's slot; its last user, row
        // y + R - 1 - ring, is done (it was this thread's previous row, or the slot is still
        // untouched).
        let start = grid.at(y + R - 1, -(grid.pad as isize));
        for cell in &grid.cells[start..start + grid.stride * 3] {
            cell.store(0, Ordering::Relaxed);
        }
        let base: [usize; R] = std::array::from_fn(|dy| grid.at(y + dy, 0));
        // Cell index of scan step `s`'s column (in the padding beyond the row) in row `y + dy`.
        let column = |dy: usize, s: usize| {
            let s = s as isize - reach as isize;
            let x = if reverse { width as isize - 1 - s } else { s };
            base[dy].wrapping_add_signed(3 * x)
        };
        let colors = search.colors();
        let mut win = [[[0.0f32; 3]; W]; R];
        for block in (0..width).step_by(BLOCK) {
            let end = (block + BLOCK).min(width);
            if y > 0 {
                let needed = if reverse {
                    width
                } else {
                    (end + grid.lag).min(width)
                };
                grid.wait(y - 1, needed);
            }
            if block == 0 {
                for (dy, row) in win.iter_mut().enumerate() {
                    for (j, cell) in row.iter_mut().enumerate().take(W - 1) {
                        *cell = grid.get(column(dy, j));
                    }
                }
            }
            for s in block..end {
                for (dy, row) in win.iter_mut().enumerate() {
                    row[W - 1] = grid.get(column(dy, s + W - 1));
                }
                let x = if reverse { width - 1 - s } else { s };
                let i = y * width + x;
                let err = if work.is_opaque(i) {
                    let e = win[0][reach];
                    let p = work.pixel(i);
                    let v = [0, 1, 2].map(|c| (p[c] + e[c]).clamp(-OVERSHOOT, 1.0 + OVERSHOOT));
                    let k = search.nearest(v);
                    out[x] = k;
                    let c = colors[k as usize];
                    let err = [v[0] - c[0], v[1] - c[1], v[2] - c[2]];
                    if err[0] * err[0] + err[1] * err[1] + err[2] * err[2]
                        > grid.payback[k as usize]
                    {
                        err.map(|e| e * DAMPING)
                    } else {
                        err
                    }
                } else {
                    // Neither takes nor gives error.
                    out[x] = TRANSPARENT;
                    [0.0; 3]
                };
                // Constant bounds, so the loops unroll and the windows stay in registers.
                let mut hand_on = |dy: usize, j: usize| {
                    let w = window.weights[dy][j];
                    win[dy][j] = [0, 1, 2].map(|c| win[dy][j][c] + err[c] * w);
                };
                // Row 0 reaches only ahead of the pixel.
                for j in reach + 1..W {
                    hand_on(0, j);
                }
                for dy in 1..R {
                    for j in 0..W {
                        hand_on(dy, j);
                    }
                }
                for (dy, row) in win.iter_mut().enumerate().skip(1) {
                    grid.set(column(dy, s), row[0]);
                }
                for row in win.iter_mut() {
                    for j in 1..W {
                        row[j - 1] = row[j];
                    }
                }
            }
            if end == width {
                // The columns still in the windows that lie in the row.
                for (dy, row) in win.iter().enumerate().skip(1) {
                    for (j, &cell) in row.iter().enumerate().take(reach) {
                        grid.set(column(dy, width + j), cell);
                    }
                }
            }
            grid.progress[y].store(end, Ordering::Release);
        }
    }
}

/// The error rows shared by the threads of [`diffuse`], and how far each image row has got.
struct ErrorRing {
    /// `ring` rows of `stride` cells of 3 f32s (as bits), padded by `pad` on both sides.
    cells: Vec<AtomicU32>,
    /// Per image row, the pixels done (in scan order), with their error handed on.
    progress: Vec<AtomicUsize>,
    ring: usize,
    stride: usize,
    pad: usize,
    /// How far ahead the row above must be.
    lag: usize,
    /// Per palette entry, the squared error beyond which it is damped ([`payback_limits`]).
    payback: Vec<f32>,
}

impl ErrorRing {
    /// Index of channel 0 of column `x` (`-pad..width + pad`) of image row `y`.
    fn at(&self, y: usize, x: isize) -> usize {
        ((y % self.ring) * self.stride + (x + self.pad as isize) as usize) * 3
    }

    fn get(&self, i: usize) -> [f32; 3] {
        [0, 1, 2].map(|c| f32::from_bits(self.cells[i + c].load(Ordering::Relaxed)))
    }

    fn set(&self, i: usize, e: [f32; 3]) {
        for (c, e) in e.into_iter().enumerate() {
            self.cells[i + c].store(e.to_bits(), Ordering::Relaxed);
        }
    }

    /// Wait until row `y` has done `n` pixels.
    fn wait(&self, y: usize, n: usize) {
        wait_until(&self.progress[y], n);
    }
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng, rngs::StdRng};

    use super::*;
    use crate::dither::matrix::{ErrorDiffusion, Matrix, parse_matrix};
    use crate::dither::palettes::Palette;
    use crate::dither::space::{Colorspace, Space};

    /// Every classic kernel with its name, then the custom kernel `text`, named `name`.
    fn every_kernel_and<'a>(name: &'a str, text: &str) -> impl Iterator<Item = (Kernel, &'a str)> {
        let Ok(Matrix::Diffusion(custom)) = parse_matrix(name, text) else {
            panic!("{name} parses")
        };
        ErrorDiffusion::ALL
            .into_iter()
            .map(|(k, name)| (k.kernel(), name))
            .chain([(custom, name)])
    }

    #[test]
    fn the_wavefront_is_bit_identical_to_one_thread() {
        let mut rng = StdRng::seed_from_u64(9);
        let (width, height) = (157, 23);
        let mut img = image::RgbaImage::from_fn(width, height, |x, y| {
            image::Rgba([(x * 255 / width) as u8, (y * 11) as u8, rng.random(), 255])
        });
        for _ in 0..100 {
            let (x, y) = (rng.random_range(0..width), rng.random_range(0..height));
            img.get_pixel_mut(x, y).0[3] = 0;
        }
        let img = image::DynamicImage::from(img);
        let work = Working::load(&img, Colorspace::Linear, 1);
        let palette = Palette::new("random", (0..12).map(|_| rng.random()).collect()).unwrap();
        let search = NearestSearch::new(&palette, Space::default());
        // Beyond the classic kernels' reach: the widest window.
        let wide = "diffusion 40\n- - - * 6 3 2\n1 2 3 4 3 2 1\n1 1 2 2 2 1 1\n- - 1 1 1 - -";
        for (kernel, name) in every_kernel_and("wide", wide) {
            let run = |threads| {
                let mut out = vec![0u16; (width * height) as usize];
                diffuse_on(&work, &search, &kernel, false, 0.9, threads, &mut out);
                out
            };
            let serial = run(1);
            assert!(
                serial.contains(&TRANSPARENT) && serial.contains(&11),
                "{name}"
            );
            for threads in [2, 3, 5] {
                assert!(run(threads) == serial, "{name} on {threads} threads");
            }
        }
    }

    /// Error diffusion as the textbook writes it: one image-sized error buffer, each tap added
    /// to memory as the pixel is done.
    fn plain(work: &Working, search: &NearestSearch, kernel: &Kernel, strength: f32) -> Vec<u16> {
        let (width, height, pad) = (work.width, work.height, 8);
        let stride = width + 2 * pad;
        let mut error = vec![[0.0f32; 3]; (height + 9) * stride];
        let payback = payback_limits(search.colors());
        let mut out = vec![0; width * height];
        for y in 0..height {
            for x in 0..width {
                let i = y * width + x;
                if !work.is_opaque(i) {
                    out[i] = TRANSPARENT;
                    continue;
                }
                let (p, e) = (work.pixel(i), error[y * stride + x + pad]);
                let v = [0, 1, 2].map(|c| (p[c] + e[c]).clamp(-OVERSHOOT, 1.0 + OVERSHOOT));
                let k = search.nearest(v);
                out[i] = k;
                let c = search.colors()[k as usize];
                let mut err = [0, 1, 2].map(|i| v[i] - c[i]);
                if err.iter().map(|e| e * e).sum::<f32>() > payback[k as usize] {
                    err = err.map(|e| e * DAMPING);
                }
                for t in kernel.taps() {
                    let cell = &mut error[(y + t.dy as usize) * stride
                        + (x + pad).wrapping_add_signed(t.dx as isize)];
                    let w = t.weight * strength;
                    *cell = [0, 1, 2].map(|i| cell[i] + err[i] * w);
                }
            }
        }
        out
    }

    #[test]
    fn the_windows_give_the_plain_loops_bits() {
        let mut rng = StdRng::seed_from_u64(10);
        let (width, height) = (61, 17);
        let img = image::RgbaImage::from_fn(width, height, |x, y| {
            let a = if (x * 7 + y * 3) % 29 == 0 { 0 } else { 255 };
            image::Rgba([(x * 4) as u8, (y * 15) as u8, rng.random(), a])
        });
        let img = image::DynamicImage::from(img);
        let work = Working::load(&img, Colorspace::Linear, 1);
        let palette = Palette::new("random", (0..9).map(|_| rng.random()).collect()).unwrap();
        let search = NearestSearch::new(&palette, Space::default());
        let widest = format!(
            "diffusion 99\n{} * {}\n{}",
            ["-"; 8].join(" "),
            ["2"; 8].join(" "),
            vec![format!("{}\n", ["1"; 17].join(" ")); 8].concat()
        );
        for (kernel, name) in every_kernel_and("widest", &widest) {
            let mut out = vec![0u16; (width * height) as usize];
            diffuse_on(&work, &search, &kernel, false, 0.8, 2, &mut out);
            assert!(out == plain(&work, &search, &kernel, 0.8), "{name}");
        }
    }

    #[test]
    fn the_lanes_give_the_scalar_loops_indices() {
        if !avx512::available() {
            eprintln!("no AVX-512 on this CPU: the vector form is not used, nothing to compare");
            return;
        }
        let mut rng = StdRng::seed_from_u64(11);
        let kernels = [
            ErrorDiffusion::FloydSteinberg,
            ErrorDiffusion::FalseFloydSteinberg,
            ErrorDiffusion::SierraLite,
        ];
        let mut compared = 0;
        for (n, (width, height)) in [(157, 37), (5, 70), (33, 16), (1, 40), (40, 1), (64, 33)]
            .into_iter()
            .enumerate()
        {
            // Gradients (long runs through the same cells) with noise (every kind of cell).
            let rgb = image::RgbImage::from_fn(width, height, |x, y| {
                let noise: [u8; 3] = rng.random();
                image::Rgb([
                    ((x * 255 / width) as u8).wrapping_add(noise[0] % 24),
                    ((y * 255 / height) as u8).wrapping_add(noise[1] % 24),
                    noise[2],
                ])
            });
            let img = match n % 3 {
                0 => image::DynamicImage::from(rgb),
                1 => image::DynamicImage::from(image::DynamicImage::from(rgb).to_rgba8()),
                _ => image::DynamicImage::from(image::DynamicImage::from(rgb).to_rgb16()),
            };
            for space in avx512::SPACES {
                let work = Working::load(&img, space.colorspace, 1);
                for colours in [2, 9, 16, 32] {
                    let palette =
                        Palette::new("random", (0..colours).map(|_| rng.random()).collect())
                            .unwrap();
                    let search = NearestSearch::new(&palette, space);
                    for (kernel, strength) in kernels.into_iter().zip([1.0, 0.7, 1.0]) {
                        let kernel = kernel.kernel();
                        let mut serial = vec![0u16; width as usize * height as usize];
                        diffuse_on(&work, &search, &kernel, false, strength, 1, &mut serial);
                        // Bands on one thread, and as a wavefront on two and three.
                        for threads in 1..=3 {
                            let mut lanes = vec![0u16; serial.len()];
                            assert!(diffuse_in_lanes(
                                &work, &search, &kernel, strength, threads, &mut lanes
                            ));
                            assert!(
                                lanes == serial,
                                "{width}x{height} {space:?} {colours} colours {kernel:?} \
                                 {strength} on {threads} threads"
                            );
                            compared += 1;
                        }
                    }
                }
            }
        }
        assert_eq!(compared, 6 * 3 * 4 * 3 * 3);
    }

    #[test]
    fn the_lanes_leave_what_they_cannot_do_to_the_scalar_loop() {
        let search = |n: usize, space| {
            let colors = (0..n).map(|i| [i as u8, (i * 7) as u8, 3]).collect();
            NearestSearch::new(&Palette::new("p", colors).unwrap(), space)
        };
        let srgb_oklab = Space {
            colorspace: Colorspace::Srgb,
            distance: crate::dither::space::Distance::Oklab,
        };
        assert!(search(32, Space::default()).lane_tables().is_some());
        assert!(search(33, Space::default()).lane_tables().is_none());
        assert!(search(8, srgb_oklab).lane_tables().is_none());
        let img = image::DynamicImage::from(image::RgbaImage::from_pixel(
            8,
            8,
            image::Rgba([9, 9, 9, 0]),
        ));
        let work = Working::load(&img, Colorspace::Linear, 1);
        let mut out = vec![0; 64];
        let fs = ErrorDiffusion::FloydSteinberg.kernel();
        // Transparency, and kernels that reach further.
        assert!(!diffuse_in_lanes(
            &work,
            &search(4, Space::default()),
            &fs,
            1.0,
            2,
            &mut out
        ));
        let opaque = image::DynamicImage::from(image::RgbImage::new(8, 8));
        let work = Working::load(&opaque, Colorspace::Linear, 1);
        let jjn = ErrorDiffusion::JarvisJudiceNinke.kernel();
        assert!(!diffuse_in_lanes(
            &work,
            &search(4, Space::default()),
            &jjn,
            1.0,
            2,
            &mut out
        ));
        assert_eq!(
            diffuse_in_lanes(&work, &search(4, Space::default()), &fs, 1.0, 2, &mut out),
            avx512::available()
        );
    }

    #[test]
    fn each_kernel_sums_to_its_documented_total() {
        for (k, name) in ErrorDiffusion::ALL {
            let total = k.kernel().total();
            assert!(
                (total - k.documented_total()).abs() < 1e-6,
                "{name}: {total}"
            );
        }
        let taps = |k: ErrorDiffusion| k.kernel().taps().len();
        let counts = [4, 3, 12, 12, 7, 10, 7, 3, 6];
        for ((k, name), n) in ErrorDiffusion::ALL.into_iter().zip(counts) {
            assert_eq!(taps(k), n, "{name}");
        }
    }

    #[test]
    fn atkinson_reaches_two_rows_and_two_columns() {
        let k = ErrorDiffusion::Atkinson.kernel();
        let reach: Vec<(i32, u32)> = k.taps().iter().map(|t| (t.dx, t.dy)).collect();
        assert_eq!(reach, [(1, 0), (2, 0), (-1, 1), (0, 1), (1, 1), (0, 2)]);
    }
}
