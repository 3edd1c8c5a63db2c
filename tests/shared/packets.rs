//! Packet tracing against one ray at a time on every official scene of both syntaxes: the
//! same image, bit for bit, and the same rays of every kind, in both precisions.

use toolkit::trace::parse::{self, Options};
use toolkit::trace::real::Precision;
use toolkit::trace::render::{RenderOptions, render};
use toolkit::trace::scene::FilmSize;

use crate::shared_dir;

#[test]
fn packets_render_every_official_scene_as_single_rays_do() {
    let Some(shared) = shared_dir() else { return };
    let mut count = 0;
    for dir in ["guy2017", "guy-colon"] {
        let mut files: Vec<_> = std::fs::read_dir(shared.join("scenes").join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_file())
            .collect();
        files.sort();
        for path in files {
            let mut scene = parse::read_scene(&path, Options::default())
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
                .scene;
            // A quarter of the size (at least 16 pixels high), as `every_official_scene_renders`.
            let FilmSize { width, height } = scene.film;
            scene.film = FilmSize {
                width: (width / 4).max(16),
                height: (height / 4).max(16),
            };
            for precision in [Precision::F32, Precision::F64] {
                let opts = |single_rays| RenderOptions {
                    precision,
                    single_rays,
                    ..RenderOptions::default()
                };
                let packets = render(&scene, &opts(false)).unwrap();
                let single = render(&scene, &opts(true)).unwrap();
                let what = format!("{} {precision:?}", path.display());
                assert!(packets.film == single.film, "{what}: the images differ");
                let kinds = |r: &toolkit::trace::render::Rendered| {
                    let c = r.counts;
                    (c.primary, c.shadow, c.reflection, c.refraction)
                };
                assert_eq!(kinds(&packets), kinds(&single), "{what}");
            }
            count += 1;
        }
    }
    assert!(count >= 40, "only {count} scenes found");
}
