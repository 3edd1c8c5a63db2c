//! What a ray sees: the recursion of the course's shading model, the lights, and the packet path.
//!
//! * [`integrator`]: the reference recursion (one ray at a time): ambient, diffuse, Phong
//!   highlight, shadow rays, mirror and refraction, as `docs/scene-format.md` §5 defines them.
//! * [`light`]: what each light delivers to a point (direction, distance, intensity).
//! * `terms`: the per-point terms both paths share (shadow segments, the Phong lit term, Snell),
//!   so they compute alike.
//! * `lit_lanes` and `packet`: the lane-wise twins for coherent camera rays (a 4×4 packet at a
//!   time), bit for bit the reference's numbers lane by lane.
//!
//! New light sources and estimators (area lights, occlusion, environment maps) and materials
//! (textures) go in this folder.

pub mod integrator;
pub mod light;
mod lit_lanes;
mod packet;
mod terms;
