//! Ray–primitive geometry in either precision ([`crate::trace::real::Real`]): the spheres and triangles of a scene, their bounds, and what a
//! hit reports.
//!
//! Each test returns only the distance along the ray and the data needed to finish the hit later
//! (barycentrics for triangles), so the BVH can test many primitives cheaply and complete one
//! [`SurfaceHit`] for the closest.

pub mod bounds;
pub mod ray;
pub mod sphere;
pub mod triangle;

use super::real::Real;
use super::scene::MaterialId;
use super::spawn::SurfacePoint;

/// A completed hit: where, with which normals and material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceHit<R: Real> {
    /// Distance along the (unit-direction) ray.
    pub t: R,
    /// The point, its error bound and its unit geometric normal, oriented *outward* (spheres: away
    /// from the centre; flat triangles: by the winding; normal triangles: toward the interpolated
    /// normals' side), for spawning and for deciding entering versus leaving.
    pub surface: SurfacePoint<R>,
    /// Unit shading normal, on the same side as `surface.normal`.
    pub shading_normal: R::V,
    /// The primitive's material.
    pub material: MaterialId,
}
