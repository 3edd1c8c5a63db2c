//! The three loops of the fixed-point path, each as a portable reference and, where the CPU has
//! AVX-512 (BW, VNNI, VBMI), as the vector form in [`super::avx512`], chosen once at run time.
//!
//! Integer sums do not depend on the order of the additions, so the two forms give the same
//! bits (tests compare them on random rows and every table shape): the reference is what the
//! vector code is checked against, and what runs on other CPUs.
//!
//! * [`decode`]: stored levels → working samples through the 256-entry table.
//! * [`encode`]: working samples → stored levels through a table over the clamped range
//!   (linear light; a gather of 16 at a time in the vector form).
//! * [`Vertical`]: `out[x] = Σ w_k · row_k[x]`, rounded: contiguous runs of rows, of working
//!   samples or (stored sRGB values) of the stored levels themselves ([`Tap`]).
//! * [`Horizontal`]: `out[o][c] = Σ w_k · src[first_o + k][c]`, rounded, for 1- and 3-channel
//!   rows (its weight registers are built in `table.rs`, which the vector form reads too).
//!
//! Rounding is half up, `(Σ + 2^13) >> 14`, saturated to `i16` (what the vector pack does).

use std::ops::Range;
use std::sync::OnceLock;

use super::avx512;
use super::table::{DecodeTable, ENCODE_PAD, Horizontal, LEVEL_SHIFT, PAD, SHIFT};

/// Whether this CPU runs the vector forms.
pub(crate) fn vectorised() -> bool {
    static AVAILABLE: OnceLock<bool> = OnceLock::new();
    *AVAILABLE.get_or_init(avx512::available)
}

/// `Σ` of `shift` fraction bits rounded and saturated as the passes store it.
fn round(sum: i32, shift: u32) -> i16 {
    ((sum + (1 << (shift - 1))) >> shift).clamp(i32::from(i16::MIN), i32::from(i16::MAX)) as i16
}

/// A sample type the vertical pass reads rows of.
pub(crate) trait Tap: Copy + Into<i32> + Sync {
    /// Fraction bits of `Σ w · sample` over the working samples the pass writes.
    const SHIFT: u32;
    /// The vector form of [`Vertical::apply`].
    fn vector(pairs: &[(i32, &[Self], &[Self])], out: &mut [i16], cols: Range<usize>);
}

/// Working samples (decoded rows).
impl Tap for i16 {
    const SHIFT: u32 = SHIFT;
    fn vector(pairs: &[(i32, &[i16], &[i16])], out: &mut [i16], cols: Range<usize>) {
        avx512::vertical(pairs, out, cols);
    }
}

/// Stored levels of an image filtered on its stored sRGB values, read straight from the
/// source: their working value is `level · 2^LEVEL_SHIFT` (`Codec8`, `codec.rs`), so
/// `Σ w · level` has `SHIFT - LEVEL_SHIFT` fraction bits of a working sample, and the rounded
/// result is bit for bit the one of the decoded rows. This saves decoding: a shrink reads each
/// source row about six times, from the cache, as bytes.
impl Tap for u8 {
    const SHIFT: u32 = SHIFT - LEVEL_SHIFT;
    fn vector(pairs: &[(i32, &[u8], &[u8])], out: &mut [i16], cols: Range<usize>) {
        avx512::vertical_levels(pairs, out, cols);
    }
}

/// Working samples of the stored levels `src` into `out` (same length).
pub(crate) fn decode(table: &DecodeTable, src: &[u8], out: &mut [i16]) {
    assert_eq!(src.len(), out.len(), "one sample per level");
    if vectorised() {
        avx512::decode(table, src, out);
    } else {
        decode_reference(table, src, out);
    }
}

fn decode_reference(table: &DecodeTable, src: &[u8], out: &mut [i16]) {
    for (o, &s) in out.iter_mut().zip(src) {
        *o = table.samples[usize::from(s)];
    }
}

/// The levels of working samples `src` into `out` (same length) through `table`, the level of
/// each sample in `0..=top` (`top = table.len() - 1 - ENCODE_PAD`; samples outside clamp).
pub(crate) fn encode(table: &[u8], src: &[i16], out: &mut [u8]) {
    assert_eq!(src.len(), out.len(), "one level per sample");
    assert!(table.len() > ENCODE_PAD, "a padded table");
    if vectorised() {
        avx512::encode(table, src, out);
    } else {
        encode_reference(table, src, out);
    }
}

fn encode_reference(table: &[u8], src: &[i16], out: &mut [u8]) {
    let top = (table.len() - 1 - ENCODE_PAD) as i32;
    for (o, &v) in out.iter_mut().zip(src) {
        *o = table[i32::from(v).clamp(0, top) as usize];
    }
}

/// One output row of the vertical pass: `(weight, row)` taps without their zero weights, also
/// packed in pairs for the vector form (the weights of a pair in one i32, low half first; an
/// odd tap pairs with itself at weight 0). Built once per output row and applied to column
/// ranges, so a group of rows can be computed block by block while the block is in L1.
#[derive(Debug)]
pub(crate) struct Vertical<'r, T> {
    taps: Vec<(i16, &'r [T])>,
    pairs: Vec<(i32, &'r [T], &'r [T])>,
}

impl<'r, T: Tap> Vertical<'r, T> {
    /// The row `Σ w · row` over `taps`.
    pub(crate) fn new(taps: impl Iterator<Item = (i16, &'r [T])>) -> Vertical<'r, T> {
        let taps: Vec<(i16, &[T])> = taps.filter(|&(w, _)| w != 0).collect();
        let pairs = if vectorised() {
            taps.chunks(2)
                .map(|p| {
                    let (w0, r0) = p[0];
                    let (w1, r1) = p.get(1).copied().unwrap_or((0, r0));
                    ((i32::from(w1) << 16) | i32::from(w0 as u16), r0, r1)
                })
                .collect()
        } else {
            Vec::new()
        };
        Vertical { taps, pairs }
    }

    /// Samples `cols` of the row into `out[cols]`; every tap's row covers `cols`.
    pub(crate) fn apply(&self, out: &mut [i16], cols: Range<usize>) {
        assert!(
            cols.end <= out.len() && self.taps.iter().all(|(_, row)| row.len() >= cols.end),
            "every row covers the columns"
        );
        if self.pairs.is_empty() {
            self.apply_reference(out, cols);
        } else {
            T::vector(&self.pairs, out, cols);
        }
    }

    fn apply_reference(&self, out: &mut [i16], cols: Range<usize>) {
        for x in cols {
            let sum: i32 = self
                .taps
                .iter()
                .map(|&(w, row)| i32::from(w) * row[x].into())
                .sum();
            out[x] = round(sum, T::SHIFT);
        }
    }
}

/// The loops of the horizontal pass (its weight layout is in [`super::table`]).
impl<const C: usize> Horizontal<C> {
    /// Filters `src` (`src_len · C` samples followed by at least [`PAD`] readable ones) into
    /// `out` (`dst_len · C` samples).
    pub(crate) fn filter(&self, src: &[i16], out: &mut [i16]) {
        self.filter_rows([src], [out]);
    }

    /// [`Horizontal::filter`] on `R` rows at once: the vector form shares each output's
    /// weights and bookkeeping between them.
    pub(crate) fn filter_rows<const R: usize>(&self, src: [&[i16]; R], out: [&mut [i16]; R]) {
        for (src, out) in src.iter().zip(&out) {
            assert!(
                src.len() >= self.axis.src_len() * C + PAD,
                "a padded source row"
            );
            assert_eq!(out.len(), self.axis.dst_len() * C, "one output row");
        }
        if vectorised() {
            avx512::horizontal(self, src, out);
        } else {
            for (src, out) in src.into_iter().zip(out) {
                self.filter_reference(src, out);
            }
        }
    }

    fn filter_reference(&self, src: &[i16], out: &mut [i16]) {
        for (o, px) in out.chunks_exact_mut(C).enumerate() {
            let (first, w) = self.axis.taps(o);
            for (c, v) in px.iter_mut().enumerate() {
                let sum: i32 = w
                    .iter()
                    .enumerate()
                    .map(|(k, &w)| i32::from(w) * i32::from(src[(first + k) * C + c]))
                    .sum();
                *v = round(sum, SHIFT);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::resample::edge::Edge;
    use crate::resample::filter::Filter;
    use crate::resample::fixed::table::{FixedAxis, SHAPES};
    use crate::resample::weights::AxisWeights;

    /// Seeded samples over the whole working range, ringing included.
    fn samples(n: usize, seed: u64) -> Vec<i16> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                (s % 26000) as i16 - 3000
            })
            .collect()
    }

    #[test]
    fn decode_forms_agree_on_every_level() {
        let table = DecodeTable::new(std::array::from_fn(|k| (k as i16 - 100) * 97));
        let src: Vec<u8> = (0..1000).map(|i| (i * 37 % 256) as u8).collect();
        let mut fast = vec![0; src.len()];
        let mut reference = vec![0; src.len()];
        decode(&table, &src, &mut fast);
        decode_reference(&table, &src, &mut reference);
        assert_eq!(fast, reference);
    }

    /// The vertical forms agree on rows of `T` made from `samples` by `sample`.
    fn vertical_agrees<T: Tap + std::fmt::Debug + Default + PartialEq>(sample: fn(i16) -> T) {
        for taps in [1, 2, 5, 12, 25] {
            for width in [1, 31, 32, 33, 63, 64, 65, 100, 3 * 1024 + 7] {
                let rows: Vec<Vec<T>> = (0..taps)
                    .map(|k| {
                        let row = samples(width, 7 + k as u64 * 131);
                        row.into_iter().map(sample).collect()
                    })
                    .collect();
                let weights = samples(taps, 99);
                let v = Vertical::new(
                    weights
                        .iter()
                        .map(|&w| w / 16)
                        .zip(rows.iter().map(|r| r.as_slice())),
                );
                for cols in [0..width, width / 3..width, 0..width / 2] {
                    let mut fast = vec![0; width];
                    let mut reference = vec![0; width];
                    v.apply(&mut fast, cols.clone());
                    v.apply_reference(&mut reference, cols.clone());
                    assert_eq!(fast, reference, "{taps} taps, width {width}, {cols:?}");
                    assert!(
                        fast[..cols.start].iter().all(|&s| s == 0)
                            && fast[cols.end..].iter().all(|&s| s == 0),
                        "outside untouched"
                    );
                }
            }
        }
    }

    #[test]
    fn encode_forms_agree_and_clamp() {
        let mut table: Vec<u8> = (0..=1000).map(|v| (v * 7 % 256) as u8).collect();
        table.extend([0; ENCODE_PAD]);
        for n in [0, 1, 15, 16, 17, 100, 3 * 1024 + 5] {
            let src: Vec<i16> = samples(n, n as u64 + 3).iter().map(|&s| s / 20).collect();
            let mut fast = vec![0; n];
            let mut reference = vec![0; n];
            encode(&table, &src, &mut fast);
            encode_reference(&table, &src, &mut reference);
            assert_eq!(fast, reference, "{n} samples");
        }
        let mut ends = [9u8; 3];
        encode(&table, &[-5, 1000, 30000], &mut ends);
        assert_eq!(ends, [table[0], table[1000], table[1000]]);
    }

    #[test]
    fn vertical_forms_agree_on_samples_and_levels() {
        vertical_agrees::<i16>(|s| s);
        vertical_agrees::<u8>(|s| s as u8);
    }

    fn horizontal_agrees<const C: usize>() {
        for filter in [
            Filter::Box,
            Filter::Mitchell,
            Filter::Lanczos3,
            Filter::Lanczos4,
        ] {
            for (src, dst) in SHAPES {
                let axis = FixedAxis::new(&AxisWeights::new(filter, Edge::Clamp, src, dst));
                let h = Horizontal::<C>::new(axis);
                let rows: [Vec<i16>; 4] = std::array::from_fn(|r| {
                    let mut row = samples(src * C, (src + 1000 * r) as u64);
                    row.extend([i16::MAX; PAD]);
                    row
                });
                let mut reference = vec![vec![0; dst * C]; 4];
                for (row, out) in rows.iter().zip(&mut reference) {
                    h.filter_reference(row, out);
                }
                let mut fast = vec![0; dst * C];
                h.filter(&rows[0], &mut fast);
                assert_eq!(fast, reference[0], "{filter:?} {src}->{dst}, {C} channels");
                let mut four = vec![vec![0; dst * C]; 4];
                let [a, b, c, d] = &mut four[..] else {
                    unreachable!("four rows")
                };
                h.filter_rows([&rows[0][..], &rows[1], &rows[2], &rows[3]], [a, b, c, d]);
                assert_eq!(
                    four, reference,
                    "{filter:?} {src}->{dst}, {C} channels, 4 rows"
                );
            }
        }
    }

    #[test]
    fn horizontal_forms_agree_for_grey_and_rgb() {
        horizontal_agrees::<1>();
        horizontal_agrees::<3>();
    }

    #[test]
    fn rounding_is_half_up_and_saturates() {
        assert_eq!(round(8192, SHIFT), 1);
        assert_eq!(round(8191, SHIFT), 0);
        assert_eq!(round(-8192, SHIFT), 0);
        assert_eq!(round(-8193, SHIFT), -1);
        assert_eq!(round(128, 8), 1);
        assert_eq!(round(127, 8), 0);
        assert_eq!(round(i32::MAX / 2, SHIFT), i16::MAX);
        assert_eq!(round(i32::MIN / 2, SHIFT), i16::MIN);
    }
}
