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
use glam::DVec3;

use super::{Integrator, facing_light, lit_term, shadow_segment};
use crate::project::RayRows;
use crate::trace::bvh::{PACKET, RayPacket};
use crate::trace::lanes::{self, Rows};
use crate::trace::real::{Real, Vector};
use crate::trace::scene::Rgb;
use crate::trace::spawn::offset_origins;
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
    /// [`Integrator::primary`] for the first `len` lanes of `rays` (coherent camera rays) at
    /// once, colour `l` into `out[l]`: the same colours and ray counts. Inlined into its caller, which the
    /// renderer compiles for AVX-512 and AVX2 (`render.rs`), so the passes over the lanes
    /// are vectorised there.
    #[inline(always)]
    pub fn primary_packet(
        &self,
        rays: &RayRows<PACKET>,
        len: usize,
        out: &mut [Rgb],
        scratch: &mut PacketScratch<R>,
        counts: &mut RayCounts,
    ) {
        counts.primary += len as u64;
        let dir = &rays.dir;
        let trace = RayPacket::new(&lanes::from_f64(&rays.origin), &lanes::from_f64(dir), len);
        let hits = self
            .bvh
            .closest_hit_packet(&trace, R::INFINITY, &mut counts.traversal);
        let n = facing_normals(&hits.surface.shading, dir);
        // Pass 1: background or ambient terms; the lit lanes.
        let materials = &self.plan.materials;
        let mut lit = 0u32;
        for (l, out) in out.iter_mut().enumerate().take(len) {
            if hits.mask >> l & 1 == 0 {
                *out = self.plan.background;
                continue;
            }
            let m = &materials[hits.material[l] as usize];
            *out = m.ambient.unwrap_or(Rgb::ZERO);
            lit |= u32::from(m.lit) << l;
        }
        // Per light, the lit lanes' terms and shadow rays.
        let lights = &self.plan.lights;
        let shadow = &mut scratch.shadow;
        shadow.resize_with(lights.len(), ShadowPacket::default);
        let p = lanes::to_f64(&hits.surface.p);
        for (light, packet) in lights.iter().zip(shadow.iter_mut()) {
            packet.clear();
            let uniform = if light.is_uniform() {
                // One incidence for every lane, and every shadow ray's origin at once.
                let Some(inc) = light.incidence(DVec3::ZERO) else {
                    continue;
                };
                let toward = R::V::from_dvec3(inc.toward).to_array();
                let w = [
                    [toward[0]; PACKET],
                    [toward[1]; PACKET],
                    [toward[2]; PACKET],
                ];
                let origins = offset_origins(&hits.surface, &w);
                let n_dot_l = lanes::dot(
                    &n,
                    &[
                        [inc.toward.x; PACKET],
                        [inc.toward.y; PACKET],
                        [inc.toward.z; PACKET],
                    ],
                );
                Some((inc, origins, n_dot_l))
            } else {
                None
            };
            let mut m = lit;
            while m != 0 {
                let l = m.trailing_zeros() as usize;
                m &= m - 1;
                let material = &materials[hits.material[l] as usize];
                let (nl, v) = (lanes::lane(&n, l), -lanes::lane(dir, l));
                match &uniform {
                    Some((inc, origins, n_dot_l)) => {
                        if n_dot_l[l] > 0.0 {
                            let ray = (
                                lanes::lane(origins, l),
                                R::V::from_dvec3(inc.toward),
                                R::INFINITY,
                            );
                            packet.push(l, ray, lit_term(material, nl, v, inc, n_dot_l[l]));
                        }
                    }
                    None => {
                        let Some((inc, n_dot_l)) = facing_light(light, lanes::lane(&p, l), nl)
                        else {
                            continue;
                        };
                        let ray = shadow_segment(&hits.surface.point(l), &inc);
                        packet.push(l, ray, lit_term(material, nl, v, &inc, n_dot_l));
                    }
                }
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
        let mut m = hits.mask;
        while m != 0 {
            let l = m.trailing_zeros() as usize;
            m &= m - 1;
            if lit >> l & 1 != 0 {
                out[l] += sums[l];
            }
            if self.plan.max_depth > 0 {
                let hit = hits.get(l).expect("a lane of the mask has a hit");
                let material = &materials[hit.material as usize];
                let (nl, d) = (lanes::lane(&n, l), lanes::lane(dir, l));
                self.add_secondary(&mut out[l], &hit, material, nl, d, 0, counts);
            }
        }
    }
}

/// Per lane, the shading normal `shading` turned to face against the unit direction `d`, as
/// [`Integrator::facing`] turns it.
#[inline(always)]
fn facing_normals<R: Real>(shading: &Rows<R, PACKET>, d: &Rows<f64, PACKET>) -> Rows<f64, PACKET> {
    let mut n = lanes::to_f64(shading);
    let toward = lanes::dot(&n, d);
    for row in &mut n {
        for (c, &t) in row.iter_mut().zip(&toward) {
            if t > 0.0 {
                *c = -*c;
            }
        }
    }
    n
}
