//! The per-point terms of the shading model that the single-ray and packet paths share (shadow
//! segments, facing lights, the Phong lit term, Snell's law), so both compute them alike.

use glam::DVec3;

use crate::trace::geom::surface::SurfacePoint;
use crate::trace::plan::MaterialPlan;
use crate::trace::precision::{Real, Vector};
use crate::trace::scene::Rgb;
use crate::trace::shade::light::{Incidence, PreparedLight};

/// Where the shadow ray from `surface` toward a light seen with `inc` starts, its unit
/// direction and its length limit (+∞ toward a directional light).
#[inline(always)]
pub(crate) fn shadow_segment<R: Real>(
    surface: &SurfacePoint<R>,
    inc: &Incidence,
) -> (R::V, R::V, R) {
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
pub(crate) fn facing_light(light: &PreparedLight, p: DVec3, n: DVec3) -> Option<(Incidence, f64)> {
    let inc = light.incidence(p)?;
    let n_dot_l = n.dot(inc.toward);
    (n_dot_l > 0.0).then_some((inc, n_dot_l))
}

/// A visible light's term I · (Kd·N·L + Ks·(R·V)^ns) for unit normal `n` and unit `v` toward
/// the viewer, with `n_dot_l` > 0 from [`facing_light`].
#[inline(always)]
pub(crate) fn lit_term(m: &MaterialPlan, n: DVec3, v: DVec3, inc: &Incidence, n_dot_l: f64) -> Rgb {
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
