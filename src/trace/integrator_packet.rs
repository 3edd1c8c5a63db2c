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
//! shared [`facing_light`], [`lit_term`] and [`Integrator::shadow_ray`], so a pixel's bits and
//! every ray count are those of [`Integrator::primary`] (tested in `render_tests.rs`).

use arrayvec::ArrayVec;
use multiversion::multiversion;

use super::{Integrator, facing_light, lit_term};
use crate::project::Ray;
use crate::trace::bvh::PACKET;
use crate::trace::geom::ray::TraceRay;
use crate::trace::real::{Real, Vector};
use crate::trace::scene::Rgb;
use crate::trace::stats::RayCounts;

/// The shadow rays of one packet toward one light: the lanes that cast one, the rays and their
/// limits (the slices [`crate::trace::bvh::Bvh::any_hit_packet`] takes), and the term each lane
/// adds when its ray is not blocked.
#[derive(Debug)]
struct ShadowPacket<R: Real> {
    lanes: ArrayVec<u8, PACKET>,
    rays: ArrayVec<TraceRay<R>, PACKET>,
    t_max: ArrayVec<R, PACKET>,
    terms: [Rgb; PACKET],
}

impl<R: Real> Default for ShadowPacket<R> {
    fn default() -> Self {
        ShadowPacket {
            lanes: ArrayVec::new(),
            rays: ArrayVec::new(),
            t_max: ArrayVec::new(),
            terms: [Rgb::ZERO; PACKET],
        }
    }
}

impl<R: Real> ShadowPacket<R> {
    fn clear(&mut self) {
        self.lanes.clear();
        self.rays.clear();
        self.t_max.clear();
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
    /// into `out[l]`: the same colours and ray counts.
    pub fn primary_packet(
        &self,
        rays: &[Ray],
        out: &mut [Rgb],
        scratch: &mut PacketScratch<R>,
        counts: &mut RayCounts,
    ) {
        primary_packet_dispatched(self, rays, out, scratch, counts);
    }

    /// [`Integrator::primary_packet`] as written, inlined into each compilation
    /// [`primary_packet_dispatched`] chooses from.
    #[inline(always)]
    fn primary_packet_portable(
        &self,
        rays: &[Ray],
        out: &mut [Rgb],
        scratch: &mut PacketScratch<R>,
        counts: &mut RayCounts,
    ) {
        counts.primary += rays.len() as u64;
        let mut trace = ArrayVec::<TraceRay<R>, PACKET>::new();
        for ray in rays {
            trace.push(TraceRay::new(
                R::V::from_dvec3(ray.origin),
                R::V::from_dvec3(ray.dir),
            ));
        }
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
                let (ray, t_max) = self.shadow_ray(hit, &inc, packet.rays.last());
                packet.terms[packet.lanes.len()] = lit_term(m, n, -d, &inc, n_dot_l);
                packet.lanes.push(l as u8);
                packet.rays.push(ray);
                packet.t_max.push(t_max);
            }
        }
        // The shadow packets, and each lane's unblocked terms summed in light order.
        let mut sums = [Rgb::ZERO; PACKET];
        for packet in shadow.iter() {
            if packet.rays.is_empty() {
                continue;
            }
            counts.shadow += packet.rays.len() as u64;
            let blocked =
                self.bvh
                    .any_hit_packet(&packet.rays, &packet.t_max, &mut counts.traversal);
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

/// The shading passes compiled again for AVX-512 and AVX2 and chosen at run time, as the BVH's
/// queries are (`bvh/dispatch.rs`): no FMA, so every rounding is the portable code's (the
/// packet test in `render_tests.rs` compares with the recursion, which is not dispatched).
#[multiversion(targets(
    "x86_64+avx512f+avx512bw+avx512vl+avx512dq+avx2+bmi1+bmi2+lzcnt+popcnt",
    "x86_64+avx2+bmi1+bmi2+lzcnt+popcnt"
))]
fn primary_packet_dispatched<R: Real>(
    integrator: &Integrator<'_, R>,
    rays: &[Ray],
    out: &mut [Rgb],
    scratch: &mut PacketScratch<R>,
    counts: &mut RayCounts,
) {
    integrator.primary_packet_portable(rays, out, scratch, counts);
}
