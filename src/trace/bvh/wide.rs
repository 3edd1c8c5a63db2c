//! The 4-wide nodes the BVH is traversed with, collapsed from the binary SAH tree, and the slab
//! test of one ray against a node's four child boxes at once.
//!
//! A node stores its children's boxes lanes last (`bounds[min or max][axis][child]`), so the test
//! is the same few operations on `[R; 4]` rows and compiles to vector instructions; the robust
//! slab test's rules are kept lane by lane (see [`WideNode::hit`]).

use super::build::Node;
use crate::trace::geom::bounds::Bounds;
use crate::trace::geom::ray::TraceRay;
use crate::trace::precision::{Real, Vector, gamma};

/// Children per node.
pub(super) const W: usize = 4;
/// A child slot that holds nothing (its box is empty, so no ray enters it).
pub(super) const EMPTY: u32 = u32::MAX;
/// Set in a child code when the child is a leaf: the low bits are then the leaf's index.
pub(super) const LEAF: u32 = 1 << 31;

/// A node of the wide BVH: up to four children, interior nodes or leaves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct WideNode<R: Real> {
    /// `bounds[0]` the children's minimum corners, `bounds[1]` their maximum, per axis and child.
    pub bounds: [[[R; W]; 3]; 2],
    /// Per child: a node index, `LEAF | leaf index`, or [`EMPTY`].
    pub child: [u32; W],
}

/// The per-ray constants of the wide slab test.
#[derive(Debug, Clone, Copy)]
pub(super) struct SlabRay<R: Real> {
    origin: [R; 3],
    inv_dir: [R; 3],
    /// Per axis, which of `bounds` the ray enters through: 1 (the maximum) when the direction's
    /// reciprocal is negative (−0 in the direction gives −∞ there).
    near: [usize; 3],
    /// 1 + 2γ(3): far distances are enlarged by it so rounding cannot make a grazing ray miss.
    far_scale: R,
}

impl<R: Real> SlabRay<R> {
    /// The constants of `ray`.
    #[inline]
    pub fn new(ray: &TraceRay<R>) -> SlabRay<R> {
        let inv_dir = ray.inv_dir.to_array();
        SlabRay {
            origin: ray.origin.to_array(),
            inv_dir,
            near: inv_dir.map(|i| usize::from(i < R::ZERO)),
            far_scale: R::ONE + R::from_f64(2.0) * gamma::<R>(3),
        }
    }
}

impl<R: Real> WideNode<R> {
    /// A node with no children.
    const EMPTY_NODE: WideNode<R> = WideNode {
        bounds: [[[R::INFINITY; W]; 3], [[R::NEG_INFINITY; W]; 3]],
        child: [EMPTY; W],
    };

    /// Per child, the distance at which the ray enters its box within `[0, t_max]`, or +∞ when
    /// it does not (empty slots never do).
    ///
    /// The slab rules of [`Bounds::hit`], per lane: near and far planes chosen by the direction's
    /// sign, far distances enlarged by 1 + 2γ(3) (Ize 2013), and a slab whose distance is NaN
    /// (a zero direction component with the origin exactly on that plane: 0·∞) left out: each
    /// update `if d > acc { d } else { acc }` keeps `acc` when `d` is NaN, which is also what
    /// the vector max/min instructions do, so the rule costs nothing.
    #[inline(always)]
    pub fn hit(&self, ray: &SlabRay<R>, t_max: R) -> [R; W] {
        let mut t_near = [R::ZERO; W];
        let mut t_far = [t_max; W];
        for a in 0..3 {
            let (lo, hi) = (
                &self.bounds[ray.near[a]][a],
                &self.bounds[1 - ray.near[a]][a],
            );
            let (o, inv) = (ray.origin[a], ray.inv_dir[a]);
            for l in 0..W {
                let n = (lo[l] - o) * inv;
                let f = (hi[l] - o) * inv * ray.far_scale;
                t_near[l] = if n > t_near[l] { n } else { t_near[l] };
                t_far[l] = if f < t_far[l] { f } else { t_far[l] };
            }
        }
        let mut out = [R::INFINITY; W];
        for l in 0..W {
            if t_near[l] <= t_far[l] {
                out[l] = t_near[l];
            }
        }
        out
    }

    /// Number of non-empty children (the box tests `--stats` counts for a visit).
    #[inline]
    pub fn children(&self) -> u64 {
        self.child.iter().filter(|&&c| c != EMPTY).count() as u64
    }
}

/// Collapse the binary tree `bin` (root at 0) into wide nodes, root first; `leaf(k)` is called
/// for every binary leaf `k`, in depth-first order, and returns the leaf's index.
pub(super) fn collapse<R: Real>(
    bin: &[Node<R>],
    mut leaf: impl FnMut(usize) -> u32,
) -> Vec<WideNode<R>> {
    let mut out = Vec::with_capacity(bin.len() / 2 + 1);
    if !bin.is_empty() {
        collapse_node(bin, 0, &mut leaf, &mut out);
    }
    out
}

/// Append the wide node standing for binary node `index` (a binary leaf becomes a node with that
/// one leaf child) and, depth-first, the ones below it; returns its index.
fn collapse_node<R: Real>(
    bin: &[Node<R>],
    index: usize,
    leaf: &mut impl FnMut(usize) -> u32,
    out: &mut Vec<WideNode<R>>,
) -> u32 {
    let is_leaf = |k: usize| bin[k].count > 0;
    let children_of = |k: usize| [k + 1, bin[k].offset as usize];
    let mut kids: Vec<usize> = if is_leaf(index) {
        vec![index]
    } else {
        children_of(index).to_vec()
    };
    // Open the interior child of largest area until the node is full (the SAH's own measure of
    // how likely a ray is to enter it).
    while kids.len() < W {
        let widest = (0..kids.len())
            .filter(|&i| !is_leaf(kids[i]))
            .max_by(|&i, &j| {
                bin[kids[i]]
                    .bounds
                    .area()
                    .total_cmp(&bin[kids[j]].bounds.area())
            });
        let Some(i) = widest else { break };
        let [a, b] = children_of(kids[i]);
        kids[i] = a;
        kids.insert(i + 1, b);
    }
    let me = out.len();
    out.push(WideNode::EMPTY_NODE);
    for (slot, &k) in kids.iter().enumerate() {
        let code = if is_leaf(k) {
            LEAF | leaf(k)
        } else {
            collapse_node(bin, k, leaf, out)
        };
        let Bounds { min, max } = bin[k].bounds;
        let node = &mut out[me];
        for a in 0..3 {
            node.bounds[0][a][slot] = min.to_array()[a];
            node.bounds[1][a][slot] = max.to_array()[a];
        }
        node.child[slot] = code;
    }
    me as u32
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// The lane test agrees with the scalar slab test on every lane, including rays parallel to
    /// the slabs and starting exactly on a face plane, and never enters an empty slot.
    #[test]
    fn lanes_agree_with_the_scalar_slab_test() {
        let boxes = [
            Bounds::<f64> {
                min: DVec3::splat(-1.0),
                max: DVec3::splat(1.0),
            },
            Bounds {
                min: DVec3::new(1.0, -1.0, 3.0),
                max: DVec3::new(2.0, 0.0, 3.0),
            },
            Bounds {
                min: DVec3::new(-3.0, 2.0, -1.0),
                max: DVec3::new(-2.0, 4.0, 7.0),
            },
        ];
        let mut node = WideNode::<f64>::EMPTY_NODE;
        for (slot, b) in boxes.iter().enumerate() {
            for a in 0..3 {
                node.bounds[0][a][slot] = b.min[a];
                node.bounds[1][a][slot] = b.max[a];
            }
            node.child[slot] = slot as u32;
        }
        assert_eq!(node.children(), 3);
        let mut checked = 0;
        for o in [
            DVec3::new(0.0, 0.0, -5.0),
            DVec3::new(1.0, 0.0, -5.0),
            DVec3::new(1.0, -1.0, 3.0),
            DVec3::new(-2.0, 2.0, 0.0),
            DVec3::new(0.3, 0.2, 0.1),
        ] {
            for d in [
                DVec3::Z,
                -DVec3::Z,
                DVec3::X,
                DVec3::new(-0.0, 0.0, 1.0),
                DVec3::new(0.3, -0.2, 0.9).normalize(),
                DVec3::new(-0.5, 0.5, 0.0).normalize(),
            ] {
                let ray = TraceRay::new(o, d);
                for t_max in [f64::INFINITY, 4.5] {
                    let lanes = node.hit(&SlabRay::new(&ray), t_max);
                    for (slot, b) in boxes.iter().enumerate() {
                        assert_eq!(
                            b.hit(&ray, t_max).unwrap_or(f64::INFINITY),
                            lanes[slot],
                            "box {slot} ray {o} {d} t_max {t_max}"
                        );
                        checked += 1;
                    }
                    assert_eq!(lanes[3], f64::INFINITY);
                }
            }
        }
        assert_eq!(checked, 5 * 6 * 2 * 3);
    }
}
