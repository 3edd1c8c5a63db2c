//! Packet tracing against one ray at a time on every official scene of both syntaxes: the
//! same image, bit for bit, and the same rays of every kind, in both precisions.

use toolkit::trace::precision::Precision;
use toolkit::trace::render::{RenderOptions, render};

use crate::{official_scenes, shared_dir};

#[test]
fn packets_render_every_official_scene_as_single_rays_do() {
    let Some(shared) = shared_dir() else { return };
    for (path, scene) in official_scenes(&shared) {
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
    }
}
