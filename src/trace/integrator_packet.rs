//! The integrator's packet (wavefront) path for camera rays: up to [`PACKET`] coherent camera
//! rays are traced as one packet, then every hit is shaded in passes over the lanes instead of
//! one sample at a time through the recursion.
//!
//! Why passes: shading a camera hit needs its shadow rays' answers, and those are cheapest as
//! one packet per light (rays to one light start close together and converge or run parallel).
//! So pass 1 completes each lane's hit once, works out per light what the light would add (the
//! term is computed before its shadow answer is known, which only costs work on lanes found
//! blocked) and where the shadow ray starts; the shadow packets are cast; pass 2 adds each
//! unblocked term. Mirror and refracted rays, which diverge, are traced one by one afterwards
//! by the same [`Integrator::add_secondary`] as the recursion.
//!
//! The arithmetic is the recursion's, term by term and in the same order (the ambient term,
//! then the lights' terms summed in light order, then mirror, then refraction), through the
//! shared [`facing_light`], [`lit_term`] and [`shadow_segment`], so a pixel's bits and
//! every ray count are those of [`Integrator::primary`] (tested in `render_tests.rs`).

use arrayvec::ArrayVec;

use super::{Integrator, facing_light, lit_term, shadow_segment};
use crate::project::Ray;
use crate::trace::bvh::{PACKET, RayPacket};
use crate::trace::real::{Real, Vector};
use crate::trace::scene::Rgb;
use crate::trace::stats::RayCounts;

/// The shadow rays of one packet toward one light: the lanes that cast one, the rays (origins
/// and directions lanes last, for [`RayPacket::new`]) and their limits, and the term each lane
/// adds when its ray is not blocked.
#[derive(Debug)]
struct ShadowPacket<R: Real> {
    lanes: ArrayVec<u8, PACKET>,
    origin: [[R; PACKET]; 3],
    dir: [[R; PACKET]; 3],
    t_max: ArrayVec<R, PACKET>,
    terms: [Rgb; PACKET],
}

impl<R: Real> Default for ShadowPacket<R> {
    fn default() -> Self {
        ShadowPacket {
            lanes: ArrayVec::new(),
            origin: [[R::ZERO; PACKET]; 3],
            dir: [[R::ZERO; PACKET]; 3],
            t_max: ArrayVec::new(),
            terms: [Rgb::ZERO; PACKET],
        }
    }
}

impl<R: Real> ShadowPacket<R> {
    fn clear(&mut self) {
        self.lanes.clear();
        self.t_max.clear();
    }

    /// Add lane `l`'s ray from `o` in direction `d` up to `t_max`, adding `term` if unblocked.
    #[inline(always)]
    fn push(&mut self, l: usize, (o, d, t_max): (R::V, R::V, R), term: Rgb) {
        let k = self.lanes.len();
        let (o, d) = (o.to_array(), d.to_array());
        for a in 0..3 {
            self.origin[a][k] = o[a];
            self.dir[a][k] = d[a];
        }
        self.terms[k] = term;
        self.lanes.push(l as u8);
        self.t_max.push(t_max);
    }
}

/// What [`Integrator::primary_packet`] reuses from packet to packet (no allocation per
/// packet): one [`ShadowPacket`] per light.
#[derive(Debug)]
pub struct PacketScratch<R: Real> {
    shadow: Vec<ShadowPacket<R>>,
}

impl<R: Real> Default for PacketScratch<R> {
    fn default() -> Self {
        PacketScratch { shadow: Vec::new() }
    }
}

impl<R: Real> Integrator<'_, R> {
    /// [`Integrator::primary`] for up to [`PACKET`] coherent camera rays at once, colour `l`
    /// into `out[l]`: the same colours and ray counts. Inlined into its caller, which the
    /// renderer compiles for AVX-512 and AVX2 (`render.rs`), so the passes over the lanes
    /// are vectorised there.
    #[inline(always)]
    pub fn primary_packet(
        &self,
        rays: &[Ray],
        out: &mut [Rgb],
        scratch: &mut PacketScratch<R>,
        counts: &mut RayCounts,
    ) {
        counts.primary += rays.len() as u64;
        let (mut origin, mut dir) = ([[R::ZERO; PACKET]; 3], [[R::ZERO; PACKET]; 3]);
        for (l, ray) in rays.iter().enumerate() {
            let (o, d) = (ray.origin.to_array(), ray.dir.to_array());
            for a in 0..3 {
                origin[a][l] = R::from_f64(o[a]);
                dir[a][l] = R::from_f64(d[a]);
            }
        }
        let trace = RayPacket::new(&origin, &dir, rays.len());
        let hits = self
            .bvh
            .closest_hit_packet(&trace, R::INFINITY, &mut counts.traversal);
        let lights = &self.plan.lights;
        let shadow = &mut scratch.shadow;
        shadow.resize_with(lights.len(), ShadowPacket::default);
        shadow.iter_mut().for_each(ShadowPacket::clear);
        // Pass 1: ambient terms, and per light the lanes' terms and shadow rays.
        let mut lit = [false; PACKET];
        for (l, (hit, &Ray { dir: d, .. })) in hits.iter().zip(rays).enumerate() {
            let Some(hit) = hit else {
                out[l] = self.plan.background;
                continue;
            };
            let (m, n) = self.facing(hit, d);
            out[l] = m.ambient.unwrap_or(Rgb::ZERO);
            if !m.lit {
                continue;
            }
            lit[l] = true;
            let p = hit.surface.p.to_dvec3();
            for (light, packet) in lights.iter().zip(shadow.iter_mut()) {
                let Some((inc, n_dot_l)) = facing_light(light, p, n) else {
                    continue;
                };
                packet.push(
                    l,
                    shadow_segment(hit, &inc),
                    lit_term(m, n, -d, &inc, n_dot_l),
                );
            }
        }
        // The shadow packets, and each lane's unblocked terms summed in light order.
        let mut sums = [Rgb::ZERO; PACKET];
        for packet in shadow.iter() {
            if packet.lanes.is_empty() {
                continue;
            }
            counts.shadow += packet.lanes.len() as u64;
            let rays = RayPacket::new(&packet.origin, &packet.dir, packet.lanes.len());
            let blocked = self
                .bvh
                .any_hit_packet(&rays, &packet.t_max, &mut counts.traversal);
            for (k, &l) in packet.lanes.iter().enumerate() {
                if !blocked[k] {
                    sums[usize::from(l)] += packet.terms[k];
                }
            }
        }
        // Pass 2: the direct sums, then the secondary rays one by one.
        for (l, (hit, &Ray { dir: d, .. })) in hits.iter().zip(rays).enumerate() {
            let Some(hit) = hit else { continue };
            if lit[l] {
                out[l] += sums[l];
            }
            if self.plan.max_depth > 0 {
                let (m, n) = self.facing(hit, d);
                self.add_secondary(&mut out[l], hit, m, n, d, 0, counts);
            }
        }
    }
}
