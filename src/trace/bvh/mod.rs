//! A bounding volume hierarchy over every primitive of a scene: built as a binary tree with the
//! surface-area heuristic on binned centroids (`build.rs`), collapsed into 4-wide nodes whose
//! child boxes one ray tests at once (`wide.rs`), and traversed nearest child first with pending
//! boxes culled against the closest hit. A leaf's triangles are also packed lanes last (one
//! [`TriangleLanes`] per leaf, contiguous), so a leaf is one watertight test over four triangles;
//! its spheres follow in the primitive list and are tested one by one.
//!
//! Two queries, as in pbrt-v4's `Intersect`/`IntersectP`: [`Bvh::closest_hit`] for camera,
//! mirror and refracted rays, and [`Bvh::any_hit`] for shadow rays, which stops at the first
//! blocker. Both count the work they do ([`TraversalCounts`]) for `--stats`. `packet.rs` answers
//! both for up to 16 coherent rays at once, with the same answers ray by ray.
//!
//! The files, lowest first (each uses only those above it):
//!
//! * `primitive.rs`: the primitives, a hit before completion, the counters, the closest-hit rule.
//! * `build.rs`: the binary SAH tree, built in parallel; `wide.rs`: its 4-wide collapse.
//! * `tree.rs`: [`Bvh`] itself (layout, construction, the single-ray traversal as written).
//! * `packet.rs`: the packet traversal; `packet_hits.rs`: a packet's hits completed lanes last.
//! * `dispatch.rs`: the public queries, each compiled per CPU (baseline, AVX2, AVX-512).

mod build;
mod dispatch;
mod packet;
mod packet_hits;
mod primitive;
mod tree;
mod wide;

pub use packet::{PACKET, RayPacket};
pub use packet_hits::PacketHits;
pub use primitive::{Primitive, PrimitiveHit, TraversalCounts};
pub use tree::Bvh;
