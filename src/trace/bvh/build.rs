//! The binary tree the wide BVH is collapsed from: binned surface-area heuristic over the
//! primitives' centroids, nodes appended depth-first (a node's first child follows it), the
//! primitives reordered in place into leaf order.

use super::Primitive;
use crate::trace::geom::bounds::Bounds;
use crate::trace::real::{Real, Vector};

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

/// A primitive with its box and centroid, while building.
pub(super) struct BuildItem<R: Real> {
    bounds: Bounds<R>,
    centroid: R::V,
    /// The primitive.
    pub prim: Primitive<R>,
}

impl<R: Real> BuildItem<R> {
    /// The item of one primitive, its box and centroid computed once.
    pub(super) fn new(prim: Primitive<R>) -> BuildItem<R> {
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
pub(super) fn build_node<R: Real>(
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
    let Some(mid) = split else {
        if items.len() <= MAX_LEAF {
            return;
        }
        // No useful split (coincident centroids): halve by order to keep leaves small.
        let mid = items.len() / 2;
        finish_interior(items, base, depth, nodes, index, mid);
        return;
    };
    finish_interior(items, base, depth, nodes, index, mid);
}

/// Turn node `index` into an interior node split at `mid` and build both children.
fn finish_interior<R: Real>(
    items: &mut [BuildItem<R>],
    base: usize,
    depth: usize,
    nodes: &mut Vec<Node<R>>,
    index: usize,
    mid: usize,
) {
    nodes[index].count = 0;
    let (left, right) = items.split_at_mut(mid);
    build_node(left, base, depth + 1, nodes);
    nodes[index].offset = nodes.len() as u32;
    build_node(right, base + mid, depth + 1, nodes);
}

/// Choose the split index by the binned SAH, partitioning `items` in place; `None` when a leaf
/// is cheaper or the centroids do not spread.
fn sah_split<R: Real>(items: &mut [BuildItem<R>], bounds: &Bounds<R>) -> Option<usize> {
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
        let cost = left_b.area() * packs(left_n) + right_area[k] * packs(right_count[k]);
        if cost < best_cost {
            best_cost = cost;
            best_k = k;
        }
    }
    let area = bounds.area();
    let leaf_cost = packs(items.len());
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
    Some(mid)
}
