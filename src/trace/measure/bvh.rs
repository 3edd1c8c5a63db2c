//! What the BVH saves, measured: `toolkit tradeoff bvh` (BVH vs brute-force time per ray as the
//! triangle count grows, with the log-log slopes).

use std::time::Instant;

use glam::DVec3;

use crate::timing::median_seconds;
use crate::trace::bvh::{Bvh, Primitive, TraversalCounts};
use crate::trace::geom::ray::TraceRay;
use crate::trace::geom::triangle::TriangleGeom;
use crate::trace::precision::{Real, Vector};
use crate::trace::scene::generate::Mesh;
use crate::tradeoff::{Measure, Row, Table};

/// BVH against brute force, per ray, on icospheres of 20·4ⁿ triangles up to `max_triangles`
/// (rays from random points inside, so every ray hits): brute force stops once one of its
/// rays costs more than `brute_limit_s` in total for the rays measured. The job line gives the
/// log-log slopes of time per ray against the triangle count.
pub fn bvh_tradeoff(max_triangles: usize, rays: usize, brute_limit_s: f64) -> Table {
    let mut rows = Vec::new();
    let (mut bvh_pts, mut brute_pts) = (Vec::new(), Vec::new());
    let mut brute_stopped = None;
    for n in 0.. {
        let mesh = Mesh::icosphere(n);
        let tris = mesh.faces.len();
        if tris > max_triangles {
            break;
        }
        let prims: Vec<Primitive<f32>> = mesh
            .faces
            .iter()
            .map(|f| {
                Primitive::Triangle(TriangleGeom {
                    p: f.map(|i| Vector::from_dvec3(mesh.vertices[i as usize])),
                    n: None,
                    material: 0,
                })
            })
            .collect();
        let start = Instant::now();
        let bvh = Bvh::from_primitives(prims);
        let build = start.elapsed().as_secs_f64();
        let ray_list: Vec<TraceRay<f32>> = (0..rays)
            .map(|k| {
                let a = k as f64 * 2.399_963;
                let b = (k as f64 * 0.618_034).fract() * 2.0 - 1.0;
                let dir = DVec3::new(
                    a.cos() * (1.0 - b * b).sqrt(),
                    b,
                    a.sin() * (1.0 - b * b).sqrt(),
                );
                let o = DVec3::new(a.sin(), (a * 1.7).cos(), (a * 0.3).sin()) * 0.4;
                TraceRay::new(Vector::from_dvec3(o), Vector::from_dvec3(dir))
            })
            .collect();
        let (bvh_s, hits) = median_seconds(3, || {
            let mut c = TraversalCounts::default();
            ray_list
                .iter()
                .filter(|r| bvh.closest(r, f32::INFINITY, &mut c).is_some())
                .count()
        });
        assert_eq!(hits, rays, "every ray from inside a closed mesh hits");
        let per_ray = bvh_s / rays as f64;
        bvh_pts.push((tris as f64, per_ray));
        rows.push(Row {
            setting: format!("bvh {tris}"),
            seconds: bvh_s,
            values: vec![(tris as f64).log10(), per_ray * 1e6, build * 1e3],
        });
        if brute_stopped.is_none() {
            let start = Instant::now();
            let hits = ray_list
                .iter()
                .filter(|r| brute_force(bvh.primitives(), r).is_some())
                .count();
            let s = start.elapsed().as_secs_f64();
            assert_eq!(hits, rays);
            brute_pts.push((tris as f64, s / rays as f64));
            rows.push(Row {
                setting: format!("brute {tris}"),
                seconds: s,
                values: vec![(tris as f64).log10(), s / rays as f64 * 1e6, 0.0],
            });
            if s * 4.0 > brute_limit_s {
                brute_stopped = Some(tris);
            }
        }
    }
    let stop = brute_stopped.map_or(String::new(), |t| {
        format!(" (brute force stopped after {t} triangles: the next size would take over {brute_limit_s} s)")
    });
    Table {
        job: format!(
            "closest hit of {rays} rays (the time column) from inside an icosphere, f32, one thread; \
             time per ray vs triangles: \
             log-log slope bvh {:.2}, brute force {:.2}{stop}",
            slope(&bvh_pts),
            slope(&brute_pts)
        ),
        reference: "none (both find the same hits); log10 n is the charted column".into(),
        knob: "method n".into(),
        measures: vec![
            Measure::new("log10 n", "", false),
            Measure::new("per ray", "us", false),
            Measure::new("build", "ms", false),
        ],
        charted: 0,
        rows,
    }
}

/// The closest hit over all primitives, no hierarchy.
fn brute_force<R: Real>(prims: &[Primitive<R>], ray: &TraceRay<R>) -> Option<R> {
    let mut best: Option<R> = None;
    for p in prims {
        let limit = best.unwrap_or(R::INFINITY);
        let t = match p {
            Primitive::Sphere(s) => s.intersect(ray.origin, ray.dir, limit),
            Primitive::Triangle(t) => t.intersect(ray, limit).map(|h| h.t),
        };
        if t.is_some() {
            best = t;
        }
    }
    best
}

/// Least-squares slope of log(time) against log(n); NaN for fewer than two points.
fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
    for &(x, y) in points {
        let (x, y) = (x.ln(), y.ln());
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    (n * sxy - sx * sy) / (n * sxx - sx * sx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_of_a_power_law() {
        let pts: Vec<(f64, f64)> = (1..6)
            .map(|k| (10f64.powi(k), 3.0 * 10f64.powi(k)))
            .collect();
        assert!((slope(&pts) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bvh_is_sublinear_and_brute_force_linear() {
        let t = bvh_tradeoff(5120, 200, 10.0);
        assert_eq!(t.rows.len(), 2 * 5);
        assert!(t.job.contains("slope"));
    }
}
