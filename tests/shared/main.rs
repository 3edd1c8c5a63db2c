//! Checks against the course material in `../shared` (the lecture, later the scene corpus and the
//! reference renders). A user's checkout has no `../shared`: then these tests say so and pass,
//! unless `TOOLKIT_REQUIRE_SHARED=1` (set by `.ci/run`), which turns a missing corpus into a failure.

mod lecture;
mod packets;
mod perspective;
mod scenes;
mod trace;

use std::path::PathBuf;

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
