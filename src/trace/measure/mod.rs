//! What the tracer's speed and accuracy are, measured: the studies behind `toolkit tradeoff` and
//! `toolkit bench trace`.
//!
//! Nothing here is on the rendering path; each study renders or casts through the public stages
//! and returns a [`crate::tradeoff::Table`] (or a throughput summary) for the CLI to print.
//!
//! * [`samples`]: antialiasing samples per pixel against error and time (`tradeoff samples`).
//! * [`precision`]: f32 against f64 geometry (`tradeoff precision`).
//! * [`bvh`]: the BVH against brute force as the triangle count grows (`tradeoff bvh`).
//! * [`bench`]: `bench trace`'s measurement per thread count (BVH builds, the cast, the shaded
//!   render), timed by [`crate::timing`].
//! * [`throughput`]: closest-hit rays per second on a fixed batch of rays, shared with the peer
//!   scripts (`bench trace`).

pub mod bench;
pub mod bvh;
pub mod precision;
pub mod samples;
pub mod throughput;
