//! Honest floating point for secondary rays: rounding-error bounds and ray spawning, in one place.
//!
//! Following pbrt-v4 (`OffsetRayOrigin`, `ray.h`; Pharr, Jakob, Humphreys, *PBR* 4th ed. §6.8), a
//! hit point carries a conservative per-axis bound on its rounding error. A new ray starts at the
//! point pushed along the geometric normal just past that bound, to the side the ray leaves by,
//! with the result rounded away from the surface. So a spawned ray never re-hits the surface it
//! leaves, at any scene scale, and no fixed epsilon appears anywhere in the tracer. Shadow rays to
//! a light at a finite distance stop a small *fraction* short of it ([`SHADOW_EPSILON`]), which is
//! scale-free.

use crate::trace::geom::surface::{SurfacePoint, SurfaceRows};
use crate::trace::lanes::{self, Rows};
use crate::trace::precision::{Real, Vector};

/// Fraction of a shadow segment left out at the light's end (pbrt-v4's `ShadowEpsilon`), so the
/// light's own position is never counted as a blocker.
pub const SHADOW_EPSILON: f64 = 1e-4;

impl<R: Real> SurfacePoint<R> {
    /// The origin for a ray leaving in direction `w`: offset along the normal, toward `w`'s side,
    /// by the error bound projected on the normal, each coordinate rounded away from the surface.
    #[inline(always)]
    pub fn offset_origin(&self, w: R::V) -> R::V {
        let d = self.normal.abs().dot(self.error);
        let mut offset = self.normal * d;
        if w.dot(self.normal) < R::ZERO {
            offset = -offset;
        }
        let mut po = (self.p + offset).to_array();
        let offset = offset.to_array();
        for axis in 0..3 {
            if offset[axis] > R::ZERO {
                po[axis] = po[axis].next_up();
            } else if offset[axis] < R::ZERO {
                po[axis] = po[axis].next_down();
            }
        }
        R::V::from_array(po)
    }

    /// A ray toward `target` (a point light): origin, unit direction, and the distance at which
    /// to stop, just short of the target.
    #[inline(always)]
    pub fn ray_to(&self, target: R::V) -> (R::V, R::V, R) {
        let towards = target - self.p;
        let origin = self.offset_origin(towards);
        let d = target - origin;
        let dist = d.length();
        (
            origin,
            d / dist,
            dist * (R::ONE - R::from_f64(SHADOW_EPSILON)),
        )
    }
}

/// [`SurfacePoint::offset_origin`] for `N` points at once (lane `l`: the point of `surface` and
/// the direction of `w` in that lane), with its operations lane by lane, so each lane has its
/// bits.
#[inline(always)]
pub fn offset_origins<R: Real, const N: usize>(
    surface: &SurfaceRows<R, N>,
    w: &Rows<R, N>,
) -> Rows<R, N> {
    let mut abs_normal = surface.normal;
    for row in &mut abs_normal {
        for c in row {
            *c = c.abs();
        }
    }
    let d = lanes::dot(&abs_normal, &surface.error);
    let side = lanes::dot(w, &surface.normal);
    let mut out = [[R::ZERO; N]; 3];
    for (a, out) in out.iter_mut().enumerate() {
        for (l, out) in out.iter_mut().enumerate() {
            let mut offset = surface.normal[a][l] * d[l];
            if side[l] < R::ZERO {
                offset = -offset;
            }
            let po = surface.p[a][l] + offset;
            *out = if offset > R::ZERO {
                po.next_up()
            } else if offset < R::ZERO {
                po.next_down()
            } else {
                po
            };
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec3, Vec3};
    use rand::{Rng, SeedableRng, rngs::StdRng};

    /// [`offset_origins`] lane by lane against [`SurfacePoint::offset_origin`], bit for bit:
    /// random points, bounds and normals (with zero components and zero bounds, where a
    /// coordinate stays put), directions on either side.
    fn lanes_match_scalar<R: Real>() {
        const N: usize = 16;
        let mut rng = StdRng::seed_from_u64(11);
        let v = |rng: &mut StdRng| DVec3::new(rng.random(), rng.random(), rng.random()) - 0.5;
        for round in 0..300 {
            let mut rows = SurfaceRows::zero();
            let mut w = [[R::ZERO; N]; 3];
            let mut points = Vec::new();
            for l in 0..N {
                let mut normal = v(&mut rng).normalize();
                if (round + l) % 5 == 0 {
                    normal = DVec3::new(normal.x, 0.0, -normal.z).normalize();
                }
                let error = if (round + l) % 7 == 0 {
                    DVec3::ZERO
                } else {
                    v(&mut rng).abs() * 1e-6
                };
                let sp = SurfacePoint::<R> {
                    p: R::V::from_dvec3(v(&mut rng) * [1e-4, 1.0, 1e4][l % 3]),
                    error: R::V::from_dvec3(error),
                    normal: R::V::from_dvec3(normal),
                };
                let dir = R::V::from_dvec3(v(&mut rng));
                lanes::set_lane(&mut rows.p, l, sp.p);
                lanes::set_lane(&mut rows.error, l, sp.error);
                lanes::set_lane(&mut rows.normal, l, sp.normal);
                lanes::set_lane(&mut w, l, dir);
                points.push((sp, dir));
            }
            let got = offset_origins(&rows, &w);
            for (l, (sp, dir)) in points.iter().enumerate() {
                let bits = |v: R::V| v.to_array().map(|c| c.to_f64().to_bits());
                assert_eq!(
                    bits(lanes::lane(&got, l)),
                    bits(sp.offset_origin(*dir)),
                    "lane {l}"
                );
            }
        }
    }

    #[test]
    fn lane_offsets_have_the_scalar_bits() {
        lanes_match_scalar::<f32>();
        lanes_match_scalar::<f64>();
    }

    #[test]
    fn offset_moves_to_the_leaving_side_and_past_the_bound() {
        let sp = SurfacePoint::<f64> {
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
        let sp = SurfacePoint::<f32> {
            p: Vec3::ZERO,
            error: Vec3::ZERO,
            normal: Vec3::Y,
        };
        let (o, d, t_max) = sp.ray_to(Vec3::new(0.0, 4.0, 0.0));
        assert_eq!(o, Vec3::ZERO);
        assert_eq!(d, Vec3::Y);
        assert_eq!(t_max, 4.0 * (1.0 - SHADOW_EPSILON as f32));
    }
}
