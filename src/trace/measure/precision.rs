//! What the geometry's precision costs in time, measured: `toolkit tradeoff precision` (f32 vs f64
//! render time and pixel difference per scene, against the f64 render).

use glam::DVec3;
use image::DynamicImage;

use crate::metrics::{self, CompareOptions};
use crate::timing::median_seconds;
use crate::trace::precision::Precision;
use crate::trace::render::{RenderError, RenderOptions, render};
use crate::trace::scene::generate::Mesh;
use crate::trace::scene::{CameraSpec, FilmSize, Light, Material, Rgb, Scene, Sphere};
use crate::tradeoff::{Measure, Row, Table};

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

#[cfg(test)]
mod tests {
    use super::*;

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
