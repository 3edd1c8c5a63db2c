//! The tracer against the course: the four reference renders reproduced (≥ 99% of pixels within
//! ±2 levels in every channel) in both precisions, and every official scene of both syntaxes read
//! and rendered.

use std::path::Path;

use toolkit::trace::parse::{self, Options};
use toolkit::trace::precision::Precision;
use toolkit::trace::render::{RenderOptions, render};
use toolkit::trace::scene::FilmSize;

use crate::{official_scenes, shared_dir};

/// (fraction within ±2 in all channels, fraction exact) of our render of `scene` against `png`.
fn match_reference(scene: &Path, png: &Path, precision: Precision) -> (f64, f64) {
    let parsed = parse::read_scene(scene, Options::default()).unwrap();
    let opts = RenderOptions {
        precision,
        ..RenderOptions::default()
    };
    let ours = render(&parsed.scene, &opts).unwrap().film.to_rgb8();
    let reference = image::open(png).unwrap().to_rgb8();
    assert_eq!(
        ours.dimensions(),
        reference.dimensions(),
        "{}",
        scene.display()
    );
    let (mut close, mut exact) = (0usize, 0usize);
    for (a, b) in ours.pixels().zip(reference.pixels()) {
        let d = (0..3)
            .map(|c| (a.0[c] as i32 - b.0[c] as i32).abs())
            .max()
            .unwrap();
        close += (d <= 2) as usize;
        exact += (d == 0) as usize;
    }
    let n = (ours.width() * ours.height()) as f64;
    (close as f64 / n, exact as f64 / n)
}

#[test]
fn reference_renders_are_reproduced() {
    let Some(shared) = shared_dir() else { return };
    let scenes = shared.join("scenes");
    for (name, scene) in [
        ("ambient_sphere", "ambient_sphere.scn"),
        ("spot_sphere", "spot_sphere.scn"),
        ("spheres1", "spheres1.scn"),
        ("triangle", "triangle.scn"),
    ] {
        for dir in ["guy2017", "guy-colon"] {
            let file = if dir == "guy2017" {
                scene.to_string()
            } else {
                scene.replace(".scn", ".txt")
            };
            for precision in [Precision::F32, Precision::F64] {
                let (close, exact) = match_reference(
                    &scenes.join(dir).join(&file),
                    &scenes.join("reference").join(format!("{name}.png")),
                    precision,
                );
                eprintln!(
                    "{dir}/{file} {precision}: {:.3}% within ±2, {:.3}% exact",
                    close * 100.0,
                    exact * 100.0
                );
                assert!(
                    close >= 0.99,
                    "{dir}/{file} {precision}: only {:.3}% within ±2",
                    close * 100.0
                );
            }
        }
    }
}

#[test]
fn every_official_scene_renders() {
    let Some(shared) = shared_dir() else { return };
    for (path, scene) in official_scenes(&shared) {
        let r = render(&scene, &RenderOptions::default())
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(
            r.counts.primary,
            scene.film.width as u64 * scene.film.height as u64
        );
    }
}

/// Speckles of a render against a 3×3-supersampled render of the same scene: pixels more than
/// `T` levels off the mean of their 9 sub-samples in some channel, where those sub-samples agree
/// among themselves within `T/2` (no edge, highlight or texture inside the pixel). The centre
/// sub-sample is the same camera ray as the pixel, so only a ray that self-intersected or leaked
/// through an edge can make one: aliasing cannot. Returns (speckles, pixels tested).
fn speckles(scene: &toolkit::trace::scene::Scene, precision: Precision) -> (usize, usize) {
    const T: u8 = 32;
    let opts = RenderOptions {
        precision,
        ..RenderOptions::default()
    };
    let ours = render(scene, &opts).unwrap().film.to_rgb8();
    let mut big = scene.clone();
    big.film = FilmSize {
        width: scene.film.width * 3,
        height: scene.film.height * 3,
    };
    let fine = render(&big, &opts).unwrap().film.to_rgb8();
    let (w, h) = ours.dimensions();
    let (mut speckles, mut uniform) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            let a = ours.get_pixel(x, y).0;
            let (mut lo, mut hi, mut sum) = ([255u8; 3], [0u8; 3], [0u32; 3]);
            for j in 0..3 {
                for i in 0..3 {
                    let p = fine.get_pixel(3 * x + i, 3 * y + j).0;
                    for c in 0..3 {
                        lo[c] = lo[c].min(p[c]);
                        hi[c] = hi[c].max(p[c]);
                        sum[c] += p[c] as u32;
                    }
                }
            }
            if (0..3).any(|c| hi[c] - lo[c] > T / 2) {
                continue;
            }
            uniform += 1;
            speckles += (0..3).any(|c| a[c].abs_diff(((sum[c] + 4) / 9) as u8) > T) as usize;
        }
    }
    (speckles, uniform)
}

#[test]
fn glass_bottles_render_without_speckles() {
    let Some(shared) = shared_dir() else { return };
    for name in ["bottle.txt", "bottle-nolabel.txt"] {
        let path = shared.join("scenes/guy2017").join(name);
        let mut scene = parse::read_scene(&path, Options::default()).unwrap().scene;
        scene.film = FilmSize {
            width: 200,
            height: 150,
        };
        for precision in [Precision::F32, Precision::F64] {
            let (speckles, uniform) = speckles(&scene, precision);
            eprintln!(
                "{name} {precision}: {speckles} speckles in {uniform} edge-free pixels \
                 (> 32 levels off their 3×3-supersampled value)"
            );
            assert!(uniform > 20_000, "{name}: {uniform}");
            assert_eq!(speckles, 0, "{name} {precision}");
        }
    }
}
