//! `trace`: the course ray tracer (Guy, UMN CSci 5607), exact to its scene format.
//!
//! The folders follow the one-way data path; each stage reads only what the stages before it
//! made:
//!
//! ```text
//!  scene file ──parse──▶ Scene ──plan──▶ Plan ─┐
//!  (2017 / colon        (scene/:        (plan.rs: the effects
//!   syntax)              model, demo,    the scene calls for)
//!                        generated meshes)      │
//!                             │                 ▼
//!                             └──geom──▶ primitives ──bvh──▶ Bvh
//!                                (geom/: shapes,          (bvh/: build,
//!                                 hits, ray offsets)       traversal, packets)
//!                                                          │
//!  camera/ (where a pixel's rays go) ──rays──▶ shade/ (integrator, lights,
//!                                              Phong terms, lane-wise twins)
//!                                                          │ colours
//!                                                          ▼
//!                                  film/ (film, quantiser, regions, tiles,
//!                                         part files, merge) ──▶ io
//! ```
//!
//! * [`parse`]: scene files → [`scene::Scene`], with positioned errors and warnings.
//! * [`scene`]: what a scene *is* (syntax-free, f64), its validation, the built-in demo and the
//!   generated meshes of the tests and benchmarks.
//! * [`plan`]: which effects the scene calls for, derived once; `--explain` prints it.
//! * [`precision`]: the float type the geometry is computed in (`f32` or `f64`).
//! * [`lanes`]: vectors of many rays or hits stored lanes last, shared by the packet paths.
//! * [`geom`]: ray–primitive intersection, bounds, hits and the offsets that start secondary
//!   rays.
//! * [`bvh`]: the bounding-volume hierarchy, its build and its single-ray and packet queries.
//! * [`shade`]: what a ray sees: the recursion of the shading model, the lights, the packet path.
//! * [`camera`]: where a pixel's camera rays go (the camera itself is [`crate::project::Camera`]).
//! * [`film`]: the film and its quantiser, the part of the image a render covers, tiles, part
//!   files and their merge.
//! * [`render`]: the driver that runs the stages in order, with counts and timings.
//! * [`stats`]: the counters `--stats` prints.
//! * [`measure`]: what the tracer's speed and accuracy are, measured (`toolkit bench trace`,
//!   `toolkit tradeoff samples|precision|bvh`).

pub mod bvh;
pub mod camera;
pub mod film;
pub mod geom;
pub mod lanes;
pub mod measure;
pub mod parse;
pub mod plan;
pub mod precision;
pub mod render;
pub mod scene;
pub mod shade;
pub mod stats;
#[cfg(test)]
mod tests;
