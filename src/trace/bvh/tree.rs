//! The hierarchy itself: its layout (wide nodes, leaves, packed triangles, primitives in leaf
//! order), its construction from a scene, and the single-ray traversal as written (the
//! portable form that `dispatch.rs` compiles per CPU).

use arrayvec::ArrayVec;

use super::build::{self, BuildRef, MAX_DEPTH, MAX_LEAF, Node, PARALLEL, Parallel};
use super::primitive::{Best, Primitive, PrimitiveHit, TraversalCounts, cull_limit};
use super::wide::{self, LEAF, SlabRay, W, WideNode};
use crate::trace::geom::SurfaceHit;
use crate::trace::geom::ray::TraceRay;
use crate::trace::geom::sphere::SphereGeom;
use crate::trace::geom::triangle::{
    LaneHits, TriangleGeom, TriangleHit, TriangleLanes, intersect_lanes,
};
use crate::trace::precision::{Real, Vector};
use crate::trace::scene::Scene;

/// A leaf: its primitives are `first..first + triangles + spheres` in leaf order, triangles
/// first; the triangles are also the first lanes of the leaf's pack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Leaf {
    pub(super) first: u32,
    pub(super) triangles: u8,
    pub(super) spheres: u8,
}

/// The hierarchy and the primitives in leaf order.
#[derive(Debug, Clone, PartialEq)]
pub struct Bvh<R: Real> {
    pub(super) nodes: Vec<WideNode<R>>,
    pub(super) leaves: Vec<Leaf>,
    /// Per leaf, its triangles lanes last; unused lanes are degenerate (all vertices 0).
    pub(super) packs: Vec<TriangleLanes<R, MAX_LEAF>>,
    pub(super) primitives: Vec<Primitive<R>>,
    skipped_degenerate: usize,
}

/// Pending entries a traversal can hold: at most W − 1 per level above the current node (the
/// tree is at most [`MAX_DEPTH`] levels deep) plus the current node's W children.
pub(super) const STACK: usize = (W - 1) * (MAX_DEPTH + 1) + W;

impl<R: Real> Bvh<R> {
    /// Build over all spheres and triangles of `scene` (which must have passed
    /// [`Scene::validate`]), rounded to `R`. Triangles of zero area in `R` (degenerate ones,
    /// and ones whose vertices round together) are left out: no ray can hit them.
    pub fn build(scene: &Scene) -> Bvh<R> {
        let mut prims: Vec<Primitive<R>> = Vec::new();
        let mut skipped_degenerate = 0;
        for s in &scene.spheres {
            prims.push(Primitive::Sphere(SphereGeom::new(s)));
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
            prims.push(Primitive::Triangle(geom));
        }
        Bvh::build_over(prims, skipped_degenerate, PARALLEL)
    }

    /// Build over an explicit primitive list (tests, benchmarks).
    pub fn from_primitives(prims: Vec<Primitive<R>>) -> Bvh<R> {
        Bvh::build_over(prims, 0, PARALLEL)
    }

    /// The hierarchy over `prims`, built on the current rayon pool with its work split as `par`
    /// says (the same tree on any pool and any split).
    pub(super) fn build_over(
        prims: Vec<Primitive<R>>,
        skipped_degenerate: usize,
        par: Parallel,
    ) -> Bvh<R> {
        let mut refs = BuildRef::of(&prims);
        let mut bin: Vec<Node<R>> = Vec::with_capacity(2 * refs.len().max(1));
        if !refs.is_empty() {
            build::build_node(&mut refs, 0, 0, par, &mut bin);
        }
        let mut primitives: Vec<Primitive<R>> =
            refs.iter().map(|r| prims[r.index as usize]).collect();
        let mut leaves = Vec::new();
        let mut packs = Vec::new();
        let nodes = wide::collapse(&bin, |k| {
            let (first, count) = (bin[k].offset as usize, bin[k].count as usize);
            let prims = &mut primitives[first..first + count];
            // Triangles first, in their order; then the spheres.
            prims.sort_by_key(|p| matches!(p, Primitive::Sphere(_)));
            let mut pack = [[[R::ZERO; MAX_LEAF]; 3]; 3];
            let mut triangles = 0;
            for p in prims.iter() {
                if let Primitive::Triangle(t) = p {
                    for (v, vertex) in t.p.iter().enumerate() {
                        for (a, c) in vertex.to_array().into_iter().enumerate() {
                            pack[v][a][triangles] = c;
                        }
                    }
                    triangles += 1;
                }
            }
            leaves.push(Leaf {
                first: first as u32,
                triangles: triangles as u8,
                spheres: (count - triangles) as u8,
            });
            packs.push(pack);
            (leaves.len() - 1) as u32
        });
        Bvh {
            nodes,
            leaves,
            packs,
            primitives,
            skipped_degenerate,
        }
    }

    /// Number of primitives in the hierarchy.
    pub fn primitive_count(&self) -> usize {
        self.primitives.len()
    }

    /// Number of (wide) nodes.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// An upper bound on the bytes a build over `primitives` primitives holds at its peak, known
    /// before anything is allocated: the input and the leaf-ordered copy of the primitives, the
    /// build's references and binary nodes (at most 2n), and the finished hierarchy with as many
    /// leaves and packs as primitives and as many wide nodes (a tree of n leaves has fewer). The
    /// real peak is lower (leaves hold up to four primitives); this bound is what a render is
    /// refused by before it builds (`RenderOptions::max_memory`).
    pub fn build_bytes_bound(primitives: usize) -> u64 {
        use std::mem::size_of;
        let per_primitive = 2 * size_of::<Primitive<R>>()
            + size_of::<BuildRef<R>>()
            + 2 * size_of::<Node<R>>()
            + size_of::<Leaf>()
            + size_of::<TriangleLanes<R, MAX_LEAF>>()
            + size_of::<WideNode<R>>();
        (primitives as u64).saturating_mul(per_primitive as u64)
    }

    /// Bytes held by the nodes, the leaves, their packed triangles and the primitives (what
    /// `--stats` reports per primitive).
    pub fn memory_bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<WideNode<R>>()
            + self.leaves.len() * std::mem::size_of::<Leaf>()
            + self.packs.len() * std::mem::size_of::<TriangleLanes<R, MAX_LEAF>>()
            + self.primitives.len() * std::mem::size_of::<Primitive<R>>()
    }

    /// Zero-area triangles left out at build time.
    pub fn skipped_degenerate(&self) -> usize {
        self.skipped_degenerate
    }

    /// The surface at primitive `index`'s hit by `ray`.
    #[inline(always)]
    pub(super) fn complete(
        &self,
        ray: &TraceRay<R>,
        index: usize,
        hit: &PrimitiveHit<R>,
    ) -> SurfaceHit<R> {
        match (&self.primitives[index], hit.b) {
            (Primitive::Sphere(s), _) => s.complete(ray.origin, ray.dir, hit.t),
            (Primitive::Triangle(tri), Some(b)) => tri.complete(&TriangleHit { t: hit.t, b }),
            (Primitive::Triangle(_), None) => unreachable!("triangle hits carry barycentrics"),
        }
    }

    /// [`Bvh::closest`] as written, inlined into each compilation `dispatch.rs` chooses from.
    #[inline(always)]
    pub(super) fn closest_portable(
        &self,
        ray: &TraceRay<R>,
        t_max: R,
        counts: &mut TraversalCounts,
    ) -> Option<(usize, PrimitiveHit<R>)> {
        let mut best = Best::new(t_max);
        self.traverse(ray, counts, |leaf| {
            self.leaf_closest(leaf, ray, &mut best);
            (false, best.t)
        });
        best.hit()
    }

    /// The primitives in leaf order.
    pub fn primitives(&self) -> &[Primitive<R>] {
        &self.primitives
    }

    /// [`Bvh::any_hit`] as written, inlined into each compilation `dispatch.rs` chooses from.
    #[inline(always)]
    pub(super) fn any_hit_portable(
        &self,
        ray: &TraceRay<R>,
        t_max: R,
        counts: &mut TraversalCounts,
    ) -> bool {
        let mut found = false;
        self.traverse(ray, counts, |leaf| {
            found = self.leaf_blocks(leaf, ray, t_max);
            (found, t_max)
        });
        found
    }

    /// Fold the hits of `leaf`'s primitives into `best` by the closest-hit rule (see [`Best`]).
    /// The lane test is given the next float above the best distance, so a hit at exactly that
    /// distance is seen and the tie decided by index.
    #[inline(always)]
    pub(super) fn leaf_closest(&self, leaf: usize, ray: &TraceRay<R>, best: &mut Best<R>) {
        let (first, hits) = self.leaf_triangles(leaf, ray, best.limit());
        for l in 0..MAX_LEAF {
            let b = [hits.b[0][l], hits.b[1][l], hits.b[2][l]];
            best.offer(first + l, hits.t[l], Some(b));
        }
        self.leaf_closest_spheres(leaf, ray, best);
    }

    /// The sphere half of [`Bvh::leaf_closest`].
    #[inline(always)]
    pub(super) fn leaf_closest_spheres(&self, leaf: usize, ray: &TraceRay<R>, best: &mut Best<R>) {
        for (i, s) in self.leaf_spheres(leaf) {
            if let Some(t) = s.intersect(ray.origin, ray.dir, best.limit()) {
                best.offer(i, t, None);
            }
        }
    }

    /// Whether a primitive of `leaf` lies on the ray in `(0, t_max)`.
    #[inline(always)]
    pub(super) fn leaf_blocks(&self, leaf: usize, ray: &TraceRay<R>, t_max: R) -> bool {
        let (_, hits) = self.leaf_triangles(leaf, ray, t_max);
        // Loops rather than `Iterator::any`, whose `try_fold` is not inlined into the
        // dispatched compilations.
        let mut blocked = false;
        for &t in &hits.t {
            blocked |= t < t_max;
        }
        blocked || self.leaf_spheres_block(leaf, ray, t_max)
    }

    /// The sphere half of [`Bvh::leaf_blocks`].
    #[inline(always)]
    pub(super) fn leaf_spheres_block(&self, leaf: usize, ray: &TraceRay<R>, t_max: R) -> bool {
        for (_, s) in self.leaf_spheres(leaf) {
            if s.intersect(ray.origin, ray.dir, t_max).is_some() {
                return true;
            }
        }
        false
    }

    /// How many primitives the ray meets in `(0, ∞)`, every one counted (the hard cases'
    /// closed-mesh test: exactly one going out from inside).
    #[cfg(test)]
    pub(crate) fn count_hits(&self, ray: &TraceRay<R>) -> usize {
        let mut n = 0;
        let mut counts = TraversalCounts::default();
        self.traverse(ray, &mut counts, |leaf| {
            let (_, hits) = self.leaf_triangles(leaf, ray, R::INFINITY);
            n += hits.t.iter().filter(|&&t| t < R::INFINITY).count();
            n += self
                .leaf_spheres(leaf)
                .filter(|(_, s)| s.intersect(ray.origin, ray.dir, R::INFINITY).is_some())
                .count();
            (false, R::INFINITY)
        });
        n
    }

    /// The leaf's first primitive index and its triangles' lane hits in `(0, t_max)` (all
    /// misses when it has none).
    #[inline(always)]
    pub(super) fn leaf_triangles(
        &self,
        leaf: usize,
        ray: &TraceRay<R>,
        t_max: R,
    ) -> (usize, LaneHits<R, MAX_LEAF>) {
        let Leaf {
            first, triangles, ..
        } = self.leaves[leaf];
        let hits = if triangles > 0 {
            intersect_lanes(&self.packs[leaf], ray, t_max)
        } else {
            LaneHits {
                t: [R::INFINITY; MAX_LEAF],
                b: [[R::ZERO; MAX_LEAF]; 3],
            }
        };
        (first as usize, hits)
    }

    /// The leaf's spheres with their primitive indices.
    #[inline(always)]
    pub(super) fn leaf_spheres(
        &self,
        leaf: usize,
    ) -> impl Iterator<Item = (usize, &SphereGeom<R>)> {
        let Leaf {
            first,
            triangles,
            spheres,
        } = self.leaves[leaf];
        let start = first as usize + triangles as usize;
        (start..start + spheres as usize).filter_map(|i| match &self.primitives[i] {
            Primitive::Sphere(s) => Some((i, s)),
            Primitive::Triangle(_) => None,
        })
    }

    /// Visit the leaves the ray reaches, nearest box first, calling `visit(leaf)`, which returns
    /// (stop, the new distance limit). All children's boxes are tested at their parent in one
    /// go, and only the ones the ray enters go on the stack, farthest first, with their entry
    /// distance: an entry beyond the closest hit so far (enlarged by [`cull_limit`]) is skipped
    /// when popped.
    #[inline(always)]
    pub(super) fn traverse(
        &self,
        ray: &TraceRay<R>,
        counts: &mut TraversalCounts,
        mut visit: impl FnMut(usize) -> (bool, R),
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let slab = SlabRay::new(ray);
        let mut t_limit = R::INFINITY;
        // Not zeroed per ray (1.6 KB for f32): only what is pushed is ever read.
        let mut stack = ArrayVec::<(u32, R), STACK>::new();
        let mut current = 0usize;
        loop {
            let node = &self.nodes[current];
            counts.node_tests += node.children();
            let t = node.hit(&slab, t_limit);
            // The entered children, sorted farthest first (insertion sort of at most W).
            let mut entered = [(0u32, R::ZERO); W];
            let mut n = 0;
            for (&t, &child) in t.iter().zip(&node.child) {
                if t < R::INFINITY {
                    let mut j = n;
                    while j > 0 && entered[j - 1].1 < t {
                        entered[j] = entered[j - 1];
                        j -= 1;
                    }
                    entered[j] = (child, t);
                    n += 1;
                }
            }
            // Cannot overflow: STACK bounds what the tree's depth lets pile up.
            stack.extend(entered[..n].iter().copied());
            // Pop the nearest pending entry that still starts before the closest hit; leaves
            // are tested as they come off, until a node is reached.
            loop {
                let Some((code, t_enter)) = stack.pop() else {
                    return;
                };
                if t_enter > t_limit {
                    continue;
                }
                if code & LEAF == 0 {
                    current = code as usize;
                    break;
                }
                let leaf = (code & !LEAF) as usize;
                let l = &self.leaves[leaf];
                counts.primitive_tests += u64::from(l.triangles) + u64::from(l.spheres);
                let (stop, limit) = visit(leaf);
                if stop {
                    return;
                }
                t_limit = cull_limit(limit);
            }
        }
    }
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

    /// The parallel build, on 1, 2 and 3 threads, gives the plain serial algorithm's hierarchy
    /// (no task, no chunk), node for node: a mixed random scene and a 327 680-triangle
    /// icosphere, large enough that the top levels bin in parallel chunks and every subtree of
    /// 4096 or more references splits on `rayon::join`.
    #[test]
    fn parallel_build_is_the_serial_build() {
        let on = |threads: usize, par: Parallel, prims: &[Primitive<f32>]| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool")
                .install(|| Bvh::build_over(prims.to_vec(), 0, par))
        };
        let mut seed = 0x5eed_b17d_u64;
        let mixed: Vec<Primitive<f32>> = random_scene(&mut seed, 100_000)
            .into_iter()
            .map(|p| match p {
                Primitive::Sphere(s) => Primitive::Sphere(SphereGeom {
                    center: s.center.as_vec3(),
                    radius: s.radius as f32,
                    material: s.material,
                }),
                Primitive::Triangle(t) => Primitive::Triangle(TriangleGeom {
                    p: t.p.map(|v| v.as_vec3()),
                    n: None,
                    material: t.material,
                }),
            })
            .collect();
        let sphere = crate::trace::scene::generate::Mesh::icosphere(7);
        let mesh: Vec<Primitive<f32>> = sphere
            .faces
            .iter()
            .map(|f| {
                Primitive::Triangle(TriangleGeom {
                    p: f.map(|i| sphere.vertices[i as usize].as_vec3()),
                    n: None,
                    material: 0,
                })
            })
            .collect();
        for prims in [&mixed, &mesh] {
            let serial = on(1, build::SERIAL, prims);
            assert_eq!(serial.primitive_count(), prims.len());
            assert!(serial.node_count() > prims.len() / 16);
            for threads in [1, 2, 3] {
                assert!(on(threads, PARALLEL, prims) == serial, "{threads} threads");
            }
        }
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
    fn the_build_bound_is_above_what_a_build_holds() {
        // f32, per primitive: 2 primitives (80 bytes: a triangle's 3 vertices, 3 optional normals
        // and its material), a reference (box 24, centroid 12, index 4), 2 binary nodes (box 24,
        // offset, count), a leaf (8), a pack (144) and a wide node (112).
        assert_eq!(
            Bvh::<f32>::build_bytes_bound(1),
            2 * 80 + 40 + 2 * 32 + 8 + 144 + 112
        );
        assert_eq!(std::mem::size_of::<Primitive<f32>>(), 80);
        assert_eq!(Bvh::<f32>::build_bytes_bound(usize::MAX), u64::MAX);
        let mut seed = 7;
        for n in [1, 2, 5, 37, 600] {
            let bvh = Bvh::from_primitives(random_scene(&mut seed, n));
            assert!(bvh.memory_bytes() as u64 <= Bvh::<f64>::build_bytes_bound(n));
        }
        let mesh = crate::trace::scene::generate::Mesh::icosphere(4);
        let prims: Vec<Primitive<f32>> = mesh
            .faces
            .iter()
            .map(|f| {
                Primitive::Triangle(TriangleGeom {
                    p: f.map(|i| mesh.vertices[i as usize].as_vec3()),
                    n: None,
                    material: 0,
                })
            })
            .collect();
        let n = prims.len();
        let bvh = Bvh::from_primitives(prims);
        assert!(bvh.memory_bytes() as u64 <= Bvh::<f32>::build_bytes_bound(n));
    }

    #[test]
    fn f32_layout_sizes_and_memory_below_f64() {
        // Four child boxes (96 bytes) and four child codes; four triangles' vertices.
        assert_eq!(std::mem::size_of::<WideNode<f32>>(), 112);
        assert_eq!(std::mem::size_of::<TriangleLanes<f32, MAX_LEAF>>(), 144);
        let mesh = crate::trace::scene::generate::Mesh::icosphere(3);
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

    /// 64 small triangles stacked along +z (z = 1..=64), across the axis: what each query
    /// tests, counted exactly. Full leaves of four, a root of four nodes of four leaves.
    #[test]
    fn traversal_counts_are_exact_and_any_hit_exits_early() {
        let prims: Vec<Primitive<f64>> = (1..=64)
            .map(|z| {
                let z = f64::from(z);
                Primitive::Triangle(TriangleGeom {
                    p: [
                        DVec3::new(-1.0, -1.0, z),
                        DVec3::new(1.0, -1.0, z),
                        DVec3::new(0.0, 1.0, z),
                    ],
                    n: None,
                    material: z as u32,
                })
            })
            .collect();
        let bvh = Bvh::from_primitives(prims);
        assert_eq!((bvh.node_count(), bvh.leaves.len()), (5, 16));
        let ray = TraceRay::new(DVec3::ZERO, DVec3::Z);
        let mut c = TraversalCounts::default();
        let hit = bvh.closest_hit(&ray, f64::INFINITY, &mut c).unwrap();
        assert_eq!((hit.t, hit.material), (1.0, 1));
        // The root's 4 boxes, then the nearest child's 4; one leaf of 4 triangles; every other
        // box starts beyond t = 1 and is dropped unopened.
        assert_eq!(
            c,
            TraversalCounts {
                node_tests: 8,
                primitive_tests: 4
            }
        );
        let mut c = TraversalCounts::default();
        assert!(bvh.any_hit(&ray, f64::INFINITY, &mut c));
        assert_eq!(
            c,
            TraversalCounts {
                node_tests: 8,
                primitive_tests: 4
            }
        );
        // A shadow ray from the far side stops at its first blocker too.
        let back = TraceRay::new(DVec3::new(0.0, 0.0, 100.0), -DVec3::Z);
        let mut c = TraversalCounts::default();
        assert!(bvh.any_hit(&back, 99.5, &mut c));
        assert_eq!(
            c,
            TraversalCounts {
                node_tests: 8,
                primitive_tests: 4
            }
        );
        // Counting every hit opens everything: 4 + 16 boxes, all 64 triangles.
        assert_eq!(bvh.count_hits(&ray), 64);
        // Missing beside the stack: the root's boxes only.
        let mut c = TraversalCounts::default();
        let miss = TraceRay::new(DVec3::new(5.0, 0.0, 0.0), DVec3::Z);
        assert!(bvh.closest_hit(&miss, f64::INFINITY, &mut c).is_none());
        assert_eq!(
            c,
            TraversalCounts {
                node_tests: 4,
                primitive_tests: 0
            }
        );
    }
}
