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

use glam::DVec3;

use super::bvh::Bvh;
use super::geom::SurfaceHit;
use super::geom::ray::TraceRay;
use super::plan::{MaterialPlan, Plan};
use super::scene::Rgb;
use super::stats::RayCounts;

/// Traces rays through one scene.
#[derive(Debug, Clone, Copy)]
pub struct Integrator<'a> {
    /// The effects to simulate.
    pub plan: &'a Plan,
    /// The geometry.
    pub bvh: &'a Bvh,
}

impl Integrator<'_> {
    /// The colour seen along a camera ray (unit `dir`), counting it as primary.
    pub fn primary(&self, origin: DVec3, dir: DVec3, counts: &mut RayCounts) -> Rgb {
        counts.primary += 1;
        self.radiance(&TraceRay::new(origin, dir), 0, counts)
    }

    fn radiance(&self, ray: &TraceRay, depth: u32, counts: &mut RayCounts) -> Rgb {
        let Some(hit) = self
            .bvh
            .closest_hit(ray, f64::INFINITY, &mut counts.traversal)
        else {
            return self.plan.background;
        };
        let m = &self.plan.materials[hit.material as usize];
        // N faces the incoming ray.
        let n = if hit.shading_normal.dot(ray.dir) > 0.0 {
            -hit.shading_normal
        } else {
            hit.shading_normal
        };
        let mut color = m.ambient.unwrap_or(Rgb::ZERO);
        if m.lit {
            color += self.direct(&hit, m, n, -ray.dir, counts);
        }
        if depth < self.plan.max_depth {
            if let Some(ks) = m.reflect {
                let r = ray.dir - 2.0 * ray.dir.dot(n) * n;
                counts.reflection += 1;
                let origin = hit.surface.offset_origin(r);
                color += ks * self.radiance(&TraceRay::new(origin, r), depth + 1, counts);
            }
            if let Some((kt, ior)) = m.refract {
                let entering = ray.dir.dot(hit.surface.normal) < 0.0;
                let eta = if entering { 1.0 / ior } else { ior };
                if let Some(t) = refract(ray.dir, n, eta) {
                    counts.refraction += 1;
                    let origin = hit.surface.offset_origin(t);
                    color += kt * self.radiance(&TraceRay::new(origin, t), depth + 1, counts);
                }
            }
        }
        color
    }

    /// Σ over lights of visible · I · (Kd·N·L + Ks·(R·V)^ns), casting a shadow ray only toward
    /// lights that deliver something and face the surface.
    fn direct(
        &self,
        hit: &SurfaceHit,
        m: &MaterialPlan,
        n: DVec3,
        v: DVec3,
        counts: &mut RayCounts,
    ) -> Rgb {
        let mut sum = Rgb::ZERO;
        let p = hit.surface.p;
        for light in &self.plan.lights {
            let Some(inc) = light.incidence(p) else {
                continue;
            };
            let l = inc.toward;
            let n_dot_l = n.dot(l);
            if n_dot_l <= 0.0 {
                continue;
            }
            counts.shadow += 1;
            let blocked = match inc.position {
                Some(pos) => {
                    let (o, d, t_max) = hit.surface.ray_to(pos);
                    self.bvh
                        .any_hit(&TraceRay::new(o, d), t_max, &mut counts.traversal)
                }
                None => {
                    let o = hit.surface.offset_origin(l);
                    self.bvh
                        .any_hit(&TraceRay::new(o, l), f64::INFINITY, &mut counts.traversal)
                }
            };
            if blocked {
                continue;
            }
            let mut term = m.diffuse.map_or(Rgb::ZERO, |kd| kd * n_dot_l);
            if let Some((ks, ns)) = m.highlight {
                let r = 2.0 * n_dot_l * n - l;
                let r_dot_v = r.dot(v);
                if r_dot_v > 0.0 {
                    term += ks * r_dot_v.powf(ns);
                }
            }
            sum += inc.intensity * term;
        }
        sum
    }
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
