//! The built-in demo scene (`toolkit trace` with no scene file): every feature of the format in
//! one picture. A matte floor (two flat triangles), a mirror ball, a glass ball, a red plastic
//! ball with a Phong highlight, a smooth gold gem (a subdivided octahedron of `normal_triangle`s)
//! beside a flat-shaded pyramid; a directional "sun", a warm point light and a blue spot light,
//! all casting hard shadows; ambient light and a sky background. Built in code, so the binary
//! renders it with no files around.

use glam::DVec3;

use crate::trace::scene::{
    CameraSpec, FilmSize, Light, Material, MaterialId, Rgb, Scene, Sphere, Triangle,
};

/// Where the demo is written when `-o` is not given.
pub const DEMO_OUTPUT: &str = "trace.png";

/// The demo scene, 640x480.
pub fn scene() -> Scene {
    let mut s = Scene {
        camera: CameraSpec {
            eye: DVec3::new(0.0, 2.4, -1.5),
            view_dir: DVec3::new(0.0, -0.28, 1.0),
            up: DVec3::Y,
            half_angle_deg: 28.0,
        },
        film: FilmSize::default(),
        output: DEMO_OUTPUT.to_string(),
        background: Rgb::new(0.55, 0.72, 0.95),
        ambient: Rgb::splat(0.12),
        max_depth: 6,
        ..Scene::default()
    };
    let floor = s.add_material(Material {
        ambient: Rgb::new(0.8, 0.78, 0.72),
        diffuse: Rgb::new(0.8, 0.78, 0.72),
        specular: Rgb::splat(0.08),
        phong_exponent: 0.0,
        ..Material::default()
    });
    let mirror = s.add_material(Material {
        ambient: Rgb::splat(0.02),
        diffuse: Rgb::splat(0.05),
        specular: Rgb::splat(0.9),
        phong_exponent: 200.0,
        ..Material::default()
    });
    let glass = s.add_material(Material {
        ambient: Rgb::ZERO,
        diffuse: Rgb::ZERO,
        specular: Rgb::splat(0.1),
        phong_exponent: 120.0,
        transmissive: Rgb::new(0.85, 0.92, 0.9),
        ior: 1.5,
    });
    let plastic = s.add_material(Material {
        ambient: Rgb::new(0.8, 0.1, 0.1),
        diffuse: Rgb::new(0.8, 0.1, 0.1),
        specular: Rgb::splat(0.35),
        phong_exponent: 60.0,
        ..Material::default()
    });
    let gold = s.add_material(Material {
        ambient: Rgb::new(0.6, 0.45, 0.1),
        diffuse: Rgb::new(0.75, 0.55, 0.12),
        specular: Rgb::new(0.5, 0.42, 0.2),
        phong_exponent: 40.0,
        ..Material::default()
    });
    let matte_green = s.add_material(Material {
        ambient: Rgb::new(0.2, 0.6, 0.3),
        diffuse: Rgb::new(0.2, 0.6, 0.3),
        ..Material::default()
    });

    // Floor: y = 0, two flat triangles.
    let base = s.vertices.len() as u32;
    for (x, z) in [(-8.0, -2.0), (8.0, -2.0), (8.0, 16.0), (-8.0, 16.0)] {
        s.vertices.push(DVec3::new(x, 0.0, z));
    }
    for tri in [[0, 1, 2], [0, 2, 3]] {
        s.triangles.push(Triangle {
            vertices: tri.map(|k| base + k),
            normals: None,
            material: floor,
        });
    }
    let ball = |s: &mut Scene, x: f64, z: f64, r: f64, material: MaterialId| {
        s.spheres.push(Sphere {
            center: DVec3::new(x, r, z),
            radius: r,
            material,
        });
    };
    ball(&mut s, -1.7, 6.5, 1.0, mirror);
    ball(&mut s, 0.35, 4.2, 0.7, glass);
    ball(&mut s, 2.0, 6.8, 0.8, plastic);
    gem(&mut s, DVec3::new(-0.2, 0.9, 8.6), 0.9, gold);
    pyramid(&mut s, DVec3::new(2.6, 0.0, 4.4), 0.6, 1.0, matte_green);

    s.lights.push(Light::Directional {
        color: Rgb::new(0.45, 0.43, 0.4),
        direction: DVec3::new(-0.4, -1.0, 0.5),
    });
    s.lights.push(Light::Point {
        color: Rgb::new(9.0, 7.5, 5.5),
        position: DVec3::new(3.0, 4.0, 2.0),
    });
    s.lights.push(Light::Spot {
        color: Rgb::new(10.0, 14.0, 30.0),
        position: DVec3::new(-2.5, 5.0, 8.0),
        direction: DVec3::new(0.45, -1.0, 0.1),
        inner_deg: 12.0,
        outer_deg: 22.0,
    });
    s
}

/// A smooth gem: an octahedron subdivided twice, vertices pushed onto the sphere and given their
/// radial normals, as `normal_triangle`s (8·4² = 128 triangles).
fn gem(s: &mut Scene, center: DVec3, radius: f64, material: MaterialId) {
    let axes = [
        DVec3::X,
        DVec3::Y,
        DVec3::Z,
        -DVec3::X,
        -DVec3::Y,
        -DVec3::Z,
    ];
    let mut faces: Vec<[DVec3; 3]> = Vec::new();
    for &(a, b, c) in &[
        (0, 1, 2),
        (2, 1, 3),
        (3, 1, 5),
        (5, 1, 0),
        (2, 4, 0),
        (3, 4, 2),
        (5, 4, 3),
        (0, 4, 5),
    ] {
        faces.push([axes[a], axes[b], axes[c]]);
    }
    for _ in 0..2 {
        faces = faces
            .into_iter()
            .flat_map(|[a, b, c]| {
                let (ab, bc, ca) = (
                    (a + b).normalize(),
                    (b + c).normalize(),
                    (c + a).normalize(),
                );
                [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]
            })
            .collect();
    }
    for face in faces {
        let v = s.vertices.len() as u32;
        let n = s.normals.len() as u32;
        for d in face {
            s.vertices.push(center + d * radius);
            s.normals.push(d);
        }
        s.triangles.push(Triangle {
            vertices: [v, v + 1, v + 2],
            normals: Some([n, n + 1, n + 2]),
            material,
        });
    }
}

/// A square pyramid of flat triangles standing on `base_center`.
fn pyramid(s: &mut Scene, base_center: DVec3, half: f64, height: f64, material: MaterialId) {
    let v = s.vertices.len() as u32;
    for (x, z) in [(-half, -half), (half, -half), (half, half), (-half, half)] {
        s.vertices.push(base_center + DVec3::new(x, 0.0, z));
    }
    s.vertices.push(base_center + DVec3::new(0.0, height, 0.0));
    for k in 0..4 {
        s.triangles.push(Triangle {
            vertices: [v + k, v + (k + 1) % 4, v + 4],
            normals: None,
            material,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::plan::Plan;

    #[test]
    fn demo_uses_every_feature() {
        let s = scene();
        assert!(s.validate().is_ok());
        assert_eq!(s.triangles.len(), 2 + 128 + 4);
        let plan = Plan::new(&s);
        assert_eq!(plan.max_depth, 6);
        let m = &plan.materials;
        assert!(m.iter().any(|m| m.reflect.is_some()));
        assert!(m.iter().any(|m| m.refract.is_some()));
        assert!(m.iter().any(|m| m.highlight.is_some()));
        assert!(m.iter().any(|m| m.reflect.is_none() && m.refract.is_none()));
        assert!(s.triangles.iter().any(|t| t.normals.is_some()));
        let kinds: Vec<_> = s.lights.iter().map(std::mem::discriminant).collect();
        assert_eq!(kinds.len(), 3);
        assert!(kinds[0] != kinds[1] && kinds[1] != kinds[2] && kinds[0] != kinds[2]);
    }
}
