//! A ray prepared for traversal: its reciprocal direction for the slab tests and the permutation
//! and shear of the watertight triangle test, computed once per ray instead of once per test.

use crate::trace::precision::{Real, Vector};

/// A ray with unit direction and its per-ray precomputation, in precision `R`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceRay<R: Real> {
    /// Start point.
    pub origin: R::V,
    /// Unit direction.
    pub dir: R::V,
    /// 1/dir per component (±∞ where a component is ±0).
    pub inv_dir: R::V,
    /// Whether a component of `dir` is zero: the slab test then guards against 0·∞.
    pub axis_parallel: bool,
    /// The axes permuted so that `dir[k[2]]` has the largest magnitude (Woop et al. 2013).
    pub k: [usize; 3],
    /// Shear taking the permuted direction to +z: (−dx/dz, −dy/dz, 1/dz).
    pub shear: R::V,
}

impl<R: Real> TraceRay<R> {
    /// Prepare a ray; `dir` must have unit length (t is then a distance).
    #[inline(always)]
    pub fn new(origin: R::V, dir: R::V) -> TraceRay<R> {
        let a = dir.abs().to_array();
        let kz = if a[0] > a[1] {
            if a[0] > a[2] { 0 } else { 2 }
        } else if a[1] > a[2] {
            1
        } else {
            2
        };
        let kx = (kz + 1) % 3;
        let ky = (kx + 1) % 3;
        let d = dir.to_array();
        let dz = d[kz];
        TraceRay {
            origin,
            dir,
            inv_dir: R::V::ONE / dir,
            axis_parallel: d.contains(&R::ZERO),
            k: [kx, ky, kz],
            shear: R::V::new(-d[kx] / dz, -d[ky] / dz, R::ONE / dz),
        }
    }
}
