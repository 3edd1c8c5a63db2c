//! A separable Gaussian blur on planes of `[f64; C]` pixels, parallel over rows.
//!
//! It is its own module because more than one job needs it: the perceptual metric blurs in linear
//! light with the edge pixel repeated ([`Edge::Clamp`]), SSIM takes windowed means with the window
//! clipped to the image and renormalised ([`Edge::Clip`]), and resampling builds on the same
//! per-axis weights.
//!
//! Weights are computed once per axis and position (`Taps`): the kernel itself in the interior,
//! and near an edge the clamped or clipped window, so the inner loops never test bounds. Each
//! output is accumulated relative to the centre sample, `centre + Σ w·(x − centre)`, which equals
//! `Σ w·x` for weights summing to 1 but leaves a flat region bit-for-bit unchanged even though the
//! normalised weights sum to 1 only within rounding.

use rayon::prelude::*;

use super::error::MetricsError;

/// A normalised, symmetric 1-D Gaussian kernel.
#[derive(Debug, Clone, PartialEq)]
pub struct Kernel {
    sigma: f64,
    /// `2 * radius + 1` weights summing to 1, centre in the middle.
    weights: Vec<f64>,
}

impl Kernel {
    /// The widest blur accepted, in pixels: wider is no viewing distance any more, and its kernel
    /// would cost time and memory for nothing.
    pub const MAX_SIGMA: f64 = super::error::MAX_SIGMA;

    /// The Gaussian of standard deviation `sigma` pixels, cut at radius `ceil(3 sigma)` and
    /// normalised to sum 1. Sigma 0 is the identity (one weight, 1).
    pub fn gaussian(sigma: f64) -> Result<Kernel, MetricsError> {
        if !(0.0..=Self::MAX_SIGMA).contains(&sigma) {
            return Err(MetricsError::InvalidSigma { sigma });
        }
        let radius = (3.0 * sigma).ceil() as i64;
        if radius == 0 {
            return Ok(Kernel {
                sigma,
                weights: vec![1.0],
            });
        }
        let raw: Vec<f64> = (-radius..=radius)
            .map(|k| (-((k * k) as f64) / (2.0 * sigma * sigma)).exp())
            .collect();
        let sum: f64 = raw.iter().sum();
        Ok(Kernel {
            sigma,
            weights: raw.iter().map(|w| w / sum).collect(),
        })
    }

    /// The standard deviation in pixels.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// How many pixels the kernel reaches on each side of the centre.
    pub fn radius(&self) -> usize {
        self.weights.len() / 2
    }

    /// The weights from `-radius` to `+radius`; they sum to 1 within rounding.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
}

/// What the kernel sees beyond the image's edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Edge {
    /// The edge pixel repeats: taps past the edge add their weight to it.
    Clamp,
    /// Nothing: taps past the edge are dropped and the rest renormalised to sum 1.
    Clip,
}

/// Per-position weights along one axis of length `n`: output `i` is a weighted sum of the inputs
/// `first[i] ..` with the weights `pool[range[i]]`.
struct Taps {
    first: Vec<usize>,
    range: Vec<std::ops::Range<usize>>,
    pool: Vec<f64>,
}

impl Taps {
    fn new(kernel: &Kernel, n: usize, edge: Edge) -> Taps {
        let r = kernel.radius();
        let interior = 0..kernel.weights.len();
        let mut taps = Taps {
            first: Vec::with_capacity(n),
            range: Vec::with_capacity(n),
            pool: kernel.weights.clone(),
        };
        for i in 0..n {
            if i >= r && i + r < n {
                taps.first.push(i - r);
                taps.range.push(interior.clone());
                continue;
            }
            let (lo, hi) = (i.saturating_sub(r), (i + r).min(n - 1));
            let mut w = vec![0.0; hi - lo + 1];
            for (k, &weight) in kernel.weights.iter().enumerate() {
                // Input position of tap k, possibly outside 0..n.
                let j = (i + k) as i64 - r as i64;
                match edge {
                    Edge::Clamp => w[(j.clamp(0, n as i64 - 1) as usize) - lo] += weight,
                    Edge::Clip if (0..n as i64).contains(&j) => w[j as usize - lo] += weight,
                    Edge::Clip => {}
                }
            }
            if edge == Edge::Clip {
                let sum: f64 = w.iter().sum();
                w.iter_mut().for_each(|v| *v /= sum);
            }
            taps.first.push(lo);
            taps.range.push(taps.pool.len()..taps.pool.len() + w.len());
            taps.pool.extend(w);
        }
        taps
    }

    fn at(&self, i: usize) -> (usize, &[f64]) {
        (self.first[i], &self.pool[self.range[i].clone()])
    }
}

/// Blur a `width`×`height` row-major image: rows first, then columns.
///
/// # Panics
/// If `pixels.len() != width * height`.
pub fn blur<const C: usize>(
    pixels: &[[f64; C]],
    width: usize,
    height: usize,
    kernel: &Kernel,
    edge: Edge,
) -> Vec<[f64; C]> {
    blur_rows(pixels, width, height, kernel, edge, |_, row| row.to_vec()).concat()
}

/// Blur like [`blur`], but hand each blurred row `(y, row)` to `f` instead of keeping it, and
/// return `f`'s results in row order: a caller that reduces rows (a mean, per-pixel differences)
/// never holds the blurred image.
///
/// # Panics
/// If `pixels.len() != width * height`.
pub fn blur_rows<const C: usize, T, F>(
    pixels: &[[f64; C]],
    width: usize,
    height: usize,
    kernel: &Kernel,
    edge: Edge,
    f: F,
) -> Vec<T>
where
    T: Send,
    F: Fn(usize, &[[f64; C]]) -> T + Sync,
{
    assert_eq!(
        pixels.len(),
        width * height,
        "blur: pixels must be width * height"
    );
    if pixels.is_empty() {
        return Vec::new();
    }
    let across = Taps::new(kernel, width, edge);
    let down = Taps::new(kernel, height, edge);

    let mut horizontal = vec![[0.0; C]; pixels.len()];
    horizontal
        .par_chunks_mut(width)
        .zip(pixels.par_chunks(width))
        .for_each(|(out, row)| {
            for (x, o) in out.iter_mut().enumerate() {
                let (first, weights) = across.at(x);
                let centre = row[x];
                *o = centre;
                for (w, v) in weights.iter().zip(&row[first..]) {
                    for c in 0..C {
                        o[c] += w * (v[c] - centre[c]);
                    }
                }
            }
        });

    (0..height)
        .into_par_iter()
        .map_init(
            || vec![[0.0; C]; width],
            |out, y| {
                let (first, weights) = down.at(y);
                let centre = &horizontal[y * width..(y + 1) * width];
                out.copy_from_slice(centre);
                // Tap by tap over whole rows, so memory is read in order.
                for (k, w) in weights.iter().enumerate() {
                    let src = &horizontal[(first + k) * width..(first + k + 1) * width];
                    for ((o, v), m) in out.iter_mut().zip(src).zip(centre) {
                        for c in 0..C {
                            o[c] += w * (v[c] - m[c]);
                        }
                    }
                }
                f(y, out)
            },
        )
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_sum_to_one_and_radius_is_three_sigma() {
        for (sigma, radius) in [
            (0.0, 0),
            (0.3, 1),
            (1.0, 3),
            (1.5, 5),
            (2.2, 7),
            (100.0, 300),
        ] {
            let k = Kernel::gaussian(sigma).unwrap();
            assert_eq!(k.radius(), radius, "sigma {sigma}");
            let sum: f64 = k.weights().iter().sum();
            assert!((sum - 1.0).abs() < 1e-14, "sigma {sigma}: sum {sum}");
            let w = k.weights();
            assert!(w.iter().zip(w.iter().rev()).all(|(a, b)| a == b));
        }
        // sigma 1: the centre weight is 1 / sum_{k=-3..3} exp(-k^2/2).
        let expect =
            1.0 / (1.0 + 2.0 * (-0.5f64).exp() + 2.0 * (-2.0f64).exp() + 2.0 * (-4.5f64).exp());
        assert!((Kernel::gaussian(1.0).unwrap().weights()[3] - expect).abs() < 1e-15);
    }

    #[test]
    fn invalid_sigmas_are_refused() {
        for sigma in [-0.5, f64::NAN, f64::INFINITY, 100.5] {
            assert!(matches!(
                Kernel::gaussian(sigma),
                Err(MetricsError::InvalidSigma { .. })
            ));
        }
    }

    #[test]
    fn flat_image_is_unchanged_bit_for_bit() {
        let px = [0.123_456_789, 1.0 / 3.0, 0.9];
        let img = vec![px; 13 * 7];
        for edge in [Edge::Clamp, Edge::Clip] {
            for sigma in [0.7, 1.0, 2.5, 40.0] {
                let k = Kernel::gaussian(sigma).unwrap();
                assert!(blur(&img, 13, 7, &k, edge).iter().all(|p| *p == px));
            }
        }
    }

    #[test]
    fn sigma_zero_is_the_identity() {
        let img: Vec<[f64; 1]> = (0..20).map(|i| [f64::from(i).sin()]).collect();
        assert_eq!(
            blur(&img, 5, 4, &Kernel::gaussian(0.0).unwrap(), Edge::Clamp),
            img
        );
    }

    #[test]
    fn impulse_spreads_into_the_kernel_product() {
        // One bright pixel far from the edges: the output is w[dx] * w[dy] around it.
        let (w, h) = (15, 15);
        let mut img = vec![[0.0]; w * h];
        img[7 * w + 7] = [1.0];
        let k = Kernel::gaussian(1.0).unwrap();
        let out = blur(&img, w, h, &k, Edge::Clamp);
        for dy in 0..7 {
            for dx in 0..7 {
                let got = out[(4 + dy) * w + 4 + dx][0];
                let want = k.weights()[dx] * k.weights()[dy];
                assert!((got - want).abs() < 1e-15, "({dx},{dy}): {got} vs {want}");
            }
        }
        assert!((out.iter().map(|p| p[0]).sum::<f64>() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn edges_clamp_or_clip() {
        // A 1-pixel-high ramp 0, 1, 2, 3: at x = 0 clamping sees 0 to the left, clipping nothing.
        let img = [[0.0], [1.0], [2.0], [3.0]];
        let k = Kernel::gaussian(0.5).unwrap(); // radius 2
        let w = k.weights();
        let clamp = blur(&img, 4, 1, &k, Edge::Clamp);
        assert!((clamp[0][0] - (w[3] + 2.0 * w[4])).abs() < 1e-15);
        let clip = blur(&img, 4, 1, &k, Edge::Clip);
        let kept = w[2] + w[3] + w[4];
        assert!((clip[0][0] - (w[3] + 2.0 * w[4]) / kept).abs() < 1e-15);
    }
}
