//! Threshold dithering: ordered (Bayer, blue noise, clustered-dot halftones, custom matrices),
//! random and plain threshold. Every pixel is decided on its own, so rows run in parallel.
//!
//! A pixel is seen as a mix of two palette colours: `a`, the nearest, and `b`, the nearest to
//! the reflection of `a` through the pixel (the colour "on the other side"). The pixel's
//! position between them in the working space, `ratio` in [0, 1], is compared with the
//! threshold: `b` when `ratio > t`. Over a tile, the share of `b` is `ratio`, so a flat area keeps
//! its light in linear light with any palette, and a pixel that is a palette colour has ratio 0
//! and stays exactly itself. `strength` narrows the thresholds toward ½ (0: every pixel takes
//! the nearer of the two in the working space).

use rand::{Rng, SeedableRng, rngs::StdRng};
use rayon::prelude::*;

use super::avx512;
use super::nearest::NearestSearch;
use super::space::{TRANSPARENT, Working};

/// A tileable matrix of thresholds in (0, 1).
#[derive(Debug, Clone, PartialEq)]
pub struct ThresholdMap {
    width: usize,
    height: usize,
    values: Vec<f32>,
}

impl ThresholdMap {
    /// From ranks `0..levels`, row-major: rank `v` is the threshold `(v + 0.5) / levels`.
    pub fn from_ranks(width: usize, height: usize, ranks: &[usize], levels: usize) -> ThresholdMap {
        assert_eq!(ranks.len(), width * height, "one rank per cell");
        ThresholdMap {
            width,
            height,
            values: ranks
                .iter()
                .map(|&r| (r as f32 + 0.5) / levels as f32)
                .collect(),
        }
    }

    /// The Bayer matrix of size `n` (a power of two): each quarter refines the one before, so
    /// the dots of every level are spread as evenly as a square grid allows.
    pub fn bayer(n: usize) -> ThresholdMap {
        assert!(
            n.is_power_of_two(),
            "Bayer size {n}: expected a power of two"
        );
        let mut ranks = vec![0usize];
        let mut size = 1;
        while size < n {
            let next = size * 2;
            let mut grown = vec![0; next * next];
            for y in 0..next {
                for x in 0..next {
                    let quadrant = [0, 2, 3, 1][(y / size) * 2 + x / size];
                    grown[y * next + x] = 4 * ranks[(y % size) * size + x % size] + quadrant;
                }
            }
            ranks = grown;
            size = next;
        }
        ThresholdMap::from_ranks(n, n, &ranks, n * n)
    }

    /// A clustered-dot halftone cell of `n`×`n`: thresholds rise with the distance from the
    /// cell's centre (ties by angle), so ink grows as one round dot per cell, as in print.
    pub fn halftone(n: usize) -> ThresholdMap {
        let centre = n as f64 / 2.0;
        let mut cells: Vec<(f64, f64, usize)> = (0..n * n)
            .map(|i| {
                let (x, y) = ((i % n) as f64 + 0.5 - centre, (i / n) as f64 + 0.5 - centre);
                (x * x + y * y, y.atan2(x), i)
            })
            .collect();
        cells.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let mut ranks = vec![0; n * n];
        for (rank, &(_, _, i)) in cells.iter().enumerate() {
            ranks[i] = rank;
        }
        ThresholdMap::from_ranks(n, n, &ranks, n * n)
    }

    /// Width of the tile.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height of the tile.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The threshold at pixel (`x`, `y`), the tile repeated.
    pub fn at(&self, x: usize, y: usize) -> f32 {
        self.values[(y % self.height) * self.width + x % self.width]
    }
}

/// Where each pixel's threshold comes from.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Thresholds<'a> {
    /// ½ everywhere.
    Half,
    /// Uniform random, from a generator seeded per row.
    Random(u64),
    /// A tiled matrix.
    Map(&'a ThresholdMap),
}

/// Dither `work` over `search`'s palette by `thresholds` into `out`.
pub(crate) fn dither_thresholds(
    work: &Working,
    search: &NearestSearch,
    thresholds: Thresholds,
    strength: f32,
    out: &mut [u16],
) {
    let width = work.width;
    // Sixteen pixels at a time where the CPU and the image allow (the same indices).
    let lanes = avx512::tables_for(work, search);
    out.par_chunks_mut(width).enumerate().for_each(|(y, row)| {
        // A generator per row, seeded by (seed, row): the same bytes for any thread count.
        let mut rng = match thresholds {
            Thresholds::Random(seed) => Some(StdRng::seed_from_u64(
                seed ^ (y as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15),
            )),
            _ => None,
        };
        let mut at = |x: usize| {
            let t = match (&thresholds, rng.as_mut()) {
                (Thresholds::Map(m), _) => m.at(x, y),
                (Thresholds::Random(_), Some(r)) => r.random::<f32>(),
                _ => 0.5,
            };
            0.5 + strength * (t - 0.5)
        };
        if let Some(tables) = &lanes {
            let row_thresholds: Vec<f32> = (0..width).map(at).collect();
            let image = (width, work.height, y);
            avx512::choose_row(tables, work.pixels(), image, Some(&row_thresholds), row);
            return;
        }
        for (x, o) in row.iter_mut().enumerate() {
            let i = y * width + x;
            let t = at(x);
            *o = if work.is_opaque(i) {
                choose(search, work.pixel(i), t)
            } else {
                TRANSPARENT
            };
        }
    });
}

/// The palette index for working-space colour `v` at threshold `t` (see the module docs).
#[inline]
pub(crate) fn choose(search: &NearestSearch, v: [f32; 3], t: f32) -> u16 {
    let colors = search.colors();
    let a = search.nearest(v);
    let ca = colors[a as usize];
    if v == ca {
        return a;
    }
    let reflected = [0, 1, 2].map(|c| 2.0 * v[c] - ca[c]);
    let b = search.nearest(reflected);
    if b == a {
        return a;
    }
    let cb = colors[b as usize];
    let d = [cb[0] - ca[0], cb[1] - ca[1], cb[2] - ca[2]];
    let along = (v[0] - ca[0]) * d[0] + (v[1] - ca[1]) * d[1] + (v[2] - ca[2]) * d[2];
    let ratio = (along / (d[0] * d[0] + d[1] * d[1] + d[2] * d[2])).clamp(0.0, 1.0);
    if ratio > t { b } else { a }
}

#[cfg(test)]
mod tests {
    use rand::Rng;

    use super::*;
    use crate::dither::palettes::Palette;

    #[test]
    fn the_lanes_choose_as_the_scalar_functions() {
        if !avx512::available() {
            eprintln!("no AVX-512 on this CPU: the vector form is not used, nothing to compare");
            return;
        }
        let mut rng = StdRng::seed_from_u64(12);
        let mut compared = 0;
        for (n, (width, height)) in [(37, 5), (16, 3), (1, 9), (100, 2)].into_iter().enumerate() {
            for space in avx512::SPACES {
                for colours in [2, 7, 16, 32] {
                    let mut colors: Vec<[u8; 3]> = (0..colours).map(|_| rng.random()).collect();
                    // A colour listed twice: the share along a zero-length step is NaN.
                    colors[colours - 1] = colors[0];
                    let palette = Palette::new("random", colors.clone()).unwrap();
                    // Every fifth pixel is a palette colour exactly.
                    let rgb = image::RgbImage::from_fn(width, height, |x, y| {
                        let k = (x + y * width) as usize;
                        image::Rgb(if k.is_multiple_of(5) {
                            colors[k % colours]
                        } else {
                            rng.random()
                        })
                    });
                    let img = match n % 2 {
                        0 => image::DynamicImage::from(rgb),
                        _ => image::DynamicImage::from(image::DynamicImage::from(rgb).to_rgb16()),
                    };
                    let work = Working::load(&img, space.colorspace, 1);
                    let search = NearestSearch::new(&palette, space);
                    let tables = avx512::tables_for(&work, &search).expect("the vector form");
                    let (w, h) = (width as usize, height as usize);
                    for y in 0..h {
                        let thresholds: Vec<f32> = (0..w).map(|_| rng.random()).collect();
                        let (mut nearest, mut chosen) = (vec![0; w], vec![0; w]);
                        let pixels = work.pixels();
                        avx512::choose_row(&tables, pixels, (w, h, y), None, &mut nearest);
                        avx512::choose_row(
                            &tables,
                            pixels,
                            (w, h, y),
                            Some(&thresholds),
                            &mut chosen,
                        );
                        for x in 0..w {
                            let v = work.pixel(y * w + x);
                            assert_eq!(
                                nearest[x],
                                search.nearest(v),
                                "{space:?} {colours} {x},{y}"
                            );
                            assert_eq!(
                                chosen[x],
                                choose(&search, v, thresholds[x]),
                                "{space:?} {colours} {x},{y} at {}",
                                thresholds[x]
                            );
                            compared += 1;
                        }
                    }
                }
            }
        }
        assert_eq!(compared, (37 * 5 + 16 * 3 + 9 + 100 * 2) * 3 * 4);
    }

    fn ranks(m: &ThresholdMap) -> Vec<usize> {
        let n = m.values.len() as f32;
        m.values
            .iter()
            .map(|v| (v * n - 0.5).round() as usize)
            .collect()
    }

    #[test]
    fn bayer_matrices_are_the_classic_ones_and_permutations() {
        assert_eq!(ranks(&ThresholdMap::bayer(2)), [0, 2, 3, 1]);
        assert_eq!(
            ranks(&ThresholdMap::bayer(4)),
            [0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5]
        );
        for n in [2, 4, 8, 16] {
            let mut r = ranks(&ThresholdMap::bayer(n));
            r.sort();
            assert_eq!(r, (0..n * n).collect::<Vec<_>>());
        }
    }

    #[test]
    fn halftone_dots_grow_from_the_centre() {
        let m = ThresholdMap::halftone(4);
        let r = ranks(&m);
        // The four centre cells come first, the corners last.
        let mut centre = [r[5], r[6], r[9], r[10]];
        centre.sort();
        assert_eq!(centre, [0, 1, 2, 3]);
        let mut corners = [r[0], r[3], r[12], r[15]];
        corners.sort();
        assert_eq!(corners, [12, 13, 14, 15]);
        for n in [4, 6, 8] {
            let mut r = ranks(&ThresholdMap::halftone(n));
            r.sort();
            assert_eq!(r, (0..n * n).collect::<Vec<_>>());
        }
    }

    #[test]
    fn maps_tile() {
        let m = ThresholdMap::bayer(8);
        for (x, y) in [(0, 0), (3, 5), (7, 7)] {
            assert_eq!(m.at(x, y), m.at(x + 8, y + 16));
        }
    }
}
