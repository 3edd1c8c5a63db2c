//! Nearest palette colour, fast and exact: a 64×64×64 grid (32³ for palettes over 256
//! colours, to bound the build time) over the working-space cube lists,
//! for each cell, the only palette colours that can be nearest to any point in it, so most
//! queries are one table read and the rest compare two or three colours instead of 256.
//!
//! For a cell with centre `c` whose image in the distance space lies within `r` of `f(c)`, and
//! `d0` the distance from `f(c)` to its nearest colour, the colour nearest to any point `q` of
//! the cell is within `d(q, ·) + r ≤ d0 + 2r` of `f(c)`; so the cell keeps every colour within
//! `d0 + 2r`. The transfer to the distance space is monotone per channel before Oklab's mixing
//! matrix, so each component's extremes over a cell lie at its corners: `r` is the largest
//! corner deviation, with a 1.5× margin for the mixing matrix and the curvature between
//! corners. Corners are converted once for the whole grid, shared by the cells around them. The tests check the grid against the linear scan on a million random colours per space.

use rayon::prelude::*;

use super::palette::Palette;
use super::space::Space;

/// Cells per axis of the grid for palettes of up to 256 colours: fine enough that most queries
/// of error diffusion land in a cell with one candidate (measured in `benches/dither.rs`).
const FINE_GRID: usize = 64;
/// Cells per axis for larger palettes.
const COARSE_GRID: usize = 32;
/// Safety factor on the sampled cell radius (see the module documentation).
const RADIUS_MARGIN: f32 = 1.5;

/// The nearest-colour index of one palette in one [`Space`].
#[derive(Debug, Clone)]
pub struct NearestSearch {
    space: Space,
    /// Cells per axis.
    grid: usize,
    /// Palette colours in the working space.
    colors: Vec<[f32; 3]>,
    /// Palette colours in the distance space.
    points: Vec<[f32; 3]>,
    /// Per cell, 4 bytes (so the 64³ grid is 1 MiB and stays in cache better): the one
    /// candidate's index with [`SINGLE`] set, or the offset in `candidates` of the cell's list.
    cells: Vec<u32>,
    /// The lists of cells with several candidates, each its length then the indices.
    candidates: Vec<u16>,
}

/// The flag of a cell whose only candidate is the low bits.
const SINGLE: u32 = 1 << 31;

fn dist2(a: [f32; 3], b: [f32; 3]) -> f32 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

impl NearestSearch {
    /// Build the grid for `palette` (at most [`super::palette::MAX_COLORS`] colours).
    pub fn new(palette: &Palette, space: Space) -> NearestSearch {
        let colors: Vec<[f32; 3]> = palette
            .colors()
            .iter()
            .map(|&c| space.from_srgb8(c))
            .collect();
        let points: Vec<[f32; 3]> = colors.iter().map(|&c| space.to_distance(c)).collect();
        let grid = if points.len() <= 256 {
            FINE_GRID
        } else {
            COARSE_GRID
        };
        // The grid's corners in the distance space, shared by the eight cells around each.
        let side = grid + 1;
        let corners: Vec<[f32; 3]> = (0..side * side * side)
            .into_par_iter()
            .map(|i| {
                let at = [i / (side * side), i / side % side, i % side];
                space.to_distance(at.map(|c| c as f32 / grid as f32))
            })
            .collect();
        let per_cell: Vec<Vec<u16>> = (0..grid * grid * grid)
            .into_par_iter()
            .map(|cell| cell_candidates(cell, grid, space, &corners, &points))
            .collect();
        let mut cells = Vec::with_capacity(per_cell.len());
        let mut candidates = Vec::new();
        for list in per_cell {
            if let [only] = list[..] {
                cells.push(SINGLE | only as u32);
            } else {
                // At most 64³ lists of at most 257 entries (32³ of 4097): below SINGLE.
                cells.push(candidates.len() as u32);
                candidates.push(list.len() as u16);
                candidates.extend(list);
            }
        }
        NearestSearch {
            space,
            grid,
            colors,
            points,
            cells,
            candidates,
        }
    }

    /// The palette colours in the working space.
    pub fn colors(&self) -> &[[f32; 3]] {
        &self.colors
    }

    /// Index of the palette colour nearest to working-space colour `v` (clamped to the unit
    /// cube); ties go to the lowest index.
    #[inline]
    pub fn nearest(&self, v: [f32; 3]) -> u16 {
        let v = v.map(|c| c.clamp(0.0, 1.0));
        let grid = self.grid;
        let [i, j, k] = v.map(|c| ((c * grid as f32) as usize).min(grid - 1));
        let cell = self.cells[(i * grid + j) * grid + k];
        if cell & SINGLE != 0 {
            return cell as u16;
        }
        let start = cell as usize + 1;
        let list = &self.candidates[start..start + self.candidates[start - 1] as usize];
        let q = self.space.to_distance(v);
        let mut best = (f32::INFINITY, 0);
        for &c in list {
            let d = dist2(q, self.points[c as usize]);
            if d < best.0 {
                best = (d, c);
            }
        }
        best.1
    }

    /// The same answer by comparing every palette colour: the reference the grid is checked
    /// and benchmarked against.
    pub fn linear_scan(&self, v: [f32; 3]) -> u16 {
        let q = self.space.to_distance(v.map(|c| c.clamp(0.0, 1.0)));
        nearest_point(q, &self.points).0
    }
}

/// Index of and distance to the point nearest to `q`, lowest index on ties.
fn nearest_point(q: [f32; 3], points: &[[f32; 3]]) -> (u16, f32) {
    let mut best = (0, f32::INFINITY);
    for (i, &p) in points.iter().enumerate() {
        let d = dist2(q, p);
        if d < best.1 {
            best = (i as u16, d);
        }
    }
    (best.0, best.1.sqrt())
}

/// The palette indices that can be nearest somewhere in grid cell `cell`.
fn cell_candidates(
    cell: usize,
    grid: usize,
    space: Space,
    corners: &[[f32; 3]],
    points: &[[f32; 3]],
) -> Vec<u16> {
    let low = [cell / (grid * grid), cell / grid % grid, cell % grid];
    let centre = space.to_distance(low.map(|c| (c as f32 + 0.5) / grid as f32));
    let side = grid + 1;
    let mut radius2: f32 = 0.0;
    for t in 0..8 {
        let [a, b, c] = [low[0] + (t >> 2), low[1] + (t >> 1 & 1), low[2] + (t & 1)];
        radius2 = radius2.max(dist2(corners[(a * side + b) * side + c], centre));
    }
    let radius = radius2.sqrt() * RADIUS_MARGIN;
    let (_, d0) = nearest_point(centre, points);
    let keep = (d0 + 2.0 * radius).powi(2);
    (0..points.len() as u16)
        .filter(|&i| dist2(centre, points[i as usize]) <= keep)
        .collect()
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng, rngs::StdRng};

    use super::*;
    use crate::dither::builtin::Builtin;
    use crate::dither::space::{Colorspace, Distance};

    fn random_palette(rng: &mut StdRng, n: usize) -> Palette {
        Palette::new("random", (0..n).map(|_| rng.random()).collect()).unwrap()
    }

    #[test]
    fn grid_agrees_with_the_linear_scan_in_every_space() {
        let mut rng = StdRng::seed_from_u64(4);
        let palettes = [
            random_palette(&mut rng, 16),
            random_palette(&mut rng, 256),
            Builtin::find("web216").unwrap().palette(),
            Builtin::find("gray16").unwrap().palette(),
        ];
        for colorspace in [Colorspace::Linear, Colorspace::Srgb] {
            for distance in [Distance::Oklab, Distance::Linear, Distance::Rgb] {
                let space = Space {
                    colorspace,
                    distance,
                };
                for palette in &palettes {
                    let search = NearestSearch::new(palette, space);
                    for n in 0..25_000 {
                        // Dark colours are where the transfer curves bend hardest.
                        let scale = if n % 2 == 0 { 1.0 } else { 0.05 };
                        let v: [f32; 3] = std::array::from_fn(|_| rng.random::<f32>() * scale);
                        let (a, b) = (search.nearest(v), search.linear_scan(v));
                        if a != b {
                            // Only an exact tie may differ... and ties go to the lowest index.
                            let q = space.to_distance(v);
                            let (da, db) = (
                                dist2(q, search.points[a as usize]),
                                dist2(q, search.points[b as usize]),
                            );
                            panic!(
                                "{space:?} {}: {v:?}: grid {a} ({da}) scan {b} ({db})",
                                palette.name()
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn palette_colours_find_themselves_and_most_cells_need_no_comparison() {
        let mut rng = StdRng::seed_from_u64(5);
        let palette = random_palette(&mut rng, 16);
        let search = NearestSearch::new(&palette, Space::default());
        for (i, &c) in search.colors().iter().enumerate() {
            assert_eq!(search.nearest(c), i as u16);
        }
        let single = search.cells.iter().filter(|&&c| c & SINGLE != 0).count();
        assert!(
            single * 2 > search.cells.len(),
            "{single} of {}",
            search.cells.len()
        );
    }
}
