//! Nearest palette colour, fast and exact: a 64×64×64 grid (32³ for palettes over 256
//! colours, to bound the build time) over the working-space cube lists, for each cell, the
//! only palette colours that can be nearest to any point in it, so most queries are one table
//! read and the rest rank two or three colours instead of 256, mostly without converting the
//! query exactly to the distance space.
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
//!
//! The vector form of error diffusion reads the same grid as bit masks of candidates
//! ([`LaneTables`]) and converts each query exactly, sixteen at a time.
//!
//! # Ranking without converting
//!
//! An exact conversion to Oklab costs three cube roots, most of a query's time.
//! [`Space::to_distance_bounded`] converts by chords of the cube root instead, off by at most
//! `E` (known per query). For that position `L` and the true `f = L + ε`, `|f − pᵢ|² − |f −
//! pⱼ|² = |L − pᵢ|² − |L − pⱼ|² + 2ε·(pⱼ − pᵢ)`, so the cheap ranking of two colours is the
//! exact one whenever its difference exceeds `2·E·|pᵢ − pⱼ|`. A query whose best and
//! second-best cheap distances differ by more than that for the cell's farthest pair (plus
//! slack for rounding) is answered; the rest, queries within about 10⁻⁴ of a boundary,
//! convert exactly.

use std::collections::HashMap;

use rayon::prelude::*;

use super::palettes::Palette;
use super::space::{Colorspace, Distance, Space};

/// Cells per axis of the grid for palettes of up to 256 colours: fine enough that most queries
/// of error diffusion land in a cell with one candidate (measured in `benches/dither.rs`).
const FINE_GRID: usize = 64;
/// Cells per axis for larger palettes.
const COARSE_GRID: usize = 32;
/// Safety factor on the sampled cell radius (see the module documentation).
const RADIUS_MARGIN: f32 = 1.5;
/// Cells per axis of the blocks the grid is first built over.
const SPAN: usize = 4;
/// The safety factor for blocks, larger than a cell's: the map bends more across a block.
const BLOCK_MARGIN: f32 = 2.0;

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
    /// Per cell, its one candidate or the offset in `candidates` of its list.
    cells: Cells,
    /// The distinct candidate lists of the cells with several, each as its length, the
    /// distance of its farthest pair of colours (×[`FAR_SCALE`], rounded up), then the indices.
    /// Cells share lists: a 16-colour palette has a few hundred, which stay in cache.
    candidates: Vec<u16>,
}

/// Entries of [`Axis`]'s lookup table, as a power of 2: one per 1/4096 of a channel's range.
pub(crate) const AXIS_BITS: u32 = 12;
/// Entries of [`Axis`]'s lookup table.
const AXIS_STEPS: usize = 1 << AXIS_BITS;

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
    ///
    /// `1 + c` lies in `[1, 2)`, where an f32's 23 mantissa bits are `c·2²³`: the top 12 are
    /// `⌊c·4096⌋`, with no float-to-integer conversion (whose saturating form costs a dozen
    /// instructions per channel). The addition rounds `c` to 2⁻²³, which can move a value
    /// within 2⁻²⁴ of an edge into the next cell; the cells' candidate lists keep a 1.5x
    /// margin on far more than that.
    #[inline]
    fn of(&self, c: f32) -> usize {
        const TOP: f32 = 1.0 - 1e-7;
        let bits = (1.0 + c.clamp(0.0, TOP)).to_bits();
        self.cell[(bits >> (23 - AXIS_BITS)) as usize & (AXIS_STEPS - 1)] as usize
    }
}

/// A grid cell's entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Entry {
    /// The one colour that can be nearest in the cell.
    One(u16),
    /// The offset in `candidates` of the cell's list.
    Several(u32),
}

/// The grid's entries, 2 bytes a cell when every one fits in 15 bits (so a 64³ grid is 512 KiB
/// and more of it stays in cache; error diffusion's queries jump between cells), else 4; the
/// top bit marks a cell with one candidate.
#[derive(Debug, Clone)]
enum Cells {
    Narrow(Vec<u16>),
    Wide(Vec<u32>),
}

impl Cells {
    fn new(entries: &[Entry]) -> Cells {
        let fits = entries.iter().all(|&e| match e {
            Entry::One(i) => i < 1 << 15,
            Entry::Several(at) => at < 1 << 15,
        });
        if fits {
            Cells::Narrow(
                entries
                    .iter()
                    .map(|&e| match e {
                        Entry::One(i) => 1 << 15 | i,
                        Entry::Several(at) => at as u16,
                    })
                    .collect(),
            )
        } else {
            Cells::Wide(
                entries
                    .iter()
                    .map(|&e| match e {
                        Entry::One(i) => 1 << 31 | i as u32,
                        Entry::Several(at) => at,
                    })
                    .collect(),
            )
        }
    }

    #[inline(always)]
    fn get(&self, i: usize) -> Entry {
        match self {
            Cells::Narrow(c) => {
                let v = c[i];
                if v & 1 << 15 != 0 {
                    Entry::One(v & !(1 << 15))
                } else {
                    Entry::Several(v as u32)
                }
            }
            Cells::Wide(c) => {
                let v = c[i];
                if v & 1 << 31 != 0 {
                    Entry::One(v as u16)
                } else {
                    Entry::Several(v)
                }
            }
        }
    }
}

/// Slack for rounding on a distance-space position: the cube root's 4·10⁻⁷ relative error
/// through the Oklab matrix (under 1.4·10⁻⁶) and the f32 sums, with room to spare.
const POSITION_SLACK: f32 = 1e-5;
/// Slack for rounding on a difference of two squared distances (each below 3, in f32).
const SQUARED_SLACK: f32 = 1e-6;

/// Scale of the farthest-pair distance stored in a candidate list's header (rounded up).
const FAR_SCALE: f32 = 4096.0;

fn dist2(a: [f32; 3], b: [f32; 3]) -> f32 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

impl NearestSearch {
    /// Build the grid for `palette` (at most [`super::palettes::MAX_COLORS`] colours).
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
        // Blocks of SPAN³ cells first, over every colour; then each cell over its block's
        // candidates only (a colour that cannot be nearest anywhere in the block cannot be in
        // any of its cells), and a block with one candidate gives it to all its cells at once.
        let all: Vec<u16> = (0..points.len() as u16).collect();
        let blocks = grid / SPAN;
        let per_block: Vec<Vec<u16>> = (0..blocks * blocks * blocks)
            .into_par_iter()
            .map(|b| {
                let at = [b / (blocks * blocks), b / blocks % blocks, b % blocks];
                let block = Block {
                    low: at.map(|i| i * SPAN),
                    span: SPAN,
                };
                candidates(block, &axis, space, &corners, &points, &all, BLOCK_MARGIN)
            })
            .collect();
        let per_cell: Vec<Vec<u16>> = (0..grid * grid * grid)
            .into_par_iter()
            .map(|cell| {
                let low = [cell / (grid * grid), cell / grid % grid, cell % grid];
                let [a, b, c] = low.map(|i| i / SPAN);
                let among = &per_block[(a * blocks + b) * blocks + c];
                if among.len() == 1 {
                    return among.clone();
                }
                let block = Block { low, span: 1 };
                candidates(block, &axis, space, &corners, &points, among, RADIUS_MARGIN)
            })
            .collect();
        let mut entries = Vec::with_capacity(per_cell.len());
        let mut candidates = Vec::new();
        let mut lists: HashMap<Vec<u16>, u32> = HashMap::new();
        for list in per_cell {
            if let [only] = list[..] {
                entries.push(Entry::One(only));
                continue;
            }
            let at = *lists.entry(list).or_insert_with_key(|list| {
                let far = list
                    .iter()
                    .flat_map(|&a| list.iter().map(move |&b| (a, b)))
                    .map(|(a, b)| dist2(points[a as usize], points[b as usize]))
                    .fold(0.0, f32::max)
                    .sqrt();
                // At most 64³ lists of at most 258 entries (32³ of 4098): within 31 bits.
                let at = candidates.len() as u32;
                candidates.push(list.len() as u16);
                candidates.push((far * FAR_SCALE).ceil().min(u16::MAX as f32) as u16);
                candidates.extend(list);
                at
            });
            entries.push(Entry::Several(at));
        }
        let cells = Cells::new(&entries);
        NearestSearch {
            space,
            grid,
            axis,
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
    #[inline(always)]
    pub fn nearest(&self, v: [f32; 3]) -> u16 {
        let v = v.map(|c| c.clamp(0.0, 1.0));
        match self.cell_of(v) {
            Entry::One(i) => i,
            Entry::Several(at) => self.nearest_of_several(v, at),
        }
    }

    /// [`NearestSearch::nearest`] in a cell with several candidates, out of line so the
    /// one-candidate case inlines into the dithering loops.
    #[inline(never)]
    fn nearest_of_several(&self, v: [f32; 3], at: u32) -> u16 {
        let (list, far) = self.list(at);
        self.rank_cheaply(v, list, far)
            .unwrap_or_else(|| self.nearest_converted(v, list))
    }

    /// The nearest of `list` to `v` by the cheap conversion, when its ranking is provably the
    /// exact one (module docs, "Ranking without converting"); `far` is the distance of the
    /// list's farthest pair.
    #[inline]
    fn rank_cheaply(&self, v: [f32; 3], list: &[u16], far: f32) -> Option<u16> {
        let (near, bound) = self.space.to_distance_bounded(v)?;
        let (mut best, mut best_d, mut second_d) = (0, f32::INFINITY, f32::INFINITY);
        for &c in list {
            let d = dist2(near, self.points[c as usize]);
            if d < best_d {
                (best, best_d, second_d) = (c, d, best_d);
            } else if d < second_d {
                second_d = d;
            }
        }
        (second_d - best_d > 2.0 * (bound + POSITION_SLACK) * far + SQUARED_SLACK).then_some(best)
    }

    /// The nearest of `list` to `v`, converting `v` exactly: the rare slow path.
    #[cold]
    #[inline(never)]
    fn nearest_converted(&self, v: [f32; 3], list: &[u16]) -> u16 {
        closest(
            self.space.to_distance(v),
            &self.points,
            list.iter().copied(),
        )
    }

    /// The candidates of a cell with several (its list at `at`), and the distance of their
    /// farthest pair.
    #[inline]
    fn list(&self, at: u32) -> (&[u16], f32) {
        let at = at as usize;
        let (len, far) = (self.candidates[at] as usize, self.candidates[at + 1]);
        (
            &self.candidates[at + 2..at + 2 + len],
            far as f32 / FAR_SCALE,
        )
    }

    /// Whether [`NearestSearch::nearest`] answers `v` without converting it exactly (a cell
    /// with one candidate, or a clear ranking by the cheap conversion): the tests' measure of
    /// the fast path.
    #[cfg(test)]
    fn answers_directly(&self, v: [f32; 3]) -> bool {
        let v = v.map(|c| c.clamp(0.0, 1.0));
        let Entry::Several(at) = self.cell_of(v) else {
            return true;
        };
        let (list, far) = self.list(at);
        self.rank_cheaply(v, list, far).is_some()
    }

    /// The grid cell entry of `v`, in the unit cube.
    #[inline]
    fn cell_of(&self, v: [f32; 3]) -> Entry {
        let [i, j, k] = v.map(|c| self.axis.of(c));
        self.cells.get((i * self.grid + j) * self.grid + k)
    }

    /// The same answer by comparing every palette colour: the reference the grid is checked
    /// and benchmarked against.
    pub fn linear_scan(&self, v: [f32; 3]) -> u16 {
        let q = self.space.to_distance(v.map(|c| c.clamp(0.0, 1.0)));
        closest(q, &self.points, 0..self.points.len() as u16)
    }
}

/// Most palette colours the vector forms of the search handle: one bit each in a cell's
/// candidate mask, and a colour table of two 16-lane registers.
pub(crate) const LANE_COLORS: usize = 32;

/// The grid as the vector forms of error diffusion read it (`avx512.rs`): every cell a
/// bit mask of its candidates (one bit for a cell with one), so a lane needs one gather and no
/// branch to know whether it must rank, and the colours per channel in 32-entry arrays that
/// two registers hold.
#[derive(Debug, Clone)]
pub(crate) struct LaneTables {
    /// Per step of `1/AXIS_STEPS`, the cell it lies in (as [`Axis`]'s table, widened).
    pub axis: Vec<u32>,
    /// `log2` of the cells per axis.
    pub shift: u32,
    /// Per cell, bit `i` set when colour `i` is a candidate.
    pub masks: Vec<u32>,
    /// The palette in the distance space, per channel (unused entries 0).
    pub points: [[f32; LANE_COLORS]; 3],
    /// The palette in the working space, per channel (unused entries 0).
    pub colors: [[f32; LANE_COLORS]; 3],
    /// Colours in the palette.
    pub len: usize,
    /// Whether the distance space is Oklab of linear light (else it is the working space
    /// itself).
    pub oklab: bool,
}

impl NearestSearch {
    /// The tables of the vector forms, for palettes of at most [`LANE_COLORS`] colours in the
    /// spaces whose map to the distance space they compute (the default Oklab of linear light,
    /// and the two identities); `None` otherwise.
    pub(crate) fn lane_tables(&self) -> Option<LaneTables> {
        let oklab = match (self.space.colorspace, self.space.distance) {
            (Colorspace::Linear, Distance::Oklab) => true,
            (Colorspace::Linear, Distance::Linear) | (Colorspace::Srgb, Distance::Rgb) => false,
            _ => return None,
        };
        if self.points.len() > LANE_COLORS || !self.grid.is_power_of_two() {
            return None;
        }
        let masks = (0..self.grid.pow(3))
            .map(|i| match self.cells.get(i) {
                Entry::One(c) => 1 << c,
                Entry::Several(at) => self.list(at).0.iter().fold(0, |m, &c| m | 1 << c),
            })
            .collect();
        let soa = |of: &[[f32; 3]]| {
            let mut t = [[0.0; LANE_COLORS]; 3];
            for (i, p) in of.iter().enumerate() {
                for c in 0..3 {
                    t[c][i] = p[c];
                }
            }
            t
        };
        Some(LaneTables {
            axis: self.axis.cell.iter().map(|&c| c as u32).collect(),
            shift: self.grid.trailing_zeros(),
            masks,
            points: soa(&self.points),
            colors: soa(&self.colors),
            len: self.points.len(),
            oklab,
        })
    }
}

/// The index of the point of `ids` nearest to `q`, the first in `ids` on ties (so the lowest,
/// for ascending `ids`).
fn closest(q: [f32; 3], points: &[[f32; 3]], ids: impl IntoIterator<Item = u16>) -> u16 {
    let mut best = (f32::INFINITY, 0);
    for c in ids {
        let d = dist2(q, points[c as usize]);
        if d < best.0 {
            best = (d, c);
        }
    }
    best.1
}

/// A box of `span`³ grid cells whose first cell is `low` (per-channel cell numbers).
#[derive(Debug, Clone, Copy)]
struct Block {
    low: [usize; 3],
    span: usize,
}

/// The colours of `among` that can be nearest somewhere in `block`: every colour within
/// `d0 + 2r` of the block centre's image (module docs), `r` the corners' largest deviation
/// times `margin`.
fn candidates(
    block: Block,
    axis: &Axis,
    space: Space,
    corners: &[[f32; 3]],
    points: &[[f32; 3]],
    among: &[u16],
    margin: f32,
) -> Vec<u16> {
    let Block { low, span } = block;
    let lo = low.map(|i| axis.edges[i]);
    let hi = low.map(|i| axis.edges[i + span]);
    let centre = space.to_distance(std::array::from_fn(|i| 0.5 * (lo[i] + hi[i])));
    let side = axis.edges.len();
    let mut radius2: f32 = 0.0;
    for t in 0..8 {
        let [a, b, c] = [t >> 2, t >> 1 & 1, t & 1].map(|bit| bit * span);
        let corner = corners[((low[0] + a) * side + low[1] + b) * side + low[2] + c];
        radius2 = radius2.max(dist2(corner, centre));
    }
    let radius = radius2.sqrt() * margin;
    let d0 = among
        .iter()
        .map(|&i| dist2(centre, points[i as usize]))
        .fold(f32::INFINITY, f32::min)
        .sqrt();
    let keep = (d0 + 2.0 * radius).powi(2);
    among
        .iter()
        .copied()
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
    fn cells_take_two_bytes_when_every_entry_fits() {
        let small = [
            Entry::One(3),
            Entry::Several(0),
            Entry::Several(32_767),
            Entry::One(0),
        ];
        let large = [Entry::One(4096), Entry::Several(32_768), Entry::Several(5)];
        for entries in [&small[..], &large[..]] {
            let cells = Cells::new(entries);
            assert_eq!(matches!(cells, Cells::Narrow(_)), entries.len() == 4);
            for (i, &e) in entries.iter().enumerate() {
                assert_eq!(cells.get(i), e);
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
        // Of random queries, hardly any need converting (measured 0.5 % on this palette).
        let mut rng = StdRng::seed_from_u64(6);
        let converted = (0..100_000)
            .filter(|_| !search.answers_directly(rng.random()))
            .count();
        assert!(converted < 2_000, "{converted} of 100000 converted");
        assert!(matches!(search.cells, Cells::Narrow(_)));
        let cells = search.grid.pow(3);
        let single = (0..cells)
            .filter(|&i| matches!(search.cells.get(i), Entry::One(_)))
            .count();
        assert!(single * 2 > cells, "{single} of {cells}");
    }
}
