//! A ray prepared for traversal: its reciprocal direction for the slab tests and the permutation
//! and shear of the watertight triangle test, computed once per ray instead of once per test.

use glam::DVec3;

/// A ray with unit direction and its per-ray precomputation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceRay {
    /// Start point.
    pub origin: DVec3,
    /// Unit direction.
    pub dir: DVec3,
    /// 1/dir per component (±∞ where a component is ±0).
    pub inv_dir: DVec3,
    /// Whether a component of `dir` is zero: the slab test then guards against 0·∞.
    pub axis_parallel: bool,
    /// The axes permuted so that `dir[k[2]]` has the largest magnitude (Woop et al. 2013).
    pub k: [usize; 3],
    /// Shear taking the permuted direction to +z: (−dx/dz, −dy/dz, 1/dz).
    pub shear: DVec3,
}

impl TraceRay {
    /// Prepare a ray; `dir` must have unit length (t is then a distance).
    pub fn new(origin: DVec3, dir: DVec3) -> TraceRay {
        let a = dir.abs();
        let kz = if a.x > a.y {
            if a.x > a.z { 0 } else { 2 }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let kx = (kz + 1) % 3;
        let ky = (kx + 1) % 3;
        let dz = dir[kz];
        TraceRay {
            origin,
            dir,
            inv_dir: DVec3::ONE / dir,
            axis_parallel: dir.x == 0.0 || dir.y == 0.0 || dir.z == 0.0,
            k: [kx, ky, kz],
            shear: DVec3::new(-dir[kx] / dz, -dir[ky] / dz, 1.0 / dz),
        }
    }
}
