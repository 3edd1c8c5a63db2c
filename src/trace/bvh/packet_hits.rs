//! A packet's closest hits, completed lanes last.
//!
//! Why: completing sixteen hits one [`SurfaceHit`] at a time (two normalisations each, with
//! their square roots and divisions) and handing the shading passes an array of them cost more
//! than a tenth of a shaded render. Here the packet's triangles are gathered into rows and
//! completed by [`complete_lanes`] in one pass, and the shading passes read the rows.

use super::packet::{NO_HIT, PacketBest};
use super::packet::{PACKET, RayPacket};
use super::primitive::Primitive;
use super::tree::Bvh;
use crate::trace::geom::triangle::complete_lanes;
use crate::trace::geom::{SurfaceHit, SurfaceRows};
use crate::trace::lanes::{self, Rows};
use crate::trace::precision::Real;
use crate::trace::scene::MaterialId;

/// The closest hits of a packet's rays: lane `l` answers ray `l` with the bits of
/// [`Bvh::closest_hit`] for that ray alone.
#[derive(Debug, Clone, Copy)]
pub struct PacketHits<R: Real> {
    /// Bit `l` is set when ray `l` hit something; the other fields of lane `l` mean nothing
    /// otherwise.
    pub mask: u32,
    /// The hits' distances.
    pub t: [R; PACKET],
    /// The hits' points, error bounds and normals.
    pub surface: SurfaceRows<R, PACKET>,
    /// The hits' materials.
    pub material: [MaterialId; PACKET],
}

impl<R: Real> PacketHits<R> {
    /// Lane `l`'s hit, if its ray hit something.
    #[inline(always)]
    pub fn get(&self, l: usize) -> Option<SurfaceHit<R>> {
        (self.mask >> l & 1 != 0).then(|| SurfaceHit {
            t: self.t[l],
            surface: self.surface.point(l),
            shading_normal: lanes::lane(&self.surface.shading, l),
            material: self.material[l],
        })
    }
}

impl<R: Real> Bvh<R> {
    /// Complete the packet's hits `best`: triangles lane-wise, spheres one by one.
    #[inline(always)]
    pub(super) fn complete_packet(
        &self,
        rays: &RayPacket<R>,
        best: &PacketBest<R>,
    ) -> PacketHits<R> {
        let mut mask = 0u32;
        let mut t = [R::INFINITY; PACKET];
        // Which lanes hit, and whether they all hit one primitive (most blocks of a floor or
        // of a large triangle), branch-free.
        for (l, &index) in best.index.iter().enumerate() {
            mask |= u32::from(index != NO_HIT) << l;
            t[l] = if index != NO_HIT {
                best.t[l]
            } else {
                R::INFINITY
            };
        }
        // NO_HIT (no primitive) when no lane hit.
        let first = best.index[(mask.trailing_zeros() as usize).min(PACKET - 1)];
        let mut differ = 0u32;
        for (l, &index) in best.index.iter().enumerate() {
            differ |= u32::from(index != NO_HIT && index != first) << l;
        }
        let zero: Rows<R, PACKET> = [[R::ZERO; PACKET]; 3];
        let mut spheres = 0u32;
        // Each branch builds only the rows it fills, so the one-triangle path clears nothing.
        let (surface, material) = match self.primitives.get(first as usize) {
            Some(Primitive::Triangle(tri)) if differ == 0 => {
                // One triangle: its vertices in every lane as whole rows. Stored lane by lane,
                // as below, the completion's row loads wait on store forwarding: on the course
                // dragon this path took the completion from ~8.5 to ~4 ms of a 1080p render.
                let p = [
                    lanes::splat(tri.p[0]),
                    lanes::splat(tri.p[1]),
                    lanes::splat(tri.p[2]),
                ];
                let surface = match &tri.n {
                    Some(normals) => {
                        let n = [
                            lanes::splat(normals[0]),
                            lanes::splat(normals[1]),
                            lanes::splat(normals[2]),
                        ];
                        complete_lanes(&p, Some(&n), &best.b)
                    }
                    None => complete_lanes(&p, None, &best.b),
                };
                (surface, [tri.material; PACKET])
            }
            _ => {
                let (mut p, mut n) = ([zero; 3], [zero; 3]);
                let mut material = [0; PACKET];
                let mut smooth = false;
                for l in lanes::lanes_of(mask) {
                    match &self.primitives[best.index[l] as usize] {
                        Primitive::Triangle(tri) => {
                            for v in 0..3 {
                                lanes::set_lane(&mut p[v], l, tri.p[v]);
                                if let Some(normals) = &tri.n {
                                    lanes::set_lane(&mut n[v], l, normals[v]);
                                    smooth = true;
                                }
                            }
                            material[l] = tri.material;
                        }
                        Primitive::Sphere(_) => spheres |= 1 << l,
                    }
                }
                // Only when some lane hit a triangle (a block beside the scene has none).
                // Lanes without a triangle are all zero (or a sphere's barycentrics,
                // meaningless): their results are ignored or overwritten.
                let surface = if mask & !spheres != 0 {
                    complete_lanes(&p, smooth.then_some(&n), &best.b)
                } else {
                    SurfaceRows::zero()
                };
                (surface, material)
            }
        };
        let mut out = PacketHits {
            mask,
            t,
            surface,
            material,
        };
        for l in lanes::lanes_of(spheres) {
            if let Primitive::Sphere(s) = &self.primitives[best.index[l] as usize] {
                let ray = rays.ray(l);
                let hit = s.complete(ray.origin, ray.dir, best.t[l]);
                out.surface.set(l, &hit);
                out.material[l] = s.material;
            }
        }
        out
    }
}
