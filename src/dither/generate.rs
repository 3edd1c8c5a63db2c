//! Palette generation from an image (`--colors N`): median cut in Oklab, then k-means
//! refinement, both on a histogram of the image, so the cost after one pass over the pixels does
//! not depend on the image size.
//!
//! 1. If the image has at most N distinct colours, those are the palette: the image is then
//!    reproduced exactly.
//! 2. Otherwise colours are binned at 6 bits per channel (262 144 bins); each bin keeps its pixel
//!    count and mean colour, which becomes a weighted point in Oklab.
//! 3. Median cut: the box with the largest weighted squared error is split across its widest
//!    axis (largest weighted variance) at the weighted median, until there are N boxes.
//! 4. k-means (`Quantizer::KMeans`): Lloyd iterations from the boxes' means, each point weighted
//!    by its pixel count, so the palette minimises the summed squared Oklab error of the pixels.
//!    The nearest-centroid scan runs in lightness order and stops when lightness alone is farther
//!    than the best so far.
//!
//! Everything is deterministic: no sampling, ties broken by index, so the same image gives the
//! same palette with any seed and any thread count.

use std::borrow::Cow;
use std::collections::HashMap;

use image::{DynamicImage, RgbImage};
use multiversion::multiversion;
use palette::convert::FromColorUnclamped;
use palette::{LinSrgb, Oklab};
use rayon::prelude::*;

use super::error::DitherError;
use super::palettes::Palette;
use crate::color::srgb;

/// How `--colors N` chooses the palette.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Quantizer {
    /// Median cut only: fast, keeps rare colours, averages within boxes.
    MedianCut,
    /// Median cut refined by k-means: lower error (the default).
    #[default]
    KMeans,
}

/// Bits kept per channel in the histogram.
const BITS: u32 = 6;
/// At most this many Lloyd iterations.
const MAX_ITERATIONS: usize = 24;
/// Stop when no centroid moves more than this (Oklab units; an 8-bit level is about 0.002).
const CONVERGED: f32 = 2e-4;

/// A weighted colour in Oklab.
#[derive(Debug, Clone, Copy)]
struct Point {
    lab: [f32; 3],
    weight: f32,
}

/// A palette of at most `n` colours (1..=256) for `img`, ignoring pixels whose `opaque` entry
/// is false.
pub fn generate(
    img: &DynamicImage,
    opaque: Option<&[bool]>,
    n: usize,
    quantizer: Quantizer,
) -> Result<Palette, DitherError> {
    if !(1..=256).contains(&n) {
        return Err(DitherError::ColorCount(n));
    }
    // Borrow the pixels when they are RGB8 already (a 4096² image is 48 MiB).
    let rgb: Cow<RgbImage> = match img {
        DynamicImage::ImageRgb8(buf) => Cow::Borrowed(buf),
        _ => Cow::Owned(img.to_rgb8()),
    };
    let raw = rgb.as_raw().as_slice();
    if opaque.is_some_and(|m| !m.iter().any(|&o| o)) {
        // Every pixel is transparent: any one colour will do.
        return Palette::new("generated", vec![[0; 3]]);
    }
    if let Some(colors) = few_distinct(raw, opaque, n) {
        return Palette::new("generated", colors);
    }
    let mut points = histogram(raw, opaque);
    let mut centroids = median_cut(&mut points, n);
    if quantizer == Quantizer::KMeans {
        kmeans(&points, &mut centroids);
    }
    let mut colors: Vec<[u8; 3]> = centroids.iter().map(|&c| to_srgb8(c)).collect();
    colors.sort_by_key(|&c| {
        let lab = to_oklab(c);
        (ordered(lab[0]), ordered(lab[1]), ordered(lab[2]))
    });
    colors.dedup();
    Palette::new("generated", colors)
}

/// A sortable key for a finite float.
fn ordered(v: f32) -> i64 {
    (v as f64 * 1e9) as i64
}

/// The distinct colours of the kept pixels in first-seen order, if there are at most `n`.
fn few_distinct(raw: &[u8], opaque: Option<&[bool]>, n: usize) -> Option<Vec<[u8; 3]>> {
    let mut seen = HashMap::new();
    for (i, p) in raw.chunks_exact(3).enumerate() {
        if opaque.is_some_and(|m| !m[i]) {
            continue;
        }
        let p = [p[0], p[1], p[2]];
        if !seen.contains_key(&p) {
            if seen.len() == n {
                return None;
            }
            let order = seen.len();
            seen.insert(p, order);
        }
    }
    let mut colors: Vec<([u8; 3], usize)> = seen.into_iter().collect();
    colors.sort_by_key(|c| c.1);
    Some(colors.into_iter().map(|c| c.0).collect())
}

fn to_oklab(c: [u8; 3]) -> [f32; 3] {
    let [r, g, b] = c.map(|v| srgb::decode_table_u8()[v as usize]);
    let lab = Oklab::from_color_unclamped(LinSrgb::new(r, g, b));
    [lab.l, lab.a, lab.b]
}

fn to_srgb8([l, a, b]: [f32; 3]) -> [u8; 3] {
    let lin = LinSrgb::from_color_unclamped(Oklab::new(l, a, b));
    [lin.red, lin.green, lin.blue].map(|v| (srgb::encode(v.clamp(0.0, 1.0)) * 255.0).round() as u8)
}

/// Pixels per histogram part: its u32 sums of the 2 low bits per channel cannot overflow.
const PART_PIXELS: usize = 1 << 24;

/// The count at which a packed histogram bin moves to the wide one: its 16-bit sums of 2-bit
/// values cannot overflow below it.
const SPILL: u64 = 0xffff / ((1 << (8 - BITS)) - 1);

/// Add a packed histogram bin (count and three sums in 16-bit fields) to its wide form, and
/// empty it.
fn spill(wide: &mut [u32; 4], packed: &mut u64) {
    for (c, w) in wide.iter_mut().enumerate() {
        *w += (*packed >> (16 * c) & 0xffff) as u32;
    }
    *packed = 0;
}

/// Binned colours (the kept pixels of packed RGB `raw`) as weighted Oklab points, in bin order.
fn histogram(raw: &[u8], opaque: Option<&[bool]>) -> Vec<Point> {
    let bins = 1usize << (3 * BITS);
    let shift = 8 - BITS;
    let low = (1u8 << shift) - 1;
    let pixels = raw.len() / 3;
    // Parts of at most PART_PIXELS, at least one per thread; each bin holds the count and the
    // sums of the bits below the bin's (so u32 suffices): [count, r, g, b].
    let parts = pixels
        .div_ceil(PART_PIXELS)
        .max(rayon::current_num_threads());
    let part_len = pixels.div_ceil(parts).max(1);
    let partial: Vec<Vec<[u32; 4]>> = raw
        .par_chunks(part_len * 3)
        .enumerate()
        .map(|(k, part)| {
            // Each bin's running count and sums packed in the 16-bit fields of a u64, count
            // lowest, so a pixel is one addition into a table half the size (2 MiB, which
            // mostly stays in L2); a bin whose count reaches SPILL (whose sums could then
            // overflow next) moves to the wide table. The sums are integers: the totals are
            // the same.
            let mut packed = vec![0u64; bins];
            let mut wide = vec![[0u32; 4]; bins];
            for (j, p) in part.chunks_exact(3).enumerate() {
                if opaque.is_some_and(|m| !m[k * part_len + j]) {
                    continue;
                }
                let key = ((p[0] >> shift) as usize) << (2 * BITS)
                    | ((p[1] >> shift) as usize) << BITS
                    | (p[2] >> shift) as usize;
                let e = &mut packed[key];
                *e += 1
                    | ((p[0] & low) as u64) << 16
                    | ((p[1] & low) as u64) << 32
                    | ((p[2] & low) as u64) << 48;
                if *e & 0xffff == SPILL {
                    spill(&mut wide[key], e);
                }
            }
            for (w, e) in wide.iter_mut().zip(&mut packed) {
                spill(w, e);
            }
            wide
        })
        .collect();
    let mut total = vec![[0u64; 4]; bins];
    for part in partial {
        for (t, p) in total.iter_mut().zip(part) {
            for c in 0..4 {
                t[c] += p[c] as u64;
            }
        }
    }
    total
        .par_iter()
        .enumerate()
        .filter(|(_, e)| e[0] > 0)
        .map(|(key, e)| {
            let base = [
                key >> (2 * BITS),
                key >> BITS & ((1 << BITS) - 1),
                key & ((1 << BITS) - 1),
            ];
            let mean = [0, 1, 2]
                .map(|c| ((base[c] << shift) as f64 + e[c + 1] as f64 / e[0] as f64) as f32);
            let [r, g, b] = mean.map(|v| srgb::decode(v / 255.0));
            let lab = Oklab::from_color_unclamped(LinSrgb::new(r, g, b));
            Point {
                lab: [lab.l, lab.a, lab.b],
                weight: e[0] as f32,
            }
        })
        .collect()
}

/// Weighted mean and weighted squared error of `points`.
fn stats(points: &[Point]) -> ([f32; 3], f64) {
    let w: f64 = points.iter().map(|p| p.weight as f64).sum();
    let mean: [f64; 3] = std::array::from_fn(|a| {
        points
            .iter()
            .map(|p| p.lab[a] as f64 * p.weight as f64)
            .sum::<f64>()
            / w
    });
    let sse = points
        .iter()
        .map(|p| {
            p.weight as f64
                * (0..3)
                    .map(|a| (p.lab[a] as f64 - mean[a]).powi(2))
                    .sum::<f64>()
        })
        .sum();
    (mean.map(|m| m as f32), sse)
}

/// Split `points` (reordered in place) into at most `n` boxes; their weighted means.
fn median_cut(points: &mut [Point], n: usize) -> Vec<[f32; 3]> {
    // Each box: its range in `points` and its squared error.
    let mut boxes = vec![(0..points.len(), stats(points).1)];
    while boxes.len() < n {
        let Some((pick, _)) = boxes
            .iter()
            .enumerate()
            .filter(|(_, b)| b.0.len() > 1 && b.1 > 0.0)
            .max_by(|a, b| a.1.1.total_cmp(&b.1.1))
        else {
            break;
        };
        let range = boxes[pick].0.clone();
        let part = &mut points[range.clone()];
        let (mean, _) = stats(part);
        let variance = |a: usize| {
            part.iter()
                .map(|p| {
                    p.weight as f64 * (p.lab[a] - mean[a]) as f64 * (p.lab[a] - mean[a]) as f64
                })
                .sum::<f64>()
        };
        let axis = (0..3)
            .max_by(|&a, &b| variance(a).total_cmp(&variance(b)))
            .expect("3 axes");
        part.sort_by(|p, q| p.lab[axis].total_cmp(&q.lab[axis]));
        let half: f64 = part.iter().map(|p| p.weight as f64).sum::<f64>() / 2.0;
        let mut acc = 0.0;
        let mut cut = part.len() - 1;
        for (i, p) in part.iter().enumerate() {
            acc += p.weight as f64;
            if acc >= half {
                cut = i + 1;
                break;
            }
        }
        let cut = cut.clamp(1, part.len() - 1);
        let (lo, hi) = (range.start..range.start + cut, range.start + cut..range.end);
        boxes[pick] = (lo.clone(), stats(&points[lo]).1);
        boxes.push((hi.clone(), stats(&points[hi]).1));
    }
    boxes
        .iter()
        .map(|b| stats(&points[b.0.clone()]).0)
        .collect()
}

/// Index of the centroid nearest to `q`; `order` lists centroid indices by lightness and
/// `lightness` their sorted lightness values.
fn nearest_centroid(
    q: [f32; 3],
    centroids: &[[f32; 3]],
    order: &[usize],
    lightness: &[f32],
) -> usize {
    let d2 = |c: &[f32; 3]| (0..3).map(|a| (q[a] - c[a]).powi(2)).sum::<f32>();
    let start = lightness.partition_point(|&l| l < q[0]);
    let mut best = (f32::INFINITY, usize::MAX);
    let (mut down, mut up) = (start, start);
    loop {
        let below = down.checked_sub(1).map(|i| (q[0] - lightness[i]).powi(2));
        let above = (up < order.len()).then(|| (lightness[up] - q[0]).powi(2));
        // Visit the side whose lightness is closer; stop when both are farther than the best.
        let go_down = match (below, above) {
            (Some(b), Some(a)) => b <= a,
            (Some(_), None) => true,
            (None, Some(_)) => false,
            (None, None) => break,
        };
        let (i, gap) = if go_down {
            down -= 1;
            (order[down], below.expect("checked"))
        } else {
            up += 1;
            (order[up - 1], above.expect("checked"))
        };
        if gap > best.0 {
            if go_down {
                down = 0;
            } else {
                up = order.len();
            }
            continue;
        }
        let d = d2(&centroids[i]);
        if d < best.0 || (d == best.0 && i < best.1) {
            best = (d, i);
        }
    }
    best.1
}

/// Points whose nearest centroids are found together.
const GROUP: usize = 16;
/// Up to this many centroids, [`nearest_of_all`] compares every one (a sixteen-point group at
/// a time, which the compiler vectorises; with the histogram's packing, palette generation
/// on the 4096² photo went from 170–185 to 113–115 ms on one thread, BENCHMARKS.md); beyond,
/// [`nearest_centroid`]'s search skips most.
const SCAN_ALL: usize = 32;

/// For each of `group`'s points (at most [`GROUP`]; the rest of the result is 0), the index of
/// the nearest centroid: the same distance, summed in the same order, and the same tie rule
/// (the lowest index) as [`nearest_centroid`]. Compiled also for AVX-512 and AVX2, chosen at
/// run time: a group is then one or two registers per channel (no fused multiply-adds, so the
/// same bits).
#[multiversion(targets("x86_64+avx512f+avx512bw+avx512vl+avx512dq+avx2", "x86_64+avx2"))]
fn nearest_of_all(group: &[Point], centroids: &[[f32; 3]]) -> [usize; GROUP] {
    let q: [[f32; GROUP]; 3] =
        std::array::from_fn(|a| std::array::from_fn(|i| group.get(i).map_or(0.0, |p| p.lab[a])));
    let mut best = [f32::INFINITY; GROUP];
    let mut index = [0u32; GROUP];
    for (c, centroid) in centroids.iter().enumerate() {
        for i in 0..GROUP {
            let d = (q[0][i] - centroid[0]).powi(2)
                + (q[1][i] - centroid[1]).powi(2)
                + (q[2][i] - centroid[2]).powi(2);
            if d < best[i] {
                best[i] = d;
                index[i] = c as u32;
            }
        }
    }
    index.map(|i| i as usize)
}

/// Lloyd's iterations on weighted points, starting from `centroids`.
fn kmeans(points: &[Point], centroids: &mut [[f32; 3]]) {
    for _ in 0..MAX_ITERATIONS {
        let mut order: Vec<usize> = (0..centroids.len()).collect();
        order.sort_by(|&a, &b| centroids[a][0].total_cmp(&centroids[b][0]).then(a.cmp(&b)));
        let lightness: Vec<f32> = order.iter().map(|&i| centroids[i][0]).collect();
        let k = centroids.len();
        let sums = points
            .par_chunks(4096)
            .map(|chunk| {
                let mut s = vec![[0f64; 4]; k];
                for group in chunk.chunks(GROUP) {
                    let nearest = if k <= SCAN_ALL {
                        nearest_of_all(group, centroids)
                    } else {
                        std::array::from_fn(|i| {
                            group.get(i).map_or(0, |p| {
                                nearest_centroid(p.lab, centroids, &order, &lightness)
                            })
                        })
                    };
                    for (p, &c) in group.iter().zip(&nearest) {
                        let w = p.weight as f64;
                        s[c][0] += w;
                        for a in 0..3 {
                            s[c][a + 1] += w * p.lab[a] as f64;
                        }
                    }
                }
                s
            })
            .reduce(
                || vec![[0f64; 4]; k],
                |mut a, b| {
                    for (x, y) in a.iter_mut().zip(b) {
                        for c in 0..4 {
                            x[c] += y[c];
                        }
                    }
                    a
                },
            );
        let mut moved: f32 = 0.0;
        for (c, s) in centroids.iter_mut().zip(sums) {
            // A centroid that lost all its points stays where it is.
            if s[0] > 0.0 {
                let next = [1, 2, 3].map(|a| (s[a] / s[0]) as f32);
                moved = moved.max((0..3).map(|a| (next[a] - c[a]).abs()).fold(0.0, f32::max));
                *c = next;
            }
        }
        if moved < CONVERGED {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng, rngs::StdRng};

    use super::*;

    fn noisy_image(seed: u64) -> DynamicImage {
        let mut rng = StdRng::seed_from_u64(seed);
        image::RgbImage::from_fn(96, 64, |x, y| {
            let base = [x as f32 * 2.6, y as f32 * 3.9, 128.0];
            image::Rgb(base.map(|b| (b + rng.random_range(-20.0..20.0)).clamp(0.0, 255.0) as u8))
        })
        .into()
    }

    fn sse(img: &DynamicImage, palette: &Palette) -> f64 {
        let labs: Vec<[f32; 3]> = palette.colors().iter().map(|&c| to_oklab(c)).collect();
        img.to_rgb8()
            .pixels()
            .map(|p| {
                let q = to_oklab(p.0);
                labs.iter()
                    .map(|c| (0..3).map(|a| ((q[a] - c[a]) as f64).powi(2)).sum::<f64>())
                    .fold(f64::INFINITY, f64::min)
            })
            .sum()
    }

    #[test]
    fn few_colours_are_kept_exactly() {
        let img: DynamicImage =
            image::RgbImage::from_fn(8, 8, |x, _| image::Rgb([x as u8 * 30, 7, 9])).into();
        let p = generate(&img, None, 8, Quantizer::KMeans).unwrap();
        assert_eq!(p.len(), 8);
        assert_eq!(p.colors()[3], [90, 7, 9]);
    }

    #[test]
    fn kmeans_lowers_the_error_of_median_cut_and_never_exceeds_n() {
        let img = noisy_image(1);
        for n in [2, 5, 16, 64] {
            let mc = generate(&img, None, n, Quantizer::MedianCut).unwrap();
            let km = generate(&img, None, n, Quantizer::KMeans).unwrap();
            assert!(mc.len() <= n && km.len() <= n);
            let (e_mc, e_km) = (sse(&img, &mc), sse(&img, &km));
            assert!(e_km <= e_mc, "{n}: k-means {e_km} > median cut {e_mc}");
        }
    }

    #[test]
    fn a_bin_of_more_pixels_than_its_packed_sums_hold_keeps_its_mean() {
        // 60 000 pixels in one bin, half at its low corner and half at its high one (far past
        // the packed fields' SPILL count), against the same two colours once each.
        let many: Vec<u8> = [[0u8, 1, 2], [3, 2, 1]]
            .iter()
            .flat_map(|c| std::iter::repeat_n(*c, 30_000).flatten())
            .collect();
        let (big, small) = (histogram(&many, None), histogram(&[0, 1, 2, 3, 2, 1], None));
        assert_eq!((big.len(), small.len()), (1, 1));
        assert_eq!((big[0].weight, small[0].weight), (60_000.0, 2.0));
        assert_eq!(big[0].lab, small[0].lab);
    }

    #[test]
    fn deterministic_and_counts_checked() {
        let img = noisy_image(2);
        let a = generate(&img, None, 16, Quantizer::KMeans).unwrap();
        assert_eq!(a, generate(&img, None, 16, Quantizer::KMeans).unwrap());
        assert_eq!(a.len(), 16);
        assert_eq!(generate(&img, None, 1, Quantizer::KMeans).unwrap().len(), 1);
        assert_eq!(
            generate(&img, None, 0, Quantizer::KMeans)
                .unwrap_err()
                .to_string(),
            "--colors 0: expected 2 to 256"
        );
        assert!(generate(&img, None, 257, Quantizer::KMeans).is_err());
    }

    #[test]
    fn both_nearest_centroid_scans_are_the_full_scan() {
        let mut rng = StdRng::seed_from_u64(3);
        let mut centroids: Vec<[f32; 3]> = (0..40)
            .map(|_| {
                [
                    rng.random(),
                    rng.random_range(-0.3..0.3),
                    rng.random_range(-0.3..0.3),
                ]
            })
            .collect();
        // An exact tie: the lower index wins in every scan.
        centroids[31] = centroids[7];
        let (mut group, mut size) = (Vec::new(), 1);
        let mut order: Vec<usize> = (0..40).collect();
        order.sort_by(|&a, &b| centroids[a][0].total_cmp(&centroids[b][0]));
        let lightness: Vec<f32> = order.iter().map(|&i| centroids[i][0]).collect();
        for _ in 0..20_000 {
            let q = [
                rng.random_range(-0.1..1.1),
                rng.random_range(-0.4..0.4),
                rng.random_range(-0.4..0.4),
            ];
            let full = (0..40)
                .min_by(|&a, &b| {
                    let d = |i: usize| {
                        (0..3)
                            .map(|k| (q[k] - centroids[i][k]).powi(2))
                            .sum::<f32>()
                    };
                    d(a).total_cmp(&d(b))
                })
                .unwrap();
            assert_eq!(nearest_centroid(q, &centroids, &order, &lightness), full);
            group.push((
                Point {
                    lab: q,
                    weight: 1.0,
                },
                full,
            ));
            // Groups of every length up to 16.
            if group.len() == size {
                size = size % GROUP + 1;
                let points: Vec<Point> = group.iter().map(|g| g.0).collect();
                let found = nearest_of_all(&points, &centroids);
                for (i, g) in group.drain(..).enumerate() {
                    assert_eq!(found[i], g.1);
                }
            }
        }
        let ties = centroids[7];
        let on_tie = nearest_of_all(
            &[Point {
                lab: ties,
                weight: 1.0,
            }],
            &centroids,
        );
        assert_eq!(on_tie[0], 7);
    }
}
