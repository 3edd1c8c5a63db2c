//! Work counters for `--stats`: rays cast by kind and the intersection work they caused.
//! Each tile counts into its own [`RayCounts`]; tiles' counts are summed, so the totals do not
//! depend on the thread count or the tiling.

use std::ops::AddAssign;

use crate::trace::bvh::TraversalCounts;

/// Rays cast by kind, and the BVH work.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RayCounts {
    /// Camera rays, one per pixel.
    pub primary: u64,
    /// Shadow rays toward lights.
    pub shadow: u64,
    /// Mirror rays (Ks ≠ 0).
    pub reflection: u64,
    /// Refracted rays (Kt ≠ 0).
    pub refraction: u64,
    /// Box and primitive tests done by all of them.
    pub traversal: TraversalCounts,
}

impl RayCounts {
    /// All rays.
    pub fn total(&self) -> u64 {
        self.primary + self.shadow + self.reflection + self.refraction
    }
}

impl AddAssign for RayCounts {
    fn add_assign(&mut self, o: Self) {
        self.primary += o.primary;
        self.shadow += o.shadow;
        self.reflection += o.reflection;
        self.refraction += o.refraction;
        self.traversal += o.traversal;
    }
}
