//! The numerically hard cases of issue 7, each a test asserting a number, in `f32` and `f64`:
//! a closed mesh hit exactly once from inside, shared edges and vertices, grazing rays,
//! self-shadowing at scales 1e-4..1e4, scale invariance of a whole image, degenerate triangles,
//! refraction corner cases, and property tests (BVH = brute force; a camera inside a closed mesh
//! sees no background). The far-small-sphere cases live with the sphere test
//! (`geom::sphere`), the shared-edge fan and spawned-ray tests with the triangle test.

use glam::DVec3;
use proptest::prelude::*;
use rand::{Rng, SeedableRng, rngs::StdRng};

use crate::trace::bvh::{Bvh, Primitive, TraversalCounts};
use crate::trace::geom::ray::TraceRay;
use crate::trace::geom::sphere::SphereGeom;
use crate::trace::geom::triangle::TriangleGeom;
use crate::trace::precision::{Precision, Real, Vector};
use crate::trace::render::{RenderOptions, Rendered, render};
use crate::trace::scene::generate::Mesh;
use crate::trace::scene::{CameraSpec, FilmSize, Light, Material, Rgb, Scene, Sphere, Triangle};

fn options(precision: Precision) -> RenderOptions<'static> {
    RenderOptions {
        precision,
        ..RenderOptions::default()
    }
}

fn rendered(scene: &Scene, precision: Precision) -> Rendered {
    render(scene, &options(precision)).unwrap()
}

fn pixels(scene: &Scene, precision: Precision) -> Vec<[u8; 3]> {
    let img = rendered(scene, precision).film.to_rgb8();
    img.pixels().map(|p| p.0).collect()
}

fn unit(rng: &mut StdRng) -> DVec3 {
    loop {
        let v = DVec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let l = v.length_squared();
        if l > 1e-6 && l <= 1.0 {
            return v / l.sqrt();
        }
    }
}

fn mesh_bvh<R: Real>(mesh: &Mesh, center: DVec3, radius: f64) -> Bvh<R> {
    Bvh::from_primitives(mesh_primitives(mesh, center, radius))
}

/// The triangles of `mesh` scaled by `radius` about `center`.
pub(crate) fn mesh_primitives<R: Real>(
    mesh: &Mesh,
    center: DVec3,
    radius: f64,
) -> Vec<Primitive<R>> {
    mesh.faces
        .iter()
        .map(|f| {
            Primitive::Triangle(TriangleGeom {
                p: f.map(|i| R::V::from_dvec3(center + mesh.vertices[i as usize] * radius)),
                n: None,
                material: 0,
            })
        })
        .collect()
}

/// Rays from random points inside the icosphere (5120 triangles, off the origin): how many did
/// not hit exactly one triangle.
fn inside_rays_not_hitting_once<R: Real>(rays: usize) -> usize {
    let mesh = Mesh::icosphere(4);
    let center = DVec3::new(3.1, -2.7, 5.3);
    let bvh = mesh_bvh::<R>(&mesh, center, 2.0);
    let mut rng = StdRng::seed_from_u64(7);
    (0..rays)
        .filter(|_| {
            let o = center + unit(&mut rng) * rng.random_range(0.0..1.9);
            let ray = TraceRay::<R>::new(R::V::from_dvec3(o), R::V::from_dvec3(unit(&mut rng)));
            bvh.count_hits(&ray) != 1
        })
        .count()
}

#[test]
fn a_million_rays_from_inside_a_closed_mesh_hit_exactly_one_triangle() {
    assert_eq!(inside_rays_not_hitting_once::<f32>(1_000_000), 0);
    assert_eq!(inside_rays_not_hitting_once::<f64>(1_000_000), 0);
}

/// Rays from inside aimed exactly at every vertex, every edge midpoint and edge third of the
/// icosphere: (misses, rays that hit more than one triangle).
fn aimed_at_edges_and_vertices<R: Real>() -> (usize, usize, usize) {
    let mesh = Mesh::icosphere(3);
    let center = DVec3::new(-1.3, 0.4, 2.2);
    let bvh = mesh_bvh::<R>(&mesh, center, 1.5);
    let v = |i: u32| R::V::from_dvec3(center + mesh.vertices[i as usize] * 1.5);
    let mut targets: Vec<R::V> = (0..mesh.vertices.len() as u32).map(v).collect();
    for f in &mesh.faces {
        for k in 0..3 {
            let (a, b) = (v(f[k]), v(f[(k + 1) % 3]));
            for w in [0.5, 1.0 / 3.0] {
                targets.push(a + (b - a) * R::from_f64(w));
            }
        }
    }
    let (mut misses, mut doubles) = (0, 0);
    for origin in [center, center + DVec3::new(0.3, -0.2, 0.5)] {
        let o = R::V::from_dvec3(origin);
        for &t in &targets {
            let n = bvh.count_hits(&TraceRay::<R>::new(o, (t - o).normalize()));
            misses += (n == 0) as usize;
            doubles += (n > 1) as usize;
        }
    }
    (misses, doubles, targets.len() * 2)
}

#[test]
fn rays_at_shared_edges_and_vertices_do_not_miss() {
    let (misses, doubles, rays) = aimed_at_edges_and_vertices::<f32>();
    eprintln!("f32: {rays} rays at edges/vertices, {misses} misses, {doubles} double hits");
    assert_eq!(misses, 0);
    let (misses, doubles, rays) = aimed_at_edges_and_vertices::<f64>();
    eprintln!("f64: {rays} rays at edges/vertices, {misses} misses, {doubles} double hits");
    assert_eq!(misses, 0);
}

/// Grazing rays over a 20×20 quad in y = 0 and tangent-ish to a unit sphere: (rays whose answer
/// was NaN or inconsistent with the exact geometry, rays tested).
fn grazing<R: Real>() -> (usize, usize) {
    let c = |x: f64, z: f64| R::V::from_dvec3(DVec3::new(x, 0.0, z));
    let quad = [
        TriangleGeom::<R> {
            p: [c(-10.0, -10.0), c(10.0, -10.0), c(10.0, 10.0)],
            n: None,
            material: 0,
        },
        TriangleGeom::<R> {
            p: [c(-10.0, -10.0), c(10.0, 10.0), c(-10.0, 10.0)],
            n: None,
            material: 0,
        },
    ];
    let (mut bad, mut tested) = (0, 0);
    for k in 0..200 {
        let a = k as f64 * 0.1;
        let horizontal = DVec3::new(a.cos(), 0.0, a.sin());
        for e in 1..=7 {
            let slope = 10f64.powi(-e);
            for (origin_y, dir_y, want_hit) in [(1e-3, -slope, true), (1e-3, slope, false)] {
                let dir = (horizontal + DVec3::Y * dir_y).normalize();
                // Start far enough back that the crossing point lies inside the quad.
                let run = origin_y / slope;
                if run > 9.0 {
                    continue;
                }
                let o = DVec3::new(0.0, origin_y, 0.0) - horizontal * (run * 0.5);
                let ray = TraceRay::<R>::new(R::V::from_dvec3(o), R::V::from_dvec3(dir));
                let hits: Vec<R> = quad
                    .iter()
                    .filter_map(|t| t.intersect(&ray, R::INFINITY).map(|h| h.t))
                    .collect();
                tested += 1;
                bad +=
                    (hits.iter().any(|t| !t.is_finite()) || hits.is_empty() == want_hit) as usize;
            }
            // In the plane itself: no NaN, and never a hit with a non-finite distance.
            let ray = TraceRay::<R>::new(c(0.0, 0.0), R::V::from_dvec3(horizontal));
            tested += 1;
            bad += quad.iter().any(|t| {
                t.intersect(&ray, R::INFINITY)
                    .is_some_and(|h| !h.t.is_finite())
            }) as usize;
        }
        // Tangent to a unit sphere at 5 along the ray: offsets 1 ± 10⁻ᵉ hit and miss, exactly
        // 1 hits at t ≈ 5 or misses, and never NaN.
        let s = SphereGeom::<R> {
            center: R::V::from_dvec3(horizontal * 5.0),
            radius: R::ONE,
            material: 0,
        };
        let side = DVec3::Y;
        for (offset, want) in [
            (1.0 - 1e-3, Some(true)),
            (1.0 + 1e-3, Some(false)),
            (1.0, None),
        ] {
            let o = R::V::from_dvec3(side * offset);
            let got = s.intersect(o, R::V::from_dvec3(horizontal), R::INFINITY);
            tested += 1;
            let finite = got.is_none_or(|t| t.is_finite() && (t.to_f64() - 5.0).abs() < 0.1);
            bad += (!finite || want.is_some_and(|w| w != got.is_some())) as usize;
            if let Some(t) = got {
                let hit = s.complete(o, R::V::from_dvec3(horizontal), t);
                let p = hit.surface.p.to_dvec3();
                bad += !(p.is_finite() && hit.surface.normal.to_dvec3().is_finite()) as usize;
            }
        }
    }
    (bad, tested)
}

#[test]
fn grazing_rays_give_no_nan_and_consistent_answers() {
    let (bad, tested) = grazing::<f32>();
    assert!(tested > 2000, "{tested}");
    assert_eq!(bad, 0, "f32: {bad} of {tested}");
    let (bad, tested) = grazing::<f64>();
    assert_eq!(bad, 0, "f64: {bad} of {tested}");
}

/// A floor (two triangles in y = −s) and a sphere of radius s in front of the camera, lit by a
/// point light at the eye (so every visible point faces the light and no shadow is visible),
/// everything scaled by `s`. Black = shadowed, blue = background.
fn frontally_lit(s: f64) -> Scene {
    let mut scene = Scene {
        film: FilmSize {
            width: 96,
            height: 64,
        },
        camera: CameraSpec {
            eye: DVec3::new(0.0, 0.3, 0.0) * s,
            view_dir: DVec3::new(0.0, -0.15, 1.0),
            half_angle_deg: 30.0,
            ..CameraSpec::default()
        },
        background: Rgb::new(0.0, 0.0, 1.0),
        ..Scene::default()
    };
    scene.materials[0] = Material {
        diffuse: Rgb::ONE,
        ..Material::default()
    };
    scene.spheres.push(Sphere {
        center: DVec3::new(0.2, 0.0, 4.0) * s,
        radius: s,
        material: 0,
    });
    let corner = |x: f64, z: f64| DVec3::new(x, -1.0, z) * s;
    scene.vertices = vec![
        corner(-1e3, 0.5),
        corner(1e3, 0.5),
        corner(1e3, 1e3),
        corner(-1e3, 1e3),
    ];
    for vertices in [[0, 1, 2], [0, 2, 3]] {
        scene.triangles.push(Triangle {
            vertices,
            normals: None,
            material: 0,
        });
    }
    // I/d² ≥ 1 out to d = 1e3·s: every lit pixel saturates unless N·L < 1e-6.
    scene.lights.push(Light::Point {
        color: Rgb::splat(1e6 * s * s),
        position: scene.camera.eye,
    });
    scene
}

#[test]
fn frontally_lit_sphere_and_floor_have_no_self_shadowed_pixel_at_any_scale() {
    for precision in [Precision::F32, Precision::F64] {
        for s in [1e-4, 1.0, 1e4] {
            let px = pixels(&frontally_lit(s), precision);
            let shadowed = px.iter().filter(|p| **p == [0, 0, 0]).count();
            let lit = px.iter().filter(|p| **p == [255, 255, 255]).count();
            eprintln!("{precision} scale {s:e}: {lit} lit, {shadowed} self-shadowed");
            assert_eq!(shadowed, 0, "{precision} at scale {s:e}");
            assert!(lit > px.len() / 2, "{precision} at scale {s:e}: {lit}");
        }
    }
}

/// A scene with spheres, a closed mesh, a mirror floor and a glass sphere under a directional
/// and a point light, every length multiplied by `s` (the point light's intensity by s², so the
/// 1/d² falloff gives the same radiance).
fn scalable(s: f64) -> Scene {
    let mut scene = Scene {
        film: FilmSize {
            width: 80,
            height: 60,
        },
        camera: CameraSpec {
            eye: DVec3::new(0.5, 1.0, -1.0) * s,
            view_dir: DVec3::new(-0.1, -0.25, 1.0),
            half_angle_deg: 35.0,
            ..CameraSpec::default()
        },
        background: Rgb::new(0.1, 0.2, 0.3),
        ambient: Rgb::splat(0.2),
        max_depth: 3,
        ..Scene::default()
    };
    let matte = scene.add_material(Material {
        ambient: Rgb::new(0.2, 0.1, 0.1),
        diffuse: Rgb::new(0.7, 0.3, 0.2),
        ..Material::default()
    });
    let mirror = scene.add_material(Material {
        diffuse: Rgb::splat(0.3),
        specular: Rgb::splat(0.4),
        phong_exponent: 20.0,
        ..Material::default()
    });
    let glass = scene.add_material(Material {
        diffuse: Rgb::ZERO,
        transmissive: Rgb::splat(0.9),
        ior: 1.5,
        ..Material::default()
    });
    scene.spheres.push(Sphere {
        center: DVec3::new(-0.8, 0.0, 4.0) * s,
        radius: s,
        material: matte,
    });
    scene.spheres.push(Sphere {
        center: DVec3::new(0.9, -0.3, 3.0) * s,
        radius: 0.7 * s,
        material: glass,
    });
    Mesh::icosphere(2).add_to(&mut scene, DVec3::new(1.5, 0.2, 6.0) * s, s, mirror);
    let base = scene.vertices.len() as u32;
    for (x, z) in [(-20.0, -5.0), (20.0, -5.0), (20.0, 40.0), (-20.0, 40.0)] {
        scene.vertices.push(DVec3::new(x, -1.0, z) * s);
    }
    for tri in [[0, 1, 2], [0, 2, 3]] {
        scene.triangles.push(Triangle {
            vertices: tri.map(|i| base + i),
            normals: None,
            material: mirror,
        });
    }
    scene.lights.push(Light::Directional {
        color: Rgb::splat(0.6),
        direction: DVec3::new(0.3, -1.0, 0.5),
    });
    scene.lights.push(Light::Point {
        color: Rgb::splat(20.0 * s * s),
        position: DVec3::new(-2.0, 4.0, 0.0) * s,
    });
    scene
}

/// Pixels whose largest channel difference exceeds one level.
fn differing(a: &[[u8; 3]], b: &[[u8; 3]]) -> usize {
    a.iter()
        .zip(b)
        .filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > 1))
        .count()
}

#[test]
fn scaling_the_scene_by_1e_3_and_1e3_changes_no_pixel_by_more_than_one_level() {
    for precision in [Precision::F32, Precision::F64] {
        let one = pixels(&scalable(1.0), precision);
        for s in [1e-3, 1e3] {
            let d = differing(&one, &pixels(&scalable(s), precision));
            eprintln!("{precision} scale {s:e}: {d} pixels differ by more than one level");
            assert_eq!(d, 0, "{precision} scale {s:e}");
        }
    }
}

#[test]
fn f32_and_f64_agree_on_the_scalable_scene() {
    let d = differing(
        &pixels(&scalable(1.0), Precision::F32),
        &pixels(&scalable(1.0), Precision::F64),
    );
    eprintln!("f32 vs f64: {d} pixels differ by more than one level");
    assert_eq!(d, 0);
}

#[test]
fn degenerate_triangles_and_duplicated_vertices_are_skipped() {
    let mut scene = frontally_lit(1.0);
    let n = scene.vertices.len() as u32;
    // A duplicate of vertex 0, a point on the line through vertices 0 and 1, and a vertex one
    // part in 10¹² from vertex 1 (distinct in f64, the same point in f32).
    let (v0, v1) = (scene.vertices[0], scene.vertices[1]);
    scene.vertices.push(v0);
    scene.vertices.push(v0.lerp(v1, 0.25));
    scene.vertices.push(v1 * (1.0 + 1e-12));
    for vertices in [[0, 0, 1], [0, n, 1], [0, n + 1, 1], [0, 1, n + 2]] {
        scene.triangles.push(Triangle {
            vertices,
            normals: None,
            material: 0,
        });
    }
    let f32_run = rendered(&scene, Precision::F32);
    let f64_run = rendered(&scene, Precision::F64);
    // Skipped: the repeated index, the duplicated vertex, the collinear one; in f32 also the
    // one whose vertices round together.
    assert_eq!(f32_run.bvh_size.2, 4);
    assert_eq!(f64_run.bvh_size.2, 3);
    // The sphere, the floor's two triangles, and in f64 the sliver.
    assert_eq!(f32_run.bvh_size.1, 3);
    assert_eq!(f64_run.bvh_size.1, 4);
    let want = pixels(&frontally_lit(1.0), Precision::F32);
    assert_eq!(
        differing(
            &f32_run
                .film
                .to_rgb8()
                .pixels()
                .map(|p| p.0)
                .collect::<Vec<_>>(),
            &want
        ),
        0
    );
}

/// Coloured ambient-only spheres behind, optionally a clear glass sphere of index `ior` in front.
fn behind_glass(glass_ior: Option<f64>) -> Scene {
    let mut scene = Scene {
        film: FilmSize {
            width: 64,
            height: 48,
        },
        ambient: Rgb::ONE,
        background: Rgb::new(0.2, 0.2, 0.2),
        ..Scene::default()
    };
    for k in 0..12 {
        let a = k as f64 * 0.9;
        let m = scene.add_material(Material {
            ambient: Rgb::new(a.sin().abs(), a.cos().abs(), (k % 3) as f64 / 2.0),
            diffuse: Rgb::ZERO,
            ..Material::default()
        });
        scene.spheres.push(Sphere {
            center: DVec3::new(a.cos() * 2.0, a.sin() * 1.5, 8.0 + k as f64 * 0.1),
            radius: 0.8,
            material: m,
        });
    }
    if let Some(ior) = glass_ior {
        let m = scene.add_material(Material {
            diffuse: Rgb::ZERO,
            transmissive: Rgb::ONE,
            ior,
            ..Material::default()
        });
        scene.spheres.push(Sphere {
            center: DVec3::new(0.3, 0.1, 4.0),
            radius: 1.5,
            material: m,
        });
    }
    scene
}

#[test]
fn glass_of_index_one_is_identical_to_no_glass() {
    for precision in [Precision::F32, Precision::F64] {
        let clear = pixels(&behind_glass(None), precision);
        let glass = pixels(&behind_glass(Some(1.0)), precision);
        let changed = clear.iter().zip(&glass).filter(|(a, b)| a != b).count();
        eprintln!("{precision}: {changed} pixels changed by ior-1 glass");
        assert_eq!(changed, 0, "{precision}");
        // The index matters when it is not 1: the test can fail.
        let bent = pixels(&behind_glass(Some(1.5)), precision);
        assert!(clear.iter().zip(&bent).filter(|(a, b)| a != b).count() > 100);
    }
}

#[test]
fn rays_from_inside_a_glass_sphere_refract_or_totally_reflect_as_snell_says() {
    // Camera inside a glass sphere (ior 1.5, radius 2), off centre: a camera ray leaving at
    // distance l from the centre meets the surface at sin θ = l/2, and refracts out only when
    // sin θ ≤ 1/1.5. max_depth 1: the refracted rays counted are the primaries' own.
    let mut scene = Scene {
        film: FilmSize {
            width: 60,
            height: 40,
        },
        camera: CameraSpec {
            eye: DVec3::new(1.8, 0.1, 0.0),
            half_angle_deg: 60.0,
            ..CameraSpec::default()
        },
        max_depth: 1,
        ..Scene::default()
    };
    let glass = scene.add_material(Material {
        diffuse: Rgb::ZERO,
        transmissive: Rgb::ONE,
        ior: 1.5,
        ..Material::default()
    });
    scene.spheres.push(Sphere {
        center: DVec3::ZERO,
        radius: 2.0,
        material: glass,
    });
    let camera = crate::project::Camera::course(
        scene.camera.eye,
        scene.camera.view_dir,
        scene.camera.up,
        scene.camera.half_angle_deg,
        60,
        40,
    )
    .unwrap();
    let mut escaping = 0;
    for y in 0..40 {
        for x in 0..60 {
            let r = camera.ray(x as f64 + 0.5, y as f64 + 0.5);
            let l = r.origin.cross(r.dir).length();
            escaping += (l / 2.0 <= 1.0 / 1.5) as u64;
        }
    }
    assert!(escaping > 200 && escaping < 2400, "{escaping}");
    for precision in [Precision::F32, Precision::F64] {
        let r = rendered(&scene, precision);
        assert_eq!(r.counts.refraction, escaping, "{precision}");
    }
}

/// Random spheres and triangles in a 20³ box, from a seed.
fn random_prims<R: Real>(seed: u64, n: usize) -> Vec<Primitive<R>> {
    let mut rng = StdRng::seed_from_u64(seed);
    let point = |rng: &mut StdRng, scale: f64| {
        DVec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        ) * scale
    };
    (0..n)
        .map(|k| {
            let c = point(&mut rng, 10.0);
            if k % 4 == 0 {
                Primitive::Sphere(SphereGeom {
                    center: R::V::from_dvec3(c),
                    radius: R::from_f64(rng.random_range(0.05..1.5)),
                    material: k as u32,
                })
            } else {
                let p = [c, c + point(&mut rng, 2.0), c + point(&mut rng, 2.0)];
                Primitive::Triangle(TriangleGeom {
                    p: p.map(R::V::from_dvec3),
                    n: None,
                    material: k as u32,
                })
            }
        })
        .collect()
}

/// The closest (index, t) over all primitives, lowest index on a tie.
fn brute_force<R: Real>(prims: &[Primitive<R>], ray: &TraceRay<R>) -> Option<(usize, R)> {
    let mut best: Option<(usize, R)> = None;
    for (i, p) in prims.iter().enumerate() {
        let t = match p {
            Primitive::Sphere(s) => s.intersect(ray.origin, ray.dir, R::INFINITY),
            Primitive::Triangle(t) => t.intersect(ray, R::INFINITY).map(|h| h.t),
        };
        if let Some(t) = t
            && best.is_none_or(|(_, b)| t < b)
        {
            best = Some((i, t));
        }
    }
    best
}

/// Rays where the BVH's closest hit is not brute force's (primitive and t), of `rays`.
fn bvh_disagreements<R: Real>(seed: u64, n: usize, rays: usize) -> usize {
    let bvh = Bvh::<R>::from_primitives(random_prims(seed, n));
    let mut rng = StdRng::seed_from_u64(seed ^ 0x5eed);
    let mut counts = TraversalCounts::default();
    (0..rays)
        .filter(|_| {
            let o = DVec3::new(
                rng.random_range(-15.0..15.0),
                rng.random_range(-15.0..15.0),
                rng.random_range(-15.0..15.0),
            );
            let ray = TraceRay::<R>::new(R::V::from_dvec3(o), R::V::from_dvec3(unit(&mut rng)));
            let got = bvh
                .closest(&ray, R::INFINITY, &mut counts)
                .map(|(i, h)| (i, h.t));
            got != brute_force(bvh.primitives(), &ray)
        })
        .count()
}

/// A unit-radius icosphere (1280 triangles) seen from `eye` inside it: background pixels.
fn background_pixels_inside_mesh(
    eye: DVec3,
    view: DVec3,
    up: DVec3,
    precision: Precision,
) -> usize {
    let mut scene = Scene {
        film: FilmSize {
            width: 32,
            height: 24,
        },
        camera: CameraSpec {
            eye,
            view_dir: view,
            up,
            half_angle_deg: 50.0,
        },
        ambient: Rgb::ONE,
        background: Rgb::new(1.0, 0.0, 1.0),
        ..Scene::default()
    };
    let m = scene.add_material(Material {
        ambient: Rgb::new(0.0, 1.0, 0.0),
        diffuse: Rgb::ZERO,
        ..Material::default()
    });
    Mesh::icosphere(3).add_to(&mut scene, DVec3::new(0.5, -0.25, 2.0), 1.0, m);
    let eye_in = DVec3::new(0.5, -0.25, 2.0) + eye;
    scene.camera.eye = eye_in;
    pixels(&scene, precision)
        .iter()
        .filter(|p| **p == [255, 0, 255])
        .count()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn bvh_closest_hit_equals_brute_force(seed in any::<u64>(), n in 1usize..300) {
        prop_assert_eq!(bvh_disagreements::<f32>(seed, n, 200), 0);
        prop_assert_eq!(bvh_disagreements::<f64>(seed, n, 200), 0);
    }

    #[test]
    fn camera_inside_a_closed_mesh_sees_no_background(
        r in 0.0f64..0.95,
        (a, b) in (0.0f64..6.3, -1.5f64..1.5),
        (va, vb) in (0.0f64..6.3, -1.5f64..1.5),
    ) {
        let at = |a: f64, b: f64| DVec3::new(a.cos() * b.cos(), b.sin(), a.sin() * b.cos());
        let view = at(va, vb);
        let up = view.any_orthonormal_vector();
        for precision in [Precision::F32, Precision::F64] {
            prop_assert_eq!(background_pixels_inside_mesh(at(a, b) * r, view, up, precision), 0);
        }
    }
}
