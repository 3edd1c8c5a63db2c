//! Ray–primitive geometry in either precision ([`crate::trace::precision::Real`]): the shapes of a
//! scene, their bounds, what a hit reports, and where a secondary ray leaving a hit starts.
//!
//! Each test returns only the distance along the ray and the data needed to finish the hit later
//! (barycentrics for triangles), so the BVH can test many primitives cheaply and complete one
//! [`SurfaceHit`] for the closest.
//!
//! * [`sphere`], [`triangle`]: the shapes and their intersection tests (new primitives go here,
//!   one file each).
//! * [`bounds`]: axis-aligned boxes and the slab test; [`ray`]: the ray in the geometry's
//!   precision.
//! * [`surface`]: what a hit reports; [`offset`]: rounding-error bounds and the origin offsets
//!   that keep a spawned ray from re-hitting its surface.

pub mod bounds;
pub mod offset;
pub mod ray;
pub mod sphere;
pub mod surface;
pub mod triangle;

pub use surface::{SurfaceHit, SurfacePoint, SurfaceRows};
