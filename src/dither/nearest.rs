//! Nearest palette colour, fast and exact: a 64×64×64 grid (32³ for palettes over 256
//! colours, to bound the build time) over the working-space cube lists, for each cell, the
//! only palette colours that can be nearest to any point in it, so most queries are one table
//! read and the rest rank two or three colours instead of 256, mostly without converting the
//! query to the distance space ([`SharedCell`]).
//!
//! The cells are not equal: in linear light, where Oklab is most sensitive in the darks, the
//! cell edges follow a cube law ([`Axis`]), so that a cell spans about the same Oklab distance
//! anywhere (with equal cells, every colour darker than sRGB 33 fell in the first cell, which
//! kept 15 of a photo's 16 palette colours as candidates).
//!
//! For a cell with centre `c` whose image in the distance space lies within `r` of `f(c)`, and
//! `d0` the distance from `f(c)` to its nearest colour, the colour nearest to any point `q` of
//! the cell is within `d(q, ·) + r ≤ d0 + 2r` of `f(c)`; so the cell keeps every colour within
//! `d0 + 2r`. The transfer to the distance space is monotone per channel before Oklab's mixing
//! matrix, so each component's extremes over a cell lie at its corners: `r` is the largest
//! corner deviation, with a 1.5× margin for the mixing matrix and the curvature between
//! corners. Corners are converted once for the whole grid, shared by the cells around them.
//! The tests check the grid against the linear scan on a million random colours per space.

use rayon::prelude::*;

use super::palette::Palette;
use super::space::{Colorspace, Distance, Space};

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
    /// Where the cell edges lie on each axis.
    axis: Axis,
    /// Palette colours in the working space.
    colors: Vec<[f32; 3]>,
    /// Palette colours in the distance space.
    points: Vec<[f32; 3]>,
    /// Per cell, 4 bytes (so the 64³ grid is 1 MiB and stays in cache better): the one
    /// candidate's index with [`SINGLE`] set, or the index in `shared` of the cell's entry.
    cells: Vec<u32>,
    /// The cells with several candidates.
    shared: Vec<SharedCell>,
    /// Their candidate lists, one after another.
    candidates: Vec<u16>,
}

/// Entries of [`Axis`]'s lookup table: one per 1/4096 of a channel's range.
const AXIS_STEPS: usize = 4096;

/// The partition of one channel's range `0..=1` into the grid's cells: edges on multiples of
/// `1/AXIS_STEPS`, so a 4 KiB table gives any value's cell exactly.
#[derive(Debug, Clone)]
struct Axis {
    /// The `grid + 1` edges, from 0 to 1.
    edges: Vec<f32>,
    /// Per step of `1/AXIS_STEPS`, the cell it lies in.
    cell: Vec<u8>,
}

impl Axis {
    /// `grid` cells whose edges follow `(i/grid)^exponent`, each at least one step wide.
    fn new(grid: usize, exponent: f64) -> Axis {
        let mut steps: Vec<usize> = (0..=grid)
            .map(|i| ((i as f64 / grid as f64).powf(exponent) * AXIS_STEPS as f64).round() as usize)
            .collect();
        for i in 1..=grid {
            steps[i] = steps[i].max(steps[i - 1] + 1);
        }
        // Pushed past the end by the one-step minimum: pull the top cells back, one step each.
        for i in (0..grid).rev() {
            steps[i + 1] = steps[i + 1].min(AXIS_STEPS - (grid - 1 - i));
            steps[i] = steps[i].min(steps[i + 1] - 1);
        }
        steps[grid] = AXIS_STEPS;
        let mut cell = vec![0u8; AXIS_STEPS];
        for i in 0..grid {
            cell[steps[i]..steps[i + 1]].fill(i as u8);
        }
        Axis {
            edges: steps
                .iter()
                .map(|&s| s as f32 / AXIS_STEPS as f32)
                .collect(),
            cell,
        }
    }

    /// The cell of `c` in `0..=1`.
    #[inline]
    fn of(&self, c: f32) -> usize {
        self.cell[((c * AXIS_STEPS as f32) as usize).min(AXIS_STEPS - 1)] as usize
    }

    /// The low and high edges of cells `at` (one per channel).
    fn bounds(&self, at: [usize; 3]) -> ([f32; 3], [f32; 3]) {
        (at.map(|i| self.edges[i]), at.map(|i| self.edges[i + 1]))
    }
}

/// The flag of a cell whose only candidate is the low bits.
const SINGLE: u32 = 1 << 31;

/// Slack for rounding on a distance-space position: the cube root's 4·10⁻⁷ relative error
/// through the Oklab matrix (under 1.4·10⁻⁶) and the f32 sums, with room to spare.
const POSITION_SLACK: f32 = 1e-5;
/// Slack for rounding on a difference of two squared distances (each below 3, in f32).
const SQUARED_SLACK: f32 = 1e-6;

/// A cell where several colours can be nearest, with what it takes to choose among them
/// without converting the query to the distance space.
///
/// Converting costs three cube roots, most of a query's time. Over one small cell, the map to
/// the distance space is nearly affine: `tangent` stands in for it, off by at most `E`. For a
/// stand-in position `L` and the true `f = L + ε`, `|f − pᵢ|² − |f − pⱼ|² = |L − pᵢ|² − |L −
/// pⱼ|² + 2ε·(pⱼ − pᵢ)`, so the stand-in's ranking of two colours is the true one whenever its
/// difference exceeds `2·E·|pᵢ − pⱼ|`. `margin` is that bound for the cell's farthest pair,
/// plus rounding slack: a query whose best and second-best stand-in distances are further
/// apart gets the exact answer; the rest (queries very near a boundary, and cells without a
/// stand-in) convert.
#[derive(Debug, Clone, Copy)]
struct SharedCell {
    /// Rows `[a, b, c, t]` of the affine stand-in.
    tangent: [[f32; 4]; 3],
    /// The difference of squared stand-in distances above which the ranking is exact;
    /// infinite where the cell has no stand-in.
    margin: f32,
    /// Where the cell's candidates start in `candidates`.
    start: u32,
    /// How many there are.
    len: u32,
}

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
        // Linear light judged perceptually needs fine cells in the darks (module docs).
        let perceptual =
            space.colorspace == Colorspace::Linear && space.distance != Distance::Linear;
        let axis = Axis::new(grid, if perceptual { 3.0 } else { 1.0 });
        // The grid's corners in the distance space, shared by the eight cells around each.
        let side = grid + 1;
        let corners: Vec<[f32; 3]> = (0..side * side * side)
            .into_par_iter()
            .map(|i| {
                let at = [i / (side * side), i / side % side, i % side];
                space.to_distance(at.map(|c| axis.edges[c]))
            })
            .collect();
        let per_cell: Vec<(Vec<u16>, Option<SharedCell>)> = (0..grid * grid * grid)
            .into_par_iter()
            .map(|cell| {
                let at = [cell / (grid * grid), cell / grid % grid, cell % grid];
                let (lo, hi) = axis.bounds(at);
                let list = cell_candidates(at, grid, lo, hi, space, &corners, &points);
                let shared = (list.len() > 1).then(|| shared_cell(lo, hi, space, &list, &points));
                (list, shared)
            })
            .collect();
        let mut cells = Vec::with_capacity(per_cell.len());
        let mut shared = Vec::new();
        let mut candidates = Vec::new();
        for (list, entry) in per_cell {
            match entry {
                None => cells.push(SINGLE | list[0] as u32),
                Some(entry) => {
                    // At most 64³ entries: below SINGLE.
                    cells.push(shared.len() as u32);
                    shared.push(SharedCell {
                        start: candidates.len() as u32,
                        len: list.len() as u32,
                        ..entry
                    });
                    candidates.extend(list);
                }
            }
        }
        NearestSearch {
            space,
            grid,
            axis,
            colors,
            points,
            cells,
            shared,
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
        let cell = self.cell_of(v);
        if cell & SINGLE != 0 {
            return cell as u16;
        }
        let shared = &self.shared[cell as usize];
        let list = &self.candidates[shared.start as usize..][..shared.len as usize];
        let t = shared.tangent;
        let near = t.map(|r| r[0] * v[0] + r[1] * v[1] + r[2] * v[2] + r[3]);
        let (mut best, mut best_d, mut second_d) = (0, f32::INFINITY, f32::INFINITY);
        for &c in list {
            let d = dist2(near, self.points[c as usize]);
            if d < best_d {
                (best, best_d, second_d) = (c, d, best_d);
            } else if d < second_d {
                second_d = d;
            }
        }
        if second_d - best_d > shared.margin {
            return best;
        }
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

    /// The grid cell entry of `v`, in the unit cube.
    #[inline]
    fn cell_of(&self, v: [f32; 3]) -> u32 {
        let [i, j, k] = v.map(|c| self.axis.of(c));
        self.cells[(i * self.grid + j) * self.grid + k]
    }

    /// Whether [`NearestSearch::nearest`] answers `v` without converting it (a cell with one
    /// candidate, or a clear decision by the stand-in): the tests' measure of the fast path.
    #[cfg(test)]
    fn answers_directly(&self, v: [f32; 3]) -> bool {
        let v = v.map(|c| c.clamp(0.0, 1.0));
        let cell = self.cell_of(v);
        if cell & SINGLE != 0 {
            return true;
        }
        let shared = &self.shared[cell as usize];
        let near = shared
            .tangent
            .map(|r| r[0] * v[0] + r[1] * v[1] + r[2] * v[2] + r[3]);
        let mut d: Vec<f32> = self.candidates[shared.start as usize..][..shared.len as usize]
            .iter()
            .map(|&c| dist2(near, self.points[c as usize]))
            .collect();
        d.sort_by(f32::total_cmp);
        d[1] - d[0] > shared.margin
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

/// The stand-in and margin of the cell `lo..=hi` with several candidates (`start` and `len`
/// left 0).
fn shared_cell(
    lo: [f32; 3],
    hi: [f32; 3],
    space: Space,
    list: &[u16],
    points: &[[f32; 3]],
) -> SharedCell {
    let (tangent, margin) = match space.tangent(lo, hi) {
        Some((tangent, bound)) => {
            let farthest = list
                .iter()
                .flat_map(|&a| list.iter().map(move |&b| (a, b)))
                .map(|(a, b)| dist2(points[a as usize], points[b as usize]))
                .fold(0.0, f32::max)
                .sqrt();
            (
                tangent,
                2.0 * (bound + POSITION_SLACK) * farthest + SQUARED_SLACK,
            )
        }
        None => ([[0.0; 4]; 3], f32::INFINITY),
    };
    SharedCell {
        tangent,
        margin,
        start: 0,
        len: 0,
    }
}

/// The palette indices that can be nearest somewhere in the grid cell `low` (per-channel cell
/// numbers), which spans `lo..=hi`.
fn cell_candidates(
    low: [usize; 3],
    grid: usize,
    lo: [f32; 3],
    hi: [f32; 3],
    space: Space,
    corners: &[[f32; 3]],
    points: &[[f32; 3]],
) -> Vec<u16> {
    let centre = space.to_distance(std::array::from_fn(|i| 0.5 * (lo[i] + hi[i])));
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
    fn axis_cells_tile_the_range_and_follow_the_cube_law() {
        for (grid, exponent) in [(64, 3.0), (32, 3.0), (64, 1.0), (32, 1.0)] {
            let axis = Axis::new(grid, exponent);
            assert_eq!(axis.edges.len(), grid + 1);
            assert_eq!((axis.edges[0], axis.edges[grid]), (0.0, 1.0));
            for i in 0..grid {
                let (lo, hi) = (axis.edges[i], axis.edges[i + 1]);
                assert!(hi > lo, "{grid} {exponent}: cell {i}");
                // Both edges and a point inside map to the cell; the high edge to the next.
                assert_eq!(axis.of(lo), i);
                assert_eq!(axis.of(0.5 * (lo + hi)), i);
                assert_eq!(axis.of(hi), (i + 1).min(grid - 1));
            }
            assert_eq!(axis.of(1.0), grid - 1);
        }
        // Under the cube law, the cell of linear 0.5 (sRGB 188) is cell 50 of 64 (0.5^(1/3)·64
        // = 50.8), where equal cells would put it at 32.
        assert_eq!(Axis::new(64, 3.0).of(0.5), 50);
        assert_eq!(Axis::new(64, 1.0).of(0.5), 32);
    }

    #[test]
    fn palette_colours_find_themselves_and_most_cells_need_no_comparison() {
        let mut rng = StdRng::seed_from_u64(5);
        let palette = random_palette(&mut rng, 16);
        let search = NearestSearch::new(&palette, Space::default());
        for (i, &c) in search.colors().iter().enumerate() {
            assert_eq!(search.nearest(c), i as u16);
        }
        // Of random queries, hardly any need converting (measured 0.5 % on this palette).
        let mut rng = StdRng::seed_from_u64(6);
        let converted = (0..100_000)
            .filter(|_| !search.answers_directly(rng.random()))
            .count();
        assert!(converted < 2_000, "{converted} of 100000 converted");
        let single = search.cells.iter().filter(|&&c| c & SINGLE != 0).count();
        assert!(
            single * 2 > search.cells.len(),
            "{single} of {}",
            search.cells.len()
        );
    }
}
