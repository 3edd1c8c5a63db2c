//! Checks against the course material in `../shared` (the lecture, later the scene corpus and the
//! reference renders). A user's checkout has no `../shared`: then these tests say so and pass,
//! unless `TOOLKIT_REQUIRE_SHARED=1` (set by `.ci/run`), which turns a missing corpus into a failure.

mod lecture;
mod packets;
mod perspective;
mod scenes;
mod trace;

use std::path::PathBuf;

use toolkit::trace::parse::{self, Options};
use toolkit::trace::scene::{FilmSize, Scene};

/// The shared folder, or `None` (with a note) when it is absent and not required.
pub fn shared_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared");
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var_os("TOOLKIT_REQUIRE_SHARED").is_some_and(|v| v == "1") {
        panic!(
            "TOOLKIT_REQUIRE_SHARED=1 but {} does not exist",
            dir.display()
        );
    }
    eprintln!(
        "note: {} not found; skipping the corpus checks",
        dir.display()
    );
    None
}

/// Every official scene of both syntaxes in `shared` (sorted by path), parsed and shrunk to a
/// quarter of its size (at least 16 pixels high) to keep the runs short; the full-size renders
/// are timed in `benches/trace.rs`. Asserts that the corpus holds at least 40.
pub fn official_scenes(shared: &std::path::Path) -> Vec<(PathBuf, Scene)> {
    let mut scenes = Vec::new();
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
            let FilmSize { width, height } = scene.film;
            scene.film = FilmSize {
                width: (width / 4).max(16),
                height: (height / 4).max(16),
            };
            scenes.push((path, scene));
        }
    }
    assert!(scenes.len() >= 40, "only {} scenes found", scenes.len());
    scenes
}
