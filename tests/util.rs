//! Helpers shared by the integration tests: a fresh directory per test and the built binary.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use image::DynamicImage;

/// A temporary directory that lives as long as the value.
pub struct Dir {
    dir: tempfile::TempDir,
}

impl Dir {
    pub fn new() -> Dir {
        Dir {
            dir: tempfile::tempdir().expect("temporary directory"),
        }
    }

    /// The path of `name` inside the directory.
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// Save `img` as `name` (format by extension) and return its path as a string.
    pub fn save(&self, name: &str, img: &DynamicImage) -> String {
        let p = self.path(name);
        img.save(&p).expect("save test image");
        p.to_string_lossy().into_owned()
    }

    /// The names of the files in the directory, sorted.
    pub fn names(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(self.dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

/// The `toolkit` binary, run in `dir`.
pub fn toolkit(dir: &Dir) -> Command {
    let mut cmd = Command::cargo_bin("toolkit").expect("toolkit binary");
    cmd.current_dir(dir.dir.path());
    cmd
}

/// Decode an image file.
pub fn open(path: impl AsRef<Path>) -> DynamicImage {
    image::open(path.as_ref()).unwrap_or_else(|e| panic!("{}: {e}", path.as_ref().display()))
}

/// A one-row RGB8 image of the given pixels.
pub fn row_rgb8(pixels: &[[u8; 3]]) -> DynamicImage {
    let mut img = image::RgbImage::new(pixels.len() as u32, 1);
    for (i, p) in pixels.iter().enumerate() {
        img.put_pixel(i as u32, 0, image::Rgb(*p));
    }
    DynamicImage::ImageRgb8(img)
}

/// The stderr of a finished command as text.
pub fn stderr_of(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Run `toolkit SUBCOMMAND in.png out.png ARGS` on `img` in a fresh directory, assert success,
/// and return the output image.
pub fn run_on(subcommand: &str, img: &DynamicImage, args: &[&str]) -> DynamicImage {
    let dir = Dir::new();
    let input = dir.save("in.png", img);
    let out = toolkit(&dir)
        .args([subcommand, &input, "out.png"])
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{subcommand} {args:?}: {}",
        stderr_of(&out)
    );
    open(dir.path("out.png"))
}

/// Seeded noise bytes (a linear congruential generator: fixed across platforms and versions).
pub fn noise(seed: u32) -> impl FnMut() -> [u8; 4] {
    let mut state = seed;
    move || {
        state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        state.to_le_bytes()
    }
}

/// Run `toolkit SUBCOMMAND input out.png ARGS` in `dir` and assert that it fails with exit code 2
/// and a standard error containing `message`.
pub fn assert_fails(dir: &Dir, subcommand: &str, input: &str, args: &[&str], message: &str) {
    let out = toolkit(dir)
        .args([subcommand, input, "out.png"])
        .args(args)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{subcommand} {args:?}");
    let err = stderr_of(&out);
    assert!(err.contains(message), "{subcommand} {args:?}: {err}");
}
