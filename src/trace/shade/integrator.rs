//! The recursion of the course's shading model (`docs/scene-format.md` §5 "Shading model"), guided
//! by the [`Plan`]:
//!
//! ```text
//! color(ray, depth) = background                                   if no hit
//!                   = Ka·Ia
//!                     + Σ_lights visible, N·L > 0 · I_L(p) · (Kd·N·L + Ks·max(0, R·V)^ns)
//!                     + Ks · color(mirror ray, depth+1)             if depth < max_depth
//!                     + Kt · color(refracted ray, depth+1)          if depth < max_depth
//! ```
//!
//! A light behind the surface (N·L ≤ 0) adds nothing, its highlight included, and casts no
//! shadow ray. Phong (R = L mirrored about N), not Blinn; N faces the incoming ray (triangles are two-sided,
//! sphere insides are seen from inside); hard shadows from every primitive; Snell refraction with
//! η = 1/ior entering and ior leaving (decided by the geometric normal), no Fresnel term, nothing
//! added on total internal reflection. The primary ray is depth 0.
//!
//! Geometry (intersection, hit points, spawned origins) is in the render's precision `R`; the
//! shading arithmetic (lights, Snell, Phong) is in `f64` on the converted normals and
//! directions, so the two precisions differ only where rounding decides what is hit.

use glam::DVec3;

use crate::trace::bvh::Bvh;
use crate::trace::geom::SurfaceHit;
use crate::trace::geom::ray::TraceRay;
use crate::trace::plan::{MaterialPlan, Plan};
use crate::trace::precision::{Real, Vector};
use crate::trace::scene::Rgb;
use crate::trace::shade::light::Incidence;
use crate::trace::shade::terms::{facing_light, lit_term, refract, shadow_segment};
use crate::trace::stats::RayCounts;

/// Traces rays through one scene.
#[derive(Debug, Clone, Copy)]
pub struct Integrator<'a, R: Real> {
    /// The effects to simulate.
    pub plan: &'a Plan,
    /// The geometry.
    pub bvh: &'a Bvh<R>,
}

impl<R: Real> Integrator<'_, R> {
    /// The colour seen along a camera ray (unit `dir`), counting it as primary.
    pub fn primary(&self, origin: DVec3, dir: DVec3, counts: &mut RayCounts) -> Rgb {
        counts.primary += 1;
        self.radiance(dir, R::V::from_dvec3(origin), 0, counts)
    }

    /// The colour along the ray from `origin` (already in `R`: a spawned origin is exact there)
    /// in unit direction `dir_f64`.
    fn radiance(&self, dir_f64: DVec3, origin: R::V, depth: u32, counts: &mut RayCounts) -> Rgb {
        let ray = TraceRay::<R>::new(origin, R::V::from_dvec3(dir_f64));
        let Some(hit) = self
            .bvh
            .closest_hit(&ray, R::INFINITY, &mut counts.traversal)
        else {
            return self.plan.background;
        };
        self.shade(&hit, dir_f64, depth, counts, |_, inc, c| {
            let (o, d, t_max) = shadow_segment(&hit.surface, inc);
            self.bvh
                .any_hit(&TraceRay::new(o, d), t_max, &mut c.traversal)
        })
    }

    /// The hit's material and its shading normal turned to face the incoming unit `d`.
    #[inline(always)]
    fn facing(&self, hit: &SurfaceHit<R>, d: DVec3) -> (&MaterialPlan, DVec3) {
        let m = &self.plan.materials[hit.material as usize];
        let shading = hit.shading_normal.to_dvec3();
        let n = if shading.dot(d) > 0.0 {
            -shading
        } else {
            shading
        };
        (m, n)
    }

    /// The colour leaving `hit` toward the ray that arrived in unit direction `d` at `depth`;
    /// `blocked(light index, incidence, counts)` answers the shadow rays.
    fn shade(
        &self,
        hit: &SurfaceHit<R>,
        d: DVec3,
        depth: u32,
        counts: &mut RayCounts,
        blocked: impl FnMut(usize, &Incidence, &mut RayCounts) -> bool,
    ) -> Rgb {
        let (m, n) = self.facing(hit, d);
        let mut color = m.ambient.unwrap_or(Rgb::ZERO);
        if m.lit {
            color += self.direct(hit, m, n, -d, counts, blocked);
        }
        self.add_secondary(&mut color, hit, m, n, d, depth, counts);
        color
    }

    /// Add to `color` what the mirror and refracted rays from `hit` bring (when `depth` is
    /// below the plan's limit and the material asks for them), in that order: the last terms
    /// of [`Integrator::shade`], shared with the packet path so both sum in the same order.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn add_secondary(
        &self,
        color: &mut Rgb,
        hit: &SurfaceHit<R>,
        m: &MaterialPlan,
        n: DVec3,
        d: DVec3,
        depth: u32,
        counts: &mut RayCounts,
    ) {
        if depth >= self.plan.max_depth {
            return;
        }
        if let Some(ks) = m.reflect {
            let r = d - 2.0 * d.dot(n) * n;
            counts.reflection += 1;
            let origin = hit.surface.offset_origin(R::V::from_dvec3(r));
            *color += ks * self.radiance(r, origin, depth + 1, counts);
        }
        if let Some((kt, ior)) = m.refract {
            let entering = d.dot(hit.surface.normal.to_dvec3()) < 0.0;
            let eta = if entering { 1.0 / ior } else { ior };
            if let Some(t) = refract(d, n, eta) {
                counts.refraction += 1;
                let origin = hit.surface.offset_origin(R::V::from_dvec3(t));
                *color += kt * self.radiance(t, origin, depth + 1, counts);
            }
        }
    }

    /// Σ over lights of visible · I · (Kd·N·L + Ks·(R·V)^ns), casting a shadow ray (asking
    /// `blocked`) only toward lights that deliver something and face the surface.
    fn direct(
        &self,
        hit: &SurfaceHit<R>,
        m: &MaterialPlan,
        n: DVec3,
        v: DVec3,
        counts: &mut RayCounts,
        mut blocked: impl FnMut(usize, &Incidence, &mut RayCounts) -> bool,
    ) -> Rgb {
        let mut sum = Rgb::ZERO;
        let p = hit.surface.p.to_dvec3();
        for (j, light) in self.plan.lights.iter().enumerate() {
            let Some((inc, n_dot_l)) = facing_light(light, p, n) else {
                continue;
            };
            counts.shadow += 1;
            if blocked(j, &inc, counts) {
                continue;
            }
            sum += lit_term(m, n, v, &inc, n_dot_l);
        }
        sum
    }
}
