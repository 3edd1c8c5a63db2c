//! A bounding volume hierarchy over every primitive of a scene, built with the surface-area
//! heuristic on binned centroids, flattened depth-first (a node's first child follows it), and
//! traversed near child first.
//!
//! Two queries, as in pbrt-v4's `Intersect`/`IntersectP`: [`Bvh::closest_hit`] for camera,
//! mirror and refracted rays, and [`Bvh::any_hit`] for shadow rays, which stops at the first
//! blocker. Both count the work they do ([`TraversalCounts`]) for `--stats`.

use super::geom::SurfaceHit;
use super::geom::bounds::Bounds;
use super::geom::ray::TraceRay;
use super::geom::sphere::SphereGeom;
use super::geom::triangle::{TriangleGeom, TriangleHit};
use super::real::{Real, Vector};
use super::scene::Scene;

/// A primitive, stored in BVH leaf order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Primitive<R: Real> {
    /// A sphere.
    Sphere(SphereGeom<R>),
    /// A triangle.
    Triangle(TriangleGeom<R>),
}

impl<R: Real> Primitive<R> {
    fn bounds(&self) -> Bounds<R> {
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
    /// BVH nodes whose box was tested.
    pub node_tests: u64,
    /// Ray–primitive intersection tests.
    pub primitive_tests: u64,
}

impl std::ops::AddAssign for TraversalCounts {
    fn add_assign(&mut self, o: Self) {
        self.node_tests += o.node_tests;
        self.primitive_tests += o.primitive_tests;
    }
}

#[derive(Debug, Clone, Copy)]
struct Node<R: Real> {
    bounds: Bounds<R>,
    /// Leaf: index of the first primitive. Interior: index of the second child.
    offset: u32,
    /// Leaf: number of primitives (> 0). Interior: 0.
    count: u16,
    /// Interior: split axis.
    axis: u8,
}

/// The hierarchy and the primitives in leaf order.
#[derive(Debug, Clone)]
pub struct Bvh<R: Real> {
    nodes: Vec<Node<R>>,
    primitives: Vec<Primitive<R>>,
    skipped_degenerate: usize,
}

/// Bins per axis for the SAH sweep.
const BINS: usize = 16;
/// Most primitives a leaf may hold.
const MAX_LEAF: usize = 4;
/// Deepest level split by the SAH; below it, halving by order adds at most log2(n) < 32 levels,
/// so the 64-entry traversal stack cannot overflow.
const MAX_SAH_DEPTH: usize = 32;
/// Cost of a node box test relative to a primitive test, in the SAH.
const TRAVERSAL_COST: f64 = 0.5;

struct BuildItem<R: Real> {
    bounds: Bounds<R>,
    centroid: R::V,
    prim: Primitive<R>,
}

impl<R: Real> Bvh<R> {
    /// Build over all spheres and triangles of `scene` (which must have passed
    /// [`Scene::validate`]), rounded to `R`. Triangles of zero area in `R` (degenerate ones,
    /// and ones whose vertices round together) are left out: no ray can hit them.
    pub fn build(scene: &Scene) -> Bvh<R> {
        let mut items: Vec<BuildItem<R>> = Vec::new();
        let mut skipped_degenerate = 0;
        for s in &scene.spheres {
            items.push(BuildItem::new(Primitive::Sphere(SphereGeom::new(s))));
        }
        for t in &scene.triangles {
            let geom = TriangleGeom {
                p: t.vertices
                    .map(|i| R::V::from_dvec3(scene.vertices[i as usize])),
                n: t.normals
                    .map(|n| n.map(|i| R::V::from_dvec3(scene.normals[i as usize]))),
                material: t.material,
            };
            if geom.is_degenerate() {
                skipped_degenerate += 1;
                continue;
            }
            items.push(BuildItem::new(Primitive::Triangle(geom)));
        }
        Bvh::from_items(items, skipped_degenerate)
    }

    /// Build over an explicit primitive list (tests, benchmarks).
    pub fn from_primitives(prims: Vec<Primitive<R>>) -> Bvh<R> {
        Bvh::from_items(prims.into_iter().map(BuildItem::new).collect(), 0)
    }

    fn from_items(mut items: Vec<BuildItem<R>>, skipped_degenerate: usize) -> Bvh<R> {
        let mut nodes = Vec::with_capacity(2 * items.len().max(1));
        if !items.is_empty() {
            build_node(&mut items, 0, 0, &mut nodes);
        }
        Bvh {
            nodes,
            primitives: items.into_iter().map(|i| i.prim).collect(),
            skipped_degenerate,
        }
    }

    /// Number of primitives in the hierarchy.
    pub fn primitive_count(&self) -> usize {
        self.primitives.len()
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bytes held by the nodes and the primitives (what `--stats` reports per primitive).
    pub fn memory_bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Node<R>>()
            + self.primitives.len() * std::mem::size_of::<Primitive<R>>()
    }

    /// Zero-area triangles left out at build time.
    pub fn skipped_degenerate(&self) -> usize {
        self.skipped_degenerate
    }

    /// The closest hit in `(0, t_max)`.
    pub fn closest_hit(
        &self,
        ray: &TraceRay<R>,
        t_max: R,
        counts: &mut TraversalCounts,
    ) -> Option<SurfaceHit<R>> {
        let (index, hit) = self.closest(ray, t_max, counts)?;
        Some(match (&self.primitives[index], hit.b) {
            (Primitive::Sphere(s), _) => s.complete(ray.origin, ray.dir, hit.t),
            (Primitive::Triangle(tri), Some(b)) => tri.complete(&TriangleHit { t: hit.t, b }),
            (Primitive::Triangle(_), None) => unreachable!("triangle hits carry barycentrics"),
        })
    }

    /// The closest hit's primitive index (in leaf order) and distance, without completing it:
    /// what the property tests compare with brute force.
    pub fn closest(
        &self,
        ray: &TraceRay<R>,
        t_max: R,
        counts: &mut TraversalCounts,
    ) -> Option<(usize, PrimitiveHit<R>)> {
        let mut best_t = t_max;
        let mut best: Option<(usize, Option<[R; 3]>)> = None;
        self.traverse(ray, counts, |prim_index, prim| {
            match prim {
                Primitive::Sphere(s) => {
                    if let Some(t) = s.intersect(ray.origin, ray.dir, best_t) {
                        best_t = t;
                        best = Some((prim_index, None));
                    }
                }
                Primitive::Triangle(tri) => {
                    if let Some(h) = tri.intersect(ray, best_t) {
                        best_t = h.t;
                        best = Some((prim_index, Some(h.b)));
                    }
                }
            }
            (false, best_t)
        });
        let (index, b) = best?;
        Some((index, PrimitiveHit { t: best_t, b }))
    }

    /// The primitives in leaf order.
    pub fn primitives(&self) -> &[Primitive<R>] {
        &self.primitives
    }

    /// Whether anything lies on the ray in `(0, t_max)`.
    pub fn any_hit(&self, ray: &TraceRay<R>, t_max: R, counts: &mut TraversalCounts) -> bool {
        let mut found = false;
        self.traverse(ray, counts, |_, prim| {
            found = match prim {
                Primitive::Sphere(s) => s.intersect(ray.origin, ray.dir, t_max).is_some(),
                Primitive::Triangle(tri) => tri.intersect(ray, t_max).is_some(),
            };
            (found, t_max)
        });
        found
    }

    /// How many primitives the ray meets in `(0, ∞)`, every one counted (the hard cases'
    /// closed-mesh test: exactly one going out from inside).
    #[cfg(test)]
    pub(crate) fn count_hits(&self, ray: &TraceRay<R>) -> usize {
        let mut n = 0;
        let mut counts = TraversalCounts::default();
        self.traverse(ray, &mut counts, |_, prim| {
            n += match prim {
                Primitive::Sphere(s) => s.intersect(ray.origin, ray.dir, R::INFINITY).is_some(),
                Primitive::Triangle(t) => t.intersect(ray, R::INFINITY).is_some(),
            } as usize;
            (false, R::INFINITY)
        });
        n
    }

    /// Visit the leaves the ray reaches, nearest box first, calling `visit(index, primitive)`
    /// for each primitive; `visit` returns (stop, the new distance limit). Both children's boxes
    /// are tested at their parent, so only boxes the ray enters go on the stack, with their entry
    /// distance: a box entered beyond the closest hit so far is skipped when popped.
    #[inline]
    fn traverse(
        &self,
        ray: &TraceRay<R>,
        counts: &mut TraversalCounts,
        mut visit: impl FnMut(usize, &Primitive<R>) -> (bool, R),
    ) {
        let Some(root) = self.nodes.first() else {
            return;
        };
        let mut t_limit = R::INFINITY;
        counts.node_tests += 1;
        if root.bounds.hit(ray, t_limit).is_none() {
            return;
        }
        let mut stack = [(0u32, R::ZERO); 2 * MAX_SAH_DEPTH];
        let mut top = 0usize;
        let mut current = 0usize;
        loop {
            let node = &self.nodes[current];
            if node.count > 0 {
                let first = node.offset as usize;
                for i in first..first + node.count as usize {
                    counts.primitive_tests += 1;
                    let (stop, limit) = visit(i, &self.primitives[i]);
                    if stop {
                        return;
                    }
                    t_limit = limit;
                }
            } else {
                let (a, b) = (current + 1, node.offset as usize);
                counts.node_tests += 2;
                let ta = self.nodes[a].bounds.hit(ray, t_limit);
                let tb = self.nodes[b].bounds.hit(ray, t_limit);
                match (ta, tb) {
                    (Some(ta), Some(tb)) => {
                        let (near, far, t_far) = if ta <= tb { (a, b, tb) } else { (b, a, ta) };
                        stack[top] = (far as u32, t_far);
                        top += 1;
                        current = near;
                        continue;
                    }
                    (Some(_), None) => {
                        current = a;
                        continue;
                    }
                    (None, Some(_)) => {
                        current = b;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            // Pop the nearest pending box that still starts before the closest hit.
            loop {
                if top == 0 {
                    return;
                }
                top -= 1;
                let (index, t_enter) = stack[top];
                if t_enter <= t_limit {
                    current = index as usize;
                    break;
                }
            }
        }
    }
}

impl<R: Real> BuildItem<R> {
    fn new(prim: Primitive<R>) -> BuildItem<R> {
        let bounds = prim.bounds();
        BuildItem {
            bounds,
            centroid: bounds.centroid(),
            prim,
        }
    }
}

/// Build the subtree over `items`, which sit at `base` in the whole primitive array and are
/// reordered in place into leaf order, appending its nodes depth-first (its root first).
fn build_node<R: Real>(
    items: &mut [BuildItem<R>],
    base: usize,
    depth: usize,
    nodes: &mut Vec<Node<R>>,
) {
    let bounds = items.iter().fold(Bounds::EMPTY, |b, i| b.union(i.bounds));
    let index = nodes.len();
    nodes.push(Node {
        bounds,
        offset: base as u32,
        count: items.len() as u16,
        axis: 0,
    });
    if items.len() <= 1 {
        return;
    }
    // Past MAX_SAH_DEPTH, halve by order: the depth stays below the traversal stack's size.
    let split = if depth < MAX_SAH_DEPTH {
        sah_split(items, &bounds)
    } else {
        None
    };
    let Some((axis, mid)) = split else {
        if items.len() <= MAX_LEAF {
            return;
        }
        // No useful split (coincident centroids): halve by order to keep leaves small.
        let mid = items.len() / 2;
        finish_interior(items, base, depth, nodes, index, (0, mid));
        return;
    };
    finish_interior(items, base, depth, nodes, index, (axis, mid));
}

/// Turn node `index` into an interior node split at `mid` and build both children.
fn finish_interior<R: Real>(
    items: &mut [BuildItem<R>],
    base: usize,
    depth: usize,
    nodes: &mut Vec<Node<R>>,
    index: usize,
    (axis, mid): (usize, usize),
) {
    nodes[index].count = 0;
    nodes[index].axis = axis as u8;
    let (left, right) = items.split_at_mut(mid);
    build_node(left, base, depth + 1, nodes);
    nodes[index].offset = nodes.len() as u32;
    build_node(right, base + mid, depth + 1, nodes);
}

/// Choose (axis, split index) by the binned SAH, partitioning `items` in place; `None` when a
/// leaf is cheaper or the centroids do not spread.
fn sah_split<R: Real>(items: &mut [BuildItem<R>], bounds: &Bounds<R>) -> Option<(usize, usize)> {
    let cb = items
        .iter()
        .fold(Bounds::<R>::EMPTY, |b, i| b.with_point(i.centroid));
    let extent = (cb.max - cb.min).to_dvec3();
    let cb_min = cb.min.to_dvec3();
    let axis = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    if extent[axis] <= 0.0 {
        return None;
    }
    let bin_of = |c: R::V| {
        let f = (c.to_array()[axis].to_f64() - cb_min[axis]) / extent[axis];
        ((f * BINS as f64) as usize).min(BINS - 1)
    };
    let mut bin_bounds = [Bounds::EMPTY; BINS];
    let mut bin_counts = [0usize; BINS];
    for it in items.iter() {
        let b = bin_of(it.centroid);
        bin_bounds[b] = bin_bounds[b].union(it.bounds);
        bin_counts[b] += 1;
    }
    // Sweep: cost of splitting after bin k.
    let mut right_area = [0.0; BINS];
    let mut right_count = [0usize; BINS];
    let (mut acc_b, mut acc_n) = (Bounds::EMPTY, 0);
    for k in (1..BINS).rev() {
        acc_b = acc_b.union(bin_bounds[k]);
        acc_n += bin_counts[k];
        right_area[k] = acc_b.area();
        right_count[k] = acc_n;
    }
    let (mut best_cost, mut best_k) = (f64::INFINITY, 0);
    let (mut left_b, mut left_n) = (Bounds::EMPTY, 0);
    for k in 1..BINS {
        left_b = left_b.union(bin_bounds[k - 1]);
        left_n += bin_counts[k - 1];
        if left_n == 0 || right_count[k] == 0 {
            continue;
        }
        let cost = left_b.area() * left_n as f64 + right_area[k] * right_count[k] as f64;
        if cost < best_cost {
            best_cost = cost;
            best_k = k;
        }
    }
    let area = bounds.area();
    let leaf_cost = items.len() as f64;
    let split_cost = if area > 0.0 {
        TRAVERSAL_COST + best_cost / area
    } else {
        f64::INFINITY
    };
    if best_k == 0 || (items.len() <= MAX_LEAF && split_cost >= leaf_cost) {
        return None;
    }
    // Partition: bins below best_k first.
    let mut mid = 0;
    for i in 0..items.len() {
        if bin_of(items[i].centroid) < best_k {
            items.swap(i, mid);
            mid += 1;
        }
    }
    Some((axis, mid))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// A seeded xorshift so the test needs no RNG state beyond a u64.
    fn rng(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    fn random_scene(seed: &mut u64, n: usize) -> Vec<Primitive<f64>> {
        let mut v = Vec::new();
        for k in 0..n {
            let c = DVec3::new(rng(seed), rng(seed), rng(seed)) * 20.0 - 10.0;
            if k % 3 == 0 {
                v.push(Primitive::Sphere(SphereGeom {
                    center: c,
                    radius: 0.2 + rng(seed),
                    material: k as u32,
                }));
            } else {
                let mut d = || DVec3::new(rng(seed), rng(seed), rng(seed)) * 2.0 - 1.0;
                let p = [c, c + d(), c + d()];
                v.push(Primitive::Triangle(TriangleGeom {
                    p,
                    n: None,
                    material: k as u32,
                }));
            }
        }
        v
    }

    fn brute_force(prims: &[Primitive<f64>], ray: &TraceRay<f64>) -> Option<(f64, u32)> {
        let mut best: Option<(f64, u32)> = None;
        for p in prims {
            let limit = best.map_or(f64::INFINITY, |b| b.0);
            let hit = match p {
                Primitive::Sphere(s) => s
                    .intersect(ray.origin, ray.dir, limit)
                    .map(|t| (t, s.material)),
                Primitive::Triangle(t) => t.intersect(ray, limit).map(|h| (h.t, t.material)),
            };
            if hit.is_some() {
                best = hit;
            }
        }
        best
    }

    #[test]
    fn closest_hit_equals_brute_force() {
        let mut seed = 0x9e37_79b9_7f4a_7c15;
        let prims = random_scene(&mut seed, 600);
        let bvh = Bvh::from_primitives(prims.clone());
        assert_eq!(bvh.primitive_count(), 600);
        let mut counts = TraversalCounts::default();
        let mut hits = 0;
        for _ in 0..3000 {
            let o = DVec3::new(rng(&mut seed), rng(&mut seed), rng(&mut seed)) * 30.0 - 15.0;
            let d = (DVec3::new(rng(&mut seed), rng(&mut seed), rng(&mut seed)) - 0.5).normalize();
            let ray = TraceRay::new(o, d);
            let want = brute_force(&prims, &ray);
            let got = bvh
                .closest_hit(&ray, f64::INFINITY, &mut counts)
                .map(|h| (h.t, h.material));
            assert_eq!(got, want);
            assert_eq!(
                bvh.any_hit(&ray, f64::INFINITY, &mut counts),
                want.is_some()
            );
            hits += want.is_some() as usize;
        }
        assert!(hits > 500, "the test must exercise hits: {hits}");
        // The hierarchy must prune: far fewer primitive tests than brute force's 600 per ray.
        assert!(counts.primitive_tests < 3000 * 2 * 600 / 10, "{counts:?}");
    }

    #[test]
    fn f32_nodes_are_32_bytes_and_half_the_memory() {
        assert_eq!(std::mem::size_of::<Node<f32>>(), 32);
        let mesh = crate::trace::generate::Mesh::icosphere(3);
        let tris = |f: &[u32; 3]| f.map(|i| mesh.vertices[i as usize]);
        let f32s: Vec<Primitive<f32>> = mesh
            .faces
            .iter()
            .map(|f| {
                Primitive::Triangle(TriangleGeom {
                    p: tris(f).map(Vector::from_dvec3),
                    n: None,
                    material: 0,
                })
            })
            .collect();
        let f64s: Vec<Primitive<f64>> = mesh
            .faces
            .iter()
            .map(|f| {
                Primitive::Triangle(TriangleGeom {
                    p: tris(f),
                    n: None,
                    material: 0,
                })
            })
            .collect();
        let (a, b) = (Bvh::from_primitives(f32s), Bvh::from_primitives(f64s));
        assert_eq!(a.node_count(), b.node_count());
        assert!(
            a.memory_bytes() * 10 < b.memory_bytes() * 6,
            "{} {}",
            a.memory_bytes(),
            b.memory_bytes()
        );
    }

    #[test]
    fn axis_parallel_rays_and_empty_scene() {
        let bvh = Bvh::<f64>::from_primitives(Vec::new());
        let mut c = TraversalCounts::default();
        let ray = TraceRay::new(DVec3::ZERO, DVec3::Z);
        assert!(bvh.closest_hit(&ray, f64::INFINITY, &mut c).is_none());
        // A flat grid of triangles in z = 1 hit by rays along the axes exactly through vertices.
        let mut prims = Vec::new();
        for i in 0..10 {
            for j in 0..10 {
                let p = |a: i32, b: i32| DVec3::new((i + a) as f64, (j + b) as f64, 1.0);
                prims.push(Primitive::Triangle(TriangleGeom {
                    p: [p(0, 0), p(1, 0), p(1, 1)],
                    n: None,
                    material: 0,
                }));
                prims.push(Primitive::Triangle(TriangleGeom {
                    p: [p(0, 0), p(1, 1), p(0, 1)],
                    n: None,
                    material: 0,
                }));
            }
        }
        let bvh = Bvh::from_primitives(prims);
        for i in 1..10 {
            for j in 1..10 {
                let ray = TraceRay::new(DVec3::new(i as f64, j as f64, 0.0), DVec3::Z);
                let hit = bvh.closest_hit(&ray, f64::INFINITY, &mut c).unwrap();
                assert_eq!(hit.t, 1.0);
            }
        }
    }
}
