//! What accuracy costs in time: every knob that trades quality for speed (filter, dither method,
//! samples per pixel, ...) is measured, setting by setting, as a [`Table`] of time and error that
//! the program prints and draws ([`chart`]) itself, so a user sees the trade instead of being
//! told about it.
//!
//! Times are medians of repeated runs in this process ([`crate::timing::median_seconds`]); errors come from
//! [`crate::metrics`], the same numbers `toolkit compare` prints.

mod chart;
mod table;

pub use chart::chart;
pub use table::{Measure, Row, Table};
