//! Honest floating point for secondary rays: rounding-error bounds and ray spawning, in one place.
//!
//! Following pbrt-v4 (`OffsetRayOrigin`, `ray.h`; Pharr, Jakob, Humphreys, *PBR* 4th ed. §6.8), a
//! hit point carries a conservative per-axis bound on its rounding error. A new ray starts at the
//! point pushed along the geometric normal just past that bound, to the side the ray leaves by,
//! with the result rounded away from the surface. So a spawned ray never re-hits the surface it
//! leaves, at any scene scale, and no fixed epsilon appears anywhere in the tracer. Shadow rays to
//! a light at a finite distance stop a small *fraction* short of it ([`SHADOW_EPSILON`]), which is
//! scale-free.

use glam::DVec3;

/// Unit roundoff of `f64` (half the machine epsilon).
const UNIT_ROUNDOFF: f64 = f64::EPSILON * 0.5;

/// γ(n) = nu / (1 − nu): the bound on the relative error of n chained `f64` operations
/// (Higham; pbrt-v4 `gamma`).
pub const fn gamma(n: u32) -> f64 {
    let nu = n as f64 * UNIT_ROUNDOFF;
    nu / (1.0 - nu)
}

/// Fraction of a shadow segment left out at the light's end (pbrt-v4's `ShadowEpsilon`), so the
/// light's own position is never counted as a blocker.
pub const SHADOW_EPSILON: f64 = 1e-4;

/// A surface point with its rounding-error bound and geometric normal: what a ray is spawned from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// The computed hit point.
    pub p: DVec3,
    /// Per-axis bound on |computed − exact|.
    pub error: DVec3,
    /// Unit geometric normal (either orientation).
    pub normal: DVec3,
}

impl SurfacePoint {
    /// The origin for a ray leaving in direction `w`: offset along the normal, toward `w`'s side,
    /// by the error bound projected on the normal, each coordinate rounded away from the surface.
    pub fn offset_origin(&self, w: DVec3) -> DVec3 {
        let d = self.normal.abs().dot(self.error);
        let mut offset = self.normal * d;
        if w.dot(self.normal) < 0.0 {
            offset = -offset;
        }
        let mut po = self.p + offset;
        for axis in 0..3 {
            if offset[axis] > 0.0 {
                po[axis] = po[axis].next_up();
            } else if offset[axis] < 0.0 {
                po[axis] = po[axis].next_down();
            }
        }
        po
    }

    /// A ray toward `target` (a point light): unit direction, and the distance at which to stop,
    /// just short of the target.
    pub fn ray_to(&self, target: DVec3) -> (DVec3, DVec3, f64) {
        let towards = target - self.p;
        let origin = self.offset_origin(towards);
        let d = target - origin;
        let dist = d.length();
        (origin, d / dist, dist * (1.0 - SHADOW_EPSILON))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_matches_its_definition() {
        let u = f64::EPSILON / 2.0;
        assert_eq!(gamma(5), 5.0 * u / (1.0 - 5.0 * u));
        assert!(gamma(1) > 1.1e-16 && gamma(1) < 1.2e-16);
    }

    #[test]
    fn offset_moves_to_the_leaving_side_and_past_the_bound() {
        let sp = SurfacePoint {
            p: DVec3::new(1.0, 2.0, 3.0),
            error: DVec3::splat(1e-10),
            normal: DVec3::Z,
        };
        let up = sp.offset_origin(DVec3::new(0.3, 0.0, 1.0));
        let down = sp.offset_origin(DVec3::new(0.3, 0.0, -1.0));
        assert!(up.z > 3.0 + 1e-10 && up.z < 3.0 + 1.1e-10);
        assert!(down.z < 3.0 - 1e-10 && down.z > 3.0 - 1.1e-10);
        assert_eq!((up.x, up.y), (1.0, 2.0));
    }

    #[test]
    fn ray_to_stops_short_of_the_target() {
        let sp = SurfacePoint {
            p: DVec3::ZERO,
            error: DVec3::ZERO,
            normal: DVec3::Y,
        };
        let (o, d, t_max) = sp.ray_to(DVec3::new(0.0, 4.0, 0.0));
        assert_eq!(o, DVec3::ZERO);
        assert_eq!(d, DVec3::Y);
        assert_eq!(t_max, 4.0 * (1.0 - SHADOW_EPSILON));
    }
}
