//! Where a pixel's camera rays go: the sub-pixel sample positions and their per-pixel streams.
//!
//! The camera itself (frame, window, perspective or parallel rays) is [`crate::project::Camera`],
//! the one camera `toolkit project` uses too, so `trace` renders with the projection `project`
//! computes. This folder holds what the tracer adds on top: [`sampling`] (multi-jittered pixel
//! samples from per-pixel ChaCha8 streams); lens and time sampling belong here as well.

pub mod sampling;
