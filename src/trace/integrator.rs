//! The recursion of the course's shading model (`../shared/docs/scene-format.md` §5), guided by
//! the [`Plan`]:
//!
//! ```text
//! color(ray, depth) = background                                   if no hit
//!                   = Ka·Ia
//!                     + Σ_lights visible · I_L(p) · (Kd·max(0, N·L) + Ks·max(0, R·V)^ns)
//!                     + Ks · color(mirror ray, depth+1)             if depth < max_depth
//!                     + Kt · color(refracted ray, depth+1)          if depth < max_depth
//! ```
//!
//! Phong (R = L mirrored about N), not Blinn; N faces the incoming ray (triangles are two-sided,
//! sphere insides are seen from inside); hard shadows from every primitive; Snell refraction with
//! η = 1/ior entering and ior leaving (decided by the geometric normal), no Fresnel term, nothing
//! added on total internal reflection. The primary ray is depth 0.
//!
//! Geometry (intersection, hit points, spawned origins) is in the render's precision `R`; the
//! shading arithmetic (lights, Snell, Phong) is in `f64` on the converted normals and
//! directions, so the two precisions differ only where rounding decides what is hit.

use glam::DVec3;

use super::bvh::Bvh;
use super::geom::SurfaceHit;
use super::geom::ray::TraceRay;
use super::light::{Incidence, PreparedLight};
use super::plan::{MaterialPlan, Plan};
use super::real::{Real, Vector};
use super::scene::Rgb;
use super::spawn::SurfacePoint;
use super::stats::RayCounts;

#[path = "integrator_lit.rs"]
mod lit;
#[path = "integrator_packet.rs"]
mod packet;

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
    fn add_secondary(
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

/// Where the shadow ray from `surface` toward a light seen with `inc` starts, its unit
/// direction and its length limit (+∞ toward a directional light).
#[inline(always)]
fn shadow_segment<R: Real>(surface: &SurfacePoint<R>, inc: &Incidence) -> (R::V, R::V, R) {
    match inc.position {
        Some(pos) => surface.ray_to(R::V::from_dvec3(pos)),
        None => {
            let l = R::V::from_dvec3(inc.toward);
            (surface.offset_origin(l), l, R::INFINITY)
        }
    }
}

/// What `light` delivers at `p` and N·L for the unit normal `n`, when it delivers something
/// and faces the surface: then, and only then, a shadow ray is cast.
#[inline(always)]
fn facing_light(light: &PreparedLight, p: DVec3, n: DVec3) -> Option<(Incidence, f64)> {
    let inc = light.incidence(p)?;
    let n_dot_l = n.dot(inc.toward);
    (n_dot_l > 0.0).then_some((inc, n_dot_l))
}

/// A visible light's term I · (Kd·N·L + Ks·(R·V)^ns) for unit normal `n` and unit `v` toward
/// the viewer, with `n_dot_l` > 0 from [`facing_light`].
#[inline(always)]
fn lit_term(m: &MaterialPlan, n: DVec3, v: DVec3, inc: &Incidence, n_dot_l: f64) -> Rgb {
    let l = inc.toward;
    let mut term = m.diffuse.map_or(Rgb::ZERO, |kd| kd * n_dot_l);
    if let Some((ks, ns)) = m.highlight {
        let r = 2.0 * n_dot_l * n - l;
        let r_dot_v = r.dot(v);
        if r_dot_v > 0.0 {
            term += ks * r_dot_v.powf(ns);
        }
    }
    inc.intensity * term
}

/// Snell's law for unit `d` and unit `n` facing against `d`, with η = n_from / n_to; `None` on
/// total internal reflection.
pub fn refract(d: DVec3, n: DVec3, eta: f64) -> Option<DVec3> {
    let cos_i = -d.dot(n);
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    if k < 0.0 {
        return None;
    }
    Some((eta * d + (eta * cos_i - k.sqrt()) * n).normalize())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refraction_follows_snell() {
        // 45° incidence into glass of ior 1.5: sin t = sin 45° / 1.5.
        let d = DVec3::new(1.0, -1.0, 0.0).normalize();
        let t = refract(d, DVec3::Y, 1.0 / 1.5).unwrap();
        let sin_t = t.x;
        assert!((sin_t - (0.5f64.sqrt() / 1.5)).abs() < 1e-15);
        assert!(t.y < 0.0);
        // ior 1: straight through.
        assert!((refract(d, DVec3::Y, 1.0).unwrap() - d).length() < 1e-15);
        // Leaving glass at 45° (critical angle 41.8°): total internal reflection.
        assert_eq!(refract(d, DVec3::Y, 1.5), None);
    }
}
