//! Axis-aligned bounding boxes and the ray–slab test the BVH traverses with.

use glam::DVec3;

use super::ray::TraceRay;

/// An axis-aligned box; [`Bounds::EMPTY`] contains nothing and is the identity of `union`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Minimum corner.
    pub min: DVec3,
    /// Maximum corner.
    pub max: DVec3,
}

impl Bounds {
    /// The empty box.
    pub const EMPTY: Bounds = Bounds {
        min: DVec3::INFINITY,
        max: DVec3::NEG_INFINITY,
    };

    /// The smallest box holding both.
    pub fn union(self, other: Bounds) -> Bounds {
        Bounds {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// The smallest box holding `self` and `p`.
    pub fn with_point(self, p: DVec3) -> Bounds {
        Bounds {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// The centre (meaningless for the empty box).
    pub fn centroid(&self) -> DVec3 {
        (self.min + self.max) * 0.5
    }

    /// Surface area, 0 for the empty box (the SAH's cost weight).
    pub fn area(&self) -> f64 {
        let d = self.max - self.min;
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
    pub fn hit(&self, ray: &TraceRay, t_max: f64) -> Option<f64> {
        let t0 = (self.min - ray.origin) * ray.inv_dir;
        let t1 = (self.max - ray.origin) * ray.inv_dir;
        let (near, far) = if ray.axis_parallel {
            (
                nan_to(t0, f64::NEG_INFINITY).min(nan_to(t1, f64::NEG_INFINITY)),
                nan_to(t0, f64::INFINITY).max(nan_to(t1, f64::INFINITY)),
            )
        } else {
            (t0.min(t1), t0.max(t1))
        };
        let far = far * FAR_SCALE;
        let t_near = near.x.max(near.y).max(near.z).max(0.0);
        let t_far = far.x.min(far.y).min(far.z).min(t_max);
        (t_near <= t_far).then_some(t_near)
    }
}

#[inline]
fn nan_to(v: DVec3, replacement: f64) -> DVec3 {
    DVec3::select(v.is_nan_mask(), DVec3::splat(replacement), v)
}

/// 1 + 2γ(3), the robust slab test's enlargement of far distances.
const FAR_SCALE: f64 = 1.0 + 2.0 * super::super::spawn::gamma(3);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slab_test_hits_misses_and_grazes() {
        let b = Bounds {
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
        assert_eq!(Bounds::EMPTY.area(), 0.0);
    }
}
