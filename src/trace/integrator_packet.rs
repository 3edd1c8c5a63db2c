//! The integrator's packet (wavefront) path for camera rays: up to [`PACKET`] coherent camera
//! rays are traced as one packet, then every hit is shaded in passes over the lanes instead of
//! one sample at a time through the recursion.
//!
//! Why passes: shading a camera hit needs its shadow rays' answers, and those are cheapest as
//! one packet per light (rays to one light start close together and converge or run parallel).
//! So the packet's hits are completed together (lanes last, [`PacketHits`]); then, light by
//! light, each lit lane works out what the light would add (before its shadow answer is known,
//! which only costs work on lanes found blocked) and where its shadow ray starts, the light's
//! shadow rays are cast as one packet with every lane in its place (a lane that casts none has
//! limit −∞), and the unblocked terms are added. Toward a directional light every shadow ray has
//! the same direction, so the origins are offset lane-wise and the packet is prepared once
//! ([`RayPacket::parallel`]). Mirror and refracted rays, which diverge, are traced one by one
//! afterwards by the same [`Integrator::add_secondary`] as the recursion.
//!
//! The arithmetic is the recursion's, term by term and in the same order (the ambient term,
//! then the lights' terms summed in light order, then mirror, then refraction), through the
//! shared [`facing_light`], [`lit_term`] and [`shadow_segment`] (or their lane-wise twins,
//! tested bit for bit against them), so a pixel's bits and every ray count are those of
//! [`Integrator::primary`] (tested in `render_tests.rs`).

use glam::DVec3;

use super::{Integrator, facing_light, lit_term, shadow_segment};
use crate::project::RayRows;
use crate::trace::bvh::{PACKET, PacketHits, RayPacket};
use crate::trace::lanes::{self, Rows, lanes_of};
use crate::trace::light::{Incidence, PreparedLight};
use crate::trace::real::{Real, Vector};
use crate::trace::scene::Rgb;
use crate::trace::spawn::offset_origins;
use crate::trace::stats::RayCounts;

/// A packet's shadow rays toward one light, in the lanes of the camera rays they serve: the
/// lanes that cast one, each lane's limit (−∞ where none is cast) and the term it adds when
/// its ray is not blocked.
struct ShadowRays<R: Real> {
    cast: u32,
    t_max: [R; PACKET],
    terms: [Rgb; PACKET],
}

impl<R: Real> ShadowRays<R> {
    fn none() -> Self {
        ShadowRays {
            cast: 0,
            t_max: [R::NEG_INFINITY; PACKET],
            terms: [Rgb::ZERO; PACKET],
        }
    }

    /// Lane `l` casts a ray up to `t_max` and adds `term` when it is not blocked.
    #[inline(always)]
    fn cast(&mut self, l: usize, t_max: R, term: Rgb) {
        self.cast |= 1 << l;
        self.t_max[l] = t_max;
        self.terms[l] = term;
    }
}

impl<R: Real> Integrator<'_, R> {
    /// [`Integrator::primary`] for the first `len` lanes of `rays` (coherent camera rays) at
    /// once, colour `l` into `out[l]`: the same colours and ray counts. Inlined into its
    /// caller, which the renderer compiles for AVX-512 and AVX2 (`render.rs`), so the passes
    /// over the lanes are vectorised there.
    #[inline(always)]
    pub fn primary_packet(
        &self,
        rays: &RayRows<PACKET>,
        len: usize,
        out: &mut [Rgb],
        counts: &mut RayCounts,
    ) {
        counts.primary += len as u64;
        let dir = &rays.dir;
        let trace = RayPacket::new(&lanes::from_f64(&rays.origin), &lanes::from_f64(dir), len);
        let hits = self
            .bvh
            .closest_hit_packet(&trace, R::INFINITY, &mut counts.traversal);
        let n = facing_normals(&hits.surface.shading, dir);
        // Background or ambient terms; the lit lanes.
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
        // Light by light, the lit lanes' terms where their shadow rays are not blocked.
        let mut sums = [Rgb::ZERO; PACKET];
        if lit != 0 {
            for light in &self.plan.lights {
                self.add_light(light, &hits, &n, dir, lit, len, &mut sums, counts);
            }
        }
        // The direct sums, then the secondary rays one by one.
        for l in lanes_of(hits.mask) {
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

    /// Add to `sums` what `light` brings to the `lit` lanes of a packet whose hits are `hits`,
    /// with facing normals `n` and camera directions `dir`: each lane's term where the light
    /// faces it and its shadow ray is not blocked.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn add_light(
        &self,
        light: &PreparedLight,
        hits: &PacketHits<R>,
        n: &Rows<f64, PACKET>,
        dir: &Rows<f64, PACKET>,
        lit: u32,
        len: usize,
        sums: &mut [Rgb; PACKET],
        counts: &mut RayCounts,
    ) {
        let materials = &self.plan.materials;
        let term = |l: usize, inc: &Incidence, n_dot_l: f64| {
            let m = &materials[hits.material[l] as usize];
            lit_term(m, lanes::lane(n, l), -lanes::lane(dir, l), inc, n_dot_l)
        };
        let mut shadow = ShadowRays::none();
        let rays = if light.is_uniform() {
            // The same incidence everywhere: the origins offset lane-wise, one direction.
            let Some(inc) = light.incidence(DVec3::ZERO) else {
                return;
            };
            let toward = R::V::from_dvec3(inc.toward);
            let origins = offset_origins(&hits.surface, &splat(toward));
            let n_dot_l = lanes::dot(n, &splat(inc.toward));
            for l in lanes_of(lit) {
                if n_dot_l[l] > 0.0 {
                    shadow.cast(l, R::INFINITY, term(l, &inc, n_dot_l[l]));
                }
            }
            if shadow.cast == 0 {
                return;
            }
            RayPacket::parallel(&origins, toward, len)
        } else {
            let p = lanes::to_f64(&hits.surface.p);
            let zero = [[R::ZERO; PACKET]; 3];
            let (mut origin, mut to) = (zero, zero);
            for l in lanes_of(lit) {
                let Some((inc, n_dot_l)) =
                    facing_light(light, lanes::lane(&p, l), lanes::lane(n, l))
                else {
                    continue;
                };
                let (o, d, t_max) = shadow_segment(&hits.surface.point(l), &inc);
                lanes::set_lane(&mut origin, l, o);
                lanes::set_lane(&mut to, l, d);
                shadow.cast(l, t_max, term(l, &inc, n_dot_l));
            }
            if shadow.cast == 0 {
                return;
            }
            RayPacket::new(&origin, &to, len)
        };
        counts.shadow += u64::from(shadow.cast.count_ones());
        let blocked = self
            .bvh
            .any_hit_packet(&rays, &shadow.t_max[..len], &mut counts.traversal);
        for l in lanes_of(shadow.cast) {
            if !blocked[l] {
                sums[l] += shadow.terms[l];
            }
        }
    }
}

/// `v` in every lane.
#[inline(always)]
fn splat<R: Real>(v: R::V) -> Rows<R, PACKET> {
    let [x, y, z] = v.to_array();
    [[x; PACKET], [y; PACKET], [z; PACKET]]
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
