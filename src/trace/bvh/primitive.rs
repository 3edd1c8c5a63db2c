//! What the hierarchy holds and how a query decides: the primitives, a hit before completion,
//! the work counters, and the closest-hit rule every traversal folds hits by ([`Best`]).

use crate::trace::geom::bounds::Bounds;
use crate::trace::geom::sphere::SphereGeom;
use crate::trace::geom::triangle::TriangleGeom;
use crate::trace::precision::{self, Real, Vector};

/// A primitive, stored in BVH leaf order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Primitive<R: Real> {
    /// A sphere.
    Sphere(SphereGeom<R>),
    /// A triangle.
    Triangle(TriangleGeom<R>),
}

impl<R: Real> Primitive<R> {
    pub(super) fn bounds(&self) -> Bounds<R> {
        match self {
            // Widened by one ulp outward, so rounding the centre ± radius cannot cut the sphere.
            Primitive::Sphere(s) => {
                let r = R::V::splat(s.radius);
                let (lo, hi) = ((s.center - r).to_array(), (s.center + r).to_array());
                Bounds {
                    min: R::V::from_array(lo.map(R::next_down)),
                    max: R::V::from_array(hi.map(R::next_up)),
                }
            }
            Primitive::Triangle(t) => t.p.iter().fold(Bounds::EMPTY, |b, &p| b.with_point(p)),
        }
    }
}

/// A primitive's hit before completion: distance, and barycentrics for a triangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrimitiveHit<R: Real> {
    /// Distance along the ray.
    pub t: R,
    /// Barycentric weights (triangles).
    pub b: Option<[R; 3]>,
}

/// Work done by traversals, summed per thread and reported by `--stats`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TraversalCounts {
    /// Child boxes tested (each non-empty child of every wide node visited).
    pub node_tests: u64,
    /// Ray–primitive intersection tests (a packed leaf counts its triangles, not its lanes).
    pub primitive_tests: u64,
}

impl std::ops::AddAssign for TraversalCounts {
    fn add_assign(&mut self, o: Self) {
        self.node_tests += o.node_tests;
        self.primitive_tests += o.primitive_tests;
    }
}

/// How far boxes are opened for a ray whose hits must lie below `t`: `t` enlarged by 1 + 2γ(3),
/// as the slab test enlarges far distances. A box's entry distance is rounded up to a few ulps
/// above the exact one, so a triangle touching the box where the ray enters (a vertex or edge
/// it shares with the closest hit so far) can hit at a distance just below the box's computed
/// entry; culling at `t` itself would then skip it or not depending on the visiting order, and
/// the closest-hit rule would not decide the tie.
#[inline(always)]
pub(super) fn cull_limit<R: Real>(t: R) -> R {
    t * (R::ONE + R::from_f64(2.0) * precision::gamma::<R>(3))
}

/// The closest hit so far of one ray, and the rule every traversal (one ray or a packet) folds
/// hits in by: the **least distance, and on equal distances the least primitive index** (leaf
/// order). The rule does not depend on the order leaves are visited in, so a packet, which
/// visits them in its own order, finds what the ray alone finds.
#[derive(Debug, Clone, Copy)]
pub(super) struct Best<R: Real> {
    /// The distance limit: `t_max` until a hit, then the hit's distance.
    pub(super) t: R,
    /// The hit's primitive index and barycentrics (triangles).
    pub(super) hit: Option<(usize, Option<[R; 3]>)>,
}

impl<R: Real> Best<R> {
    pub(super) fn new(t_max: R) -> Best<R> {
        Best {
            t: t_max,
            hit: None,
        }
    }

    /// The limit to test primitives with: hits must be below it. After a hit, its next float,
    /// so an equal distance is still seen (and then decided by index).
    #[inline(always)]
    pub(super) fn limit(&self) -> R {
        if self.hit.is_some() {
            self.t.next_up()
        } else {
            self.t
        }
    }

    /// Keep primitive `index` hit at `t` (+∞: no hit) if it wins by the rule.
    #[inline(always)]
    pub(super) fn offer(&mut self, index: usize, t: R, b: Option<[R; 3]>) {
        let wins = match self.hit {
            None => t < self.t,
            Some((i, _)) => t < self.t || (t == self.t && index < i),
        };
        if wins {
            self.t = t;
            self.hit = Some((index, b));
        }
    }

    pub(super) fn hit(&self) -> Option<(usize, PrimitiveHit<R>)> {
        let (index, b) = self.hit?;
        Some((index, PrimitiveHit { t: self.t, b }))
    }
}
