//! Ray–sphere intersection with the numerically stable quadratic of Haines, Günther and
//! Akenine-Möller ("Precision Improvements for Ray/Sphere Intersection", *Ray Tracing Gems* ch. 7):
//! the discriminant from the perpendicular distance of the centre to the ray, the near root as
//! c/q, so neither a small sphere far away nor a large sphere close by loses its digits.

use super::SurfaceHit;
use crate::trace::geom::surface::SurfacePoint;
use crate::trace::precision::{Real, Vector, gamma};
use crate::trace::scene::{MaterialId, Sphere};

/// A sphere in the render's precision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereGeom<R: Real> {
    /// Centre.
    pub center: R::V,
    /// Radius (positive).
    pub radius: R,
    /// Material.
    pub material: MaterialId,
}

impl<R: Real> SphereGeom<R> {
    /// The scene's sphere, rounded to `R`.
    pub fn new(s: &Sphere) -> SphereGeom<R> {
        SphereGeom {
            center: R::V::from_dvec3(s.center),
            radius: R::from_f64(s.radius),
            material: s.material,
        }
    }

    /// The smallest t in `(0, t_max)` at which `origin + t·dir` (unit `dir`) meets the sphere.
    #[inline]
    pub fn intersect(&self, origin: R::V, dir: R::V, t_max: R) -> Option<R> {
        let r = self.radius;
        let f = origin - self.center;
        let b = -f.dot(dir);
        // Perpendicular offset of the centre from the ray's line, and the discriminant as a
        // product.
        let l = (f + b * dir).length();
        let disc = (r - l) * (r + l);
        if disc < R::ZERO {
            return None;
        }
        let fl = f.length();
        let c = (fl - r) * (fl + r);
        let q = b + disc.sqrt().copysign(b);
        if q == R::ZERO {
            // b = 0 and a tangent line: the ray starts at the touching point.
            return None;
        }
        let (t0, t1) = {
            let (a, b) = (c / q, q);
            if a <= b { (a, b) } else { (b, a) }
        };
        if t0 > R::ZERO && t0 < t_max {
            Some(t0)
        } else if t1 > R::ZERO && t1 < t_max {
            Some(t1)
        } else {
            None
        }
    }

    /// Complete the hit at `t`: the point re-projected onto the sphere (pbrt-v4 `Sphere`, so the
    /// error bound does not grow with t), its bound, and the outward normal.
    pub fn complete(&self, origin: R::V, dir: R::V, t: R) -> SurfaceHit<R> {
        let raw = origin + t * dir - self.center;
        let local = raw * (self.radius / raw.length());
        let p = self.center + local;
        let error = (local.abs() + self.center.abs()) * gamma::<R>(5);
        let normal = local / self.radius;
        SurfaceHit {
            t,
            surface: SurfacePoint { p, error, normal },
            shading_normal: normal,
            material: self.material,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn unit_at(center: DVec3, radius: f64) -> SphereGeom<f64> {
        SphereGeom {
            center,
            radius,
            material: 0,
        }
    }

    #[test]
    fn hand_computed_hits() {
        // Sphere r=1 at (0,0,5); ray from the origin along +z: hits at 4 and 6.
        let s = unit_at(DVec3::new(0.0, 0.0, 5.0), 1.0);
        assert_eq!(s.intersect(DVec3::ZERO, DVec3::Z, f64::INFINITY), Some(4.0));
        assert_eq!(s.intersect(DVec3::ZERO, DVec3::Z, 3.9), None);
        // From inside (the centre): the exit at distance 1.
        assert_eq!(s.intersect(s.center, DVec3::Z, f64::INFINITY), Some(1.0));
        // Off-axis by 0.6: half chord 0.8, so t = 5 − 0.8 = 4.2.
        let t = s
            .intersect(DVec3::new(0.6, 0.0, 0.0), DVec3::Z, f64::INFINITY)
            .unwrap();
        assert!((t - 4.2).abs() < 1e-15, "{t}");
        // Behind the ray: no hit.
        assert_eq!(s.intersect(DVec3::ZERO, -DVec3::Z, f64::INFINITY), None);
        // Off by 1.0000001: miss.
        assert_eq!(
            s.intersect(DVec3::new(1.000_000_1, 0.0, 0.0), DVec3::Z, f64::INFINITY),
            None
        );
    }

    /// The textbook quadratic: |f + t·d|² = r² with b = f·d, c = f·f − r², t = −b − √(b² − c).
    /// At distance D, f·f ≈ D² swallows r² − l² (the digits that decide hit or miss) once
    /// D²·ε > 1 − l². Kept here only to show what the stable form fixes.
    fn naive<R: Real>(s: &SphereGeom<R>, o: R::V, d: R::V) -> Option<R> {
        let f = o - s.center;
        let b = f.dot(d);
        let c = f.dot(f) - s.radius * s.radius;
        let disc = b * b - c;
        if disc < R::ZERO {
            return None;
        }
        let t = -b - disc.sqrt();
        (t > R::ZERO).then_some(t)
    }

    /// How a far-sphere case went over many rays: wrong hit/miss answers and the largest
    /// relative error of the hit distance (∞ when a hit was reported as a miss).
    #[derive(Debug)]
    struct FarCase {
        wrong: usize,
        max_rel_error: f64,
    }

    /// A unit sphere at `distance` along many directions; rays pass `offset` radii from its
    /// centre (< 1: must hit, > 1: must miss). The reference distance is computed in `f64` from
    /// the exact values of the rounded inputs: along the ray's line, the centre's projection
    /// minus the half chord, with the perpendicular offset from the two vectors' cross product.
    /// `tilted` = false puts the ray on the z axis, where the reference is exact in `f64` too.
    fn far_case<R: Real>(
        distance: f64,
        offset: f64,
        tilted: bool,
        test: impl Fn(&SphereGeom<R>, R::V, R::V) -> Option<R>,
    ) -> FarCase {
        let mut case = FarCase {
            wrong: 0,
            max_rel_error: 0.0,
        };
        for k in 0..500 {
            let a = k as f64 * 2.399_963;
            let (u, perp) = if tilted {
                let u = DVec3::new(a.cos() * 0.6, a.sin() * 0.6, 1.0).normalize();
                (u, u.any_orthonormal_vector())
            } else {
                (DVec3::Z, DVec3::new(a.cos(), a.sin(), 0.0))
            };
            let dir = R::V::from_dvec3(u);
            let center = R::V::from_dvec3(u * distance);
            let origin = R::V::from_dvec3(perp * offset);
            let s = SphereGeom::<R> {
                center,
                radius: R::ONE,
                material: 0,
            };
            let got = test(&s, origin, dir);
            let (o, d, c) = (origin.to_dvec3(), dir.to_dvec3(), center.to_dvec3());
            let d_len = d.length();
            let f = c - o;
            let l = f.cross(d).length() / d_len;
            let along = f.dot(d) / d_len;
            let hits = l < 1.0;
            let exact = (along - (1.0 - l * l).sqrt()) / d_len;
            match (got, hits) {
                (Some(t), true) => {
                    let err = ((t.to_f64() - exact) / exact).abs();
                    case.max_rel_error = case.max_rel_error.max(err);
                }
                (None, false) => {}
                _ => {
                    case.wrong += 1;
                    case.max_rel_error = f64::INFINITY;
                }
            }
        }
        case
    }

    fn stable<R: Real>(s: &SphereGeom<R>, o: R::V, d: R::V) -> Option<R> {
        s.intersect(o, d, R::INFINITY)
    }

    #[test]
    fn small_sphere_far_away_keeps_its_digits() {
        // (precision, distance, inner/outer offsets, relative error bound), as the issue asks:
        // 0.999/1.001 at 1e3 (f32) and 1e7 (f64), 0.99/1.01 at 1e5 (f32).
        for tilted in [false, true] {
            for (inner, outer, distance) in [(0.999, 1.001, 1e3), (0.99, 1.01, 1e5)] {
                let hit = far_case::<f32>(distance, inner, tilted, stable);
                let miss = far_case::<f32>(distance, outer, tilted, stable);
                eprintln!("f32 {distance:e} tilted={tilted}: {hit:?} {miss:?}");
                assert_eq!((hit.wrong, miss.wrong), (0, 0));
                assert!(hit.max_rel_error < 1e-5, "{hit:?}");
            }
        }
        // f64 at 1e7 on the axis: the reference is exact.
        let hit = far_case::<f64>(1e7, 0.999, false, stable);
        let miss = far_case::<f64>(1e7, 1.001, false, stable);
        eprintln!("f64 1e7: {hit:?} {miss:?}");
        assert_eq!((hit.wrong, miss.wrong), (0, 0));
        assert!(hit.max_rel_error < 1e-12, "{hit:?}");
    }

    #[test]
    fn naive_quadratic_fails_the_same_cases() {
        // Same rays; the textbook form gets hit/miss wrong (or the distance off by far more
        // than the bound) in every one of these cases.
        let naive_f32 = |distance, inner, outer| {
            let hit = far_case::<f32>(distance, inner, true, naive);
            let miss = far_case::<f32>(distance, outer, true, naive);
            eprintln!("naive f32 {distance:e}: {hit:?} {miss:?}");
            hit.wrong + miss.wrong
        };
        assert!(naive_f32(1e3, 0.999, 1.001) > 100);
        assert!(naive_f32(1e5, 0.99, 1.01) > 100);
        let hit = far_case::<f64>(1e7, 0.999, false, naive);
        let miss = far_case::<f64>(1e7, 1.001, false, naive);
        eprintln!("naive f64 1e7: {hit:?} {miss:?}");
        assert!(hit.wrong + miss.wrong > 100);
        assert!(hit.max_rel_error > 1e-12, "{hit:?}");
    }

    #[test]
    fn spawned_rays_do_not_rehit_their_sphere() {
        // Leave the surface outward (must miss) and inward (must hit the far side) from many
        // points, at scales 1e-4 .. 1e4.
        for scale in [1e-4, 1.0, 1e4] {
            let s = unit_at(DVec3::new(3.0, -2.0, 7.0) * scale, scale);
            for k in 0..200 {
                let a = k as f64 * 0.731;
                let b = k as f64 * 0.377;
                let dir_in = -DVec3::new(a.cos() * b.sin(), a.sin() * b.sin(), b.cos());
                let origin = s.center - dir_in * 10.0 * scale;
                let t = s.intersect(origin, dir_in, f64::INFINITY).unwrap();
                let hit = s.complete(origin, dir_in, t);
                let out = hit.surface.normal;
                let o_out = hit.surface.offset_origin(out);
                assert_eq!(s.intersect(o_out, out, f64::INFINITY), None);
                let o_in = hit.surface.offset_origin(-out);
                let t_in = s.intersect(o_in, -out, f64::INFINITY).unwrap();
                assert!((t_in - 2.0 * scale).abs() < 1e-9 * scale, "{t_in}");
            }
        }
    }

    #[test]
    fn tangent_ray_is_consistent() {
        let s = unit_at(DVec3::new(0.0, 0.0, 5.0), 1.0);
        let t = s.intersect(DVec3::new(1.0, 0.0, 0.0), DVec3::Z, f64::INFINITY);
        assert!(t.is_none_or(|t| (t - 5.0).abs() < 1e-7));
    }
}
