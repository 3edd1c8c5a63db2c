//! The integrator's packet (wavefront) path for camera rays: up to [`PACKET`] coherent camera
//! rays are traced as one packet, then every hit is shaded in passes over the lanes instead of
//! one sample at a time through the recursion.
//!
//! Why passes: shading a camera hit needs its shadow rays' answers, and those are cheapest as
//! one packet per light (rays to one light start close together and converge or run parallel).
//! So the packet's hits are completed together (lanes last, [`PacketHits`]); then, light by
//! light, each lit lane works out whether the light faces it and where its shadow ray starts,
//! the light's shadow rays are cast as one packet with every lane in its place (a lane that
//! casts none has limit −∞), and the unblocked lanes' Phong terms are worked out a row at a
//! time and added (`lit_lanes.rs`). Toward a directional light every shadow ray has the
//! same direction, so the origins are offset lane-wise and the packet is prepared once
//! ([`RayPacket::parallel`]). Mirror and refracted rays, which diverge, are traced one by one
//! afterwards by the same [`Integrator::add_secondary`] as the recursion.
//!
//! The arithmetic is the recursion's, term by term and in the same order (the ambient term,
//! then the lights' terms summed in light order, then mirror, then refraction), through the
//! shared [`facing_light`] and [`shadow_segment`] or lane-wise twins of them and of
//! `lit_term`, tested bit for bit against them, so a pixel's bits and every ray count are
//! those of [`Integrator::primary`] (tested in `render/tests.rs`).

use glam::DVec3;

use crate::project::RayRows;
use crate::trace::bvh::{PACKET, PacketHits, RayPacket};
use crate::trace::geom::offset::offset_origins;
use crate::trace::lanes::{self, Rows, lanes_of};
use crate::trace::precision::{Real, Vector};
use crate::trace::scene::Rgb;
use crate::trace::shade::integrator::Integrator;
use crate::trace::shade::light::PreparedLight;
use crate::trace::shade::lit_lanes::{IncidentRows, MaterialRows, add_lit_terms};
use crate::trace::shade::terms::{facing_light, shadow_segment};
use crate::trace::stats::RayCounts;

impl<R: Real> Integrator<'_, R> {
    /// [`Integrator::primary`] for the first `len` lanes of `rays` (coherent camera rays) at
    /// once, colour `l` into `out[l]`: the same colours and ray counts. Inlined into its
    /// caller, which the renderer compiles for AVX-512 and AVX2 (`render/mod.rs`), so the passes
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
        if hits.mask == 0 {
            // Every ray sees the background (a block beside the scene): nothing to shade.
            out[..len].fill(self.plan.background);
            return;
        }
        let n = facing_normals(&hits.surface.shading, dir);
        // Background or ambient terms; the lit lanes.
        let materials = &self.plan.materials;
        // Branch-free over the lanes (a missing lane reads material 0 and drops it), since
        // whether a lane hit is as unpredictable as the scene's silhouettes.
        let mut lit = 0u32;
        for (l, out) in out.iter_mut().enumerate().take(len) {
            let hit = hits.mask >> l & 1 != 0;
            let m = &materials[if hit { hits.material[l] as usize } else { 0 }];
            let ambient = m.ambient.unwrap_or(Rgb::ZERO);
            *out = if hit { ambient } else { self.plan.background };
            lit |= u32::from(hit & m.lit) << l;
        }
        // Light by light, the lit lanes' terms where their shadow rays are not blocked; then
        // the secondary rays one by one.
        if lit != 0 {
            let m = MaterialRows::new(materials, &hits.material, lit);
            let mut v = *dir;
            for row in &mut v {
                for c in row {
                    *c = -*c;
                }
            }
            let mut sums = [[0.0; PACKET]; 3];
            for light in &self.plan.lights {
                self.add_light(light, &hits, &m, &n, &v, lit, len, &mut sums, counts);
            }
            for l in lanes_of(lit) {
                out[l] += lanes::lane(&sums, l);
            }
        }
        if self.plan.max_depth > 0 {
            for l in lanes_of(hits.mask) {
                let hit = hits.get(l).expect("a lane of the mask has a hit");
                let material = &materials[hit.material as usize];
                let (nl, d) = (lanes::lane(&n, l), lanes::lane(dir, l));
                self.add_secondary(&mut out[l], &hit, material, nl, d, 0, counts);
            }
        }
    }

    /// Add to `sums` what `light` brings to the `lit` lanes of a packet whose hits are `hits`,
    /// with materials `m`, facing normals `n` and directions toward the viewer `v`: each lane's
    /// term where the light faces it and its shadow ray is not blocked. The terms are worked
    /// out after the shadow rays, so a blocked lane costs none.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn add_light(
        &self,
        light: &PreparedLight,
        hits: &PacketHits<R>,
        m: &MaterialRows,
        n: &Rows<f64, PACKET>,
        v: &Rows<f64, PACKET>,
        lit: u32,
        len: usize,
        sums: &mut Rows<f64, PACKET>,
        counts: &mut RayCounts,
    ) {
        // The lanes that cast a shadow ray (the light delivers something and faces them), and
        // each lane's limit (−∞: not cast).
        let mut cast = 0u32;
        let mut t_max = [R::NEG_INFINITY; PACKET];
        // Each branch builds its incidence rows whole (the uniform one from splats, with
        // nothing cleared first).
        let (rays, inc) = if light.is_uniform() {
            // The same incidence everywhere: the origins offset lane-wise, one direction.
            let Some(i) = light.incidence(DVec3::ZERO) else {
                return;
            };
            let toward = lanes::splat::<f64, PACKET>(i.toward);
            let inc = IncidentRows {
                n_dot_l: lanes::dot(n, &toward),
                toward,
                intensity: lanes::splat::<f64, PACKET>(i.intensity),
            };
            for (l, t_max) in t_max.iter_mut().enumerate() {
                let on = lit >> l & 1 != 0 && inc.n_dot_l[l] > 0.0;
                cast |= u32::from(on) << l;
                *t_max = if on { R::INFINITY } else { R::NEG_INFINITY };
            }
            if cast == 0 {
                return;
            }
            let toward = R::V::from_dvec3(i.toward);
            let origins = offset_origins(&hits.surface, &lanes::splat(toward));
            (RayPacket::parallel(&origins, toward, len), inc)
        } else {
            let mut inc = IncidentRows {
                toward: [[0.0; PACKET]; 3],
                intensity: [[0.0; PACKET]; 3],
                n_dot_l: [0.0; PACKET],
            };
            let p = lanes::to_f64(&hits.surface.p);
            let zero = [[R::ZERO; PACKET]; 3];
            let (mut origin, mut to) = (zero, zero);
            for l in lanes_of(lit) {
                let Some((i, n_dot_l)) = facing_light(light, lanes::lane(&p, l), lanes::lane(n, l))
                else {
                    continue;
                };
                let (o, d, limit) = shadow_segment(&hits.surface.point(l), &i);
                lanes::set_lane(&mut origin, l, o);
                lanes::set_lane(&mut to, l, d);
                cast |= 1 << l;
                t_max[l] = limit;
                lanes::set_lane(&mut inc.toward, l, i.toward);
                lanes::set_lane(&mut inc.intensity, l, i.intensity);
                inc.n_dot_l[l] = n_dot_l;
            }
            if cast == 0 {
                return;
            }
            (RayPacket::new(&origin, &to, len), inc)
        };
        counts.shadow += u64::from(cast.count_ones());
        let blocked = self
            .bvh
            .any_hit_packet(&rays, &t_max[..len], &mut counts.traversal);
        let mut visible = cast;
        for (l, &b) in blocked.iter().enumerate() {
            visible &= !(u32::from(b) << l);
        }
        add_lit_terms(m, n, v, &inc, visible, sums);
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
