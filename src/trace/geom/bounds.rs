//! Axis-aligned bounding boxes and the ray–slab test the BVH traverses with.

use super::ray::TraceRay;
use crate::trace::precision::{Real, Vector, gamma};

/// An axis-aligned box; [`Bounds::EMPTY`] contains nothing and is the identity of `union`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds<R: Real> {
    /// Minimum corner.
    pub min: R::V,
    /// Maximum corner.
    pub max: R::V,
}

impl<R: Real> Bounds<R> {
    /// The empty box.
    pub const EMPTY: Bounds<R> = Bounds {
        min: R::V::INFINITY,
        max: R::V::NEG_INFINITY,
    };

    /// The smallest box holding both.
    pub fn union(self, other: Bounds<R>) -> Bounds<R> {
        Bounds {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// The smallest box holding `self` and `p`.
    pub fn with_point(self, p: R::V) -> Bounds<R> {
        Bounds {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// The centre (meaningless for the empty box).
    pub fn centroid(&self) -> R::V {
        (self.min + self.max) * R::from_f64(0.5)
    }

    /// Surface area, 0 for the empty box (the SAH's cost weight).
    pub fn area(&self) -> f64 {
        let d = (self.max - self.min).to_dvec3();
        if d.min_element() < 0.0 {
            0.0
        } else {
            2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
        }
    }

    /// Entry distance of the ray into the box if it enters within `[0, t_max]`.
    ///
    /// The far distance is enlarged by 1 + 2γ(3) so rounding cannot make a ray that grazes a face
    /// miss (Ize 2013; pbrt-v4 `Bounds3::IntersectP`). A ray with a zero direction component
    /// takes a separate path: 0·∞ = NaN there when it starts exactly on that slab's plane, and the
    /// slab then does not constrain it (on the face counts as inside).
    #[inline]
    pub fn hit(&self, ray: &TraceRay<R>, t_max: R) -> Option<R> {
        let t0 = (self.min - ray.origin) * ray.inv_dir;
        let t1 = (self.max - ray.origin) * ray.inv_dir;
        let (near, far) = if ray.axis_parallel {
            (
                t0.nan_to(R::NEG_INFINITY).min(t1.nan_to(R::NEG_INFINITY)),
                t0.nan_to(R::INFINITY).max(t1.nan_to(R::INFINITY)),
            )
        } else {
            (t0.min(t1), t0.max(t1))
        };
        // 1 + 2γ(3), the robust slab test's enlargement of far distances.
        let far = far * (R::ONE + R::from_f64(2.0) * gamma::<R>(3));
        let t_near = near.max_element().max(R::ZERO);
        let t_far = far.min_element().min(t_max);
        (t_near <= t_far).then_some(t_near)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn slab_test_hits_misses_and_grazes() {
        let b = Bounds::<f64> {
            min: DVec3::splat(-1.0),
            max: DVec3::splat(1.0),
        };
        let along_z = |x: f64| TraceRay::new(DVec3::new(x, 0.0, -5.0), DVec3::Z);
        assert_eq!(b.hit(&along_z(0.0), f64::INFINITY), Some(4.0));
        assert_eq!(b.hit(&along_z(0.0), 3.0), None);
        // Parallel to the x slabs, exactly on the face planes x = ±1: inside (grazing).
        assert_eq!(b.hit(&along_z(1.0), f64::INFINITY), Some(4.0));
        assert_eq!(b.hit(&along_z(-1.0), f64::INFINITY), Some(4.0));
        assert_eq!(b.hit(&along_z(1.0 + 1e-9), f64::INFINITY), None);
        // Not parallel: the fast path agrees.
        let tilted = TraceRay::new(
            DVec3::new(0.0, 0.0, -5.0),
            DVec3::new(0.1, 0.0, 1.0).normalize(),
        );
        assert!(b.hit(&tilted, f64::INFINITY).is_some());
        assert_eq!(b.area(), 24.0);
        assert_eq!(Bounds::<f32>::EMPTY.area(), 0.0);
    }
}
