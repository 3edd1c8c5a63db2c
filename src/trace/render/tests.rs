//! Exact ray counts and hand-computed pixels on small scenes built in code.

use glam::DVec3;

use super::*;
use crate::trace::camera::sampling::Sampling;
use crate::trace::film::region::Region;
use crate::trace::scene::{CameraSpec, FilmSize, Light, Material, Rgb, Sphere};

const W: u32 = 40;
const H: u32 = 30;

fn scene() -> Scene {
    Scene {
        film: FilmSize {
            width: W,
            height: H,
        },
        camera: CameraSpec {
            half_angle_deg: 30.0,
            ..CameraSpec::default()
        },
        ..Scene::default()
    }
}

/// Renders in `f64`: the hand-computed pixels below sit exactly on level boundaries
/// (0.6·255 = 153), where `f32`'s hit points round either way; `f32` is held to `f64` within one
/// level by `trace::hard_cases`.
fn run(scene: &Scene) -> Rendered {
    let opts = RenderOptions {
        precision: Precision::F64,
        ..RenderOptions::default()
    };
    render(scene, &opts).unwrap()
}

/// The camera's ray direction through pixel (i, j), from the format's formula (§4), for the
/// default camera (f = +z, right = +x, up = +y).
fn course_dir(i: u32, j: u32, half_angle_deg: f64) -> DVec3 {
    let tan = half_angle_deg.to_radians().tan();
    let sx = ((i as f64 + 0.5) - W as f64 / 2.0) / (H as f64 / 2.0) * tan;
    let sy = (H as f64 / 2.0 - (j as f64 + 0.5)) / (H as f64 / 2.0) * tan;
    DVec3::new(sx, sy, 1.0).normalize()
}

/// Pixels whose centre ray from the origin hits the sphere (centre c, radius r).
fn pixels_hitting(c: DVec3, r: f64) -> u64 {
    let mut n = 0;
    for j in 0..H {
        for i in 0..W {
            let d = course_dir(i, j, 30.0);
            let along = c.dot(d);
            n += (along > 0.0 && (c - along * d).length() < r) as u64;
        }
    }
    n
}

/// Counts as (primary, shadow, reflection, refraction).
fn kinds(r: &Rendered) -> (u64, u64, u64, u64) {
    let c = r.counts;
    (c.primary, c.shadow, c.reflection, c.refraction)
}

fn enclosing_sphere(scene: &mut Scene, material: Material) {
    let m = scene.add_material(material);
    scene.spheres.push(Sphere {
        center: DVec3::ZERO,
        radius: 10.0,
        material: m,
    });
}

#[test]
fn no_lights_no_shadow_rays() {
    let mut s = scene();
    s.spheres.push(Sphere {
        center: DVec3::new(0.0, 0.0, 5.0),
        radius: 1.5,
        material: 0,
    });
    s.ambient = Rgb::splat(0.1);
    s.materials[0].ambient = Rgb::ONE;
    s.background = Rgb::splat(0.5);
    let r = run(&s);
    assert_eq!(kinds(&r), (1200, 0, 0, 0));
    let img = r.film.to_rgb8();
    // Ambient 0.1 → 25 on the sphere (centre pixel), background 0.5 → 127 in the corner.
    assert_eq!(img.get_pixel(20, 15).0, [25, 25, 25]);
    assert_eq!(img.get_pixel(0, 0).0, [127, 127, 127]);
    let sphere_pixels = img.pixels().filter(|p| p.0[0] == 25).count() as u64;
    assert_eq!(
        sphere_pixels,
        pixels_hitting(DVec3::new(0.0, 0.0, 5.0), 1.5)
    );
}

#[test]
fn matte_scene_casts_only_primary_and_shadow_rays() {
    // Inside a sphere of radius 10 with a point light of intensity 100 at the eye: every pixel
    // sees the inside head-on, N·L = 1, I/d² = 1, so Kd = 0.6 gives floor(0.6·255) = 153.
    let mut s = scene();
    s.max_depth = 9;
    enclosing_sphere(
        &mut s,
        Material {
            diffuse: Rgb::splat(0.6),
            ..Material::default()
        },
    );
    s.lights.push(Light::Point {
        color: Rgb::splat(100.0),
        position: DVec3::ZERO,
    });
    let r = run(&s);
    assert_eq!(kinds(&r), (1200, 1200, 0, 0));
    assert!(r.film.to_rgb8().pixels().all(|p| p.0 == [153, 153, 153]));
}

#[test]
fn spot_light_casts_no_shadow_rays_outside_its_cone() {
    let mut s = scene();
    enclosing_sphere(&mut s, Material::default());
    s.lights.push(Light::Spot {
        color: Rgb::splat(100.0),
        position: DVec3::ZERO,
        direction: DVec3::Z,
        inner_deg: 10.0,
        outer_deg: 10.0,
    });
    let inside = (0..H)
        .flat_map(|j| (0..W).map(move |i| (i, j)))
        .filter(|&(i, j)| course_dir(i, j, 30.0).z >= 10f64.to_radians().cos())
        .count() as u64;
    assert!(inside > 20 && inside < 1200, "{inside}");
    let r = run(&s);
    assert_eq!(kinds(&r), (1200, inside, 0, 0));
    let lit = r.film.to_rgb8().pixels().filter(|p| p.0[0] == 255).count() as u64;
    assert_eq!(lit, inside);
}

#[test]
fn lights_behind_the_surface_cast_no_shadow_rays() {
    // A directional light shining along −z, toward the camera, lights the far side of the sphere
    // only (every visible point has n_z < −0.3): no pixel faces it, so no shadow ray.
    let mut s = scene();
    s.spheres.push(Sphere {
        center: DVec3::new(0.0, 0.0, 5.0),
        radius: 1.5,
        material: 0,
    });
    s.lights.push(Light::Directional {
        color: Rgb::ONE,
        direction: -DVec3::Z,
    });
    let r = run(&s);
    assert_eq!(kinds(&r), (1200, 0, 0, 0));
    // Reversed, it faces the camera: one shadow ray per sphere pixel, none blocked.
    s.lights[0] = Light::Directional {
        color: Rgb::ONE,
        direction: DVec3::Z,
    };
    let hits = pixels_hitting(DVec3::new(0.0, 0.0, 5.0), 1.5);
    assert_eq!(kinds(&run(&s)), (1200, hits, 0, 0));
}

#[test]
fn mirror_rays_only_where_ks_is_set_and_depth_counts_bounces() {
    // Inside a mirror sphere every ray bounces until max_depth: primary = depth 0, so
    // max_depth = 3 casts exactly 3 mirror rays per pixel.
    let mut s = scene();
    s.max_depth = 3;
    enclosing_sphere(
        &mut s,
        Material {
            specular: Rgb::splat(0.5),
            phong_exponent: 0.0,
            ..Material::default()
        },
    );
    assert_eq!(kinds(&run(&s)), (1200, 0, 3600, 0));
    s.max_depth = 0;
    assert_eq!(kinds(&run(&s)), (1200, 0, 0, 0));
    // A convex mirror in the open: one mirror ray per pixel that sees it, none re-hits.
    let mut s = scene();
    let m = s.add_material(Material {
        specular: Rgb::ONE,
        ..Material::default()
    });
    s.spheres.push(Sphere {
        center: DVec3::new(0.3, -0.2, 6.0),
        radius: 2.0,
        material: m,
    });
    let hits = pixels_hitting(DVec3::new(0.3, -0.2, 6.0), 2.0);
    assert_eq!(kinds(&run(&s)), (1200, 0, hits, 0));
}

#[test]
fn glass_casts_refracted_rays_in_and_out() {
    // ior 1: straight through the sphere; entering and leaving are two refracted rays when
    // max_depth ≥ 2, one when max_depth = 1.
    let mut s = scene();
    let m = s.add_material(Material {
        diffuse: Rgb::ZERO,
        transmissive: Rgb::ONE,
        ior: 1.0,
        ..Material::default()
    });
    let c = DVec3::new(-0.4, 0.1, 5.0);
    s.spheres.push(Sphere {
        center: c,
        radius: 1.5,
        material: m,
    });
    s.background = Rgb::new(0.2, 0.4, 0.6);
    let hits = pixels_hitting(c, 1.5);
    let r = run(&s);
    assert_eq!(kinds(&r), (1200, 0, 0, 2 * hits));
    // ior 1 glass is invisible: every pixel is the background.
    assert!(r.film.to_rgb8().pixels().all(|p| p.0 == [51, 102, 153]));
    s.max_depth = 1;
    assert_eq!(kinds(&run(&s)), (1200, 0, 0, hits));
}

#[test]
fn counts_and_image_do_not_depend_on_threads() {
    let mut s = scene();
    s.film = FilmSize {
        width: 53,
        height: 37,
    };
    let m = s.add_material(Material {
        specular: Rgb::splat(0.4),
        phong_exponent: 12.0,
        transmissive: Rgb::splat(0.3),
        ior: 1.5,
        ..Material::default()
    });
    s.spheres.push(Sphere {
        center: DVec3::new(0.0, 0.0, 5.0),
        radius: 1.5,
        material: m,
    });
    s.spheres.push(Sphere {
        center: DVec3::new(0.0, -101.5, 5.0),
        radius: 100.0,
        material: 0,
    });
    s.lights.push(Light::Point {
        color: Rgb::splat(20.0),
        position: DVec3::new(2.0, 4.0, 1.0),
    });
    let one = render(
        &s,
        &RenderOptions {
            threads: Some(1),
            ..RenderOptions::default()
        },
    )
    .unwrap();
    let two = render(
        &s,
        &RenderOptions {
            threads: Some(2),
            ..RenderOptions::default()
        },
    )
    .unwrap();
    assert_eq!(one.film, two.film);
    assert_eq!(one.counts, two.counts);
    assert!(one.counts.reflection > 0 && one.counts.refraction > 0);
}

#[test]
fn a_region_renders_the_same_pixels_as_the_whole_image() {
    let mut s = scene();
    s.spheres.push(Sphere {
        center: DVec3::new(0.3, -0.2, 4.0),
        radius: 1.2,
        material: 0,
    });
    s.materials[0].ambient = Rgb::ONE;
    s.ambient = Rgb::splat(0.7);
    let sampling = Sampling::new(6, 11).unwrap();
    let whole = render(
        &s,
        &RenderOptions {
            sampling,
            ..RenderOptions::default()
        },
    )
    .unwrap();
    assert_eq!(whole.counts.primary, u64::from(W * H) * 6);
    let region = Region::new(7, 3, 33, 29, W, H).unwrap();
    let part = render(
        &s,
        &RenderOptions {
            sampling,
            region: Some(region),
            threads: Some(1),
            ..RenderOptions::default()
        },
    )
    .unwrap();
    assert_eq!(part.counts.primary, 26 * 26 * 6);
    for y in 0..26 {
        for x in 0..26 {
            assert_eq!(part.film.pixel(x, y), whole.film.pixel(x + 7, y + 3));
        }
    }
    // Edge pixels are fractions of the sphere: between background (0) and ambient 0.7.
    let partial = (0..W * H)
        .map(|i| whole.film.pixel(i % W, i / W)[0])
        .filter(|&v| v > 0.01 && v < 0.69)
        .count();
    assert!(partial > 20, "{partial} antialiased edge pixels");
    let outside = Region::new(0, 0, W + 1, H, W + 1, H).unwrap();
    let err = render(
        &s,
        &RenderOptions {
            region: Some(outside),
            ..RenderOptions::default()
        },
    );
    assert!(matches!(err, Err(RenderError::Region { .. })));
}

/// Cuts `r` into `pieces` rectangles by random guillotine cuts.
fn guillotine(r: Region, pieces: usize, rng: &mut impl rand::Rng, out: &mut Vec<Region>) {
    let vertical = r.width() > 1 && (r.height() == 1 || rng.random::<bool>());
    if pieces <= 1 || (r.width() == 1 && r.height() == 1) {
        out.push(r);
        return;
    }
    let left = pieces / 2;
    let (a, b) = if vertical {
        let x = rng.random_range(r.x0() + 1..r.x1());
        (
            Region::new(r.x0(), r.y0(), x, r.y1(), W, H),
            Region::new(x, r.y0(), r.x1(), r.y1(), W, H),
        )
    } else {
        let y = rng.random_range(r.y0() + 1..r.y1());
        (
            Region::new(r.x0(), r.y0(), r.x1(), y, W, H),
            Region::new(r.x0(), y, r.x1(), r.y1(), W, H),
        )
    };
    guillotine(a.unwrap(), left, rng, out);
    guillotine(b.unwrap(), pieces - left, rng, out);
}

#[test]
fn any_split_and_thread_count_reassembles_the_whole_render_exactly() {
    use rand::{Rng, SeedableRng};
    let mut s = scene();
    let m = s.add_material(Material {
        ambient: Rgb::splat(0.3),
        diffuse: Rgb::new(0.7, 0.4, 0.2),
        specular: Rgb::splat(0.5),
        phong_exponent: 30.0,
        ..Material::default()
    });
    for (x, r) in [(-1.0, 0.8), (0.9, 1.1)] {
        s.spheres.push(Sphere {
            center: DVec3::new(x, 0.0, 5.0),
            radius: r,
            material: m,
        });
    }
    s.ambient = Rgb::ONE;
    s.lights.push(Light::Point {
        color: Rgb::splat(20.0),
        position: DVec3::new(2.0, 3.0, 0.0),
    });
    let sampling = Sampling::new(3, 5).unwrap();
    let opts = |region, threads| RenderOptions {
        sampling,
        region,
        threads: Some(threads),
        ..RenderOptions::default()
    };
    let whole = render(&s, &opts(None, 2)).unwrap();
    let mut rng = rand::rngs::StdRng::seed_from_u64(17);
    for trial in 0..6 {
        let mut parts = Vec::new();
        let pieces = rng.random_range(2..9);
        guillotine(Region::full(W, H), pieces, &mut rng, &mut parts);
        let mut covered = 0;
        let mut primary = 0;
        for part in parts {
            let r = render(&s, &opts(Some(part), rng.random_range(1..4))).unwrap();
            primary += r.counts.primary;
            covered += part.area();
            for y in 0..part.height() {
                for x in 0..part.width() {
                    assert_eq!(
                        r.film.pixel(x, y),
                        whole.film.pixel(part.x0() + x, part.y0() + y),
                        "trial {trial}, part {part}, pixel ({x}, {y})"
                    );
                }
            }
        }
        assert_eq!(covered, u64::from(W * H));
        assert_eq!(primary, whole.counts.primary);
    }
}

/// Packets (camera rays in 4×4 blocks, their shadow rays per light) against one ray at a time:
/// the same pixels bit for bit and the same rays of every kind, with a point, a spot and a
/// directional light, mirror and glass, a flat triangle floor and a smooth-shaded (vertex
/// normal) wall, several samples per pixel,
/// a region whose blocks are not aligned with the image's, and both precisions.
#[test]
fn packets_render_what_single_rays_render() {
    let mut s = scene();
    s.film = FilmSize {
        width: 45,
        height: 31,
    };
    let glass = s.add_material(Material {
        diffuse: Rgb::splat(0.2),
        specular: Rgb::splat(0.4),
        phong_exponent: 12.0,
        transmissive: Rgb::splat(0.5),
        ior: 1.5,
        ..Material::default()
    });
    let matte = s.add_material(Material {
        ambient: Rgb::splat(0.1),
        diffuse: Rgb::new(0.7, 0.5, 0.3),
        ..Material::default()
    });
    s.spheres.push(Sphere {
        center: DVec3::new(-0.6, 0.1, 5.0),
        radius: 0.9,
        material: glass,
    });
    s.spheres.push(Sphere {
        center: DVec3::new(1.0, -0.2, 6.0),
        radius: 0.8,
        material: matte,
    });
    for v in [
        (-5.0, -1.0, 1.0),
        (5.0, -1.0, 1.0),
        (5.0, -1.0, 12.0),
        (-5.0, -1.0, 12.0),
    ] {
        s.vertices.push(DVec3::from(v));
    }
    for t in [[0, 1, 2], [0, 2, 3]] {
        s.triangles.push(crate::trace::scene::Triangle {
            vertices: t,
            normals: None,
            material: matte,
        });
    }
    // A wall behind, bent by its vertex normals (one of them pointing away from the winding's
    // side, so the geometric normal flips toward the interpolated ones).
    for v in [(-5.0, -1.0, 12.0), (5.0, -1.0, 12.0), (0.0, 4.0, 12.0)] {
        s.vertices.push(DVec3::from(v));
    }
    for n in [(0.3, 0.2, -1.0), (-0.3, 0.1, -1.0), (0.0, -0.4, 1.0)] {
        s.normals.push(DVec3::from(n).normalize());
    }
    s.triangles.push(crate::trace::scene::Triangle {
        vertices: [4, 5, 6],
        normals: Some([0, 1, 2]),
        material: matte,
    });
    s.lights.push(Light::Point {
        color: Rgb::splat(15.0),
        position: DVec3::new(2.0, 4.0, 1.0),
    });
    s.lights.push(Light::Spot {
        color: Rgb::splat(30.0),
        position: DVec3::new(-1.0, 3.0, 2.0),
        direction: DVec3::new(0.2, -1.0, 1.0),
        inner_deg: 15.0,
        outer_deg: 30.0,
    });
    s.lights.push(Light::Directional {
        color: Rgb::splat(0.6),
        direction: DVec3::new(-1.0, -1.0, 0.5),
    });
    s.max_depth = 3;
    let kinds = |r: &Rendered| {
        let c = r.counts;
        (c.primary, c.shadow, c.reflection, c.refraction)
    };
    for precision in [Precision::F32, Precision::F64] {
        for (samples, region) in [
            (1, None),
            (4, None),
            (1, Some(Region::new(3, 5, 42, 30, 45, 31).unwrap())),
        ] {
            let opts = |single_rays| RenderOptions {
                precision,
                sampling: Sampling::new(samples, 3).unwrap(),
                region,
                single_rays,
                ..RenderOptions::default()
            };
            let (p, one) = (
                render(&s, &opts(false)).unwrap(),
                render(&s, &opts(true)).unwrap(),
            );
            let bits = |r: &Rendered| {
                let f = &r.film;
                (0..f.height())
                    .flat_map(|y| (0..f.width()).map(move |x| f.pixel(x, y).map(f32::to_bits)))
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&p), bits(&one), "{precision:?} {samples} {region:?}");
            assert_eq!(kinds(&p), kinds(&one));
            let (primary, shadow, reflection, refraction) = kinds(&p);
            let k = kinds(&p);
            assert!(
                primary > 900 && shadow > 500 && reflection > 50 && refraction > 50,
                "{k:?}"
            );
        }
    }
}
