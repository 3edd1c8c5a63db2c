//! Antialiasing: where in a pixel its camera rays go.
//!
//! One sample per pixel is the pixel centre, exactly, so the course's reference renders still
//! match. N > 1 samples are **multi-jittered** (Chiu, Shirley and Wang 1994, with Kensler's
//! shuffles): the pixel is split into the most nearly square grid of `cols × rows = N` cells with
//! one jittered sample per cell, and the samples are also an N-rook pattern (each of the N thin
//! columns and N thin rows holds one sample), so a prime N (a 1×N grid) is still stratified along
//! both axes. The pixel's colour is the plain mean of its samples in linear light (a box filter
//! over the pixel's area).
//!
//! Every pixel draws its jitter from its own generator, seeded from a hash of (x, y, seed); the
//! samples are then taken in index order. A pixel's value therefore depends only on its
//! coordinates, N, the seed and the scene: not on the thread that traced it, the tile it was in,
//! or which process rendered which part, which is what makes a split render merge bit for bit.
//! The generator is ChaCha8 (`rand_chacha`), whose stream is specified and platform-independent,
//! so parts rendered on different machines agree too.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How each pixel is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sampling {
    samples: u32,
    seed: u64,
}

impl Default for Sampling {
    /// One sample at the pixel centre.
    fn default() -> Self {
        Sampling {
            samples: 1,
            seed: 0,
        }
    }
}

/// The largest number of samples per pixel accepted.
pub const MAX_SAMPLES: u32 = 1 << 16;

/// The one sub-pixel position of a single sample: the pixel's centre.
pub const CENTRE: [f64; 2] = [0.5, 0.5];

/// Samples per pixel outside `1..=MAX_SAMPLES`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("samples per pixel: expected 1 to {MAX_SAMPLES}, found {0}")]
pub struct SamplesError(pub u32);

impl Sampling {
    /// `samples` per pixel (1 = the centre only), jittered from `seed`.
    pub fn new(samples: u32, seed: u64) -> Result<Sampling, SamplesError> {
        if samples == 0 || samples > MAX_SAMPLES {
            return Err(SamplesError(samples));
        }
        Ok(Sampling { samples, seed })
    }

    /// Samples per pixel.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// The jitter seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Whether more than one sample is taken (the plan then names antialiasing).
    pub fn antialiased(&self) -> bool {
        self.samples > 1
    }

    /// The stratification grid, `(cols, rows)` with `cols · rows = N` and `cols ≤ rows` as close
    /// as N's divisors allow.
    pub fn grid(&self) -> (u32, u32) {
        let n = self.samples;
        let cols = (1..=n.isqrt())
            .rev()
            .find(|&c| n.is_multiple_of(c))
            .unwrap_or(1);
        (cols, n / cols)
    }

    /// The sub-pixel positions (each coordinate in [0, 1)) of pixel (x, y)'s samples, in sample
    /// order, into `out` (cleared first).
    pub fn offsets(&self, x: u32, y: u32, out: &mut Vec<[f64; 2]>) {
        out.clear();
        if self.samples == 1 {
            out.push(CENTRE);
            return;
        }
        let mut rng = ChaCha8Rng::seed_from_u64(pixel_seed(x, y, self.seed));
        let (m, n) = self.grid();
        let total = f64::from(self.samples);
        // Canonical arrangement: cell (i, j) holds the sample of thin column i·n + j and thin
        // row j·m + i, so each of the N thin columns and N thin rows is used once.
        for j in 0..n {
            for i in 0..m {
                let sx = f64::from(i * n + j) + rng.random::<f64>();
                let sy = f64::from(j * m + i) + rng.random::<f64>();
                out.push([sx / total, sy / total]);
            }
        }
        // Shuffle x among the cells of each grid column, then y among the cells of each grid
        // row: each swap keeps every sample in its cell and every thin column and row used once.
        let at = |i: u32, j: u32| (j * m + i) as usize;
        for axis in [0, 1] {
            let (lines, cells) = if axis == 0 { (m, n) } else { (n, m) };
            let cell = |line, c| if axis == 0 { at(line, c) } else { at(c, line) };
            for line in 0..lines {
                for c in 0..cells {
                    let (a, b) = (cell(line, c), cell(line, rng.random_range(c..cells)));
                    let (va, vb) = (out[a][axis], out[b][axis]);
                    out[a][axis] = vb;
                    out[b][axis] = va;
                }
            }
        }
    }
}

/// A well-mixed 64-bit seed for one pixel (SplitMix64's finaliser over the packed inputs), so
/// neighbouring pixels and seeds get unrelated streams.
fn pixel_seed(x: u32, y: u32, seed: u64) -> u64 {
    let mut z = (u64::from(x) | (u64::from(y) << 32)) ^ seed.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    for _ in 0..2 {
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
    }
    z
}

#[cfg(test)]
mod tests {
    use super::*;

    fn offsets(s: &Sampling, x: u32, y: u32) -> Vec<[f64; 2]> {
        let mut v = Vec::new();
        s.offsets(x, y, &mut v);
        v
    }

    #[test]
    fn one_sample_is_the_centre_exactly() {
        assert_eq!(offsets(&Sampling::default(), 7, 9), vec![[0.5, 0.5]]);
        assert!(!Sampling::default().antialiased());
    }

    #[test]
    fn grids_are_the_most_square_factorisation() {
        let grid = |n| Sampling::new(n, 0).unwrap().grid();
        assert_eq!(grid(1), (1, 1));
        assert_eq!(grid(4), (2, 2));
        assert_eq!(grid(8), (2, 4));
        assert_eq!(grid(12), (3, 4));
        assert_eq!(grid(7), (1, 7));
        assert_eq!(grid(256), (16, 16));
    }

    #[test]
    fn samples_are_stratified_in_cells_and_as_n_rooks() {
        for n in [2, 3, 4, 6, 7, 9, 16, 30, 64] {
            let s = Sampling::new(n, 42).unwrap();
            let (m, rows) = s.grid();
            for (x, y) in [(0, 0), (5, 3), (639, 479)] {
                let v = offsets(&s, x, y);
                assert_eq!(v.len(), n as usize);
                let mut cells = vec![0; n as usize];
                let mut thin_x = vec![0; n as usize];
                let mut thin_y = vec![0; n as usize];
                for &[sx, sy] in &v {
                    assert!((0.0..1.0).contains(&sx) && (0.0..1.0).contains(&sy));
                    let (ci, cj) = ((sx * m as f64) as u32, (sy * rows as f64) as u32);
                    cells[(cj * m + ci) as usize] += 1;
                    thin_x[(sx * n as f64) as usize] += 1;
                    thin_y[(sy * n as f64) as usize] += 1;
                }
                assert!(cells.iter().all(|&c| c == 1), "n={n} cells {cells:?}");
                assert!(thin_x.iter().all(|&c| c == 1), "n={n} x {thin_x:?}");
                assert!(thin_y.iter().all(|&c| c == 1), "n={n} y {thin_y:?}");
            }
        }
    }

    #[test]
    fn jitter_depends_on_pixel_and_seed_only() {
        let s = Sampling::new(16, 3).unwrap();
        assert_eq!(offsets(&s, 10, 20), offsets(&s, 10, 20));
        assert_ne!(offsets(&s, 10, 20), offsets(&s, 11, 20));
        assert_ne!(offsets(&s, 10, 20), offsets(&s, 20, 10));
        assert_ne!(
            offsets(&s, 10, 20),
            offsets(&Sampling::new(16, 4).unwrap(), 10, 20)
        );
        // The stream is ChaCha8's, fixed across platforms: this literal catches a silent change
        // of generator or hash, which would break merging parts rendered by different builds.
        let first = offsets(&Sampling::new(4, 0).unwrap(), 0, 0)[0];
        assert_eq!(first, [0.17726885385664046, 0.11648043057240254]);
    }

    #[test]
    fn the_sample_count_is_checked() {
        assert_eq!(Sampling::new(0, 0), Err(SamplesError(0)));
        assert!(Sampling::new(MAX_SAMPLES + 1, 0).is_err());
        assert!(Sampling::new(MAX_SAMPLES, 0).is_ok());
    }
}
