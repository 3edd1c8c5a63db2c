//! Packet traversal: up to [`PACKET`] coherent rays (a 4×4 pixel tile's primary rays, or their
//! shadow rays toward one light) walk the 4-wide BVH together.
//!
//! Why: one ray at a time loads every node it visits on its own; neighbouring camera rays visit
//! almost the same nodes, so on a large mesh (the 1.3M-triangle icosphere's BVH is ~180 MB) the
//! single-ray traversal waits on memory. A packet loads each node once for all its rays and
//! tests a child box against the rays lanes last (`[R; PACKET]` rows, one or two vector
//! registers), so the node loads, the stack traffic and the child ordering are shared.
//!
//! What stays per ray, so each ray's answer is the one it gets alone: its slab test (the
//! arithmetic of [`super::wide::WideNode::hit`] lane by lane, near and far planes chosen by its
//! own direction's signs), its distance limit (its closest hit so far), and its leaf tests (the
//! same [`Bvh::leaf_closest`] and [`Bvh::leaf_blocks`] the single-ray queries call). A child is
//! entered when any active ray enters it, and a ray is active in a subtree only while its entry
//! distance is within its own limit, as a lone ray would cull. Children are visited nearest
//! first by the least entry distance of the packet's rays; the visiting order differs from a
//! lone ray's, which the closest-hit rule ([`super::Best`]: least t, then least index) makes
//! irrelevant. Diverging rays simply leave lanes inactive; the renderer uses packets only for
//! coherent rays (primary rays and the shadow rays of one light), secondary rays stay single.
//!
//! `--stats` counts each active ray's work: the box tests of a node (its children, once per
//! active ray) and the primitives of a leaf (once per active ray), so the counts are per-ray
//! work as for single rays, though not the same numbers (a packet's rays may visit a node a lone
//! ray would have culled earlier, or the reverse).

use arrayvec::ArrayVec;

use super::wide::{EMPTY, LEAF, W, WideNode};
use super::{Best, Bvh, PrimitiveHit, STACK, TraversalCounts, cull_limit};
use crate::trace::geom::SurfaceHit;
use crate::trace::geom::ray::TraceRay;
use crate::trace::real::{Real, Vector, gamma};

/// Rays per packet: a 4×4 tile; 16 f32 lanes fill one AVX-512 register or two AVX2 ones.
pub const PACKET: usize = 16;

/// A bit per lane.
type Mask = u32;

/// The slab-test constants of every ray of a packet, lanes last.
struct SlabLanes<R: Real> {
    origin: [[R; PACKET]; 3],
    inv_dir: [[R; PACKET]; 3],
    /// Per axis and lane: the direction's reciprocal is negative, so the ray enters through the
    /// box's maximum on that axis.
    neg: [[bool; PACKET]; 3],
    far_scale: R,
}

impl<R: Real> SlabLanes<R> {
    fn new(rays: &[TraceRay<R>]) -> SlabLanes<R> {
        let mut s = SlabLanes {
            origin: [[R::ZERO; PACKET]; 3],
            inv_dir: [[R::ZERO; PACKET]; 3],
            neg: [[false; PACKET]; 3],
            far_scale: R::ONE + R::from_f64(2.0) * gamma::<R>(3),
        };
        for (l, ray) in rays.iter().enumerate() {
            let (o, inv) = (ray.origin.to_array(), ray.inv_dir.to_array());
            for a in 0..3 {
                s.origin[a][l] = o[a];
                s.inv_dir[a][l] = inv[a];
                s.neg[a][l] = inv[a] < R::ZERO;
            }
        }
        s
    }

    /// Per lane, where the ray enters child `c`'s box within `[0, limit]`, or +∞ when it does
    /// not: [`WideNode::hit`]'s operations for one box and many rays (a lane whose limit is −∞
    /// never enters).
    #[inline(always)]
    fn child_hits(&self, node: &WideNode<R>, c: usize, limit: &[R; PACKET]) -> [R; PACKET] {
        let mut t_near = [R::ZERO; PACKET];
        let mut t_far = *limit;
        for a in 0..3 {
            let (lo, hi) = (node.bounds[0][a][c], node.bounds[1][a][c]);
            for l in 0..PACKET {
                let (near, far) = if self.neg[a][l] { (hi, lo) } else { (lo, hi) };
                let (o, inv) = (self.origin[a][l], self.inv_dir[a][l]);
                let n = (near - o) * inv;
                let f = (far - o) * inv * self.far_scale;
                t_near[l] = if n > t_near[l] { n } else { t_near[l] };
                t_far[l] = if f < t_far[l] { f } else { t_far[l] };
            }
        }
        let mut out = [R::INFINITY; PACKET];
        for l in 0..PACKET {
            if t_near[l] <= t_far[l] {
                out[l] = t_near[l];
            }
        }
        out
    }
}

/// What a packet traversal does at a leaf.
trait LeafVisit<R: Real> {
    /// Test `leaf` for the lanes of `mask`, lowering their limits; whether to stop.
    fn visit(&mut self, bvh: &Bvh<R>, leaf: usize, mask: Mask, limit: &mut [R; PACKET]) -> bool;
}

/// The lowest lane of a non-empty `mask`, removed from it.
#[inline(always)]
fn pop_lane(mask: &mut Mask) -> usize {
    let l = mask.trailing_zeros() as usize;
    *mask &= *mask - 1;
    l
}

/// Closest hits: each lane's [`Best`], its limit following its best distance.
struct Closest<'a, R: Real> {
    rays: &'a [TraceRay<R>],
    best: [Best<R>; PACKET],
}

impl<R: Real> LeafVisit<R> for Closest<'_, R> {
    #[inline(always)]
    fn visit(
        &mut self,
        bvh: &Bvh<R>,
        leaf: usize,
        mut mask: Mask,
        limit: &mut [R; PACKET],
    ) -> bool {
        while mask != 0 {
            let l = pop_lane(&mut mask);
            bvh.leaf_closest(leaf, &self.rays[l], &mut self.best[l]);
            limit[l] = cull_limit(self.best[l].t);
        }
        false
    }
}

/// Shadow answers: a lane is done (its limit −∞, never active again) at its first blocker,
/// the packet when every lane is.
struct AnyHit<'a, R: Real> {
    rays: &'a [TraceRay<R>],
    t_max: &'a [R],
    found: [bool; PACKET],
    open: Mask,
}

impl<R: Real> LeafVisit<R> for AnyHit<'_, R> {
    #[inline(always)]
    fn visit(
        &mut self,
        bvh: &Bvh<R>,
        leaf: usize,
        mut mask: Mask,
        limit: &mut [R; PACKET],
    ) -> bool {
        while mask != 0 {
            let l = pop_lane(&mut mask);
            if bvh.leaf_blocks(leaf, &self.rays[l], self.t_max[l]) {
                self.found[l] = true;
                limit[l] = R::NEG_INFINITY;
                self.open &= !(1 << l);
            }
        }
        self.open == 0
    }
}

impl<R: Real> Bvh<R> {
    /// [`Bvh::closest`] for each of up to [`PACKET`] rays (lane `l` answers `rays[l]`; lanes
    /// past `rays.len()` are `None`): the same primitive and distance as one ray at a time.
    pub fn closest_packet(
        &self,
        rays: &[TraceRay<R>],
        t_max: R,
        counts: &mut TraversalCounts,
    ) -> [Option<(usize, PrimitiveHit<R>)>; PACKET] {
        super::dispatch::closest_packet(self, rays, t_max, counts)
    }

    /// [`Bvh::closest_hit`] for each of up to [`PACKET`] rays: [`Bvh::closest_packet`]
    /// completed.
    pub fn closest_hit_packet(
        &self,
        rays: &[TraceRay<R>],
        t_max: R,
        counts: &mut TraversalCounts,
    ) -> [Option<SurfaceHit<R>>; PACKET] {
        let hits = self.closest_packet(rays, t_max, counts);
        let mut out = [None; PACKET];
        for (l, (ray, hit)) in rays.iter().zip(hits).enumerate() {
            out[l] = hit.map(|(index, hit)| self.complete(ray, index, &hit));
        }
        out
    }

    /// [`Bvh::any_hit`] for each of up to [`PACKET`] rays, ray `l` limited to `t_max[l]`.
    pub fn any_hit_packet(
        &self,
        rays: &[TraceRay<R>],
        t_max: &[R],
        counts: &mut TraversalCounts,
    ) -> [bool; PACKET] {
        super::dispatch::any_hit_packet(self, rays, t_max, counts)
    }

    /// [`Bvh::closest_packet`] as written, inlined into each compilation `dispatch.rs` chooses
    /// from.
    #[inline(always)]
    pub(super) fn closest_packet_portable(
        &self,
        rays: &[TraceRay<R>],
        t_max: R,
        counts: &mut TraversalCounts,
    ) -> [Option<(usize, PrimitiveHit<R>)>; PACKET] {
        let mut visit = Closest {
            rays,
            best: [Best::new(t_max); PACKET],
        };
        self.traverse_packet(rays, [cull_limit(t_max); PACKET], counts, &mut visit);
        visit.best.map(|b| b.hit())
    }

    /// [`Bvh::any_hit_packet`] as written, inlined into each compilation `dispatch.rs` chooses
    /// from.
    #[inline(always)]
    pub(super) fn any_hit_packet_portable(
        &self,
        rays: &[TraceRay<R>],
        t_max: &[R],
        counts: &mut TraversalCounts,
    ) -> [bool; PACKET] {
        assert_eq!(rays.len(), t_max.len(), "one limit per ray");
        let mut limit = [R::NEG_INFINITY; PACKET];
        for (limit, &t) in limit.iter_mut().zip(t_max) {
            *limit = cull_limit(t);
        }
        let mut visit = AnyHit {
            rays,
            t_max,
            found: [false; PACKET],
            open: (1 << rays.len()) - 1,
        };
        self.traverse_packet(rays, limit, counts, &mut visit);
        visit.found
    }

    /// Visit the leaves the packet's rays reach with `visit` (a trait rather than a closure, so
    /// the leaf tests are inlined into the traversal's dispatched compilation), which may lower
    /// the lanes' limits and says when to stop. A child is pushed when any
    /// lane enters it within its limit, with every lane's entry distance; when popped, the lanes
    /// still active are those whose entry is within their (possibly lowered) limit.
    #[inline(always)]
    fn traverse_packet(
        &self,
        rays: &[TraceRay<R>],
        mut limit: [R; PACKET],
        counts: &mut TraversalCounts,
        visit: &mut impl LeafVisit<R>,
    ) {
        assert!(rays.len() <= PACKET, "at most {PACKET} rays per packet");
        if self.nodes.is_empty() || rays.is_empty() {
            return;
        }
        for l in &mut limit[rays.len()..] {
            *l = R::NEG_INFINITY;
        }
        let slab = SlabLanes::new(rays);
        let mut stack = ArrayVec::<(u32, [R; PACKET]), STACK>::new();
        let mut current = 0usize;
        let mut mask: Mask = (1 << rays.len()) - 1;
        loop {
            let node = &self.nodes[current];
            counts.node_tests += node.children() * u64::from(mask.count_ones());
            let mut lane_limit = [R::NEG_INFINITY; PACKET];
            for l in 0..PACKET {
                if mask >> l & 1 != 0 {
                    lane_limit[l] = limit[l];
                }
            }
            // The entered children, sorted by the packet's least entry distance, farthest first.
            let mut entered = [(0u32, R::ZERO, [R::ZERO; PACKET]); W];
            let mut n = 0;
            for (c, &child) in node.child.iter().enumerate() {
                if child == EMPTY {
                    continue;
                }
                let t = slab.child_hits(node, c, &lane_limit);
                let key = t
                    .iter()
                    .fold(R::INFINITY, |m, &t| if t < m { t } else { m });
                if key < R::INFINITY {
                    let mut j = n;
                    while j > 0 && entered[j - 1].1 < key {
                        entered[j] = entered[j - 1];
                        j -= 1;
                    }
                    entered[j] = (child, key, t);
                    n += 1;
                }
            }
            // Cannot overflow: STACK bounds what the tree's depth lets pile up.
            stack.extend(entered[..n].iter().map(|&(child, _, t)| (child, t)));
            loop {
                let Some((code, t_enter)) = stack.pop() else {
                    return;
                };
                let mut active: Mask = 0;
                for l in 0..PACKET {
                    let on = t_enter[l] < R::INFINITY && t_enter[l] <= limit[l];
                    active |= Mask::from(on) << l;
                }
                if active == 0 {
                    continue;
                }
                if code & LEAF == 0 {
                    current = code as usize;
                    mask = active;
                    break;
                }
                let leaf = (code & !LEAF) as usize;
                let lf = &self.leaves[leaf];
                counts.primitive_tests += (u64::from(lf.triangles) + u64::from(lf.spheres))
                    * u64::from(active.count_ones());
                if visit.visit(self, leaf, active, &mut limit) {
                    return;
                }
            }
        }
    }
}

#[cfg(test)]
#[path = "packet_tests.rs"]
mod tests;
