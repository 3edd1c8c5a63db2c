//! The BVH's public queries, each compiled a second time for AVX2 and chosen at run time
//! (`multiversion`, as the resampler's kernels): the crate builds for baseline x86-64 (SSE2),
//! where a wide node's eight f32 child boxes (or four f64 ones) take two 128-bit registers per
//! row and most operations need a register copy first; with AVX2 a row is one 256-bit register
//! and the instructions take three operands.
//!
//! Nothing here changes an answer: each compilation is [`Bvh::closest_portable`] or
//! [`Bvh::any_hit_portable`] inlined into a body that may use more instructions. Rust never
//! contracts `a * b + c` into a fused multiply-add unless asked (`mul_add`), and FMA is not
//! enabled anyway, so every rounding is the same; the test below compares the two on random
//! scenes bit for bit.

use multiversion::multiversion;

use super::packet::{PACKET, PacketBest, RayPacket};
use super::packet_hits::PacketHits;
use super::primitive::{PrimitiveHit, TraversalCounts};
use super::tree::Bvh;
use crate::trace::geom::SurfaceHit;
use crate::trace::geom::ray::TraceRay;
use crate::trace::precision::Real;

impl<R: Real> Bvh<R> {
    /// The closest hit in `(0, t_max)`.
    pub fn closest_hit(
        &self,
        ray: &TraceRay<R>,
        t_max: R,
        counts: &mut TraversalCounts,
    ) -> Option<SurfaceHit<R>> {
        let (index, hit) = self.closest(ray, t_max, counts)?;
        Some(self.complete(ray, index, &hit))
    }

    /// The closest hit's primitive index (in leaf order) and distance, without completing it:
    /// what the property tests compare with brute force.
    pub fn closest(
        &self,
        ray: &TraceRay<R>,
        t_max: R,
        counts: &mut TraversalCounts,
    ) -> Option<(usize, PrimitiveHit<R>)> {
        closest(self, ray, t_max, counts)
    }

    /// Whether anything lies on the ray in `(0, t_max)`; the traversal stops at the first leaf
    /// holding a blocker.
    pub fn any_hit(&self, ray: &TraceRay<R>, t_max: R, counts: &mut TraversalCounts) -> bool {
        any_hit(self, ray, t_max, counts)
    }

    /// [`Bvh::closest`] for each ray of a packet (lane `l` answers its ray `l`; lanes past
    /// `rays.len()` are `None`): the same primitive and distance as one ray at a time.
    pub fn closest_packet(
        &self,
        rays: &RayPacket<R>,
        t_max: R,
        counts: &mut TraversalCounts,
    ) -> [Option<(usize, PrimitiveHit<R>)>; PACKET] {
        let best = closest_packet(self, rays, t_max, counts);
        let mut out = [None; PACKET];
        for (l, out) in out.iter_mut().enumerate() {
            *out = best.hit(self, l);
        }
        out
    }

    /// [`Bvh::any_hit`] for each ray of a packet, ray `l` limited to `t_max[l]` (one limit per
    /// ray). A ray whose limit is −∞ is not cast (it answers `false` and does no work), so a
    /// packet can keep its rays in the lanes of the rays they serve.
    pub fn any_hit_packet(
        &self,
        rays: &RayPacket<R>,
        t_max: &[R],
        counts: &mut TraversalCounts,
    ) -> [bool; PACKET] {
        any_hit_packet(self, rays, t_max, counts)
    }

    /// [`Bvh::closest_hit`] for each ray of a packet: [`Bvh::closest_packet`] completed. Inlined
    /// into its caller, the renderer's vectorised tile loop.
    #[inline(always)]
    pub fn closest_hit_packet(
        &self,
        rays: &RayPacket<R>,
        t_max: R,
        counts: &mut TraversalCounts,
    ) -> PacketHits<R> {
        let best = closest_packet(self, rays, t_max, counts);
        self.complete_packet(rays, &best)
    }
}

/// [`Bvh::closest`] for the best target this CPU has.
#[multiversion(targets("x86_64+avx2+bmi1+bmi2+lzcnt+popcnt"))]
pub(super) fn closest<R: Real>(
    bvh: &Bvh<R>,
    ray: &TraceRay<R>,
    t_max: R,
    counts: &mut TraversalCounts,
) -> Option<(usize, PrimitiveHit<R>)> {
    bvh.closest_portable(ray, t_max, counts)
}

/// [`Bvh::any_hit`] for the best target this CPU has.
#[multiversion(targets("x86_64+avx2+bmi1+bmi2+lzcnt+popcnt"))]
pub(super) fn any_hit<R: Real>(
    bvh: &Bvh<R>,
    ray: &TraceRay<R>,
    t_max: R,
    counts: &mut TraversalCounts,
) -> bool {
    bvh.any_hit_portable(ray, t_max, counts)
}

/// [`Bvh::closest_packet`] for the best target this CPU has (AVX-512: a packet's 16 f32 lanes
/// in one register).
#[multiversion(targets(
    "x86_64+avx512f+avx512bw+avx512vl+avx512dq+avx2+bmi1+bmi2+lzcnt+popcnt",
    "x86_64+avx2+bmi1+bmi2+lzcnt+popcnt"
))]
pub(super) fn closest_packet<R: Real>(
    bvh: &Bvh<R>,
    rays: &RayPacket<R>,
    t_max: R,
    counts: &mut TraversalCounts,
) -> PacketBest<R> {
    bvh.closest_packet_portable(rays, t_max, counts)
}

/// [`Bvh::any_hit_packet`] for the best target this CPU has.
#[multiversion(targets(
    "x86_64+avx512f+avx512bw+avx512vl+avx512dq+avx2+bmi1+bmi2+lzcnt+popcnt",
    "x86_64+avx2+bmi1+bmi2+lzcnt+popcnt"
))]
pub(super) fn any_hit_packet<R: Real>(
    bvh: &Bvh<R>,
    rays: &RayPacket<R>,
    t_max: &[R],
    counts: &mut TraversalCounts,
) -> [bool; PACKET] {
    bvh.any_hit_packet_portable(rays, t_max, counts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::bvh::Primitive;
    use crate::trace::geom::sphere::SphereGeom;
    use crate::trace::geom::triangle::TriangleGeom;
    use crate::trace::precision::Vector;
    use glam::DVec3;

    fn rng(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A soup of triangles (sides up to 3.5) and spheres in a 20-unit cube, rays from anywhere: the
    /// dispatched queries against the portable ones; returns how many rays hit.
    fn same_answers<R: Real>() -> usize {
        let mut seed = 0x2545_f491_4f6c_dd1d;
        let mut prims = Vec::new();
        for k in 0..3000 {
            let c = DVec3::new(rng(&mut seed), rng(&mut seed), rng(&mut seed)) * 20.0 - 10.0;
            if k % 50 == 0 {
                prims.push(Primitive::Sphere(SphereGeom {
                    center: R::V::from_dvec3(c),
                    radius: R::from_f64(0.1 + rng(&mut seed)),
                    material: k,
                }));
            } else {
                let mut d =
                    || (DVec3::new(rng(&mut seed), rng(&mut seed), rng(&mut seed)) - 0.5) * 4.0;
                prims.push(Primitive::Triangle(TriangleGeom {
                    p: [c, c + d(), c + d()].map(R::V::from_dvec3),
                    n: None,
                    material: k,
                }));
            }
        }
        let bvh = Bvh::<R>::from_primitives(prims);
        let mut hits = 0;
        for _ in 0..4000 {
            let o = DVec3::new(rng(&mut seed), rng(&mut seed), rng(&mut seed)) * 30.0 - 15.0;
            let d = (DVec3::new(rng(&mut seed), rng(&mut seed), rng(&mut seed)) - 0.5).normalize();
            let ray = TraceRay::new(R::V::from_dvec3(o), R::V::from_dvec3(d));
            let (mut a, mut b) = (TraversalCounts::default(), TraversalCounts::default());
            let want = bvh.closest_portable(&ray, R::INFINITY, &mut a);
            assert_eq!(bvh.closest(&ray, R::INFINITY, &mut b), want, "ray {o} {d}");
            let limit = R::from_f64(5.0);
            let blocked = bvh.any_hit_portable(&ray, limit, &mut a);
            assert_eq!(bvh.any_hit(&ray, limit, &mut b), blocked, "ray {o} {d}");
            assert_eq!(a, b);
            hits += want.is_some() as usize;
        }
        hits
    }

    /// The dispatched compilation gives the portable one's hits, distances, barycentrics and
    /// traversal counts, bit for bit, in both precisions.
    #[test]
    fn dispatched_queries_give_the_portable_bits() {
        let (a, b) = (same_answers::<f32>(), same_answers::<f64>());
        assert!(a > 1000 && b > 1000, "the test must exercise hits: {a} {b}");
    }
}
