//! A 2-D kernel applied directly: every output pixel is the weighted sum of the `w × h` pixels
//! under the kernel, as written (correlation), with the kernel's centre on the pixel.
//!
//! The source is first copied into a plane grown by the kernel's reach on every side, the border
//! filled through the [`Edge`] mapping (transparent black for [`Edge::Transparent`]), so the
//! inner loop never tests a bound and every tap is a multiply-add over a whole contiguous row.
//!
//! **Relative to the centre.** Each output is accumulated as `S·c + Σ k·(v − c)`, `c` the pixel
//! under the kernel's centre and `S` the kernel's sum (exactly 1 for a normalised kernel): equal
//! to `Σ k·v`, but a constant region gives `S·c` exactly, whatever the rounding of the weights,
//! so a normalised kernel leaves it bit for bit unchanged, in float images too (the same device
//! as the metrics' blur, `crate::metrics::blur`).

use rayon::prelude::*;

use super::super::edge::Edge;
use super::kernel_text::Kernel;
use super::plane::Plane;

/// `plane` correlated with `kernel` (whose weights sum to `sum`); `store` turns each output row
/// into `stride` elements of `out`.
pub(super) fn correlate<const C: usize, S: Send>(
    plane: &Plane<C>,
    (kernel, sum): (&Kernel, f64),
    edge: Edge,
    (out, stride): (&mut [S], usize),
    store: &(impl Fn(&[[f32; C]], &mut [S]) + Sync),
) {
    let (rx, ry) = (kernel.width() / 2, kernel.height() / 2);
    let padded = pad(plane, (rx, ry), edge);
    let padded_w = plane.width + 2 * rx;
    let taps: Vec<(usize, usize, f32)> = (0..kernel.height())
        .flat_map(|j| (0..kernel.width()).map(move |i| (i, j)))
        .map(|(i, j)| (i, j, kernel.get(i, j) as f32))
        .filter(|&(_, _, k)| k != 0.0)
        .collect();
    let sum = sum as f32;
    let width = plane.width;
    out.par_chunks_mut(stride).enumerate().for_each_init(
        || vec![[0f32; C]; width],
        |acc, (y, out_row)| {
            let row = |j: usize| &padded[(y + j) * padded_w..(y + j) * padded_w + padded_w];
            let centre = &row(ry)[rx..rx + width];
            acc.fill([0.0; C]);
            for &(i, j, k) in &taps {
                let src = &row(j)[i..i + width];
                for ((a, v), c) in acc.iter_mut().zip(src).zip(centre) {
                    for ch in 0..C {
                        a[ch] += k * (v[ch] - c[ch]);
                    }
                }
            }
            for (a, c) in acc.iter_mut().zip(centre) {
                for ch in 0..C {
                    a[ch] += sum * c[ch];
                }
            }
            store(acc, out_row);
        },
    );
}

/// The plane grown by `(rx, ry)` pixels on each side, the border read through `edge`.
fn pad<const C: usize>(plane: &Plane<C>, (rx, ry): (usize, usize), edge: Edge) -> Vec<[f32; C]> {
    let (w, h) = (plane.width, plane.height);
    let padded_w = w + 2 * rx;
    let columns: Vec<Option<usize>> = (0..padded_w)
        .map(|x| edge.map(x as i64 - rx as i64, w))
        .collect();
    let mut padded = vec![[0f32; C]; padded_w * (h + 2 * ry)];
    padded
        .par_chunks_mut(padded_w)
        .enumerate()
        .for_each(|(y, out)| {
            let Some(src_y) = edge.map(y as i64 - ry as i64, h) else {
                return;
            };
            let src = plane.row(src_y);
            for (o, x) in out.iter_mut().zip(&columns) {
                if let Some(x) = *x {
                    *o = src[x];
                }
            }
        });
    padded
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plane(width: usize, values: &[f32]) -> Plane<1> {
        Plane {
            width,
            height: values.len() / width,
            pixels: values.iter().map(|&v| [v]).collect(),
        }
    }

    fn apply(p: &Plane<1>, text: &str, normalize: bool, edge: Edge) -> Vec<f32> {
        let mut k = Kernel::parse(text).unwrap();
        if normalize {
            k = k.normalized().unwrap();
        }
        let sum = if normalize { 1.0 } else { k.sum() };
        let mut out = vec![0f32; p.pixels.len()];
        let store = |row: &[[f32; 1]], out: &mut [f32]| {
            for (o, v) in out.iter_mut().zip(row) {
                *o = v[0];
            }
        };
        correlate(p, (&k, sum), edge, (&mut out, p.width), &store);
        out
    }

    #[test]
    fn the_kernel_is_laid_over_the_image_as_written() {
        // A single 1 at the centre of a 3x3 image, an asymmetric kernel: the output is the
        // kernel flipped (each output reads its neighbour in the kernel's direction).
        let p = plane(3, &[0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
        let out = apply(&p, "1 2 3; 4 5 6; 7 8 9", false, Edge::Transparent);
        assert_eq!(out, [9.0, 8.0, 7.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.0]);
    }

    #[test]
    fn each_edge_mode_reads_what_the_mapping_says() {
        // Row 1 2 3 with "1 0 0" (the left neighbour): clamp reads 1, reflect 1, wrap 3,
        // transparent 0 left of the first pixel.
        let p = plane(3, &[1.0, 2.0, 3.0]);
        let left = |edge| apply(&p, "1 0 0", false, edge);
        assert_eq!(left(Edge::Clamp), [1.0, 1.0, 2.0]);
        assert_eq!(left(Edge::Reflect), [1.0, 1.0, 2.0]);
        assert_eq!(left(Edge::Wrap), [3.0, 1.0, 2.0]);
        assert_eq!(left(Edge::Transparent), [0.0, 1.0, 2.0]);
        // A kernel wider than the image wraps around it more than once.
        assert_eq!(
            apply(&p, "1 0 0 0 0 0 0", false, Edge::Wrap),
            [1.0, 2.0, 3.0]
        );
    }

    #[test]
    fn constants_stay_exact_and_sums_scale() {
        let c = 0.123_456_79_f32;
        let p = plane(5, &[c; 20]);
        for edge in [Edge::Clamp, Edge::Reflect, Edge::Wrap] {
            for k in [
                "1 2 1; 2 4 2; 1 2 1",
                "0 -1 0; -1 5 -1; 0 -1 0",
                "0.1 0.7 0.2",
            ] {
                assert!(
                    apply(&p, k, true, edge).iter().all(|&v| v == c),
                    "{k} {edge}"
                );
            }
        }
        // Not normalised: a constant is multiplied by the sum, 16 here.
        assert_eq!(
            apply(&p, "1 2 1; 2 4 2; 1 2 1", false, Edge::Clamp)[7],
            16.0 * c
        );
        // An edge detector on a constant gives exactly 0.
        assert!(
            apply(&p, "0 1 0; 1 -4 1; 0 1 0", false, Edge::Reflect)
                .iter()
                .all(|&v| v == 0.0)
        );
    }
}
