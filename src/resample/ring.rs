//! The rows a vertical pass reads, produced just before they are needed and dropped just after:
//! a ring buffer over the source rows of one task (a run of consecutive output rows).
//!
//! Holding a whole intermediate image costs more than the filtering: a 4096² → 1024² shrink
//! would write and re-read 48 MiB of f32, and the kernel spends its time in page faults. The
//! ring holds only the rows the outputs in flight need (for Lanczos 3 shrinking 4x, 25 rows
//! plus one band: 400 KiB at 1024 pixels, inside the L2 cache), each produced once per task.
//!
//! The ring relies on the windows moving forward: the first and last row each output needs
//! never decrease, so a slot can be reused as soon as the current output has passed its row.
//! A wrapped edge breaks that (the first output also reads the last rows); the ring then simply
//! holds every row the task needs. Rows whose weight is 0 in every output (the middle of a wrap
//! window) are never produced.

use std::ops::Range;

use super::weights::AxisWeights;

/// The source rows of one task's outputs, with the slots that hold them: rows of `width`
/// elements `T` (f32 pixels for the float passes, `i16` samples for the fixed-point ones).
#[derive(Debug)]
pub(crate) struct Ring<T> {
    width: usize,
    /// The source rows the task reads, ascending.
    needed: Vec<usize>,
    /// `index_of[r - needed[0]]`: the position of row `r` in `needed`.
    index_of: Vec<usize>,
    /// Per output of the task, the positions in `needed` it reads: `[start, end)`.
    spans: Vec<(usize, usize)>,
    first_output: usize,
    capacity: usize,
    slots: Vec<T>,
    /// `needed[..ready]` have been produced.
    ready: usize,
}

impl<T: Copy> Ring<T> {
    /// The ring for `outputs` of the table `weights`, rows of `width` pixels, produced `band`
    /// at a time, with `group` consecutive outputs read together; slots start as `blank`.
    pub(crate) fn new(
        weights: &AxisWeights,
        outputs: Range<usize>,
        width: usize,
        group: usize,
        band: usize,
        blank: T,
    ) -> Ring<T> {
        // The first and last source row with a non-zero weight, if any (a transparent edge can
        // leave an output nothing).
        let reach = |o: usize| {
            let taps = weights.taps(o);
            let k0 = taps.weights.iter().position(|&w| w != 0.0)?;
            let k1 = taps.weights.iter().rposition(|&w| w != 0.0)?;
            Some((taps.first + k0, taps.first + k1))
        };
        let (lo, hi) = outputs
            .clone()
            .filter_map(reach)
            .fold((usize::MAX, 0), |(lo, hi), (a, b)| (lo.min(a), hi.max(b)));
        let span_len = (hi + 1).saturating_sub(lo);
        let mut used = vec![false; span_len];
        for o in outputs.clone() {
            let taps = weights.taps(o);
            for (k, &w) in taps.weights.iter().enumerate() {
                if w != 0.0 {
                    used[taps.first + k - lo] = true;
                }
            }
        }
        let needed: Vec<usize> = (0..span_len).filter(|&i| used[i]).map(|i| lo + i).collect();
        let mut index_of = vec![usize::MAX; span_len];
        for (i, &r) in needed.iter().enumerate() {
            index_of[r - lo] = i;
        }
        let spans: Vec<(usize, usize)> = outputs
            .clone()
            .map(|o| reach(o).map_or((0, 0), |(a, b)| (index_of[a - lo], index_of[b - lo] + 1)))
            .collect();
        let forward = spans
            .windows(2)
            .all(|p| p[0].0 <= p[1].0 && p[0].1 <= p[1].1);
        let capacity = if forward {
            // A group's rows plus one band produced ahead must fit without overwriting a row
            // the group still reads (see `prepare`).
            let widest = (0..spans.len())
                .map(|i| spans[(i + group - 1).min(spans.len() - 1)].1 - spans[i].0)
                .max()
                .unwrap_or(0);
            (widest + band).min(needed.len())
        } else {
            needed.len()
        };
        Ring {
            width,
            first_output: outputs.start,
            slots: vec![blank; capacity * width],
            needed,
            index_of,
            spans,
            capacity,
            ready: 0,
        }
    }

    /// The next positions of the needed rows to produce before `outputs` can be read: up to
    /// `band` of them from the first not yet produced (reading ahead, so a horizontal band is
    /// full even when an enlargement needs one new row per output), or `None` when all are
    /// there. Producing them and calling [`Ring::mark_ready`] is safe: position `j` overwrites
    /// `j - capacity`, and `capacity ≥ (group's span) + band` keeps that below the first row
    /// the group reads, which later outputs never go back before.
    pub(crate) fn next_band(&self, outputs: Range<usize>, band: usize) -> Option<Range<usize>> {
        let end = outputs
            .map(|o| self.spans[o - self.first_output].1)
            .max()
            .unwrap_or(0);
        (self.ready < end).then(|| self.ready..(self.ready + band).min(self.needed.len()))
    }

    /// The source row at position `j` of the needed rows.
    pub(crate) fn source_row(&self, j: usize) -> usize {
        self.needed[j]
    }

    /// The slot that holds position `j`, to produce it.
    pub(crate) fn slot_mut(&mut self, j: usize) -> &mut [T] {
        let start = (j % self.capacity) * self.width;
        &mut self.slots[start..start + self.width]
    }

    /// Positions up to `end` have been produced.
    pub(crate) fn mark_ready(&mut self, end: usize) {
        self.ready = self.ready.max(end);
    }

    /// Source row `r`, which must be one the task needs and already produced.
    pub(crate) fn row(&self, r: usize) -> &[T] {
        let j = self.index_of[r - self.needed[0]];
        debug_assert!(j < self.ready, "row {r} read before it was produced");
        let start = (j % self.capacity) * self.width;
        &self.slots[start..start + self.width]
    }
}
