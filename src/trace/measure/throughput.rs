//! Closest-hit throughput on a fixed batch of rays, and the batch itself as files, so a peer
//! (Embree through `benches/peers/trace.py`) casts exactly the rays we cast: `toolkit bench
//! trace`.
//!
//! The rays are the scene camera's coherent primary rays through the pixel centres, rounded to
//! f32 (what Embree takes); we cast the same f32 values, converted exactly to the BVH's type.

use glam::DVec3;
use rayon::prelude::*;

use crate::project::{Camera, CameraError};
use crate::trace::bvh::{Bvh, PACKET, RayPacket, TraversalCounts};
use crate::trace::geom::ray::TraceRay;
use crate::trace::precision::{Real, Vector};
use crate::trace::scene::generate::Mesh;
use crate::trace::scene::{CameraSpec, FilmSize, Light, Material, Rgb, Scene};

/// One ray: origin x, y, z then unit direction x, y, z.
pub type RayF32 = [f32; 6];

/// Side of the square pixel tile cast as one packet ([`PACKET`] = 4 × 4 rays).
const SIDE: usize = 4;
const _: () = assert!(SIDE * SIDE == PACKET);

/// The primary ray through the centre of every pixel of `scene`'s film, row by row from the top.
pub fn primary_rays(scene: &Scene) -> Result<Vec<RayF32>, CameraError> {
    let (w, h) = (scene.film.width, scene.film.height);
    let c = &scene.camera;
    let camera = Camera::course(c.eye, c.view_dir, c.up, c.half_angle_deg, w, h)?;
    let mut rays = Vec::with_capacity(w as usize * h as usize);
    for y in 0..h {
        for x in 0..w {
            let r = camera.ray(f64::from(x) + 0.5, f64::from(y) + 0.5);
            let (o, d) = (r.origin.as_vec3(), r.dir.as_vec3());
            rays.push([o.x, o.y, o.z, d.x, d.y, d.z]);
        }
    }
    Ok(rays)
}

/// What casting a batch found: enough to check that two tracers agree on the same rays.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CastSummary {
    /// Rays that hit something.
    pub hits: u64,
    /// Sum of the hit distances (f64), for comparing mean distances between tracers.
    pub t_sum: f64,
    /// BVH work.
    pub counts: TraversalCounts,
}

/// How a batch is cast.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Casting {
    /// One ray at a time ([`Bvh::closest`]).
    Single,
    /// 4×4 pixel tiles of the row-major batch as packets ([`Bvh::closest_packet`]), which find
    /// the same hits.
    Packets,
}

/// Closest hit of every ray in `rays` (row-major, `width` rays a row, as [`primary_rays`]
/// makes them) against `bvh`, on the current rayon pool.
pub fn cast<R: Real>(bvh: &Bvh<R>, rays: &[RayF32], width: usize, casting: Casting) -> CastSummary {
    let ray = |r: &RayF32| {
        let v = |a: f32, b: f32, c: f32| {
            R::V::from_dvec3(DVec3::new(f64::from(a), f64::from(b), f64::from(c)))
        };
        TraceRay::new(v(r[0], r[1], r[2]), v(r[3], r[4], r[5]))
    };
    let width = width.max(1);
    // One row of tiles per rayon task: a 1920-wide frame's 7680 rays amortise the scheduling
    // and still balance two threads over a frame whose hits cluster in the middle.
    rays.par_chunks(width * SIDE)
        .map(|band| {
            let mut s = CastSummary::default();
            let mut add = |hit: Option<R>| {
                if let Some(t) = hit {
                    s.hits += 1;
                    s.t_sum += t.to_f64();
                }
            };
            let mut counts = TraversalCounts::default();
            match casting {
                Casting::Single => {
                    for r in band {
                        add(bvh
                            .closest(&ray(r), R::INFINITY, &mut counts)
                            .map(|h| h.1.t));
                    }
                }
                Casting::Packets => {
                    let rows = band.len() / width;
                    for y0 in (0..rows).step_by(SIDE) {
                        for x0 in (0..width).step_by(SIDE) {
                            let mut origin = [[R::ZERO; PACKET]; 3];
                            let mut dir = [[R::ZERO; PACKET]; 3];
                            let mut n = 0;
                            for y in y0..(y0 + SIDE).min(rows) {
                                for x in x0..(x0 + SIDE).min(width) {
                                    let r = &band[y * width + x];
                                    for a in 0..3 {
                                        origin[a][n] = R::from_f64(f64::from(r[a]));
                                        dir[a][n] = R::from_f64(f64::from(r[3 + a]));
                                    }
                                    n += 1;
                                }
                            }
                            let packet = RayPacket::new(&origin, &dir, n);
                            for hit in bvh.closest_packet(&packet, R::INFINITY, &mut counts) {
                                add(hit.map(|h| h.1.t));
                            }
                        }
                    }
                }
            }
            s.counts = counts;
            s
        })
        .reduce(CastSummary::default, |mut a, b| {
            a.hits += b.hits;
            a.t_sum += b.t_sum;
            a.counts += b.counts;
            a
        })
}

/// The files a peer script reads to cast the same rays through the same mesh (`--write-rays`):
/// `rays.npy` (N × 6 f32: origin, direction), `vertices.npy` (f32), `faces.npy` (i32) and
/// `camera.json` (eye, target, up, vertical field of view, size, directional lights). The peers
/// take a triangle mesh, so a scene with spheres is refused (`Err` gives their count).
pub fn peer_files(scene: &Scene, rays: &[RayF32]) -> Result<Vec<(&'static str, Vec<u8>)>, usize> {
    if !scene.spheres.is_empty() {
        return Err(scene.spheres.len());
    }
    let verts = scene.vertices.iter().flat_map(|v| v.as_vec3().to_array());
    let faces: Vec<u8> = scene
        .triangles
        .iter()
        .flat_map(|t| t.vertices)
        .flat_map(|i| (i as i32).to_le_bytes())
        .collect();
    let c = &scene.camera;
    let directional: Vec<_> = scene
        .lights
        .iter()
        .filter_map(|l| match l {
            Light::Directional { color, direction } => Some(serde_json::json!({
                "color": [color.x, color.y, color.z],
                "direction": direction.to_array(),
            })),
            _ => None,
        })
        .collect();
    let camera = serde_json::json!({
        "eye": c.eye.to_array(),
        "target": (c.eye + c.view_dir.normalize()).to_array(),
        "up": c.up.to_array(),
        "fov_y_deg": 2.0 * c.half_angle_deg,
        "width": scene.film.width,
        "height": scene.film.height,
        "directional_lights": directional,
    });
    Ok(vec![
        (
            "rays.npy",
            npy(
                "<f4",
                &[rays.len(), 6],
                &f32_bytes(rays.iter().flatten().copied()),
            ),
        ),
        (
            "vertices.npy",
            npy("<f4", &[scene.vertices.len(), 3], &f32_bytes(verts)),
        ),
        ("faces.npy", npy("<i4", &[scene.triangles.len(), 3], &faces)),
        (
            "camera.json",
            serde_json::to_vec_pretty(&camera).expect("JSON of plain values"),
        ),
    ])
}

/// A unit icosphere of 20·4ⁿ triangles (n = 8: 1 310 720) at the origin, seen from 3 units away
/// with a 15° half-angle, so it covers about two thirds of a 16:9 frame; white diffuse under one
/// directional light, as the course's dragon is lit.
pub fn icosphere_scene(subdivisions: u32, film: FilmSize) -> Scene {
    let mut scene = Scene {
        film,
        camera: CameraSpec {
            eye: DVec3::new(0.0, 0.0, 3.0),
            view_dir: DVec3::new(0.0, 0.0, -1.0),
            up: DVec3::Y,
            half_angle_deg: 15.0,
        },
        background: Rgb::new(0.125, 0.5, 1.0),
        ambient: Rgb::splat(0.2),
        ..Scene::default()
    };
    let m = scene.add_material(Material {
        ambient: Rgb::splat(0.2),
        diffuse: Rgb::splat(0.8),
        specular: Rgb::splat(0.0),
        ..Material::default()
    });
    Mesh::icosphere(subdivisions).add_to(&mut scene, DVec3::ZERO, 1.0, m);
    scene.lights.push(Light::Directional {
        color: Rgb::splat(0.8),
        direction: DVec3::new(1.0, -1.0, -1.0),
    });
    scene
}

/// A NumPy `.npy` file (format 1.0, little-endian) holding `data` with `shape` (C order):
/// `dtype` is `"<f4"` or `"<i4"`, and `data` its little-endian bytes.
pub fn npy(dtype: &str, shape: &[usize], data: &[u8]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
    let shape = match dims.len() {
        1 => format!("({},)", dims[0]),
        _ => format!("({})", dims.join(", ")),
    };
    let mut header = format!("{{'descr': '{dtype}', 'fortran_order': False, 'shape': {shape}, }}");
    // Magic (6) + version (2) + length (2) + header + '\n' is a multiple of 64.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + data.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(data);
    out
}

/// Little-endian bytes of f32 values.
pub fn f32_bytes(values: impl IntoIterator<Item = f32>) -> Vec<u8> {
    values.into_iter().flat_map(f32::to_le_bytes).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn film(width: u32, height: u32) -> FilmSize {
        FilmSize { width, height }
    }

    #[test]
    fn primary_rays_are_unit_and_row_major() {
        let scene = icosphere_scene(1, film(16, 9));
        let rays = primary_rays(&scene).unwrap();
        assert_eq!(rays.len(), 144);
        for r in &rays {
            assert_eq!(&r[..3], &[0.0, 0.0, 3.0]);
            let len = (r[3] * r[3] + r[4] * r[4] + r[5] * r[5]).sqrt();
            assert!((len - 1.0).abs() < 1e-6, "{len}");
        }
        // Centre pixels look straight ahead; the top row looks up, the bottom row down.
        assert!(rays[0][4] > 0.0 && rays[143][4] < 0.0);
        assert!(rays[4 * 16 + 8][5] < -0.99);
    }

    #[test]
    fn cast_finds_the_sphere_at_distance_two() {
        let scene = icosphere_scene(4, film(64, 36));
        let rays = primary_rays(&scene).unwrap();
        let bvh = Bvh::<f32>::build(&scene);
        let s = cast(&bvh, &rays, 64, Casting::Packets);
        let single = cast(&bvh, &rays, 64, Casting::Single);
        assert_eq!(s.hits, single.hits);
        assert!(
            (s.t_sum - single.t_sum).abs() < 1e-9 * s.t_sum,
            "{} {}",
            s.t_sum,
            single.t_sum
        );
        // The silhouette's half-angle is asin(1/3); the frame's is 15° vertically, so every row
        // hits in the middle column and the sphere covers 60-80 % of the frame.
        let share = s.hits as f64 / rays.len() as f64;
        assert!((0.6..0.8).contains(&share), "{share}");
        let mean_t = s.t_sum / s.hits as f64;
        assert!((2.0..2.25).contains(&mean_t), "{mean_t}");
        // The same in f64 over the same f32 rays: the same hits to within edge rays.
        let s64 = cast(&Bvh::<f64>::build(&scene), &rays, 64, Casting::Packets);
        assert!(s64.hits.abs_diff(s.hits) <= 2, "{} {}", s64.hits, s.hits);
    }

    #[test]
    fn npy_header_is_aligned_and_describes_the_data() {
        let bytes = npy("<f4", &[2, 6], &f32_bytes([1.5f32; 12]));
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
        let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + len) % 64, 0);
        let header = std::str::from_utf8(&bytes[10..10 + len]).unwrap();
        assert!(header.contains("'shape': (2, 6)"), "{header}");
        assert!(header.ends_with('\n'));
        assert_eq!(bytes.len(), 10 + len + 48);
        assert_eq!(&bytes[10 + len..10 + len + 4], &1.5f32.to_le_bytes());
        let one = npy("<i4", &[3], &[0; 12]);
        assert!(std::str::from_utf8(&one[10..74]).unwrap().contains("(3,)"));
    }
}
