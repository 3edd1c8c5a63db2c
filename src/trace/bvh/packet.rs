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
//! same [`Bvh::leaf_closest`] and [`Bvh::leaf_blocks`] the single-ray queries call; at a leaf
//! that 4 or more of a closest-hit packet's rays reach, each triangle is tested against all the
//! rays at once instead, with the same per-lane operations). A child is
//! entered when any active ray enters it, and a ray is active in a subtree only while its entry
//! distance is within its own limit, as a lone ray would cull. Children are visited nearest
//! first by the entry distance of the packet's first active ray (its rays are coherent; the
//! least over all sixteen lanes cost more instructions and found the same hits); the visiting
//! order differs from a
//! lone ray's, which the closest-hit rule ([`super::Best`]: least t, then least index) makes
//! irrelevant. Diverging rays simply leave lanes inactive; the renderer uses packets only for
//! coherent rays (primary rays and the shadow rays of one light), secondary rays stay single.
//!
//! `--stats` counts each active ray's work: the box tests of a node (its children, once per
//! active ray) and the primitives of a leaf (once per active ray), so the counts are per-ray
//! work as for single rays, though not the same numbers (a packet's rays may visit a node a lone
//! ray would have culled earlier, or the reverse).

use arrayvec::ArrayVec;

use super::build::MAX_LEAF;
use super::primitive::{Best, Primitive, PrimitiveHit, TraversalCounts, cull_limit};
use super::tree::{Bvh, STACK};
use super::wide::{EMPTY, LEAF, W, WideNode};
use crate::trace::geom::ray::TraceRay;
use crate::trace::geom::triangle::{LaneHits, TriangleLanes, sheared_lanes};
use crate::trace::precision::{Real, Vector, gamma};

/// Rays per packet: a 4×4 tile; 16 f32 lanes fill one AVX-512 register or two AVX2 ones.
pub const PACKET: usize = 16;

/// A bit per lane.
type Mask = u32;

/// Up to [`PACKET`] rays prepared for traversal together, lanes last: per lane the fields of a
/// [`TraceRay`] (the slab test's reciprocal direction and entry sides, the watertight test's
/// permutation and shear).
///
/// [`RayPacket::new`] works them out lane by lane from origins and directions, the operations of
/// [`TraceRay::new`] on whole rows, so a camera packet costs a few vector divisions instead of
/// sixteen rays' scalar ones and a transposition.
#[derive(Debug, Clone)]
pub struct RayPacket<R: Real> {
    len: usize,
    origin: [[R; PACKET]; 3],
    dir: [[R; PACKET]; 3],
    inv_dir: [[R; PACKET]; 3],
    /// Per axis and lane: the direction's reciprocal is negative, so the ray enters through the
    /// box's maximum on that axis.
    neg: [[bool; PACKET]; 3],
    far_scale: R,
    /// Per lane, the watertight test's axis permutation and shear ([`TraceRay::k`],
    /// [`TraceRay::shear`]).
    k: [[u32; PACKET]; 3],
    shear: [[R; PACKET]; 3],
}

impl<R: Real> RayPacket<R> {
    /// The first `len` lanes of `origin` and unit `dir` (per axis, lanes last) as rays: lane
    /// `l` holds exactly what [`TraceRay::new`] would compute for it. Lanes past `len` are
    /// never traced.
    #[inline(always)]
    pub fn new(origin: &[[R; PACKET]; 3], dir: &[[R; PACKET]; 3], len: usize) -> RayPacket<R> {
        let mut p = RayPacket::blank(len);
        p.origin = *origin;
        p.dir = *dir;
        for ((inv, neg), d) in p.inv_dir.iter_mut().zip(&mut p.neg).zip(dir) {
            for ((inv, neg), &d) in inv.iter_mut().zip(neg).zip(d) {
                *inv = R::ONE / d;
                *neg = *inv < R::ZERO;
            }
        }
        #[allow(clippy::needless_range_loop)] // the lane indexes six rows
        for l in 0..PACKET {
            let [x, y, z] = [dir[0][l], dir[1][l], dir[2][l]];
            let (ax, ay, az) = (x.abs(), y.abs(), z.abs());
            // TraceRay::new's choice of the largest axis, its ties included.
            let kz: u32 = if ax > ay {
                if ax > az { 0 } else { 2 }
            } else if ay > az {
                1
            } else {
                2
            };
            let (kx, ky) = ((kz + 1) % 3, (kz + 2) % 3);
            let pick = |k: u32| match k {
                0 => x,
                1 => y,
                _ => z,
            };
            let (dx, dy, dz) = (pick(kx), pick(ky), pick(kz));
            p.k[0][l] = kx;
            p.k[1][l] = ky;
            p.k[2][l] = kz;
            p.shear[0][l] = -dx / dz;
            p.shear[1][l] = -dy / dz;
            p.shear[2][l] = R::ONE / dz;
        }
        p
    }

    /// The first `len` lanes of `origin` with one unit direction `dir` (shadow rays toward a
    /// directional light): [`RayPacket::new`] for a packet of parallel rays, whose per-ray
    /// fields are worked out once ([`TraceRay::new`]) instead of per lane.
    #[inline(always)]
    pub fn parallel(origin: &[[R; PACKET]; 3], dir: R::V, len: usize) -> RayPacket<R> {
        let ray = TraceRay::<R>::new(R::V::ZERO, dir);
        let mut p = RayPacket::blank(len);
        p.origin = *origin;
        let (d, inv, shear) = (dir.to_array(), ray.inv_dir.to_array(), ray.shear.to_array());
        for a in 0..3 {
            p.dir[a] = [d[a]; PACKET];
            p.inv_dir[a] = [inv[a]; PACKET];
            p.neg[a] = [inv[a] < R::ZERO; PACKET];
            p.k[a] = [ray.k[a] as u32; PACKET];
            p.shear[a] = [shear[a]; PACKET];
        }
        p
    }

    /// The packet of `rays` (at most [`PACKET`]), lane `l` ray `l`.
    pub fn from_rays(rays: &[TraceRay<R>]) -> RayPacket<R> {
        let mut p = RayPacket::blank(rays.len());
        for (l, ray) in rays.iter().enumerate() {
            let (o, d, inv) = (
                ray.origin.to_array(),
                ray.dir.to_array(),
                ray.inv_dir.to_array(),
            );
            let shear = ray.shear.to_array();
            for a in 0..3 {
                p.origin[a][l] = o[a];
                p.dir[a][l] = d[a];
                p.inv_dir[a][l] = inv[a];
                p.neg[a][l] = inv[a] < R::ZERO;
                p.k[a][l] = ray.k[a] as u32;
                p.shear[a][l] = shear[a];
            }
        }
        p
    }

    /// `len` rays with every field zero, to be filled in.
    #[inline(always)]
    fn blank(len: usize) -> RayPacket<R> {
        assert!(len <= PACKET, "at most {PACKET} rays per packet");
        RayPacket {
            len,
            origin: [[R::ZERO; PACKET]; 3],
            dir: [[R::ZERO; PACKET]; 3],
            inv_dir: [[R::ZERO; PACKET]; 3],
            neg: [[false; PACKET]; 3],
            far_scale: R::ONE + R::from_f64(2.0) * gamma::<R>(3),
            k: [[0; PACKET]; 3],
            shear: [[R::ZERO; PACKET]; 3],
        }
    }

    /// Number of rays.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the packet has no ray.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Lane `l` as a single ray (for the leaf tests of lanes that reach a leaf alone, and for
    /// completing a hit).
    #[inline(always)]
    pub fn ray(&self, l: usize) -> TraceRay<R> {
        let v = |rows: &[[R; PACKET]; 3]| R::V::new(rows[0][l], rows[1][l], rows[2][l]);
        let dir = v(&self.dir);
        TraceRay {
            origin: v(&self.origin),
            dir,
            inv_dir: v(&self.inv_dir),
            axis_parallel: dir.to_array().contains(&R::ZERO),
            k: [
                self.k[0][l] as usize,
                self.k[1][l] as usize,
                self.k[2][l] as usize,
            ],
            shear: v(&self.shear),
        }
    }

    /// Triangle `i` of a leaf's pack against every lane's ray, each below its `limit`: the
    /// watertight test of [`intersect_lanes`](crate::trace::geom::triangle::intersect_lanes)
    /// with rays in the lanes instead of triangles (the permutation picked per lane), ending in
    /// the same [`sheared_lanes`], so each lane's answer has the single-ray test's bits.
    #[inline(always)]
    fn triangle(
        &self,
        pack: &TriangleLanes<R, MAX_LEAF>,
        i: usize,
        limit: &[R; PACKET],
    ) -> LaneHits<R, PACKET> {
        let mut qx = [[R::ZERO; PACKET]; 3];
        let mut qy = [[R::ZERO; PACKET]; 3];
        let mut qz = [[R::ZERO; PACKET]; 3];
        for v in 0..3 {
            let c = [pack[v][0][i], pack[v][1][i], pack[v][2][i]];
            for l in 0..PACKET {
                let d = [
                    c[0] - self.origin[0][l],
                    c[1] - self.origin[1][l],
                    c[2] - self.origin[2][l],
                ];
                let pick = |k: u32| match k {
                    0 => d[0],
                    1 => d[1],
                    _ => d[2],
                };
                let (x, y, z) = (pick(self.k[0][l]), pick(self.k[1][l]), pick(self.k[2][l]));
                qx[v][l] = x + self.shear[0][l] * z;
                qy[v][l] = y + self.shear[1][l] * z;
                qz[v][l] = z;
            }
        }
        sheared_lanes(&qx, &qy, &qz, &self.shear[2], limit)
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

/// One value per lane, aligned to a vector register.
#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct Row<R: Real>([R; PACKET]);

/// What a packet traversal does at a leaf.
trait LeafVisit<R: Real> {
    /// Whether children are visited nearest first: closest hits lower their limits sooner
    /// (and cull more) that way; a shadow ray stops at any blocker, so any order serves and the
    /// sorting, whose branches the packet's keys make unpredictable, is skipped.
    const NEAREST_FIRST: bool;

    /// Test `leaf` for the lanes of `mask`, lowering their limits; whether to stop.
    fn visit(&mut self, bvh: &Bvh<R>, leaf: usize, mask: Mask, limit: &mut [R; PACKET]) -> bool;
}

/// The lanes whose distance is finite (a hit below its limit).
#[inline(always)]
fn finite_lanes<R: Real>(t: &[R; PACKET]) -> Mask {
    let mut m: Mask = 0;
    for (l, &t) in t.iter().enumerate() {
        m |= Mask::from(t < R::INFINITY) << l;
    }
    m
}

/// The lowest lane of a non-empty `mask`, removed from it.
#[inline(always)]
fn pop_lane(mask: &mut Mask) -> usize {
    let l = mask.trailing_zeros() as usize;
    *mask &= *mask - 1;
    l
}

/// Active lanes from which a leaf's triangles are tested one at a time against all lanes
/// rather than each lane against the leaf's four: below it most of the 16-lane work is idle.
const LANES_PER_TRIANGLE: u32 = 4;

/// The closest hits so far of a packet's rays, lanes last: per lane the fields of a [`Best`]
/// (distance, primitive index or [`NO_HIT`], barycentrics), so a leaf's hits are folded in with
/// whole-row compares and selects instead of lane by lane.
#[derive(Debug, Clone, Copy)]
pub(super) struct PacketBest<R: Real> {
    /// The distance limit: `t_max` until a hit, then the hit's distance.
    pub t: [R; PACKET],
    /// The hit's primitive index, [`NO_HIT`] before one.
    pub index: [u32; PACKET],
    /// The hit's barycentrics (meaningless for a sphere).
    pub b: [[R; PACKET]; 3],
}

/// [`PacketBest::index`] of a lane without a hit: above every primitive index, so the
/// closest-hit rule's tie break (least index) lets any hit win.
pub(super) const NO_HIT: u32 = u32::MAX;

impl<R: Real> PacketBest<R> {
    fn new(t_max: R) -> Self {
        PacketBest {
            t: [t_max; PACKET],
            index: [NO_HIT; PACKET],
            b: [[R::ZERO; PACKET]; 3],
        }
    }

    /// Lane `l` as a [`Best`] (for the single-ray leaf tests), barycentrics included where
    /// `triangle` says the hit is a triangle's.
    #[inline(always)]
    fn lane(&self, l: usize, triangle: bool) -> Best<R> {
        let b = triangle.then(|| [self.b[0][l], self.b[1][l], self.b[2][l]]);
        Best {
            t: self.t[l],
            hit: (self.index[l] != NO_HIT).then_some((self.index[l] as usize, b)),
        }
    }

    /// Store `best` into lane `l`.
    #[inline(always)]
    fn set_lane(&mut self, l: usize, best: &Best<R>) {
        self.t[l] = best.t;
        if let Some((index, b)) = best.hit {
            self.index[l] = index as u32;
            if let Some(b) = b {
                for (row, b) in self.b.iter_mut().zip(b) {
                    row[l] = b;
                }
            }
        }
    }

    /// Lane `l`'s hit, as [`Best::hit`] reports it.
    pub(super) fn hit(&self, bvh: &Bvh<R>, l: usize) -> Option<(usize, PrimitiveHit<R>)> {
        let index = self.index[l] as usize;
        let triangle = matches!(bvh.primitives.get(index), Some(Primitive::Triangle(_)));
        self.lane(l, triangle).hit()
    }
}

/// Closest hits: each lane's best hit ([`PacketBest`]), its limit following its best distance.
struct Closest<'a, R: Real> {
    lanes: &'a RayPacket<R>,
    best: PacketBest<R>,
}

impl<R: Real> Closest<'_, R> {
    /// Lane `l` through the single-ray test of `leaf` (of its spheres only, with
    /// `spheres_only`). Not a closure: one would not be inlined into the dispatched
    /// compilations.
    #[inline(always)]
    fn one_lane(&mut self, bvh: &Bvh<R>, leaf: usize, l: usize, spheres_only: bool) {
        let index = self.best.index[l] as usize;
        let triangle = matches!(bvh.primitives.get(index), Some(Primitive::Triangle(_)));
        let mut best = self.best.lane(l, triangle);
        let ray = self.lanes.ray(l);
        if spheres_only {
            bvh.leaf_closest_spheres(leaf, &ray, &mut best);
        } else {
            bvh.leaf_closest(leaf, &ray, &mut best);
        }
        self.best.set_lane(l, &best);
    }
}

impl<R: Real> LeafVisit<R> for Closest<'_, R> {
    const NEAREST_FIRST: bool = true;

    #[inline(always)]
    fn visit(&mut self, bvh: &Bvh<R>, leaf: usize, mask: Mask, limit: &mut [R; PACKET]) -> bool {
        if mask.count_ones() >= LANES_PER_TRIANGLE {
            let lf = &bvh.leaves[leaf];
            let first = lf.first as usize;
            let best = &mut self.best;
            // Each lane's limit to test with ([`Best::limit`]; −∞ outside `mask`), kept up to
            // date as lanes find hits.
            let mut below = [R::NEG_INFINITY; PACKET];
            for (l, below) in below.iter_mut().enumerate() {
                let t = best.t[l];
                let limit = if best.index[l] != NO_HIT {
                    t.next_up()
                } else {
                    t
                };
                *below = if mask >> l & 1 != 0 {
                    limit
                } else {
                    R::NEG_INFINITY
                };
            }
            for i in 0..usize::from(lf.triangles) {
                let hits = self.lanes.triangle(&bvh.packs[leaf], i, &below);
                // Most of a leaf's triangles are hit by no lane: nothing to fold in.
                if finite_lanes(&hits.t) == 0 {
                    continue;
                }
                let index = (first + i) as u32;
                // A finite distance is below the lane's limit, so at most its best distance:
                // it wins by being less, or by a lower index on a tie (any index beats
                // NO_HIT), the rule of [`Best::offer`].
                #[allow(clippy::needless_range_loop)] // a lane indexes seven rows
                for l in 0..PACKET {
                    let t = hits.t[l];
                    let win = t < R::INFINITY && (t < best.t[l] || index < best.index[l]);
                    best.t[l] = if win { t } else { best.t[l] };
                    best.index[l] = if win { index } else { best.index[l] };
                    for a in 0..3 {
                        best.b[a][l] = if win { hits.b[a][l] } else { best.b[a][l] };
                    }
                    below[l] = if win { t.next_up() } else { below[l] };
                }
            }
            if lf.spheres > 0 {
                let mut m = mask;
                while m != 0 {
                    let l = pop_lane(&mut m);
                    self.one_lane(bvh, leaf, l, true);
                }
            }
        } else {
            let mut m = mask;
            while m != 0 {
                let l = pop_lane(&mut m);
                self.one_lane(bvh, leaf, l, false);
            }
        }
        // Every lane's limit follows its best distance (unchanged lanes keep theirs).
        for (l, limit) in limit.iter_mut().enumerate() {
            if mask >> l & 1 != 0 {
                *limit = cull_limit(self.best.t[l]);
            }
        }
        false
    }
}

/// Shadow answers: a lane is done (its limit −∞, never active again) at its first blocker,
/// the packet when every lane is. A leaf that [`LANES_PER_TRIANGLE`] or more lanes reach tests
/// each triangle against all lanes at once, as [`Closest`] does; a lane blocked by a triangle
/// drops out of the leaf's remaining ones, as it would leave [`Bvh::leaf_blocks`] (whose lane
/// test accepts by `t < t_max` alone, as this one does), so the answers are the same.
struct AnyHit<'a, R: Real> {
    lanes: &'a RayPacket<R>,
    t_max: &'a [R],
    found: [bool; PACKET],
    open: Mask,
}

impl<R: Real> AnyHit<'_, R> {
    /// Lane `l` is blocked: done for good.
    #[inline(always)]
    fn block(&mut self, l: usize, limit: &mut [R; PACKET]) {
        self.found[l] = true;
        limit[l] = R::NEG_INFINITY;
        self.open &= !(1 << l);
    }
}

impl<R: Real> LeafVisit<R> for AnyHit<'_, R> {
    const NEAREST_FIRST: bool = false;

    #[inline(always)]
    fn visit(
        &mut self,
        bvh: &Bvh<R>,
        leaf: usize,
        mut mask: Mask,
        limit: &mut [R; PACKET],
    ) -> bool {
        if mask.count_ones() >= LANES_PER_TRIANGLE {
            let lf = &bvh.leaves[leaf];
            let mut below = [R::NEG_INFINITY; PACKET];
            for (l, (below, &t)) in below.iter_mut().zip(self.t_max).enumerate() {
                if mask >> l & 1 != 0 {
                    *below = t;
                }
            }
            for i in 0..usize::from(lf.triangles) {
                let hits = self.lanes.triangle(&bvh.packs[leaf], i, &below);
                // A finite distance is below the lane's limit (the test's `t < t_max`).
                let mut m = finite_lanes(&hits.t) & mask;
                while m != 0 {
                    let l = pop_lane(&mut m);
                    self.block(l, limit);
                    below[l] = R::NEG_INFINITY;
                    mask &= !(1 << l);
                }
            }
            if lf.spheres > 0 {
                while mask != 0 {
                    let l = pop_lane(&mut mask);
                    if bvh.leaf_spheres_block(leaf, &self.lanes.ray(l), self.t_max[l]) {
                        self.block(l, limit);
                    }
                }
            }
        } else {
            while mask != 0 {
                let l = pop_lane(&mut mask);
                if bvh.leaf_blocks(leaf, &self.lanes.ray(l), self.t_max[l]) {
                    self.block(l, limit);
                }
            }
        }
        self.open == 0
    }
}

impl<R: Real> Bvh<R> {
    /// [`Bvh::closest_packet`] as written, inlined into each compilation `dispatch.rs`
    /// chooses from.
    #[inline(always)]
    pub(super) fn closest_packet_portable(
        &self,
        lanes: &RayPacket<R>,
        t_max: R,
        counts: &mut TraversalCounts,
    ) -> PacketBest<R> {
        let mut visit = Closest {
            lanes,
            best: PacketBest::new(t_max),
        };
        self.traverse_packet(lanes, [cull_limit(t_max); PACKET], counts, &mut visit);
        visit.best
    }

    /// [`Bvh::any_hit_packet`] as written, inlined into each compilation `dispatch.rs`
    /// chooses from.
    #[inline(always)]
    pub(super) fn any_hit_packet_portable(
        &self,
        lanes: &RayPacket<R>,
        t_max: &[R],
        counts: &mut TraversalCounts,
    ) -> [bool; PACKET] {
        assert_eq!(lanes.len(), t_max.len(), "one limit per ray");
        let mut limit = [R::NEG_INFINITY; PACKET];
        for (limit, &t) in limit.iter_mut().zip(t_max) {
            *limit = cull_limit(t);
        }
        let mut open: Mask = 0;
        for (l, &t) in t_max.iter().enumerate() {
            open |= Mask::from(t > R::NEG_INFINITY) << l;
        }
        let mut visit = AnyHit {
            lanes,
            t_max,
            found: [false; PACKET],
            open,
        };
        self.traverse_packet(lanes, limit, counts, &mut visit);
        visit.found
    }

    /// Visit the leaves the packet's rays reach with `visit` (a trait rather than a closure, so
    /// the leaf tests are inlined into the traversal's dispatched compilation), which may lower
    /// the lanes' limits and says when to stop. A child is pushed when any
    /// lane enters it within its limit, with every lane's entry distance; when popped, the lanes
    /// still active are those whose entry is within their (possibly lowered) limit.
    #[inline(always)]
    fn traverse_packet<V: LeafVisit<R>>(
        &self,
        slab: &RayPacket<R>,
        mut limit: [R; PACKET],
        counts: &mut TraversalCounts,
        visit: &mut V,
    ) {
        if self.nodes.is_empty() || slab.is_empty() {
            return;
        }
        for l in &mut limit[slab.len()..] {
            *l = R::NEG_INFINITY;
        }
        // Lanes whose limit is −∞ never enter a box: they are not traced (nor counted).
        let mut mask: Mask = 0;
        for (l, &t) in limit.iter().enumerate() {
            mask |= Mask::from(t > R::NEG_INFINITY) << l;
        }
        if mask == 0 {
            return;
        }
        // Pending children: their codes, and apart their lanes' entry distances as aligned
        // rows, so pushing and testing one is a whole-register store and load.
        let mut codes = ArrayVec::<u32, STACK>::new();
        let mut entries = ArrayVec::<Row<R>, STACK>::new();
        let mut current = 0usize;
        loop {
            let node = &self.nodes[current];
            counts.node_tests += node.children() * u64::from(mask.count_ones());
            let mut lane_limit = [R::NEG_INFINITY; PACKET];
            for l in 0..PACKET {
                if mask >> l & 1 != 0 {
                    lane_limit[l] = limit[l];
                }
            }
            // The entered children; for [`LeafVisit::NEAREST_FIRST`] sorted by the first active
            // ray's entry distance, farthest first (popped nearest first).
            let rep = mask.trailing_zeros() as usize;
            let mut entered = [(0u32, R::ZERO, 0usize); W];
            let mut rows = [Row([R::ZERO; PACKET]); W];
            let mut n = 0;
            for (c, &child) in node.child.iter().enumerate() {
                if child == EMPTY {
                    continue;
                }
                rows[c].0 = slab.child_hits(node, c, &lane_limit);
                if !V::NEAREST_FIRST {
                    if finite_lanes(&rows[c].0) != 0 {
                        entered[n] = (child, R::ZERO, c);
                        n += 1;
                    }
                    continue;
                }
                if finite_lanes(&rows[c].0) != 0 {
                    // +∞ when the first active ray misses this child: visited last.
                    let key = rows[c].0[rep];
                    let mut j = n;
                    while j > 0 && entered[j - 1].1 < key {
                        entered[j] = entered[j - 1];
                        j -= 1;
                    }
                    entered[j] = (child, key, c);
                    n += 1;
                }
            }
            // Cannot overflow: STACK bounds what the tree's depth lets pile up.
            for &(child, _, c) in &entered[..n] {
                codes.push(child);
                entries.push(rows[c]);
            }
            loop {
                let (Some(code), Some(Row(t_enter))) = (codes.pop(), entries.pop()) else {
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
