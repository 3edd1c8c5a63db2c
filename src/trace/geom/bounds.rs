//! Axis-aligned bounding boxes and the ray–slab test the BVH traverses with.

use glam::DVec3;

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
    /// `inv_dir` is `1 / dir` per component, finite: ±`f64::MAX` for a zero component (see
    /// [`TraceRay`](super::ray::TraceRay)), so no 0·∞ NaN arises for a ray parallel to a slab
    /// and starting on its plane; on the face counts as inside. The far distance is
    /// enlarged by 1 + 2γ(3) so rounding cannot make a ray that grazes a face miss (Ize 2013;
    /// pbrt-v4 `Bounds3::IntersectP`).
    #[inline]
    pub fn hit(&self, origin: DVec3, inv_dir: DVec3, t_max: f64) -> Option<f64> {
        let t0 = (self.min - origin) * inv_dir;
        let t1 = (self.max - origin) * inv_dir;
        let near = t0.min(t1);
        let far = t0.max(t1) * FAR_SCALE;
        let t_near = near.x.max(near.y).max(near.z).max(0.0);
        let t_far = far.x.min(far.y).min(far.z).min(t_max);
        (t_near <= t_far).then_some(t_near)
    }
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
        let o = DVec3::new(0.0, 0.0, -5.0);
        let inv = super::super::ray::TraceRay::new(DVec3::ZERO, DVec3::Z).inv_dir;
        assert_eq!(b.hit(o, inv, f64::INFINITY), Some(4.0));
        assert_eq!(b.hit(o, inv, 3.0), None);
        // Parallel to the x slabs, exactly on the face plane x = 1: still inside (grazing).
        let graze = DVec3::new(1.0, 0.0, -5.0);
        assert_eq!(b.hit(graze, inv, f64::INFINITY), Some(4.0));
        let outside = DVec3::new(1.0 + 1e-9, 0.0, -5.0);
        assert_eq!(b.hit(outside, inv, f64::INFINITY), None);
        assert_eq!(b.area(), 24.0);
        assert_eq!(Bounds::EMPTY.area(), 0.0);
    }
}
