//! The box mean of radius `r` with running sums: a constant cost per pixel whatever the radius.
//!
//! Horizontally, a row's prefix sums over the row extended by `r` pixels each side (through the
//! [`Edge`] mapping) give every window sum as one difference. Vertically, a running column sum
//! over the `2r + 1` horizontal sums around the output row moves down by adding the row that
//! enters and subtracting the one that leaves, recomputing those two horizontal rows rather than
//! storing them. Each parallel task is a band of output rows that starts its column sum afresh;
//! bands are at least `2r + 1` rows high, so the start-up costs no more than the band itself.
//!
//! **f64 sums, one division.** All sums are f64 and the mean is one division by `(2r + 1)²`. A
//! constant `c` (an f32) then stays exact: every partial sum is `k·c` with `k < 2^29`, which f64
//! holds exactly, and so the output is exactly `c`. Integer-valued inputs give exactly the direct
//! sum's mean (tested).

use rayon::prelude::*;

use super::super::edge::Edge;
use super::plane::Plane;

/// The mean of the `(2·radius + 1)²` pixels around each pixel of `plane`; `store` turns each
/// output row into `stride` elements of `out`.
pub(super) fn box_mean<const C: usize, S: Send>(
    plane: &Plane<C>,
    radius: usize,
    edge: Edge,
    (out, stride): (&mut [S], usize),
    store: &(impl Fn(&[[f32; C]], &mut [S]) + Sync),
) {
    let (width, height) = (plane.width, plane.height);
    let window = 2 * radius + 1;
    let tasks = 4 * rayon::current_num_threads();
    let band = height.div_ceil(tasks).max(window).min(height);
    let area = (window * window) as f64;
    out.par_chunks_mut(band * stride)
        .enumerate()
        .for_each(|(b, chunk)| {
            let mut sums = RowSums::new(width, radius);
            let mut column = vec![[0f64; C]; width];
            let mut row = vec![[0f32; C]; width];
            let y0 = (b * band) as i64;
            let r = radius as i64;
            for j in y0 - r..=y0 + r {
                sums.add(plane, edge, j, &mut column, 1.0);
            }
            for (k, out_row) in chunk.chunks_exact_mut(stride).enumerate() {
                let y = y0 + k as i64;
                if k > 0 {
                    sums.add(plane, edge, y + r, &mut column, 1.0);
                    sums.add(plane, edge, y - r - 1, &mut column, -1.0);
                }
                for (o, s) in row.iter_mut().zip(&column) {
                    *o = s.map(|v| (v / area) as f32);
                }
                store(&row, out_row);
            }
        });
}

/// Scratch for the horizontal window sums of one row.
struct RowSums<const C: usize> {
    radius: usize,
    /// `prefix[k]` is the sum of the extended row's first `k` pixels (pixel `k` of the extended
    /// row is pixel `k − radius` of the image).
    prefix: Vec<[f64; C]>,
}

impl<const C: usize> RowSums<C> {
    fn new(width: usize, radius: usize) -> RowSums<C> {
        RowSums {
            radius,
            prefix: vec![[0.0; C]; width + 2 * radius + 1],
        }
    }

    /// Adds `sign` times the horizontal window sums of row `y` (any index; `edge` maps it) to
    /// `column`.
    fn add(&mut self, plane: &Plane<C>, edge: Edge, y: i64, column: &mut [[f64; C]], sign: f64) {
        let Some(y) = edge.map(y, plane.height) else {
            return;
        };
        let src = plane.row(y);
        let r = self.radius as i64;
        let mut total = [0f64; C];
        for (k, p) in self.prefix.iter_mut().enumerate().skip(1) {
            if let Some(x) = edge.map(k as i64 - 1 - r, plane.width) {
                for c in 0..C {
                    total[c] += f64::from(src[x][c]);
                }
            }
            *p = total;
        }
        let window = 2 * self.radius + 1;
        for (x, s) in column.iter_mut().enumerate() {
            let (hi, lo) = (self.prefix[x + window], self.prefix[x]);
            for c in 0..C {
                s[c] += sign * (hi[c] - lo[c]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A seeded plane of small integers (exact in every sum).
    fn plane(width: usize, height: usize, seed: u64) -> Plane<2> {
        let mut state = seed;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 56) as f32
        };
        Plane {
            width,
            height,
            pixels: (0..width * height).map(|_| [next(), next()]).collect(),
        }
    }

    fn running(p: &Plane<2>, radius: usize, edge: Edge) -> Vec<[f32; 2]> {
        let mut out = vec![[0f32; 2]; p.pixels.len()];
        let store = |row: &[[f32; 2]], out: &mut [[f32; 2]]| out.copy_from_slice(row);
        box_mean(p, radius, edge, (&mut out, p.width), &store);
        out
    }

    /// The mean of the window summed pixel by pixel.
    fn direct(p: &Plane<2>, radius: usize, edge: Edge) -> Vec<[f32; 2]> {
        let r = radius as i64;
        let area = ((2 * r + 1) * (2 * r + 1)) as f64;
        let mut out = Vec::new();
        for y in 0..p.height as i64 {
            for x in 0..p.width as i64 {
                let mut sum = [0f64; 2];
                for j in y - r..=y + r {
                    for i in x - r..=x + r {
                        if let (Some(i), Some(j)) = (edge.map(i, p.width), edge.map(j, p.height)) {
                            let v = p.pixels[j * p.width + i];
                            sum[0] += f64::from(v[0]);
                            sum[1] += f64::from(v[1]);
                        }
                    }
                }
                out.push(sum.map(|s| (s / area) as f32));
            }
        }
        out
    }

    #[test]
    fn running_sums_equal_the_direct_box_sum_exactly() {
        for (w, h, radius) in [(17, 13, 1), (17, 13, 3), (9, 40, 5), (5, 3, 7), (1, 1, 2)] {
            let p = plane(w, h, (w * h + radius) as u64);
            for edge in Edge::ALL {
                assert_eq!(
                    running(&p, radius, edge),
                    direct(&p, radius, edge),
                    "{w}x{h} r{radius} {edge}"
                );
            }
        }
    }

    #[test]
    fn constants_stay_exact() {
        let c = [0.3f32, 1.0 / 3.0];
        let p = Plane {
            width: 31,
            height: 23,
            pixels: vec![c; 31 * 23],
        };
        for edge in [Edge::Clamp, Edge::Reflect, Edge::Wrap] {
            for radius in [1, 4, 30, 100] {
                assert!(
                    running(&p, radius, edge).iter().all(|&v| v == c),
                    "{edge} r{radius}"
                );
            }
        }
        // Transparent edges: one pixel of a 3x3 window at a corner of a 1-pixel image is inside.
        let one = Plane {
            width: 1,
            height: 1,
            pixels: vec![[9.0, 9.0]],
        };
        assert_eq!(running(&one, 1, Edge::Transparent), [[1.0, 1.0]]);
    }
}
