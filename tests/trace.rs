//! `toolkit trace` through the binary: the demo, scene files, -o, formats, --stats, --explain,
//! --strict and errors.

use std::path::PathBuf;

use crate::util::{Dir, open, stderr_of, toolkit};

fn sample(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("samples/scenes")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn stdout_of(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The value printed after `label` by --stats.
pub fn stat(text: &str, label: &str) -> u64 {
    text.lines()
        .find_map(|l| l.trim().strip_prefix(label))
        .unwrap_or_else(|| panic!("no {label} in {text}"))
        .trim()
        .parse()
        .unwrap()
}

#[test]
fn no_arguments_render_the_demo_to_trace_png() {
    let dir = Dir::new();
    let out = toolkit(&dir).args(["trace", "--stats"]).output().unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    let img = open(dir.path("trace.png")).to_rgb8();
    assert_eq!(img.dimensions(), (640, 480));
    let text = stdout_of(&out);
    assert_eq!(stat(&text, "primary"), 640 * 480);
    // Mirror, glass and lights: every kind of ray is cast.
    for kind in ["shadow", "reflection", "refraction"] {
        assert!(stat(&text, kind) > 10_000, "{kind}: {text}");
    }
    // Sky in the top corner: background (0.55, 0.72, 0.95) → floor(v·255).
    assert_eq!(img.get_pixel(0, 0).0, [140, 183, 242]);
}

#[test]
fn matte_sample_casts_only_primary_and_shadow_rays() {
    let dir = Dir::new();
    let out = toolkit(&dir)
        .args([
            "trace",
            &sample("matte.scn"),
            "-o",
            "m.png",
            "--stats",
            "-q",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr_of(&out));
    let text = stdout_of(&out);
    assert_eq!(stat(&text, "primary"), 320 * 240);
    assert!(stat(&text, "shadow") > 0);
    assert_eq!(stat(&text, "reflection"), 0);
    assert_eq!(stat(&text, "refraction"), 0);
    assert_eq!(open(dir.path("m.png")).width(), 320);
    // -q: nothing on stderr.
    assert_eq!(stderr_of(&out), "");
}

#[test]
fn output_image_is_used_and_o_overrides_it() {
    let dir = Dir::new();
    toolkit(&dir)
        .args(["trace", &sample("spot.txt"), "-q"])
        .assert()
        .success();
    assert!(dir.path("spot.png").is_file());
    toolkit(&dir)
        .args(["trace", &sample("spot.txt"), "-q", "-o", "other.bmp"])
        .assert()
        .success();
    assert_eq!(open(dir.path("other.bmp")).width(), 320);
}

#[test]
fn exr_keeps_unclamped_linear_values() {
    let dir = Dir::new();
    let scene = "camera 0 0 0 0 0 1 0 1 0 45\nfilm_resolution 4 4\nbackground 2.5 0.25 0\n";
    std::fs::write(dir.path("bright.scn"), scene).unwrap();
    for name in ["bright.exr", "bright.png"] {
        toolkit(&dir)
            .args(["trace", "bright.scn", "-q", "-o", name])
            .assert()
            .success();
    }
    let exr = open(dir.path("bright.exr")).to_rgb32f();
    assert_eq!(exr.get_pixel(1, 1).0, [2.5, 0.25, 0.0]);
    let png = open(dir.path("bright.png")).to_rgb8();
    assert_eq!(png.get_pixel(1, 1).0, [255, 63, 0]);
}

#[test]
fn explain_prints_the_plan_without_rendering() {
    let dir = Dir::new();
    let out = toolkit(&dir)
        .args(["trace", &sample("matte.scn"), "--explain"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = stdout_of(&out);
    assert!(text.contains("recursion: none"), "{text}");
    assert!(text.contains("1 point"), "{text}");
    assert!(!dir.path("matte.png").exists());
    let out = toolkit(&dir)
        .args(["trace", &sample("mirror_glass.scn"), "--explain"])
        .output()
        .unwrap();
    assert!(stdout_of(&out).contains("recursion: up to 5 bounces"));
}

#[test]
fn unknown_command_warns_and_strict_makes_it_an_error() {
    let dir = Dir::new();
    std::fs::write(
        dir.path("typo.scn"),
        "film_resolution 8 6\nspehre 0 0 2 1\nsphere 0 0 3 1\n",
    )
    .unwrap();
    let out = toolkit(&dir)
        .args(["trace", "typo.scn", "-o", "t.png"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = stderr_of(&out);
    assert!(err.contains("typo.scn:2"), "{err}");
    assert!(err.contains("sphere"), "{err}");
    let out = toolkit(&dir)
        .args(["trace", "typo.scn", "-o", "s.png", "--strict"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_of(&out).contains("typo.scn:2"));
    assert!(!dir.path("s.png").exists());
}

#[test]
fn bad_scenes_are_errors_with_their_line_and_leave_outputs_alone() {
    let dir = Dir::new();
    std::fs::write(dir.path("keep.png"), b"old").unwrap();
    std::fs::write(
        dir.path("bad.scn"),
        "film_resolution 8 6\nsphere 0 0 abc 1\n",
    )
    .unwrap();
    let out = toolkit(&dir)
        .args(["trace", "bad.scn", "-o", "keep.png"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr_of(&out).contains("bad.scn:2:"),
        "{}",
        stderr_of(&out)
    );
    assert_eq!(std::fs::read(dir.path("keep.png")).unwrap(), b"old");
    let out = toolkit(&dir)
        .args(["trace", "missing.scn"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_of(&out).contains("missing.scn"));
    let out = toolkit(&dir)
        .args(["trace", &sample("matte.scn"), "-o", "x.unknown"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_of(&out).contains("x.unknown"));
}

#[test]
fn thread_counts_give_identical_images() {
    let dir = Dir::new();
    for (t, name) in [("1", "one.png"), ("2", "two.png")] {
        toolkit(&dir)
            .args([
                "trace",
                &sample("mirror_glass.scn"),
                "-q",
                "--threads",
                t,
                "-o",
                name,
            ])
            .assert()
            .success();
    }
    assert_eq!(
        open(dir.path("one.png")).to_rgb8(),
        open(dir.path("two.png")).to_rgb8()
    );
}
