//! What accuracy costs in time: every knob that trades quality for speed (filter, dither method,
//! samples per pixel, ...) is measured, setting by setting, as a [`Table`] of time and error that
//! the program prints and draws ([`chart`]) itself, so a user sees the trade instead of being
//! told about it.
//!
//! Times are medians of repeated runs in this process ([`median_seconds`]); errors come from
//! [`crate::metrics`], the same numbers `toolkit compare` prints.

mod chart;
mod table;

pub use chart::chart;
pub use table::{Measure, Row, Table};

use std::time::Instant;

/// The median wall time, in seconds, of `runs` calls of `f` (at least one), and the last result.
pub fn median_seconds<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut times = Vec::with_capacity(runs.max(1));
    let mut last = None;
    for _ in 0..runs.max(1) {
        let start = Instant::now();
        let out = f();
        times.push(start.elapsed().as_secs_f64());
        last = Some(out);
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    (median, last.expect("at least one run"))
}
