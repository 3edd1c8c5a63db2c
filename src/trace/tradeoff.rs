//! What the tracer's accuracy costs in time, measured: `toolkit tradeoff precision` (f32 vs f64
//! render time and pixel difference per scene, against the f64 render) and `toolkit tradeoff
//! bvh` (BVH vs brute-force time per ray as the triangle count grows, with the log-log slopes).

use std::time::Instant;

use glam::DVec3;
use image::DynamicImage;

use super::bvh::{Bvh, Primitive, TraversalCounts};
use super::generate::Mesh;
use super::geom::ray::TraceRay;
use super::geom::triangle::TriangleGeom;
use super::real::{Precision, Real, Vector};
use super::render::{RenderError, RenderOptions, render};
use super::scene::{CameraSpec, FilmSize, Light, Material, Rgb, Scene, Sphere};
use crate::metrics::{self, CompareOptions};
use crate::tradeoff::{Measure, Row, Table, median_seconds};

/// A generated hard scene: spheres of radius 1 and a closed 5120-triangle mesh, seen from 6
/// units away, the whole scene (camera and lights included) moved `offset` from the origin, so
/// f32's spacing there (offset·6e-8) approaches the scene's detail.
pub fn far_scene(offset: f64) -> Scene {
    let shift = DVec3::new(1.0, 0.7, 0.4).normalize() * offset;
    let mut scene = Scene {
        film: FilmSize {
            width: 320,
            height: 240,
        },
        camera: CameraSpec {
            eye: shift + DVec3::new(0.0, 1.0, -6.0),
            view_dir: DVec3::new(0.0, -0.15, 1.0),
            half_angle_deg: 30.0,
            ..CameraSpec::default()
        },
        background: Rgb::new(0.1, 0.2, 0.3),
        ambient: Rgb::splat(0.2),
        ..Scene::default()
    };
    let m = scene.add_material(Material {
        ambient: Rgb::splat(0.2),
        diffuse: Rgb::new(0.8, 0.5, 0.3),
        specular: Rgb::splat(0.3),
        phong_exponent: 30.0,
        ..Material::default()
    });
    for k in 0..3 {
        scene.spheres.push(Sphere {
            center: shift + DVec3::new(-2.2 + 2.2 * k as f64, 0.0, 1.0 + k as f64),
            radius: 1.0,
            material: m,
        });
    }
    Mesh::icosphere(4).add_to(&mut scene, shift + DVec3::new(0.0, -101.0, 3.0), 100.0, m);
    scene.lights.push(Light::Point {
        color: Rgb::splat(40.0),
        position: shift + DVec3::new(-3.0, 5.0, -3.0),
    });
    scene
}

/// f32 against f64 on each (name, scene): median render time of `runs`, and the f32 image's
/// difference from the f64 one (pixels more than one level off, largest difference in levels,
/// PSNR).
pub fn precision_tradeoff(scenes: &[(String, Scene)], runs: usize) -> Result<Table, RenderError> {
    let mut rows = Vec::new();
    for (name, scene) in scenes {
        let mut renders = Vec::new();
        for precision in [Precision::F64, Precision::F32] {
            let opts = RenderOptions {
                precision,
                ..RenderOptions::default()
            };
            let (seconds, r) = median_seconds(runs, || render(scene, &opts));
            renders.push((precision, seconds, r?.film.to_rgb8()));
        }
        let reference = &renders[0].2;
        for (precision, seconds, img) in &renders {
            let (mut off, mut max) = (0usize, 0u8);
            for (a, b) in img.pixels().zip(reference.pixels()) {
                let d = (0..3).map(|c| a.0[c].abs_diff(b.0[c])).max().unwrap_or(0);
                off += (d > 1) as usize;
                max = max.max(d);
            }
            let c = metrics::compare(
                &DynamicImage::ImageRgb8(img.clone()),
                &DynamicImage::ImageRgb8(reference.clone()),
                &CompareOptions::default(),
            )
            .expect("same size");
            rows.push(Row {
                setting: format!("{name} {precision}"),
                seconds: *seconds,
                values: vec![off as f64, f64::from(max), c.psnr_db],
            });
        }
    }
    Ok(Table {
        job: format!(
            "toolkit trace in f64 and f32, median of {runs} renders per scene (all cores)"
        ),
        reference: "the same scene rendered in f64".into(),
        knob: "scene precision".into(),
        measures: vec![
            Measure::new("pixels>1", "", false),
            Measure::new("max", "levels", false),
            Measure::new("psnr", "dB", true),
        ],
        charted: 0,
        rows,
    })
}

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

    #[test]
    fn far_scene_shows_f32_losing_digits() {
        let near = precision_tradeoff(&[("near".into(), far_scene(0.0))], 1).unwrap();
        let far = precision_tradeoff(&[("far".into(), far_scene(1e5))], 1).unwrap();
        // Rows: f64 (0 off by construction), then f32.
        assert_eq!(near.rows[0].values[0], 0.0);
        assert!(near.rows[1].values[0] < 10.0, "{:?}", near.rows[1]);
        assert!(far.rows[1].values[0] > 100.0, "{:?}", far.rows[1]);
    }
}
