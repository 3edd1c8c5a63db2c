//! Precomputed per-axis weight tables: for each output sample, the first source index it reads
//! and the normalised weights of the consecutive source samples from there.
//!
//! **Geometry.** Source pixel `i` covers `[i, i + 1)` and has its centre at `i + 0.5`; the output
//! maps a window `[start, start + extent)` of the source axis (the whole axis unless `resize` crops
//! for `--fit cover`) onto `dst_len` pixels, so output `o` is centred at
//! `start + (o + 0.5) · extent / dst_len`. When shrinking, the kernel is stretched by the scale
//! factor (`x` divided by `extent / dst_len`), so every source pixel contributes: true
//! antialiasing, as in libvips and Pillow. When enlarging it is not stretched: interpolation.
//! [`Filter::Nearest`] is never stretched.
//!
//! **Edges are folded in.** A tap outside the axis reads what the [`Edge`] mode maps it to, so the
//! table adds its weight to that in-range index (for [`Edge::Transparent`] the weight is dropped:
//! it becomes transparency). Every table entry therefore reads only indices inside `0..src_len`,
//! the passes never test a bound, and a 10000:1 shrink of a short axis costs memory in the axis
//! length, not the kernel width. Zero tails are trimmed.
//!
//! **Exact unit sum.** The weights are computed in f64, then quantised ([`unit_sum`]): each
//! becomes an integer multiple `q · 2^-e` with the integers summing to `2^e` exactly (largest
//! remainders get the rounding residue, so no weight moves by more than `2^-e`) and with
//! `Σ|q| ≤ 2^24`. Every partial sum, in any order, is then an integer of at most 24 bits times a
//! power of two, so f32 represents it exactly: the weights of every output sum to exactly 1.0 in
//! f32 whatever order a kernel adds them in, scalar or vectorised. `e` is 24 for non-negative
//! kernels and 23 for the Lanczos and sharp cubics (negative lobes make `Σ|w|` exceed 1).
//! Transparent edges drop whole multiples, so what stays is still exact: 1 minus what fell out.
//!
//! **Shared windows.** An output whose window lies inside the axis and whose kernel arguments
//! are bit for bit an earlier output's gets that output's weights without recomputing them:
//! every interior output of an integer ratio (a 4096 → 1024 shrink computes one), and one per
//! period of the other exact ratios. The key is the arguments themselves, not the phase, so the
//! table is exactly the one computed output by output.

use std::collections::HashMap;

use super::edge::Edge;
use super::filter::Filter;

/// The taps of one output sample: `weights[k]` multiplies source sample `first + k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Taps<'a> {
    /// The first source index read, always inside the axis.
    pub first: usize,
    /// The weights of `first, first + 1, …`; never empty, first and last non-zero.
    pub weights: &'a [f32],
}

/// The weight table of one axis.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisWeights {
    src_len: usize,
    firsts: Vec<usize>,
    /// `coeffs[offsets[o]..offsets[o + 1]]` are output `o`'s weights.
    offsets: Vec<usize>,
    coeffs: Vec<f32>,
}

impl AxisWeights {
    /// The table mapping a whole axis of `src_len` samples onto `dst_len`.
    ///
    /// # Panics
    ///
    /// If a length is 0.
    pub fn new(filter: Filter, edge: Edge, src_len: usize, dst_len: usize) -> AxisWeights {
        AxisWeights::for_window(filter, edge, src_len, (0.0, src_len as f64), dst_len)
    }

    /// The table mapping the source window `(start, extent)` (continuous coordinates; a centred
    /// crop for `--fit cover`) onto `dst_len` samples; taps beyond the window still read the
    /// pixels there, the edge mode applies only beyond the axis.
    ///
    /// # Panics
    ///
    /// If a length is 0 or the window is empty or not inside `[0, src_len]`.
    pub fn for_window(
        filter: Filter,
        edge: Edge,
        src_len: usize,
        window: (f64, f64),
        dst_len: usize,
    ) -> AxisWeights {
        AxisWeights::build(filter, edge, src_len, window, dst_len, true)
    }

    /// [`AxisWeights::for_window`], sharing the weights of identical interior windows when
    /// `share` (the tests compare with the table computed output by output).
    fn build(
        filter: Filter,
        edge: Edge,
        src_len: usize,
        (start, extent): (f64, f64),
        dst_len: usize,
        share: bool,
    ) -> AxisWeights {
        assert!(src_len > 0 && dst_len > 0, "axes have at least one sample");
        assert!(
            start >= 0.0 && extent > 0.0 && start + extent <= src_len as f64,
            "the window lies inside the axis"
        );
        let scale = extent / dst_len as f64;
        let stretch = if filter.is_point_sampling() {
            1.0
        } else {
            scale.max(1.0)
        };
        let mut table = AxisWeights {
            src_len,
            firsts: Vec::with_capacity(dst_len),
            offsets: Vec::with_capacity(dst_len + 1),
            coeffs: Vec::new(),
        };
        table.offsets.push(0);
        let mut folded = Vec::new();
        // Interior windows already computed, by their arguments' bits: the offset of their
        // first kept tap and their range in `coeffs`.
        let mut computed: HashMap<Vec<u64>, (usize, std::ops::Range<usize>)> = HashMap::new();
        let mut key = Vec::new();
        for o in 0..dst_len {
            let center = start + (o as f64 + 0.5) * scale;
            let taps = RawTaps::new(filter, center, stretch);
            let (lo, hi) = (*taps.indices.start(), *taps.indices.end());
            let interior = share && lo >= 0 && hi < src_len as i64;
            if interior {
                key.clear();
                key.extend(taps.indices().map(|i| taps.argument(i).to_bits()));
                if let Some((lead, range)) = computed.get(&key) {
                    table.firsts.push(lo as usize + lead);
                    table.coeffs.extend_from_within(range.clone());
                    table.offsets.push(table.coeffs.len());
                    continue;
                }
            }
            let from = table.coeffs.len();
            let first = output(taps, edge, src_len, &mut folded, &mut table.coeffs);
            table.firsts.push(first);
            table.offsets.push(table.coeffs.len());
            if interior {
                computed.insert(key.clone(), (first - lo as usize, from..table.coeffs.len()));
            }
        }
        table
    }

    /// Samples along the source axis.
    pub fn src_len(&self) -> usize {
        self.src_len
    }

    /// Samples along the output axis.
    pub fn dst_len(&self) -> usize {
        self.firsts.len()
    }

    /// The taps of output `o`.
    pub fn taps(&self, o: usize) -> Taps<'_> {
        Taps {
            first: self.firsts[o],
            weights: &self.coeffs[self.offsets[o]..self.offsets[o + 1]],
        }
    }

    /// The taps of every output, in order.
    pub fn iter(&self) -> impl Iterator<Item = Taps<'_>> {
        (0..self.dst_len()).map(|o| self.taps(o))
    }

    /// Weights in the whole table: the multiply-adds per line this axis costs.
    pub fn tap_count(&self) -> usize {
        self.coeffs.len()
    }

    /// The source indices any output reads (the rows a vertical pass needs).
    pub fn used_range(&self) -> std::ops::Range<usize> {
        let lo = self.firsts.iter().copied().min().unwrap_or(0);
        let hi = self.iter().map(|t| t.first + t.weights.len()).max();
        lo..hi.unwrap_or(0)
    }
}

/// The raw taps of a kernel at one point: an iterator over `(index, weight)`.
///
/// Made by [`RawTaps::new`]; the indices may fall outside the image ([`Edge::map`] says what they
/// read) and the weights are the kernel's values, not yet normalised ([`unit_sum`] does that).
#[derive(Debug, Clone)]
pub struct RawTaps {
    filter: Filter,
    center: f64,
    stretch: f64,
    indices: std::ops::RangeInclusive<i64>,
}

impl RawTaps {
    /// The taps of `filter` centred at the continuous source coordinate `center` and stretched
    /// by `stretch` (1 to interpolate, the scale factor to shrink): every integer index whose
    /// pixel centre `i + 0.5` lies within the support. Point sampling gives the one pixel under
    /// `center`, weight 1.
    pub fn new(filter: Filter, center: f64, stretch: f64) -> RawTaps {
        let indices = if filter.is_point_sampling() {
            let i = center.floor() as i64;
            i..=i
        } else {
            let reach = filter.support() * stretch;
            (center - 0.5 - reach).ceil() as i64..=(center - 0.5 + reach).floor() as i64
        };
        RawTaps {
            filter,
            center,
            stretch,
            indices,
        }
    }

    /// The indices still to come.
    pub fn indices(&self) -> std::ops::RangeInclusive<i64> {
        self.indices.clone()
    }

    /// Where the kernel is evaluated for index `i`: the distance of its pixel centre from the
    /// output's, in units of the stretched kernel (unused by point sampling).
    fn argument(&self, i: i64) -> f64 {
        (i as f64 + 0.5 - self.center) / self.stretch
    }
}

impl Iterator for RawTaps {
    type Item = (i64, f64);

    fn next(&mut self) -> Option<(i64, f64)> {
        let i = self.indices.next()?;
        let w = if self.filter.is_point_sampling() {
            1.0
        } else {
            self.filter.eval(self.argument(i))
        };
        Some((i, w))
    }
}

/// Appends the normalised, trimmed weights of `taps` to `coeffs` and returns the source index
/// of the first; `folded` is scratch space.
fn output(
    taps: RawTaps,
    edge: Edge,
    len: usize,
    folded: &mut Vec<f64>,
    coeffs: &mut Vec<f32>,
) -> usize {
    let (base, lost) = fold(taps, edge, len, folded);
    // The dropped weight takes part in the normalisation as one more entry, then goes.
    folded.push(lost);
    let mut q = unit_sum(folded).expect("every kernel window has a positive sum");
    q.pop();
    let lead = q.iter().take_while(|&&w| w == 0.0).count();
    let tail = q.iter().rev().take_while(|&&w| w == 0.0).count();
    // A transparent edge can leave nothing but zeros (a kernel reaching millions of pixels
    // out): keep one zero tap so every output still has a first index.
    if lead == q.len() {
        coeffs.push(0.0);
        base + lead - 1
    } else {
        coeffs.extend_from_slice(&q[lead..q.len() - tail]);
        base + lead
    }
}

/// Folds `taps` into `out`, indexed from the returned base over in-range source indices; also
/// returns the weight that fell outside a transparent edge.
fn fold(taps: RawTaps, edge: Edge, len: usize, out: &mut Vec<f64>) -> (usize, f64) {
    out.clear();
    let (lo, hi) = (*taps.indices().start(), *taps.indices().end());
    if lo >= 0 && hi < len as i64 {
        // The usual case: the whole window inside the axis, nothing to map.
        out.extend(taps.map(|(_, w)| w));
        return (lo as usize, 0.0);
    }
    // A window over an edge: find the span of in-range indices it reads, then accumulate there.
    let mapped = taps.indices().filter_map(|i| edge.map(i, len));
    let (min, max) = mapped.fold((len, 0), |(a, b), j| (a.min(j), b.max(j)));
    assert!(
        min <= max,
        "the pixel under a centre inside the axis is always read"
    );
    let mut lost = 0.0;
    out.resize(max - min + 1, 0.0);
    for (i, w) in taps {
        match edge.map(i, len) {
            Some(j) => out[j - min] += w,
            None => lost += w,
        }
    }
    (min, lost)
}

/// Quantise raw weights into f32 weights that sum to exactly 1.0 in any order (see the module
/// docs): multiples of `2^-e` whose integers sum to `2^e`, every weight within `2^-e` of its exact
/// normalised value, `Σ|q| ≤ 2^24`. `None` if the raw sum is not positive and finite.
pub fn unit_sum(raw: &[f64]) -> Option<Vec<f32>> {
    let total: f64 = raw.iter().sum();
    if !(total > 0.0 && total.is_finite()) {
        return None;
    }
    (1..=24).rev().find_map(|e| {
        let units = f64::from(1u32 << e);
        let exact: Vec<f64> = raw.iter().map(|w| w / total * units).collect();
        let mut q: Vec<i64> = exact.iter().map(|x| x.floor() as i64).collect();
        // Σ floor lies in (2^e − n, 2^e]: the residue goes to the largest remainders, one unit
        // each, which can raise Σ|q| by at most the residue: try a coarser grid if it could fail.
        let residue = (1i64 << e) - q.iter().sum::<i64>();
        if q.iter().map(|v| v.abs()).sum::<i64>() + residue > 1 << 24 {
            return None;
        }
        give_residue(&exact, &mut q, residue);
        Some(q.iter().map(|&v| v as f32 / units as f32).collect())
    })
}

/// Adds one to `q[k]` (the floors of `exact`) for the `residue` largest remainders
/// `exact[k] − q[k]`, ties to the lower index: deterministic. Shared by [`unit_sum`] and the
/// fixed-point tables, which round to integers the same way at a coarser grid.
pub(crate) fn give_residue(exact: &[f64], q: &mut [i64], residue: i64) {
    let remainder = |k: usize| exact[k] - q[k] as f64;
    let mut order: Vec<usize> = (0..q.len()).collect();
    let top = (residue.max(0) as usize).min(order.len());
    if top > 0 && top < order.len() {
        order.select_nth_unstable_by(top - 1, |&a, &b| {
            remainder(b).total_cmp(&remainder(a)).then(a.cmp(&b))
        });
    }
    for &k in &order[..top] {
        q[k] += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sizes that exercise every path: tiny, primes, exact and odd ratios, extremes.
    const SIZES: [(usize, usize); 16] = [
        (1, 1),
        (1, 7),
        (7, 1),
        (2, 1),
        (3, 2),
        (2, 3),
        (5, 13),
        (13, 5),
        (16, 4),
        (4, 16),
        (100, 99),
        (99, 100),
        (1000, 7),
        (4096, 1024),
        (10000, 1),
        (1, 10000),
    ];

    fn sums(w: &[f32]) -> [f32; 3] {
        let forward = w.iter().fold(0.0f32, |s, &v| s + v);
        let backward = w.iter().rev().fold(0.0f32, |s, &v| s + v);
        let pairs: f32 = w.chunks(2).map(|p| p.iter().sum::<f32>()).sum();
        [forward, backward, pairs]
    }

    #[test]
    fn shared_windows_give_the_table_computed_output_by_output() {
        let windows = |src: usize| [(0.0, src as f64), (0.3, src as f64 * 0.61)];
        let sizes = SIZES
            .iter()
            .copied()
            .chain([(4096, 1000), (1000, 4096), (640, 480)]);
        for (src, dst) in sizes {
            for filter in Filter::ALL {
                for edge in Edge::ALL {
                    for window in windows(src) {
                        let shared = AxisWeights::build(filter, edge, src, window, dst, true);
                        let direct = AxisWeights::build(filter, edge, src, window, dst, false);
                        assert_eq!(
                            shared, direct,
                            "{filter:?} {edge:?} {src}->{dst} {window:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn every_table_sums_to_exactly_one_in_any_order_and_reads_only_inside() {
        for filter in Filter::ALL {
            for edge in [Edge::Clamp, Edge::Reflect, Edge::Wrap] {
                for (src, dst) in SIZES {
                    let table = AxisWeights::new(filter, edge, src, dst);
                    assert_eq!(table.dst_len(), dst);
                    for (o, taps) in table.iter().enumerate() {
                        let what = format!("{filter} {edge} {src}->{dst} output {o}");
                        assert_eq!(sums(taps.weights), [1.0; 3], "{what}");
                        assert!(taps.first + taps.weights.len() <= src, "{what}");
                        assert_ne!(taps.weights[0], 0.0, "{what}");
                        assert_ne!(*taps.weights.last().unwrap(), 0.0, "{what}");
                    }
                }
            }
        }
    }

    #[test]
    fn transparent_edges_lose_exactly_the_weight_outside() {
        // Lanczos 3 shrinking 12 → 4 (stretch 3): output 0 is centred at 1.5, its support of 9
        // reaches 7.5 pixels out on the left. Brute force in f64 gives the lost weight.
        let table = AxisWeights::new(Filter::Lanczos3, Edge::Transparent, 12, 4);
        let raw: Vec<(i64, f64)> = RawTaps::new(Filter::Lanczos3, 1.5, 3.0).collect();
        let total: f64 = raw.iter().map(|t| t.1).sum();
        let inside: f64 = raw
            .iter()
            .filter(|t| (0..12).contains(&t.0))
            .map(|t| t.1)
            .sum();
        let kept = sums(table.taps(0).weights);
        assert!(
            (f64::from(kept[0]) - inside / total).abs() < 1e-6,
            "{kept:?}"
        );
        assert_eq!(kept[0], kept[1]);
        // What fell out is mostly the main lobe's left flank: 6.2 % of the light.
        assert!((kept[0] - 0.938_05).abs() < 1e-5, "{}", kept[0]);
        // An upscale's interior outputs reach nothing outside: exactly 1.
        let up = AxisWeights::new(Filter::CatmullRom, Edge::Transparent, 10, 40);
        assert_eq!(sums(up.taps(20).weights), [1.0; 3]);
        assert!(sums(up.taps(0).weights)[0] < 1.0);
    }

    #[test]
    fn folded_weights_match_brute_force_mapping() {
        for edge in [Edge::Clamp, Edge::Reflect, Edge::Wrap, Edge::Transparent] {
            for (filter, src, dst) in [(Filter::Lanczos3, 5, 3), (Filter::Mitchell, 3, 11)] {
                let table = AxisWeights::new(filter, edge, src, dst);
                let scale = src as f64 / dst as f64;
                for o in 0..dst {
                    let center = (o as f64 + 0.5) * scale;
                    let raw: Vec<(i64, f64)> =
                        RawTaps::new(filter, center, scale.max(1.0)).collect();
                    let total: f64 = raw.iter().map(|t| t.1).sum();
                    let mut expect = vec![0.0; src];
                    for (i, w) in raw {
                        if let Some(j) = edge.map(i, src) {
                            expect[j] += w / total;
                        }
                    }
                    let taps = table.taps(o);
                    for (j, e) in expect.iter().enumerate() {
                        let got = j
                            .checked_sub(taps.first)
                            .and_then(|k| taps.weights.get(k))
                            .map_or(0.0, |&w| f64::from(w));
                        assert!((got - e).abs() <= 1.0 / 8_388_608.0, "{edge} {o} {j}");
                    }
                }
            }
        }
    }

    #[test]
    fn hand_computed_tables() {
        // A 2x box shrink averages pixel pairs: exactly one half each.
        let b = AxisWeights::new(Filter::Box, Edge::Clamp, 8, 4);
        for o in 0..4 {
            assert_eq!(
                b.taps(o),
                Taps {
                    first: 2 * o,
                    weights: &[0.5, 0.5]
                }
            );
        }
        // A 2x bilinear enlargement: output 1 is centred at 0.75, between pixels 0 and 1;
        // output 0 (at 0.25) also reaches pixel -1, which clamps onto pixel 0.
        let t = AxisWeights::new(Filter::Triangle, Edge::Clamp, 4, 8);
        assert_eq!(
            t.taps(1),
            Taps {
                first: 0,
                weights: &[0.75, 0.25]
            }
        );
        assert_eq!(
            t.taps(0),
            Taps {
                first: 0,
                weights: &[1.0]
            }
        );
        // The same with wrap: pixel -1 is pixel 3.
        let w = AxisWeights::new(Filter::Triangle, Edge::Wrap, 4, 8);
        assert_eq!(
            w.taps(0),
            Taps {
                first: 0,
                weights: &[0.75, 0.0, 0.0, 0.25]
            }
        );
        // Nearest never stretches: 3 → 2 samples the pixels under 0.75 and 2.25.
        let n = AxisWeights::new(Filter::Nearest, Edge::Clamp, 3, 2);
        assert_eq!((n.taps(0).first, n.taps(1).first), (0, 2));
        assert_eq!(n.tap_count(), 2);
        // A cover crop: the window [1, 3) of 4 pixels onto 2, by box: pixels 1 and 2 whole.
        let c = AxisWeights::for_window(Filter::Box, Edge::Clamp, 4, (1.0, 2.0), 2);
        assert_eq!((c.taps(0).first, c.taps(1).first), (1, 2));
        assert_eq!(c.used_range(), 1..3);
    }

    #[test]
    fn quantisation_hands_the_residue_to_the_largest_remainders() {
        // Thirds: 2^24 / 3 = 5592405.33 each; the one missing unit goes to the first.
        let q = unit_sum(&[1.0, 1.0, 1.0]).unwrap();
        let units = 16_777_216.0f32;
        assert_eq!(
            q,
            [
                5_592_406.0 / units,
                5_592_405.0 / units,
                5_592_405.0 / units
            ]
        );
        // A kernel with a negative lobe cannot use 2^24 units (Σ|q| would pass 2^24): 2^23.
        let q = unit_sum(&[-0.1, 1.0, 0.3]).unwrap();
        let units = 8_388_608.0f32;
        assert_eq!(
            q,
            [-699_051.0 / units, 6_990_507.0 / units, 2_097_152.0 / units]
        );
        assert_eq!(sums(&q), [1.0; 3]);
        assert_eq!(unit_sum(&[1.0, -1.0]), None);
        assert_eq!(unit_sum(&[f64::NAN]), None);
    }
}
