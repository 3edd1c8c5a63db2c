//! What a hit reports: the surface point with its rounding-error bound, the normals and the
//! material ([`SurfaceHit`]), and the same for many lanes at once ([`SurfaceRows`]).

use crate::trace::lanes::{self, Rows};
use crate::trace::precision::Real;
use crate::trace::scene::MaterialId;

/// A surface point with its rounding-error bound and geometric normal: what a ray is spawned from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint<R: Real> {
    /// The computed hit point.
    pub p: R::V,
    /// Per-axis bound on |computed − exact|.
    pub error: R::V,
    /// Unit geometric normal (either orientation).
    pub normal: R::V,
}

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

/// The [`SurfaceHit`] fields of `N` hits but the distance and material, lanes last: what the
/// packet path completes and shades a packet's hits from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceRows<R: Real, const N: usize> {
    /// [`SurfacePoint::p`] per lane.
    pub p: Rows<R, N>,
    /// [`SurfacePoint::error`] per lane.
    pub error: Rows<R, N>,
    /// [`SurfacePoint::normal`] per lane.
    pub normal: Rows<R, N>,
    /// [`SurfaceHit::shading_normal`] per lane.
    pub shading: Rows<R, N>,
}

impl<R: Real, const N: usize> SurfaceRows<R, N> {
    /// Every lane zero, to be filled in.
    #[inline(always)]
    pub fn zero() -> Self {
        let zero = [[R::ZERO; N]; 3];
        SurfaceRows {
            p: zero,
            error: zero,
            normal: zero,
            shading: zero,
        }
    }

    /// Lane `l`'s surface point.
    #[inline(always)]
    pub fn point(&self, l: usize) -> SurfacePoint<R> {
        SurfacePoint {
            p: lanes::lane(&self.p, l),
            error: lanes::lane(&self.error, l),
            normal: lanes::lane(&self.normal, l),
        }
    }

    /// Store `hit`'s surface into lane `l`.
    #[inline(always)]
    pub fn set(&mut self, l: usize, hit: &SurfaceHit<R>) {
        lanes::set_lane(&mut self.p, l, hit.surface.p);
        lanes::set_lane(&mut self.error, l, hit.surface.error);
        lanes::set_lane(&mut self.normal, l, hit.surface.normal);
        lanes::set_lane(&mut self.shading, l, hit.shading_normal);
    }
}
