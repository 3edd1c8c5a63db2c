//! The binary tree the wide BVH is collapsed from: binned surface-area heuristic over the
//! primitives' centroids, nodes appended depth-first (a node's first child follows it), the
//! primitives' references reordered in place into leaf order.
//!
//! Parallel on the current rayon pool ([`PARALLEL`]), with the serial build's tree (the same
//! splits, order and box values; a zero's sign in a box may differ, which no test of a ray
//! sees): a large subtree builds its two children on `rayon::join` (the second into a vector of
//! its own, appended after the first with its child offsets shifted), and a large node bins its
//! references in parallel chunks. The chunks' boxes and counts are merged by min, max and sums,
//! whose values do not depend on the order, so every split is the one a single thread finds.
//!
//! Why references: the build reads and swaps its records once per level, and a primitive is ~90
//! bytes (a triangle with its vertex normals), its reference 40 (f32). The primitives are put in
//! leaf order once, at the end.

use rayon::prelude::*;

use super::primitive::Primitive;
use crate::trace::geom::bounds::Bounds;
use crate::trace::precision::{Real, Vector};

/// Bins per axis for the SAH sweep.
const BINS: usize = 16;
/// Most primitives a leaf may hold: one lane of a packed leaf each.
pub(super) const MAX_LEAF: usize = 4;
/// Deepest level split by the SAH; below it, halving by order adds at most log2(n) < 32 levels.
const MAX_SAH_DEPTH: usize = 32;
/// Most levels below the root: what sizes the traversal stack.
pub(super) const MAX_DEPTH: usize = 2 * MAX_SAH_DEPTH;
/// Cost of a wide node's box tests relative to one packed leaf test, in the SAH.
const TRAVERSAL_COST: f64 = 0.5;
/// Where the build splits its work into parallel tasks.
#[derive(Debug, Clone, Copy)]
pub(super) struct Parallel {
    /// Subtrees of at least this many references build their two children on `rayon::join`.
    subtree: usize,
    /// Nodes of at least this many references bin in parallel chunks of this size.
    binning: usize,
}

/// The build's split: below 4096 references a subtree takes well under a millisecond and a
/// task's overhead would show; nodes of 65536 or more (the top levels, which would otherwise
/// leave the other threads idle while one sweeps all the references) bin in parallel.
pub(super) const PARALLEL: Parallel = Parallel {
    subtree: 4096,
    binning: 1 << 16,
};

/// No task and no chunk: the plain serial algorithm, which the parallel build is tested against.
#[cfg(test)]
pub(super) const SERIAL: Parallel = Parallel {
    subtree: usize::MAX,
    binning: usize::MAX,
};

/// The SAH's intersection cost of `n` primitives: leaves test [`MAX_LEAF`] triangles in one go,
/// so the cost counts packs, not primitives, and a leaf fills its lanes instead of splitting
/// into one-triangle leaves that would each cost a whole pack test.
fn packs(n: usize) -> f64 {
    n.div_ceil(MAX_LEAF) as f64
}

/// A binary node.
#[derive(Debug, Clone, Copy)]
pub(super) struct Node<R: Real> {
    /// The box of everything below.
    pub bounds: Bounds<R>,
    /// Leaf: index of the first primitive. Interior: index of the second child.
    pub offset: u32,
    /// Leaf: number of primitives (1..=[`MAX_LEAF`]). Interior: 0.
    pub count: u16,
}

/// A primitive's box and centroid, and its index among the primitives, while building.
#[derive(Debug, Clone, Copy)]
pub(super) struct BuildRef<R: Real> {
    bounds: Bounds<R>,
    centroid: R::V,
    /// The primitive's index in the list the build was given.
    pub index: u32,
}

impl<R: Real> BuildRef<R> {
    /// The references of `prims`, in their order, each box and centroid computed once.
    pub(super) fn of(prims: &[Primitive<R>]) -> Vec<BuildRef<R>> {
        prims
            .par_iter()
            .enumerate()
            .map(|(index, prim)| {
                let bounds = prim.bounds();
                BuildRef {
                    bounds,
                    centroid: bounds.centroid(),
                    index: index as u32,
                }
            })
            .collect()
    }
}

/// Every reference of `refs` added with `add` to `empty()`: serially, or, when there are
/// `chunk_len` or more, in parallel chunks of that size whose results `merge` combines. The callers
/// merge boxes by min and max and counts by sums, so the result is the same either way. (The
/// accumulator is updated in place: passed by value, the bins' 512 bytes were copied for every
/// reference.)
fn gather<R: Real, G: Send>(
    refs: &[BuildRef<R>],
    chunk_len: usize,
    empty: impl Fn() -> G + Sync,
    add: impl Fn(&mut G, &BuildRef<R>) + Sync,
    merge: impl Fn(&mut G, G) + Sync,
) -> G {
    let chunk = |refs: &[BuildRef<R>]| {
        let mut acc = empty();
        for r in refs {
            add(&mut acc, r);
        }
        acc
    };
    if refs.len() < chunk_len {
        return chunk(refs);
    }
    refs.par_chunks(chunk_len)
        .map(chunk)
        .reduce(&empty, |mut a, b| {
            merge(&mut a, b);
            a
        })
}

/// Build the subtree over `refs`, which sit at `base` in the whole reference array and are
/// reordered in place into leaf order, appending its nodes depth-first (its root first), with
/// its work split as `par` says.
pub(super) fn build_node<R: Real>(
    refs: &mut [BuildRef<R>],
    base: usize,
    depth: usize,
    par: Parallel,
    nodes: &mut Vec<Node<R>>,
) {
    // The node's box and the box of its references' centroids.
    let (bounds, centroids) = gather(
        refs,
        par.binning,
        || (Bounds::EMPTY, Bounds::EMPTY),
        |(b, c), r| {
            *b = b.union(r.bounds);
            *c = c.with_point(r.centroid);
        },
        |(b, c), (b2, c2)| {
            *b = b.union(b2);
            *c = c.union(c2);
        },
    );
    let index = nodes.len();
    nodes.push(Node {
        bounds,
        offset: base as u32,
        count: refs.len() as u16,
    });
    if refs.len() <= 1 {
        return;
    }
    // Past MAX_SAH_DEPTH, halve by order: the depth stays below the traversal stack's size.
    let split = if depth < MAX_SAH_DEPTH {
        sah_split(refs, &bounds, &centroids, par.binning)
    } else {
        None
    };
    let mid = match split {
        Some(mid) => mid,
        None if refs.len() <= MAX_LEAF => return,
        // No useful split (coincident centroids): halve by order to keep leaves small.
        None => refs.len() / 2,
    };
    // Node `index` becomes an interior node split at `mid`.
    nodes[index].count = 0;
    let large = refs.len() >= par.subtree;
    let (left, right) = refs.split_at_mut(mid);
    if large {
        let mut right_nodes = Vec::with_capacity(2 * right.len());
        rayon::join(
            || build_node(left, base, depth + 1, par, nodes),
            || build_node(right, base + mid, depth + 1, par, &mut right_nodes),
        );
        // The right subtree's interior offsets count from its own first node.
        let shift = nodes.len() as u32;
        nodes[index].offset = shift;
        nodes.extend(right_nodes.into_iter().map(|mut n| {
            if n.count == 0 {
                n.offset += shift;
            }
            n
        }));
    } else {
        build_node(left, base, depth + 1, par, nodes);
        nodes[index].offset = nodes.len() as u32;
        build_node(right, base + mid, depth + 1, par, nodes);
    }
}

/// Choose the split index by the binned SAH over the centroids' box `cb`, partitioning `refs`
/// in place; `None` when a leaf is cheaper or the centroids do not spread. Nodes of `chunk_len`
/// or more references bin in parallel chunks.
fn sah_split<R: Real>(
    refs: &mut [BuildRef<R>],
    bounds: &Bounds<R>,
    cb: &Bounds<R>,
    chunk_len: usize,
) -> Option<usize> {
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
    let (bin_bounds, bin_counts) = gather(
        refs,
        chunk_len,
        || ([Bounds::EMPTY; BINS], [0usize; BINS]),
        |(bounds, counts), r| {
            let b = bin_of(r.centroid);
            bounds[b] = bounds[b].union(r.bounds);
            counts[b] += 1;
        },
        |(bounds, counts), (b2, c2)| {
            for b in 0..BINS {
                bounds[b] = bounds[b].union(b2[b]);
                counts[b] += c2[b];
            }
        },
    );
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
        let cost = left_b.area() * packs(left_n) + right_area[k] * packs(right_count[k]);
        if cost < best_cost {
            best_cost = cost;
            best_k = k;
        }
    }
    let area = bounds.area();
    let leaf_cost = packs(refs.len());
    let split_cost = if area > 0.0 {
        TRAVERSAL_COST + best_cost / area
    } else {
        f64::INFINITY
    };
    if best_k == 0 || (refs.len() <= MAX_LEAF && split_cost >= leaf_cost) {
        return None;
    }
    // Partition: bins below best_k first.
    let mut mid = 0;
    for i in 0..refs.len() {
        if bin_of(refs[i].centroid) < best_k {
            refs.swap(i, mid);
            mid += 1;
        }
    }
    Some(mid)
}
